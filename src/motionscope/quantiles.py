"""A take's quantile or median of a per-frame quantity, as ``numpy.quantile`` (by default)
and ``numpy.median`` give them.

numpy's ``quantile``, ``percentile`` and ``median`` import ``numpy.ma`` on their first call
(about 35 ms): a tenth of what ``motionscope info`` may take in all, paid only to find the
standing height. ``quantile`` is the same linear interpolation between the two order
statistics around ``q * (n - 1)`` (Hyndman and Fan's definition 7, numpy's ``linear``), and
``median`` the middle value or the mean of the two middle ones, found with
``numpy.partition`` and blended the way numpy blends them, so that both give numpy's value to
the last bit (tests/test_quantiles.py).
"""

from __future__ import annotations

import math

import numpy as np


def quantile(values: np.ndarray, q: float) -> float:
    """The ``q`` quantile (0..1) of ``(N,)`` ``values`` (N >= 1): NaN if any value is NaN."""
    flat = np.asarray(values, dtype=float).ravel()
    position = (flat.size - 1) * q
    below = min(math.floor(position), flat.size - 1)
    above = min(below + 1, flat.size - 1)
    ordered = np.partition(flat, [below, above, flat.size - 1])
    if math.isnan(ordered[-1]):
        return math.nan
    low, high = float(ordered[below]), float(ordered[above])
    weight = position - below
    step = high - low
    # from the nearer of the two, as numpy blends them
    return high - step * (1 - weight) if weight >= 0.5 else low + step * weight


def median(values: np.ndarray) -> float:
    """The median of ``(N,)`` ``values`` (N >= 1): NaN if any value is NaN."""
    flat = np.asarray(values, dtype=float).ravel()
    middle = flat.size // 2
    ordered = np.partition(flat, [middle - 1 if flat.size % 2 == 0 else middle, middle, flat.size - 1])
    if math.isnan(ordered[-1]):
        return math.nan
    if flat.size % 2:
        return float(ordered[middle])
    return (float(ordered[middle - 1]) + float(ordered[middle])) / 2
