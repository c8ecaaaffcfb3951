"""Comparison: the same movement found among other people's and styles' takes, and speed.

Issue 10's measures 2 and 3 of ``motionscope.compare`` (``docs/compare.md``):

1. **HDM05, other actors.** For each clip of ``asf_amc/hdm05`` (11 classes, 3 actors), the
   clips of the *other* actors ranked by ``distance`` (the clip as the reference, each
   candidate as the take): precision at 1 (the nearest is of the same class) and mean average
   precision. Clips shorter than 1 s, which ``compare`` refuses, are left out and counted.
2. **Bandai, other styles.** For each take of ``bvh/bandai-1`` and ``bvh/bandai-2`` (the name
   is ``dataset-N_<content>_<style>_<nnn>.bvh``), the takes of the same dataset in the *other*
   styles ranked by ``distance``: precision at 1 (the nearest has the same content).
3. **Speed.** ``compare`` of two 1,000 / 10,000 / 50,000 / 200,000-frame takes (the seeded
   CMU-style BVH of ``bench_load.py``, two seeds), loading untimed, median and spread of the runs after a
   warm-up, each length in a fresh process so that its peak memory is its own; at 10,000
   frames also with the alignment searching the whole band, as before the pyramid.
4. **Known errors put into real takes** (issue 10's measure 1, ``compare_errors.py``): copies of
   Bandai, CMU and HDM05 takes with one bone turned, as recorded and time-warped and delayed;
   and the takes only time-warped and delayed.

Every clip is loaded once; each pair is one ``compare`` call with its defaults.
Data: ``$MOTIONSCOPE_DATA`` or ``../shared/data`` beside the repository, read in place.

    python benchmarks/bench_compare.py [--write-results] [--every N] [--runs N] [--only PART ...]

``--only`` measures some parts (``speed``, ``hdm05``, ``bandai``, ``errors``); written, they
replace their own subsections of the section and keep the others.
"""

from __future__ import annotations

import argparse
import functools
import importlib.metadata
import multiprocessing
import os
import re
import resource
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import compare_errors
import numpy as np
from bench_load import machine, write_cmu_bvh
from results import RESULTS, commit, markdown_table, write_subsections
from timing import Spread, add_runs_option, goal, load_average, load_note, spread_time

import motionscope
from motionscope.comparison import run
from motionscope.comparison.align import MAX_BAND_CELLS, align
from motionscope.comparison.run import MIN_DURATION_S
from motionscope.io import load
from motionscope.motion import Motion

REPO = Path(__file__).resolve().parents[1]
SECTION = "# Compare"
INTRO = "`compare` with its defaults; `docs/compare.md` explains the method. Each part says how, when and on what it was measured."
DATA = Path(os.environ.get("MOTIONSCOPE_DATA", REPO.parent / "shared" / "data"))
HDM05_NAME = re.compile(r"HDM_(?P<group>[a-z]+)_(?P<label>[A-Za-z0-9]+)_\d+_120\.amc")
BANDAI_NAME = re.compile(r"dataset-\d_(?P<label>[a-z-]+)_(?P<group>[a-z-]+)_\d+\.bvh")
HDM05_GOAL, BANDAI_GOAL = 0.95, 0.9
SPEED_FRAMES = (1_000, 10_000, 50_000, 200_000)
SPEED_GOAL_FRAMES, SPEED_GOAL_S = 10_000, 1.0
PARTS = ("speed", "hdm05", "bandai", "errors")
WHOLE_BAND_FRAMES = (10_000,)
"""Lengths also measured with the whole band searched (the alignment before the pyramid;
below ``MAX_BAND_CELLS`` both are the same; at 50,000 frames it needs 10 GB)."""
BEFORE = "31 s and 9.9 GB at 50,000 frames (commit 26b39d7)"
"""The whole band at 50,000 frames, from the run before the pyramid."""


@dataclass(frozen=True)
class Clip:
    """A loaded take with its label (class or content) and group (actor or style)."""

    name: str
    label: str
    group: str
    motion: Motion


@dataclass(frozen=True)
class Retrieval:
    """Nearest-neighbour results of one collection.

    Attributes:
        queries: how many clips were queried; hits: those whose nearest candidate shares the label.
        reachable: queries with at least one candidate of their label (the others cannot hit).
        average_precision: per query with at least one relevant candidate.
        pairs: ``compare`` calls made; seconds: their wall time.
        left_out: clips too short to compare.
    """

    clips: int
    queries: int
    hits: int
    reachable: int
    average_precision: list[float]
    pairs: int
    seconds: float
    left_out: list[str]

    @property
    def precision_at_1(self) -> float:
        return self.hits / self.queries


