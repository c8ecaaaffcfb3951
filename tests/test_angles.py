"""Bone angles (Hirao & Saitoh, sec. 3, eq. 1), their rates, and hand speed, against known geometry."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import motionscope
from motionscope.demo import routine
from motionscope.errors import OptionError
from motionscope.features.angles import DEFAULT_BONES, Smoothing, bone_angle_rates, bone_angles
from motionscope.features.speed import hand_speed
from motionscope.transform import move_rigidly

ARMS = ("left_upper_arm", "left_forearm", "right_upper_arm", "right_forearm")
LEGS = ("left_thigh", "left_shank", "right_thigh", "right_shank")
JITTER_M = 0.002


@pytest.fixture(scope="module")
def demo():
    return routine()


@pytest.fixture(scope="module")
def demo_120():
    return routine(fps=120)


def jittered(motion, seed: int = 0):
    """The motion with seeded Gaussian noise of ``JITTER_M`` (s.d.) on every coordinate."""
    noise = np.random.default_rng(seed).normal(0.0, JITTER_M, motion.positions.shape)
    return dataclasses.replace(motion, positions=motion.positions + noise)


def first_frames(motion, frames: int):
    return dataclasses.replace(
        motion, positions=motion.positions[:frames], channel_values=motion.channel_values[:frames]
    )


def columns(names, wanted) -> list[int]:
    return [names.index(name) for name in wanted]


def in_holds(truth, frames: int) -> np.ndarray:
    """``(F,)`` True on the frames of a hold."""
    inside = np.zeros(frames, dtype=bool)
    for hold in truth.holds:
        inside[hold.start : hold.stop] = True
    return inside


def sign_changes_per_second(velocity: np.ndarray, where: np.ndarray, fps: float) -> float:
    """Sign changes of ``(F, K)`` velocities between two frames both in ``where``, per second
    and per bone."""
    signs = np.sign(velocity)
    changes = (signs[1:] != signs[:-1]) & (where[1:] & where[:-1])[:, None]
    return changes.sum() / (where.sum() / fps) / velocity.shape[1]


def swing_velocity(motion, truth) -> tuple[np.ndarray, np.ndarray]:
    """Frames of the side swings and the arms' analytic angle velocity there (deg/s).

    A swing turns each arm in the frontal plane, straight, between 5 degrees from the trunk
    (rest) and 90 (the T), by minimum jerk s(t): angle = 5 + 85 s, so its rate is
    ``+-85 * 30 t^2 (1 - t)^2 / T``, with t from 0 on the last frame of one hold to 1 on the
    first frame of the next.
    """
    frames, rates = [], []
    for movement in truth.movements:
        if movement.exercise != "side_swing":
            continue
        steps = movement.stop - movement.start + 1
        frame = np.arange(movement.start, movement.stop)
        t = (frame - movement.start + 1) / steps
        sign = 1.0 if movement.name == "swing_out" else -1.0
        frames.append(frame)
        rates.append(sign * 85 * 30 * t**2 * (1 - t) ** 2 / (steps / motion.fps))
    return np.concatenate(frames), np.concatenate(rates)


# A hand-built body in BVH's conventions (Y up, cm, facing +Z, its left toward +X), every joint
# "Zrotation Xrotation Yrotation". Its centre vector (Chest to Hips) points down the trunk.
BODY = """\
HIERARCHY
ROOT Hips
{
OFFSET 0 0 0
CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
JOINT LeftUpLeg
{
OFFSET 10 -5 0
CHANNELS 3 Zrotation Xrotation Yrotation
JOINT LeftLeg
{
OFFSET 0 -45 0
CHANNELS 3 Zrotation Xrotation Yrotation
JOINT LeftFoot
{
OFFSET 0 -45 0
CHANNELS 3 Zrotation Xrotation Yrotation
End Site
{
OFFSET 0 -5 12
}
}
}
}
JOINT RightUpLeg
{
OFFSET -10 -5 0
CHANNELS 3 Zrotation Xrotation Yrotation
JOINT RightLeg
{
OFFSET 0 -45 0
CHANNELS 3 Zrotation Xrotation Yrotation
JOINT RightFoot
{
OFFSET 0 -45 0
CHANNELS 3 Zrotation Xrotation Yrotation
End Site
{
OFFSET 0 -5 12
}
}
}
}
JOINT Chest
{
OFFSET 0 50 0
CHANNELS 3 Zrotation Xrotation Yrotation
JOINT Neck
{
OFFSET 0 15 0
CHANNELS 3 Zrotation Xrotation Yrotation
JOINT Head
{
OFFSET 0 10 0
CHANNELS 3 Zrotation Xrotation Yrotation
End Site
{
OFFSET 0 15 0
}
}
}
JOINT LeftArm
{
OFFSET 20 10 0
CHANNELS 3 Zrotation Xrotation Yrotation
JOINT LeftForeArm
{
OFFSET 30 0 0
CHANNELS 3 Zrotation Xrotation Yrotation
JOINT LeftHand
{
OFFSET 25 0 0
CHANNELS 3 Zrotation Xrotation Yrotation
End Site
{
OFFSET 15 0 0
}
}
}
}
JOINT RightArm
{
OFFSET -20 10 0
CHANNELS 3 Zrotation Xrotation Yrotation
JOINT RightForeArm
{
OFFSET -30 0 0
CHANNELS 3 Zrotation Xrotation Yrotation
JOINT RightHand
{
OFFSET -25 0 0
CHANNELS 3 Zrotation Xrotation Yrotation
End Site
{
OFFSET -15 0 0
}
}
}
}
}
}
"""
BODY_JOINTS = (
    "Hips LeftUpLeg LeftLeg LeftFoot RightUpLeg RightLeg RightFoot Chest Neck Head "
    "LeftArm LeftForeArm LeftHand RightArm RightForeArm RightHand"
).split()
ARM_RATE = 60.0  # deg/s


def body_bvh(path, fps: float = 30.0, seconds: float = 2.0):
    """Write the body moving for ``seconds`` and load it (cm, Y up). Its bone angles:

    * the root walks, turns (yaw 40 deg/s) and tips (pitch and roll), which no angle sees;
    * the left upper arm rises in the frontal plane from 10 degrees at ``ARM_RATE``
      (``LeftArm`` Zrotation -80 + 60 t) and its forearm, bent 20 more, goes from 30;
    * the right upper arm is lowered to 30 degrees, its forearm points forward: 90;
    * the left thigh is raised forward 25 degrees, its shank bent back 60 from the thigh: 35;
    * the right leg stands straight: 0 and 0.
    """
    t = np.arange(round(seconds * fps) + 1) / fps
    rows = np.zeros((len(t), 6 + 3 * (len(BODY_JOINTS) - 1)))

    def put(joint: str, channel: str, values) -> None:
        rows[:, 6 + 3 * (BODY_JOINTS.index(joint) - 1) + "ZXY".index(channel)] = values

    rows[:, :3] = np.column_stack([50 + 30 * t, 95 + 0 * t, -20 + 10 * t])
    rows[:, 3:6] = np.column_stack([10 * np.sin(t), 15 * t, 40 * t])
    put("LeftArm", "Z", -80 + ARM_RATE * t)
    put("LeftForeArm", "Z", 20)
    put("RightArm", "Z", 60)
    put("RightForeArm", "Y", 90)
    put("LeftUpLeg", "X", -25)
    put("LeftLeg", "X", 60)
    text = BODY + f"MOTION\nFrames: {len(t)}\nFrame Time: {1 / fps!r}\n"
    text += "".join(" ".join(map(repr, row.tolist())) + "\n" for row in rows)
    path.write_text(text)
    return motionscope.load(path, up="+Y", units="cm"), t


def body_truth(t: np.ndarray) -> dict[str, np.ndarray]:
    """The body's bone angles (degrees) at times ``t``, as ``body_bvh`` sets them."""
    constant = np.ones_like(t)
    return {
        "left_upper_arm": 10 + ARM_RATE * t,
        "left_forearm": 30 + ARM_RATE * t,
        "right_upper_arm": 30 * constant,
        "right_forearm": 90 * constant,
        "left_thigh": 25 * constant,
        "left_shank": 35 * constant,
        "right_thigh": 0 * constant,
        "right_shank": 0 * constant,
    }


