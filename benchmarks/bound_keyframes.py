"""Keyframes, the best possible: the least reconstruction error any K keyframes can reach.

The goal for ``simplify`` (issue 9): at K = 10 % of the frames, a reconstruction error at most
``OPTIMUM_GOAL`` times the optimum's, as the median over the takes of the per-take ratio (and
issue 4's former goal, 0.6x uniform sampling's, which no key set reaches). This computes the
minimum of ``evaluate.reconstruction_error``'s mean over choices of K = round(0.1 F)
keyframes, the first and the last frame among them:

- exactly, over every choice, on the Bandai-2 ``*_normal_001`` takes of at most ``MAX_FRAMES``
  frames (9 of the 10), where the cost, which grows as F^3, is small;
- banded, over every choice whose gaps between consecutive keys are at most ``BAND_SPACINGS``
  times uniform sampling's F / K frames, on the 47 takes of the reconstruction measure of
  ``bench_keyframes.py`` (the goal's own set): an upper bound on the true optimum, equal to it
  when the true optimum's gaps fit the band. The short takes check it against the exact one.

It is exact because ``evaluate.reconstruct`` rebuilds a frame from the two keys around it
alone (translations lerp, local rotations slerp, forward kinematics): the error of frames
a+1..b depends only on keys a and b. ``segment_costs`` rebuilds, for every segment of at most
``band`` frames (all of the same length at once, ``keyframes.segments``), the frames a+1..b (b itself, a key, is
rebuilt exactly, to rounding) and sums their mean joint error; with frame 0's, each frame is
counted once, so a key set's total cost over F is the mean over every frame and joint, the
quantity ``reconstruction_error`` reports. A dynamic programme over the number of keys
(``optimal_keys``) then finds the key set of least total. Both are checked on every take: the
rebuild against ``evaluate.reconstruct`` (uniform keys, to ``TOLERANCE_M``) and the optimum's
mean against ``reconstruction_error`` of its keys. The 47 takes run in ``WORKERS`` processes.

Data: ``$MOTIONSCOPE_DATA`` or ``../shared/data`` beside the repository, read in place.

    python benchmarks/bound_keyframes.py [--write-results]
"""

from __future__ import annotations

import argparse
import importlib.metadata
import math
import multiprocessing
import sys
import time
from dataclasses import dataclass
from itertools import pairwise
from pathlib import Path

import numpy as np
from bench_keyframes import (
    DATA,
    GOAL_RATE,
    GOAL_RATIO,
    long_enough,
    reconstruction_takes,
)
from bench_load import machine
from results import RESULTS, commit, write_section

import motionscope
from motionscope.keyframes.evaluate import (
    reconstruct,
    reconstruction_error,
    uniform_frames,
)
from motionscope.keyframes.segments import (
    KeyPoses,
    frame_errors_cm,
    length_errors,
    rebuilt_from,
)
from motionscope.keyframes.simplify import simplify_keyframes
from motionscope.motion import Motion

SECTION = "# Keyframes: the best possible"
MAX_FRAMES = 250  # the cost of a take grows as F^3 (every segment, every frame in it)
TOLERANCE_M = 1e-9
OPTIMUM_GOAL = 1.05  # simplify's error over the optimum's, median over the takes
BAND_SPACINGS = 4  # the banded optimum's longest gap, in uniform sampling's spacings F / K
WORKERS = 2


def segment_costs(motion: Motion, band: int) -> np.ndarray:
    """``(F, band)`` cost[b, L - 1]: the summed mean joint error (cm) of frames b-L+1..b rebuilt
    between keys b-L and b, for segments of L = 1..band frames; infinite where b < L."""
    poses = KeyPoses.of(motion)
    cost = np.full((motion.n_frames, band), np.inf)
    for length in range(1, band + 1):
        starts = np.arange(motion.n_frames - length)
        cost[length:, length - 1] = length_errors(motion, poses, starts, length, np.arange(1, length + 1))
    return cost


