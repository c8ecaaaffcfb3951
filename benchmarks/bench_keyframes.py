"""Keyframe quality: each method against truth by construction, real events, labels and speed.

The measures of measures of keyframe quality used in the field, explained for users in
``docs/keyframes.md``:

1. **Truth by construction.** The demo routine (its holds and movement peaks) and the paper's
   failure cases on the demo's body: an arm circling in a cone (its bone angles stand still
   while it moves) and both arms raised at constant speed. Clean, and with 2 mm of Gaussian
   jitter on every position (several seeds), at 30 and 120 fps: precision, recall and F1 of
   static and action states within +-0.1 s.
2. **Bandai raise tops.** In the ``raise-up-*`` takes of bandai-2, where a raised hand's wrist
   is highest is a reversal, so a static state should lie within 0.2 s of it.
3. **Reconstruction.** Keep K frames, rebuild the others (``evaluate.reconstruct``), and
   measure the joint position error against the take, beside uniform sampling at the same K.
4. **Labelled segments.** In the CMU exercise takes, the label boundaries with a static state
   within 0.5 s, beside the static states per second and what as many random frames would find.
5. **Speed.** Each method on the 10,000-frame file of ``bench_load.py``, against loading it,
   over ``--runs`` runs (median and spread).

Data: ``$MOTIONSCOPE_DATA`` or ``../shared/data`` beside the repository, read in place.

    python benchmarks/bench_keyframes.py [--write-results] [--quick] [--only speed] [--runs 5]
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib.metadata
import os
import re
import sys
import tempfile
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from bench_load import machine, write_cmu_bvh
from results import RESULTS, commit, markdown_table, write_section, write_subsections
from scipy.signal import find_peaks
from timing import Spread, add_runs_option, goal, load_average, load_note, spread_time

import motionscope
from motionscope.demo import routine
from motionscope.keyframes import METHODS, Keyframes, extract_keyframes
from motionscope.keyframes.evaluate import boundary_recall, match_events, reconstruction_error, uniform_frames
from motionscope.keyframes.paper import paper_keyframes
from motionscope.keyframes.robust import robust_keyframes
from motionscope.motion import Motion
from motionscope.synthetic import CIRCLE_S, CIRCLE_TURNS, CONE_DEG, Synthetic, cone_take, constant_speed_take

REPO = Path(__file__).resolve().parents[1]
SECTION = "# Keyframes quality"
DATA = Path(os.environ.get("MOTIONSCOPE_DATA", REPO.parent / "shared" / "data"))
CMU_SKELETON = DATA / "asf_amc/cmu/02.asf"  # for the exercise AMCs, which have no ASF of their own

FPS_RATES = (30, 120)
JITTER_M = 0.002
SEEDS = (0, 1, 2, 3, 4)
EVENT_TOLERANCE_S = 0.1  # measure 1
TOP_TOLERANCE_S = 0.2  # measure 2
TOP_PROMINENCE_M = 0.1  # a wrist-height peak counts as a top if it rises this far above its valleys
KEEP_RATES = (0.05, 0.10, 0.20)  # measure 3
GOAL_RATE, GOAL_RATIO = 0.10, 0.6  # issue 4's former goal: at 10 %, simplify's median error <= 0.6x uniform's
REFINED = f"simplify {GOAL_RATE:.0%}, refined"  # simplify_keyframes(..., refine=True), at the goal's rate only
BOUNDARY_TOLERANCE_S = 0.5  # measure 4
LABEL_STEP_FRAMES = 12  # one exercise label per 12 AMC frames
TIMING_FRAMES = 10_000

Method = Callable[[Motion], Keyframes]
METHOD_RUNS: dict[str, Method] = {
    name: (lambda motion, name=name: extract_keyframes(motion, name)) for name in METHODS
}
"""Every method with its defaults (``simplify`` keeps 10 % of frames; its static and action
states are the robust candidates it kept)."""


# ---------------------------------------------------------------- 1. truth by construction
def demo_take(fps: float) -> Synthetic:
    motion, truth = routine(fps)
    return Synthetic("demo routine", motion, np.array(truth.static_frames), np.array(truth.action_frames))


def synthetic_takes(fps: float) -> list[Synthetic]:
    return [demo_take(fps), cone_take(fps, "right"), cone_take(fps, "left"), constant_speed_take(fps)]


def jittered(motion: Motion, seed: int) -> Motion:
    rng = np.random.default_rng(seed)
    return dataclasses.replace(motion, positions=motion.positions + rng.normal(0, JITTER_M, motion.positions.shape))


def outside(frames: np.ndarray, span: tuple[int, int] | None) -> np.ndarray:
    return frames if span is None else frames[(frames < span[0]) | (frames >= span[1])]


def movement_around(span: tuple[int, int] | None, static: np.ndarray) -> tuple[int, int] | None:
    """The movement holding ``span``: from the true static state before it to the one after."""
    return None if span is None else (static[static < span[0]].max(), static[static >= span[1]].min() + 1)


@dataclass(frozen=True)
class Condition:
    fps: int
    noisy: bool

    @property
    def label(self) -> str:
        return f"{self.fps} fps, {'2 mm jitter' if self.noisy else 'clean'}"


CONDITIONS = [Condition(fps, noisy) for fps in FPS_RATES for noisy in (False, True)]


def scores(take: Synthetic, found: Keyframes) -> dict[str, np.ndarray]:
    """``static`` and ``action`` (precision, recall, F1); ``hold_offset_s``: the largest
    distance from a true static state to the nearest found one (s; NaN if none was found), which
    tells a hold found a little off from one missed; ``in_circling``: how many static states lie
    inside the cone's circling. The movement that circles has no posture of largest motion, so
    action states in it are not scored."""
    tolerance = round(EVENT_TOLERANCE_S * take.motion.fps)
    scored_action = outside(found.action, movement_around(take.circling, take.static))
    measured = {
        "static": match_events(found.static, take.static, tolerance),
        "action": match_events(scored_action, take.action, tolerance),
    }
    nearest = np.abs(take.static[:, None] - found.static[None, :]).min(axis=1) if len(found.static) else np.nan
    return {kind: np.array([m["precision"], m["recall"], m["f1"]]) for kind, m in measured.items()} | {
        "hold_offset_s": np.max(nearest) / take.motion.fps,
        "in_circling": len(found.static) - len(outside(found.static, take.circling)),
    }


def truth_by_construction(seeds: tuple[int, ...]) -> dict:
    """``results[take][method][condition]``: scores over the seeds when jittered (the mean;
    for ``hold_offset_s`` the worst); for the cone, the paper's method without its refinement too."""
    unrefined = {"paper, unrefined": lambda motion: paper_keyframes(motion, refine=False)}
    results: dict = {}
    for fps in FPS_RATES:
        for take in synthetic_takes(fps):
            methods = METHOD_RUNS | (unrefined if take.circling else {})
            for noisy in (False, True):
                motions = [jittered(take.motion, seed) for seed in seeds] if noisy else [take.motion]
                for name, method in methods.items():
                    runs = [scores(take, method(motion)) for motion in motions]
                    results.setdefault(take.name, {}).setdefault(name, {})[Condition(fps, noisy)] = {
                        key: (np.max if key == "hold_offset_s" else np.mean)([run[key] for run in runs], axis=0)
                        for key in runs[0]
                    }
    return results