def clips(folder: Path, pattern: re.Pattern, suffix: str) -> tuple[list[Clip], list[str]]:
    """Every file of ``folder`` matching ``pattern``, loaded once; those too short apart."""
    kept, short = [], []
    for path in sorted(folder.glob(f"*{suffix}")):
        named = pattern.fullmatch(path.name)
        if named is None:
            raise SystemExit(f"{path}: name does not match {pattern.pattern}")
        motion = load(path)
        if motion.duration_s < MIN_DURATION_S:
            short.append(path.name)
            continue
        kept.append(Clip(path.name, named["label"], named["group"], motion))
    return kept, short


def average_precision(relevant_in_rank_order: np.ndarray) -> float:
    """Mean over the relevant candidates of the precision at their rank."""
    ranks = np.flatnonzero(relevant_in_rank_order) + 1
    return float(np.mean(np.arange(1, len(ranks) + 1) / ranks))


def retrieval(collection: list[Clip], short: list[str], every: int) -> Retrieval:
    """Each ``every``-th clip against the clips of the other groups, nearest by ``distance``."""
    start = time.perf_counter()
    hits = pairs = 0
    precisions = []
    queries = collection[::every]
    for query in queries:
        candidates = [clip for clip in collection if clip.group != query.group]
        distances = np.array([motionscope.compare(query.motion, c.motion).distance for c in candidates])
        pairs += len(candidates)
        order = np.argsort(distances, kind="stable")
        relevant = np.array([candidates[i].label == query.label for i in order])
        hits += bool(relevant[0])
        if relevant.any():
            precisions.append(average_precision(relevant))
    return Retrieval(
        len(collection), len(queries), hits, len(precisions), precisions, pairs, time.perf_counter() - start, short
    )


def report_retrieval(title: str, results: dict[str, Retrieval], goal: float, what: str, every: int) -> list[str]:
    rows = []
    for name, r in results.items():
        met = "met" if r.precision_at_1 >= goal else "NOT met"
        rows.append([
            name, str(r.clips), str(len(r.left_out)), str(r.queries), f"{r.precision_at_1:.3f} ({met})",
            f"{r.reachable / r.queries:.3f}", f"{np.mean(r.average_precision):.3f}", f"{r.pairs:,}", f"{r.seconds:.0f}",
        ])
    sampled = "every clip queried" if every == 1 else f"every {every}th clip (in name order) queried"
    return [
        f"## {title}",
        "",
        f"Nearest by `distance` among the clips of the other {what}; {sampled}, against all the "
        f"others' clips. Goal: precision at 1 at least {goal}. Clips shorter than "
        f"{MIN_DURATION_S:g} s (refused by `compare`) are left out. A query none of whose candidates has its "
        "label cannot hit: the share of those that can is the highest precision at 1 any distance could reach.",
        "",
        *markdown_table(
            ["collection", "clips", "left out (< 1 s)", "queries", "precision at 1", "highest reachable",
             "mean average precision",
             "pairs compared", "seconds"],
            rows,
        ),
        "",
    ]


def speed(runs: int) -> tuple[dict[tuple[int, bool], tuple[Spread, float]], str]:
    """Per length and whether the whole band is searched: seconds of ``compare`` on two takes
    over ``runs`` (loading untimed) and the peak resident memory of the process that measured it,
    MiB; each in a fresh process. And a note of the machine's load average at the start and the
    end (other work on its cores slows every figure)."""
    measured = {}
    load_before = load_average()
    spawn = multiprocessing.get_context("spawn")
    for frames in SPEED_FRAMES:
        for whole_band in (False, True) if frames in WHOLE_BAND_FRAMES else (False,):
            with spawn.Pool(1) as pool:
                measured[frames, whole_band] = pool.apply(speed_of, (frames, runs, whole_band))
            seconds, peak = measured[frames, whole_band]
            progress(f"  {frames} frames{' (whole band)' if whole_band else ''}: {seconds:.3f} s, peak {peak:.0f} MiB")
    return measured, load_note(load_before)


