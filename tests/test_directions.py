"""Hand directions, body front, angular speed and facing normalization."""

from __future__ import annotations

import numpy as np
import pytest

import motionscope
from motionscope.demo import routine
from motionscope.errors import MotionFormatError
from motionscope.features.directions import angular_speed, body_front, hand_direction, sphere_trace
from motionscope.features.facing import face_front, facing_yaw
from motionscope.transform import about_vertical, move_rigidly


def swinging_arm(tmp_path, degrees_per_s: float, frames: int = 61, fps: float = 30.0):
    """A right arm along -X swung about the source Z axis at a constant rate (source Y up)."""
    angles = degrees_per_s * np.arange(frames) / fps
    rows = "\n".join(f"0 100 0 0 0 0 {a!r} 0 0 0 0 0 0 0 0" for a in angles.tolist())
    text = f"""HIERARCHY
ROOT Hips
{{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT RightArm
  {{
    OFFSET -10 40 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT RightForeArm
    {{
      OFFSET -25 0 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT RightHand
      {{
        OFFSET -25 0 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {{
          OFFSET -10 0 0
        }}
      }}
    }}
  }}
}}
MOTION
Frames: {frames}
Frame Time: {1 / fps!r}
{rows}
"""
    path = tmp_path / "arm.bvh"
    path.write_text(text)
    with pytest.warns(motionscope.UnitsWarning):  # an arm alone is no plausible body, and is told so
        motion = motionscope.load(path, up="+Y", units="cm")
    return motion, np.radians(angles)


def test_hand_direction_of_a_known_rotation(tmp_path):
    motion, theta = swinging_arm(tmp_path, degrees_per_s=90.0)
    # source direction Rz(theta) @ (-1, 0, 0) = (-cos, -sin, 0); Y up -> Z up: (x, y, z) -> (x, -z, y)
    expected = np.column_stack([-np.cos(theta), np.zeros_like(theta), -np.sin(theta)])
    np.testing.assert_allclose(hand_direction(motion, "right"), expected, atol=1e-12)
    np.testing.assert_allclose(angular_speed(hand_direction(motion, "right"), motion.fps), 90.0, rtol=1e-9)


def test_directions_on_the_demo_holds():
    motion, truth = routine()
    front = body_front(motion)
    right_side = np.cross(front, [0.0, 0.0, 1.0])
    for hold in truth.holds:
        frame = hold.frame
        for side, outward in (("right", right_side[frame]), ("left", -right_side[frame])):
            d = hand_direction(motion, side)[frame]
            assert np.linalg.norm(d) == pytest.approx(1.0)
            if hold.pose == "rest":
                assert d[2] < -0.95, (hold, side)  # arms hang: hands point down
            elif hold.pose == "overhead":
                assert d[2] > 0.95, (hold, side)
            elif hold.pose == "arms_sideways":
                assert d @ outward > 0.95, (hold, side)
    assert np.all(angular_speed(hand_direction(motion, "right"), motion.fps)[truth.holds[0].start : truth.holds[0].stop] < 1e-6)


def test_body_front_turns_with_the_body(data_dir):
    motion = motionscope.load(data_dir / "bvh/cmu/01_01.bvh")
    yaw = np.linspace(0, 3 * np.pi, motion.frames)
    turned = move_rigidly(motion, yaw, np.zeros(3))
    expected = np.einsum("fab,fb->fa", about_vertical(yaw), body_front(motion))
    np.testing.assert_allclose(body_front(turned), expected, atol=1e-9)
    np.testing.assert_allclose(facing_yaw(turned) - facing_yaw(motion), yaw, atol=1e-9)
    assert np.allclose(body_front(motion)[:, 2], 0) and np.allclose(np.linalg.norm(body_front(motion), axis=1), 1)


def test_waist_and_hip_fronts_agree(data_dir):
    demo, _ = routine()
    np.testing.assert_allclose(body_front(demo, "waist"), body_front(demo, "hips"), atol=1e-9)
    for relative in ("bvh/cmu/01_01.bvh", "bvh/bandai-2/dataset-2_walk_normal_001.bvh"):
        motion = motionscope.load(data_dir / relative)
        cosine = np.einsum("fa,fa->f", body_front(motion, "waist"), body_front(motion, "hips"))
        assert np.degrees(np.arccos(np.clip(np.median(cosine), -1, 1))) < 15, relative


