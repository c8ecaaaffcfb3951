"""Every per-frame feature in one table: the columns of ``motionscope features``, documented
in ``docs/features.md``."""

from __future__ import annotations

import numpy as np

from motionscope.features.angles import DEFAULT_BONES, Smoothing, bone_angles, smoothed_rates
from motionscope.features.directions import angular_speed, body_front, hand_direction
from motionscope.features.facing import facing_yaw
from motionscope.features.speed import hand_speed
from motionscope.features.symmetry import frontal_plane
from motionscope.io.table import frame_and_time
from motionscope.motion import Motion

SIDES = ("right", "left")
XYZ = ("x", "y", "z")


def feature_names() -> list[str]:
    """The table's column names, in order (``docs/features.md``)."""
    names = ["frame", "time_s"]
    for side in SIDES:
        names += [f"hand_dir_{side}_{a}" for a in XYZ] + [f"hand_dir_{side}_speed_deg_s"]
    names += [f"body_front_{a}" for a in XYZ] + ["yaw_deg"]
    for side in SIDES:
        names += [f"back_to_hand_{side}_{a}" for a in XYZ]
    names += ["height_diff_m", "mirror_distance_m", "height_diff_rel", "mirror_distance_rel"]
    for rate in ("angle_{}_deg", "velocity_{}_deg_s", "acceleration_{}_deg_s2"):
        names += [f"bone_{rate.format(b)}" for b in DEFAULT_BONES]
    return names + [f"hand_speed_{side}_m_s" for side in SIDES]


def feature_table(motion: Motion) -> tuple[list[str], np.ndarray]:
    """Column names and the ``(F, N)`` float64 table of every feature, one row per frame.

    Each feature is written into the table as soon as it is computed and then let go (the
    bone rates are computed into their columns), so the table is the only ``(F, N)`` array
    the call holds."""
    names = feature_names()
    table = np.empty((motion.n_frames, len(names)))
    filled = 0

    def columns(count: int) -> np.ndarray:
        """The table's next ``count`` columns, ``(F, count)``, to be written."""
        nonlocal filled
        filled += count
        return table[:, filled - count : filled]

    def put(values: np.ndarray) -> None:
        block = values.reshape(motion.n_frames, -1)
        columns(block.shape[1])[...] = block

    put(frame_and_time(motion))
    for side in SIDES:
        direction = hand_direction(motion, side)
        put(direction)
        put(angular_speed(direction, motion.fps))
    put(body_front(motion))
    put(np.degrees(facing_yaw(motion)))

    plane = frontal_plane(motion)
    put(plane.right)
    put(plane.left)
    height, distance = plane.height_difference_m, plane.mirror_distance_m
    for measure in (height, distance, height / plane.arm_length_m, distance / plane.arm_length_m):
        put(measure)
    del plane, height, distance

    _, raw = bone_angles(motion)
    bones = len(DEFAULT_BONES)  # bone_angle_rates(motion), computed into the table: angles, velocity, acceleration
    smoothed_rates(raw, motion, Smoothing(), (columns(bones), columns(bones), columns(bones)))
    del raw
    for side in SIDES:
        put(hand_speed(motion, side))
    assert filled == len(names)  # every column written, in the order of feature_names
    return names, table
