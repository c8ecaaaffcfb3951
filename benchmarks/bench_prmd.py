"""UI-PRMD: does ``compare``'s score tell a correct repetition from an incorrect one?

Issue 12's measure 2 (``docs/markers.md``). UI-PRMD (``ui-prmd/vicon`` in the shared data; its
README) has ten rehabilitation movements, each repeated by every subject once correctly and
once deliberately incorrectly, as Plug-in Gait marker tables (mm, Z up, 100 Hz, no header).
For each movement and subject, the reference is the *other* subjects' correct repetitions
(``compare``'s several references: a learner inside the correct performers' own spread is
not told to change), and every repetition of the subject, correct and incorrect, is scored.
Per movement, the ROC AUC of the score between correct and incorrect repetitions (the chance
that a correct one scores above an incorrect one; ties count half), over all its subjects;
then the mean over the movements. Goal: mean AUC at least 0.9.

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
from pathlib import Path

import numpy as np
from bench_compare import DATA
from bench_load import machine
from results import commit, markdown_table, write_section

import motionscope

SECTION = "# Markers: UI-PRMD correct against incorrect"
FOLDER = DATA / "ui-prmd" / "vicon"
NAME = re.compile(r"m(?P<movement>\d\d)_s(?P<subject>\d\d)_e(?P<repetition>\d\d)_positions(?P<incorrect>_inc)?\.txt\.gz")
READING = {"markers": "plug-in-gait", "fps": 100.0, "units": "mm"}
"""How UI-PRMD's tables are read: the order, rate and units its README gives."""
MOVEMENTS = {
    "01": "deep squat", "02": "hurdle step", "03": "inline lunge", "04": "side lunge", "05": "sit to stand",
    "06": "standing active straight leg raise", "07": "standing shoulder abduction", "08": "standing shoulder extension",
    "09": "standing shoulder internal-external rotation", "10": "standing shoulder scaption",
}


def repetitions() -> dict[str, list[tuple[str, bool, motionscope.Motion]]]:
    """Movement -> [(subject, correct, motion), ...] for every file of the folder."""
    found: dict[str, list] = defaultdict(list)
    for path in sorted(FOLDER.glob("*/*.txt.gz")):
        name = NAME.fullmatch(path.name)
        if name is None:
            continue
        motion = motionscope.load(path, **READING)
        found[name["movement"]].append((name["subject"], name["incorrect"] is None, motion))
    return found


def auc(correct: list[float], incorrect: list[float]) -> float:
    """The chance that a correct repetition's score is above an incorrect one's (ties: half)."""
    a, b = np.asarray(correct)[:, None], np.asarray(incorrect)[None, :]
    return float(np.mean((a > b) + 0.5 * (a == b)))


def scored(takes: list[tuple[str, bool, motionscope.Motion]]) -> tuple[list[float], list[float]]:
    """Every repetition's score against the other subjects' correct repetitions: (correct, incorrect)."""
    scores: dict[bool, list[float]] = {True: [], False: []}
    for subject in sorted({s for s, _, _ in takes}):
        references = [motion for s, correct, motion in takes if s != subject and correct]
        for s, correct, motion in takes:
            if s == subject:
                scores[correct].append(motionscope.compare(references, motion).score)
    return scores[True], scores[False]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write-results", action="store_true", help="write the section into RESULTS.md")
    args = parser.parse_args()
    started = time.perf_counter()
    rows, aucs = [], []
    for movement, takes in sorted(repetitions().items()):
        correct, incorrect = scored(takes)
        value = auc(correct, incorrect)
        aucs.append(value)
        subjects = len({s for s, _, _ in takes})
        rows.append([f"m{movement} {MOVEMENTS[movement]}", str(subjects), f"{len(correct)} / {len(incorrect)}",
                     f"{np.median(correct):.1f}", f"{np.median(incorrect):.1f}", f"{value:.3f}"])
        print(f"m{movement}: AUC {value:.3f}", file=sys.stderr)
    mean = float(np.mean(aucs))
    info = machine()
    lines = [
        SECTION,
        "",
        f"For each movement and subject of `ui-prmd/vicon`, the reference is the other subjects' correct repetitions "
        f"(several references), and each of the subject's repetitions is scored by `compare`; the ROC AUC of the score "
        f"between correct and incorrect repetitions, per movement over its subjects. Read with "
        f"`--markers plug-in-gait --fps 100 --units mm`. Goal: mean AUC at least 0.9.",
        "",
        *markdown_table(["movement", "subjects", "repetitions correct / incorrect", "median score, correct",
                         "median score, incorrect", "AUC"], rows),
        "",
        f"Mean AUC over the {len(aucs)} movements: **{mean:.3f}** (goal 0.9, {'met' if mean >= 0.9 else 'NOT met'}).",
        "",
        f"- motionscope {importlib.metadata.version('motionscope')} at {commit()}; Python {info['python']}, numpy {info['numpy']}; "
        f"{info['cpu']}, {info['cores']} cores; {info['os']}; {time.perf_counter() - started:.0f} s.",
        "",
    ]
    text = "\n".join(lines)
    print(text)
    if args.write_results:
        write_section(text)


if __name__ == "__main__":
    main()
