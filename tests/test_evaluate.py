"""How keyframes are judged: event matching, boundary recall, and rebuilding a take from its
keyframes (slerp of the local rotations, lerp of the translations, forward kinematics)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import motionscope
from motionscope.assemble import assemble
from motionscope.demo import routine
from motionscope.demo import skeleton as demo_skeleton
from motionscope.errors import OptionError
from motionscope.raw import RawMotion
from motionscope.keyframes.evaluate import (
    boundary_recall,
    match_events,
    reconstruct,
    reconstruction_error,
    uniform_frames,
)
from motionscope.motion import Decided

REAL_TAKES = (
    "bvh/cmu/01_01.bvh",  # cgspeed BVH, ZXY, a leading T-pose frame
    "asf_amc/cmu/02_01.amc",  # ASF: a constant axis frame per joint
    "bvh/bandai-1/dataset-1_kick_normal_001.bvh",  # position channels on every joint
)


@pytest.fixture(scope="module")
def demo():
    return routine()


def minimum_jerk(t: np.ndarray) -> np.ndarray:
    return t**3 * (10 - 15 * t + 6 * t**2)


def turning_arm(progress: np.ndarray):
    """The demo body with the left arm and forearm each turning about its own fixed oblique
    axis by ``progress`` (0..1 per frame) of 150 and 100 degrees, and the hips travelling
    1 m along a straight line at the same pace."""
    body = demo_skeleton()
    values = np.zeros((len(progress), body.n_channels))
    for joint, axis, degrees in (("LeftArm", (1, 2, 3), 150.0), ("LeftForeArm", (-2, 1, 1), 100.0)):
        axis = np.array(axis) / np.linalg.norm(axis)
        turns = Rotation.from_rotvec(np.radians(degrees) * progress[:, None] * axis)
        columns = [body.channel_column(body.index(joint), f"{c}rotation") for c in "ZXY"]
        values[:, columns] = turns.as_euler("ZXY", degrees=True)
    for axis, (start, end) in zip("XYZ", ((0.0, 60.0), (98.0, 98.0), (0.0, 80.0))):
        values[:, body.channel_column(0, f"{axis}position")] = start + progress * (end - start)
    raw = RawMotion(body, values, Decided(30.0, "given"), path=None, format="demo")
    return assemble(raw)


def test_all_frames_kept_gives_the_take_back(demo, data_dir):
    takes = [demo[0]] + [motionscope.load(data_dir / path) for path in REAL_TAKES]
    for motion in takes:
        rebuilt = reconstruct(motion, np.arange(motion.frames))
        assert rebuilt.shape == motion.positions.shape
        assert np.abs(rebuilt - motion.positions).max() < 1e-9, motion.source.path


def test_slerp_turns_at_constant_speed_about_a_fixed_axis():
    steady = turning_arm(np.linspace(0, 1, 61))
    rebuilt = reconstruct(steady, [0, steady.frames - 1])
    assert np.abs(rebuilt - steady.positions).max() < 1e-9
    # The same turn, speeding up and slowing down: the same path, so only the timing is off.
    smooth = turning_arm(minimum_jerk(np.linspace(0, 1, 61)))
    error = reconstruction_error(smooth, [0, smooth.frames - 1])
    assert error["max_cm"] > 10


def test_demo_keyframes_at_holds_and_peaks(demo):
    """Between a hold and the next the demo turns each joint about a fixed axis with
    minimum-jerk timing ``s(t)``, which slerp replaces by linear time: the arm raised overhead
    (180 degrees, the hand's tip 74 cm from the shoulder joint) is off by at most
    ``2 r sin(180 max|s - t| / 2)``, and everything else by less."""
    motion, truth = demo
    edges = [frame for hold in truth.holds for frame in (hold.start, hold.stop - 1)]
    keys = np.union1d(edges, truth.action_frames)
    error = reconstruction_error(motion, keys)
    t = np.linspace(0, 0.5, 100_001)
    lag = np.abs(minimum_jerk(t) - t).max()  # 0.1467, at t = 0.211
    bound_cm = 2 * 74 * math.sin(math.radians(180 * lag) / 2)
    assert 0.99 * bound_cm < error["max_cm"] <= bound_cm + 1e-6
    assert error["mean_cm"] < 1.8  # measured 1.74
    assert error["keyframes"] == len(keys)
    # Evenly spaced keys do better here: half of these sit at the holds' ends, where nothing
    # moves, and a peak of a symmetric movement adds nothing slerp did not have.
    uniform = reconstruction_error(motion, uniform_frames(motion.frames, len(keys)))
    assert uniform["mean_cm"] < 0.8 * error["mean_cm"]  # measured 1.29 against 1.74


def test_reconstruct_adds_the_first_and_last_frame(demo):
    motion, truth = demo
    inner = [truth.action_frames[0]]
    assert np.array_equal(reconstruct(motion, inner), reconstruct(motion, [0, *inner, motion.frames - 1]))
    assert reconstruction_error(motion, inner)["keyframes"] == 3
    with pytest.raises(OptionError):
        reconstruct(motion, [motion.frames])


def test_uniform_frames():
    frames = uniform_frames(101, 11)
    assert frames.tolist() == list(range(0, 101, 10))
    for n_frames, count in ((100, 7), (50, 50), (1000, 2), (7, 6)):
        frames = uniform_frames(n_frames, count)
        assert len(np.unique(frames)) == count and frames[0] == 0 and frames[-1] == n_frames - 1
        assert np.ptp(np.diff(frames)) <= 1
    assert uniform_frames(1, 1).tolist() == [0]
    for count in (1, 101):
        with pytest.raises(OptionError):
            uniform_frames(100, count)


def test_match_events_counts_one_pair_per_event():
    result = match_events([10, 20, 31, 50], [11, 30, 40], tolerance=2)
    assert result["pairs"] == [(10, 11), (31, 30)]
    assert result["precision"] == 0.5 and result["recall"] == pytest.approx(2 / 3)
    assert result["f1"] == pytest.approx(4 / 7)
    # Two predictions near one event: one matches, the other is a false positive.
    twice = match_events([9, 11], [10], tolerance=1)
    assert len(twice["pairs"]) == 1 and twice["precision"] == 0.5 and twice["recall"] == 1.0
    # The tolerance is inclusive.
    assert match_events([12], [10], tolerance=2)["recall"] == 1.0
    assert match_events([13], [10], tolerance=2)["recall"] == 0.0


def test_match_events_is_optimal_where_greedy_is_not():
    """Greedy by distance pairs (2, 3) first and leaves 0 and 5 apart; both can be matched."""
    result = match_events([2, 5], [0, 3], tolerance=2)
    assert result["pairs"] == [(2, 0), (5, 3)]
    assert result["f1"] == 1.0
    # Among the largest matchings, the least total distance.
    assert match_events([4, 6], [5, 7], tolerance=2)["pairs"] == [(4, 5), (6, 7)]


def test_match_events_empty_sides():
    for predicted, truth in (([], [1, 2]), ([1, 2], []), ([], [])):
        result = match_events(predicted, truth, tolerance=3)
        assert (result["precision"], result["recall"], result["f1"], result["pairs"]) == (0.0, 0.0, 0.0, [])
    with pytest.raises(OptionError):
        match_events([1], [1], tolerance=-1)


def test_boundary_recall():
    assert boundary_recall([10, 50], [12, 30, 49], tolerance=2) == pytest.approx(2 / 3)
    # One static frame may find two boundaries.
    assert boundary_recall([20], [19, 21], tolerance=1) == 1.0
    assert boundary_recall([20], [18], tolerance=1) == 0.0
    assert boundary_recall([], [5], tolerance=3) == 0.0
    assert math.isnan(boundary_recall([5], [], tolerance=3))
