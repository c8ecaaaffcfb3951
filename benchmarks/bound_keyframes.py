"""Keyframes, the best possible: the least reconstruction error any K keyframes can reach.

The issue's goal for ``simplify`` is a median reconstruction error at most 0.6x uniform
sampling's at K = 10 % of the frames. This computes, on the Bandai-2 ``*_normal_001`` takes
of at most ``MAX_FRAMES`` frames (9 of the 10, all in the reconstruction measure of
``bench_keyframes.py``), the exact minimum of ``evaluate.reconstruction_error``'s mean over
every choice of K = round(0.1 F) keyframes, the first and the last frame among them: no
method can do better there. It takes about 2.5 minutes on one core.

It is exact because ``evaluate.reconstruct`` rebuilds a frame from the two keys around it
alone (translations lerp, local rotations slerp, forward kinematics): the error of frames
a+1..b depends only on keys a and b. ``segment_costs`` rebuilds, for every pair a < b, the
frames a+1..b (b itself, a key, is rebuilt exactly, to rounding) and sums their mean joint
error; with frame 0's, each frame is counted once, so a key set's total cost over F is the
mean over every frame and joint, the quantity ``reconstruction_error`` reports. A dynamic
programme over the number of keys (``optimal_keys``) then finds the key set of least total.
Both are checked on every take: the rebuild against ``evaluate.reconstruct`` (uniform keys,
to ``TOLERANCE_M``) and the optimum's mean against ``reconstruction_error`` of its keys.

Data: ``$MOTIONSCOPE_DATA`` or ``../shared/data`` beside the repository, read in place.

    python benchmarks/bound_keyframes.py [--write-results]
"""

from __future__ import annotations

import argparse
import importlib.metadata
import sys
import time
from dataclasses import dataclass
from itertools import pairwise

import numpy as np
from bench_keyframes import DATA, GOAL_RATE, GOAL_RATIO, commit
from bench_load import machine
from results import RESULTS, write_section
from scipy.spatial.transform import Rotation

import motionscope
from motionscope.keyframes.evaluate import (
    _global_positions,
    reconstruct,
    reconstruction_error,
    uniform_frames,
)
from motionscope.keyframes.simplify import simplify_keyframes
from motionscope.kinematics import local_rotations, local_translations
from motionscope.motion import Motion

SECTION = "# Keyframes: the best possible"
MAX_FRAMES = 250  # the cost of a take grows as F^3 (every segment, every frame in it)
TOLERANCE_M = 1e-9


def segment_frames(start: int, n_frames: int) -> tuple[np.ndarray, np.ndarray]:
    """Every segment from key ``start`` to a later key ``end``, frame by frame: ``(P,)`` end
    keys and ``(P,)`` frames, the frames ``start + 1 .. end`` of each end in turn."""
    ends = np.arange(start + 1, n_frames)
    end_of_frame = np.repeat(ends, ends - start)
    first_of_end = np.cumsum(ends - start) - (ends - start)
    frames = start + 1 + np.arange(len(end_of_frame)) - np.repeat(first_of_end, ends - start)
    return end_of_frame, frames


@dataclass(frozen=True)
class KeyPoses:
    """Every frame of a take as a potential key: its ``(F, J, 3)`` local translations (metres)
    and the local rotations of its ``rotated`` joints, ``(F * R)`` ``Rotation``, frame-major."""

    translations: np.ndarray
    rotated: np.ndarray
    rotations: Rotation

    @classmethod
    def of(cls, motion: Motion) -> KeyPoses:
        skeleton = motion.skeleton
        rotated = np.flatnonzero([bool(order) for order in skeleton.rotation_orders])
        matrices = local_rotations(skeleton, motion.channel_values)[:, rotated]
        translations = local_translations(skeleton, motion.channel_values) * motion.source.metres_per_unit
        return cls(translations, rotated, Rotation.from_matrix(matrices.reshape(-1, 3, 3)))

    def rotation(self, frames: np.ndarray) -> Rotation:
        """``(P * R)`` the rotated joints' rotations at ``(P,)`` key frames, frame-major."""
        return self.rotations[(frames[:, None] * len(self.rotated) + np.arange(len(self.rotated))).ravel()]


