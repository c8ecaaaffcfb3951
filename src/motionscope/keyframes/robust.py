"""Method ``robust``: ours, for noisy takes at any frame rate and any performer's pace
(Hirao & Saitoh, sec. 3; Xiao et al. 2006). Every threshold is a fraction of a speed scale set by the take itself.

1. **Pose speed.** The bone angles are smoothed (``features/angles.py``; a 3 Hz Butterworth
   by default, lower than the features' 6 Hz: pauses need no sharp velocities, and it leaves
   less than half the noise) and their velocities combined into one pose speed, the
   Euclidean norm over the bones (deg/s).
2. **Hand speeds.** A bone angle can stay constant while its limb moves (an arm circling in a
   cone about the trunk), so both wrists' speeds count too: the straight-line distance a
   wrist covers from ``hand_window_s / 2`` before a frame to as long after it, over that time
   (m/s). Unlike frame-to-frame steps, the chord does not add up the noise of every frame:
   2 mm of jitter makes about 0.03 m/s (median) at any frame rate. The faster hand counts.
3. **Motion level.** Each speed over its scale, the take's ``scale_quantile`` of it; the
   larger of the two is the frame's motion level, about 1 while the take moves at its typical
   fast pace. A scale is never below its floor, ``pose_scale_floor_deg_s`` or
   ``hand_scale_floor`` body heights per second, so a take that barely moves does not make
   its noise look like motion: 2 mm of jitter on a body standing still makes pose speeds of
   8-16 deg/s (median to 99th percentile, 30 fps; less at 120) and hand speeds of 0.03-0.05
   m/s, a tenth of the floors or less, so within ``still``. Of the real takes in the shared
   data, the median moves at 350 deg/s and 1.3 heights/s; one in ten (bows, timid waves)
   moves below the pose floor.
4. **Pauses (the dead band).** No filter stops a velocity's sign flipping inside a hold, so
   a frame is still where its level is below ``still``; runs of still frames, with gaps of
   up to ``merge_s`` closed (noise flickers across any threshold), are pauses.
5. **Turns.** A reversal need not stop the whole body (one arm turns while the other is still
   on its way), so a minimum of the level at least ``reversal_depth`` below the peaks either
   side, and at most ``reversal_ceiling``, is a static state too, a pause one frame long.
6. **Static states.** One per pause, at its centre weighted by stillness (``candidates.py``;
   a hold counts once, as the demo's truth does: ``Hold.frame``), scored by the pause's
   length in seconds (one frame's time for a turn); with ``pair_s``, a pause lasting that
   long gives its first and last frames instead.
7. **Action states.** In each movement, from one pause's last static state to the next
   pause's first, the posture farthest from both: the frame that maximises the smaller of its
   distances (Euclidean over the bones' smoothed angles, degrees) to the two static
   postures, which is its score. For a movement from one pose to another that is the frame
   halfway in pose: the peak speed of a smooth, symmetric movement, and the middle of one at
   constant speed, where the paper's maximum acceleration says nothing. A movement that
   keeps every bone angle (the cone) has no farthest posture: its scores are all about 0.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np

from motionscope.features.angles import POSE_SMOOTHING, Smoothing, pose_rates
from motionscope.keyframes.candidates import (
    bone_parameters,
    covering,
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
from motionscope.peaks import prominent_peaks


def chord_speed(motion: Motion, side: str, window_s: float) -> np.ndarray:
    """``(F,)`` m/s: the ``{side}_wrist``'s displacement from ``window_s / 2`` before each
    frame to as long after it (at least one frame each way, clipped at the take's ends),
    divided by the time between; 0 for a single frame."""
    wrist = motion.position(f"{side}_wrist")
    frames = np.arange(len(wrist))
    reach = max(1, frames_in(window_s / 2, motion.fps))
    before, after = np.maximum(frames - reach, 0), np.minimum(frames + reach, len(wrist) - 1)
    span = np.maximum(after - before, 1) / motion.fps
    return np.linalg.norm(wrist[after] - wrist[before], axis=1) / span


def motion_level(
    pose_speed: np.ndarray, hand_speed: np.ndarray, pose_scale: float, hand_scale: float
) -> np.ndarray:
    """``(F,)`` how fast the body moves, as a fraction of the take's scale: the larger of the
    pose speed over ``pose_scale`` and the hand speed over ``hand_scale`` (both ``(F,)``, in
    the scales' units)."""
    return np.maximum(pose_speed / pose_scale, hand_speed / hand_scale)


def reversals(level: np.ndarray, covered: np.ndarray, depth: float, ceiling: float) -> np.ndarray:
    """``(R,)`` frames where the motion turns without pausing: the minima of ``(F,)`` ``level``
    that lie at least ``depth`` below the lower of the peaks either side (their prominence)
    and at most at ``ceiling``, outside the ``(F,)`` ``covered`` frames (the pauses)."""
    dips = prominent_peaks(-level, depth)
    return dips[(level[dips] <= ceiling) & ~covered[dips]]


def robust_keyframes(
    motion: Motion,
    *,
    bones: Mapping[str, tuple[str, str]] | None = None,
    smoothing: Smoothing = POSE_SMOOTHING,
    hand_window_s: float = 0.2,
    scale_quantile: float = 0.95,
    pose_scale_floor_deg_s: float = 150.0,
    hand_scale_floor: float = 0.3,
    still: float = 0.1,
    merge_s: float = 0.2,
    reversal_depth: float = 0.3,
    reversal_ceiling: float = 0.5,
    pair_s: float | None = None,
) -> Keyframes:
    """Static and action states by our rules (see the module docstring).

    Args:
        motion: the take.
        bones: name -> (proximal, distal) roles or joints; default ``DEFAULT_BONES``.
        smoothing: applied to the bone angles (3 Hz Butterworth by default).
        hand_window_s: the time over which a hand's speed is measured (s).
        scale_quantile: the quantile of a speed over the take that sets its scale.
        pose_scale_floor_deg_s: the pose-speed scale is never below this (deg/s).
        hand_scale_floor: the hand-speed scale is never below this many body heights per second.
        still: a frame is still below this motion level (a fraction of the scale).
        merge_s: still runs this close (seconds of moving frames between them) are one pause.
        reversal_depth: a turn's motion level lies at least this far below the peaks either
            side of it.
        reversal_ceiling: and at most this high.
        pair_s: pauses lasting at least this long (s) give two static states, their first and
            last frame; None (the default): every pause gives one, its centre.

    Returns:
        ``Keyframes`` with ``method="robust"``. Static scores: the pause's length (s; one
        frame's time for a turn); action scores: the posture's distance from the nearer of
        its movement's static postures (degrees). ``parameters`` holds every argument (the
        smoothing as applied) and the scales they resolved to on this take. A take without
        motion (one frame, or perfectly still) is one pause: one static state at its middle
        and no action state; a take that never slows down has no static state and so no
        action state either. ``notes`` say why a take has no static or no action state, and
        when it is too short to smooth.

    Raises:
        RoleError: a role the bones, the centre vector or the wrists need is missing.
        ValueError: a bone has zero length in some frame.
    """
    rates = pose_rates(motion, bones, smoothing)
    speed = rates.pose_speed_deg_s
    hands = np.maximum(*(chord_speed(motion, side, hand_window_s) for side in ("left", "right")))
    pose_scale = max(take_scale(speed, scale_quantile), pose_scale_floor_deg_s)
    hand_scale = max(take_scale(hands, scale_quantile), hand_scale_floor * motion.height_m)
    level = motion_level(speed, hands, pose_scale, hand_scale)
    stillness = np.clip(1 - level / still, 0, None)
    runs = pauses(stillness > 0, frames_in(merge_s, motion.fps))
    turns = reversals(level, covering(runs, motion.n_frames), reversal_depth, reversal_ceiling)
    runs = np.concatenate((runs, np.column_stack((turns, turns + 1))))
    static = pause_states(runs[np.argsort(runs[:, 0])], stillness, motion.fps, pair_s)
    angles = rates.angles_deg

    def farthest(a: int, b: int) -> np.ndarray:
        inside = angles[a + 1 : b]
        return np.minimum(
            np.linalg.norm(inside - angles[a], axis=1), np.linalg.norm(inside - angles[b], axis=1)
        )

    action = movement_peaks(static, farthest)
    parameters = {
        "bones": bone_parameters(bones),
        "smoothing": smoothing_parameters(rates.smoothing),
        "hand_window_s": hand_window_s,
        "scale_quantile": scale_quantile,
        "pose_scale_floor_deg_s": pose_scale_floor_deg_s,
        "hand_scale_floor": hand_scale_floor,
        "still": still,
        "merge_s": merge_s,
        "reversal_depth": reversal_depth,
        "reversal_ceiling": reversal_ceiling,
        "pair_s": pair_s,
        "pose_scale_deg_s": pose_scale,
        "hand_scale_m_s": hand_scale,
    }
    no_pause = (
        f"the motion level never fell below still = {still} of the take's scale ({pose_scale:.3g} deg/s of "
        f"pose speed, {hand_scale:.3g} m/s of hand speed), nor dipped to a turn"
    )
    found = keyframes("robust", motion, static, action, parameters, no_pause)
    if rates.smoothing.method != smoothing.method:
        unsmoothed = (
            f"the take's {motion.n_frames} frames are too few for the {smoothing.method} filter, so the bone "
            "angles were not smoothed"
        )
        found = dataclasses.replace(found, notes=(unsmoothed, *found.notes))
    return found
