"""Run a motionscope command many times, several at once, and count abnormal exits.

A process that prints its complete output and then dies at interpreter exit (SIGABRT from
``terminate called without an active exception``: a native thread pool torn down while a
worker thread is alive) shows up as a negative return code or a message on stderr; this
counts them. The machine is kept busy by ``--jobs`` runs at a time, plus ``--burners``
processes that only spin, so that thread scheduling at exit varies as it does under load.

    python scripts/stress_exit.py --runs 400 --jobs 4 --burners 2 -- symmetry TAKE.bvh --json
"""

from __future__ import annotations

import argparse
import collections
import json
import multiprocessing
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"


def spin(stop) -> None:
    while not stop.is_set():
        sum(i * i for i in range(10_000))


def one_run(src: str, arguments: list[str]) -> tuple[int, str, bool]:
    """Return code, the first stderr line, and whether stdout was complete JSON (or non-empty)."""
    done = subprocess.run(
        [sys.executable, "-c", "from motionscope.cli import main; main()", *arguments],
        env={**os.environ, "PYTHONPATH": src},
        capture_output=True, text=True, check=False,
    )
    complete = bool(done.stdout.strip())
    if "--json" in arguments:
        try:
            json.loads(done.stdout)
        except ValueError:
            complete = False
    return done.returncode, (done.stderr.strip().splitlines() or [""])[0], complete


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=200)
    parser.add_argument("--jobs", type=int, default=4)
    parser.add_argument("--burners", type=int, default=2)
    parser.add_argument("--src", default=str(SRC), help="the motionscope source folder to run (default: this checkout's)")
    parser.add_argument("command", nargs=argparse.REMAINDER, help="-- then the motionscope arguments")
    options = parser.parse_args()
    arguments = options.command[1:] if options.command[:1] == ["--"] else options.command
    stop = multiprocessing.Event()
    burners = [multiprocessing.Process(target=spin, args=(stop,), daemon=True) for _ in range(options.burners)]
    for burner in burners:
        burner.start()
    started = time.perf_counter()
    try:
        with ThreadPoolExecutor(options.jobs) as pool:
            results = list(pool.map(one_run, [options.src] * options.runs, [arguments] * options.runs))
    finally:
        stop.set()
        for burner in burners:
            burner.join()
    codes = collections.Counter(code for code, _, _ in results)
    abnormal = [(code, line) for code, line, complete in results if code != 0 or line]
    incomplete = sum(not complete for _, _, complete in results)
    print(f"{options.runs} runs of motionscope {' '.join(arguments)} (from {options.src}) in {time.perf_counter() - started:.0f} s, "
          f"{options.jobs} at a time, {options.burners} burners")
    print(f"exit codes: {dict(codes)}; abnormal (non-zero or stderr): {len(abnormal)}; incomplete output: {incomplete}")
    for code, line in collections.Counter(abnormal).most_common(5):
        print(f"  {code}: {line}")
    sys.exit(1 if abnormal else 0)


if __name__ == "__main__":
    main()
