"""The kernels that work in blocks of frames (issue 14: bounded memory, linear time) give, to the
last bit, what the straightforward whole-take computation gives, on real takes: the bone angles
and their rates, the stick figure's bones, a joint's vectors (hand direction, body front), the
missing frames and the feature table. Blocks are made small here (97 frames, so a take
is many blocks and its last one partial), and the real default too on the longest take."""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest

import motionscope
from motionscope import channels, stick
from motionscope.errors import MotionscopeWarning
from motionscope.features import angles, symmetry
from motionscope.features.angles import (
    CENTRE,
    DEFAULT_BONES,
    POSE_SMOOTHING,
    ZERO_LENGTH_M,
    Smoothing,
    bone_angle_rates,
    bone_angles,
    fill_gaps,
)
from motionscope.features.directions import angular_speed, body_front, hand_bone, hand_direction, rest_positions
from motionscope.features.facing import facing_heading, facing_yaw
from motionscope.features.speed import hand_speed
from motionscope.features.symmetry import frontal_plane
from motionscope.features.table import feature_table
from motionscope.filters import butterworth_lowpass, zero_phase
from motionscope.io.jsontext import json_text
from motionscope.keyframes import paper
from motionscope.keyframes.candidates import take_scale
from motionscope.stick import MIN_BONE_M, body_bones
from motionscope.transform import turned_about_vertical

TAKES = [
    "bvh/cmu/01_01.bvh",
    "bvh/bandai-2/dataset-2_raise-up-left-hand_normal_002.bvh",  # 53 frames: less than one block
    "bvh/misc/AV_8Walk_Meredith_HVHA_Rep1.bvh",
    "c3d/numediart/HDM_bd_05-01_01_120.c3d",  # a body from markers, 5,920 frames: two default blocks
    "trc/opensim/subject01_walk1.trc",
]
SMALL_BLOCK = 97


@pytest.fixture(scope="module", params=TAKES)
def take(request, data_dir):
    return motionscope.load(data_dir / request.param)


@pytest.fixture(params=[SMALL_BLOCK, None], ids=["97-frame blocks", "default blocks"])
def blocks(request, monkeypatch):
    if request.param is not None:
        monkeypatch.setattr(angles, "BLOCK_FRAMES", request.param)
        monkeypatch.setattr(stick, "BLOCK_FRAMES", request.param)
        monkeypatch.setattr(channels, "BLOCK_FRAMES", request.param)
        monkeypatch.setattr(symmetry, "BLOCK_FRAMES", request.param)
        monkeypatch.setattr(paper, "BLOCK_FRAMES", request.param)


def reference_angles(motion) -> np.ndarray:
    """Eq. 1 over the whole take at once, as ``bone_angles`` computed it before it worked in blocks."""
    def vectors(pair):
        start, end = (motion.roles.index(role) for role in pair)
        return motion.positions[:, end] - motion.positions[:, start]

    centre = vectors(CENTRE)
    limbs = np.stack([vectors(pair) for pair in DEFAULT_BONES.values()], axis=1)
    found = np.degrees(np.arctan2(np.linalg.norm(np.cross(limbs, centre[:, None]), axis=-1),
                                  np.einsum("fkc,fc->fk", limbs, centre)))
    found[np.linalg.norm(centre, axis=-1) < ZERO_LENGTH_M] = np.nan
    for k, pair in enumerate(DEFAULT_BONES.values()):
        found[np.linalg.norm(vectors(pair), axis=-1) < ZERO_LENGTH_M, k] = np.nan
    return found