def speed_of(frames: int, runs: int, whole_band: bool) -> tuple[Spread, float]:
    """In a process of its own: the seconds of ``compare`` over ``runs`` on two ``frames``-long takes and
    the process's peak resident memory after it, MiB."""
    if whole_band:
        run.align = functools.partial(align, max_cells=sys.maxsize)
    with tempfile.TemporaryDirectory() as folder:
        paths = [Path(folder) / f"take_{frames}_{seed}.bvh" for seed in (1, 2)]
        for seed, path in zip((1, 2), paths):
            write_cmu_bvh(path, frames, seed)
        reference, take = (load(path) for path in paths)
    seconds = spread_time(lambda pair: motionscope.compare(*pair), runs, lambda pair=(reference, take): pair)
    return seconds, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def report_speed(measured: dict[tuple[int, bool], tuple[Spread, float]], loads: str, runs: int,
                 info: dict) -> list[str]:
    at_goal = measured[SPEED_GOAL_FRAMES, False][0]
    first = measured[SPEED_FRAMES[0], False][0]
    rows = [
        [f"{frames:,}", "whole band (before)" if whole_band else "default", f"{seconds:.3f}", f"{seconds.over(first):.1f}",
         f"{peak:,.0f}"]
        for (frames, whole_band), (seconds, peak) in measured.items()
    ]
    return [
        "## Speed",
        "",
        f"`compare` (defaults) of two takes of the seeded CMU-style BVH of `bench_load.py` (120 fps, "
        f"seeds 1 and 2: unrelated motions), loading untimed; median of {runs} runs after a warm-up, each length "
        "in a fresh process, in square brackets the spread over the runs (min-max; for the ratio, the fastest "
        "run over the 1,000 frames' slowest and back); the peak memory is that process's resident high-water mark (Python, numpy and the "
        f"takes included). Takes whose band has more than {MAX_BAND_CELLS:,} cells (here 10,000 frames and "
        "more) are aligned through the pyramid (`docs/compare.md`); \"whole band\" is the alignment before it, "
        f"searching the band whole ({BEFORE}). "
        f"{loads} Goal: at most {SPEED_GOAL_S:g} s at {SPEED_GOAL_FRAMES:,} frames: {at_goal:.3f} s, "
        f"goal {goal(at_goal, SPEED_GOAL_S)}.",
        "",
        *markdown_table(["frames", "alignment", "seconds", f"x {SPEED_FRAMES[0]:,} frames",
                         "peak memory of the process (MiB)"], rows),
        "",
    ]


def provenance(info: dict) -> list[str]:
    """How, when, at which commit and on what a part was measured: its lines after its heading."""
    return [
        f"`python benchmarks/{Path(sys.argv[0]).name} {' '.join(sys.argv[1:])}`, {info['date']}, at commit {commit()}; "
        f"motionscope {importlib.metadata.version('motionscope')}, dtaidistance "
        f"{importlib.metadata.version('dtaidistance')}; Python {info['python']}, numpy {info['numpy']}, scipy "
        f"{info['scipy']}; {info['cpu']} ({info['simd']}), {info['cores']} cores, {info['ram_gib']:.1f} GiB "
        f"RAM; {info['os']}.",
        "",
    ]


def with_provenance(part: list[str], info: dict) -> list[str]:
    """A part's lines (its ``## `` heading first) with ``provenance`` after the heading."""
    return [*part[:2], *provenance(info), *part[2:]]


def progress(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--write-results", action="store_true", help=f"write the section into {RESULTS.name}")
    parser.add_argument("--every", type=int, default=1, help="query every N-th clip only (default 1: all)")
    add_runs_option(parser, what="timed runs of compare per length")
    parser.add_argument("--only", nargs="+", choices=PARTS, default=list(PARTS), help="measure these parts only (default: all)")
    args = parser.parse_args()

    info = machine()
    parts: list[list[str]] = []
    if "speed" in args.only:
        progress("measuring speed ...")
        parts.append(report_speed(*speed(args.runs), args.runs, info))
    if "hdm05" in args.only:
        progress("measuring HDM05 ...")
        hdm05 = {"HDM05": retrieval(*clips(DATA / "asf_amc/hdm05", HDM05_NAME, ".amc"), args.every)}
        parts.append(report_retrieval("HDM05: same class, other actors", hdm05, HDM05_GOAL, "actors", args.every))
    if "bandai" in args.only:
        progress("measuring Bandai ...")
        bandai = {
            name: retrieval(*clips(DATA / "bvh" / name, BANDAI_NAME, ".bvh"), args.every)
            for name in ("bandai-1", "bandai-2")
        }
        parts.append(report_retrieval("Bandai: same content, other styles", bandai, BANDAI_GOAL, "styles", args.every))
    if "errors" in args.only:
        progress("measuring known errors ...")
        parts += compare_errors.report(*compare_errors.measure(DATA))
    lines = [SECTION, "", INTRO, ""]
    for part in parts:
        lines += with_provenance(part, info)
    text = "\n".join(lines)
    print(text)
    if args.write_results:
        write_subsections(text)


if __name__ == "__main__":
    main()
