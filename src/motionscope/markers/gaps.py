"""Gaps in marker trajectories: short ones filled by linear interpolation, longer ones left
missing and reported.

A gap is a run of frames in which a marker is missing (NaN). One of at most ``MAX_GAP_S``
seconds with a measured frame on both sides is filled by linear interpolation between those
two frames, per coordinate; a longer one, or one at the start or end of the take (nothing to
interpolate towards), stays missing: the joints built from that marker are missing there too,
and their features are NaN, never invented.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motionscope.errors import frame_ranges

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
        filled: the gaps filled, marker by marker.
        missing: the gaps left missing.
    """

    positions: np.ndarray
    coverage: np.ndarray
    filled: tuple[Run, ...]
    missing: tuple[Run, ...]


def fill_gaps(labels: tuple[str, ...], positions: np.ndarray, fps: float, max_gap_s: float = MAX_GAP_S) -> Filled:
    """Fill every gap of ``(F, M, 3)`` ``positions`` of at most ``max_gap_s`` seconds at
    ``fps`` that has a measured frame on both sides; report the rest."""
    present = ~np.isnan(positions).any(axis=2)
    coverage = present.mean(axis=0) if len(positions) else np.zeros(positions.shape[1])
    result = np.array(positions, dtype=np.float64)
    result[~present] = np.nan
    longest = int(np.floor(max_gap_s * fps + 1e-9))
    filled: list[Run] = []
    missing: list[Run] = []
    frames = np.arange(len(positions))
    for marker in np.flatnonzero(~present.all(axis=0)):
        known = present[:, marker]
        for first, last in frame_ranges(np.flatnonzero(~known)):
            run = (labels[marker], first, last)
            inside = first > 0 and last < len(positions) - 1
            if inside and last - first + 1 <= longest:
                gap = frames[first : last + 1]
                for axis in range(3):
                    ends = result[[first - 1, last + 1], marker, axis]
                    result[gap, marker, axis] = np.interp(gap, [first - 1, last + 1], ends)
                filled.append(run)
            else:
                missing.append(run)
    return Filled(result, coverage, tuple(filled), tuple(missing))
