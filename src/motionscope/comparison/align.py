"""Temporal alignment of two takes by dynamic time warping over their body-frame features.

The cost of matching reference frame ``i`` with take frame ``j`` is the squared Euclidean
distance between their stacked features (every part's unit direction and both reaches); the
path is the one of least total cost (Sakoe & Chiba 1978), within a Sakoe-Chiba band around the
diagonal so that the cost grows with ``frames x band`` rather than ``frames^2``. The band
covers the length difference plus ``BAND_SHARE`` of the longer take (at least ``BAND_MIN_S``):
enough for tempo changes up to 2x and still time before or after the movement. Each step off
the diagonal costs ``STEP_PENALTY`` more: without it, the path slides along a slow or held
phase to where the reference passes through the take's wrong pose, and a pose difference is
explained away as a timing one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motionscope.errors import OptionError

BAND_SHARE = 0.25
"""The band's width beyond the length difference, as a share of the longer take."""
BAND_MIN_S = 1.0
"""The band's width beyond the length difference is at least this many seconds."""
STEP_PENALTY = 0.3
"""Added cost of a step off the diagonal, in squared feature distance: as much as one part
32 deg off for one frame (chord ``2 sin 16 deg``, squared)."""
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
            'comparing takes needs dtaidistance: pip install "motionscope[compare]"'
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


def align(reference: np.ndarray, take: np.ndarray, fps: float) -> Alignment:
    """The least-cost warping path between ``reference`` ``(N, D)`` and ``take`` ``(M, D)``,
    both at ``fps`` frames per second.

    Still time at either end (``still_lead``) is matched by ``still_pairs``, the extra still
    frames of one take with the other's first (or last) frame, and the warping path is searched
    between the movements' starts and ends only: with ``STEP_PENALTY`` a path would otherwise
    cut the corner where one take's still time ends and start the other's movement early.
    """
    first = np.ascontiguousarray(reference, dtype=np.float64)
    second = np.ascontiguousarray(take, dtype=np.float64)
    n, m = len(first), len(second)
    leads = [min(still_lead(x), len(x) - 2) for x in (first, second)]
    tails = [min(still_lead(x[::-1]), len(x) - 2 - lead) for x, lead in zip((first, second), leads)]
    middle = _banded(first[leads[0] : n - tails[0]], second[leads[1] : m - tails[1]], fps) + leads
    before = still_pairs(*leads)
    after = np.array([n - 1, m - 1]) - still_pairs(*tails)[::-1]
    pairs = np.vstack((before, middle, after))
    cost = float(np.sum((first[pairs[:, 0]] - second[pairs[:, 1]]) ** 2))
    return Alignment(pairs[:, 0], pairs[:, 1], cost)


def _banded(reference: np.ndarray, take: np.ndarray, fps: float) -> np.ndarray:
    """``(P, 2)`` the least-cost warping path's pairs between ``reference`` ``(N, D)`` and
    ``take`` ``(M, D)``, from both first frames to both last, within the band."""
    dtw = dtw_module()
    n, m = len(reference), len(take)
    band = abs(n - m) + max(int(round(BAND_SHARE * max(n, m))), int(round(BAND_MIN_S * fps)))
    path = dtw.warping_path(reference, take, use_ndim=True, use_c=True, window=band, penalty=STEP_PENALTY)
    return np.asarray(path, dtype=np.intp)
