"""UI-PRMD: does ``compare``'s score tell a correct repetition from an incorrect one?

Issue 12's measure 2 (``docs/markers.md``). UI-PRMD (``ui-prmd/vicon`` in the shared data; its
README) has ten rehabilitation movements, each repeated by every subject once correctly and
once deliberately incorrectly, as Plug-in Gait marker tables (mm, Z up, 100 Hz, no header).
For each movement and subject, the reference is the *other* subjects' correct repetitions
(``compare``'s several references: a learner inside the correct performers' own spread is
not told to change), and every repetition of the subject, correct and incorrect, is scored.
Per movement, the ROC AUC of the score between correct and incorrect repetitions (the chance
that a correct one scores above an incorrect one; ties count half), over all its subjects;
then the mean over the movements. Goal: mean AUC at least 0.9 on the shared subjects (the data
README's s01-s05: every subject here; also given over the four in every movement, m03 lacking
s03). Beside ``score``, ``compare``'s ``deviation`` (how far the learner lies from the references
against how far they lie from one another), with ``mirror="auto"`` (a one-sided movement
recorded on either side) and as recorded, its ``range_deviation`` (the same for how far each
part turns) and ``combined_deviation`` (their sum, the headline).

A second figure, never the headline, for another protocol: an instructor names the parts that
matter. For each subject, the ``INSTRUCTOR_PARTS`` parts whose own ``deviation`` plus
``range_deviation`` best tells the *other* subjects' correct repetitions from their incorrect
ones (ROC AUC over their repetitions as scored above) are chosen, and the subject's
repetitions are scored by ``combined_deviation`` with ``parts=`` those parts. The subject's
own labels are not used; the other subjects' scores had the subject's correct repetitions
among their references.

    python benchmarks/bench_prmd.py [--write-results]

Data: ``$MOTIONSCOPE_DATA`` or ``../shared/data`` beside the repository, read in place.
"""

from __future__ import annotations

import argparse
import importlib.metadata
import re
import sys
import time
from collections import defaultdict

import numpy as np
from bench_compare import DATA
from bench_load import machine
from results import commit, markdown_table, write_section

import motionscope
from motionscope.comparison.run import MIN_DURATION_S

SECTION = "# Markers: UI-PRMD correct against incorrect"
FOLDER = DATA / "ui-prmd" / "vicon"
NAME = re.compile(r"m(?P<movement>\d\d)_s(?P<subject>\d\d)_e(?P<repetition>\d\d)_positions(?P<incorrect>_inc)?\.txt\.gz")
READING = {"markers": "plug-in-gait", "fps": 100.0, "units": "mm"}
"""How UI-PRMD's tables are read: the order, rate and units its README gives."""
EVERY_MOVEMENT = {"01", "02", "04", "05"}
"""The subjects with repetitions in every movement (m03 lacks s03)."""
INSTRUCTOR_PARTS = 3
"""How many parts the instructor names (fixed before measuring, not tuned)."""
MOVEMENTS = {
    "01": "deep squat", "02": "hurdle step", "03": "inline lunge", "04": "side lunge", "05": "sit to stand",
    "06": "standing active straight leg raise", "07": "standing shoulder abduction", "08": "standing shoulder extension",
    "09": "standing shoulder internal-external rotation", "10": "standing shoulder scaption",
}


VARIANTS = {
    "score": "`score` (all parts)",
    "arms": "`score` with `parts=\"arms\"`",
    "legs": "`score` with `parts=\"legs\"`",
    "distance": "`distance` (lower is better)",
    "top": "the top finding's size (deg; none: 0)",
    "largest": "mean of the 3 largest parts' `mean_deg`",
    "deviation": "`deviation` with `mirror=\"auto\"` (lower is better)",
    "unweighted": "the plain mean of the parts' and reaches' `deviation`, `mirror=\"auto\"`",
    "recorded": "`deviation` as recorded, `mirror=False`",
    "range": "`range_deviation` with `mirror=\"auto\"` (lower is better)",
    "combined": "`combined_deviation` (`deviation` + `range_deviation`) with `mirror=\"auto\"` (lower is better)",
}
"""What is ranked: each is turned so that higher means nearer the correct performers."""