def report_truth(results: dict, seeds: tuple[int, ...]) -> list[str]:
    header = ["take", "method", *(c.label for c in CONDITIONS)]
    lines = [
        "## 1. Truth by construction",
        "",
        f"Precision / recall / F1 within +-{EVENT_TOLERANCE_S} s (one to one, `match_events`); jitter: "
        f"{JITTER_M * 1000:.0f} mm Gaussian on every position, mean over seeds {', '.join(map(str, seeds))}. "
        "Truth: the demo's hold middles and movement peaks; for the other takes each hold's "
        "middle and each movement's middle (its peak speed; at constant speed, its middle). In the cone "
        "takes an action state in the movement that circles (between the holds either side) is "
        "not scored: no posture there moves more than another.",
        "",
    ]
    for kind in ("static", "action"):
        rows = [
            [take, method, *(" / ".join(f"{v:.2f}" for v in cells[c][kind]) for c in CONDITIONS)]
            for take, by_method in results.items()
            for method, cells in by_method.items() if method in METHODS
        ]
        lines += [f"**{kind.capitalize()} states** (P / R / F1)", "", *markdown_table(header, rows), ""]
    rows = [
        [take, method, *(f"{cells[c]['hold_offset_s']:.2f}" for c in CONDITIONS)]
        for take, by_method in results.items()
        for method, cells in by_method.items() if method in METHODS
    ]
    lines += [
        "**Static timing**: the largest distance from a true static state to the nearest found one, "
        "s (the worst seed; nan: none found). Above 0.1 s a hold counts as missed above, however "
        "near it was found.",
        "",
        *markdown_table(header, rows),
        "",
    ]
    rows = [
        [take, method, *(f"{cells[c]['in_circling']:.1f}" for c in CONDITIONS)]
        for take, by_method in results.items() if take.startswith("cone")
        for method, cells in by_method.items()
    ]
    lines += [
        f"**Static states inside the circling** (the cone: {CIRCLE_TURNS} turns in {CIRCLE_S:g} s at "
        f"{CONE_DEG:.0f} degrees from the trunk; mean per take; should be 0)",
        "",
        *markdown_table(header, rows),
        "",
    ]
    return lines