def reference_bones(motion) -> np.ndarray:
    """The bones below the waist longer than ``MIN_BONE_M`` in some frame, from every frame's
    bone vectors at once (a NaN length, a missing joint's frame, counts for nothing)."""
    skeleton, waist = motion.skeleton, motion.roles.index("waist")
    children = np.array([j for j in range(skeleton.n_joints) if waist in skeleton.ancestors(j)], dtype=np.intp)
    parents = skeleton.parents[children].astype(np.intp)
    lengths = np.linalg.norm(motion.positions[:, children] - motion.positions[:, parents], axis=-1)
    keep = np.nanmax(lengths, axis=0, initial=0.0) > MIN_BONE_M
    return np.column_stack((parents[keep], children[keep]))


def test_bone_angles_in_blocks_are_the_whole_takes(take, blocks):
    names, found = bone_angles(take)
    assert names == tuple(DEFAULT_BONES)
    assert np.array_equal(found, reference_angles(take), equal_nan=True)


def test_zero_length_bones_in_blocks_are_marked_as_before(take, blocks):
    glitched = take.positions.copy()
    elbow, wrist = take.roles.index("left_elbow"), take.roles.index("left_wrist")
    frames = np.array([0, SMALL_BLOCK - 1, SMALL_BLOCK, take.n_frames - 1]) % take.n_frames  # a block edge, the ends
    glitched[frames, wrist] = glitched[frames, elbow]
    motion = dataclasses.replace(take, positions=glitched)
    with pytest.warns(MotionscopeWarning, match="left_forearm has zero length"):
        _, found = bone_angles(motion)
    assert np.array_equal(np.flatnonzero(np.isnan(found[:, list(DEFAULT_BONES).index("left_forearm")])), np.unique(frames))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert np.array_equal(found, reference_angles(motion), equal_nan=True)


def test_body_bones_in_blocks_are_the_whole_takes(take, blocks):
    assert np.array_equal(body_bones(take), reference_bones(take))
    assert len(body_bones(take)) >= 10  # a body, not an empty set that two ways agree on