def repetitions(movements: list[str] | None) -> tuple[dict[str, list[tuple[str, bool, motionscope.Motion]]], list[str], list[str]]:
    """Movement -> [(subject, correct, motion), ...] for every file of the folder (only
    ``movements`` if given); the names of the takes with frames left missing (``compare``
    skips those frames and says so in ``skipped``), and of those left out, whose complete
    frames last less than ``compare``'s minimum."""
    found: dict[str, list] = defaultdict(list)
    gapped, short = [], []
    for path in sorted(FOLDER.glob("*/*.txt.gz")):
        name = NAME.fullmatch(path.name)
        if name is None or (movements and name["movement"] not in movements):
            continue
        motion = motionscope.load(path, **READING)
        if motion.missing_frames.any():
            gapped.append(path.name)
            if (np.count_nonzero(~motion.missing_frames) - 1) / motion.fps < MIN_DURATION_S:
                short.append(path.name)
                continue
        found[name["movement"]].append((name["subject"], name["incorrect"] is None, motion))
    return found, gapped, short


def short_name(file_name: str) -> str:
    """``m01_s05_e01`` for ``m01_s05_e01_positions.txt.gz``, ``m01_s05_e01_inc`` for its incorrect one."""
    return file_name.replace("_positions", "").removesuffix(".txt.gz")


def auc(correct: list[float], incorrect: list[float]) -> float:
    """The chance that a correct repetition's score is above an incorrect one's (ties: half)."""
    a, b = np.asarray(correct)[:, None], np.asarray(incorrect)[None, :]
    return float(np.mean((a > b) + 0.5 * (a == b)))


def measured(references: list[motionscope.Motion], motion: motionscope.Motion) -> tuple[dict[str, float], dict[str, float]]:
    """Every variant of ``VARIANTS`` for one repetition, higher meaning nearer the references;
    and part -> its own ``deviation`` plus ``range_deviation`` (``mirror="auto"``; the parts
    that have both), what ``combined_deviation`` would be with ``parts=[part]``."""
    result = motionscope.compare(references, motion)
    either_side = motionscope.compare(references, motion, mirror="auto")
    largest = sorted((m["mean_deg"] for m in result.parts.values() if "mean_deg" in m), reverse=True)[:3]
    deviations = [m["deviation"] for m in either_side.parts.values() if m.get("deviation") is not None]
    alone = {
        name: m["deviation"] + m["range_deviation"] for name, m in either_side.parts.items()
        if m.get("deviation") is not None and m.get("moved_deg", 0.0) > 0.0 and m.get("range_deviation") is not None
    }
    return {
        "score": result.score,
        "arms": motionscope.compare(references, motion, parts="arms").score,
        "legs": motionscope.compare(references, motion, parts="legs").score,
        "distance": -result.distance,
        "top": -max((f.value for f in result.findings if f.unit == "deg"), default=0.0),
        "largest": -float(np.mean(largest)),
        "deviation": -float(either_side.deviation if either_side.deviation is not None else np.inf),
        "unweighted": -float(np.mean(deviations)),
        "recorded": -float(result.deviation if result.deviation is not None else np.inf),
        "range": -float(either_side.range_deviation if either_side.range_deviation is not None else np.inf),
        "combined": -float(either_side.combined_deviation if either_side.combined_deviation is not None else np.inf),
    }, alone


def scored(takes: list[tuple[str, bool, motionscope.Motion]]) -> list[tuple[str, bool, dict[str, float], dict[str, float]]]:
    """Every repetition measured against the other subjects' correct repetitions, in the order
    of ``takes``: [(subject, correct, variants, each part alone), ...]."""
    found = []
    for s, correct, motion in takes:
        references = [other for t, good, other in takes if t != s and good]
        found.append((s, correct, *measured(references, motion)))
    return found