# ---------------------------------------------------------------- 2 and 4. events found by static states


@dataclass
class EventRecall:
    """Events (tops, label boundaries) found by a method's static states over several takes,
    and what as many static frames drawn at random would find."""

    events: int = 0
    found: float = 0.0
    chance: float = 0.0
    static: int = 0
    seconds: float = 0.0

    def add(self, static: np.ndarray, events: np.ndarray, motion: Motion, tolerance_s: float) -> None:
        tolerance = round(tolerance_s * motion.fps)
        self.static += len(static)
        self.seconds += motion.duration_s
        if len(events):
            self.events += len(events)
            self.found += boundary_recall(static, events, tolerance) * len(events)
            self.chance += chance_recall(events, motion.frames, len(static), tolerance) * len(events)

    def row(self) -> list[str]:
        return [
            f"{round(self.found)} of {self.events}", f"{self.found / self.events:.2f}",
            f"{self.static / self.seconds:.2f}", f"{self.chance / self.events:.2f}",
        ]


EVENT_HEADER = ["method", "found", "recall", "static states / s", "chance recall at that density"]


def chance_recall(events: np.ndarray, n_frames: int, n_static: int, tolerance: int) -> float:
    """The expected ``boundary_recall`` of ``n_static`` distinct frames drawn uniformly at random
    from the take: an event is missed when none falls among the ``w`` frames within
    ``tolerance`` of it, with probability C(F - w, S) / C(F, S) = prod_i (F - w - i) / (F - i)."""
    near = np.minimum(events + tolerance, n_frames - 1) - np.maximum(events - tolerance, 0) + 1
    drawn = np.arange(n_static)
    missed = np.prod(np.clip((n_frames - near[:, None] - drawn) / (n_frames - drawn), 0, None), axis=1)
    return float(np.mean(1 - missed))


RAISED_HANDS = {"both-hands": ("left", "right"), "left-hand": ("left",), "right-hand": ("right",)}


def raise_tops(motion: Motion, path: Path) -> np.ndarray:
    """Frames where a raised hand is highest: peaks of its wrist's height (canonical Z up, m)
    rising ``TOP_PROMINENCE_M`` above the higher of the valleys either side; both hands' for a
    both-hands take."""
    raised = re.search(r"raise-up-(both-hands|left-hand|right-hand)_", path.name).group(1)
    return np.concatenate([
        find_peaks(motion.position(f"{side}_wrist")[:, 2], prominence=TOP_PROMINENCE_M)[0]
        for side in RAISED_HANDS[raised]
    ])