def optimal_keys(cost: np.ndarray, first_error: float, count: int) -> tuple[float, np.ndarray]:
    """The least total error over ``count`` keys, the first and the last frame among them, no
    two consecutive keys more than ``band`` frames apart, and those keys:
    ``best[k][b] = min_L best[k-1][b-L] + cost[b, L-1]``, the k-th key at frame b."""
    n_frames, band = cost.shape
    before = np.arange(n_frames)[:, None] - np.arange(1, band + 1)  # (F, band) the key before b
    reachable = np.maximum(before, 0)  # where b < L, cost is infinite anyway
    best = np.full(n_frames, np.inf)
    best[0] = first_error  # frame 0, a key, rebuilt as itself
    previous = []
    for _ in range(count - 1):
        totals = best[reachable] + cost
        previous.append(before[np.arange(n_frames), totals.argmin(axis=1)])
        best = totals.min(axis=1)
    keys = [n_frames - 1]
    for key_before in reversed(previous):
        keys.append(int(key_before[keys[-1]]))
    return float(best[-1]), np.array(keys[::-1])


def rebuild_gap_m(motion: Motion, keys: np.ndarray) -> float:
    """The largest distance (metres) between ``evaluate.reconstruct`` from ``keys`` and the
    segment rebuild of the same frames, key by key."""
    rebuilt, poses = reconstruct(motion, keys), KeyPoses.of(motion)
    gap = 0.0
    for start, end in pairwise(keys):
        offsets = np.arange(1, end - start + 1)
        ours = rebuilt_from(motion, poses, np.array([start]), np.array([end]), offsets)
        gap = max(gap, float(np.abs(ours - rebuilt[start + offsets]).max()))
    return gap


@dataclass(frozen=True)
class Bound:
    """One take's optimum over key sets whose gaps are at most ``band`` frames (``frames - 1``:
    every key set, the exact optimum), its ``longest_gap`` and uniform's and simplify's error
    (by default and with ``refine=True``; ``refined_s``: the refined one's seconds)."""

    take: str
    frames: int
    keys: int
    band: int
    optimal_cm: float
    longest_gap: int
    uniform_cm: float
    simplify_cm: float
    refined_cm: float
    refined_s: float
    gap_m: float
    seconds: float

    @property
    def spacing(self) -> float:
        """Uniform sampling's frames per key, F / K."""
        return self.frames / self.keys

    @property
    def optimal_ratio(self) -> float:
        return self.optimal_cm / self.uniform_cm

    @property
    def simplify_ratio(self) -> float:
        return self.simplify_cm / self.uniform_cm

    @property
    def to_optimal(self) -> float:
        """Simplify's error over the optimum's."""
        return self.simplify_cm / self.optimal_cm

    @property
    def refined_to_optimal(self) -> float:
        return self.refined_cm / self.optimal_cm


def key_count(n_frames: int) -> int:
    return round(GOAL_RATE * n_frames)


def band_of(n_frames: int, spacings: float | None) -> int:
    """The longest gap allowed, ``spacings`` times uniform sampling's F / K frames (at most
    F - 1); ``None``: F - 1, no restriction."""
    if spacings is None:
        return n_frames - 1
    return min(n_frames - 1, math.ceil(spacings * n_frames / key_count(n_frames)))


def bound(motion: Motion, take: str, spacings: float | None = None) -> Bound:
    """The optimum at ``GOAL_RATE`` on one take with gaps of at most ``band_of(F, spacings)``
    frames, beside uniform sampling and ``simplify``."""
    began = time.perf_counter()
    count, band = key_count(motion.n_frames), band_of(motion.n_frames, spacings)
    uniform = uniform_frames(motion.n_frames, count)
    gap = rebuild_gap_m(motion, uniform)
    if gap > TOLERANCE_M:
        raise AssertionError(f"{take}: segment rebuild {gap:.1e} m from evaluate.reconstruct")
    first = np.zeros(1, dtype=np.intp)
    first_error = frame_errors_cm(motion, rebuilt_from(motion, KeyPoses.of(motion), first, first + 1, first), first)[0]
    total, keys = optimal_keys(segment_costs(motion, band), first_error, count)
    optimal_cm = total / motion.n_frames
    checked = reconstruction_error(motion, keys)["mean_cm"]
    if not np.isclose(optimal_cm, checked, rtol=1e-9, atol=1e-12):
        raise AssertionError(f"{take}: optimum {optimal_cm} cm, reconstruction_error of its keys {checked} cm")
    refining = time.perf_counter()
    refined = simplify_keyframes(motion, count=count, refine=True).frames
    refined_s = time.perf_counter() - refining
    return Bound(
        take, motion.n_frames, count, band, optimal_cm, int(np.diff(keys).max()),
        reconstruction_error(motion, uniform)["mean_cm"],
        reconstruction_error(motion, simplify_keyframes(motion, count=count).frames)["mean_cm"],
        reconstruction_error(motion, refined)["mean_cm"], refined_s,
        gap, time.perf_counter() - began,
    )


