"""Temporal alignment of two takes by dynamic time warping over their body-frame features.

The cost of matching reference frame ``i`` with take frame ``j`` is the squared Euclidean
distance between their stacked features (every part's unit direction and both reaches, as
many columns as there are); the path is the one of least total cost (Sakoe & Chiba 1978),
within a Sakoe-Chiba band around the diagonal: the length difference plus ``BAND_SHARE`` of
the longer take (at least ``BAND_MIN_S``), enough for tempo changes up to 2x and still time
before or after the movement. Each step off the diagonal costs ``STEP_PENALTY ** 2`` more
(dtaidistance's ``penalty`` is squared like the distances): without it, the path slides along
a slow or held phase to where the reference passes through the take's wrong pose, and a pose
difference is explained away as a timing one.

The band's cells grow with ``frames^2`` (a share of the take wide), and dtaidistance keeps
them all for the path: 50,000 frames took 31 s and 9.9 GB. So the band is searched whole, by
dtaidistance's C code, only while it has at most ``MAX_BAND_CELLS`` cells (takes up to about
2,800 frames each, 23 s at 120 fps: their path is the band's exact optimum); longer takes are
aligned by a pyramid (multiresolution DTW, as FastDTW, Salvador & Chan 2007): both takes are
shrunk by ``PYRAMID_FACTOR`` (means of successive frames) until their band is small enough,
aligned there in the band, and the path is taken back down level by level, each time searched
exactly (``corridor.corridor_path``) in a corridor of ``CORRIDOR_CELLS`` beyond the coarse
path's cells, and within the band (so that a long take's path keeps to the same band as a
short one's). The corridor has a fixed width in cells, so time and memory grow about linearly
with the frames (the corridor's cells, one byte each, plus the features), not with their
square; fixed in cells, not in seconds, it is wider in time where the coarser path is rougher
(a corridor of 0.5 s at 30 fps let a long repeated wave played half as fast slip by one
repetition). The step cost is the same at every level: a coarse cell stands for a block of
fine cells on the diagonal and a coarse step for ``PYRAMID_FACTOR`` fine ones, so both scale
alike. The path found is the band's optimum whenever that runs inside the corridor; on
routines of HDM05 clips of one actor against another's (2,600-3,300 frames) it was the band's
path, even with the pyramid forced to its deepest (``tests/test_compare_align.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motionscope.comparison.corridor import corridor_path
from motionscope.errors import OptionError

BAND_SHARE = 0.25
"""The band's width beyond the length difference, as a share of the longer take."""
BAND_MIN_S = 1.0
"""The band's width beyond the length difference is at least this many seconds."""
MAX_BAND_CELLS = 4_000_000
"""Takes whose band has at most this many cells are aligned in it whole (dtaidistance keeps
them all: 32 MB, about 0.1 s); longer ones through the pyramid."""
PYRAMID_FACTOR = 10
"""Each level of the pyramid has a tenth of the frames of the one below (12 fps above 120)."""
CORRIDOR_CELLS = 120
"""The corridor reaches this many cells (in rows and columns) beyond the coarse path's cells,
12 coarse cells: 1 s at 120 fps, 10 s at the 12 fps above it, wider in time where the coarser
path is rougher. On 15 random sequences of HDM05 clips, one actor's against another's, the
path's cost was the band's in 14 and 0.11 % above in one (with 60 cells: in 13, up to 0.58 %
above; 43 % less time)."""
STEP_PENALTY = 0.3
"""A step off the diagonal adds the square of this, 0.09, to the squared feature distance (as
dtaidistance's ``penalty`` does): as much as one part 17 deg off for one frame (chord
``2 sin 8.6 deg``)."""
STILL_CHORD = 0.02
"""A frame whose every stacked vector is within this of the first frame's (about 1 deg for a
direction, 2 % of the arm for a reach) is still time before the movement (the same at the end)."""


@dataclass(frozen=True, eq=False)
class Alignment:
    """A warping path between a reference and a take sampled at the same rate.

    Attributes:
        reference: ``(P,)`` reference frame of each matched pair, non-decreasing.
        take: ``(P,)`` take frame (at the reference's rate) of each pair, non-decreasing.
        cost: the path's total squared feature distance.
    """

    reference: np.ndarray
    take: np.ndarray
    cost: float

    def compact(self) -> list[list[int]]:
        """The path as its corners: the pairs where its direction changes, plus both ends
        (linear between them), ``[[reference_frame, take_frame], ...]``."""
        pairs = np.column_stack((self.reference, self.take))
        if len(pairs) <= 2:
            return pairs.tolist()
        steps = np.diff(pairs, axis=0)
        turns = np.flatnonzero(np.any(steps[1:] != steps[:-1], axis=1)) + 1
        keep = np.concatenate(([0], turns, [len(pairs) - 1]))
        return pairs[keep].tolist()


def dtw_module():
    """dtaidistance's ``dtw``, or an ``OptionError`` saying how to install it."""
    try:
        from dtaidistance import dtw
    except ImportError:
        raise OptionError(
            "comparing takes needs dtaidistance, which motionscope depends on but cannot import: pip install dtaidistance"
        ) from None
    return dtw