def raise_top_recall() -> tuple[dict[str, EventRecall], int]:
    """Per method (and with holds as first/last pairs): tops found, over every raise-up take."""
    methods = METHOD_RUNS | {
        f"{name}, pair_s=0.4": (lambda motion, method=method: method(motion, pair_s=0.4))
        for name, method in (("paper", paper_keyframes), ("robust", robust_keyframes))
    }
    paths = sorted((DATA / "bvh/bandai-2").glob("dataset-2_raise-up-*.bvh"))
    recall = {name: EventRecall() for name in methods}
    for path in paths:
        motion = motionscope.load(path)
        tops = raise_tops(motion, path)
        for name, method in methods.items():
            recall[name].add(method(motion).static, tops, motion, TOP_TOLERANCE_S)
    return recall, len(paths)


def report_raise_tops(recall: dict[str, EventRecall], takes: int) -> list[str]:
    return [
        "## 2. Bandai raise tops",
        "",
        f"The {takes} `bvh/bandai-2/dataset-2_raise-up-*` takes; a top is a peak of the raised "
        f"wrist's height at least {TOP_PROMINENCE_M * 100:.0f} cm above the higher valley either "
        f"side (both wrists for both-hands takes); found: a static state within {TOP_TOLERANCE_S} s. "
        "Chance: the expected recall of as many frames drawn uniformly at random per take. "
        "`pair_s=0.4`: a pause of 0.4 s or more gives its first and last frame instead of its "
        "middle (Python API).",
        "",
        *markdown_table(EVENT_HEADER, [[name, *r.row()] for name, r in recall.items()]),
        "",
    ]


def label_boundaries(path: Path) -> np.ndarray:
    """The AMC frames where the exercise label changes (the first frame of the new label's step)."""
    labels = np.loadtxt(path, dtype=int).ravel()
    return LABEL_STEP_FRAMES * (np.flatnonzero(np.diff(labels)) + 1)


def exercise_takes() -> list[tuple[Path, Path]]:
    """(AMC, its labels) of the CMU exercise takes."""
    folder = DATA / "asf_amc/cmu_exercise"
    return [(amc, folder / "truelabels" / f"{amc.stem}.txt") for amc in sorted((folder / "amc").glob("*.amc"))]


def boundary_recall_by_method() -> tuple[dict[str, EventRecall], list[str]]:
    recall = {name: EventRecall() for name in METHOD_RUNS}
    takes = exercise_takes()
    for amc, labels in takes:
        motion = motionscope.load(amc, skeleton=CMU_SKELETON)
        boundaries = label_boundaries(labels)
        for name, method in METHOD_RUNS.items():
            recall[name].add(method(motion).static, boundaries, motion, BOUNDARY_TOLERANCE_S)
    return recall, [amc.stem for amc, _ in takes]


def report_boundaries(recall: dict[str, EventRecall], takes: list[str]) -> list[str]:
    return [
        "## 4. Labelled segments (CMU exercise)",
        "",
        f"The CMU exercise AMCs {', '.join(takes)} (skeleton `asf_amc/cmu/02.asf`, 120 fps); a "
        f"boundary is a change of label in `truelabels/` (one label per {LABEL_STEP_FRAMES} frames); "
        f"found: a static state within {BOUNDARY_TOLERANCE_S} s. Chance: the expected recall of "
        "as many frames drawn uniformly at random per take, so density alone does not count as finding.",
        "",
        *markdown_table(EVENT_HEADER, [[name, *r.row()] for name, r in recall.items()]),
        "",
    ]


# ---------------------------------------------------------------- 3. reconstruction


@dataclass(frozen=True)
class Rebuilt:
    """One take rebuilt from keyframes: how many (the first and last frame included) and the
    joint position error, cm, beside uniform sampling with as many."""

    keys: int
    mean_cm: float
    max_cm: float
    uniform_mean_cm: float
    uniform_max_cm: float


def rebuilt(motion: Motion, frames: np.ndarray) -> Rebuilt:
    error = reconstruction_error(motion, frames)
    uniform = reconstruction_error(motion, uniform_frames(motion.frames, error["keyframes"]))
    return Rebuilt(error["keyframes"], error["mean_cm"], error["max_cm"], uniform["mean_cm"], uniform["max_cm"])


