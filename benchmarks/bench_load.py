"""Load benchmark: a BVH file to every joint's global position, motionscope against other libraries.

A 10,000-frame, 31-joint CMU-style BVH (root ``Xposition Yposition Zposition Zrotation Yrotation
Xrotation``, the 30 other joints ``Zrotation Xrotation Yrotation``, 7 end sites, 120 fps,
values printed with 4 decimals) is generated into a temporary folder from a fixed seed, then
each library runs in a fresh subprocess of its own:

* import the library, note the peak RSS, do one warm-up load (parse + positions), note the peak
  RSS again: the difference is the library's peak memory for one load;
* time ``--runs`` loads, each as (a) parse and (b) global positions of every joint over every
  frame, and report the medians.

motionscope's (a) is its BVH reader and (b) its forward kinematics; its (a)+(b) is
``motionscope.load`` timed on its own, so it also pays for what load infers (up axis, units,
body roles, height). For the others (a)+(b) is the sum of the two steps in the same run.

bvhio builds one Python object per joint per frame and is far slower, so it runs on the first
``--bvhio-frames`` frames of the same motion and its times are scaled linearly to the full
length (its memory is not scaled: it is the one measured on the shorter file).

Positions are compared in the file's own frame and units, joints matched by name (end sites
by their parent's name), against pybvh.

    python benchmarks/bench_load.py [--write-results]
"""

from __future__ import annotations

import argparse
import datetime
import gc
import importlib.metadata
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).with_name("RESULTS.md")
LIBRARIES = ("motionscope", "pybvh", "bvhio")
REFERENCE = "pybvh"
FPS = 120
SEED = 2024
TOLERANCE = 1e-9

ROOT_CHANNELS = "Xposition Yposition Zposition Zrotation Yrotation Xrotation"
JOINT_CHANNELS = "Zrotation Xrotation Yrotation"


# ---------------------------------------------------------------- the generated recording
# A node is (name, offset, children); an end site has no name.


def end_site(offset: tuple[float, float, float]) -> tuple:
    return (None, offset, [])


def chain(links: list[tuple[str, tuple[float, float, float]]], children: list[tuple]) -> tuple:
    """Joints ``links`` each the parent of the next, the last one the parent of ``children``."""
    for name, offset in reversed(links):
        children = [(name, offset, children)]
    return children[0]


def leg(side: str, x: float) -> tuple:
    return chain(
        [
            (f"{side[0]}HipJoint", (0.0, 0.0, 0.0)),
            (f"{side}UpLeg", (1.4 * x, -1.8, 0.8)),
            (f"{side}Leg", (2.5 * x, -6.8, 0.0)),
            (f"{side}Foot", (2.5 * x, -7.0, 0.0)),
            (f"{side}ToeBase", (0.2 * x, -0.4, 2.3)),
        ],
        [end_site((0.0, 0.0, 1.2))],
    )


def arm(side: str, x: float) -> tuple:
    fingers = chain(
        [(f"{side}FingerBase", (0.0, 0.0, 0.0)), (f"{side[0]}Fingers", (0.7 * x, 0.0, 0.0))],
        [end_site((0.6 * x, 0.0, 0.0))],
    )
    thumb = chain([(f"{side[0]}Thumb", (0.0, 0.0, 0.0))], [end_site((0.5 * x, 0.0, 0.5))])
    return chain(
        [
            (f"{side}Shoulder", (0.2 * x, 1.0, 0.1)),
            (f"{side}Arm", (3.0 * x, 0.0, 0.0)),
            (f"{side}ForeArm", (5.0 * x, 0.0, 0.0)),
            (f"{side}Hand", (3.3 * x, 0.0, 0.0)),
        ],
        [fingers, thumb],
    )


