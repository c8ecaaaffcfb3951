"""Gaps in marker trajectories: short ones filled by linear interpolation, longer ones left
missing and reported.

A gap is a run of frames in which a marker is missing (NaN). One of at most ``MAX_GAP_S``
seconds with a measured frame on both sides is filled by linear interpolation between those
two frames, per coordinate. Then a marker of a rigid group (the pelvis, the head: ``rigid``)
is rebuilt, in any gap, from at least three others of its group present in that
frame. What is left (a long gap, or one at the start or end of the take, with nothing to
interpolate towards and no group to rebuild from) stays missing: the joints built from that
marker are missing there too, and their features are NaN, never invented.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from motionscope.errors import frame_ranges
from motionscope.markers.rigid import rigid_fill

MAX_GAP_S = 0.1
"""The longest gap filled, seconds (12 frames at 120 fps, 10 at 100 fps)."""

Run = tuple[str, int, int]
"""A gap: the marker's label, its first and last missing frame (inclusive)."""


@dataclass(frozen=True)
class Filled:
    """Trajectories after gap filling.

    Attributes:
        positions: ``(F, M, 3)`` with the short gaps filled, NaN in the rest.
        coverage: ``(M,)`` the share of frames each marker was present in before filling.
        filled: the gaps filled, marker by marker (interpolated or rebuilt).
        missing: the gaps left missing.
        rebuilt: ``(M,)`` frames of each marker rebuilt from its rigid group.
    """

    positions: np.ndarray
    coverage: np.ndarray
    filled: tuple[Run, ...]
    missing: tuple[Run, ...]
    rebuilt: np.ndarray


def fill_gaps(
    labels: tuple[str, ...], positions: np.ndarray, fps: float, groups: Sequence[list[int]] = (), max_gap_s: float = MAX_GAP_S,
) -> Filled:
    """Fill every gap of ``(F, M, 3)`` ``positions`` of at most ``max_gap_s`` seconds at
    ``fps`` that has a measured frame on both sides, rebuild markers of rigid ``groups``
    (lists of marker columns) where three others of the group are present, report the rest."""
    present = ~np.isnan(positions).any(axis=2)
    coverage = present.mean(axis=0) if len(positions) else np.zeros(positions.shape[1])
    result = np.array(positions, dtype=np.float64)
    result[~present] = np.nan
    longest = int(np.floor(max_gap_s * fps + 1e-9))
    frames = np.arange(len(positions))
    for marker in np.flatnonzero(~present.all(axis=0)):
        for first, last in frame_ranges(np.flatnonzero(~present[:, marker])):
            if first > 0 and last < len(positions) - 1 and last - first + 1 <= longest:
                gap = frames[first : last + 1]
                for axis in range(3):
                    result[gap, marker, axis] = np.interp(gap, [first - 1, last + 1], result[[first - 1, last + 1], marker, axis])
    interpolated = ~np.isnan(result).any(axis=2)
    result = rigid_fill(result, list(groups))
    now = np.asarray(~np.isnan(result).any(axis=2))
    filled: list[Run] = []
    missing: list[Run] = []
    for marker in np.flatnonzero(~present.all(axis=0)):
        gaps = ~present[:, marker]
        filled += [(labels[marker], a, b) for a, b in frame_ranges(np.flatnonzero(gaps & now[:, marker]))]
        missing += [(labels[marker], a, b) for a, b in frame_ranges(np.flatnonzero(~now[:, marker]))]
    return Filled(result, coverage, tuple(filled), tuple(missing), (now & ~interpolated).sum(axis=0))
