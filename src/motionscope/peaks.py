"""Peaks of a sampled curve and their prominence, as ``scipy.signal.find_peaks`` finds them,
on numpy alone (importing ``scipy.signal`` costs about a second: see ``motionscope.filters``).

A peak is a sample, or the middle (rounded down) of a run of equal samples, higher than the
samples either side of it; the first and last samples are never peaks. Its prominence is how
far it rises above the higher of its two bases: going left (right) from the peak up to the
first sample higher than it, or to the end of the curve, the base is the lowest sample passed.
A NaN sample ends that walk, as a higher one does, and is never a peak or a base.
"""

from __future__ import annotations

import numpy as np


def prominent_peaks(curve: np.ndarray, prominence: float) -> np.ndarray:
    """``(P,)`` ascending indices of the peaks of ``(F,)`` ``curve`` whose prominence is at
    least ``prominence`` (in ``curve``'s units)."""
    heights = np.where(np.isnan(curve), np.inf, curve)
    if len(heights) < 3:
        return np.zeros(0, dtype=np.intp)
    starts = np.flatnonzero(np.r_[True, heights[1:] != heights[:-1]])  # (R,) first sample of each run of equal heights
    runs = heights[starts]
    rise = np.diff(runs)
    summits = np.flatnonzero((rise[:-1] > 0) & (rise[1:] < 0) & np.isfinite(runs[1:-1])) + 1  # (P,) runs that are peaks
    if len(summits) == 0:
        return np.zeros(0, dtype=np.intp)
    turning = np.r_[0, np.flatnonzero(np.sign(rise[:-1]) != np.sign(rise[1:])) + 1, len(runs) - 1]  # runs where the curve turns
    values = runs[turning]
    left_base = _lowest_since_higher(values)
    right_base = _lowest_since_higher(values[::-1])[::-1]
    at = np.searchsorted(turning, summits)  # each summit is a turning run
    rises = runs[summits] - np.maximum(left_base[at], right_base[at])
    kept = summits[rises >= prominence]
    ends = np.r_[starts[1:], len(heights)] - 1
    return (starts[kept] + ends[kept]) // 2


def _lowest_since_higher(values: np.ndarray) -> np.ndarray:
    """``(T,)``: for each of ``(T,)`` ``values``, the lowest of it and the values before it back
    to (not including) the nearest one above it, or to the start."""
    lowest = np.empty_like(values)
    stack: list[tuple[float, float]] = []  # (value, lowest since the one below it on the stack)
    for i, value in enumerate(values.tolist()):
        low = value
        while stack and stack[-1][0] <= value:
            low = min(low, stack.pop()[1])
        stack.append((value, low))
        lowest[i] = low
    return lowest
