"""How keyframes are judged (Hirao & Saitoh, sec. 3; Xiao et al. 2006): against labelled events, against segment
boundaries, and by how well the take is rebuilt from them.

* ``match_events``: precision, recall and F1 of predicted frames against true ones, each true
  event matched to at most one prediction within a tolerance window.
* ``boundary_recall``: the share of labelled segment boundaries with a static keyframe near.
* ``reconstruct`` / ``reconstruction_error``: keep only the keyframes, rebuild every other frame
  by interpolating the local joint transforms between the two keyframes around it (the root
  position and every position channel linearly, every joint rotation by slerp), run forward
  kinematics, and measure the joint position error in centimetres against the take.
* ``uniform_frames``: the baseline, ``count`` evenly spaced frames.

Frames are 0-based indices into the take throughout; tolerances are in frames, inclusive.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.spatial.transform import Rotation, Slerp

from motionscope.channels import local_rotations, local_translations
from motionscope.errors import OptionError
from motionscope.kinematics import forward_kinematics
from motionscope.motion import Motion

Frames = Sequence[int] | np.ndarray


def match_events(predicted: Frames, truth: Frames, tolerance: int) -> dict:
    """Match predicted frames to true ones, one to one, within ``tolerance`` frames.

    The matching is optimal, not greedy: it pairs as many events as possible and, among the
    matchings that do, takes the one of least total distance (``linear_sum_assignment``). A
    greedy pass by distance can pair fewer: with truth ``[0, 3]``, predictions ``[2, 5]`` and a
    tolerance of 2 it takes the closest pair ``(2, 3)`` first and leaves nothing for ``0``.
    It works on the ``(P, T)`` matrix of distances, fine for thousands of events a side.

    Args:
        predicted: ``(P,)`` frames, in any order (repeats are separate events).
        truth: ``(T,)`` frames.
        tolerance: the largest ``|predicted - truth|`` that still matches, frames, >= 0.

    Returns:
        ``precision`` (matched / P), ``recall`` (matched / T), ``f1`` (their harmonic mean),
        all 0.0 when either side is empty or nothing matches, and ``pairs``: the matched
        ``(predicted, truth)`` frames as a list of int tuples, sorted by the true frame.
    """
    if tolerance < 0:
        raise OptionError(f"tolerance must be >= 0 frames, got {tolerance}")
    predicted = np.asarray(predicted, dtype=np.int64).ravel()
    truth = np.asarray(truth, dtype=np.int64).ravel()
    pairs: list[tuple[int, int]] = []
    if len(predicted) and len(truth):
        distance = np.abs(predicted[:, None] - truth[None, :])
        # Every pair within reach is worth more than all distances together can cost, so the
        # assignment first maximises the number of pairs, then minimises their distance.
        reward = (tolerance + 1) * (min(len(predicted), len(truth)) + 1)
        cost = np.where(distance <= tolerance, distance - reward, 0)
        rows, cols = linear_sum_assignment(cost)
        close = distance[rows, cols] <= tolerance
        pairs = sorted(
            ((int(predicted[r]), int(truth[c])) for r, c in zip(rows[close], cols[close])),
            key=lambda pair: (pair[1], pair[0]),
        )
    matched = len(pairs)
    precision = matched / len(predicted) if matched else 0.0
    recall = matched / len(truth) if matched else 0.0
    f1 = 2 * precision * recall / (precision + recall) if matched else 0.0
    return {"precision": precision, "recall": recall, "f1": f1, "pairs": pairs}


def boundary_recall(static_frames: Frames, boundaries: Frames, tolerance: int) -> float:
    """The share of ``boundaries`` (labelled segment changes, frames) that have a static
    keyframe within ``tolerance`` frames; one static frame may serve several boundaries (this
    asks whether each boundary was found, not how many keyframes were right). NaN when there
    are no boundaries."""
    if tolerance < 0:
        raise OptionError(f"tolerance must be >= 0 frames, got {tolerance}")
    static = np.asarray(static_frames, dtype=np.int64).ravel()
    boundaries = np.asarray(boundaries, dtype=np.int64).ravel()
    if not len(boundaries):
        return float("nan")
    if not len(static):
        return 0.0
    nearest = np.abs(boundaries[:, None] - static[None, :]).min(axis=1)
    return float(np.mean(nearest <= tolerance))


def uniform_frames(n_frames: int, count: int) -> np.ndarray:
    """``(count,)`` int frames evenly spaced over a take of ``n_frames``, the first (0) and the
    last (``n_frames - 1``) included: ``round(linspace(0, n_frames - 1, count))``, which never
    repeats a frame while ``count <= n_frames``. ``count`` is 2 to ``n_frames`` (1 for a
    one-frame take)."""
    if not min(2, n_frames) <= count <= n_frames:
        raise OptionError(f"count must be 2 to {n_frames} (the take's frames), got {count}")
    return np.round(np.linspace(0, n_frames - 1, count)).astype(np.intp)


def _key_frames(frames: Frames, n_frames: int) -> np.ndarray:
    """``(K,)`` sorted unique int frames with the take's first and last frame added (an
    interpolation needs a key at both ends)."""
    frames = np.asarray(frames, dtype=np.int64).ravel()
    if len(frames) and (frames.min() < 0 or frames.max() >= n_frames):
        raise OptionError(f"keyframes must be within 0..{n_frames - 1}, got {frames.min()}..{frames.max()}")
    return np.union1d(frames, [0, n_frames - 1]).astype(np.intp)


def reconstruct(motion: Motion, frames: Frames) -> np.ndarray:
    """``(F, J, 3)`` every joint's position (metres, canonical frame, end sites included)
    rebuilt from the keyframes alone.

    Between two consecutive keyframes every joint's local translation (the root position and
    any other position channel; constant offsets stay as they are) is interpolated linearly
    and every local joint rotation by spherical linear interpolation (``Slerp``, the shorter
    way round), at the same fraction of the way from one key to the next; forward kinematics
    then turns the local transforms into global positions, as ``Motion.positions`` are made.
    The first and last frame are always keys (added if ``frames`` lacks them), so keeping all
    frames gives back ``motion.positions``.
    """
    n_frames = motion.n_frames
    keys = _key_frames(frames, n_frames)
    if n_frames == 1:  # the only frame is a key
        return motion.positions.copy()
    skeleton = motion.skeleton
    key_values = motion.channel_values[keys]
    every = np.arange(n_frames)
    segment = np.minimum(np.searchsorted(keys, every, side="right") - 1, len(keys) - 2)
    fraction = (every - keys[segment]) / (keys[segment + 1] - keys[segment])
    key_translations = local_translations(skeleton, key_values).swapaxes(0, 1)  # (J, K, 3)
    start, end = key_translations[:, segment], key_translations[:, segment + 1]
    translations = start + fraction[:, None] * (end - start)
    key_rotations = local_rotations(skeleton, key_values)
    rotations = np.broadcast_to(np.eye(3), (skeleton.n_joints, n_frames, 3, 3)).copy()
    for joint in np.flatnonzero([bool(order) for order in skeleton.rotation_orders]):
        slerp = Slerp(keys, Rotation.from_matrix(key_rotations[:, joint]))
        rotations[joint] = slerp(every).as_matrix()
    positions, _ = forward_kinematics(
        skeleton.parents, translations.swapaxes(0, 1), rotations.swapaxes(0, 1),
        root_rotation=motion.to_canonical, scale=motion.source.metres_per_unit, with_orientations=False,
    )
    return positions


def reconstruction_error(motion: Motion, frames: Frames) -> dict:
    """How far ``reconstruct(motion, frames)`` is from the take: ``mean_cm`` and ``max_cm``,
    the mean and the largest distance in centimetres between a rebuilt and a recorded joint,
    over every frame (the keyframes, where it is 0, included) and every joint, end sites
    included (they are the hands', feet's and head's extremities a viewer sees), and
    ``keyframes``, how many keys were used (with the first and last frame added)."""
    rebuilt = reconstruct(motion, frames)
    distance_cm = 100 * np.linalg.norm(rebuilt - motion.positions, axis=-1)
    return {
        "mean_cm": float(distance_cm.mean()),
        "max_cm": float(distance_cm.max()),
        "keyframes": int(len(_key_frames(frames, motion.n_frames))),
    }