def short_takes() -> list[tuple[str, Motion]]:
    """The Bandai-2 ``*_normal_001`` takes of at most ``MAX_FRAMES`` frames, by name."""
    takes = [(path.stem, motionscope.load(path)) for path in sorted((DATA / "bvh/bandai-2").glob("*_normal_001.bvh"))]
    return [(take, motion) for take, motion in takes if motion.n_frames <= MAX_FRAMES]


def median(values) -> float:
    return float(np.median(list(values)))


def goal_take_bound(entry: tuple[str, Path, dict]) -> Bound:
    """The banded optimum on one take of section 3, loaded here (a worker process's task)."""
    collection, path, options = entry
    return bound(motionscope.load(path, **options), f"{path.stem} ({collection})", BAND_SPACINGS)


def goal_takes() -> list[tuple[str, Path, dict]]:
    """The 47 takes of section 3 of ``# Keyframes quality``: (collection, path, load options)."""
    entries = [(collection, path, options) for collection, takes in reconstruction_takes().items() for path, options in takes]
    return [entry for entry in entries if long_enough(motionscope.load(entry[1], **entry[2]))]


def verdict(bounds: list[Bound], optimum: str) -> str:
    """Whether the optimum meets the goal by its measure (the ratio of the medians), and how
    much that hangs on the median take."""
    best = median(b.optimal_cm for b in bounds) / median(b.uniform_cm for b in bounds)
    simplify = median(b.simplify_cm for b in bounds) / median(b.uniform_cm for b in bounds)
    within = sum(b.optimal_ratio <= GOAL_RATIO for b in bounds)
    answer = "reachable" if best <= GOAL_RATIO else "NOT reachable"
    return (
        f"Issue 4's former goal, a median error at most {GOAL_RATIO}x uniform sampling's at {GOAL_RATE:.0%}: {answer} on "
        f"these takes by the {optimum}, {best:.2f}x (ratio of medians); simplify reaches "
        f"{simplify:.2f}x. Per take the optimum is {median(b.optimal_ratio for b in bounds):.2f}x uniform's "
        f"(median ratio; simplify {median(b.simplify_ratio for b in bounds):.2f}); on {within} of "
        f"{len(bounds)} takes alone is it at or below {GOAL_RATIO}x."
    )


def goal_verdict(bounds: list[Bound], optimum: str) -> str:
    """The goal: simplify's error over the optimum's, median over the takes, default and refined."""
    default, refined = median(b.to_optimal for b in bounds), median(b.refined_to_optimal for b in bounds)

    def met(ratio: float) -> str:
        return "met" if ratio <= OPTIMUM_GOAL else "NOT met"

    return (
        f"**Goal, simplify's error at most {OPTIMUM_GOAL}x the {optimum}'s at {GOAL_RATE:.0%} (median over "
        f"the {len(bounds)} takes of the per-take ratio): default {default:.3f}x, {met(default)}; "
        f"`refine=True` {refined:.3f}x, {met(refined)}.** Per take, refined: at most "
        f"{max(b.refined_to_optimal for b in bounds):.3f}x, within {OPTIMUM_GOAL}x on "
        f"{sum(b.refined_to_optimal <= OPTIMUM_GOAL for b in bounds)} of {len(bounds)}; default: at most "
        f"{max(b.to_optimal for b in bounds):.3f}x, within on {sum(b.to_optimal <= OPTIMUM_GOAL for b in bounds)}. "
        f"Refining took {sum(b.refined_s for b in bounds):.1f} s over the {sum(b.frames for b in bounds):,} "
        f"frames (at most {max(b.refined_s for b in bounds):.2f} s a take)."
    )


