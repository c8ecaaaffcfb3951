"""Known errors put into real takes (issue 10's measure 1; ``benchmarks/compare_errors.py``
measures the whole design): a bone of a Bandai, CMU or HDM05 take turned toward each of the
direction words, as recorded and time-warped and delayed; the top finding must name the part,
its time, size and direction within the issue's goals. And the injection itself, on the
positions."""

from __future__ import annotations

import numpy as np
import pytest

import motionscope
from motionscope.comparison.differences import carried_angles_deg, swung
from motionscope.comparison.findings import FINDING_DEG
from motionscope.comparison.parts import PARTS
from motionscope.errors import OptionError
from motionscope.injected import (
    TIME_S,
    delayed,
    judged,
    known_error,
    played_slower,
    warped,
    with_bone_turned,
)

WAVE = "bvh/bandai-2/dataset-2_wave-both-hands_elderly_002.bvh"
RAISE = "bvh/bandai-2/dataset-2_raise-up-left-hand_normal_001.bvh"
WALK = "bvh/bandai-2/dataset-2_walk_normal_001.bvh"
CMU_BVH = "bvh/cmu/01_01.bvh"
CMU_WALK = "asf_amc/cmu/02_01.amc"
DEPOSIT = "asf_amc/hdm05/HDM_bd_depositFloorR_001_120.amc"
LIE_DOWN = "asf_amc/hdm05/HDM_bd_lieDownFloor_001_120.amc"
GRAB = "asf_amc/hdm05/HDM_bd_grabHighR_001_120.amc"

CASES = [
    # take, part, degrees, where in the take (share of its length), span (s), toward
    (WAVE, "left forearm", 10.0, 0.5, 0.7, "in"),
    (RAISE, "left upper arm", 20.0, 0.4, 0.6, "higher"),
    (RAISE, "right forearm", 30.0, 0.6, 1.0, "forward"),
    (WALK, "left shank", 20.0, 0.5, 0.8, "higher"),
    (WALK, "right forearm", 20.0, 0.6, 0.7, "back"),
    (CMU_BVH, "left upper arm", 30.0, 0.3, 0.9, "higher"),
    (CMU_WALK, "right forearm", 20.0, 0.5, 0.7, "forward"),
    (CMU_WALK, "left thigh", 30.0, 0.4, 0.6, "out"),
    (DEPOSIT, "left forearm", 20.0, 0.5, 0.7, "out"),
    (LIE_DOWN, "right thigh", 20.0, 0.6, 0.8, "higher"),
    (GRAB, "right shank", 10.0, 0.5, 0.5, "back"),
    (GRAB, "left upper arm", 20.0, 0.5, 0.7, "in"),
]


@pytest.fixture(scope="module")
def takes(data_dir):
    loaded: dict[str, motionscope.Motion] = {}

    def take(name: str) -> motionscope.Motion:
        if name not in loaded:
            loaded[name] = motionscope.load(data_dir / name)
        return loaded[name]

    return take


@pytest.mark.parametrize("warp", [None, (1.2, 0.3), (0.85, 0.1)], ids=["as recorded", "1.2x slower, 0.3 s late", "0.85x, 0.1 s late"])
@pytest.mark.parametrize(("name", "part", "degrees", "share", "span_s", "toward"), CASES,
                         ids=[f"{n.split('/')[-1][:24]}-{p}-{t}" for n, p, _, _, _, t in CASES])
def test_the_top_finding_is_the_turned_bone_with_its_time_size_and_direction(takes, name, part, degrees, share, span_s, toward, warp):
    original = takes(name)
    error = known_error(original, part, degrees, share * original.duration_s, span_s, toward)
    assert error.direction == toward  # the positions moved the bone's end most that way
    if warp is not None:
        error = warped(error, *warp)
    result = motionscope.compare(original, error.motion)
    assert judged(error, result) == {"part": True, "time": True, "size": True, "direction": True}, result.pose_findings[:2]
    top = result.pose_findings[0]
    assert top.sentence.split(": ", 1)[1].startswith(f"{part} {top.value:.0f} deg ")
    assert 0 < result.score < 100