def rebuilt_from(motion: Motion, poses: KeyPoses, start: int, ends: np.ndarray, frames: np.ndarray) -> np.ndarray:
    """``(P, J, 3)`` joint positions (metres) of ``frames`` rebuilt between key ``start`` and
    keys ``ends``, as ``evaluate.reconstruct`` does: local translations lerp, local rotations
    of the rotated joints slerp (as scipy's ``Slerp``: ``R_a * exp(t * log(R_a^-1 R_b))``), FK."""
    skeleton = motion.skeleton
    fraction = (frames - start) / (ends - start)  # (P,)
    starts = np.full(len(frames), start)
    at, to = poses.translations[start], poses.translations[ends]
    translations = at + fraction[:, None, None] * (to - at)
    at_start = poses.rotation(starts)
    turn = (at_start.inv() * poses.rotation(ends)).as_rotvec()
    slerped = at_start * Rotation.from_rotvec(turn * np.repeat(fraction, len(poses.rotated))[:, None])
    rotations = np.broadcast_to(np.eye(3), (skeleton.n_joints, len(frames), 3, 3)).copy()
    rotations[poses.rotated] = slerped.as_matrix().reshape(len(frames), len(poses.rotated), 3, 3).swapaxes(0, 1)
    return _global_positions(skeleton, rotations, translations.swapaxes(0, 1), motion.to_canonical)


def frame_errors_cm(motion: Motion, rebuilt: np.ndarray, frames: np.ndarray) -> np.ndarray:
    """``(P,)`` each rebuilt frame's mean joint distance from the take, cm."""
    return 100 * np.linalg.norm(rebuilt - motion.positions[frames], axis=-1).mean(axis=1)


def segment_costs(motion: Motion) -> np.ndarray:
    """``(F, F)`` cost[a, b]: the summed mean joint error (cm) of frames a+1..b rebuilt between
    keys a and b; infinite unless a < b."""
    n_frames, poses = motion.frames, KeyPoses.of(motion)
    cost = np.full((n_frames, n_frames), np.inf)
    for start in range(n_frames - 1):
        ends, frames = segment_frames(start, n_frames)
        errors = frame_errors_cm(motion, rebuilt_from(motion, poses, start, ends, frames), frames)
        cost[start, start + 1:] = np.bincount(ends - start - 1, weights=errors)
    return cost


def optimal_keys(cost: np.ndarray, first_error: float, count: int) -> tuple[float, np.ndarray]:
    """The least total error over ``count`` keys, the first and the last frame among them, and
    those keys: ``best[k][b] = min_a best[k-1][a] + cost[a, b]``, the k-th key at frame b."""
    n_frames = len(cost)
    best = np.full(n_frames, np.inf)
    best[0] = first_error  # frame 0, a key, rebuilt as itself
    previous = []
    for _ in range(count - 1):
        totals = best[:, None] + cost
        previous.append(totals.argmin(axis=0))
        best = totals.min(axis=0)
    keys = [n_frames - 1]
    for before in reversed(previous):
        keys.append(int(before[keys[-1]]))
    return float(best[-1]), np.array(keys[::-1])


def rebuild_gap_m(motion: Motion, keys: np.ndarray) -> float:
    """The largest distance (metres) between ``evaluate.reconstruct`` from ``keys`` and the
    segment rebuild of the same frames, key by key."""
    rebuilt, poses = reconstruct(motion, keys), KeyPoses.of(motion)
    gap = 0.0
    for start, end in pairwise(keys):
        frames = np.arange(start + 1, end + 1)
        ours = rebuilt_from(motion, poses, start, np.full(len(frames), end), frames)
        gap = max(gap, float(np.abs(ours - rebuilt[frames]).max()))
    return gap


@dataclass(frozen=True)
class Bound:
    take: str
    frames: int
    keys: int
    optimal_cm: float
    uniform_cm: float
    simplify_cm: float
    gap_m: float
    seconds: float

    @property
    def optimal_ratio(self) -> float:
        return self.optimal_cm / self.uniform_cm

    @property
    def simplify_ratio(self) -> float:
        return self.simplify_cm / self.uniform_cm


def bound(motion: Motion, take: str) -> Bound:
    """The optimum at ``GOAL_RATE`` on one take, beside uniform sampling and ``simplify``."""
    began = time.perf_counter()
    count = round(GOAL_RATE * motion.frames)
    uniform = uniform_frames(motion.frames, count)
    gap = rebuild_gap_m(motion, uniform)
    if gap > TOLERANCE_M:
        raise AssertionError(f"{take}: segment rebuild {gap:.1e} m from evaluate.reconstruct")
    first = np.zeros(1, dtype=np.intp)
    first_error = frame_errors_cm(motion, rebuilt_from(motion, KeyPoses.of(motion), 0, first + 1, first), first)[0]
    total, keys = optimal_keys(segment_costs(motion), first_error, count)
    optimal_cm = total / motion.frames
    checked = reconstruction_error(motion, keys)["mean_cm"]
    if not np.isclose(optimal_cm, checked, rtol=1e-9, atol=1e-12):
        raise AssertionError(f"{take}: optimum {optimal_cm} cm, reconstruction_error of its keys {checked} cm")
    return Bound(
        take, motion.frames, count, optimal_cm,
        reconstruction_error(motion, uniform)["mean_cm"],
        reconstruction_error(motion, simplify_keyframes(motion, count=count).frames)["mean_cm"],
        gap, time.perf_counter() - began,
    )


