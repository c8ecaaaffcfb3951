"""Forward kinematics against an independent per-joint, per-frame computation."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from motionscope.io.bvh import read_bvh
from motionscope.channels import global_poses
from tests.bvh_text import chain_bvh

ORDERS = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]


def elementary(axis: str, degrees: float) -> np.ndarray:
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    return {
        "X": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
        "Y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
        "Z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]),
    }[axis]


def reference_pose(skeleton, row: np.ndarray, rotation_of) -> np.ndarray:
    """Global positions of one frame, joint by joint from the root, as the BVH spec reads."""
    positions = np.zeros((skeleton.n_joints, 3))
    globals_ = [np.eye(3)] * skeleton.n_joints
    for joint in range(skeleton.n_joints):
        chans = skeleton.channels[joint]
        start = skeleton.channel_starts[joint]
        values = dict(zip(chans, row[start : start + len(chans)]))
        local = rotation_of([(c[0], values[c]) for c in chans if c.endswith("rotation")])
        translation = np.array(
            [values.get(f"{axis}position", skeleton.offsets[joint][i]) for i, axis in enumerate("XYZ")]
        )
        parent = skeleton.parents[joint]
        if parent < 0:
            positions[joint], globals_[joint] = translation, local
        else:
            positions[joint] = positions[parent] + globals_[parent] @ translation
            globals_[joint] = globals_[parent] @ local
    return positions


def by_scipy(axes_angles) -> np.ndarray:
    if not axes_angles:
        return np.eye(3)
    order = "".join(a for a, _ in axes_angles)
    return Rotation.from_euler(order, [v for _, v in axes_angles], degrees=True).as_matrix()


def by_matrices(axes_angles) -> np.ndarray:
    matrix = np.eye(3)
    for axis, angle in axes_angles:
        matrix = matrix @ elementary(axis, angle)
    return matrix


def assert_relative(actual, expected, tol=1e-9):
    scale = np.abs(expected).max()
    np.testing.assert_allclose(actual, expected, rtol=0, atol=tol * scale)


@pytest.mark.parametrize("order", ORDERS)
def test_every_rotation_order_matches_elementary_matrices(order, tmp_path):
    path = tmp_path / f"{order}.bvh"
    text, _ = chain_bvh(order, frames=40, seed=ORDERS.index(order))
    path.write_text(text)
    raw = read_bvh(path)
    positions, _ = global_poses(raw.skeleton, raw.channel_values)
    for frame in range(0, 40, 7):
        row = raw.channel_values[frame]
        assert_relative(positions[frame], reference_pose(raw.skeleton, row, by_matrices))
        assert_relative(positions[frame], reference_pose(raw.skeleton, row, by_scipy))


@pytest.mark.parametrize(
    "relative",
    [
        "bvh/cmu/01_01.bvh",
        "bvh/bandai-1/dataset-1_bow_active_001.bvh",
        "bvh/misc/test_freebvh.bvh",
        "bvh/misc/example.bvh",
        "bvh/misc/test_mocapbank.bvh",
        "bvh/misc/AV_8Walk_Meredith_HVHA_Rep1.bvh",
    ],
)
def test_real_files_match_per_joint_computation(relative, data_dir):
    raw = read_bvh(data_dir / relative)
    positions, orientations = global_poses(raw.skeleton, raw.channel_values)
    frames = np.linspace(0, raw.channel_values.shape[0] - 1, 6).astype(int)
    for frame in frames:
        expected = reference_pose(raw.skeleton, raw.channel_values[frame], by_scipy)
        assert_relative(positions[frame], expected)
    np.testing.assert_allclose(orientations @ np.swapaxes(orientations, -1, -2), np.broadcast_to(np.eye(3), orientations.shape), atol=1e-12)


@pytest.mark.parametrize("relative", ["bvh/cmu/01_01.bvh", "asf_amc/cmu/02_01.amc", "bvh/bandai-1/dataset-1_bow_active_001.bvh"])
def test_canonical_orientations_carry_each_child_offset(data_dir, relative):
    """In the canonical frame, child - parent = metres_per_unit * G_parent @ offset_child."""
    import motionscope

    motion = motionscope.load(data_dir / relative)
    skeleton = motion.skeleton
    scale = motion.source.metres_per_unit
    checked = 0
    for child in range(1, skeleton.n_joints):
        if any(c.endswith("position") for c in skeleton.channels[child]):
            continue
        parent = skeleton.parents[child]
        expected = scale * motion.orientations[:, parent] @ skeleton.offsets[child]
        np.testing.assert_allclose(
            motion.positions[:, child] - motion.positions[:, parent], expected, atol=1e-12
        )
        checked += 1
    assert checked >= 5
    up = motion.position("head") - motion.position("waist")
    assert np.mean(up[:, 2] > 0) > 0.9  # canonical Z is up


@pytest.mark.parametrize("relative", ["bvh/cmu/01_01.bvh", "asf_amc/cmu/02_01.amc"])
def test_chain_orientations_equal_the_full_ones(data_dir, relative):
    import motionscope

    motion = motionscope.load(data_dir / relative)
    wrist = motion.orientation("left_wrist")  # computed on its chain alone
    np.testing.assert_allclose(wrist, motion.orientations[:, motion.roles.index("left_wrist")], atol=1e-12)
    np.testing.assert_allclose(motion.orientation(motion.joint_names[-1]), motion.orientations[:, -1], atol=1e-12)
