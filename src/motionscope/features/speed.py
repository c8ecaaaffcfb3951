"""Linear speed of the hands (Hirao & Saitoh, sec. 3, the refinement step): the inter-frame 3-D distance
of a wrist times the frame rate, in m/s.

Unlike a bone angle, it does not fall to 0 while the hand moves, so it tells a real pause from
a limb that moves without changing its angle to the trunk.
"""

from __future__ import annotations

import numpy as np

from motionscope.errors import OptionError
from motionscope.motion import Motion


def hand_speed(motion: Motion, side: str) -> np.ndarray:
    """``(F,)`` m/s: the ``{side}_wrist`` joint's distance from the previous frame times ``fps``.

    Frame ``i >= 1`` gets ``|p[i] - p[i - 1]| * fps``; frame 0, which has no previous frame,
    gets frame 1's value (the first inter-frame distance), so a take that starts moving does
    not start at a false 0. A single frame gives ``[0.0]``.

    Raises:
        OptionError: ``side`` is not ``"left"`` or ``"right"``.
        RoleError: the wrist is not resolved.
    """
    if side not in ("left", "right"):
        raise OptionError(f"side must be 'left' or 'right', got {side!r}")
    wrist = motion.position(f"{side}_wrist")
    steps = np.linalg.norm(np.diff(wrist, axis=0), axis=1) * motion.fps
    return np.concatenate((steps[:1], steps)) if len(steps) else np.zeros(len(wrist))
