"""A skeleton's channel values turned into local transforms, and through them into global poses.

A joint's local translation is its rest offset, where the joint has position channels replaced
component by component by their values (as BVH exporters write them); its local rotation is
``C @ R @ C.T``, with ``R`` composed from its rotation channels in the skeleton's
``rotation_orders`` (``R = R_a @ R_b @ R_c`` for ``"abc"``) and ``C`` the joint's constant axis
frame (identity unless the format has one, as ASF does). ``kinematics`` does the rest, on
plain arrays.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from motionscope.kinematics import Buffers, forward_kinematics
from motionscope.skeleton import POSITION_CHANNELS, Skeleton

BLOCK_FRAMES = 4096
"""Frames a whole-take kernel (forward kinematics here, bone angles, the stick figure's bones)
works on at a time: a block's arrays stay in the CPU's cache, so a long take costs no large
temporaries nor their page faults (docs/performance.md)."""


def local_rotations(
    skeleton: Skeleton, channel_values: np.ndarray, joints: list[int] | None = None, buffers: Buffers | None = None
) -> np.ndarray:
    """``(F, J, 3, 3)`` every joint's rotation relative to its parent (or only ``joints``'s).

    ``channel_values`` is ``(F, C)`` with rotations in degrees. The matrices are built
    frame-last: a rotation about one axis mixes two columns, so each rotation channel costs a
    few multiply-adds over all frames. With ``buffers`` the working arrays and the result come
    from it (``kinematics.Buffers``; the result is overwritten by the next call).
    """
    buffers = Buffers() if buffers is None else buffers
    chosen = list(range(skeleton.n_joints)) if joints is None else list(joints)
    orders = skeleton.rotation_orders or ()
    turns = [(slot, joint, axis) for slot, joint in enumerate(chosen) for axis in orders[joint]]
    columns = np.array([skeleton.channel_column(joint, f"{axis}rotation") for _, joint, axis in turns], dtype=np.intp)
    values = np.asarray(channel_values, dtype=np.float64)
    n_frames = values.shape[0]
    # (F, turns) arrays, used as (turns, F) views: the same memory order as values[:, columns]
    angles = buffers.empty("rotations.angles", (n_frames, len(turns)))
    for slot, column in enumerate(columns):  # column by column: 3x np.take(axis=1)'s speed (27x for a short chain)
        angles[:, slot] = values[:, column]
    np.radians(angles, out=angles)
    cosines = np.cos(angles, out=buffers.empty("rotations.cosines", angles.shape)).T
    sines = np.sin(angles, out=buffers.empty("rotations.sines", angles.shape)).T
    rotations = buffers.empty("rotations", (len(chosen), 3, 3, n_frames))
    first = [True] * len(chosen)
    scratch = buffers.empty("rotations.scratch", (2, 3, n_frames))
    for (slot, _, axis), cos, sin in zip(turns, cosines, sines):
        if first[slot]:
            _elementary(rotations[slot], "XYZ".index(axis), cos, sin)
            first[slot] = False
        else:
            _turn_columns(rotations[slot], "XYZ".index(axis), cos, sin, scratch)
    for unturned in np.flatnonzero(first):  # no rotation channels: the identity
        rotations[unturned] = np.eye(3)[..., None]
    if skeleton.axes is not None:
        axes = skeleton.axes[list(chosen)]
        rotations = np.einsum("jab,jbcf,jdc->jadf", axes, rotations, axes)
    return rotations.transpose(3, 0, 1, 2)


def _elementary(frame: np.ndarray, axis: int, cos: np.ndarray, sin: np.ndarray) -> None:
    """``frame <- R_axis(angle)`` for ``(3, 3, F)`` matrices: with ``(a, b, c)`` cyclic, column
    ``a`` is ``e_a``, column ``b`` is ``cos e_b + sin e_c`` and column ``c`` ``cos e_c - sin e_b``."""
    b, c = (axis + 1) % 3, (axis + 2) % 3
    frame[...] = 0.0
    frame[axis, axis] = 1.0
    frame[b, b] = cos
    frame[c, b] = sin
    frame[b, c] = -sin
    frame[c, c] = cos


def _turn_columns(frame: np.ndarray, axis: int, cos: np.ndarray, sin: np.ndarray, scratch: np.ndarray) -> None:
    """``frame <- frame @ R_axis(angle)`` in place, for ``(3, 3, F)`` matrices.

    With ``(a, b, c)`` cyclic, ``M_b' = M_b cos + M_c sin`` and ``M_c' = M_c cos - M_b sin``.
    """
    b, c = frame[:, (axis + 1) % 3], frame[:, (axis + 2) % 3]
    b_sin, c_sin = scratch
    np.multiply(b, sin, out=b_sin)
    np.multiply(c, sin, out=c_sin)
    b *= cos
    b += c_sin
    c *= cos
    c -= b_sin


def local_translations(
    skeleton: Skeleton, channel_values: np.ndarray, joints: list[int] | None = None, buffers: Buffers | None = None
) -> np.ndarray:
    """``(F, J, 3)`` every joint's translation from its parent (or only ``joints``'s), source
    units; from ``buffers`` as ``local_rotations``'s result."""
    values = np.asarray(channel_values, dtype=np.float64)
    chosen = list(range(skeleton.n_joints)) if joints is None else list(joints)
    buffers = Buffers() if buffers is None else buffers
    translations = buffers.copy("translations", np.broadcast_to(skeleton.offsets[chosen], (values.shape[0], len(chosen), 3)))
    for slot, joint in enumerate(chosen):
        for axis, name in enumerate(POSITION_CHANNELS):
            column = skeleton.channel_column(joint, name)
            if column is not None:
                translations[:, slot, axis] = values[:, column]
    return translations


