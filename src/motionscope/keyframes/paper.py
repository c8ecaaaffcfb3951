"""Method ``paper``: the keyframe rules of Hirao & Saitoh (sec. 3), literally.

1. **Static candidates.** Every bone's angle to the centre vector (eq. 1), its inter-frame
   velocity ``v_k(i)`` (deg/s; by default unsmoothed, as in the paper: central differences);
   frame i is a candidate of bone k where the velocity is zero, ``|v_k(i)| <= zero_velocity
   * scale``, or where it changes sign between frames i - 1 and i (the one of the two with the
   smaller ``|v_k|``, the one nearer the zero). ``scale`` is the take's ``scale_quantile`` of
   the largest bone velocity per frame, so "zero" is relative to how fast this take moves.
   The bones' candidates are merged: a frame is a candidate if it is one for any bone.
2. **Refinement.** The right hand's inter-frame 3-D distance (``hand_speed``, m/s) does not
   fall to zero while the hand moves, though a bone angle may stay constant: a candidate is
   rejected where the right hand's speed exceeds ``hand_moving`` times the take's
   ``scale_quantile`` of it (``refine=False`` keeps the unrefined candidates).
3. **Static states.** The paper keeps candidate *frames*; consecutive ones (gaps of up to
   ``merge_s`` closed) are one pause, and each pause gives one static state at its centre,
   the mean of its candidate frames (``candidates.py``), scored by its length in seconds.
4. **Action states.** In each movement between two pauses, the frame of maximum bone-angle
   acceleration: the largest ``|a(i)|`` (deg/s^2, the Euclidean norm over the bones of the
   second differences), which is its score.

The paper's own results show where these rules fail, and this implementation keeps them:
exact zeros never occur in noisy data while sign changes do on every bone many times a
second (``features/angles.py``), a still bone is a candidate on every frame, and the maximum
acceleration of a smooth movement lies near its start and end, not at its middle; on constant
speed it is wherever the speed changes. Method ``robust`` (``robust.py``) is ours.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from motionscope.channels import BLOCK_FRAMES, by_blocks
from motionscope.features.angles import Smoothing, bone_angle_rates
from motionscope.features.speed import hand_speed
from motionscope.keyframes.candidates import (
    bone_parameters,
    frames_in,
    keyframes,
    movement_peaks,
    pause_states,
    pauses,
    smoothing_parameters,
    take_scale,
)
from motionscope.keyframes.result import Keyframes
from motionscope.motion import Motion

INTER_FRAME = Smoothing("none")
"""The paper's velocity: differences of the raw angles."""


def sign_changes(velocity: np.ndarray) -> np.ndarray:
    """``(F, K)`` True at a frame whose bone velocity changes sign against the previous frame
    or the next one, keeping of the two frames of each change the one with the smaller speed."""
    changed = np.sign(velocity[1:]) * np.sign(velocity[:-1]) < 0  # between i and i + 1
    later = np.abs(velocity[1:]) < np.abs(velocity[:-1])
    marks = np.zeros(velocity.shape, dtype=bool)
    marks[1:] |= changed & later
    marks[:-1] |= changed & ~later
    return marks


def static_candidates(velocity: np.ndarray, zero_deg_s: float) -> np.ndarray:
    """``(F,)`` True at a frame where some bone's ``(F, K)`` velocity is at most ``zero_deg_s``
    or changes sign (``sign_changes``): the merged static candidates. Worked out ``BLOCK_FRAMES``
    frames at a time, each block with a frame either side for its sign changes, so that no
    ``(F, K)`` temporary is made (at a million frames each was a fresh 100 MiB, paid for in
    page faults): the same frames as over the whole take at once."""
    n_frames = len(velocity)
    candidate = np.empty(n_frames, dtype=bool)
    for start in range(0, n_frames, BLOCK_FRAMES):
        stop, before = min(start + BLOCK_FRAMES, n_frames), min(start, 1)
        around = velocity[start - before : stop + 1]
        marks = (np.abs(around) <= zero_deg_s) | sign_changes(around)
        candidate[start:stop] = marks[before : before + stop - start].any(axis=1)
    return candidate