def table(bounds: list[Bound], optimum: str) -> list[str]:
    optimal_median = median(b.optimal_cm for b in bounds)
    uniform_median = median(b.uniform_cm for b in bounds)
    rows = [
        f"| {b.take} | {b.frames} | {b.keys} | {b.band} | {b.longest_gap} | {b.optimal_cm:.3f} | {b.uniform_cm:.3f} "
        f"| {b.simplify_cm:.3f} | {b.refined_cm:.3f} | {b.optimal_ratio:.2f} | {b.to_optimal:.3f} "
        f"| {b.refined_to_optimal:.3f} |"
        for b in bounds
    ]
    return [
        (
            f"| take | frames | K | longest gap allowed | longest gap used | {optimum} mean cm | uniform mean cm "
            f"| simplify mean cm | refined mean cm | {optimum} / uniform | simplify / {optimum} "
            f"| refined / {optimum} |"
        ),
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
        *rows,
        (
            f"| **median** | | | | | {optimal_median:.3f} | {uniform_median:.3f} "
            f"| {median(b.simplify_cm for b in bounds):.3f} | {median(b.refined_cm for b in bounds):.3f} "
            f"| {optimal_median / uniform_median:.2f} | {median(b.to_optimal for b in bounds):.3f} "
            f"| {median(b.refined_to_optimal for b in bounds):.3f} |"
        ),
    ]


def banded_excess(exact: list[Bound], banded: list[Bound]) -> np.ndarray:
    """Take by take, how far the banded optimum lies above the exact one (relative)."""
    return np.array([b.optimal_cm / e.optimal_cm - 1 for e, b in zip(exact, banded, strict=True)])


def banded_check(exact: list[Bound], checks: list[Bound]) -> str:
    excess = banded_excess(exact, checks)
    return (
        f"Banded as below (no gap longer than {BAND_SPACINGS}x F / K frames), the optimum equals the exact "
        f"one (to 1e-9) on {sum(excess < 1e-9)} of {len(exact)} takes and lies at most {excess.max():.1%} "
        f"above it; the exact keys' longest gap is up to {max(b.longest_gap / b.spacing for b in exact):.1f}x "
        "F / K."
    )


def banded_verdict(banded: list[Bound], exact: list[Bound], checks: list[Bound]) -> str:
    """The goal on the 47 takes by the banded optimum, an upper bound on the true one: it shows
    the goal reachable, or how much lower the true optimum would have to be."""
    best = median(b.optimal_cm for b in banded) / median(b.uniform_cm for b in banded)
    simplify = median(b.simplify_cm for b in banded) / median(b.uniform_cm for b in banded)
    touching = sum(b.longest_gap == b.band for b in banded)
    answer = (
        "reachable: the banded optimum is itself a choice of keys that reaches it"
        if best <= GOAL_RATIO
        else "not reached even by the banded optimum"
    )
    return (
        f"Issue 4's former goal, a median error at most {GOAL_RATIO}x uniform sampling's at {GOAL_RATE:.0%}, on "
        f"its own {len(banded)} takes: {answer}, {best:.2f}x (ratio of medians); simplify reaches "
        f"{simplify:.2f}x. Per take the banded optimum is {median(b.optimal_ratio for b in banded):.2f}x "
        f"uniform's (median ratio; simplify {median(b.simplify_ratio for b in banded):.2f}); on "
        f"{sum(b.optimal_ratio <= GOAL_RATIO for b in banded)} of {len(banded)} takes alone is it at or "
        f"below {GOAL_RATIO}x.\n"
        f"- In plain words: the banded optimum is the best any keys can do when no two consecutive keys are "
        f"more than {BAND_SPACINGS} uniform spacings apart. The true optimum can only be lower, and only by "
        f"using longer gaps: the banded keys use the longest gap allowed on {touching} of {len(banded)} "
        f"takes, and on the {len(exact)} short takes allowing every gap lowers the optimum by at most "
        f"{1 - 1 / (1 + banded_excess(exact, checks).max()):.1%}."
        + (
            ""
            if best <= GOAL_RATIO
            else f" To meet it, the median error would have to fall {1 - GOAL_RATIO / best:.0%} below "
            f"the banded optimum's (simplify's, {1 - GOAL_RATIO / simplify:.0%} below its own)."
        )
    )