def global_poses(
    skeleton: Skeleton,
    channel_values: np.ndarray,
    *,
    root_rotation: np.ndarray | None = None,
    scale: float = 1.0,
    with_orientations: bool = True,
) -> tuple[np.ndarray, np.ndarray | None]:
    """Global positions ``(F, J, 3)`` and orientations ``(F, J, 3, 3)`` from ``(F, C)`` channel
    values (source units, degrees): ``kinematics.forward_kinematics`` of the local transforms.

    Positions come out in source units times ``scale``, in the source frame turned by
    ``root_rotation`` (``(3, 3)``, default identity), which is how the canonical frame is made.
    Both are arrays of their own (positions contiguous, orientations a frame-last array seen
    frames first), computed ``BLOCK_FRAMES`` frames at a time (``by_blocks``), so the local
    transforms are never held for the whole take.
    """
    values = np.asarray(channel_values, dtype=np.float64)
    n_frames, n_joints = values.shape[0], skeleton.n_joints
    positions = np.empty((n_frames, n_joints, 3))
    # frame-last memory, as one pass over all frames lays them out, so that what is computed
    # from them (a matmul, a reduction) meets the same layout and gives the same bits
    orientations = np.empty((n_joints, 3, 3, n_frames)).transpose(3, 0, 1, 2) if with_orientations else None
    buffers = Buffers()

    def block_poses(block: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        return forward_kinematics(
            skeleton.parents,
            local_translations(skeleton, block, buffers=buffers),
            local_rotations(skeleton, block, buffers=buffers),
            root_rotation=root_rotation,
            scale=scale,
            with_orientations=with_orientations,
            buffers=buffers,
        )

    by_blocks(values, block_poses, positions, orientations)
    return positions, orientations


def by_blocks(values: np.ndarray, compute, *outputs: np.ndarray | None) -> None:
    """``outputs[i][a:b] <- compute(values[a:b])[i]`` for blocks of ``BLOCK_FRAMES`` frames.

    A whole-take kernel's temporaries then stay the size of a block (a few MiB, reused by the
    allocator) instead of growing with the take: fresh temporaries of hundreds of MiB cost a
    page fault per 4 KiB, which made the per-frame time grow with the frame count. The
    kernels are elementwise along the frames, so the result is the same to the last bit.
    An output given as None is not stored.
    """
    for start in range(0, values.shape[0], BLOCK_FRAMES):
        block = slice(start, start + BLOCK_FRAMES)
        for out, part in zip(outputs, compute(values[block])):
            if out is not None:
                out[block] = part


def chain_orientations(
    skeleton: Skeleton,
    channel_values: np.ndarray,
    joints: list[int],
    *,
    root_rotation: np.ndarray | None = None,
) -> np.ndarray:
    """``(F, len(joints), 3, 3)`` global orientations of a few joints, computing only them and
    their ancestors (a hand needs its arm and spine, not the legs)."""
    values = np.asarray(channel_values, dtype=np.float64)
    orientations = np.empty((len(joints), 3, 3, values.shape[0])).transpose(3, 0, 1, 2)  # frame-last, as global_poses's
    chain = _chain_kernel(skeleton, joints, root_rotation)
    by_blocks(values, lambda block: (chain(block),), orientations)
    return orientations


def chain_vectors(
    skeleton: Skeleton,
    channel_values: np.ndarray,
    joint: int,
    vector: np.ndarray,
    *,
    root_rotation: np.ndarray | None = None,
) -> np.ndarray:
    """``(F, 3)`` a ``(3,)`` vector fixed in ``joint``'s own axes, in the global frame of every
    frame: ``chain_orientations(...)[:, 0] @ vector``, the same bits, but a block at a time, so
    the joint's ``(F, 3, 3)`` orientations are never held (72 bytes per frame)."""
    values = np.asarray(channel_values, dtype=np.float64)
    vectors = np.empty((values.shape[0], 3))
    chain = _chain_kernel(skeleton, [joint], root_rotation)
    # a block's orientations laid out frame-last as chain_orientations's are, so that the
    # product meets the same layout (numpy's matmul then takes the same path: the same bits)
    staged = np.empty((1, 3, 3, BLOCK_FRAMES)).transpose(3, 0, 1, 2)

    def block_vectors(block: np.ndarray) -> tuple[np.ndarray]:
        frames = staged[: len(block)]
        frames[...] = chain(block)
        return (frames[:, 0] @ vector,)

    by_blocks(values, block_vectors, vectors)
    return vectors


def _chain_kernel(
    skeleton: Skeleton, joints: list[int], root_rotation: np.ndarray | None
) -> Callable[[np.ndarray], np.ndarray]:
    """A function of a block's ``(B, C)`` channel values giving ``(B, len(joints), 3, 3)`` the
    global orientations of ``joints``, from forward kinematics of them and their ancestors
    alone, its working arrays reused from block to block."""
    keep = sorted({j for joint in joints for j in [joint, *skeleton.ancestors(joint)]})
    index = {joint: slot for slot, joint in enumerate(keep)}
    parents = np.array([-1 if skeleton.parents[j] < 0 else index[int(skeleton.parents[j])] for j in keep])
    translations = np.zeros((len(keep), 3))  # orientations do not depend on translations
    chosen = [index[j] for j in joints]
    buffers = Buffers()

    def block_orientations(block: np.ndarray) -> np.ndarray:
        _, chain = forward_kinematics(
            parents, translations, local_rotations(skeleton, block, keep, buffers), root_rotation=root_rotation, buffers=buffers
        )
        assert chain is not None  # asked for
        return chain[:, chosen]

    return block_orientations
