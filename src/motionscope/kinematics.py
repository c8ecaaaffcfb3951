"""Forward kinematics over all frames at once.

A joint's local transform is a translation ``t`` (its rest offset, where the joint has position
channels replaced component by component by their values, as BVH exporters write them) and a
rotation ``C @ R @ C.T``, with ``R`` composed from its rotation channels in the skeleton's
``rotation_orders`` and ``C`` the joint's constant axis frame (identity unless the format has
one, as ASF does). Global transforms are accumulated one hierarchy level at a time, so the cost
is a handful of array operations over all frames, never a Python loop per frame.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from motionscope.motion import POSITION_CHANNELS, Skeleton


def local_rotations(skeleton: Skeleton, channel_values: np.ndarray) -> np.ndarray:
    """``(F, J, 3, 3)`` every joint's rotation relative to its parent.

    ``channel_values`` is ``(F, C)`` with rotations in degrees.
    """
    frames = channel_values.shape[0]
    rotations = np.broadcast_to(np.eye(3), (frames, skeleton.n_joints, 3, 3)).copy()
    by_order: dict[str, list[int]] = {}
    for joint, order in enumerate(skeleton.rotation_orders):
        if order:
            by_order.setdefault(order, []).append(joint)
    for order, joints in by_order.items():
        columns = np.array(
            [[skeleton.channel_column(j, f"{axis}rotation") for axis in order] for j in joints]
        )
        angles = channel_values[:, columns].reshape(-1, len(order))
        matrices = Rotation.from_euler(order.upper(), angles, degrees=True).as_matrix()
        rotations[:, joints] = matrices.reshape(frames, len(joints), 3, 3)
    if skeleton.axes is not None:
        axes = skeleton.axes
        rotations = axes @ rotations @ np.swapaxes(axes, -1, -2)
    return rotations


def local_translations(skeleton: Skeleton, channel_values: np.ndarray) -> np.ndarray:
    """``(F, J, 3)`` every joint's translation from its parent, source units."""
    frames = channel_values.shape[0]
    translations = np.broadcast_to(skeleton.offsets, (frames, skeleton.n_joints, 3)).copy()
    for joint, chans in enumerate(skeleton.channels):
        for axis, name in enumerate(POSITION_CHANNELS):
            if name in chans:
                column = skeleton.channel_column(joint, name)
                translations[:, joint, axis] = channel_values[:, column]
    return translations


def depth_levels(parents: np.ndarray) -> list[np.ndarray]:
    """Joint indices grouped by depth below the root (root first)."""
    depth = np.zeros(len(parents), dtype=np.intp)
    for joint in range(1, len(parents)):
        depth[joint] = depth[parents[joint]] + 1
    return [np.flatnonzero(depth == d) for d in range(depth.max() + 1)]


def forward_kinematics(
    skeleton: Skeleton, channel_values: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Global positions ``(F, J, 3)`` and orientations ``(F, J, 3, 3)`` in the source frame.

    Positions are in source units; ``channel_values`` is ``(F, C)``, rotations in degrees.
    """
    channel_values = np.asarray(channel_values, dtype=np.float64)
    rotations = local_rotations(skeleton, channel_values)
    translations = local_translations(skeleton, channel_values)
    orientations = np.empty_like(rotations)
    positions = np.empty_like(translations)
    levels = depth_levels(skeleton.parents)
    root = levels[0]
    orientations[:, root] = rotations[:, root]
    positions[:, root] = translations[:, root]
    for joints in levels[1:]:
        parent = skeleton.parents[joints]
        parent_orientation = orientations[:, parent]
        orientations[:, joints] = parent_orientation @ rotations[:, joints]
        positions[:, joints] = positions[:, parent] + np.einsum(
            "fjab,fjb->fja", parent_orientation, translations[:, joints]
        )
    return positions, orientations