def cmu_skeleton() -> tuple:
    """The CMU (cgspeed) hierarchy: 31 joints and 7 end sites, offsets in CMU-like units."""
    head = chain(
        [("Neck", (0.0, 1.7, -0.1)), ("Neck1", (0.0, 1.6, 0.1)), ("Head", (0.0, 1.6, 0.1))],
        [end_site((0.0, 1.6, 0.0))],
    )
    spine = chain(
        [("LowerBack", (0.0, 0.1, -0.1)), ("Spine", (0.0, 2.0, 0.1)), ("Spine1", (0.0, 2.0, 0.1))],
        [head, arm("Left", 1.0), arm("Right", -1.0)],
    )
    return ("Hips", (0.0, 0.0, 0.0), [leg("Left", 1.0), leg("Right", -1.0), spine])


def hierarchy_lines(node: tuple, depth: int = 0) -> list[str]:
    name, offset, children = node
    pad = "\t" * depth
    if name is None:
        head = [f"{pad}End Site"]
    elif depth == 0:
        head = [f"{pad}ROOT {name}"]
    else:
        head = [f"{pad}JOINT {name}"]
    lines = head + [f"{pad}{{", f"{pad}\tOFFSET {offset[0]:.5f} {offset[1]:.5f} {offset[2]:.5f}"]
    if name is not None:
        channels = ROOT_CHANNELS if depth == 0 else JOINT_CHANNELS
        lines.append(f"{pad}\tCHANNELS {len(channels.split())} {channels}")
    for child in children:
        lines += hierarchy_lines(child, depth + 1)
    return lines + [f"{pad}}}"]


def count_joints(node: tuple) -> int:
    name, _, children = node
    return (name is not None) + sum(count_joints(child) for child in children)


def smooth_curves(rng: np.random.Generator, times: np.ndarray, n: int, amplitude: float) -> np.ndarray:
    """``(F, n)`` sums of three sinusoids (0.1-1.5 Hz) around a random rest value."""
    frequency = rng.uniform(0.1, 1.5, (3, n))
    phase = rng.uniform(0.0, 2 * np.pi, (3, n))
    weight = rng.uniform(0.2, 1.0, (3, n)) * amplitude / 3
    waves = weight * np.sin(2 * np.pi * frequency * times[:, None, None] + phase)
    return rng.uniform(-amplitude, amplitude, n) / 2 + waves.sum(axis=1)


def write_cmu_bvh(path: Path, frames: int, seed: int = SEED) -> None:
    """A CMU-style BVH with smooth, seeded motion (a shorter file is a prefix of a longer one)."""
    skeleton = cmu_skeleton()
    rng = np.random.default_rng(seed)
    times = np.arange(frames) / FPS
    root_position = smooth_curves(rng, times, 3, 20.0)
    root_position[:, 1] = 17.0 + root_position[:, 1] / 20  # hips bob about 1 unit
    root_rotation = smooth_curves(rng, times, 3, 60.0)
    joint_rotations = smooth_curves(rng, times, 3 * (count_joints(skeleton) - 1), 40.0)
    values = np.hstack([root_position, root_rotation, joint_rotations])
    with path.open("w") as out:
        out.write("\n".join(["HIERARCHY", *hierarchy_lines(skeleton), "MOTION"]) + "\n")
        out.write(f"Frames: {frames}\nFrame Time: {1 / FPS:.7f}\n")
        np.savetxt(out, values, fmt="%.4f")


# ---------------------------------------------------------------- the libraries
# Each library: parse(path), positions(parsed), and source_positions(path) -> (names, (F, N, 3))
# in the file's frame and units, for the comparison (untimed). End sites are named
# "<parent> end" so that libraries that name them differently can be matched.


def motionscope_parse(path: str):
    from motionscope.io.bvh import read_bvh

    return read_bvh(path)


def motionscope_positions(raw) -> np.ndarray:
    from motionscope.kinematics import forward_kinematics

    return forward_kinematics(raw.skeleton, raw.channel_values)[0]


def motionscope_load(path: str):
    import motionscope

    return motionscope.load(path).positions