def reconstruction_takes() -> dict[str, list[tuple[Path, dict]]]:
    """The fixed set, by collection: (path, load options)."""
    return {
        "bandai-1": [(p, {}) for p in sorted((DATA / "bvh/bandai-1").glob("*_normal_001.bvh"))],
        "bandai-2": [(p, {}) for p in sorted((DATA / "bvh/bandai-2").glob("*_normal_00[12].bvh"))],
        "CMU BVH": [(DATA / "bvh/cmu/01_01.bvh", {})],
        "CMU AMC": [(p, {}) for p in sorted((DATA / "asf_amc/cmu").glob("*.amc"))],
        "CMU exercise AMC": [(amc, {"skeleton": CMU_SKELETON}) for amc, _ in exercise_takes()],
    }


def long_enough(motion: Motion) -> bool:
    """Every rate keeps at least 3 frames (2 would be the first and the last, for every method)."""
    return round(min(KEEP_RATES) * motion.frames) >= 3


@dataclass
class TakeErrors:
    collection: str
    frames: int
    by_selection: dict[str, Rebuilt] = field(default_factory=dict)


def simplify_at(rate: float) -> str:
    return f"simplify {rate:.0%}"


def reconstruction(every: int) -> tuple[list[TakeErrors], list[str]]:
    """Each take of ``reconstruction_takes`` (every ``every``-th) rebuilt from simplify's
    keyframes at each rate (and refined at ``GOAL_RATE``) and from paper's and robust's own;
    the names of the takes left out."""
    takes, skipped = [], []
    for collection, entries in reconstruction_takes().items():
        for path, options in entries[::every]:
            motion = motionscope.load(path, **options)
            if not long_enough(motion):
                skipped.append(path.stem)
                continue
            errors = TakeErrors(collection, motion.frames)
            for rate in KEEP_RATES:
                found = extract_keyframes(motion, "simplify", rate=rate)
                errors.by_selection[simplify_at(rate)] = rebuilt(motion, found.frames)
            refined = extract_keyframes(motion, "simplify", rate=GOAL_RATE, refine=True)
            errors.by_selection[REFINED] = rebuilt(motion, refined.frames)
            for name in ("paper", "robust"):
                errors.by_selection[name] = rebuilt(motion, METHOD_RUNS[name](motion).frames)
            takes.append(errors)
    return takes, skipped


def median_of(takes: Iterable[TakeErrors], selection: str, value: Callable[[Rebuilt], float]) -> float:
    return float(np.median([value(take.by_selection[selection]) for take in takes]))


def to_uniform(rebuilt: Rebuilt) -> float:
    """A take's mean error over uniform sampling's with as many keyframes."""
    return rebuilt.mean_cm / rebuilt.uniform_mean_cm


def ratio_of_medians(takes: list[TakeErrors], selection: str) -> float:
    return median_of(takes, selection, lambda r: r.mean_cm) / median_of(takes, selection, lambda r: r.uniform_mean_cm)


def error_row(takes: list[TakeErrors], selection: str) -> list[str]:
    """Median keys (share of frames), median mean error and uniform's, the ratios, how many
    takes beat uniform, and the median max error and uniform's."""
    share = np.median([take.by_selection[selection].keys / take.frames for take in takes])
    better = sum(to_uniform(take.by_selection[selection]) < 1 for take in takes)
    return [
        selection, f"{share:.1%}",
        f"{median_of(takes, selection, lambda r: r.mean_cm):.2f}",
        f"{median_of(takes, selection, lambda r: r.uniform_mean_cm):.2f}",
        f"{ratio_of_medians(takes, selection):.2f}", f"{median_of(takes, selection, to_uniform):.2f}",
        f"{better} of {len(takes)}",
        f"{median_of(takes, selection, lambda r: r.max_cm):.1f}",
        f"{median_of(takes, selection, lambda r: r.uniform_max_cm):.1f}",
    ]


def collection_row(takes: list[TakeErrors], collection: str) -> list[str]:
    """Simplify's median ratio to uniform at each rate, over one collection's takes."""
    group = [take for take in takes if take.collection == collection]
    ratios = (median_of(group, simplify_at(rate), to_uniform) for rate in KEEP_RATES)
    return [collection, str(len(group)), *(f"{ratio:.2f}" for ratio in ratios)]


