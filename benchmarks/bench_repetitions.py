"""Repetitions: every occurrence of a reference found in a longer take, on real recordings.

``motionscope.repetitions`` (``docs/compare.md``, "Repetitions"); these measures chose its
``CUTOFF``:

1. **HDM05 strung together.** For each clip of ``asf_amc/hdm05`` (11 classes, 3 actors), the
   search in one long take made of an actor's clips one after the other (in a seeded random
   order): *same actor* (that actor's other clips: a recording cut by the performer's own
   example) and *other actors* (each other actor's clips). A match counts as right when most
   of its frames belong to a clip of the query's class. At each cutoff: the matches kept, their
   precision, and their recall (right matches over the clips of the query's class in the take).
2. **CMU exercise, cut by example.** Two seconds from the middle of each labelled exercise of at
   least 4 s of one trial, searched in another trial of the same subject (the test's setup):
   the repetitions found, how many lie in the same exercise, and how many exercises found.
3. **Speed.** A Bandai take (8 s, 30 fps) 8, 75 and 225 times, each after 1 s of its first
   pose (1, 11 and 34 minutes): ``repetitions`` including each repetition's ``compare``, over
   ``--runs`` runs (median and spread).

Data: ``$MOTIONSCOPE_DATA`` or ``../shared/data`` beside the repository, read in place.

    python benchmarks/bench_repetitions.py [--write-results] [--only speed] [--runs 5]
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib.metadata
import resource
import sys

import numpy as np
from bench_compare import DATA, HDM05_NAME, Clip, clips
from bench_load import machine
from results import commit, markdown_table, write_section, write_subsections
from timing import add_runs_option, load_average, load_note, spread_time

import motionscope
from motionscope.comparison.parts import body_features
from motionscope.comparison.repetitions import CUTOFF, LONGEST, SEARCH_FPS, SHORTEST, matches
from motionscope.comparison.run import _stacked
from motionscope.labels import labelled_spans, step_labels

SECTION = "# Compare: repetitions"
CUTOFFS = (0.25, 0.3, 0.35, 0.4, 0.45, 0.5)
EXERCISE_PAIRS = [("14_14", "14_20"), ("14_20", "14_14"), ("13_29", "13_31"), ("13_30", "13_29")]
SPEED_COPIES = (8, 75, 225)
WAVE = "bvh/bandai-2/dataset-2_wave-both-hands_elderly_002.bvh"


def progress(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def searched(clip: Clip) -> np.ndarray:
    """The clip's stacked features at the search rate (HDM05 is 120 fps: every 4th frame)."""
    features = body_features(clip.motion)
    return _stacked(features.resampled(features.fps / round(features.fps / SEARCH_FPS)), list(features.directions))


def strung(collection: list[Clip], features: dict[str, np.ndarray], seed: int) -> tuple[np.ndarray, np.ndarray]:
    """The clips' features one after the other in a seeded order, and each row's class."""
    order = np.random.default_rng(seed).permutation(len(collection))
    rows = np.concatenate([features[collection[i].name] for i in order])
    labels = np.concatenate([[collection[i].label] * len(features[collection[i].name]) for i in order])
    return rows, labels


def kept_at_cutoffs(query: Clip, rows: np.ndarray, labels: np.ndarray, relevant: int, features) -> np.ndarray:
    """``(len(CUTOFFS), 3)``: per cutoff, the matches kept, the right ones, and the relevant clips."""
    seconds = (len(features[query.name]) - 1) / SEARCH_FPS
    found = matches(features[query.name], rows, SEARCH_FPS, (max(SHORTEST * seconds, 1.0), LONGEST * seconds), max(CUTOFFS))
    right = []
    for start, end, distance in found:
        classes, counts = np.unique(labels[start:end + 1], return_counts=True)
        right.append((distance, classes[np.argmax(counts)] == query.label))
    return np.array([
        [sum(d <= cutoff for d, _ in right), sum(d <= cutoff and ok for d, ok in right), relevant] for cutoff in CUTOFFS
    ])


def hdm05() -> dict[str, np.ndarray]:
    """Per setting ("same actor", "other actors"): the summed ``kept_at_cutoffs``."""
    collection, _ = clips(DATA / "asf_amc/hdm05", HDM05_NAME, ".amc")
    features = {clip.name: searched(clip) for clip in collection}
    actors = sorted({clip.group for clip in collection})
    totals = {"same actor": np.zeros((len(CUTOFFS), 3)), "other actors": np.zeros((len(CUTOFFS), 3))}
    for number, query in enumerate(collection):
        progress(f"  HDM05 query {number + 1}/{len(collection)}")
        for actor in actors:
            others = [clip for clip in collection if clip.group == actor and clip.name != query.name]
            rows, labels = strung(others, features, number)
            relevant = sum(clip.label == query.label for clip in others)
            setting = "same actor" if actor == query.group else "other actors"
            totals[setting] += kept_at_cutoffs(query, rows, labels, relevant, features)
    return totals


def exercise(trial: str) -> tuple[motionscope.Motion, np.ndarray]:
    folder = DATA / "asf_amc/cmu_exercise"
    motion = motionscope.load(folder / f"amc/{trial}.amc", skeleton=DATA / "asf_amc/cmu/02.asf")
    return motion, step_labels(folder / f"truelabels/{trial}.txt", motion.n_frames)


