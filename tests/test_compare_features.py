"""What ``compare`` compares: the hands and feet where a take has them, and the movement
(tempo-free velocities) beside the pose, which tells a wave from a raise of the same hand."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import motionscope
from motionscope.comparison import run
from motionscope.comparison.parts import GROUPS, body_features
from motionscope.comparison.velocity import front_velocity, tempo_free_velocities

HDM05 = "asf_amc/hdm05/HDM_bd_squat1Reps_001_120.amc"
BANDAI_2 = "bvh/bandai-2"
STYLES = ("active", "elderly", "exhausted", "feminine", "masculine", "youthful")
"""Bandai-2's styles other than ``normal`` (the instructor's, in the wave-or-raise test)."""
HANDS = ("left-hand", "right-hand", "both-hands")


def bandai(data_dir: Path, content: str, style: str) -> motionscope.Motion:
    return motionscope.load(data_dir / BANDAI_2 / f"dataset-2_{content}_{style}_001.bvh")


@pytest.mark.parametrize("path", [HDM05, "bvh/cmu/01_01.bvh"])
def test_hands_and_feet_are_compared_where_the_skeleton_has_them(data_dir, path):
    take = motionscope.load(data_dir / path)
    result = motionscope.compare(take, take)
    assert {"left hand", "right hand", "left foot", "right foot"} <= set(result.parts)
    assert result.left_out == {}
    assert result.score == 100.0
    arms, legs = (set(motionscope.compare(take, take, parts=g).parts) for g in ("arms", "legs"))
    assert {"left hand", "right hand"} <= arms and not {"left foot", "right foot"} & arms
    assert {"left foot", "right foot"} <= legs and not {"left hand", "right hand"} & legs


def test_a_take_without_hand_tips_leaves_the_hands_out_and_says_so(data_dir):
    # Bandai's wrists end in an end site at the wrist itself: no hand_tip role, but toes
    bandai_take = bandai(data_dir, "raise-up-left-hand", "normal")
    hdm05 = motionscope.load(data_dir / HDM05)
    for reference, take in ((bandai_take, bandai_take), (hdm05, bandai_take), (bandai_take, hdm05)):
        result = motionscope.compare(reference, take)
        assert set(result.left_out) == {"left hand", "right hand"}
        assert "left hand" not in result.parts and "left foot" in result.parts
    assert body_features(bandai_take).missing == ("left hand", "right hand")


def test_arms_and_legs_name_their_hands_and_feet():
    assert GROUPS["arms"] == ("left upper arm", "left forearm", "left hand", "right upper arm", "right forearm", "right hand")
    assert GROUPS["legs"] == ("left thigh", "left shank", "left foot", "right thigh", "right shank", "right foot")


def test_velocities_do_not_depend_on_tempo_or_frame_rate(data_dir):
    take = motionscope.load(data_dir / BANDAI_2 / "dataset-2_walk-turn-left_normal_001.bvh")
    features = body_features(take)
    poses = np.hstack([*features.directions.values(), *features.reaches.values()])

    def velocities(fps: float, slower: float = 1.0) -> np.ndarray:
        return tempo_free_velocities(poses, fps, front_velocity(features.heading, fps), features.travel / slower)

    own = velocities(features.fps)
    assert own.shape == (len(poses), poses.shape[1] + 6)
    # the same frames played 1.25x slower: per second 0.8x as fast, the same tempo-free velocities
    assert np.allclose(velocities(features.fps / 1.25, 1.25), own)
    # the poses' RMS speed is 1 (the take's typical speed); the front swings left in a left turn
    parts = own[:, :-6]
    assert np.sqrt(np.sum(parts**2) / (len(parts) * parts.shape[1] // 3)) == pytest.approx(1.0)
    assert np.mean(own[:, -5]) > 0 and not np.any(own[:, [-6, -4]])
    assert np.mean(front_velocity(features.mirrored().heading, features.fps)[:, 1]) < 0
    # the waist travels forward, in the body frame
    assert np.median(features.travel[:, 0]) > 5 * np.median(np.abs(features.travel[:, 1]))
    # a still take has none
    still = np.repeat(poses[:1], 50, axis=0)
    assert not np.any(tempo_free_velocities(still, features.fps, front_velocity(np.zeros(50), features.fps)))


@pytest.fixture(scope="module")
def waves_and_raises(data_dir) -> dict[tuple[str, str, str], motionscope.Motion]:
    """Bandai-2's ``_001`` waves and raises of each hand (and both), in every style."""
    return {
        (content, hands, style): bandai(data_dir, f"{content}-{hands}", style)
        for content in ("wave", "raise-up")
        for hands in HANDS
        for style in (*STYLES, "normal")
    }


def wave_or_raise(takes: dict, weight: float, path_weight: float, monkeypatch) -> tuple[float, float]:
    """With the normal style's wave and raise of each hand (or both) as references, against
    each other style's wave and raise of the same hand(s): the share of (reference, style) in
    which the take of the reference's content is the nearer, and the mean distance to the other
    content over the mean distance to the same one."""
    monkeypatch.setattr(run, "VELOCITY_WEIGHT", weight)
    monkeypatch.setattr(run, "PATH_VELOCITY_WEIGHT", path_weight)
    nearer, same, other = [], [], []
    for content, other_content in (("wave", "raise-up"), ("raise-up", "wave")):
        for hands in HANDS:
            reference = takes[(content, hands, "normal")]
            for style in STYLES:
                to_same, to_other = (
                    motionscope.compare(reference, takes[(c, hands, style)]).distance for c in (content, other_content)
                )
                nearer.append(to_same < to_other)
                same.append(to_same)
                other.append(to_other)
    return float(np.mean(nearer)), float(np.mean(other) / np.mean(same))


def test_the_movement_tells_a_wave_from_a_raise_of_the_same_hand(waves_and_raises, monkeypatch):
    # all 36 (reference, style) pairs: 6 references (normal style) against the 6 other styles
    nearer, apart = wave_or_raise(waves_and_raises, run.VELOCITY_WEIGHT, run.PATH_VELOCITY_WEIGHT, monkeypatch)
    assert nearer >= 34 / 36  # measured 35 of 36
    assert apart >= 1.35  # measured 1.38 (1.42 with the velocities weighted 1 in distance, 1.36 at 0.6)
    # the poses alone tell them apart less often: measured 28 of 36, and 1.22
    pose_nearer, pose_apart = wave_or_raise(waves_and_raises, 0.0, 0.0, monkeypatch)
    assert pose_nearer <= nearer - 5 / 36 and pose_apart <= apart - 0.15