def paper_keyframes(
    motion: Motion,
    *,
    bones: Mapping[str, tuple[str, str]] | None = None,
    smoothing: Smoothing = INTER_FRAME,
    zero_velocity: float = 0.01,
    hand_moving: float = 0.1,
    merge_s: float = 0.1,
    scale_quantile: float = 0.95,
    refine: bool = True,
    pair_s: float | None = None,
) -> Keyframes:
    """Static and action states by the paper's rules (see the module docstring).

    Args:
        motion: the take.
        bones: name -> (proximal, distal) roles or joints; default ``DEFAULT_BONES``.
        smoothing: applied to the bone angles before differencing; default none (the paper's
            inter-frame velocity).
        zero_velocity: a bone's velocity counts as zero at or below this fraction of the
            take's velocity scale.
        hand_moving: the refinement rejects a candidate where the right hand's speed is above
            this fraction of the take's scale of it.
        merge_s: candidates this close (seconds of non-candidate frames between them) belong
            to one pause.
        scale_quantile: the quantile of a per-frame quantity over the take that sets its scale.
        refine: apply the right-hand refinement.
        pair_s: pauses lasting at least this long (s) give two static states, their first and
            last frame; None (the default): every pause gives one, its centre.

    Returns:
        ``Keyframes`` with ``method="paper"``. Static scores: the pause's length (s); action
        scores: the bone-angle acceleration (deg/s^2). ``parameters`` holds every argument
        (the smoothing as applied) and the thresholds they resolved to on this take. A take
        without motion (one frame, or perfectly still) is one pause: one static state at its
        middle and no action state. ``notes`` say why a take has no static state (no bone
        velocity near zero or changing sign, or the refinement rejected every candidate) or no
        action state (fewer than two pauses).

    Raises:
        RoleError: a role the bones, the centre vector or the right wrist need is missing.
        ValueError: a bone has zero length in some frame.
    """
    rates = bone_angle_rates(motion, bones, smoothing)
    fastest = np.empty(motion.n_frames)
    by_blocks(rates.velocity_deg_s, lambda block: (np.abs(block).max(axis=1),), fastest)
    zero_deg_s = zero_velocity * take_scale(fastest, scale_quantile)
    candidate = static_candidates(rates.velocity_deg_s, zero_deg_s)
    still = candidate.copy()
    hand = hand_speed(motion, "right")
    moving_m_s = hand_moving * take_scale(hand, scale_quantile)
    if refine:
        still &= hand <= moving_m_s
    runs = pauses(still, frames_in(merge_s, motion.fps))
    static = pause_states(runs, still.astype(np.float64), motion.fps, pair_s)
    acceleration = np.empty(motion.n_frames)
    by_blocks(rates.acceleration_deg_s2, lambda block: (np.linalg.norm(block, axis=1),), acceleration)
    action = movement_peaks(static, lambda a, b: acceleration[a + 1 : b])
    parameters = {
        "bones": bone_parameters(bones),
        "smoothing": smoothing_parameters(rates.smoothing),
        "zero_velocity": zero_velocity,
        "hand_moving": hand_moving,
        "merge_s": merge_s,
        "scale_quantile": scale_quantile,
        "refine": refine,
        "pair_s": pair_s,
        "zero_velocity_deg_s": zero_deg_s,
        "hand_moving_m_s": moving_m_s,
    }
    return keyframes("paper", motion, static, action, parameters, _no_pause(candidate, parameters))


def _no_pause(candidate: np.ndarray, parameters: dict) -> str:
    """Why the paper's rules found no pause, given the ``(F,)`` candidate frames before the
    refinement (see ``candidates.state_notes``)."""
    if not candidate.any():
        return (
            f"no bone's angle velocity came within {parameters['zero_velocity_deg_s']:.3g} deg/s of zero "
            f"(zero_velocity {parameters['zero_velocity']} of the take's scale) or changed sign"
        )
    return (
        f"the right-hand refinement rejected each of the {int(candidate.sum())} candidate frames (a bone's "
        f"angle velocity near zero or changing sign): the right wrist moved faster than "
        f"{parameters['hand_moving_m_s']:.3g} m/s (hand_moving {parameters['hand_moving']} of its scale) "
        "on every one; refine=False keeps them"
    )