def motionscope_source_positions(path: str) -> tuple[list[str], np.ndarray, dict]:
    """Positions in the file's frame, from ``motion.positions`` undone to the file's frame.

    The canonical frame is the file's up to a rotation, a scale and a shift; they are fitted by
    least squares on forward kinematics of the file's channels, and what the fit leaves over
    is reported, so the comparison covers what ``load`` returns.
    """
    import motionscope

    motion = motionscope.load(path)
    skeleton = motion.skeleton
    source = motionscope_positions(motionscope_parse(path))
    canonical = motion.positions.reshape(-1, 3)
    design = np.hstack([source.reshape(-1, 3), np.ones((len(canonical), 1))])
    transform = np.linalg.lstsq(design, canonical, rcond=None)[0]
    linear, shift = transform[:3], transform[3]
    scale = float(np.cbrt(abs(np.linalg.det(linear))))
    undone = ((canonical - shift) @ np.linalg.inv(linear)).reshape(source.shape)
    fit = {
        "canonical_from_source": np.round(linear / scale, 12).tolist(),
        "metres_per_unit_fitted": scale,
        "metres_per_unit_reported": motion.source.metres_per_unit,
        "shift_m": shift.tolist(),
        "canonical_vs_fk_max_abs": float(np.abs(undone - source).max()),
    }
    names = [
        f"{skeleton.names[skeleton.parents[j]]} end" if skeleton.end_sites[j] else skeleton.names[j]
        for j in range(skeleton.n_joints)
    ]
    return names, undone, fit


def pybvh_parse(path: str):
    import pybvh

    return pybvh.read_bvh_file(path)


def pybvh_positions(bvh) -> np.ndarray:
    return bvh.node_positions()


def pybvh_source_positions(path: str) -> tuple[list[str], np.ndarray, dict]:
    bvh = pybvh_parse(path)
    names = [f"{node.parent.name} end" if node.is_end_site() else node.name for node in bvh.nodes]
    return names, pybvh_positions(bvh), {}


def bvhio_parse(path: str):
    import bvhio

    return bvhio.readAsHierarchy(path)


def bvhio_positions(root) -> np.ndarray:
    """bvhio poses one frame at a time; it has no end sites (they are not joints there)."""
    joints = [joint for joint, _, _ in root.layout()]
    frames = root.getKeyframeRange()[1] + 1
    positions = np.empty((frames, len(joints), 3))
    for frame in range(frames):
        root.loadPose(frame)
        positions[frame] = [tuple(joint.PositionWorld) for joint in joints]
    return positions


def bvhio_source_positions(path: str) -> tuple[list[str], np.ndarray, dict]:
    root = bvhio_parse(path)
    return [joint.Name for joint, _, _ in root.layout()], bvhio_positions(root), {}


STEPS = {
    "motionscope": (motionscope_parse, motionscope_positions, motionscope_source_positions),
    "pybvh": (pybvh_parse, pybvh_positions, pybvh_source_positions),
    "bvhio": (bvhio_parse, bvhio_positions, bvhio_source_positions),
}


# ---------------------------------------------------------------- one library, in its own process


def peak_rss_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # Linux: KiB


def timed(function, *args) -> tuple[object, float]:
    start = time.perf_counter()
    result = function(*args)
    return result, time.perf_counter() - start