def test_a_turned_thigh_is_told_as_the_thigh_not_the_shank_below_it(takes):
    """Turning the hip turns the shank with the thigh, by as much when the knee is straight:
    the shank's difference is its parent's and is not a finding of its own."""
    original = takes(CMU_WALK)
    error = known_error(original, "right thigh", 20.0, original.duration_s / 2, 0.8, "forward")
    result = motionscope.compare(original, error.motion)
    assert result.pose_findings[0].part == "right thigh"
    assert "right shank" not in {f.part for f in result.findings}
    assert result.parts["right shank"]["max_deg"] > FINDING_DEG  # it does differ, in the body frame


@pytest.mark.parametrize("name", [WAVE, CMU_BVH, GRAB])
@pytest.mark.parametrize(("factor", "delay_s"), [(1.25, 0.0), (0.8, 0.0), (1.0, 0.5), (1.2, 0.4)])
def test_a_pure_time_warp_and_delay_is_no_difference(takes, name, factor, delay_s):
    original = takes(name)
    result = motionscope.compare(original, delayed(played_slower(original, factor), delay_s))
    assert max(part.get("max_deg", 0.0) for part in result.parts.values()) <= 3.0
    assert result.score >= 98
    assert result.pose_findings == []  # the timing findings: test_compare_timing.py


@pytest.mark.parametrize("name", [WALK, CMU_BVH, DEPOSIT])
def test_the_injection_turns_the_bone_by_its_size_and_nothing_else(takes, name):
    original = takes(name)
    middle = original.n_frames // 2
    middle_s = middle / original.fps
    changed = with_bone_turned(original, "left_elbow", "left_wrist", 25.0, middle_s, 0.6, "out")

    def bone(motion, role, child_role):
        vector = motion.position(child_role) - motion.position(role)
        return vector / np.linalg.norm(vector, axis=1, keepdims=True)

    def angle(role, child_role):
        a, b = bone(original, role, child_role), bone(changed, role, child_role)
        return np.degrees(np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.einsum("fk,fk->f", a, b)))

    forearm = angle("left_elbow", "left_wrist")
    assert forearm[middle] == pytest.approx(25.0, abs=0.01)
    span = np.abs(original.times - middle_s) < 0.3
    assert np.all(forearm[~span] < 1e-4) and np.all(forearm[span] < 25.0 + 1e-4)
    below = ("left forearm", "left hand")  # the turned bone and the hand it carries
    for role, child_role in (PARTS[p] for p in PARTS if p not in below and all(r in original.roles for r in PARTS[p])):
        assert angle(role, child_role).max() < 1e-4, (role, child_role)
    assert changed.fps == original.fps and changed.n_frames == original.n_frames


def test_the_injection_refuses_an_unknown_direction(takes):
    with pytest.raises(OptionError, match="toward 'down'"):
        with_bone_turned(takes(WAVE), "left_elbow", "left_wrist", 10.0, 2.0, toward="down")


def test_a_warp_moves_the_truth_with_the_take(takes):
    original = takes(WAVE)
    error = known_error(original, "left forearm", 20.0, 3.0, 0.6, "in")
    late = warped(error, 1.25, 0.5)
    assert late.motion.fps == pytest.approx(original.fps / 1.25)
    held = late.motion.n_frames - original.n_frames
    assert held == round(0.5 * original.fps / 1.25)
    assert late.middle_s == pytest.approx(held / late.motion.fps + 3.0 * 1.25)
    assert late.span_s == pytest.approx(0.75)
    assert abs(late.middle_s - (0.5 + 3.75)) <= TIME_S / 10


def test_the_parents_turn_undone_leaves_a_carried_part_unchanged():
    rng = np.random.default_rng(3)

    def unit(n):
        v = rng.normal(size=(n, 3))
        return v / np.linalg.norm(v, axis=1, keepdims=True)

    start, end, child = unit(50), unit(50), unit(50)
    np.testing.assert_allclose(swung(start, start, end), end, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(swung(child, start, end), axis=1), 1.0, atol=1e-12)
    # the least rotation keeps what is along its axis
    axis = np.cross(start, end)
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    np.testing.assert_allclose(swung(axis, start, end), axis, atol=1e-12)
    frames = np.arange(50)
    carried = carried_angles_deg(child, swung(child, start, end), start, end, frames, frames)
    np.testing.assert_allclose(carried, 0.0, atol=1e-6)