def still_lead(features: np.ndarray) -> int:
    """How many frames after the first of ``features`` ``(F, 3K)`` (K stacked 3-vectors) keep
    every vector within ``STILL_CHORD`` of the first frame's: the still time before the
    movement, in frames."""
    vectors = features.reshape(len(features), -1, 3)
    moved = np.linalg.norm(vectors - vectors[0], axis=2).max(axis=1) > STILL_CHORD
    return int(np.argmax(moved)) - 1 if moved.any() else len(features) - 1


def still_pairs(reference_still: int, take_still: int) -> np.ndarray:
    """``(P, 2)`` pairs matching ``reference_still`` and ``take_still`` still frames (counted
    from a take's end, and excluding the frame the movement starts at): the longer one's extra
    frames with the other's outermost, then frame for frame."""
    extra = abs(reference_still - take_still)
    together = np.arange(min(reference_still, take_still), dtype=np.intp)
    pairs = np.vstack((np.column_stack((np.zeros(extra, dtype=np.intp), np.arange(extra, dtype=np.intp))),
                       np.column_stack((together, together + extra))))
    return pairs if take_still >= reference_still else pairs[:, ::-1]


def held_on_arrival(pairs: np.ndarray, first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """``pairs`` ``(P, 2)`` with each hold matched from its arrival: where the path runs through
    frames that both takes hold still (every stacked vector within ``STILL_CHORD`` of the
    hold's first pair's, on both sides), it goes frame for frame from where both arrive, and
    the longer hold's extra frames are matched with the other's last held frame. Poses within
    a hold are alike, so the cost hardly changes; what it decides is when the learner is late:
    one who holds a pose 0.5 s longer is on time reaching it and 0.5 s late leaving it (as the
    still time before the movement is matched), where the path's own ties would put the lag
    anywhere in the hold."""
    moving = ~(_still_steps(first, pairs[:, 0]) & _still_steps(second, pairs[:, 1]))
    pieces, done, start = [], 0, 0
    while start < len(pairs) - 1:
        if moving[start]:
            start += 1
            continue
        end = start + _held(pairs[start:], first, second) - 1  # the last pair of the hold
        (r0, t0), (r1, t1) = pairs[start], pairs[end]
        if end - start >= 2 and r1 > r0 and t1 > t0:
            steps = np.arange(max(r1 - r0, t1 - t0) + 1)
            pieces += [pairs[done:start], np.column_stack((np.minimum(r0 + steps, r1), np.minimum(t0 + steps, t1)))]
            done = end + 1
        start = max(end, start + 1)
    return np.vstack([*pieces, pairs[done:]]) if pieces else pairs


def _still_steps(features: np.ndarray, frames: np.ndarray) -> np.ndarray:
    """``(P - 1,)`` True where the next frame along the path keeps every stacked vector of
    ``features`` within ``STILL_CHORD`` of this one's."""
    vectors = (features[frames[1:]] - features[frames[:-1]]).reshape(len(frames) - 1, -1, 3)
    return np.linalg.norm(vectors, axis=2).max(axis=1) <= STILL_CHORD


def _held(pairs: np.ndarray, first: np.ndarray, second: np.ndarray) -> int:
    """How many of ``pairs``, from the first, keep both takes' stacked vectors within
    ``STILL_CHORD`` of the first pair's frames (looked at in windows that double, so a hold
    costs about its own length)."""
    window = 64
    while True:
        span = pairs[:window]
        held = np.ones(len(span), dtype=bool)
        for features, frames in ((first, span[:, 0]), (second, span[:, 1])):
            vectors = (features[frames] - features[frames[0]]).reshape(len(frames), -1, 3)
            held &= np.linalg.norm(vectors, axis=2).max(axis=1) <= STILL_CHORD
        if not held.all():
            return int(np.argmin(held))
        if window >= len(pairs):
            return len(pairs)
        window *= 2


def align(reference: np.ndarray, take: np.ndarray, fps: float, *, max_cells: int = MAX_BAND_CELLS) -> Alignment:
    """The least-cost warping path between ``reference`` ``(N, D)`` and ``take`` ``(M, D)``,
    both at ``fps`` frames per second: in the full band when it has at most ``max_cells``
    cells, else refined from the path of the takes at a ``PYRAMID_FACTOR``-th of the rate.

    Still time at either end (``still_lead``) is matched by ``still_pairs``, the extra still
    frames of one take with the other's first (or last) frame, and the warping path is searched
    between the movements' starts and ends only: with ``STEP_PENALTY`` a path would otherwise
    cut the corner where one take's still time ends and start the other's movement early.
    Holds within the movement are matched from their arrival (``held_on_arrival``).
    """
    first = np.ascontiguousarray(reference, dtype=np.float64)
    second = np.ascontiguousarray(take, dtype=np.float64)
    n, m = len(first), len(second)
    leads = [min(still_lead(x), len(x) - 2) for x in (first, second)]
    tails = [min(still_lead(x[::-1]), len(x) - 2 - lead) for x, lead in zip((first, second), leads)]
    middle = _path(first[leads[0] : n - tails[0]], second[leads[1] : m - tails[1]], fps, max_cells) + leads
    middle = held_on_arrival(middle, first, second)
    before = still_pairs(*leads)
    after = np.array([n - 1, m - 1]) - still_pairs(*tails)[::-1]
    pairs = np.vstack((before, middle, after))
    cost = float(np.sum((first[pairs[:, 0]] - second[pairs[:, 1]]) ** 2))
    return Alignment(pairs[:, 0], pairs[:, 1], cost)


def _path(first: np.ndarray, second: np.ndarray, fps: float, max_cells: int) -> np.ndarray:
    """``(P, 2)`` the warping path: in the band (``banded_path``) if it is small enough or the
    takes too short to shrink; else in the corridor of ``CORRIDOR_CELLS`` around the path of
    the shrunk takes (found the same way, one level up), projected back to this rate."""
    n, m = len(first), len(second)
    if band_cells(n, m, fps) <= max_cells or min(n, m) < 2 * PYRAMID_FACTOR:
        return banded_path(first, second, band(n, m, fps))
    coarse = _path(_shrunk(first), _shrunk(second), fps / PYRAMID_FACTOR, max_cells)
    lo, hi = _corridor(coarse, n, m, CORRIDOR_CELLS)
    # within the band, as a short take's path: the coarse path keeps to the coarse band, whose
    # cells' blocks reach the band within a few cells, far less than the corridor's reach, so
    # every row keeps cells and each reaches the next (made sure of, at no cost when so)
    band_lo, band_hi = band_bounds(n, m, band(n, m, fps))
    lo, hi = np.maximum(lo, band_lo), np.minimum(hi, band_hi)
    hi = np.maximum(hi, lo)
    lo[1:] = np.minimum(lo[1:], hi[:-1] + 1)
    return corridor_path(first, second, lo, hi, STEP_PENALTY**2)


def band(n: int, m: int, fps: float) -> int:
    """The Sakoe-Chiba window (dtaidistance's ``window``) for takes of ``n`` and ``m`` frames at
    ``fps``: the length difference plus ``BAND_SHARE`` of the longer (at least ``BAND_MIN_S``)."""
    return abs(n - m) + max(int(round(BAND_SHARE * max(n, m))), int(round(BAND_MIN_S * fps)))


def band_bounds(n: int, m: int, window: int) -> tuple[np.ndarray, np.ndarray]:
    """``(N,)`` ``lo`` and ``hi``: each row's first and last column in dtaidistance's
    Sakoe-Chiba band ``window`` for takes of ``n`` and ``m`` frames."""
    rows = np.arange(n)
    return (np.clip(rows - max(0, n - m) - window + 1, 0, m - 1), np.clip(rows + max(0, m - n) + window - 1, 0, m - 1))


def band_cells(n: int, m: int, fps: float) -> int:
    """About how many cells the band of takes of ``n`` and ``m`` frames at ``fps`` has."""
    return n * min(m, abs(n - m) + 2 * band(n, m, fps))


def banded_path(first: np.ndarray, second: np.ndarray, window: int) -> np.ndarray:
    """``(P, 2)`` the least-cost path in the Sakoe-Chiba band ``window``, by dtaidistance's C
    code, which keeps the band's whole cost matrix: ``N x (2 window - 1)`` doubles."""
    dtw = dtw_module()
    path = dtw.warping_path(first, second, use_ndim=True, use_c=True, window=window, penalty=STEP_PENALTY)
    return np.asarray(path, dtype=np.intp)


def _shrunk(features: np.ndarray) -> np.ndarray:
    """``(ceil(F / PYRAMID_FACTOR), D)`` the means of successive ``PYRAMID_FACTOR`` frames."""
    starts = np.arange(0, len(features), PYRAMID_FACTOR)
    counts = np.diff(np.append(starts, len(features)))
    return np.add.reduceat(features, starts, axis=0) / counts[:, None]


def _corridor(coarse: np.ndarray, n: int, m: int, radius: int) -> tuple[np.ndarray, np.ndarray]:
    """``(N,)`` ``lo`` and ``hi``: each row's first and last column within ``radius`` cells (in
    rows and columns) of the fine cells under the ``coarse`` path's cells."""
    rows = np.arange(n) // PYRAMID_FACTOR
    first_column = np.full(rows[-1] + 1, np.iinfo(np.intp).max)
    last_column = np.zeros(rows[-1] + 1, dtype=np.intp)
    np.minimum.at(first_column, coarse[:, 0], coarse[:, 1])
    np.maximum.at(last_column, coarse[:, 0], coarse[:, 1])
    lo = first_column[rows] * PYRAMID_FACTOR
    hi = (last_column[rows] + 1) * PYRAMID_FACTOR - 1
    lo = np.maximum(lo[np.maximum(np.arange(n) - radius, 0)] - radius, 0)
    hi = np.minimum(hi[np.minimum(np.arange(n) + radius, n - 1)] + radius, m - 1)
    return lo, hi