def measure(library: str, path: str, runs: int, positions_out: str) -> dict:
    """Peak memory of one load, then medians of ``runs`` timed loads (fresh process)."""
    parse, positions, source_positions = STEPS[library]
    __import__(library)
    rss_after_import = peak_rss_mib()
    positions(parse(path))  # warm-up, and the memory measurement
    rss_after_load = peak_rss_mib()
    gc.collect()

    times: dict[str, list[float]] = {"parse": [], "positions": [], "total": []}
    for _ in range(runs):
        parsed, parse_s = timed(parse, path)
        result, positions_s = timed(positions, parsed)
        del parsed, result
        if library == "motionscope":
            result, total_s = timed(motionscope_load, path)
            del result
        else:
            total_s = parse_s + positions_s
        gc.collect()
        times["parse"].append(parse_s)
        times["positions"].append(positions_s)
        times["total"].append(total_s)

    names, source, fit = source_positions(path)
    np.savez(positions_out, names=np.array(names), positions=source)
    return {
        "library": library,
        "version": importlib.metadata.version(library),
        "frames": int(source.shape[0]),
        "nodes": int(source.shape[1]),
        "runs": runs,
        "median_s": {step: statistics.median(values) for step, values in times.items()},
        "min_s": {step: min(values) for step, values in times.items()},
        "rss_after_import_mib": rss_after_import,
        "peak_rss_mib": rss_after_load,
        "load_peak_mib": rss_after_load - rss_after_import,
        "fit": fit,
    }


def run_in_subprocess(library: str, path: Path, runs: int, positions_out: Path) -> dict:
    command = [sys.executable, __file__, "--measure", library, "--bvh", str(path),
               "--runs", str(runs), "--positions-out", str(positions_out)]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{library} failed:\n{done.stderr}")
    return json.loads(done.stdout.splitlines()[-1])


# ---------------------------------------------------------------- comparing and reporting


def max_difference(reference: Path, other: Path, frames: int) -> tuple[float, int, int]:
    """Max abs position difference over joints matched by name, the first ``frames`` frames."""
    ref, oth = np.load(reference), np.load(other)
    ref_index = {name: i for i, name in enumerate(ref["names"].tolist())}
    pairs = [(ref_index[name], j) for j, name in enumerate(oth["names"].tolist()) if name in ref_index]
    ref_cols, oth_cols = (list(c) for c in zip(*pairs))
    diff = ref["positions"][:frames, ref_cols] - oth["positions"][:frames, oth_cols]
    return float(np.abs(diff).max()), len(pairs), len(ref_index)


def machine() -> dict:
    cpu = next(
        (line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
         if line.startswith("model name")),
        platform.processor(),
    )
    memory_kib = next(
        int(line.split()[1]) for line in Path("/proc/meminfo").read_text().splitlines()
        if line.startswith("MemTotal")
    )
    os_name = platform.platform()
    release = Path("/etc/os-release")
    if release.exists():
        fields = dict(line.split("=", 1) for line in release.read_text().splitlines() if "=" in line)
        os_name = f"{fields.get('PRETTY_NAME', '').strip(chr(34))}, Linux {platform.release()}"
    import scipy

    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "ram_gib": memory_kib / 2**20,
        "os": os_name,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "openblas_coretype": os.environ.get("OPENBLAS_CORETYPE", "unset"),
        "date": datetime.date.today().isoformat(),
    }


