"""Start-up: ``motionscope --help`` and ``motionscope info`` on a small BVH, each as a new
process, against ``python -c pass`` (issue 13: at most 0.3 s of wall time).

Runs the commands in turn (pass, --help, info, pass, ...) so that a drift of the machine's speed
falls on all alike; reports median wall and CPU seconds (the children's user + system time
from ``os.wait4``) and the ratios run by run, each as its median and spread (min-max) over ``--runs``.

``--python PATH`` runs them with another interpreter, that of a virtual environment where
motionscope was installed as a user installs it (``python -m venv V && V/bin/pip install .``):
the figures of RESULTS.md are from one. Without it they run this checkout's ``src`` with this
interpreter. Either way bytecode caching is on (whatever ``PYTHONDONTWRITEBYTECODE`` says), as
``pip install .`` leaves an install compiled: the warm-up run writes any missing ``.pyc`` file,
so no run measures compiling the source.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

from bench_load import machine
from results import write_section
from timing import Spread, add_runs_option, goal, load_average, load_note

REPO = Path(__file__).resolve().parents[1]
SMALL_BVH = Path("bvh/bandai-2/dataset-2_raise-up-left-hand_normal_001.bvh")
MOTIONSCOPE = "from motionscope.cli import main; main()"
GOAL_S = 0.3


def timed(command: list[str], env: dict[str, str]) -> tuple[float, float]:
    """Wall and CPU seconds of one run of ``command``, its output thrown away."""
    started = time.perf_counter()
    process = subprocess.Popen(command, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(process.pid, 0)
    wall = time.perf_counter() - started
    process.returncode = os.waitstatus_to_exitcode(status)
    if process.returncode != 0:
        raise SystemExit(f"{command} exited {process.returncode}")
    return wall, usage.ru_utime + usage.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    add_runs_option(parser, default=10, what="runs of each command")
    parser.add_argument("--data", type=Path, default=Path(os.environ.get("MOTIONSCOPE_DATA", REPO.parent / "shared" / "data")))
    parser.add_argument("--python", type=Path, default=None, help="the interpreter of a venv where motionscope is installed")
    parser.add_argument("--write-results", action="store_true", help="add the table to benchmarks/RESULTS.md")
    args = parser.parse_args()
    env = {name: value for name, value in os.environ.items() if name != "PYTHONDONTWRITEBYTECODE"}
    if args.python is None:
        env["PYTHONPATH"] = str(REPO / "src")
    python = str(args.python or sys.executable)
    commands = {
        "python -c pass": [python, "-c", "pass"],
        "motionscope --help": [python, "-c", MOTIONSCOPE, "--help"],
        f"motionscope info {SMALL_BVH.name}": [python, "-c", MOTIONSCOPE, "info", str(args.data / SMALL_BVH)],
    }
    start_load = load_average()
    for command in commands.values():  # warm-up: the files in the page cache, the bytecode written
        timed(command, env)
    runs: dict[str, list[tuple[float, float]]] = {name: [] for name in commands}
    for _ in range(args.runs):
        for name, command in commands.items():
            runs[name].append(timed(command, env))
    base = runs["python -c pass"]
    rows, walls = [], {}
    for name, measured in runs.items():
        walls[name] = wall = Spread.of(w for w, _ in measured)
        cpu = Spread.of(c for _, c in measured)
        ratio = Spread.of(w / b for (w, _), (b, _) in zip(measured, base))
        rows.append(f"| {name} | {wall:.3f} | {cpu:.3f} | {ratio:.1f} |")
    info = machine()
    verdicts = "; ".join(f"`{name}` {goal(wall, GOAL_S)}" for name, wall in walls.items() if name != "python -c pass")
    text = "\n".join([
        "# Start-up benchmark",
        "",
        f"`python benchmarks/bench_startup.py {' '.join(sys.argv[1:])}`, {info['date']}: each command a new process, "
        f"{args.runs} runs each in turn after a warm-up; medians, in square brackets the spread over the runs (min-max); "
        "ratio = the run's wall time / the `python -c pass` run beside it (median and spread of the ratios, run by run). "
        f"Goal (issue 13): `--help` and `info` on a small BVH in at most {GOAL_S:g} s of wall time.",
        "",
        "| command | wall s | CPU s | / python -c pass |",
        "|---|---:|---:|---:|",
        *rows,
        "",
        f"- **Goal, at most {GOAL_S:g} s of wall time: {verdicts}.**",
        f"- {load_note(start_load)} On a shared machine the absolute times are indicative only, the ratios hold better.",
        f"- Python {info['python']}, numpy {info['numpy']}; {info['cpu']}, {info['os']}.",
        "",
    ])  # fmt: skip
    print(text)
    if args.write_results:
        write_section(text)


if __name__ == "__main__":
    main()