# --- known geometry ---------------------------------------------------------------------


def test_hand_built_body_has_the_angles_it_was_posed_with(tmp_path):
    motion, t = body_bvh(tmp_path / "body.bvh")
    names, angles = bone_angles(motion)
    assert names == tuple(DEFAULT_BONES) and angles.shape == (len(t), 8)
    for name, expected in body_truth(t).items():
        np.testing.assert_allclose(angles[:, names.index(name)], expected, atol=1e-9, err_msg=name)


@pytest.mark.parametrize("smoothing", [Smoothing(), Smoothing("savgol"), Smoothing("none")], ids=lambda s: s.method)
def test_a_bone_turning_at_constant_rate_has_that_velocity_and_no_acceleration(tmp_path, smoothing):
    motion, t = body_bvh(tmp_path / "body.bvh")
    rates = bone_angle_rates(motion, smoothing=smoothing)
    assert rates.smoothing.method == smoothing.method
    arm = columns(rates.names, ["left_upper_arm", "left_forearm"])
    still = columns(rates.names, ["right_upper_arm", "right_forearm", "left_thigh", "left_shank"])
    # Butterworth's padding leaves a transient of ~1e-6 of the rate; 5 frames from the ends
    # the other filters are exact on a ramp.
    inner = slice(5, -5)
    np.testing.assert_allclose(rates.velocity_deg_s[inner, arm], ARM_RATE, atol=1e-3)
    np.testing.assert_allclose(rates.acceleration_deg_s2[inner, arm], 0.0, atol=0.05)
    np.testing.assert_allclose(rates.velocity_deg_s[:, still], 0.0, atol=1e-6)
    np.testing.assert_allclose(rates.angles_deg[inner, arm[0]], 10 + ARM_RATE * t[inner], atol=1e-4)
    # Up to the edges the velocity stays within 1 deg/s of the truth for every filter.
    np.testing.assert_allclose(rates.velocity_deg_s[:, arm], ARM_RATE, atol=1.0)


