"""What a reader hands over: the file's own skeleton and channels, before any inference."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motionscope.motion import Decided
from motionscope.skeleton import Skeleton


@dataclass(frozen=True, eq=False)
class RawMotion:
    """A motion exactly as its file states it.

    Attributes:
        skeleton: the hierarchy, in source units and axes.
        channel_values: ``(F, C)`` float64, translations in source units, rotations in degrees.
        fps: the frame rate and how it was decided (read, given, or a format's default).
        path: the file it came from.
        format: ``"bvh"``, ``"asf/amc"``, ``"demo"``, ...
        units: the length unit when the file states it (ASF does), else None (inferred later).
        metres_per_unit: the size of that unit in metres, with ``units``.
    """

    skeleton: Skeleton
    channel_values: np.ndarray
    fps: Decided[float]
    path: str | None
    format: str
    units: Decided[str] | None = None
    metres_per_unit: float | None = None
