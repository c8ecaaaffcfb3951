"""Comparison timing: the lag at the reference's keyframes and the early / late findings, on
copies of real takes whose timing is known.

Issue 10's measure 1 for timing (``docs/compare.md``, "Timing"): each take (every third ``_001``
take of ``bvh/bandai-2``, and ``bvh/cmu/01_01.bvh``) is compared, as the reference, with copies of
itself on another clock, made by ``motionscope.injected``:

- **delayed** by 0.1, 0.3 and 0.5 s (its first frame held): the truth is that lag at every keyframe,
  and one late finding of it;
- **time-warped** (the same frames played at another rate, 0.8x to 1.25x the duration), alone and
  delayed by 0.5 s too: the lag at a keyframe at reference time ``t`` is ``delay + (s - 1) t``,
  and the one finding says the whole drift, the true lag at the reference's end ``T``,
  ``delay + (s - 1) T`` (judged where the lag only grows: ``s >= 1`` when delayed; a delayed
  faster take is first late, then early);
- **a bone turned** (10-30 deg over 0.7 s, ``tests/test_compare.py``): on time, no timing finding;
- **slowed in one span** (0.8 s from 40 % of the take played 1.4x slower, 0.32 s added): the lag
  grows by 0.32 s over the span, and the finding is late by that much, its span overlapping it.

Reported: the error of the lag at every keyframe, the share of cases with exactly one timing
finding within 0.1 s of the truth (the goal: issue 10; and none where the truth is at most
0.1 s), and whether any case gives a pose finding, a part above 3 deg or a score below 98.

    python benchmarks/bench_compare_timing.py [--write-results]
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from bench_compare import DATA
from results import commit, markdown_table, write_section

import motionscope
from motionscope.comparison.timing import LATE_S
from motionscope.errors import MotionFormatError
from motionscope.injected import delayed, retimed, with_bone_turned
from motionscope.motion import Motion

SECTION = "# Compare: timing"
GOAL_S = 0.1
NO_FINDING_S = 0.1
"""A true change of lag at most this long must give no timing finding."""
INJECTED = (("left_elbow", "left_wrist"), ("right_knee", "right_ankle"))
INJECTED_DEG = (10.0, 20.0, 30.0)
DELAYS = (0.1, 0.3, 0.5)
SLOWER = (0.8, 0.9, 1.1, 1.25)
SPAN_START, SPAN_S, SPAN_SLOWER = 0.4, 0.8, 1.4


@dataclass
class Cases:
    """The results of one kind of copy."""

    cases: int = 0
    refused: int = 0
    without_keyframes: int = 0
    lag_errors: list[float] = field(default_factory=list)
    judged: int = 0
    hits: int = 0
    pose_findings: int = 0
    worst_part_deg: float = 0.0
    lowest_score: float = 100.0


def takes() -> list[Path]:
    return [*sorted((DATA / "bvh/bandai-2").glob("*_001.bvh"))[::3], DATA / "bvh/cmu/01_01.bvh"]


def measure(cases: Cases, reference: Motion, take: Motion, lag_at: Callable[[float], float], finding_truth) -> None:
    """Compare ``take`` with ``reference``; ``lag_at(t)``: the true lag at reference time ``t``;
    ``finding_truth()``: the true value of the one timing finding, or ``None`` when the case is
    not judged on it (the true change within 0.1 s of the finding threshold, or not one way)."""
    cases.cases += 1
    try:
        result = motionscope.compare(reference, take)
    except MotionFormatError:  # a copy shorter than 1 s
        cases.refused += 1
        return
    poses = result.pose_findings
    cases.pose_findings += bool(poses)
    cases.worst_part_deg = max(cases.worst_part_deg, max(p.get("max_deg", 0.0) for p in result.parts.values()))
    cases.lowest_score = min(cases.lowest_score, result.score)
    cases.without_keyframes += not result.keyframes
    cases.lag_errors += [abs(k.lag_s - lag_at(k.reference_time_s)) for k in result.keyframes]
    truth = finding_truth()
    if truth is None:
        return
    cases.judged += 1
    timing = [f for f in result.findings if f.quantity == "timing"]
    cases.hits += (len(timing) == 1 and abs(timing[0].value - truth) <= GOAL_S) if truth else not timing


def judged(truth: float) -> float | None:
    """The truth, when a finding must be there (clearly above the threshold); 0 when none must
    be (the truth at most ``NO_FINDING_S``); ``None`` near the threshold (not judged)."""
    if truth >= LATE_S + GOAL_S:
        return truth
    return 0.0 if truth <= NO_FINDING_S else None


def run() -> dict[str, Cases]:
    kinds: dict[str, Cases] = {}
    for path in takes():
        reference = motionscope.load(path)
        duration = reference.duration_s
        print(f"  {path.name}", file=sys.stderr, flush=True)
        for seconds in DELAYS:
            measure(kinds.setdefault("delayed", Cases()), reference, delayed(reference, seconds),
                    lambda t, d=seconds: d, lambda d=seconds: judged(d))
        for slower in SLOWER:
            warped = motionscope.load(path, fps=reference.fps / slower)
            for seconds in (0.0, 0.5):
                take = delayed(warped, seconds) if seconds else warped
                kind = "time-warped and delayed 0.5 s" if seconds else "time-warped"
                measure(kinds.setdefault(kind, Cases()), reference, take,
                        lambda t, s=slower, d=seconds: d + (s - 1) * t,
                        lambda s=slower, d=seconds, duration=duration: judged(abs(d + (s - 1) * duration)) if s >= 1 or not d else None)
        for (role, child), degrees in ((bone, degrees) for bone in INJECTED for degrees in INJECTED_DEG):
            changed = with_bone_turned(reference, role, child, degrees, duration / 2)
            measure(kinds.setdefault("bone turned (on time)", Cases()), reference, changed, lambda t: 0.0, lambda: 0.0)
        start = SPAN_START * reference.duration_s
        take = retimed(reference, [0.0, start, start + SPAN_SLOWER * SPAN_S], [0.0, start, start + SPAN_S])
        measure(kinds.setdefault("one span slowed", Cases()), reference, take,
                lambda t, start=start: float(np.clip(t - start, 0.0, SPAN_S)) * (SPAN_SLOWER - 1),
                lambda: judged((SPAN_SLOWER - 1) * SPAN_S))
    return kinds


def report(kinds: dict[str, Cases]) -> list[str]:
    rows = []
    for kind, c in kinds.items():
        errors = np.array(c.lag_errors)
        rows.append([
            kind, str(c.cases), str(c.refused), str(c.without_keyframes), str(len(errors)),
            f"{np.median(errors):.3f}", f"{np.percentile(errors, 95):.3f}", f"{errors.max():.3f}",
            f"{c.hits}/{c.judged} ({c.hits / max(c.judged, 1):.0%})", str(c.pose_findings),
            f"{c.worst_part_deg:.1f}", f"{c.lowest_score:.1f}",
        ])
    return [
        SECTION, "",
        f"Commit {commit()}. Copies of {len(takes())} real takes on another clock (`benchmarks/bench_compare_timing.py`, "
        "`motionscope.injected`): delayed by " + ", ".join(f"{d:g}" for d in DELAYS) + " s; time-warped to "
        + ", ".join(f"{s:g}" for s in SLOWER) + "x the duration, alone and delayed by 0.5 s; "
        f"{SPAN_S:g} s from {SPAN_START:.0%} of the take played {SPAN_SLOWER:g}x slower. Lag errors in seconds at "
        f"every reference keyframe; a finding is right when it is the only timing finding and within {GOAL_S:g} s "
        "of the truth where the truth is at least 0.25 s, and no timing finding where it is at most 0.1 s (cases "
        "between are not judged); the reference's start and end are landmarks too, so takes without keyframes are "
        "judged. *Bone turned*: the left forearm or the right shank turned down by 10, 20 or 30 deg over 0.7 s in the "
        "middle (`motionscope.injected.with_bone_turned`): on time, so right when there is no timing finding "
        "(its pose findings are the point of the copy).", "",
        *markdown_table(
            ["copy", "cases", "refused (under 1 s)", "no keyframes", "keyframes", "lag error p50", "p95", "max", "finding right",
             "cases with a pose finding", "worst part (deg)", "lowest score"],
            rows,
        ),
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--write-results", action="store_true", help="write the section into RESULTS.md")
    args = parser.parse_args()
    text = "\n".join(report(run()))
    print(text)
    if args.write_results:
        write_section(text)


if __name__ == "__main__":
    main()
