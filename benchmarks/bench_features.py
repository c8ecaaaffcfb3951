"""Features cost against loading: every feature of a 10,000-frame, 31-joint take.

Generates the same CMU-style BVH as ``bench_load.py`` and times, in one run, motionscope's
load, each feature group and the whole feature table (medians of several runs after a
warm-up), and pybvh's load as the outside reference. The issue's goal: all features cost less
than loading.
"""

from __future__ import annotations

import argparse
import copy
import importlib.metadata
import sys
import tempfile
from pathlib import Path

from bench_load import machine, write_cmu_bvh
from results import commit, write_section
from timing import add_runs_option, goal, load_average, load_note, spread_time

import motionscope
from motionscope.features.angles import bone_angle_rates
from motionscope.features.directions import angular_speed, body_front, hand_direction
from motionscope.features.facing import face_front
from motionscope.features.speed import hand_speed
from motionscope.features.symmetry import frontal_plane
from motionscope.features.table import feature_table
from motionscope.motion import Motion


def unremembered(motion: Motion) -> Motion:
    """``motion`` with its orientation chains but nothing ``Motion.derived`` keeps (the body
    front, the pose speed): each step computes what it computes once per take."""
    copied = copy.copy(motion)
    copied.__dict__.pop("_derived", None)
    return copied


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=10_000)
    add_runs_option(parser)
    parser.add_argument("--write-results", action="store_true", help="add the table to benchmarks/RESULTS.md")
    args = parser.parse_args()
    start_load = load_average()
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "bench.bvh"
        write_cmu_bvh(path, args.frames)
        motion = motionscope.load(path)

        import pybvh

        steps = {
            "motionscope load (parse + positions)": lambda _: motionscope.load(path),
            "pybvh load (parse + positions)": lambda _: pybvh.read_bvh_file(str(path)).node_positions(),
            "hand directions + angular speed": lambda m: [angular_speed(hand_direction(m, s), m.fps) for s in ("left", "right")],
            "body front": body_front,
            "facing normalization": face_front,
            "frontal plane + symmetry measures": frontal_plane,
            "bone angles + velocity + acceleration": bone_angle_rates,
            "hand speeds": lambda m: [hand_speed(m, s) for s in ("left", "right")],
        }
        times = {name: spread_time(step, args.runs, lambda: unremembered(motion)) for name, step in steps.items()}
        # orientations are computed on first use, so time them on motions loaded untimed
        fresh = lambda: motionscope.load(path)  # noqa: E731  (loaded untimed, nothing cached yet)
        times["all joints' orientations (first use)"] = spread_time(lambda m: m.orientations, args.runs, fresh)
        times["whole feature table"] = spread_time(feature_table, args.runs, fresh)
        load = times["motionscope load (parse + positions)"]
        note = load_note(start_load)

    info = machine()
    lines = [
        "# Features benchmark",
        "",
        f"`python benchmarks/bench_features.py {' '.join(sys.argv[1:])}`, {info['date']}, commit {commit()}: a generated "
        f"{args.frames:,}-frame, 31-joint CMU-style BVH (as in `bench_load.py`); medians of "
        f"{args.runs} runs after a warm-up, in one process, with their spread in brackets (min-max); "
        "ratio = time / motionscope's load (its spread: the step's fastest run over load's slowest, and back). "
        + note,
        "",
        "| step | seconds | / load |",
        "|---|---:|---:|",
        *[f"| {name} | {seconds:.3f} | {seconds.over(load):.2f} |" for name, seconds in times.items()],
        "",
        f"- **Goal, all features cost less than loading: "
        f"{goal(times['whole feature table'].over(load), 1.0)}** "
        f"({times['whole feature table'].over(load):.2f} x load). The feature steps above it are timed "
        "on a motion whose orientations are already computed; the whole table on a fresh one, "
        "so it includes the orientations it needs (the arms' and the waist's chains).",
        f"- motionscope {importlib.metadata.version('motionscope')}, pybvh {importlib.metadata.version('pybvh')}; "
        f"Python {info['python']}, numpy {info['numpy']}, scipy {info['scipy']}, pyarrow {info['pyarrow']}.",
        f"- {info['cpu']} ({info['simd']}), {info['cores']} cores, {info['ram_gib']:.1f} GiB RAM; {info['os']}.",
        "",
    ]
    text = "\n".join(lines)
    print(text)
    if args.write_results:
        write_section(text)


if __name__ == "__main__":
    main()