@pytest.mark.parametrize("relative", ["bvh/cmu/01_01.bvh", "bvh/bandai-1/dataset-1_dance-short_normal_001.bvh", "asf_amc/cmu/02_05.amc"])
def test_facing_normalization_is_invariant_to_heading_and_place(data_dir, relative):
    motion = motionscope.load(data_dir / relative)
    rng = np.random.default_rng(7)
    yaw = np.cumsum(rng.normal(0, 0.05, motion.frames))
    shift = np.array([3.0, -2.0, 0.0]) + np.cumsum(rng.normal(0, 0.01, (motion.frames, 3)), axis=0) * [1, 1, 0]
    moved = move_rigidly(motion, yaw, shift)
    assert np.abs(moved.positions - motion.positions).max() > 0.5
    np.testing.assert_allclose(face_front(moved).positions, face_front(motion).positions, atol=1e-6)
    faced = face_front(motion)
    np.testing.assert_allclose(body_front(faced), np.tile([1.0, 0, 0], (motion.frames, 1)), atol=1e-9)
    np.testing.assert_allclose(faced.position("waist")[:, :2], 0, atol=1e-9)
    np.testing.assert_allclose(faced.position("waist")[:, 2], motion.position("waist")[:, 2], atol=1e-9)


def test_global_facing_keeps_the_turns(data_dir):
    motion = motionscope.load(data_dir / "bvh/bandai-2/dataset-2_walk-turn-left_normal_001.bvh")
    faced = face_front(motion, mode="global")
    turn = np.ptp(facing_yaw(motion))
    np.testing.assert_allclose(np.ptp(facing_yaw(faced)), turn, atol=1e-9)
    mean_front = body_front(faced).mean(axis=0)
    assert mean_front[0] > 0 and abs(np.arctan2(mean_front[1], mean_front[0])) < 1e-6


def test_facing_needs_a_free_root(tmp_path):
    motion, _ = swinging_arm(tmp_path, 10.0)
    skeleton = motion.skeleton
    import dataclasses

    fixed_root = dataclasses.replace(skeleton, channels=(("Zrotation",),) + skeleton.channels[1:])
    with pytest.raises(MotionFormatError, match="root 'Hips' has Zrotation"):
        move_rigidly(dataclasses.replace(motion, skeleton=fixed_root), 0.1, np.zeros(3))


def test_sphere_trace_lies_on_the_sphere():
    motion, _ = routine()
    centre = motion.position("back")
    points = sphere_trace(hand_direction(motion, "left"), centre, 0.5)
    np.testing.assert_allclose(np.linalg.norm(points - centre, axis=1), 0.5)


@pytest.mark.parametrize("mode", ["per_frame", "global"])
def test_frontal_plane_equals_the_facing_normalized_motion(data_dir, mode):
    from motionscope.features.symmetry import frontal_plane

    motion = motionscope.load(data_dir / "bvh/bandai-2/dataset-2_walk-turn-right_normal_001.bvh")
    faced = face_front(motion, mode)
    plane = frontal_plane(motion, mode)
    np.testing.assert_allclose(plane.right, faced.position("right_wrist") - faced.position("back"), atol=1e-9)
    np.testing.assert_allclose(plane.left, faced.position("left_wrist") - faced.position("back"), atol=1e-9)


def test_moved_positions_equal_forward_kinematics_of_the_new_channels(data_dir):
    from motionscope.channels import global_poses

    motion = motionscope.load(data_dir / "asf_amc/cmu/02_01.amc")
    moved = move_rigidly(motion, np.linspace(0, 2, motion.frames), np.array([0.5, 1.0, 0.0]))
    positions, _ = global_poses(
        moved.skeleton, moved.channel_values, root_rotation=moved.to_canonical, scale=moved.source.metres_per_unit
    )
    np.testing.assert_allclose(moved.positions, positions, atol=1e-9)