def report(exact: list[Bound], checks: list[Bound], banded: list[Bound], info: dict, seconds: float) -> list[str]:
    every = exact + checks + banded
    banded_time = sum(b.seconds for b in banded)
    return [
        SECTION,
        "",
        (
            f"`python benchmarks/bound_keyframes.py {' '.join(sys.argv[1:])}`, {info['date']}, at commit "
            f"{info['commit']}; {seconds:.0f} s in all ({WORKERS} processes)."
        ),
        (
            f"motionscope {importlib.metadata.version('motionscope')}; Python {info['python']}, numpy "
            f"{info['numpy']}, scipy {info['scipy']}; {info['cpu']} ({info['simd']}), {info['cores']} "
            f"cores, {info['ram_gib']:.1f} GiB RAM; {info['os']}."
        ),
        "",
        (
            f"K = round({GOAL_RATE} F) keyframes, the first and last frame among them; error: "
            "`reconstruction_error`'s mean over every frame and joint (end sites included), cm. The "
            "optimum is found by dynamic programming over segments (the rebuild of the frames between "
            "two keys depends on those two keys alone); checked per take: the segment rebuild is at most "
            f"{max(b.gap_m for b in every):.1e} m from `evaluate.reconstruct` (uniform keys), and "
            "`reconstruction_error` of the keys found gives the optimum's mean. Uniform: `uniform_frames`; "
            "simplify: `simplify_keyframes(motion, count=K)` (the default), refined: the same with "
            "`refine=True`. Longest gap: the most frames from one key "
            "to the next."
        ),
        "",
        "## Exact, on the short takes",
        "",
        (
            f"{len(exact)} takes: the Bandai-2 `*_normal_001` takes of at most {MAX_FRAMES} frames. Optimal: "
            "the exact minimum over every choice of K keys (every gap allowed: the cost grows as F^3)."
        ),
        "",
        *table(exact, "optimal"),
        "",
        (
            "The median row: medians of each column (for the optimum over uniform, the ratio of the "
            "medians, issue 4's measure; for simplify and refined over the optimum, the median of the "
            "per-take ratios, the goal's measure). Refined: `simplify_keyframes(motion, count=K, refine=True)`."
        ),
        "",
        f"- {goal_verdict(exact, 'optimum')}",
        f"- {verdict(exact, 'best possible keyframes')}",
        f"- {banded_check(exact, checks)}",
        "",
        "## Banded, on the goal's 47 takes",
        "",
        (
            f"{len(banded)} takes, those of section 3 of `# Keyframes quality` (its goal's set), none "
            f"subsampled. Banded optimal: the minimum over every choice of K keys, any frame a key, "
            f"with no gap longer than the band, {BAND_SPACINGS}x uniform sampling's F / K frames (rounded up): "
            f"F x band segment costs instead of F^2 / 2, in {banded_time:.0f} s of process time. It is an upper "
            "bound on the true optimum (the true optimum can only be lower), and equal to it when the true "
            "optimum has no gap longer than the band."
        ),
        "",
        *table(banded, "banded optimal"),
        "",
        (
            f"- {goal_verdict(banded, 'banded optimum')} The banded optimum is an upper bound on the true one, "
            "so against the true optimum these ratios can only be a little larger (by at most the gap measured "
            "on the short takes, below)."
        ),
        f"- {banded_verdict(banded, exact, checks)}",
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--write-results", action="store_true", help=f"write the section into {RESULTS.name}")
    args = parser.parse_args()
    began = time.perf_counter()
    info = machine() | {"commit": commit()}  # the commit measured, taken before the run (which is long)
    exact, checks = [], []
    for take, motion in short_takes():
        exact.append(bound(motion, take))
        checks.append(bound(motion, take, BAND_SPACINGS))
        print(f"{take}: {exact[-1].seconds:.1f} s exact, {checks[-1].seconds:.1f} s banded", file=sys.stderr, flush=True)
    entries = goal_takes()
    with multiprocessing.Pool(WORKERS) as pool:  # the longest collections (the last) first, to share the work
        banded = []
        for result in pool.imap(goal_take_bound, entries[::-1]):
            banded.append(result)
            print(f"{result.take}: {result.seconds:.1f} s banded", file=sys.stderr, flush=True)
    banded.reverse()
    text = "\n".join(report(exact, checks, banded, info, time.perf_counter() - began))
    print(text)
    if args.write_results:
        write_section(text)


if __name__ == "__main__":
    main()
