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


def align(reference: np.ndarray, take: np.ndarray, fps: float) -> Alignment:
    """The least-cost warping path between ``reference`` ``(N, D)`` and ``take`` ``(M, D)``,
    both at ``fps`` frames per second."""
    dtw = dtw_module()
    n, m = len(reference), len(take)
    band = abs(n - m) + max(int(round(BAND_SHARE * max(n, m))), int(round(BAND_MIN_S * fps)))
    first = np.ascontiguousarray(reference, dtype=np.float64)
    second = np.ascontiguousarray(take, dtype=np.float64)
    path = dtw.warping_path(first, second, use_ndim=True, use_c=True, window=band, penalty=STEP_PENALTY)
    pairs = np.asarray(path, dtype=np.intp)
    cost = float(np.sum((first[pairs[:, 0]] - second[pairs[:, 1]]) ** 2))
    return Alignment(pairs[:, 0], pairs[:, 1], cost)
