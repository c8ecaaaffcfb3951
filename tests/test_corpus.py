"""Every human recording in the shared data: loads, resolves every required role, plausible."""

from __future__ import annotations

import numpy as np

import motionscope
from motionscope.roles import REQUIRED_ROLES


def recordings(data_dir):
    """(path, load options) for every BVH and AMC; CMU exercise AMCs use subject 02's ASF."""
    bvh = sorted((data_dir / "bvh").rglob("*.bvh"))
    amc = sorted((data_dir / "asf_amc/cmu").glob("*.amc"))
    exercise = sorted((data_dir / "asf_amc/cmu_exercise/amc").glob("*.amc"))
    assert len(bvh) > 250 and len(amc) >= 12 and len(exercise) >= 5
    skeleton = data_dir / "asf_amc/cmu/02.asf"
    return [(p, {}) for p in bvh + amc] + [(p, {"skeleton": skeleton}) for p in exercise]


def test_every_recording_is_a_plausible_human(data_dir):
    for path, options in recordings(data_dir):
        motion = motionscope.load(path, **options)
        missing = [role for role in REQUIRED_ROLES if role not in motion.roles]
        assert not missing, (path.name, missing)
        head = motion.position("head")[:, 2]
        feet = np.minimum(motion.position("left_ankle")[:, 2], motion.position("right_ankle")[:, 2])
        assert np.mean(head > feet) > 0.95, path.name
        assert 1.4 <= motion.height_m <= 2.1, (path.name, motion.height_m)
        assert motion.source.up_axis.value == "+Y", path.name
        assert motion.positions.shape == (motion.frames, len(motion.joint_names), 3)
        assert np.isfinite(motion.positions).all(), path.name