def test_demo_holds_have_the_angles_of_their_poses(demo):
    """Rest: arms hang 5 degrees out from the trunk; T: 90; overhead: 180 minus those 5."""
    motion, truth = demo
    names, angles = bone_angles(motion)
    arms, legs = columns(names, ARMS), columns(names, LEGS)
    expected = {"rest": 5.0, "arms_sideways": 90.0, "overhead": 175.0}
    seen = set()
    for hold in truth.holds:
        if hold.pose in expected:
            frames = slice(hold.start, hold.stop)
            np.testing.assert_allclose(angles[frames][:, arms], expected[hold.pose], atol=1e-9)
            np.testing.assert_allclose(angles[frames][:, legs], 0.0, atol=1e-9)
            seen.add(hold.pose)
    assert seen == set(expected)


def test_demo_side_swing_velocity_matches_the_analytic_rate(demo):
    motion, truth = demo
    frames, expected = swing_velocity(motion, truth)
    raw = bone_angle_rates(motion, smoothing=Smoothing("none"))
    assert np.abs(expected).max() == pytest.approx(85 * 1.875, rel=1e-3)  # peak of min jerk
    for smoothing, atol in ((Smoothing("none"), 1.0), (Smoothing(), 1.5), (Smoothing("savgol"), 1.0)):
        rates = bone_angle_rates(motion, smoothing=smoothing)
        for arm in columns(rates.names, ARMS):
            np.testing.assert_allclose(rates.velocity_deg_s[frames, arm], expected, atol=atol)
            # and the angle itself is hardly moved by the smoothing
            np.testing.assert_allclose(rates.angles_deg[frames, arm], raw.raw_deg[frames, arm], atol=0.5)


# --- invariance and symmetry ------------------------------------------------------------


