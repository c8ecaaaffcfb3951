"""Scale benchmark: per-frame time of each whole-take step from 10,000 to 1,000,000 frames, and
the peak memory of a million-frame analysis.

A 31-joint CMU-style BVH of each size is generated (``bench_load.write_cmu_bvh``: the same
skeleton, channels, seed and 4-decimal values as the load benchmark). Each timed round is a
fresh process, as a user's command is, that does one warm-up round on a 1,000-frame file and
then one on the take; the sizes take their turns round after round (10k, 100k, 300k, 1M, 10k,
...), so that a drift of the machine's own speed during the run, which on this virtual machine
exceeds a run's spread, falls on every size alike instead of on whichever ran at the time. A
round runs, through the public API, in this order on the motion it loaded:

* ``motionscope.load(path)``;
* ``feature_table(motion)`` (``motionscope.features.table``);
* ``extract_keyframes(motion, method)`` for paper, robust and simplify;
* the viewer page: ``viewer_html(viewer_payload(motion, keyframes))`` with the round's robust
  keyframes (the page built in memory, not written);
* ``motion.orientations`` (every joint's, first use), last so that no step before it finds
  them computed.

Every step reports microseconds per frame, the median over the rounds and its spread (min to
max), and its ratio per-frame(N) / per-frame(smallest size measured): 1.0 is linear. A second
table splits each step's time into the CPU time of the thread running it in user mode (the
computing) and in system mode (the kernel zeroing fresh pages on first touch), which tells a
step whose own work grows from one that pays for new memory. A last
fresh process measures the peak RSS of load + feature table + robust keyframes on the largest
size, per frame. The machine's load average is reported with the figures: measure on a quiet
machine, compare the ratios within one run.

    python benchmarks/bench_scale.py [--sizes 10000,100000,300000,1000000] [--runs 5]
                                     [--bvh-dir DIR] [--write-results]
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_load import machine, write_cmu_bvh
from results import commit, markdown_table, write_section

SIZES = (10_000, 100_000, 300_000, 1_000_000)
WARM_UP_FRAMES = 1_000
STEPS = ("load", "feature table", "keyframes paper", "keyframes robust", "keyframes simplify", "viewer page", "orientations")
CLOCKS = ("wall", "user", "system")
DATA_BYTES_PER_FRAME = 8 * (96 + 3 * 38)  # float64 channels (96) and positions (38 nodes x 3)


def bvh_file(folder: Path, frames: int) -> Path:
    """The generated take of ``frames`` frames in ``folder``, written unless it is there."""
    path = folder / f"cmu_style_{frames}.bvh"
    if not path.exists():
        print(f"generating {frames:,} frames ...", file=sys.stderr, flush=True)
        partial = path.with_suffix(".partial")
        write_cmu_bvh(partial, frames)
        partial.replace(path)
    return path


def one_round(path: Path) -> dict[str, dict[str, float]]:
    """Seconds of each step on the take at ``path``, in ``STEPS`` order, on one loaded motion:
    its wall time, and the CPU time of this thread in user and in system (kernel) mode."""
    import motionscope
    from motionscope.features.table import feature_table
    from motionscope.keyframes import extract_keyframes
    from motionscope.viewer import viewer_html, viewer_payload

    seconds: dict[str, dict[str, float]] = {}

    def timed(step: str, function):
        start, cpu = time.perf_counter(), resource.getrusage(resource.RUSAGE_THREAD)
        result = function()
        wall, after = time.perf_counter() - start, resource.getrusage(resource.RUSAGE_THREAD)
        seconds[step] = {"wall": wall, "user": after.ru_utime - cpu.ru_utime, "system": after.ru_stime - cpu.ru_stime}
        return result

    motion = timed("load", lambda: motionscope.load(path))
    timed("feature table", lambda: feature_table(motion))
    keyframes = {}
    for method in ("paper", "robust", "simplify"):
        keyframes[method] = timed(f"keyframes {method}", lambda method=method: extract_keyframes(motion, method))
    timed("viewer page", lambda: viewer_html(viewer_payload(motion, keyframes["robust"])))
    timed("orientations", lambda: motion.orientations)
    return seconds


def measure(path: Path, warm_up: Path) -> dict[str, dict[str, float]]:
    """In a fresh process: a warm-up round on a short take, then one round on ``path``."""
    one_round(warm_up)
    gc.collect()
    return one_round(path)


def peak(path: Path, warm_up: Path) -> dict:
    """In a fresh process: the peak RSS of load + feature table + robust keyframes (bytes),
    after the same on a short take (which imports every module they need)."""
    import motionscope
    from motionscope.features.table import feature_table
    from motionscope.keyframes import extract_keyframes

    warm = motionscope.load(warm_up)
    feature_table(warm)
    extract_keyframes(warm, "robust")
    del warm
    gc.collect()
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # Linux: KiB
    motion = motionscope.load(path)
    after_load = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    feature_table(motion)
    extract_keyframes(motion, "robust")
    after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    return {"frames": motion.n_frames, "before": before, "after_load": after_load, "after": after}


def in_subprocess(*arguments: str) -> dict:
    done = subprocess.run([sys.executable, __file__, *arguments], capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"bench_scale {' '.join(arguments)} failed:\n{done.stderr}")
    return json.loads(done.stdout.splitlines()[-1])


def per_frame_us(seconds: list[float], frames: int) -> tuple[float, float, float]:
    """Median, min and max of ``seconds`` in microseconds per frame."""
    return (statistics.median(seconds) / frames * 1e6, min(seconds) / frames * 1e6, max(seconds) / frames * 1e6)


def _median_us(seconds: list[float], frames: int) -> float:
    return per_frame_us(seconds, frames)[0]


def scaling_rows(times: dict[int, dict], sizes: list[int], clock: str, spread: bool = True) -> list[list[str]]:
    """A row per step: its ``clock`` ("wall", "user" or "system") in us per frame at each size
    (median, and with ``spread`` its min-max), then its median's ratio to the smallest size's."""
    rows = []
    for step in STEPS:
        cells = [per_frame_us(times[n][step][clock], n) for n in sizes]
        rows.append([
            step,
            *(f"{median:.2f} ({low:.2f}-{high:.2f})" if spread else f"{median:.2f}" for median, low, high in cells),
            *(f"{cell[0] / cells[0][0]:.2f}" for cell in cells[1:]),
        ])
    return rows


def report(times: dict[int, dict], memory: dict, args, loads: tuple, info: dict) -> str:
    sizes = sorted(times)
    base = sizes[0]
    header = ["step", *(f"{n:,} frames, us/frame (min-max)" for n in sizes), *(f"{n:,} / {base:,}" for n in sizes[1:])]
    rows = scaling_rows(times, sizes, "wall")
    cpu_header = ["step", *(f"{n:,} frames, user (system) us/frame" for n in sizes), *(f"user {n:,} / {base:,}" for n in sizes[1:])]
    cpu_rows = []
    for step, *cells in scaling_rows(times, sizes, "user", spread=False):
        users, ratios = cells[: len(sizes)], cells[len(sizes) :]
        systems = [f"{_median_us(times[n][step]['system'], n):.2f}" for n in sizes]
        cpu_rows.append([step, *(f"{user} ({system})" for user, system in zip(users, systems)), *ratios])
    frames = memory["frames"]
    growth = (memory["after"] - memory["before"]) / frames
    whole = memory["after"] / frames
    at_load = (memory["after_load"] - memory["before"]) / frames
    worst = max((float(cell) for row in rows for cell in row[1 + len(sizes) :]), default=1.0)
    return "\n".join([
        "# Scale benchmark",
        "",
        f"`python benchmarks/bench_scale.py {' '.join(sys.argv[1:])}`, {info['date']}, commit {commit()}. "
        f"Generated 31-joint CMU-style BVHs (as in `bench_load.py`) of {', '.join(f'{n:,}' for n in sizes)} frames; "
        f"{args.runs} rounds of each size, each round a fresh process (one warm-up round on {WARM_UP_FRAMES:,} frames, "
        "then one on the take), the sizes in turn round after round so that a drift of the machine's speed falls on "
        "all of them alike; a round loads the take and runs every step on that motion in the order of the table "
        "(`motion.orientations` last, so no step before finds them computed). Microseconds per frame: "
        "the median over the rounds, the spread (min-max) in brackets; the last columns are the "
        f"median's ratio to its value at {base:,} frames (1.00: linear; the goal is at most 1.2).",
        "",
        *markdown_table(header, rows),
        "",
        f"- Largest ratio to {base:,} frames: {worst:.2f} "
        f"({'within' if worst <= 1.2 else 'OVER'} the goal of 1.2).",
        "",
        "Where the time goes: the CPU time of the thread that runs the steps, in user mode (the computing) and, "
        "in brackets, in system mode (the kernel: chiefly handing out fresh pages of memory, zeroed, on first touch), "
        "medians in microseconds per frame over the same rounds; the last columns are the user time's ratio to its "
        f"value at {base:,} frames. Helper threads (OpenBLAS's, in `simplify`) are not counted; the kernel counts CPU "
        "time in ticks of a few milliseconds, so a step of under 0.1 s is coarse here.",
        "",
        *markdown_table(cpu_header, cpu_rows),
        "",
        f"- Peak memory, {frames:,} frames, load + feature table + robust keyframes in a fresh process: "
        f"{growth:,.0f} bytes per frame over the process after its imports and a warm-up ({whole:,.0f} for the whole process; "
        f"load alone {at_load:,.0f}); the goal is at most 2,500. The data themselves (channels and positions as "
        f"float64) are {DATA_BYTES_PER_FRAME:,} bytes per frame.",
        f"- Load average (1, 5, 15 min) at the start {loads[0][0]:.2f}, {loads[0][1]:.2f}, {loads[0][2]:.2f}; "
        f"at the end {loads[1][0]:.2f}, {loads[1][1]:.2f}, {loads[1][2]:.2f} ({info['cores']} cores).",
        f"- {info['cpu']} ({info['simd']}), {info['cores']} cores, {info['ram_gib']:.1f} GiB RAM; {info['os']}; "
        f"Python {info['python']}, numpy {info['numpy']}, scipy {info['scipy']}.",
        "",
    ])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sizes", default=",".join(map(str, SIZES)), help="frame counts, comma separated")
    parser.add_argument("--runs", type=int, default=5, help="timed rounds per size (at least 5 for RESULTS.md)")
    parser.add_argument("--bvh-dir", help="keep the generated takes here and reuse them (default: a temporary folder)")
    parser.add_argument("--write-results", action="store_true", help="write the section of benchmarks/RESULTS.md")
    parser.add_argument("--measure", nargs=2, metavar=("BVH", "WARM_UP"), help=argparse.SUPPRESS)
    parser.add_argument("--peak", nargs=2, metavar=("BVH", "WARM_UP"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.measure:
        path, warm_up = args.measure
        print(json.dumps(measure(Path(path), Path(warm_up))))
        return
    if args.peak:
        print(json.dumps(peak(Path(args.peak[0]), Path(args.peak[1]))))
        return

    sizes = sorted(int(size) for size in args.sizes.split(","))
    start_load = os.getloadavg()
    with tempfile.TemporaryDirectory(prefix="bench_scale_") as temporary:
        folder = Path(args.bvh_dir or temporary)
        folder.mkdir(parents=True, exist_ok=True)
        warm_up = bvh_file(folder, WARM_UP_FRAMES)
        paths = {size: bvh_file(folder, size) for size in sizes}
        times: dict[int, dict] = {size: {step: {clock: [] for clock in CLOCKS} for step in STEPS} for size in sizes}
        for run in range(args.runs):  # the sizes in turn, round after round: a drift of the machine falls on all alike
            for size in sizes:
                print(f"round {run + 1} of {args.runs}, {size:,} frames ...", file=sys.stderr, flush=True)
                seconds = in_subprocess("--measure", str(paths[size]), str(warm_up))
                print(json.dumps({"frames": size, "seconds": seconds}), file=sys.stderr, flush=True)  # kept if a later one fails
                for step in STEPS:
                    for clock in CLOCKS:
                        times[size][step][clock].append(seconds[step][clock])
        print(f"peak memory at {sizes[-1]:,} frames ...", file=sys.stderr, flush=True)
        memory = in_subprocess("--peak", str(bvh_file(folder, sizes[-1])), str(warm_up))
    text = report(times, memory, args, (start_load, os.getloadavg()), machine())
    print(text)
    if args.write_results:
        write_section(text)


if __name__ == "__main__":
    main()
