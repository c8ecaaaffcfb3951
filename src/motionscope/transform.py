"""Rigid motions of a whole take, written into its root channels so the result is still a
complete ``Motion`` (it can be measured, drawn and written back as BVH)."""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np

from motionscope.errors import MotionFormatError
from motionscope.motion import Motion
from motionscope.skeleton import POSITION_CHANNELS


def about_vertical(angles: np.ndarray) -> np.ndarray:
    """``(F, 3, 3)`` rotations about the canonical Z axis by ``angles`` (radians)."""
    cos, sin = np.cos(angles), np.sin(angles)
    turns = np.zeros((len(angles), 3, 3))
    turns[:, 0, 0], turns[:, 0, 1] = cos, -sin
    turns[:, 1, 0], turns[:, 1, 1] = sin, cos
    turns[:, 2, 2] = 1.0
    return turns


def turned_about_vertical(points: np.ndarray, angles: np.ndarray | float) -> np.ndarray:
    """``(F, N, 3)`` points turned about the Z axis by ``(F,)`` (or scalar) ``angles``, radians."""
    angles = np.broadcast_to(np.asarray(angles, dtype=np.float64), points.shape[:1])[:, None]
    cos, sin = np.cos(angles), np.sin(angles)
    turned = np.empty(points.shape)
    term = np.empty(points.shape[:-1])  # one (F, N) temporary, reused: x' = cos x - sin y, y' = sin x + cos y
    np.multiply(cos, points[..., 0], out=turned[..., 0])
    turned[..., 0] -= np.multiply(sin, points[..., 1], out=term)
    np.multiply(sin, points[..., 0], out=turned[..., 1])
    turned[..., 1] += np.multiply(cos, points[..., 1], out=term)
    turned[..., 2] = points[..., 2]
    return turned


def move_rigidly(motion: Motion, yaw: np.ndarray | float, shift: np.ndarray) -> Motion:
    """The motion with every frame turned about the vertical and then shifted.

    ``p' = Rz(yaw) @ p + shift`` for every joint, in the canonical frame; ``yaw`` is ``(F,)``
    or a scalar in radians, ``shift`` is ``(F, 3)`` or ``(3,)`` in metres. The root's channels
    are rewritten (it needs three position and three rotation channels, as BVH and ASF roots
    have), so the new motion's local channels, positions and orientations all agree (the
    positions are turned directly; forward kinematics of the new channels gives the same to
    rounding, which the tests check).
    """
    from scipy.spatial.transform import Rotation  # only rewriting root channels: turning points needs no scipy

    skeleton = motion.skeleton
    n_frames = motion.n_frames
    root_channels = skeleton.channels[0]
    rotations = [c for c in root_channels if c.endswith("rotation")]
    if sorted(rotations) != ["Xrotation", "Yrotation", "Zrotation"] or not set(POSITION_CHANNELS) <= set(root_channels):
        raise MotionFormatError(
            motion.source.path,
            "turning a take needs a root with three position and three rotation channels; "
            f"root '{skeleton.names[0]}' has {', '.join(root_channels) or 'none'}",
        )
    turn = about_vertical(np.broadcast_to(np.asarray(yaw, dtype=np.float64), (n_frames,)))
    shift = np.broadcast_to(np.asarray(shift, dtype=np.float64), (n_frames, 3))
    to_canonical, scale = motion.to_canonical, motion.source.metres_per_unit
    turn_source = to_canonical.T @ turn @ to_canonical  # the same turn in the source's axes

    values = np.array(motion.channel_values, dtype=np.float64)
    order = skeleton.rotation_orders[0].upper()
    axes = np.eye(3) if skeleton.axes is None else skeleton.axes[0]
    columns = np.array([skeleton.channel_column(0, f"{axis}rotation") for axis in order], dtype=np.intp)
    local = Rotation.from_euler(order, values[:, columns], degrees=True).as_matrix()
    turned = axes.T @ turn_source @ axes @ local
    with warnings.catch_warnings():
        # At gimbal lock the Euler triple is not unique; scipy's choice still gives the rotation.
        warnings.filterwarnings("ignore", "Gimbal lock detected", UserWarning)
        values[:, columns] = Rotation.from_matrix(turned).as_euler(order, degrees=True)

    position_columns = np.array([skeleton.channel_column(0, name) for name in POSITION_CHANNELS], dtype=np.intp)
    root = values[:, position_columns]
    values[:, position_columns] = np.einsum("fab,fb->fa", turn_source, root) + shift @ to_canonical / scale

    positions = turned_about_vertical(motion.positions, yaw)
    positions += shift[:, None, :]
    return dataclasses.replace(motion, channel_values=values, positions=positions)