@pytest.mark.parametrize("name", ["cmu/01_01.bvh", "bandai-1/dataset-1_punch_normal_001.bvh"])
def test_turning_and_moving_a_recording_leaves_its_angles_unchanged(data_dir, name):
    motion = motionscope.load(data_dir / "bvh" / name)
    frames = motion.frames
    yaw = np.linspace(0.0, 3 * np.pi, frames) + 0.7
    shift = np.column_stack([np.linspace(-3.0, 5.0, frames), np.full(frames, 2.5), np.full(frames, 0.3)])
    moved = move_rigidly(motion, yaw, shift)
    assert not np.allclose(moved.positions, motion.positions, atol=0.1)
    names, before = bone_angles(motion)
    _, after = bone_angles(moved)
    assert np.ptp(before, axis=0).min() > 5.0  # every bone really moves
    np.testing.assert_allclose(after, before, atol=1e-6)


def test_left_and_right_agree_in_the_demo_symmetric_movements(demo):
    motion, truth = demo
    rates = bone_angle_rates(motion)
    lefts = [i for i, n in enumerate(rates.names) if n.startswith("left_")]
    rights = [rates.names.index(rates.names[i].replace("left_", "right_")) for i in lefts]
    lopsided = [m for m in truth.movements if m.asymmetric or m.side is not None]
    margin = round(1.0 * motion.fps)  # the zero-phase filter reaches ~1 s from a lopsided movement
    checked = 0
    for movement in truth.movements:
        if movement in lopsided:
            continue
        if any(other.start - margin < movement.stop and movement.start < other.stop + margin for other in lopsided):
            continue
        frames = slice(movement.start, movement.stop)
        np.testing.assert_allclose(rates.raw_deg[frames, lefts], rates.raw_deg[frames, rights], atol=1e-9)
        np.testing.assert_allclose(rates.velocity_deg_s[frames, lefts], rates.velocity_deg_s[frames, rights], atol=1e-6)
        checked += 1
    assert checked >= 4
    # ... and the lopsided raise is told apart: the left arm stops 40 degrees lower.
    hold = next(h for h in truth.holds if h.pose == "overhead_left_short")
    left_arm, right_arm = columns(rates.names, ["left_upper_arm", "right_upper_arm"])
    assert rates.raw_deg[hold.frame, right_arm] - rates.raw_deg[hold.frame, left_arm] > 35


# --- smoothing --------------------------------------------------------------------------


@pytest.mark.parametrize("fixture, raw_at_least, smoothed_at_most", [("demo", 12.0, 9.0), ("demo_120", 50.0, 10.0)])
def test_smoothing_suppresses_jitter_sign_changes_inside_holds(request, fixture, raw_at_least, smoothed_at_most):
    """2 mm of jitter: raw differences flip sign ~14 (30 fps) / ~60 (120 fps) times a second in
    a hold; the default filter brings that to ~8-9 at either rate (a 6 Hz band's noise
    crosses zero about 1.5 x 6 times a second, whatever the frame rate)."""
    motion, truth = request.getfixturevalue(fixture)
    noisy = jittered(motion)
    holds = in_holds(truth, motion.frames)
    raw = bone_angle_rates(noisy, smoothing=Smoothing("none"))
    default = bone_angle_rates(noisy)
    arms = columns(raw.names, ARMS)
    raw_changes = sign_changes_per_second(raw.velocity_deg_s[:, arms], holds, motion.fps)
    smoothed_changes = sign_changes_per_second(default.velocity_deg_s[:, arms], holds, motion.fps)
    assert raw_changes > raw_at_least
    assert smoothed_changes < smoothed_at_most
    # and the velocity noise left in a hold is a fraction of the raw one
    rms = lambda v: np.sqrt(np.mean(v[holds][:, arms] ** 2))  # noqa: E731
    assert rms(default.velocity_deg_s) < 0.55 * rms(raw.velocity_deg_s)


