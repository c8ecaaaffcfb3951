"""Facing normalization (Hirao & Saitoh, sec. 2.2): turn every frame to face +X, centred on the waist.

``yaw(i)`` is the angle from the world X axis to the body front, unwrapped over time so it
never jumps by a full turn, optionally smoothed (Savitzky-Golay over ``smooth_s`` seconds).
``per_frame`` (the paper's) removes it frame by frame; ``global`` removes its circular mean,
keeping the turns within the take. The waist is brought over the origin horizontally; heights
are kept, so the figure still stands on the floor.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from motionscope.errors import OptionError, frame_ranges
from motionscope.features.directions import body_front
from motionscope.filters import savitzky_golay
from motionscope.motion import Motion
from motionscope.transform import move_rigidly, turned_about_vertical


def facing_yaw(motion: Motion, smooth_s: float | None = None) -> np.ndarray:
    """``(F,)`` unwrapped heading of the body front from the world X axis, radians; NaN where
    the front is missing (a body from markers whose pelvis is lost), unwrapped across such a
    gap by the smaller turn, each stretch present smoothed on its own. Kept with the motion
    (``Motion.derived``, read-only): a view asks for it in several places."""
    return motion.derived(("facing_yaw", smooth_s), lambda: _facing_yaw(motion, smooth_s))


def _facing_yaw(motion: Motion, smooth_s: float | None) -> np.ndarray:
    front = body_front(motion)
    heading = np.arctan2(front[:, 1], front[:, 0])
    present = np.isfinite(heading)
    yaw = np.full_like(heading, np.nan)
    yaw[present] = np.unwrap(heading[present])  # unwrap over NaN would make every later frame NaN
    if smooth_s:
        window = int(round(smooth_s * motion.fps)) | 1
        for first, last in frame_ranges(np.flatnonzero(present)):
            if window >= 5 and window <= last - first + 1:
                yaw[first : last + 1] = savitzky_golay(yaw[first : last + 1], window, polyorder=2)
    return yaw


def facing_heading(
    motion: Motion, mode: Literal["per_frame", "global"] = "per_frame", smooth_s: float | None = None
) -> np.ndarray:
    """``(F,)`` the heading (radians) that facing normalization removes from each frame."""
    yaw = facing_yaw(motion, smooth_s)
    if mode == "global":
        return np.full_like(yaw, np.arctan2(np.nanmean(np.sin(yaw)), np.nanmean(np.cos(yaw))))
    if mode != "per_frame":
        raise OptionError(f"facing mode '{mode}': expected 'per_frame' or 'global'")
    return yaw


def face_front(
    motion: Motion, mode: Literal["per_frame", "global"] = "per_frame", smooth_s: float | None = None
) -> Motion:
    """The motion turned to face +X and centred horizontally on the waist.

    For body-relative vectors alone (back to hand, ...) it is cheaper to turn them by
    ``-facing_heading(...)`` with ``turned_about_vertical``: they do not depend on the centring.
    """
    yaw = facing_heading(motion, mode, smooth_s)
    waist = motion.position("waist")[:, None, :] * [1.0, 1.0, 0.0]
    shift = -turned_about_vertical(waist, -yaw)[:, 0]
    return move_rigidly(motion, -yaw, shift)
