"""Fuzz the readers at length and tally what happens (the long run before a release).

Uses the mutations of ``tests/test_fuzz.py`` on its small valid BVH and ASF/AMC files and
sorts every outcome: loaded with finite positions, the promised one-line ``MotionscopeError``,
or a fault (any other exception, a warning, a non-finite position, a long or multi-line
message), with one reproducer kept per kind of fault.

    PYTHONPATH=src:. python scripts/fuzz_readers.py --examples 5000 --keep /tmp/fuzz-faults

Run from the checkout with its code on the path (``PYTHONPATH=src``), as the tests are.
Deterministic for a given ``--examples``; exits 1 if any fault was found.
"""

from __future__ import annotations

import argparse
import collections
import sys
import tempfile
import warnings
from pathlib import Path

import numpy as np
from hypothesis import given, settings

import motionscope
from motionscope.errors import MotionscopeError
from tests.test_fuzz import AMC, ASF, BVH, FUZZ, MAX_MESSAGE, mutated


def outcome(motion_file: Path) -> str:
    """``loaded``, ``error`` or ``fault: <what>`` for one load."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            motion = motionscope.load(motion_file)
        except MotionscopeError as error:
            message = str(error)
            if "\n" in message or len(message) > len(str(getattr(error, "path", ""))) + MAX_MESSAGE:
                return "fault: a message on several lines or quoting a whole long token"
            return "error"
        except (Exception, RecursionError) as error:  # noqa: BLE001 - a fault is what we count
            return f"fault: {type(error).__name__}: {str(error)[:100]}"
    if not np.isfinite(motion.positions).all() or not np.isfinite(motion.height_m):
        return "fault: loaded with non-finite positions or height"
    return "loaded"


def run(target: str, examples: int, keep: Path | None) -> collections.Counter:
    tally: collections.Counter = collections.Counter()
    kept: set[str] = set()

    def record(files: dict[str, bytes], motion_name: str) -> None:
        with tempfile.TemporaryDirectory() as folder:
            for name, data in files.items():
                (Path(folder) / name).write_bytes(data)
            result = outcome(Path(folder) / motion_name)
        tally[result] += 1
        if keep is not None and result.startswith("fault") and result not in kept:
            kept.add(result)
            place = keep / f"{target}-{len(kept)}"
            place.mkdir(parents=True, exist_ok=True)
            for name, data in files.items():
                (place / name).write_bytes(data)
            (place / "outcome.txt").write_text(result + "\n")

    if target == "bvh":

        @settings(FUZZ, max_examples=examples)
        @given(text=mutated(BVH))
        def fuzz(text):
            record({"fuzzed.bvh": text}, "fuzzed.bvh")
    else:

        @settings(FUZZ, max_examples=examples)
        @given(asf=mutated(ASF), amc=mutated(AMC))
        def fuzz(asf, amc):
            record({"small.asf": asf, "small_01.amc": amc}, "small_01.amc")

    fuzz()
    return tally


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--examples", type=int, default=2000, help="mutated files per format")
    parser.add_argument("--keep", type=Path, help="folder for one reproducer per kind of fault")
    args = parser.parse_args()
    faults = 0
    for target in ("bvh", "asf/amc"):
        tally = run(target.replace("/", "_"), args.examples, args.keep)
        total = sum(tally.values())
        print(f"{target}: {total} mutated files: {tally['loaded']} loaded, {tally['error']} one-line errors")
        for kind, count in sorted(tally.items()):
            if kind.startswith("fault"):
                faults += count
                print(f"  {count:6d}  {kind}")
    sys.exit(1 if faults else 0)


if __name__ == "__main__":
    main()
