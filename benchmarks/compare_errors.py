"""Issue 10's measure 1: known errors put into real takes (``bench_compare.py --only errors``).

From real takes of Bandai (``bvh/bandai-2``: every third ``_001`` take; ``bvh/bandai-1``: every
eighth), CMU (``bvh/cmu/01_01.bvh`` and every ``asf_amc/cmu`` take) and HDM05 (the first
clip of at least 1.5 s of every class and actor), copies are made with one bone turned (``motionscope.injected``):
each of the eight limb bones (upper arms, forearms, thighs, shanks, both sides) once per take, by
10, 20 or 30 deg in turn, over a span drawn from 0.5-1 s at a time drawn within the take, toward
a direction word taken in turn (lower, higher, forward, back, out, in; the next one if the
bone's pose there does not move its end that way at least 1.5 times as far as along any other
axis: a turn of a known direction). Each copy is compared with its original as
recorded, and again played 0.8x-1.25x as long after up to 0.5 s of still time (drawn). The
original itself played so, and only delayed, is the pure time-warp case. Draws are seeded.
"""

from __future__ import annotations

import sys
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from results import markdown_table

import motionscope
from motionscope.comparison.parts import PARTS
from motionscope.injected import (
    SIZE_DEG,
    SIZE_SHARE,
    TIME_S,
    TOWARD,
    KnownError,
    delayed,
    judged,
    known_error,
    played_slower,
    warped,
)
from motionscope.io import load
from motionscope.motion import Motion

LIMBS = tuple(p for p in PARTS if p.split()[0] in ("left", "right"))
SIZES_DEG = (10.0, 20.0, 30.0)
SPAN_S = (0.5, 1.0)
FACTORS = (0.8, 1.25)
DELAY_S = 0.5
EDGE_S = 0.25
"""The change's span ends at least this far from either end of the take."""
GOAL = 0.95
PURE_MAX_DEG, PURE_SCORE = 3.0, 98.0
SEED = 10
CLEAR = 1.5
"""A turn's direction is known when its bone end moves this many times further along its
word's axis than along any other."""
CRITERIA = ("part", "time", "size", "direction")


def takes(data: Path) -> dict[str, list[Path]]:
    """Collection -> the takes errors are put into."""
    bandai = sorted((data / "bvh/bandai-2").glob("*_001.bvh"))[::3] + sorted((data / "bvh/bandai-1").glob("*_001.bvh"))[::8]
    return {
        "Bandai": bandai,
        "CMU": [data / "bvh/cmu/01_01.bvh", *sorted((data / "asf_amc/cmu").glob("*.amc"))],
        "HDM05": hdm05_takes(data / "asf_amc/hdm05"),
    }


def hdm05_takes(folder: Path) -> list[Path]:
    """Of every actor's clips of every class, the first (in name order) long enough to take an error."""
    first: dict[str, Path] = {}
    for path in sorted(folder.glob("*.amc")):
        kind = path.name.rsplit("_", 2)[0]  # HDM_<actor>_<class>
        if kind not in first and load(path).duration_s >= SPAN_S[1] + 2 * EDGE_S:
            first[kind] = path
    return sorted(first.values())


@dataclass(frozen=True)
class Case:
    """One copy compared: its collection, take, whether warped, the truth and what was judged."""

    collection: str
    take: str
    warped: bool
    error: KnownError
    verdict: dict[str, bool]
    found: str


def clear(error: KnownError) -> bool:
    """Whether the copy's bone end moved toward its word, and along that axis at least
    ``CLEAR`` times as far as along any other (else two words would be as right)."""
    sizes = np.sort(np.abs(error.displacement))
    return error.direction == error.toward and sizes[2] >= CLEAR * sizes[1]


def turned_copy(motion: Motion, part: str, degrees: float, middle_s: float, span_s: float, first: int) -> KnownError:
    """The copy turned toward the first word, from ``TOWARD``'s ``first``-th on, that is ``clear``
    (the first word's if none is)."""
    words = list(TOWARD)
    fallback = None
    for toward in words[first:] + words[:first]:
        error = known_error(motion, part, degrees, middle_s, span_s, toward)
        if clear(error):
            return error
        fallback = fallback or error
    assert fallback is not None
    return fallback


def measure(data: Path) -> tuple[list[Case], list[dict], list[str]]:
    """Every error case (as recorded and warped), the pure time-warp cases, the takes left out."""
    rng = np.random.default_rng(SEED)
    cases, pure, short = [], [], []
    count = 0
    for collection, paths in takes(data).items():
        for path in paths:
            original = load(path)
            if original.duration_s < SPAN_S[1] + 2 * EDGE_S:
                short.append(path.name)
                continue
            for factor, delay in ((rng.uniform(*FACTORS), 0.0), (1.0, rng.uniform(0, DELAY_S)),
                                  (rng.uniform(*FACTORS), rng.uniform(0, DELAY_S))):
                result = motionscope.compare(original, delayed(played_slower(original, factor), delay))
                biggest = max(p.get("max_deg", 0.0) for p in result.parts.values())
                pure.append({"collection": collection, "take": path.name, "factor": factor, "delay_s": delay,
                             "max_deg": biggest, "score": result.score})
            for part in LIMBS:
                span = rng.uniform(*SPAN_S)
                middle = rng.uniform(span / 2 + EDGE_S, original.duration_s - span / 2 - EDGE_S)
                error = turned_copy(original, part, SIZES_DEG[count % 3], middle, span, count % len(TOWARD))
                count += 1
                for is_warped, copy in ((False, error), (True, warped(error, rng.uniform(*FACTORS), rng.uniform(0, DELAY_S)))):
                    result = motionscope.compare(original, copy.motion)
                    top = result.pose_findings[0] if result.pose_findings else None
                    found = "no finding" if top is None else f"{top.part} {top.value:.1f} deg {top.direction} at {top.time_s:.2f} s"
                    case = Case(collection, path.name, is_warped, copy, judged(copy, result), found)
                    cases.append(case)
                    if not all(case.verdict.values()):
                        progress(f"  miss {path.name} {'warped ' if is_warped else ''}{part} {copy.degrees:g} deg "
                                 f"{copy.direction} at {copy.middle_s:.2f} s over {copy.span_s:.2f} s: {found}")
    return cases, pure, short