def report_reconstruction(takes: list[TakeErrors], skipped: list[str], every: int) -> list[str]:
    selections = [simplify_at(rate) for rate in KEEP_RATES] + [REFINED, "paper", "robust"]
    header = [
        "keyframes", "K (median share)", "mean cm", "uniform mean cm", "ratio of medians",
        "median ratio per take", "better than uniform", "max cm", "uniform max cm",
    ]
    goal = simplify_at(GOAL_RATE)
    ratio, per_take = ratio_of_medians(takes, goal), median_of(takes, goal, to_uniform)
    collections = dict.fromkeys(take.collection for take in takes)
    return [
        "## 3. Reconstruction error",
        "",
        f"{len(takes)} takes{f' (every {every}th, --quick)' if every > 1 else ''}: bandai-1 `*_normal_001`, "
        "bandai-2 `*_normal_001` and `_002`, CMU BVH "
        "01_01, every CMU AMC in `asf_amc/cmu` (01_01, 02_01-02_10, 11_01) and the five CMU "
        f"exercise AMCs; left out as too short (fewer than 3 keyframes at {min(KEEP_RATES):.0%}): "
        f"{', '.join(skipped) or 'none'}. Keep K frames (the first and last always among them), rebuild "
        "the others (`evaluate.reconstruct`: root position lerp, joint rotations slerp, forward "
        "kinematics), and measure every joint's (end sites included) distance from the take, cm: "
        "mean and max per take, then the median over the takes. Uniform: `uniform_frames` with the "
        "same K on the same take. `simplify` keeps K = the rate (refined: `refine=True`); `paper` and "
        "`robust` choose their own K (static and action states). Ratio below 1: fewer centimetres than "
        "uniform sampling.",
        "",
        *markdown_table(header, [error_row(takes, selection) for selection in selections]),
        "",
        f"- The goal (issue 9), simplify's error at {GOAL_RATE:.0%} at most 1.05x the optimum's, is measured "
        "against the optimum in `# Keyframes: the best possible` (`bound_keyframes.py`). Issue 4's former "
        f"goal, a median error at most {GOAL_RATIO}x uniform sampling's, which no choice of keys reaches "
        f"there: {ratio:.2f}x by default (median per-take ratio {per_take:.2f}), "
        f"{ratio_of_medians(takes, REFINED):.2f}x refined (median per-take ratio "
        f"{median_of(takes, REFINED, to_uniform):.2f}).",
        "- pybvh 0.9.0 has no keyframe selection to compare: its only simplification is "
        "`pybvh.signal.ramer_douglas_peucker(curve, eps)`, a generic polyline tool that returns the "
        "kept points for a distance tolerance, not frames for a count.",
        "",
        "Simplify's median ratio per take (mean error / uniform's) by collection:",
        "",
        *markdown_table(
            ["collection", "takes", *(f"{rate:.0%}" for rate in KEEP_RATES)],
            [collection_row(takes, collection) for collection in collections],
        ),
        "",
    ]


# ---------------------------------------------------------------- 5. speed


def speed(runs: int) -> dict:
    """Seconds of loading the 10,000-frame file and of each method on it over ``runs`` runs, and
    the machine's load average at the start and the end: other processes slow every step. The load
    and the methods take turns, run by run (after one warm-up of each), so that a busy spell
    of the machine slows them alike and their ratios hold."""
    start_load = load_average()
    with tempfile.TemporaryDirectory(prefix="bench_keyframes_") as folder:
        path = Path(folder) / "cmu_style.bvh"
        write_cmu_bvh(path, TIMING_FRAMES)
        motion = motionscope.load(path)
        steps: dict[str, Callable[[], object]] = {"motionscope.load": lambda: motionscope.load(path)}
        steps |= {f"keyframes, {name}": (lambda run=run: run(motion)) for name, run in METHOD_RUNS.items()}
        seconds: dict[str, list[float]] = {name: [] for name in steps}
        for run in range(runs + 1):  # the first, a warm-up
            for name, step in steps.items():
                began = time.perf_counter()
                step()
                if run:
                    seconds[name].append(time.perf_counter() - began)
    times = {name: Spread.of(values) for name, values in seconds.items()}
    loads = seconds["motionscope.load"]
    ratios = {name: Spread.of(step / load for step, load in zip(values, loads)) for name, values in seconds.items()}
    refined = spread_time(lambda _: extract_keyframes(motion, "simplify", refine=True), runs)
    ratios["keyframes, simplify refined"] = refined.over(times["motionscope.load"])
    return {"times": times | {"keyframes, simplify refined": refined}, "ratios": ratios, "load note": load_note(start_load)}


