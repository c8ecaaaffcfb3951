"""Every occurrence of the reference movement in a longer take (a set of repetitions, a long
routine): ``motionscope.repetitions`` (docs/compare.md, "Repetitions").

The reference is searched for in the take by subsequence dynamic time warping (Müller,
*Fundamentals of Music Processing*, 2015, sec. 7.2.3; dtaidistance's ``subsequence_alignment``)
over the same body-frame features ``compare`` aligns on, with the same step penalty: the path
must cover the whole reference but may start and end anywhere in the take. Each end frame of
the take gets the least cost of a match ending there; matches are taken from the least cost
up, each kept when it lasts between ``SHORTEST`` and ``LONGEST`` times the reference (the tempo
range ``compare`` aligns) and overlaps no match already kept, until the cost passes the cutoff.
Each kept match is then compared with the reference by ``compare``, for its score and findings.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

from motionscope.comparison.align import STEP_PENALTY, dtw_module
from motionscope.comparison.parts import reported_parts
from motionscope.comparison.result import Comparison
from motionscope.comparison.run import MIN_DURATION_S, _stacked, alignment_features, compare
from motionscope.errors import OptionError
from motionscope.io import load
from motionscope.io.atomic import atomic_output
from motionscope.io.jsontext import json_text
from motionscope.io.table import write_table
from motionscope.motion import Motion

SEARCH_FPS = 30.0
"""The search runs at the reference's rate divided by the whole number that brings it nearest
this (120 fps: every 4th frame), since its cost grows with reference frames x take frames."""
SHORTEST = 0.5
"""A match lasts at least this share of the reference (a take up to 2x faster)..."""
LONGEST = 2.0
"""... and at most this multiple of it (up to 2x slower)."""
CUTOFF = 0.35
"""A match whose distance (see ``Repetition``) is above this is not a repetition."""
CSV_COLUMNS = ("start_frame", "end_frame", "start_s", "end_s", "distance", "score")
"""The columns of ``write_repetitions``' CSV, one row per repetition."""


@dataclass(frozen=True, eq=False)
class Repetition:
    """One occurrence of the reference in the take.

    Attributes:
        start_frame, end_frame: its first and last frame, the take's own frames (inclusive).
        start_s, end_s: the same in the take's time, seconds.
        distance: the match's cost over the poses (``compare``'s features without their
            velocities): the root of its squared feature differences (plus the step penalties)
            per reference frame and feature vector, at the search rate; 0 for an exact copy of
            the reference.
        comparison: ``compare(reference, the take's frames start_frame..end_frame)``; its times
            count from the repetition's start.
    """

    start_frame: int
    end_frame: int
    start_s: float
    end_s: float
    distance: float
    comparison: Comparison

    @property
    def score(self) -> float:
        """The comparison's score, 0-100."""
        return self.comparison.score

    @property
    def duration_s(self) -> float:
        return self.end_s - self.start_s

    def as_dict(self) -> dict:
        """``start_frame``, ``end_frame``, ``start_s``, ``end_s``, ``distance``, ``score``, and
        the whole ``comparison`` (its ``as_dict()``)."""
        return {
            "start_frame": self.start_frame, "end_frame": self.end_frame, "start_s": self.start_s,
            "end_s": self.end_s, "distance": self.distance, "score": self.score,
            "comparison": self.comparison.as_dict(),
        }


def repetitions(
    reference: Motion | str | os.PathLike[str],
    take: Motion | str | os.PathLike[str],
    *,
    mirror: bool = False,
    parts: Literal["arms", "legs", "all"] = "all",
    max_findings: int = 5,
    cutoff: float = CUTOFF,
) -> list[Repetition]:
    """Every occurrence of ``reference``'s movement in ``take``, in the order of time.

    Args:
        reference, take: ``Motion``s, or paths ``load`` reads with its defaults.
        mirror, parts, max_findings: as ``compare`` (``mirror`` applies to the search too).
        cutoff: the largest ``distance`` a repetition may have.

    Raises:
        MotionFormatError, OptionError: as ``compare``.
    """
    reported_parts(parts, groups_only=True)
    reference_motion, take_motion = (m if isinstance(m, Motion) else load(m) for m in (reference, take))
    ref, learner, shared = alignment_features(reference_motion, take_motion, mirror)
    rate = ref.fps / max(1, round(ref.fps / SEARCH_FPS))
    # poses alone: the velocities are divided by each take's own speed, which in a take holding
    # pauses and other movements is not the reference's
    query, series = (_stacked(features.resampled(rate), shared, movement=False) for features in (ref, learner))
    take_fps = float(take_motion.fps)
    seconds = (len(query) - 1) / rate
    # one take frame more than the shortest, so that rounding to the take's frames keeps compare's minimum
    shortest_s = max(SHORTEST * seconds, MIN_DURATION_S + 1.0 / take_fps)
    found = []
    for start, end, distance in matches(query, series, rate, (shortest_s, LONGEST * seconds), cutoff):
        first = int(round(start / rate * take_fps))
        last = min(int(round(end / rate * take_fps)), take_motion.n_frames - 1)
        segment = take_motion.segment(first, last + 1)
        found.append(Repetition(
            first, last, first / take_fps, last / take_fps, distance,
            compare(reference_motion, segment, mirror=mirror, parts=parts, max_findings=max_findings),
        ))
    return sorted(found, key=lambda repetition: repetition.start_frame)