@pytest.mark.parametrize(
    "fixture, smoothing, rms_tol, max_tol",
    [
        ("demo", Smoothing(), 12.0, 40.0),
        ("demo", Smoothing("savgol"), 16.0, 55.0),
        ("demo_120", Smoothing(), 7.0, 25.0),
        ("demo_120", Smoothing("savgol"), 7.0, 25.0),
    ],
    ids=["butterworth-30", "savgol-30", "butterworth-120", "savgol-120"],
)
def test_smoothed_velocity_of_a_jittered_take_is_near_the_analytic_one(request, fixture, smoothing, rms_tol, max_tol):
    """Side swings (peak 159 deg/s) with 2 mm jitter. Measured rms error (3 seeds), deg/s:
    Butterworth 9.5-9.8, Savitzky-Golay 13.4-13.6, raw differences 18 at 30 fps; 4.7-5.4,
    4.8-5.3 and 73 at 120 fps."""
    motion, truth = request.getfixturevalue(fixture)
    frames, expected = swing_velocity(motion, truth)
    noisy = jittered(motion, seed=1)
    arms = columns(tuple(DEFAULT_BONES), ARMS)

    def error(smoothing: Smoothing) -> np.ndarray:
        return bone_angle_rates(noisy, smoothing=smoothing).velocity_deg_s[frames][:, arms] - expected[:, None]

    rms = lambda e: np.sqrt(np.mean(e**2))  # noqa: E731
    smoothed = error(smoothing)
    assert rms(smoothed) < rms_tol and np.abs(smoothed).max() < max_tol
    assert rms(smoothed) < 0.75 * rms(error(Smoothing("none")))


def test_a_cutoff_above_nyquist_is_not_applied(demo):
    motion, _ = demo
    rates = bone_angle_rates(motion, smoothing=Smoothing("butterworth", cutoff_hz=20.0))
    assert rates.smoothing.method == "none"
    np.testing.assert_array_equal(rates.velocity_deg_s, np.gradient(rates.raw_deg, 1 / motion.fps, axis=0))


@pytest.mark.parametrize(
    "options",
    [{"method": "kalman"}, {"window_s": 0.0}, {"cutoff_hz": -1.0}, {"polyorder": 1}, {"order": 0}],
)
def test_unusable_smoothing_options_are_refused(options):
    with pytest.raises(OptionError):
        Smoothing(**options)


# --- bones by name, and errors ----------------------------------------------------------


def test_bones_may_be_named_by_joint_or_role(demo):
    motion, _ = demo
    by_role = bone_angles(motion, {"arm": ("left_shoulder", "left_elbow")})[1]
    by_joint = bone_angles(motion, {"arm": ("LeftArm", "LeftForeArm")})[1]
    mixed = bone_angles(motion, {"arm": ("LeftArm", "left_elbow"), "hand": ("left_wrist", "LeftHand_end")})
    np.testing.assert_array_equal(by_role, by_joint)
    np.testing.assert_array_equal(mixed[1][:, :1], by_role)
    assert mixed[0] == ("arm", "hand")


def test_a_missing_role_or_joint_is_named(tmp_path):
    motion, _ = body_bvh(tmp_path / "body.bvh", seconds=0.1)
    with pytest.raises(motionscope.RoleError, match="left_toe") as missing:
        bone_angles(motion, {"foot": ("left_ankle", "left_toe")})
    assert missing.value.role == "left_toe"
    with pytest.raises(motionscope.RoleError, match="LeftHnd.*did you mean LeftHand"):
        bone_angles(motion, {"hand": ("left_wrist", "LeftHnd")})


def test_a_zero_length_bone_and_no_bones_are_refused(demo):
    motion, _ = demo
    with pytest.raises(OptionError, match="nothing has zero length in every frame"):
        bone_angles(motion, {"nothing": ("left_wrist", "LeftHand")})
    with pytest.raises(OptionError, match="no bones"):
        bone_angles(motion, {})


# --- short and still takes --------------------------------------------------------------


@pytest.mark.parametrize("smoothing", [Smoothing(), Smoothing("savgol"), Smoothing("none")], ids=lambda s: s.method)
def test_a_single_frame_has_its_angles_and_zero_rates(demo, smoothing):
    motion, _ = demo
    rates = bone_angle_rates(first_frames(motion, 1), smoothing=smoothing)
    assert rates.angles_deg.shape == rates.velocity_deg_s.shape == (1, 8)
    np.testing.assert_allclose(rates.raw_deg[0, columns(rates.names, ARMS)], 5.0, atol=1e-9)
    assert not rates.velocity_deg_s.any() and not rates.acceleration_deg_s2.any()
    assert rates.smoothing.method == "none"


