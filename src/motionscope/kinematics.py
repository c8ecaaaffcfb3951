"""Forward kinematics over all frames at once.

A joint's local transform is a translation ``t`` (its rest offset, where the joint has position
channels replaced component by component by their values, as BVH exporters write them) and a
rotation ``C @ R @ C.T``, with ``R`` composed from its rotation channels in the skeleton's
``rotation_orders`` and ``C`` the joint's constant axis frame (identity unless the format has
one, as ASF does). Global transforms are accumulated joint by joint, each step an array
operation over all frames: never a Python loop per frame.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from motionscope.skeleton import POSITION_CHANNELS, Skeleton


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


def forward_kinematics(
    skeleton: Skeleton,
    channel_values: np.ndarray,
    *,
    root_rotation: np.ndarray | None = None,
    scale: float = 1.0,
    with_orientations: bool = True,
) -> tuple[np.ndarray, np.ndarray | None]:
    """Global positions ``(F, J, 3)`` and orientations ``(F, J, 3, 3)`` of every joint.

    ``channel_values`` is ``(F, C)``, translations in source units, rotations in degrees.
    Positions come out in source units times ``scale``, and in the source frame turned by
    ``root_rotation`` (``(3, 3)``, default identity), which is how the canonical frame is made.
    With ``with_orientations=False`` the orientations are not kept (``None``), saving memory.

    The work is laid out frame-last, ``(J, 3, 3, F)``: composing a matrix with a rotation about
    one axis mixes two of its columns, so each rotation channel costs a few multiply-adds over
    all frames and no 3x3 matrix is ever built per frame.
    """
    values = np.ascontiguousarray(np.asarray(channel_values, dtype=np.float64).T)  # (C, F)
    frames = values.shape[1]
    turned = [
        [skeleton.channel_column(joint, f"{axis}rotation") for axis in order]
        for joint, order in enumerate(skeleton.rotation_orders)
    ]
    used = sorted({column for columns in turned for column in columns})
    row = {column: index for index, column in enumerate(used)}
    angles = np.radians(values[used])
    cosines, sines = np.cos(angles), np.sin(angles)
    # Without orientations to return, a joint's frame is needed only while its subtree is being
    # visited: in depth-first order one buffer per depth holds them all.
    slots = np.arange(skeleton.n_joints) if with_orientations else _depth_slots(skeleton.parents)
    orientation = np.empty((slots.max() + 1, 3, 3, frames))
    position = np.empty((skeleton.n_joints, 3, frames))
    scratch = np.empty((2, 3, frames))
    turn = np.eye(3) if root_rotation is None else np.asarray(root_rotation, dtype=np.float64)
    for joint in range(skeleton.n_joints):
        translation = _translation(skeleton, values, joint) * scale
        parent = skeleton.parents[joint]
        frame = orientation[slots[joint]]
        if parent < 0:
            frame[...] = turn[:, :, None]
            position[joint] = _apply(frame, translation)
        else:
            above = orientation[slots[parent]]
            position[joint] = position[parent] + _apply(above, translation)
            if not with_orientations and skeleton.end_sites[joint]:
                continue
            frame[...] = above
        if skeleton.axes is not None:
            frame[...] = np.einsum("abf,bc->acf", frame, skeleton.axes[joint])
        for axis_name, column in zip(skeleton.rotation_orders[joint], turned[joint]):
            _turn_columns(frame, "XYZ".index(axis_name), cosines[row[column]], sines[row[column]], scratch)
        if skeleton.axes is not None:
            frame[...] = np.einsum("abf,cb->acf", frame, skeleton.axes[joint])
    positions = position.transpose(2, 0, 1)
    orientations = orientation.transpose(3, 0, 1, 2) if with_orientations else None
    return positions, orientations


def _depth_slots(parents: np.ndarray) -> np.ndarray:
    """Each joint's depth if the joints are in depth-first order (every parent is the latest
    joint one level up), else each joint's own index."""
    depth = np.zeros(len(parents), dtype=np.intp)
    latest: dict[int, int] = {0: 0}
    for joint in range(1, len(parents)):
        depth[joint] = depth[parents[joint]] + 1
        if latest.get(int(depth[joint]) - 1) != parents[joint]:
            return np.arange(len(parents))
        latest[int(depth[joint])] = joint
    return depth


def _turn_columns(frame: np.ndarray, axis: int, cos: np.ndarray, sin: np.ndarray, scratch: np.ndarray) -> None:
    """``frame <- frame @ R_axis(angle)`` in place, for ``(3, 3, F)`` matrices.

    A rotation about one axis mixes the other two columns: with ``(a, b, c)`` cyclic,
    ``M_b' = M_b cos + M_c sin`` and ``M_c' = M_c cos - M_b sin``.
    """
    b, c = frame[:, (axis + 1) % 3], frame[:, (axis + 2) % 3]
    b_sin, c_sin = scratch
    np.multiply(b, sin, out=b_sin)
    np.multiply(c, sin, out=c_sin)
    b *= cos
    b += c_sin
    c *= cos
    c -= b_sin


def _translation(skeleton: Skeleton, values: np.ndarray, joint: int) -> np.ndarray:
    """The joint's translation: ``(3, 1)`` when constant, ``(3, F)`` with position channels."""
    translation = skeleton.offsets[joint][:, None]
    moved = [(axis, skeleton.channel_column(joint, name)) for axis, name in enumerate(POSITION_CHANNELS)]
    moved = [(axis, column) for axis, column in moved if column is not None]
    if moved:
        translation = np.repeat(translation, values.shape[1], axis=1)
        for axis, column in moved:
            translation[axis] = values[column]
    return translation


def _apply(frame: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """``(3, 3, F)`` matrices times ``(3, F)`` or ``(3, 1)`` vectors -> ``(3, F)``."""
    return frame[:, 0] * vector[0] + frame[:, 1] * vector[1] + frame[:, 2] * vector[2]


def chain_orientations(
    skeleton: Skeleton,
    channel_values: np.ndarray,
    joints: list[int],
    *,
    root_rotation: np.ndarray | None = None,
) -> np.ndarray:
    """``(F, len(joints), 3, 3)`` global orientations of a few joints, computing only them and
    their ancestors (a hand needs its arm and spine, not the legs)."""
    keep = sorted({j for joint in joints for j in [joint, *skeleton.ancestors(joint)]})
    index = {joint: position for position, joint in enumerate(keep)}
    columns = np.concatenate(
        [np.arange(skeleton.channel_starts[j], skeleton.channel_starts[j] + len(skeleton.channels[j])) for j in keep]
    ).astype(np.intp)
    chain = Skeleton(
        names=tuple(skeleton.names[j] for j in keep),
        parents=np.array([-1 if skeleton.parents[j] < 0 else index[skeleton.parents[j]] for j in keep]),
        offsets=skeleton.offsets[keep],
        channels=tuple(skeleton.channels[j] for j in keep),
        end_sites=skeleton.end_sites[keep],
        rotation_orders=tuple(skeleton.rotation_orders[j] for j in keep),
        axes=None if skeleton.axes is None else skeleton.axes[keep],
    )
    _, orientations = forward_kinematics(chain, np.asarray(channel_values)[:, columns], root_rotation=root_rotation)
    return orientations[:, [index[j] for j in joints]]