def matches(
    query: np.ndarray, series: np.ndarray, fps: float, lasting_s: tuple[float, float], cutoff: float
) -> list[tuple[int, int, float]]:
    """``[(start, end, distance), ...]`` the non-overlapping matches of ``query`` ``(N, D)`` in
    ``series`` ``(M, D)`` (both at ``fps``, D a multiple of 3), least distance first.

    ``start`` and ``end`` are ``series`` frames (inclusive); a match lasts between
    ``lasting_s[0]`` and ``lasting_s[1]`` seconds and its distance is at most ``cutoff``.
    """
    dtw_module()  # the error that says how to install dtaidistance, if it is missing
    from dtaidistance.subsequence.dtw import subsequence_alignment

    alignment = subsequence_alignment(
        np.ascontiguousarray(query, dtype=np.float64), np.ascontiguousarray(series, dtype=np.float64),
        penalty=STEP_PENALTY, use_c=True,
    )
    # the matching function is sqrt(cost) / N; the distance is sqrt(cost / (N * vectors))
    distances = alignment.matching_function() * math.sqrt(len(query) / (query.shape[1] / 3))
    ends = np.flatnonzero(distances <= cutoff)
    ends = ends[np.argsort(distances[ends], kind="stable")]
    starts = match_starts(alignment.warping_paths(), alignment.settings.adj_penalty, ends)
    taken = np.zeros(len(series), dtype=bool)
    kept: list[tuple[int, int, float]] = []
    for start, end in zip(starts.tolist(), ends.tolist()):
        if taken[start:end + 1].any() or not lasting_s[0] <= (end - start) / fps <= lasting_s[1]:
            continue
        taken[start:end + 1] = True
        kept.append((start, end, float(distances[end])))
    return kept


def match_starts(paths: np.ndarray, penalty: float, ends: np.ndarray) -> np.ndarray:
    """``(K,)`` the series frame where the least-cost match ending at each of ``ends`` starts.

    ``paths`` ``(N + 1, M + 1)`` is the subsequence alignment's cumulative cost (its first row
    free, squared costs), ``penalty`` the cost of a step off the diagonal there. All the paths
    are traced back at once with dtaidistance's ``best_path`` rule (the least of the diagonal,
    the step up and the step left, the first on ties) until they pass the first query frame.
    """
    row = np.full(len(ends), paths.shape[0] - 1)
    column = np.asarray(ends, dtype=np.intp) + 1
    tracing = np.flatnonzero(row > 0)
    while len(tracing):
        i, j = row[tracing], column[tracing]
        steps = np.stack([paths[i - 1, j - 1], paths[i - 1, j] + penalty, paths[i, j - 1] + penalty])
        choice = np.argmin(steps, axis=0)
        row[tracing] = i - (choice != 2)
        column[tracing] = j - (choice != 1)
        tracing = tracing[(row[tracing] > 0) & (column[tracing] > 0)]
    return column


def repetitions_dict(found: list[Repetition]) -> dict:
    """The JSON form: ``{"repetitions": [Repetition.as_dict(), ...]}``."""
    return {"repetitions": [repetition.as_dict() for repetition in found]}


def write_repetitions(found: list[Repetition], path: str | os.PathLike[str]) -> None:
    """Write ``.json`` (``repetitions_dict(found)``, strict JSON) or ``.csv`` (one row per
    repetition: ``CSV_COLUMNS``), atomically.

    Raises:
        OptionError: another suffix.
    """
    suffix = Path(path).suffix.lower()
    if suffix == ".csv":
        rows = np.array([[getattr(repetition, name) for name in CSV_COLUMNS] for repetition in found], dtype=np.float64)
        write_table(path, list(CSV_COLUMNS), rows.reshape(len(found), len(CSV_COLUMNS)), integers=("start_frame", "end_frame"))
    elif suffix == ".json":
        with atomic_output(path) as out:
            out.write(json_text(repetitions_dict(found), indent=2) + "\n")
    else:
        raise OptionError(f"{path}: expected repetitions ending in .json or .csv")