@pytest.mark.parametrize(
    "frames, smoothing, applied",
    [
        (3, Smoothing("savgol"), Smoothing("none")),  # 3 frames cannot hold a cubic fit
        (5, Smoothing("savgol"), Smoothing("savgol", window_s=5 / 30)),  # window shrunk to the take
        (15, Smoothing(), Smoothing("none")),  # too short to pad the Butterworth filter
        (16, Smoothing(), Smoothing()),
    ],
)
def test_short_takes_record_the_smoothing_they_allow(tmp_path, frames, smoothing, applied):
    motion, t = body_bvh(tmp_path / "body.bvh", seconds=(frames - 1) / 30)
    rates = bone_angle_rates(motion, smoothing=smoothing)
    assert rates.smoothing == applied and rates.velocity_deg_s.shape == (frames, 8)
    arm = rates.names.index("left_upper_arm")
    np.testing.assert_allclose(rates.velocity_deg_s[:, arm], ARM_RATE, atol=0.2)


@pytest.mark.parametrize("smoothing", [Smoothing(), Smoothing("savgol"), Smoothing("none")], ids=lambda s: s.method)
def test_a_still_take_has_zero_rates(demo, smoothing):
    motion, truth = demo
    hold = truth.holds[0]
    still = first_frames(motion, hold.stop)
    rates = bone_angle_rates(still, smoothing=smoothing)
    np.testing.assert_allclose(rates.velocity_deg_s, 0.0, atol=1e-9)
    np.testing.assert_allclose(rates.acceleration_deg_s2, 0.0, atol=1e-9)
    np.testing.assert_allclose(hand_speed(still, "right"), 0.0, atol=1e-12)


def test_a_real_two_frame_file_gives_clear_results(data_dir):
    motion = motionscope.load(data_dir / "bvh" / "misc" / "example.bvh")
    assert motion.frames == 2
    rates = bone_angle_rates(motion)
    assert rates.smoothing.method == "none" and np.isfinite(rates.velocity_deg_s).all()
    np.testing.assert_allclose(rates.velocity_deg_s[0], (rates.raw_deg[1] - rates.raw_deg[0]) * motion.fps)
    assert hand_speed(motion, "left").shape == (2,)


# --- hand speed -------------------------------------------------------------------------


def test_hand_speed_is_the_wrist_distance_per_frame_time(data_dir):
    motion = motionscope.load(data_dir / "bvh" / "cmu" / "01_01.bvh")
    wrist = motion.joint_names.index("RightHand")
    p = motion.positions[:, wrist].tolist()
    expected = [math.dist(p[i], p[i - 1]) / (motion.times[i] - motion.times[i - 1]) for i in range(1, len(p))]
    speed = hand_speed(motion, "right")
    assert speed.shape == (motion.frames,)
    np.testing.assert_allclose(speed[1:], expected, rtol=1e-9)
    assert speed[0] == speed[1]


def test_hand_speed_is_zero_in_demo_holds_and_plausible_when_moving(demo):
    motion, truth = demo
    for side in ("left", "right"):
        speed = hand_speed(motion, side)
        for hold in truth.holds:
            # the hold's first frame still carries the step from the movement's last frame
            np.testing.assert_allclose(speed[hold.start + 1 : hold.stop], 0.0, atol=1e-12)
        for movement in truth.movements:
            assert 0.5 < speed[movement.start : movement.stop].max() < 5.0, movement
    # A side swing turns the straight arm about the shoulder: the wrist, 56 cm out, moves at
    # 0.56 m times the arm's peak angular speed (85 degrees in 1 s by minimum jerk).
    swing = next(m for m in truth.movements if m.name == "swing_out")
    peak = 0.56 * np.radians(85 * 1.875)
    assert hand_speed(motion, "right")[swing.start : swing.stop].max() == pytest.approx(peak, rel=0.01)


def test_hand_speed_refuses_an_unknown_side(demo):
    with pytest.raises(OptionError, match="side"):
        hand_speed(demo[0], "middle")