def shares(cases: list[Case]) -> list[str]:
    """Per criterion, then all four, the share of ``cases`` met, in per cent."""
    met = [[c.verdict[k] for k in CRITERIA] for c in cases]
    per = np.mean(met, axis=0) * 100
    return [f"{v:.1f}" for v in per] + [f"{np.mean(np.all(met, axis=1)) * 100:.1f}"]


def report(cases: list[Case], pure: list[dict], short: list[str]) -> list[list[str]]:
    """Two subsections' lines: the error cases by collection, warp, size, direction and part; the pure warps."""
    groups: dict[str, list[Case]] = defaultdict(list)
    for case in cases:
        groups[f"{case.collection}, {'warped and delayed' if case.warped else 'as recorded'}"].append(case)
    header = ["cases", "copies", "part %", f"time (±{TIME_S:g} s) %", f"size (±{SIZE_SHARE:.0%} or {SIZE_DEG:g} deg) %",
              "direction %", "all four %"]
    by_group = [[name, str(len(g)), *shares(g)] for name, g in sorted(groups.items())]
    by_group.append(["all", str(len(cases)), *shares(cases)])
    totals = np.mean([[c.verdict[k] for k in CRITERIA] for c in cases], axis=0)
    met = "met" if np.all(totals >= GOAL) else "NOT met"

    def split(key) -> list[list[str]]:
        keyed: dict[str, list[Case]] = defaultdict(list)
        for case in cases:
            keyed[key(case)].append(case)
        return [[name, str(len(g)), *shares(g)] for name, g in sorted(keyed.items())]

    worst = max(pure, key=lambda p: p["max_deg"])
    lowest = min(pure, key=lambda p: p["score"])
    pure_ok = sum(p["max_deg"] <= PURE_MAX_DEG and p["score"] >= PURE_SCORE for p in pure)
    pure_rows = []
    for collection in sorted({p["collection"] for p in pure}):
        mine = [p for p in pure if p["collection"] == collection]
        pure_rows.append([collection, str(len(mine)), f"{max(p['max_deg'] for p in mine):.2f}",
                          f"{min(p['score'] for p in mine):.2f}",
                          str(sum(p["max_deg"] <= PURE_MAX_DEG and p["score"] >= PURE_SCORE for p in mine))])
    return [[
        "## Known errors put into real takes",
        "",
        f"{len({(c.collection, c.take) for c in cases})} takes ({len(short)} shorter than "
        f"{SPAN_S[1] + 2 * EDGE_S:g} s left out); each limb bone turned once per take by 10, 20 or 30 deg "
        f"(in turn), a sin^2 bump over {SPAN_S[0]:g}-{SPAN_S[1]:g} s, toward lower, higher, forward, back, out or in (in "
        f"turn, the next where the bone's pose does not move its end that way {CLEAR:g} times as far as along any other "
        "axis); compared as recorded, and "
        f"again played {FACTORS[0]:g}-{FACTORS[1]:g}x as long after 0-{DELAY_S:g} s of still time (seeded draws, "
        "`benchmarks/compare_errors.py`). The top finding is judged: its part, its time within "
        f"{TIME_S:g} s of the change's middle, its size within {SIZE_SHARE:.0%} (or {SIZE_DEG:g} deg), its direction "
        f"word the one the positions give. Goal: each at least {GOAL:.0%}: {met}.",
        "",
        *markdown_table(header, by_group),
        "",
        "By size:",
        "",
        *markdown_table(["turned by", *header[1:]], split(lambda c: f"{c.error.degrees:g} deg")),
        "",
        "By direction (the word the positions give):",
        "",
        *markdown_table(["direction", *header[1:]], split(lambda c: c.error.direction)),
        "",
        "By part:",
        "",
        *markdown_table(["part", *header[1:]], split(lambda c: c.error.part)),
        "",
    ], [
        "## Pure time-warps and delays",
        "",
        f"Each take against itself played {FACTORS[0]:g}-{FACTORS[1]:g}x as long, against itself after "
        f"0-{DELAY_S:g} s of still time, and both (drawn). Goal: no part above {PURE_MAX_DEG:g} deg and a score of at "
        f"least {PURE_SCORE:g}: {pure_ok} of {len(pure)} (largest part difference {worst['max_deg']:.2f} deg, "
        f"{worst['take']}; lowest score {lowest['score']:.2f}, {lowest['take']}).",
        "",
        *markdown_table(["collection", "cases", "largest part difference (deg)", "lowest score", "meeting both"], pure_rows),
        "",
    ]]


def progress(message: str) -> None:
    print(message, file=sys.stderr, flush=True)
