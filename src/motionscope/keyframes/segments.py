"""The reconstruction error of one stretch between two keys, many stretches at a time.

``evaluate.reconstruct`` rebuilds a frame from the two keys around it alone (local
translations lerp, local rotations slerp, forward kinematics), so the error of frames a+1..b-1
depends on keys a and b only. ``SegmentErrors`` computes that error for arrays of key pairs,
all stretches of one length at once, and remembers it, for the searches that try many key
sets (``merge.move_keys``, the optimum of ``benchmarks/bound_keyframes.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motionscope.channels import local_rotations, local_translations
from motionscope.kinematics import forward_kinematics
from motionscope.motion import Motion

CHUNK_FRAMES = 20_000
"""Rebuilt frames at a time: ``(J, chunk, 3, 3)`` matrices of some 50 MB each."""


@dataclass(frozen=True)
class KeyPoses:
    """Every frame of a take as a potential key: its ``(F, J, 3)`` local translations (metres)
    and the local rotations of its ``rotated`` joints, ``(F, R, 3, 3)`` matrices."""

    translations: np.ndarray
    rotated: np.ndarray
    matrices: np.ndarray

    @classmethod
    def of(cls, motion: Motion) -> KeyPoses:
        skeleton = motion.skeleton
        rotated = np.flatnonzero([bool(order) for order in skeleton.rotation_orders])
        matrices = local_rotations(skeleton, motion.channel_values)[:, rotated]
        translations = local_translations(skeleton, motion.channel_values) * motion.source.metres_per_unit
        return cls(translations, rotated, matrices)

    def turns(self, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """``(S, R, 3)`` rotation vectors of ``R_a^-1 R_b`` from keys ``starts`` to ``ends``."""
        from scipy.spatial.transform import Rotation  # only refining: the other keyframes need no scipy.spatial

        at, to = (Rotation.from_matrix(self.matrices[keys].reshape(-1, 3, 3)) for keys in (starts, ends))
        return (at.inv() * to).as_rotvec().reshape(len(starts), len(self.rotated), 3)


def rebuilt_from(
    motion: Motion, poses: KeyPoses, starts: np.ndarray, ends: np.ndarray, offsets: np.ndarray
) -> np.ndarray:
    """``(S * n, J, 3)`` joint positions (metres) of frames ``starts + offsets`` rebuilt between
    keys ``(S,)`` ``starts`` and ``ends``, segment by segment, ``(n,)`` offsets in each, as
    ``evaluate.reconstruct`` does: local translations lerp, local rotations of the rotated
    joints slerp (as scipy's ``Slerp``: ``R_a exp(t log(R_a^-1 R_b))``), forward kinematics."""
    from scipy.spatial.transform import Rotation

    skeleton = motion.skeleton
    fraction = (offsets / (ends - starts)[:, None]).ravel()  # (S * n,)
    at, to = (np.repeat(poses.translations[keys], len(offsets), axis=0) for keys in (starts, ends))
    translations = at + fraction[:, None, None] * (to - at)
    turned = np.repeat(poses.turns(starts, ends), len(offsets), axis=0) * fraction[:, None, None]
    partial = Rotation.from_rotvec(turned.reshape(-1, 3)).as_matrix().reshape(len(fraction), -1, 3, 3)
    slerped = np.repeat(poses.matrices[starts], len(offsets), axis=0) @ partial
    rotations = np.broadcast_to(np.eye(3), (skeleton.n_joints, len(fraction), 3, 3)).copy()
    rotations[poses.rotated] = slerped.swapaxes(0, 1)
    positions, _ = forward_kinematics(
        skeleton.parents, translations, rotations.swapaxes(0, 1), root_rotation=motion.to_canonical,
        with_orientations=False,
    )
    return positions


def frame_errors_cm(motion: Motion, rebuilt: np.ndarray, frames: np.ndarray) -> np.ndarray:
    """``(P,)`` each rebuilt frame's mean joint distance from the take, cm."""
    return 100 * np.linalg.norm(rebuilt - motion.positions[frames], axis=-1).mean(axis=1)


def length_errors(motion: Motion, poses: KeyPoses, starts: np.ndarray, length: int, offsets: np.ndarray) -> np.ndarray:
    """``(S,)`` the summed mean joint error (cm) of frames ``start + offsets`` rebuilt between
    keys ``start`` and ``start + length``, for each of ``(S,)`` ``starts``, in chunks of at
    most ``CHUNK_FRAMES`` rebuilt frames."""
    if not len(offsets) or not len(starts):
        return np.zeros(len(starts))
    errors = []
    for chunk in np.array_split(starts, -(-len(starts) * len(offsets) // CHUNK_FRAMES)):
        frames = (chunk[:, None] + offsets).ravel()
        rebuilt = rebuilt_from(motion, poses, chunk, chunk + length, offsets)
        errors.append(frame_errors_cm(motion, rebuilt, frames).reshape(-1, len(offsets)).sum(axis=1))
    return np.concatenate(errors)


class SegmentErrors:
    """The summed mean joint error (cm) of the frames strictly between two keys, rebuilt as
    ``evaluate.reconstruct`` rebuilds them; a key set's total over F frames is its
    ``reconstruction_error`` mean. Pairs already asked for are not computed again."""

    def __init__(self, motion: Motion) -> None:
        self.motion = motion
        self.poses = KeyPoses.of(motion)
        self.known: dict[tuple[int, int], float] = {}

    def __call__(self, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """``(S,)`` the error of frames ``a+1..b-1`` for each pair of ``(S,)`` keys ``a < b``."""
        pairs = list(zip(np.asarray(starts).tolist(), np.asarray(ends).tolist()))
        new = np.array(sorted({pair for pair in pairs if pair not in self.known}), dtype=np.intp).reshape(-1, 2)
        lengths = new[:, 1] - new[:, 0]
        for length in np.unique(lengths):
            chosen = new[lengths == length, 0]
            errors = length_errors(self.motion, self.poses, chosen, int(length), np.arange(1, length))
            self.known.update(zip(zip(chosen.tolist(), (chosen + length).tolist()), errors.tolist()))
        return np.array([self.known[pair] for pair in pairs])
