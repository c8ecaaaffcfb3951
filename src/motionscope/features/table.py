"""Every per-frame feature in one table: the columns of ``motionscope features``, documented
in ``docs/features.md``."""

from __future__ import annotations

import numpy as np

from motionscope.features.angles import bone_angle_rates
from motionscope.features.directions import angular_speed, body_front, hand_direction
from motionscope.features.facing import facing_yaw
from motionscope.features.speed import hand_speed
from motionscope.features.symmetry import frontal_plane
from motionscope.io.table import frame_and_time
from motionscope.motion import Motion

SIDES = ("right", "left")
XYZ = ("x", "y", "z")


def feature_table(motion: Motion) -> tuple[list[str], np.ndarray]:
    """Column names and the ``(F, N)`` float64 table of every feature, one row per frame."""
    names: list[str] = ["frame", "time_s"]
    columns: list[np.ndarray] = [frame_and_time(motion)]

    def add(new_names: list[str], values: np.ndarray) -> None:
        names.extend(new_names)
        columns.append(values.reshape(motion.n_frames, -1))

    for side in SIDES:
        direction = hand_direction(motion, side)
        add([f"hand_dir_{side}_{a}" for a in XYZ], direction)
        add([f"hand_dir_{side}_speed_deg_s"], angular_speed(direction, motion.fps))
    add([f"body_front_{a}" for a in XYZ], body_front(motion))
    add(["yaw_deg"], np.degrees(facing_yaw(motion)))

    plane = frontal_plane(motion)
    for side, vectors in (("right", plane.right), ("left", plane.left)):
        add([f"back_to_hand_{side}_{a}" for a in XYZ], vectors)
    add(["height_diff_m", "mirror_distance_m", "height_diff_rel", "mirror_distance_rel"], np.column_stack([
        plane.height_difference_m, plane.mirror_distance_m,
        plane.height_difference_m / plane.arm_length_m, plane.mirror_distance_m / plane.arm_length_m,
    ]))

    angles = bone_angle_rates(motion)
    add([f"bone_angle_{b}_deg" for b in angles.names], angles.angles_deg)
    add([f"bone_velocity_{b}_deg_s" for b in angles.names], angles.velocity_deg_s)
    add([f"bone_acceleration_{b}_deg_s2" for b in angles.names], angles.acceleration_deg_s2)
    for side in SIDES:
        add([f"hand_speed_{side}_m_s"], hand_speed(motion, side))
    return names, np.column_stack(columns)