def instructed(
    takes: list[tuple[str, bool, motionscope.Motion]], found: list[tuple[str, bool, dict[str, float], dict[str, float]]]
) -> tuple[list[tuple[str, bool, float]], dict[str, tuple[str, ...]]]:
    """The instructor's protocol: for each subject, the ``INSTRUCTOR_PARTS`` parts that alone
    best tell the other subjects' correct repetitions from their incorrect ones, and each of the
    subject's repetitions scored by ``combined_deviation`` with ``parts=`` them (higher: nearer);
    [(subject, correct, value), ...] and subject -> the parts chosen."""
    chosen, values = {}, []
    for subject in sorted({s for s, _, _ in takes}):
        others = [(correct, alone) for s, correct, _, alone in found if s != subject]
        names = sorted(set.intersection(*(set(alone) for _, alone in others)))
        telling = {
            name: auc([-a[name] for c, a in others if c], [-a[name] for c, a in others if not c]) for name in names
        }
        chosen[subject] = tuple(sorted(names, key=lambda name: -telling[name])[:INSTRUCTOR_PARTS])
        references = [motion for s, correct, motion in takes if s != subject and correct]
        for s, correct, motion in takes:
            if s == subject:
                result = motionscope.compare(references, motion, mirror="auto", parts=list(chosen[subject]))
                values.append((s, correct, -float(result.combined_deviation if result.combined_deviation is not None else np.inf)))
    return values, chosen