def report(results: dict[str, dict], differences: dict[str, tuple], args, info: dict) -> str:
    base = results["motionscope"]["median_s"]
    lines = [
        f"| library | version | frames run | parse (s) | positions (s) | parse + positions (s) "
        f"| x motionscope | peak RSS of one load (MiB) | max abs diff vs {REFERENCE} |",
        "|---|---|---:|---:|---:|---:|---:|---:|---|",
    ]
    for library, result in results.items():
        scale = args.frames / result["frames"]
        median = {step: seconds * scale for step, seconds in result["median_s"].items()}
        frames_run = f"{result['frames']:,}" + (f" (x{scale:g})" if scale != 1 else "")
        if library == REFERENCE:
            diff = "reference"
        else:
            value, matched, total = differences[library]
            diff = f"{value:.1e} ({matched}/{total} nodes)"
        lines.append(
            f"| {library} | {result['version']} | {frames_run} | {median['parse']:.3f} "
            f"| {median['positions']:.3f} | {median['total']:.3f} | {median['total'] / base['total']:.1f} "
            f"| {result['load_peak_mib']:.0f} (process {result['peak_rss_mib']:.0f}) | {diff} |"
        )
    ratio = results[REFERENCE]["median_s"]["total"] / base["total"]
    verdict = "met" if ratio >= 3 else "NOT met"
    diff = differences["motionscope"][0]
    fit = results["motionscope"]["fit"]
    inferred = base["total"] - base["parse"] - base["positions"]
    return "\n".join(
        [
            "# Load benchmark",
            "",
            f"`python benchmarks/bench_load.py --write-results` ({info['date']}): a generated "
            f"{args.frames:,}-frame, 31-joint (+7 end sites) CMU-style BVH (root ZYX, joints ZXY, "
            f"{FPS} fps, seed {SEED}), median of {args.runs} runs after one warm-up, each library "
            "in a fresh process.",
            "",
            *lines,
            "",
            f"- **Goal (>= 3x faster than pybvh for parse + positions): {verdict}, {ratio:.1f}x.**",
            f"- motionscope's parse + positions is `motionscope.load` end to end; its parse is "
            f"`read_bvh`, its positions `forward_kinematics`, so load spends {inferred:.3f} s "
            "on the rest (frame, units, roles, height).",
            f"- Positions vs pybvh, file frame and units: max abs difference {diff:.1e} "
            f"({'within' if diff <= TOLERANCE else 'OUTSIDE'} {TOLERANCE:g}). motionscope's "
            "`motion.positions` are undone to the file frame by a least-squares fit "
            f"(rotation {fit['canonical_from_source']}, "
            f"{fit['metres_per_unit_fitted']:.6g} m per unit, load reports "
            f"{fit['metres_per_unit_reported']:.6g}); the fit's residual against forward "
            f"kinematics is {fit['canonical_vs_fk_max_abs']:.1e}.",
            "- bvhio poses one frame at a time in Python on float32 (glm) vectors, so it runs on "
            f"the first {args.bvhio_frames:,} frames and its times are scaled by "
            f"{args.frames / args.bvhio_frames:g}; its memory is that of the shorter file. It has "
            "no end sites, so only the 31 joints are compared.",
            "- Peak memory: `ru_maxrss` after one load minus after importing the library, in the "
            "library's own process (process total in brackets).",
            "",
            "## Machine",
            "",
            f"- CPU: {info['cpu']}, {info['cores']} cores; RAM {info['ram_gib']:.1f} GiB; {info['os']}",
            f"- Python {info['python']}, numpy {info['numpy']}, scipy {info['scipy']}",
            f"- OPENBLAS_CORETYPE: {info['openblas_coretype']}",
            "",
        ]
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=10_000)
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--bvhio-frames", type=int, default=1_000)
    parser.add_argument("--write-results", action="store_true", help=f"write {RESULTS.name}")
    parser.add_argument("--measure", choices=LIBRARIES, help=argparse.SUPPRESS)
    parser.add_argument("--bvh", help=argparse.SUPPRESS)
    parser.add_argument("--positions-out", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.measure:
        print(json.dumps(measure(args.measure, args.bvh, args.runs, args.positions_out)))
        return

    with tempfile.TemporaryDirectory(prefix="bench_load_") as folder:
        folder = Path(folder)
        full, short = folder / "cmu_full.bvh", folder / "cmu_short.bvh"
        write_cmu_bvh(full, args.frames)
        write_cmu_bvh(short, args.bvhio_frames)
        results = {}
        for library in LIBRARIES:
            path = short if library == "bvhio" else full
            print(f"{library} ...", file=sys.stderr, flush=True)
            results[library] = run_in_subprocess(library, path, args.runs, folder / f"{library}.npz")
        differences = {
            library: max_difference(folder / f"{REFERENCE}.npz", folder / f"{library}.npz",
                                    results[library]["frames"])
            for library in LIBRARIES if library != REFERENCE
        }
    text = report(results, differences, args, machine())
    print(text)
    if args.write_results:
        RESULTS.write_text(text)


if __name__ == "__main__":
    main()
