"""The movement of the body-frame features: their velocities, free of frame rate and tempo.

A pose alone does not tell a wave from a raise of the same hand: both hold the arm up for most
of the take. Their movement does: the wave keeps the hand going, the raise holds it still. So
``distance`` compares, beside each feature vector (a part's direction, a reach), its time
derivative, and the alignment too, weighted less (a part held wrong has a velocity where it
turns away and back, and at full weight in the path that pulled the match of its neighbours: a
timing difference that is not there). Taken per second it would make a learner who moves 1.25x slower differ by
20 % of every speed, and tempo is what the alignment is there to absorb; so each take's velocities are
divided by the take's own RMS speed: a take played 1.25x slower (or at another frame rate) has
the same velocities, and a still phase has none.

The facing normalization removes the heading frame by frame and the centring the place, so a
turn to the left and one to the right, and a walk forward and one diagonally to the left, have
the same body-frame poses. Two more velocities say them apart, divided by the same speed: the
body front's own, seen in the body frame, ``(0, heading rate, 0)`` (it swings to the left in a
left turn), and the waist's travel in the body frame (in arm lengths).
"""

from __future__ import annotations

import numpy as np

MIN_SPEED = 0.05
"""Floor of the RMS speed the velocities are divided by, in feature units (a unit direction's
chord, an arm length) per second, about 3 deg/s: a take that barely moves is not blown up."""


def front_velocity(heading: np.ndarray, fps: float) -> np.ndarray:
    """``(F, 3)`` the body front's velocity in the body frame, per second: ``(0, heading rate,
    0)`` for ``heading`` ``(F,)`` radians at ``fps``."""
    turning = np.zeros((len(heading), 3))
    if len(heading) > 1:
        turning[:, 1] = np.gradient(heading) * fps
    return turning


def tempo_free_velocities(stacked: np.ndarray, fps: float, *rates: np.ndarray) -> np.ndarray:
    """``(F, D + 3 * len(rates))``: the time derivative of ``stacked`` ``(F, D)`` (3-vectors side
    by side, at ``fps``; central differences), then each of ``rates`` (``(F, 3)`` velocities
    per second), all divided by ``stacked``'s RMS speed over frames and vectors (at least
    ``MIN_SPEED``): 1 is the take's typical speed, whatever its tempo and frame rate."""
    per_second = np.gradient(stacked, axis=0) * fps if len(stacked) > 1 else np.zeros_like(stacked)
    vectors = stacked.shape[1] // 3
    speed = float(np.sqrt(np.sum(per_second**2) / (len(stacked) * vectors)))
    return np.hstack([per_second, *rates]) / max(speed, MIN_SPEED)
