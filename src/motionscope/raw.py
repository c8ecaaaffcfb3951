"""What a reader hands over: the file's own skeleton and channels, before any inference."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motionscope.errors import OptionError
from motionscope.motion import Decided, MarkerInfo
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
        up_axis: the source's up direction when the file states it, else None (inferred later).
        missing: ``(F, J)`` bool, True where a joint is missing because the markers it is
            built from are (a body derived from markers): its channels, and its descendants'
            positions, may be NaN there and nowhere else. None: nothing may be missing.
        markers: what a body derived from markers was made of, for ``Motion.source``.
    """

    skeleton: Skeleton
    channel_values: np.ndarray
    fps: Decided[float]
    path: str | None
    format: str
    units: Decided[str] | None = None
    metres_per_unit: float | None = None
    up_axis: Decided[str] | None = None
    missing: np.ndarray | None = None
    markers: MarkerInfo | None = None


FPS_RANGE = (0.01, 10_000.0)  # a frame per 100 s to 10 kHz: anything outside is not a capture rate
SHOWN_CHARS = 40


def shown(token: str | bytes) -> str:
    """A token from a file as an error message quotes it: decoded, at most ``SHOWN_CHARS``
    characters (then an ellipsis), so a 10 MB line never becomes a 10 MB message."""
    if isinstance(token, bytes):
        token = token[: SHOWN_CHARS * 4].decode("utf-8", errors="replace")
    return token if len(token) <= SHOWN_CHARS else token[:SHOWN_CHARS] + "…"


def implausible_fps(fps: float) -> str | None:
    """Why ``fps`` cannot be a frame rate (not finite, or outside ``FPS_RANGE``), or None."""
    low, high = FPS_RANGE
    if not low <= fps <= high:  # NaN compares false, so it is refused too
        return f"{fps:g} fps: expected a finite frame rate from {low:g} to {high:g} fps"
    return None


def check_fps(fps: float) -> None:
    """Refuse a frame rate given as an option (``--fps``, ``fps=``) that cannot be one.

    Raises:
        OptionError: ``fps`` not finite or outside ``FPS_RANGE``.
    """
    if (why := implausible_fps(fps)) is not None:
        raise OptionError(f"fps {why}")