def short_takes() -> list[tuple[str, Motion]]:
    """The Bandai-2 ``*_normal_001`` takes of at most ``MAX_FRAMES`` frames, by name."""
    takes = [(path.stem, motionscope.load(path)) for path in sorted((DATA / "bvh/bandai-2").glob("*_normal_001.bvh"))]
    return [(take, motion) for take, motion in takes if motion.frames <= MAX_FRAMES]


def median(values) -> float:
    return float(np.median(list(values)))


def verdict(bounds: list[Bound]) -> str:
    """Whether the optimum meets the goal by its measure (the ratio of the medians), and how
    much that hangs on the median take."""
    best = median(b.optimal_cm for b in bounds) / median(b.uniform_cm for b in bounds)
    simplify = median(b.simplify_cm for b in bounds) / median(b.uniform_cm for b in bounds)
    within = sum(b.optimal_ratio <= GOAL_RATIO for b in bounds)
    answer = "reachable" if best <= GOAL_RATIO else "NOT reachable"
    return (
        f"**Goal, a median error at most {GOAL_RATIO}x uniform sampling's at {GOAL_RATE:.0%}: {answer} on "
        f"these takes by the best possible keyframes, {best:.2f}x** (ratio of medians); simplify reaches "
        f"{simplify:.2f}x. Per take the optimum is {median(b.optimal_ratio for b in bounds):.2f}x uniform's "
        f"(median ratio; simplify {median(b.simplify_ratio for b in bounds):.2f}); on {within} of "
        f"{len(bounds)} takes alone is it at or below {GOAL_RATIO}x. The ratio of medians sets the "
        "median take of one column against that of the other, so a method meets the goal only if it "
        "comes that close to the optimum on the takes that set the medians."
    )


def report(bounds: list[Bound], info: dict, seconds: float) -> list[str]:
    optimal_median = median(b.optimal_cm for b in bounds)
    uniform_median = median(b.uniform_cm for b in bounds)
    simplify_median = median(b.simplify_cm for b in bounds)
    rows = [
        f"| {b.take} | {b.frames} | {b.keys} | {b.optimal_cm:.3f} | {b.uniform_cm:.3f} | {b.simplify_cm:.3f} "
        f"| {b.optimal_ratio:.2f} | {b.simplify_ratio:.2f} |"
        for b in bounds
    ]
    return [
        SECTION,
        "",
        (
            f"`python benchmarks/bound_keyframes.py {' '.join(sys.argv[1:])}`, {info['date']}, at commit "
            f"{commit()}; {seconds:.0f} s in all."
        ),
        (
            f"motionscope {importlib.metadata.version('motionscope')}; Python {info['python']}, numpy "
            f"{info['numpy']}, scipy {info['scipy']}; {info['cpu']} ({info['simd']}), {info['cores']} "
            f"cores, {info['ram_gib']:.1f} GiB RAM; {info['os']}."
        ),
        "",
        (
            f"{len(bounds)} takes: the Bandai-2 `*_normal_001` takes of at most {MAX_FRAMES} frames (all in "
            f"section 3 of `# Keyframes quality`). K = round({GOAL_RATE} F) keyframes, the first and last "
            "frame among them; error: `reconstruction_error`'s mean over every frame and joint (end sites "
            "included), cm. Optimal: the exact minimum over every choice of K keys, by dynamic programming "
            "over segments (the rebuild of the frames between two keys depends on those two keys alone); "
            "checked per take: the segment rebuild is at most "
            f"{max(b.gap_m for b in bounds):.1e} m from `evaluate.reconstruct` (uniform keys), and "
            "`reconstruction_error` of the keys found gives the optimum's mean. Uniform: `uniform_frames`; "
            "simplify: `simplify_keyframes(motion, count=K)`."
        ),
        "",
        (
            "| take | frames | K | optimal mean cm | uniform mean cm | simplify mean cm | optimal / uniform "
            "| simplify / uniform |"
        ),
        "|---|---:|---:|---:|---:|---:|---:|---:|",
        *rows,
        (
            f"| **median** | | | {optimal_median:.3f} | {uniform_median:.3f} | {simplify_median:.3f} "
            f"| {optimal_median / uniform_median:.2f} | {simplify_median / uniform_median:.2f} |"
        ),
        "",
        "The median row's ratios are ratios of the medians, the goal's measure.",
        "",
        f"- {verdict(bounds)}",
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--write-results", action="store_true", help=f"write the section into {RESULTS.name}")
    args = parser.parse_args()
    began = time.perf_counter()
    bounds = []
    for take, motion in short_takes():
        bounds.append(bound(motion, take))
        print(f"{take}: {bounds[-1].seconds:.1f} s", file=sys.stderr, flush=True)
    text = "\n".join(report(bounds, machine(), time.perf_counter() - began))
    print(text)
    if args.write_results:
        write_section(text)


if __name__ == "__main__":
    main()