def report_speed(measured: dict, runs: int, info: dict) -> list[str]:
    times, ratios = measured["times"], measured["ratios"]
    slowest = max((ratios[f"keyframes, {name}"] for name in METHODS), key=lambda spread: spread.median)
    return [
        "## 5. Speed",
        "",
        f"`python benchmarks/bench_keyframes.py {' '.join(sys.argv[1:])}`, {info['date']}, at commit {commit()}. "
        f"The {TIMING_FRAMES:,}-frame, 31-joint CMU-style BVH of `bench_load.py` (`write_cmu_bvh`); "
        f"medians of {runs} runs after a warm-up, the load and the methods taking turns, in one process, "
        "before the other measures, with their spread (min-max) in brackets; each "
        "method on the loaded motion with its defaults (`simplify`: 10 %, finding its robust "
        f"candidates too); `simplify refined`: `refine=True`, {runs} runs after a warm-up, apart. / load: the "
        "median and spread of the step's time over the load's beside it, run by run (`simplify refined`: the ratio of "
        "the medians, in brackets its fastest run over load's slowest and back). "
        + measured["load note"],
        "",
        *markdown_table(["step", "seconds", "/ load"], [[n, f"{s:.3f}", f"{ratios[n]:.2f}"] for n, s in times.items()]),
        "",
        f"- **Goal, keyframes by each method with its defaults in less time than loading: "
        f"{goal(slowest, 1.0)}** (slowest {slowest:.2f} x load). `refine=True` is "
        f"the slower setting: {ratios['keyframes, simplify refined']:.0f} x load.",
        "",
    ]


# ---------------------------------------------------------------- report


def header_lines(info: dict) -> list[str]:
    return [
        SECTION,
        "",
        f"`python benchmarks/bench_keyframes.py {' '.join(sys.argv[1:])}`, {info['date']}, at commit "
        f"{commit()}; methods with their defaults; "
        "`docs/keyframes.md` explains the measures and how to read them.",
        f"motionscope {importlib.metadata.version('motionscope')}; Python {info['python']}, numpy "
        f"{info['numpy']}, scipy {info['scipy']}; {info['cpu']} ({info['simd']}), {info['cores']} "
        f"cores, {info['ram_gib']:.1f} GiB RAM; {info['os']}.",
        "",
    ]


def progress(measure: str) -> None:
    print(f"measuring {measure} ...", file=sys.stderr, flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--write-results", action="store_true", help=f"write the section into {RESULTS.name}")
    parser.add_argument("--quick", action="store_true", help="one seed, every 4th reconstruction take, 5 timed runs")
    parser.add_argument("--only", choices=["speed"], help="measure and write only the speed part, keeping the others")
    add_runs_option(parser, what="timed runs of each step in the speed part")
    args = parser.parse_args()
    if args.quick and args.write_results:
        parser.error("--quick results are not written; run without --quick to write them")
    seeds, every = (SEEDS[:1], 4) if args.quick else (SEEDS, 1)

    progress("speed")
    times = speed(args.runs)  # first, in a fresh process: after the other measures it varies more
    info = machine()
    if args.only == "speed":
        text = "\n".join([SECTION, "", *report_speed(times, args.runs, info)])
        print(text)
        if args.write_results:
            write_subsections(text, keep_head=True)
        return
    progress("truth by construction")
    lines = header_lines(info) + report_truth(truth_by_construction(seeds), seeds)
    progress("Bandai raise tops")
    lines += report_raise_tops(*raise_top_recall())
    progress("reconstruction")
    lines += report_reconstruction(*reconstruction(every), every)
    progress("CMU exercise labels")
    lines += report_boundaries(*boundary_recall_by_method()) + report_speed(times, args.runs, info)
    text = "\n".join(lines)
    print(text)
    if args.write_results:
        write_section(text)


if __name__ == "__main__":
    main()
