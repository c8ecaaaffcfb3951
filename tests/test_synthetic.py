"""The synthetic takes are what they claim: their truth checked on the motion itself."""

from __future__ import annotations

import numpy as np
import pytest

from motionscope.features.angles import bone_angles
from motionscope.features.speed import hand_speed
from motionscope.synthetic import CONE_DEG, cone_take, constant_speed_take


@pytest.mark.parametrize("fps", [30, 120])
def test_holds_are_still_and_moves_peak_in_their_middle(fps):
    take = cone_take(fps, "right")
    speed = hand_speed(take.motion, "right")
    for kind, start, stop in take.spans:
        inner = speed[start + 2 : stop - 1]  # one frame in: speeds are differences
        if kind == "hold":
            assert inner.max() < 1e-6
        elif kind == "move":
            assert abs(start + 2 + int(inner.argmax()) - (start + stop) // 2) <= 1
    assert hand_speed(take.motion, "left").max() < 1e-6  # the other arm hangs still


def test_the_cone_keeps_the_upper_arm_at_its_angle_while_the_hand_moves():
    take = cone_take(120, "right")
    start, stop = take.circling
    names, angles = bone_angles(take.motion)
    upper_arm = angles[start:stop, list(names).index("right_upper_arm")]
    assert np.ptp(upper_arm) < 1e-6
    assert hand_speed(take.motion, "right")[start + 1 : stop].min() > 0.5  # m/s, all the way round
    assert abs(upper_arm.mean() - CONE_DEG) < 1.0  # from the trunk axis, 0 when hanging


def test_constant_speed_means_constant_angular_speed():
    take = constant_speed_take(30)
    (_, start, stop), = [span for span in take.spans if span[0] == "move"]
    names, angles = bone_angles(take.motion)
    rate = np.diff(angles[start:stop, list(names).index("left_upper_arm")])
    assert np.ptp(rate) < 1e-6 and abs(rate.mean() * 30 * 2.0 - 85.0) < 0.5
