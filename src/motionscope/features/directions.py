"""Where the hands point and where the body faces (Hirao & Saitoh, sec. 2.1).

* Hand direction ``d``: the hand's world orientation applied to its rest-pose bone direction:
  towards its child on the way to the hand tip, or, where that child lies on the hand joint
  (Bandai's zero-length end sites), along the hand's own offset from the forearm, so the hand
  continues the forearm in the rest pose.
* Body front ``f``: horizontal, perpendicular to the waist's left-right axis, from the waist's
  orientation (``method="waist"``) or from the hip joints (``method="hips"``):
  ``f = unit(up x (right_hip - left_hip))``.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from motionscope.errors import OptionError
from motionscope.motion import Motion

UP = np.array([0.0, 0.0, 1.0])


def _unit(vectors: np.ndarray) -> np.ndarray:
    norms = np.linalg.norm(vectors, axis=-1, keepdims=True)
    return vectors / np.where(norms > 0, norms, 1.0)


def rest_positions(motion: Motion) -> np.ndarray:
    """``(J, 3)`` joint positions with every rotation zero, source units and axes."""
    skeleton = motion.skeleton
    rest = np.zeros((skeleton.n_joints, 3))
    for joint in range(1, skeleton.n_joints):
        rest[joint] = rest[skeleton.parents[joint]] + skeleton.offsets[joint]
    return rest


def hand_bone(motion: Motion, side: str) -> np.ndarray:
    """``(3,)`` unit rest-pose direction of a hand in its own joint frame (source axes)."""
    skeleton, roles = motion.skeleton, motion.roles
    wrist = roles.index(f"{side}_wrist")
    tip = roles.index(f"{side}_hand_tip") if f"{side}_hand_tip" in roles else None
    scale = np.linalg.norm(skeleton.offsets[wrist]) or 1.0
    for child in skeleton.children(wrist):
        on_way = tip is None or child == tip or child in skeleton.ancestors(tip)
        if on_way and np.linalg.norm(skeleton.offsets[child]) > 1e-6 * scale:
            return _unit(skeleton.offsets[child])
    return _unit(skeleton.offsets[wrist])


def hand_direction(motion: Motion, side: str) -> np.ndarray:
    """``(F, 3)`` unit vector the ``side`` ("left"/"right") hand points along, canonical frame."""
    return motion.oriented(f"{side}_wrist", hand_bone(motion, side))


def body_front(motion: Motion, method: Literal["waist", "hips"] = "waist") -> np.ndarray:
    """``(F, 3)`` horizontal unit vector the body faces, canonical frame; computed once per
    motion and method and kept with it (``Motion.derived``: the heading, the frontal plane and
    the viewer's arrow all ask for it), so read-only."""
    return motion.derived(("body_front", method), lambda: _body_front(motion, method))


def _body_front(motion: Motion, method: str) -> np.ndarray:
    left, right = motion.roles.index("left_hip"), motion.roles.index("right_hip")
    if method == "waist":
        rest = rest_positions(motion)
        across = motion.oriented("waist", rest[right] - rest[left])
    elif method == "hips":
        across = motion.positions[:, right] - motion.positions[:, left]
    else:
        raise OptionError(f"body front method '{method}': expected 'waist' or 'hips'")
    return _unit(np.cross(UP, across) * [1.0, 1.0, 0.0])


def angular_speed(directions: np.ndarray, fps: float) -> np.ndarray:
    """``(F,)`` deg/s at which unit ``directions`` ``(F, 3)`` turn: the angle between
    consecutive frames times fps; the first frame repeats the second's."""
    if len(directions) < 2:
        return np.zeros(len(directions))
    cosines = np.clip(np.einsum("fa,fa->f", directions[1:], directions[:-1]), -1.0, 1.0)
    sines = np.linalg.norm(np.cross(directions[1:], directions[:-1]), axis=-1)
    steps = np.degrees(np.arctan2(sines, cosines)) * fps
    return np.concatenate([steps[:1], steps])


def sphere_trace(directions: np.ndarray, centre: np.ndarray, radius: float) -> np.ndarray:
    """``(F, 3)`` points where ``directions`` from ``centre`` ``(F, 3)`` or ``(3,)`` meet a
    sphere of ``radius`` metres: the trajectory of the motion's direction, spaced by speed."""
    return np.asarray(centre) + radius * _unit(directions)