def test_body_bones_keep_the_bones_of_a_joint_missing_in_some_frames(take, blocks):
    missing = take.positions.copy()
    missing[take.n_frames // 2, take.roles.index("right_elbow")] = np.nan
    missing[: take.n_frames - 1, take.roles.index("left_wrist")] = np.nan  # present in the last frame only
    motion = dataclasses.replace(take, positions=missing)
    assert np.array_equal(body_bones(motion), reference_bones(motion))
    assert np.array_equal(body_bones(motion), body_bones(take))


def test_the_feature_table_is_its_columns_stacked(take, blocks):
    names, table = feature_table(take)
    plane, rates = frontal_plane(take), bone_angle_rates(take)
    columns = [np.arange(take.n_frames, dtype=np.float64), take.times]
    for side in ("right", "left"):
        direction = hand_direction(take, side)
        columns += [direction, angular_speed(direction, take.fps)]
    columns += [body_front(take), np.degrees(facing_yaw(take)), plane.right, plane.left]
    columns += [plane.height_difference_m, plane.mirror_distance_m, plane.height_difference_rel, plane.mirror_distance_rel]
    columns += [rates.angles_deg, rates.velocity_deg_s, rates.acceleration_deg_s2]
    columns += [hand_speed(take, side) for side in ("right", "left")]
    assert table.shape == (take.n_frames, len(names)) and table.flags.c_contiguous
    assert np.array_equal(table, np.column_stack(columns), equal_nan=True)


def test_a_joints_vectors_in_blocks_are_its_orientations_applied(take, blocks):
    """``Motion.oriented`` (the hand directions, the body front) turns a vector by each block's
    orientations and keeps none: the bits of ``orientation(role) @ vector`` over the whole take,
    from the joint's chain and from every joint's orientations."""
    assert_oriented_as_orientations(take)


def test_a_joints_vectors_with_joint_axes_are_its_orientations_applied(data_dir, monkeypatch):
    """The same for an ASF take, whose joints carry axis frames, in blocks of 100 frames."""
    monkeypatch.setattr(channels, "BLOCK_FRAMES", 100)
    take = motionscope.load(data_dir / "asf_amc/cmu/02_01.amc")
    assert take.skeleton.axes is not None and take.n_frames > 3 * 100
    assert_oriented_as_orientations(take)


def assert_oriented_as_orientations(take) -> None:
    rest = rest_positions(take)
    across = rest[take.roles.index("right_hip")] - rest[take.roles.index("left_hip")]
    cases = [("right_wrist", hand_bone(take, "right")), ("left_wrist", hand_bone(take, "left")), ("waist", across)]
    for role, vector in cases:
        fresh = dataclasses.replace(take)  # nothing computed yet
        found = fresh.oriented(role, vector)
        assert "_chain_orientations" not in fresh.__dict__ and "orientations" not in fresh.__dict__
        chained, every = dataclasses.replace(take), dataclasses.replace(take)
        assert np.array_equal(found, chained.orientation(role) @ vector, equal_nan=True)
        assert np.array_equal(found, every.orientations[:, every.roles.index(role)] @ vector, equal_nan=True)
        assert np.array_equal(chained.oriented(role, vector), found, equal_nan=True)  # from the chain at hand
        assert np.isfinite(found).all(axis=1).mean() > 0.5 and not np.allclose(found, found[0])  # a moving joint


def test_missing_frames_in_blocks_are_the_whole_takes(take, blocks):
    gaps = take.positions.copy()
    gaps[take.n_frames // 3 :: 7, take.roles.index("left_elbow"), 1] = np.nan
    gaps[-1, -1, 2] = np.nan
    motion = dataclasses.replace(take, positions=gaps)
    assert np.array_equal(motion.missing_frames, np.isnan(gaps).any(axis=(1, 2)))
    expected = np.union1d(np.arange(take.n_frames)[take.n_frames // 3 :: 7], [take.n_frames - 1])
    assert np.array_equal(np.flatnonzero(motion.missing_frames), expected)


def reference_rates(motion, smoothing: Smoothing) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Smoothed angles, velocity and acceleration as ``bone_angle_rates`` computed them before it
    went bone by bone: every bone's column filtered and differenced at once, ``(F, K)``."""
    _, raw = bone_angles(motion)
    lost = np.isnan(raw) & np.isnan(motion.positions).any(axis=(1, 2))[:, None]
    smoothed = fill_gaps(raw)
    if smoothing.method == "butterworth":
        b, a = butterworth_lowpass(smoothing.order, smoothing.cutoff_hz, motion.fps)
        smoothed = zero_phase(b, a, smoothed, angles._padding(smoothing, motion.fps, len(raw)))
    velocity = np.gradient(smoothed, 1 / motion.fps, axis=0)
    acceleration = np.gradient(velocity, 1 / motion.fps, axis=0)
    for values in (smoothed, velocity, acceleration):
        values[lost] = np.nan
    return smoothed, velocity, acceleration


@pytest.mark.parametrize("smoothing", [Smoothing(), POSE_SMOOTHING, Smoothing("none")], ids=["6 Hz", "3 Hz", "none"])
def test_bone_rates_bone_by_bone_are_the_whole_takes(take, smoothing):
    glitched = take.positions.copy()
    elbow, wrist = take.roles.index("right_elbow"), take.roles.index("right_wrist")
    glitched[take.n_frames // 2, wrist] = glitched[take.n_frames // 2, elbow]  # a zero-length forearm: filled
    glitched[take.n_frames // 4 : take.n_frames // 4 + 5, take.roles.index("left_knee")] = np.nan  # a joint missing: lost
    for motion in (take, dataclasses.replace(take, positions=glitched)):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", MotionscopeWarning)
            rates = bone_angle_rates(motion, smoothing=smoothing)
            expected = reference_rates(motion, angles._applicable(smoothing, motion.n_frames, motion.fps))
        found = (rates.angles_deg, rates.velocity_deg_s, rates.acceleration_deg_s2)
        for values, reference in zip(found, expected):
            assert np.array_equal(values, reference, equal_nan=True)
        assert np.isfinite(rates.velocity_deg_s).any() and np.abs(np.nan_to_num(rates.velocity_deg_s)).max() > 1.0
    assert np.isnan(rates.angles_deg).any() and not np.isnan(rates.angles_deg).all()  # the lost frames stay lost


@pytest.mark.parametrize("facing", ["per_frame", "global"])
def test_the_frontal_plane_in_blocks_is_the_whole_takes(take, blocks, facing):
    """Back-to-hand vectors turned a block at a time: the bits of every frame's turned at once."""
    heading = facing_heading(take, facing)
    back = take.position("back")
    hands = np.stack([take.position("right_wrist") - back, take.position("left_wrist") - back], axis=1)
    right, left = np.moveaxis(turned_about_vertical(hands, -heading), 1, 0)
    plane = frontal_plane(take, facing)
    assert np.array_equal(plane.right, right, equal_nan=True) and np.array_equal(plane.left, left, equal_nan=True)
    assert np.array_equal(plane.mirror_distance_m, np.linalg.norm(right[:, 1:] - left[:, 1:] * [-1.0, 1.0], axis=1), equal_nan=True)
    assert np.nanmax(np.abs(plane.height_difference_m)) > 0.01  # the hands do move apart


def test_the_viewers_packed_positions_in_blocks_are_the_whole_takes(take, blocks):
    """The page's int16 position steps (NaN where a marker body's joint is missing), packed in
    blocks of frames, against the same steps of every frame at once."""
    import base64

    from motionscope.viewer.payload import INT16_MAX, MISSING_STEP, packed_positions

    entry = packed_positions(take.positions)
    flat = take.positions.reshape(-1, 3)
    low, high = np.nanmin(flat, axis=0), np.nanmax(flat, axis=0)
    assert entry["step"] == max(0.001, float((high - low).max()) / (2 * INT16_MAX - 2))
    steps = np.clip(np.rint((take.positions - (low + high) / 2) / entry["step"]), -INT16_MAX, INT16_MAX)
    expected = np.where(np.isnan(steps), MISSING_STEP, steps).astype("<i2")
    got = np.frombuffer(base64.b64decode(entry["data"]), dtype="<i2").reshape(take.positions.shape)
    assert np.array_equal(got, expected)


def test_the_paper_methods_static_candidates_in_blocks_are_the_whole_takes(take, blocks):
    velocity = bone_angle_rates(take, None, paper.INTER_FRAME).velocity_deg_s
    zero = 0.01 * take_scale(np.abs(velocity).max(axis=1), 0.95)
    whole = ((np.abs(velocity) <= zero) | paper.sign_changes(velocity)).any(axis=1)
    assert np.array_equal(paper.static_candidates(velocity, zero), whole)
    assert whole.any()  # the take has candidates (in a short one, sign changes make every frame one)


@pytest.mark.parametrize("block", [1, 2, 7])
def test_sign_changes_across_block_edges_are_found_from_either_side(monkeypatch, block):
    velocity = np.random.default_rng(block).normal(size=(103, 3))  # a sign change every other frame or so
    monkeypatch.setattr(paper, "BLOCK_FRAMES", block)
    whole = ((np.abs(velocity) <= 0.05) | paper.sign_changes(velocity)).any(axis=1)
    assert np.array_equal(paper.static_candidates(velocity, 0.05), whole)
    assert 0 < whole.sum() < len(whole)


def test_the_paper_keyframes_in_blocks_are_those_of_one_block(take, blocks, monkeypatch):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MotionscopeWarning)  # a marker body's lost frames
        found = json_text(paper.paper_keyframes(take).as_dict())
        for module in (angles, stick, channels, symmetry, paper):
            monkeypatch.setattr(module, "BLOCK_FRAMES", 10**9)  # the whole take at once
        assert json_text(paper.paper_keyframes(take).as_dict()) == found
