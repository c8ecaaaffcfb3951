"""``motionscope.batch`` on the Bandai-1 takes: 1 and 2 workers against a plain loop over the
Python API in one process (issue 13: 2 workers at least 1.7x faster than 1, 1 worker within
1.2x of the plain loop).

The plain loop does what each batch worker does per take (``motionscope.corpus.take.analyse_take``:
read, keyframes, symmetry whole and per segment, file hash); the batch times include starting
and closing the ``LocalCluster`` (also timed alone) and writing the three Parquet files.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

from bench_load import machine
from results import write_section

import motionscope
from motionscope.corpus.engine import dask_client
from motionscope.corpus.take import analyse_take

REPO = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--limit", type=int, default=None, help="only the first N takes")
    parser.add_argument("--data", type=Path, default=Path(os.environ.get("MOTIONSCOPE_DATA", REPO.parent / "shared" / "data")))
    parser.add_argument("--write-results", action="store_true", help="add the table to benchmarks/RESULTS.md")
    args = parser.parse_args()
    takes = sorted((args.data / "bvh" / "bandai-1").glob("*.bvh"))[: args.limit]
    started = time.perf_counter()
    failed = sum(analyse_take(str(path), "robust", {}).row is None for path in takes)
    times = {"plain loop, one process": time.perf_counter() - started}
    for workers in (1, 2):
        started = time.perf_counter()
        with dask_client(workers, None):
            pass
        times[f"a LocalCluster of {workers} worker{'s' if workers > 1 else ''} started and closed, alone"] = time.perf_counter() - started
    with tempfile.TemporaryDirectory() as folder:
        for workers in (1, 2):
            started = time.perf_counter()
            corpus = motionscope.batch(takes, Path(folder) / f"w{workers}.parquet", workers=workers)
            times[f"batch, {workers} worker{'s' if workers > 1 else ''}"] = time.perf_counter() - started
            assert corpus.errors.num_rows == failed
    loop, one, two = (times[name] for name in ("plain loop, one process", "batch, 1 worker", "batch, 2 workers"))
    info = machine()
    text = "\n".join([
        "# Corpus benchmark",
        "",
        f"`python benchmarks/bench_corpus.py {' '.join(sys.argv[1:])}`, {info['date']}: {len(takes)} `bvh/bandai-1` takes "
        f"({failed} failed), robust keyframes; wall seconds of one run each.",
        "",
        "| run | seconds | per take (s) |",
        "|---|---:|---:|",
        *[f"| {name} | {seconds:.1f} | {'' if name.startswith('a LocalCluster') else f'{seconds / len(takes):.3f}'} |"
          for name, seconds in times.items()],
        "",
        f"- Speed-up of 2 workers over 1: {one / two:.2f}x (goal at least 1.7x); 1 worker against the plain loop: "
        f"{one / loop:.2f}x its time (goal at most 1.2x).",
        f"- Load average {os.getloadavg()[0]:.1f} on {info['cores']} cores at the end: on a shared machine these are indicative only.",
        f"- Python {info['python']}, numpy {info['numpy']}, pyarrow {info['pyarrow']}; {info['cpu']}, {info['os']}.",
        "",
    ])  # fmt: skip
    print(text)
    if args.write_results:
        write_section(text)


if __name__ == "__main__":
    main()
