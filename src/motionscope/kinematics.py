"""Forward kinematics over all frames at once, on plain arrays.

A joint's local transform is a translation ``t`` from its parent and a rotation ``R`` relative
to its parent; its global orientation is ``G_j = G_parent @ R_j`` and its global position
``p_j = p_parent + G_parent @ t_j`` (the root's parent frame is ``root_rotation``). Joints come
parents first (``parents[j] < j``). Global transforms are accumulated joint by joint, each step
an array operation over all frames: never a Python loop per frame. Where the arrays come from
(a skeleton's channels, interpolated keyframes) is not this module's business: it imports
nothing of motionscope's.
"""

from __future__ import annotations

import numpy as np


def forward_kinematics(
    parents: np.ndarray,
    translations: np.ndarray,
    rotations: np.ndarray,
    *,
    root_rotation: np.ndarray | None = None,
    scale: float = 1.0,
    with_orientations: bool = True,
) -> tuple[np.ndarray, np.ndarray | None]:
    """Global positions ``(F, J, 3)`` and orientations ``(F, J, 3, 3)`` of every joint.

    Args:
        parents: ``(J,)`` int, each joint's parent, ``-1`` for the root, parents first.
        translations: ``(F, J, 3)`` (or ``(J, 3)`` for every frame) local translations.
        rotations: ``(F, J, 3, 3)`` local rotations (columns: the joint's axes in its parent's).
        root_rotation: ``(3, 3)`` frame the root is placed in, default identity.
        scale: multiplies every translation (a unit change), so positions come out in the
            translations' units times ``scale``.
        with_orientations: if false the orientations are not kept (``None``), saving memory;
            a joint without children then needs none.

    The work is laid out frame-last, ``(J, 3, 3, F)``, so each joint costs a few dozen
    multiply-adds over all frames.
    """
    parents = np.asarray(parents, dtype=np.intp)
    n_joints = len(parents)
    local = np.moveaxis(np.asarray(rotations, dtype=np.float64), 0, -1)  # (J, 3, 3, F)
    n_frames = local.shape[-1]
    offsets = np.asarray(translations, dtype=np.float64)
    # (J, 3, F | 1), contiguous along the frames: each joint's step then reads memory in order
    offsets = np.ascontiguousarray(np.moveaxis(offsets, 0, -1)) if offsets.ndim == 3 else offsets[..., None]
    has_children = np.zeros(n_joints, dtype=bool)
    has_children[parents[parents >= 0]] = True
    # Without orientations to return, a joint's frame is needed only while its subtree is being
    # visited: in depth-first order one buffer per depth holds them all.
    slots = np.arange(n_joints) if with_orientations else _depth_slots(parents)
    orientation = np.empty((slots.max() + 1, 3, 3, n_frames))
    position = np.empty((n_joints, 3, n_frames))
    turn = np.eye(3) if root_rotation is None else np.asarray(root_rotation, dtype=np.float64)
    for joint in range(n_joints):
        parent = parents[joint]
        above = turn[:, :, None] if parent < 0 else orientation[slots[parent]]
        _apply(above, offsets[joint], out=position[joint])
        if parent >= 0:
            position[joint] += position[parent]
        if with_orientations or has_children[joint]:
            _compose(above, local[joint], orientation[slots[joint]])
    if scale != 1.0:  # rotations keep lengths: scaling every translation scales every position
        position *= scale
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


def _apply(frame: np.ndarray, vector: np.ndarray, out: np.ndarray) -> None:
    """``out <- frame @ vector`` for ``(3, 3, F)`` (or ``(3, 3, 1)``) matrices and ``(3, F)`` or
    ``(3, 1)`` vectors, into ``(3, F)``."""
    np.einsum("abf,bf->af", frame, np.broadcast_to(vector, out.shape), out=out)


def _compose(above: np.ndarray, local: np.ndarray, out: np.ndarray) -> None:
    """``out <- above @ local`` for ``(3, 3, F)`` matrices (``above`` may be ``(3, 3, 1)``)."""
    np.einsum("abf,bcf->acf", np.broadcast_to(above, out.shape), local, out=out)