def aucs(found: list[tuple[str, bool, dict[str, float], dict[str, float]]], subjects: set[str] | None = None) -> dict[str, float]:
    """Variant -> the ROC AUC between the correct and incorrect repetitions (of ``subjects`` only, if given)."""
    kept = [(correct, values) for s, correct, values, _ in found if subjects is None or s in subjects]
    return {
        variant: auc([v[variant] for c, v in kept if c], [v[variant] for c, v in kept if not c]) for variant in VARIANTS
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write-results", action="store_true", help="write the section into RESULTS.md")
    parser.add_argument("--movements", nargs="+", metavar="NN", help="only these movements (01 to 10)")
    args = parser.parse_args()
    started = time.perf_counter()
    takes, gapped, short = repetitions(args.movements)
    rows, per_movement, halves = [], [], {"odd": [], "even": []}
    second_rows, second = [], {"combined": [], "combined in every movement": [], "instructor": [], "instructor in every movement": []}
    for movement, movement_takes in sorted(takes.items()):
        found = scored(movement_takes)
        values = aucs(found)
        per_movement.append(values)
        by_instructor, chosen = instructed(movement_takes, found)
        these = {
            "combined": values["combined"],
            "combined in every movement": aucs(found, EVERY_MOVEMENT)["combined"],
            "instructor": auc([v for _, c, v in by_instructor if c], [v for _, c, v in by_instructor if not c]),
            "instructor in every movement": auc([v for s, c, v in by_instructor if c and s in EVERY_MOVEMENT],
                                                [v for s, c, v in by_instructor if not c and s in EVERY_MOVEMENT]),
        }
        for key, value in these.items():
            second[key].append(value)
        named = "; ".join(f"s{subject} {', '.join(parts)}" for subject, parts in chosen.items())
        second_rows.append([f"m{movement} {MOVEMENTS[movement]}", *(f"{these[k]:.3f}" for k in second), named])
        subjects = sorted({s for s, _, _ in movement_takes})
        for half, chosen in (("odd", set(subjects[0::2])), ("even", set(subjects[1::2]))):
            halves[half].append(aucs(found, chosen))
        correct = sum(c for _, c, _, _ in found)
        rows.append([f"m{movement} {MOVEMENTS[movement]}", str(len(subjects)), f"{correct} / {len(found) - correct}",
                     *(f"{values[v]:.3f}" for v in VARIANTS)])
        print(f"m{movement}: " + ", ".join(f"{v} {values[v]:.3f}" for v in VARIANTS), f"({time.perf_counter() - started:.0f} s)",
              file=sys.stderr)
    means = {v: float(np.mean([m[v] for m in per_movement])) for v in VARIANTS}
    second_means = {key: float(np.mean(values)) for key, values in second.items()}
    half_means = {half: {v: float(np.mean([m[v] for m in values])) for v in VARIANTS} for half, values in halves.items()}
    chosen = max(VARIANTS, key=lambda v: half_means["odd"][v])
    info = machine()
    lines = [
        SECTION,
        "",
        "For each movement and subject of `ui-prmd/vicon`, the reference is the other subjects' correct repetitions "
        "(several references), and each of the subject's repetitions is compared with them by `compare`; the ROC AUC "
        "between correct and incorrect repetitions, per movement over its subjects, of each measure below (turned so "
        "that higher means nearer the correct performers). Read with `--markers plug-in-gait --fps 100 --units mm`. "
        "Goal: mean AUC at least 0.9 on the shared subjects (the data README's s01-s05, every subject here).",
        "",
        *(f"- `{v}`: {text}" for v, text in VARIANTS.items()),
        "",
        *markdown_table(["movement", "subjects", "correct / incorrect", *VARIANTS], rows),
        f"| **mean** | | | {' | '.join(f'**{means[v]:.3f}**' for v in VARIANTS)} |",
        "",
        "Chosen on half the subjects (the 1st, 3rd, ... of each movement), reported on the other half: "
        + ", ".join(f"`{v}` {half_means['odd'][v]:.3f} / {half_means['even'][v]:.3f}" for v in VARIANTS)
        + f". Best on the first half: `{chosen}`, mean AUC on the other half **{half_means['even'][chosen]:.3f}** "
        f"(goal 0.9, {'met' if half_means['even'][chosen] >= 0.9 else 'NOT met'}); `score` alone: {means['score']:.3f} over all "
        f"({'met' if means['score'] >= 0.9 else 'NOT met'}); `deviation` alone: {means['deviation']:.3f} over all, "
        f"{half_means['even']['deviation']:.3f} on the other half ({'met' if means['deviation'] >= 0.9 else 'NOT met'}).",
        "",
        f"**Headline: `combined_deviation`, mean AUC {means['combined']:.3f} over the shared subjects "
        f"(goal 0.9, {'met' if means['combined'] >= 0.9 else 'NOT met'}); {second_means['combined in every movement']:.3f} over the "
        f"subjects in every movement ({', '.join(f's{s}' for s in sorted(EVERY_MOVEMENT))}).**",
        "",
        "A second figure, another protocol (not the issue's): *an instructor names the parts that matter*. For each subject, "
        f"the {INSTRUCTOR_PARTS} parts whose own `deviation` + `range_deviation` best tells the other subjects' correct "
        "repetitions from their incorrect ones (ROC AUC over their repetitions as scored above, whose references held the "
        "subject's correct ones) are chosen; the subject's repetitions are scored by `combined_deviation` with `parts=` them. "
        "Beside it, `combined_deviation` over every part, over all subjects and over those in every movement.",
        "",
        *markdown_table(["movement", "combined", "combined, in every movement", "instructor's parts",
                         "instructor's parts, in every movement", "parts chosen per subject"], second_rows),
        f"| **mean** | {' | '.join(f'**{second_means[k]:.3f}**' for k in second)} | |",
        "",
        f"Takes with frames left missing (compared over their complete frames, `compare`'s `skipped`): {len(gapped)}"
        + (f" ({', '.join(short_name(name) for name in gapped)})" if gapped else "")
        + f"; left out, with less than {MIN_DURATION_S:g} s of complete frames (`compare` refuses them): {len(short)}"
        + (f" ({', '.join(short_name(name) for name in short)})." if short else "."),
        "",
        f"- motionscope {importlib.metadata.version('motionscope')} at {commit()}; Python {info['python']}, numpy {info['numpy']}; "
        f"{info['cpu']}, {info['cores']} cores; {info['os']}; {time.perf_counter() - started:.0f} s.",
        "",
    ]
    text = "\n".join(lines)
    print(text)
    if args.write_results and not args.movements:
        write_section(text)


if __name__ == "__main__":
    main()
