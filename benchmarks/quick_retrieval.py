"""The retrieval of ``bench_compare.py`` (same movement, other people or styles), faster, for
choosing features and weights on half the queries.

Each clip's features are computed once (``run.alignment_features``'s checks and resampling),
each pair's path once (``align`` over ``run._stacked`` with the velocities weighted
``PATH_VELOCITY_WEIGHT``, as ``compare`` does) and kept in a cache file, and ``distance`` is
``run.aligned_distance`` along it: the same figures as ``bench_compare.py`` (compare's path and
distance), in a fraction of the time, and a change to ``distance`` alone is measured again
without aligning anything. Queries are split by their index in name order: the even ones to
choose on, the odd ones held out (``docs/compare.md``, Measured).

    python benchmarks/quick_retrieval.py [--only hdm05 bandai-1 bandai-2] [--cache DIR] [--workers N] [--write-results]

``--write-results`` (with every collection) writes ``bench_compare.py``'s retrieval subsections
of RESULTS.md (HDM05; Bandai), the same tables from these figures.

A cached path is reused only while the path's own weights and the clips' names and frame counts
are the same (the cache file is named after them); ``--cache`` defaults to the system's
temporary folder.
"""

from __future__ import annotations

import argparse
import hashlib
import multiprocessing
import pickle
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from bench_compare import (
    BANDAI_GOAL,
    BANDAI_NAME,
    DATA,
    HDM05_GOAL,
    HDM05_NAME,
    INTRO,
    SECTION,
    Clip,
    Retrieval,
    average_precision,
    clips,
    report_retrieval,
    with_provenance,
)
from bench_load import machine
from results import write_subsections

from motionscope.comparison import run
from motionscope.comparison.align import Alignment, align
from motionscope.comparison.parts import BodyFeatures

COLLECTIONS = {
    "hdm05": (DATA / "asf_amc/hdm05", HDM05_NAME, ".amc"),
    "bandai-1": (DATA / "bvh/bandai-1", BANDAI_NAME, ".bvh"),
    "bandai-2": (DATA / "bvh/bandai-2", BANDAI_NAME, ".bvh"),
}
Distance = Callable[[BodyFeatures, BodyFeatures, list[str], Alignment], float]
_FEATURES: list[BodyFeatures] = []
"""The collection's features, shared with the worker processes (forked)."""


def features(collection: list[Clip]) -> list[BodyFeatures]:
    """Each clip's features as ``compare`` checks them (one collection has one frame rate)."""
    return [run._checked(clip.motion, clip.name) for clip in collection]


def pairs_of(collection: list[Clip]) -> list[tuple[int, int]]:
    """(query, candidate) indices: each clip against every clip of the other groups."""
    return [(q, c) for q, query in enumerate(collection) for c, clip in enumerate(collection) if clip.group != query.group]


def _path(pair: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    ref, learner = _FEATURES[pair[0]], _FEATURES[pair[1]].resampled(_FEATURES[pair[0]].fps)
    shared = [name for name in ref.directions if name in learner.directions]
    path = align(run._stacked(ref, shared, run.PATH_VELOCITY_WEIGHT), run._stacked(learner, shared, run.PATH_VELOCITY_WEIGHT), ref.fps)
    return path.reference.astype(np.int32), path.take.astype(np.int32)


def paths(name: str, collection: list[Clip], cache: Path, workers: int) -> dict[tuple[int, int], Alignment]:
    """Every pair's path, from the cache file if it was made with the same path weights and clips."""
    key = repr((run.PATH_VELOCITY_WEIGHT, run.TURN_WEIGHT, run.TRAVEL_WEIGHT, [(c.name, c.motion.n_frames) for c in collection]))
    file = cache / f"retrieval-{name}-{hashlib.sha1(key.encode()).hexdigest()[:12]}.pkl"
    if file.exists():
        found = pickle.loads(file.read_bytes())
    else:
        pairs = pairs_of(collection)
        with multiprocessing.get_context("fork").Pool(workers) as pool:
            found = dict(zip(pairs, pool.map(_path, pairs, chunksize=64)))
        file.write_bytes(pickle.dumps(found))
    return {pair: Alignment(ref.astype(np.intp), take.astype(np.intp), float("nan")) for pair, (ref, take) in found.items()}


def ranked(collection: list[Clip], clip_features: list[BodyFeatures], found: dict[tuple[int, int], Alignment],
           distance: Distance) -> dict[int, np.ndarray]:
    """Query index -> whether each candidate, nearest first by ``distance``, shares its label."""
    relevant: dict[int, list[tuple[float, bool]]] = {}
    for (q, c), path in found.items():
        ref, learner = clip_features[q], clip_features[c].resampled(clip_features[q].fps)
        shared = [name for name in ref.directions if name in learner.directions]
        relevant.setdefault(q, []).append((distance(ref, learner, shared, path), collection[c].label == collection[q].label))
    # a stable sort on the distance alone, candidates in name order, as bench_compare's argsort
    return {q: np.array([hit for _, hit in sorted(pairs, key=lambda pair: pair[0])]) for q, pairs in relevant.items()}


def scores(relevant: dict[int, np.ndarray]) -> dict[str, tuple[float, float, int]]:
    """Per split (``even``, ``odd``, ``all`` query indices): precision at 1, mean average
    precision (over the queries that can hit) and the number of queries."""
    split = {"even": [q for q in relevant if q % 2 == 0], "odd": [q for q in relevant if q % 2 == 1], "all": list(relevant)}
    out = {}
    for name, queries in split.items():
        hits = np.mean([relevant[q][0] for q in queries])
        precisions = [average_precision(relevant[q]) for q in queries if relevant[q].any()]
        out[name] = (float(hits), float(np.mean(precisions)), len(queries))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--only", nargs="+", choices=list(COLLECTIONS), default=list(COLLECTIONS))
    parser.add_argument("--cache", type=Path, default=Path(tempfile.gettempdir()))
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--write-results", action="store_true", help="write bench_compare.py's retrieval subsections into RESULTS.md")
    args = parser.parse_args()
    found_all: dict[str, Retrieval] = {}
    for name in args.only:
        start = time.perf_counter()
        collection, short = clips(*COLLECTIONS[name])
        _FEATURES[:] = features(collection)
        found = paths(name, collection, args.cache, args.workers)
        relevant = ranked(collection, _FEATURES, found, run.aligned_distance)
        measured = scores(relevant)
        print(name, "  ".join(f"{split} ({n}): {p1:.3f} / {ap:.3f}" for split, (p1, ap, n) in measured.items()), flush=True)
        precisions = [average_precision(hits) for hits in relevant.values() if hits.any()]
        found_all[name] = Retrieval(len(collection), len(relevant), int(sum(hits[0] for hits in relevant.values())), len(precisions),
                                    precisions, len(found), time.perf_counter() - start, short)
    if args.write_results:
        if set(args.only) != set(COLLECTIONS):
            raise SystemExit("--write-results measures every collection: leave out --only")
        info = machine()
        parts = [report_retrieval("HDM05: same class, other actors", {"HDM05": found_all["hdm05"]}, HDM05_GOAL, "actors", 1),
                 report_retrieval("Bandai: same content, other styles", {n: found_all[n] for n in ("bandai-1", "bandai-2")},
                                  BANDAI_GOAL, "styles", 1)]
        lines = [SECTION, "", INTRO, ""]
        for part in parts:
            lines += with_provenance(part, info)
        write_subsections("\n".join(lines))


if __name__ == "__main__":
    main()