def cmu_exercise() -> dict[str, int]:
    counts = dict.fromkeys(("windows", "found", "in the same exercise", "exercises in the take", "of them found",
                            "exercises not in the take", "of them found (wrongly)"), 0)
    for reference_trial, take_trial in EXERCISE_PAIRS:
        (reference, reference_labels), (take, take_labels) = exercise(reference_trial), exercise(take_trial)
        for start, stop, label in labelled_spans(reference_labels):
            if stop - start < 4 * reference.fps:
                continue
            middle = (start + stop) // 2
            found = motionscope.repetitions(reference.segment(middle - int(reference.fps), middle + int(reference.fps)), take)
            counts["windows"] += 1
            counts["found"] += len(found)
            for repetition in found:
                classes, frames = np.unique(take_labels[repetition.start_frame:repetition.end_frame + 1], return_counts=True)
                counts["in the same exercise"] += classes[np.argmax(frames)] == label
            present = label in take_labels
            counts["exercises in the take" if present else "exercises not in the take"] += 1
            counts["of them found" if present else "of them found (wrongly)"] += bool(found)
    return counts


def speed(runs: int) -> tuple[list[list[str]], str]:
    """The speed table's rows (each length timed over ``runs`` after a warm-up) and a note of the
    machine's load average at the start and the end."""
    start_load = load_average()
    wave = motionscope.load(DATA / WAVE)
    pause = np.zeros(int(round(wave.fps)), dtype=np.intp)
    rows = []
    for copies in SPEED_COPIES:
        frames = np.concatenate([np.concatenate([pause, np.arange(wave.n_frames)]) for _ in range(copies)])
        take = dataclasses.replace(wave, positions=wave.positions[frames], channel_values=wave.channel_values[frames])
        found: dict[str, list] = {}
        seconds = spread_time(lambda _, take=take, found=found: found.update(last=motionscope.repetitions(wave, take)), runs)
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        rows.append([f"{take.duration_s / 60:.1f}", f"{take.n_frames:,}", f"{len(found['last'])} of {copies}", f"{seconds:.2f}",
                     f"{peak:,.0f}"])
        progress(f"  speed {copies} copies: {seconds:.2f} s")
    return rows, load_note(start_load)


def report_speed(timed: tuple[list[list[str]], str], runs: int, info: dict) -> list[str]:
    rows, loads = timed
    return [
        "## Speed",
        "",
        f"`python benchmarks/bench_repetitions.py {' '.join(sys.argv[1:])}`, {info['date']}, at commit {commit()}. "
        "A Bandai take (8 s, 30 fps) again and again with 1 s of its first pose before each; `repetitions` "
        f"with each repetition's `compare`, median of {runs} runs after a warm-up, in square brackets the spread over "
        f"the runs (min-max); peak memory is the process's high-water mark. {loads}",
        "",
        *markdown_table(["minutes", "frames", "found", "seconds", "peak memory (MiB)"], rows),
        "",
    ]


def header(info: dict) -> list[str]:
    return [
        SECTION,
        "",
        f"`python benchmarks/bench_repetitions.py {' '.join(sys.argv[1:])}`, {info['date']}, at commit {commit()}; "
        f"motionscope {importlib.metadata.version('motionscope')}, dtaidistance {importlib.metadata.version('dtaidistance')}; "
        f"{info['cpu']}, {info['cores']} cores. `docs/compare.md` explains the method.",
        "",
    ]


def report(totals: dict[str, np.ndarray], exercises: dict[str, int], speed_lines: list[str], info: dict) -> str:
    rows = []
    for setting, table in totals.items():
        for cutoff, (kept, right, relevant) in zip(CUTOFFS, table):
            chosen = " (CUTOFF)" if cutoff == CUTOFF else ""
            rows.append([f"{setting}, {cutoff:g}{chosen}", f"{kept:,.0f}", f"{right / max(kept, 1):.3f}", f"{right / relevant:.3f}"])
    lines = [
        *header(info),
        "## HDM05 strung together",
        "",
        "Each clip searched in one long take of an actor's clips (seeded order): the same actor's other clips, "
        "or another actor's. A match is right when most of its frames are of a clip of the query's class; recall "
        "is right matches over the clips of that class in the take.",
        "",
        *markdown_table(["take, cutoff", "matches kept", "precision", "recall"], rows),
        "",
        "## CMU exercise, cut by example",
        "",
        "Two seconds from the middle of each labelled exercise (at least 4 s) of one trial, searched in another "
        f"trial of the same subject ({', '.join(f'{a} in {b}' for a, b in EXERCISE_PAIRS)}).",
        "",
        *markdown_table(["count", "value"], [[name, str(value)] for name, value in exercises.items()]),
        "",
        *speed_lines,
    ]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write-results", action="store_true", help="Write the section into benchmarks/RESULTS.md.")
    parser.add_argument("--only", choices=["speed"], help="measure and write only the speed part, keeping the others")
    add_runs_option(parser, what="timed runs of each length in the speed part")
    args = parser.parse_args()
    info = machine()
    progress("speed")
    speed_lines = report_speed(speed(args.runs), args.runs, info)
    if args.only == "speed":
        text = "\n".join([SECTION, "", *speed_lines])
        print(text)
        if args.write_results:
            write_subsections(text, keep_head=True)
        return
    progress("CMU exercise")
    exercises = cmu_exercise()
    progress("HDM05")
    text = report(hdm05(), exercises, speed_lines, info)
    print(text)
    if args.write_results:
        write_section(text)


if __name__ == "__main__":
    main()
