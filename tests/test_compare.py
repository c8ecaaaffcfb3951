"""motionscope.compare on real takes: a take against itself, known errors put into a copy,
time-warps, mirroring, the command line and bad input."""

from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path

import numpy as np
import pytest

import motionscope
from motionscope.comparison.findings import direction_word
from motionscope.errors import MotionFormatError, OptionError
from motionscope.injected import bone_displacement, delayed, with_bone_turned
from motionscope.motion import Motion
from tests.command import motionscope as run_cli
from tests.command import one_line_error

RAISE = "bvh/bandai-2/dataset-2_wave-both-hands_elderly_002.bvh"
HDM05 = "asf_amc/hdm05/HDM_bd_lieDownFloor_001_120.amc"


@pytest.fixture(scope="module")
def raise_path(data_dir: Path) -> Path:
    return data_dir / RAISE


@pytest.fixture(scope="module")
def raise_take(raise_path: Path) -> Motion:
    return motionscope.load(raise_path)


def with_bone_lowered(path: Path, role: str, child_role: str, degrees: float, middle_s: float, span_s: float = 0.7):
    """The take read from ``path`` and a copy with the bone ``role -> child_role`` turned down by
    up to ``degrees`` (``motionscope.injected.with_bone_turned``)."""
    motion = motionscope.load(path)
    return motion, with_bone_turned(motion, role, child_role, degrees, middle_s, span_s, "lower")


def bone_angle_deg(a: Motion, b: Motion, role: str, child_role: str, frame: int) -> float:
    """The angle between the two takes' bones at ``frame``, from their positions alone."""
    u = a.position(child_role)[frame] - a.position(role)[frame]
    v = b.position(child_role)[frame] - b.position(role)[frame]
    return float(np.degrees(np.arccos(np.clip(np.dot(u, v) / np.linalg.norm(u) / np.linalg.norm(v), -1.0, 1.0))))


def test_a_take_against_itself_scores_100_with_no_findings(raise_take):
    result = motionscope.compare(raise_take, raise_take)
    assert result.score == 100.0
    assert result.distance == 0.0
    assert result.findings == []
    assert result.tempo_ratio == pytest.approx(1.0)
    assert all(part.get("max_deg", 0.0) == 0.0 for part in result.parts.values())


TAKES = [
    "bvh/bandai-2/dataset-2_wave-both-hands_elderly_002.bvh",
    "bvh/bandai-2/dataset-2_wave-both-hands_youthful_001.bvh",
    "bvh/bandai-2/dataset-2_raise-up-left-hand_elderly_001.bvh",
    "bvh/bandai-2/dataset-2_raise-up-both-hands_elderly_002.bvh",
    "bvh/bandai-2/dataset-2_raise-up-right-hand_normal_001.bvh",
]


@pytest.mark.parametrize("degrees", [10.0, 20.0, 30.0])
@pytest.mark.parametrize("name", TAKES)
def test_a_lowered_forearm_is_the_top_finding_with_its_time_size_and_direction(data_dir, name, degrees):
    path = data_dir / name
    middle_s = motionscope.load(path).duration_s / 2
    original, changed = with_bone_lowered(path, "left_elbow", "left_wrist", degrees, middle_s)
    middle = int(round(middle_s * original.fps))
    # the change made is what was meant, measured on the positions: its size, and no other bone
    assert bone_angle_deg(original, changed, "left_elbow", "left_wrist", middle) == pytest.approx(degrees, abs=0.5)
    assert bone_angle_deg(original, changed, "left_shoulder", "left_elbow", middle) < 1e-6
    expected = direction_word("left forearm", bone_displacement(original, changed, "left_elbow", "left_wrist", middle))

    result = motionscope.compare(original, changed)
    top = result.findings[0]
    assert top.part == "left forearm"
    assert top.quantity == "direction"
    assert abs(top.time_s - middle_s) <= 0.2
    assert abs(top.value - degrees) <= max(0.2 * degrees, 3.0)
    assert top.direction == expected
    phrase = {"higher": "higher", "lower": "lower"}.get(expected, f"further {expected}")
    minutes, seconds = divmod(top.time_s, 60)
    place = f" ({top.context})" if top.context else ""  # the reference keyframe it belongs to (test_compare_timing.py)
    assert top.sentence == f"{int(minutes)}:{seconds:04.1f}{place}: left forearm {top.value:.0f} deg {phrase} than the instructor's"
    assert {f.part for f in result.findings} == {"left forearm"}
    assert result.parts["left forearm"]["max_deg"] == pytest.approx(top.value)
    assert result.parts["right forearm"]["max_deg"] < 3.0
    assert 0 < result.score < 100


@pytest.mark.parametrize("fps", [15.0, 24.0, 37.5, 60.0])  # the same frames played 2x, 1.25x slower; 0.8x, 0.5x
def test_a_pure_time_warp_is_no_difference(raise_path, raise_take, fps):
    warped = motionscope.load(raise_path, fps=fps)
    result = motionscope.compare(raise_take, warped)
    assert max(part.get("max_deg", 0.0) for part in result.parts.values()) <= 3.0
    assert result.score >= 98
    assert result.pose_findings == []  # its timing findings: test_compare_timing.py
    assert result.tempo_ratio == pytest.approx(raise_take.fps / fps, rel=0.02)


def test_mirror_swaps_the_references_sides(data_dir):
    left = motionscope.load(data_dir / "bvh/bandai-2/dataset-2_raise-up-left-hand_elderly_001.bvh")
    right = motionscope.load(data_dir / "bvh/bandai-2/dataset-2_raise-up-right-hand_elderly_001.bvh")
    plain = motionscope.compare(left, right)
    mirrored = motionscope.compare(left, right, mirror=True)
    assert mirrored.mirror and not plain.mirror
    assert mirrored.score > plain.score + 10
    assert plain.findings[0].part.endswith("arm")
    # against itself mirrored twice over is still itself: a mirrored take's mirror is the take
    assert motionscope.compare(left, left, mirror=True).score < motionscope.compare(left, left).score


def test_other_skeletons_compare_through_their_roles(data_dir):
    take = motionscope.load(data_dir / HDM05)
    result = motionscope.compare(take, take, parts="arms")
    assert result.score == 100.0
    assert set(result.parts) == {
        "left upper arm", "left forearm", "left hand", "right upper arm", "right forearm", "right hand",
        "left hand reach", "right hand reach",
    }


def test_json_keys_and_strict_json(raise_take):
    warped = motionscope.compare(raise_take, raise_take).as_dict()
    assert {"score", "distance", "alignment", "timing", "parts", "findings"} <= set(warped)
    assert warped["timing"]["tempo_ratio"] == pytest.approx(1.0)
    assert warped["alignment"]["corners"][0] == [0, 0]
    assert warped["alignment"]["corners"][-1] == [raise_take.n_frames - 1] * 2


def test_the_command_prints_findings_writes_json_and_exits_0(raise_path, tmp_path):
    original, changed = with_bone_lowered(raise_path, "left_elbow", "left_wrist", 30.0, 4.0)
    take = tmp_path / "take.bvh"
    motionscope.save(changed, take)
    out = tmp_path / "out.json"
    shown = run_cli("compare", str(raise_path), str(take), "-o", str(out))
    assert shown.returncode == 0, shown.stdout
    assert "left forearm" in shown.stdout and "lower than the instructor's" in shown.stdout
    assert "score" in shown.stdout
    written = json.loads(out.read_text())
    assert written["findings"][0]["part"] == "left forearm"
    assert written["findings"][0]["direction"] == "lower"
    printed = run_cli("compare", str(raise_path), str(take), "--json")
    assert printed.returncode == 0
    assert json.loads(printed.stdout)["findings"][0]["part"] == "left forearm"
    legs = json.loads(run_cli("compare", str(raise_path), str(take), "--json", "--parts", "legs").stdout)
    assert "left forearm" not in legs["parts"] and "left thigh" in legs["parts"]


def test_the_command_writes_json_only(raise_path):
    shown = run_cli("compare", str(raise_path), str(raise_path), "-o", str(raise_path))
    assert "expected a .json or .csv file" in one_line_error(shown)


def test_a_still_take_is_a_clear_error(raise_take):
    still = dataclasses.replace(raise_take, positions=np.repeat(raise_take.positions[:1], raise_take.n_frames, axis=0))
    with pytest.raises(MotionFormatError, match="does not move"):
        motionscope.compare(raise_take, still)


def test_a_take_shorter_than_a_second_is_a_clear_error(raise_take, raise_path, tmp_path):
    short = dataclasses.replace(raise_take, positions=raise_take.positions[:20], channel_values=raise_take.channel_values[:20])
    with pytest.raises(MotionFormatError, match="at least 1 s"):
        motionscope.compare(raise_take, short)
    path = tmp_path / "short.bvh"
    motionscope.save(short, path)
    assert "at least 1 s" in one_line_error(run_cli("compare", str(raise_path), str(path)))


def test_unknown_parts_is_an_option_error(raise_take):
    with pytest.raises(OptionError, match="parts hands: expected arms, legs or all"):
        motionscope.compare(raise_take, raise_take, parts="hands")


def test_parts_chooses_what_is_reported_and_scored(data_dir, raise_path):
    original, changed = with_bone_lowered(raise_path, "left_elbow", "left_wrist", 30.0, 4.0)
    arms = motionscope.compare(original, changed, parts="arms")
    legs = motionscope.compare(original, changed, parts="legs")
    assert set(legs.parts) == {"left thigh", "left shank", "left foot", "right thigh", "right shank", "right foot"}
    assert legs.findings == [] and legs.score > arms.score
    assert arms.findings[0].part == "left forearm"


def test_a_time_warp_across_a_jump_is_no_difference(data_dir):
    """CMU 01_01 starts with a T-pose frame, 90 deg and more from the next: resampled frames
    between them are matched through the arc, not the chord."""
    path = data_dir / "bvh/cmu/01_01.bvh"
    result = motionscope.compare(motionscope.load(path), motionscope.load(path, fps=96.0))
    assert max(part.get("max_deg", 0.0) for part in result.parts.values()) <= 3.0
    assert result.score >= 98 and result.pose_findings == []
    assert result.tempo_ratio == pytest.approx(1.25, rel=0.02)


def test_still_time_before_the_movement_is_no_difference(raise_take):
    held = 15  # 0.5 s of the first pose before the movement starts
    later = delayed(raise_take, held / raise_take.fps)
    for reference, take in ((raise_take, later), (later, raise_take)):
        result = motionscope.compare(reference, take)
        assert result.score >= 98 and result.pose_findings == []
        assert max(part.get("max_deg", 0.0) for part in result.parts.values()) <= 3.0
    assert motionscope.compare(raise_take, later).alignment.compact()[:2] == [[0, 0], [0, held]]


def test_the_nearest_direction_is_found_on_the_arcs():
    from motionscope.comparison.differences import angles_deg

    rng = np.random.default_rng(7)
    track = rng.normal(size=(40, 3))
    track /= np.linalg.norm(track, axis=1, keepdims=True)
    query = rng.normal(size=(40, 3))
    query /= np.linalg.norm(query, axis=1, keepdims=True)
    frames = np.arange(40)
    got = angles_deg(track, query, frames, frames)
    # by brute force: the least angle to 2001 points spread along each arc (slerp)
    shares = np.linspace(0.0, 1.0, 2001)[:, None]
    for p in range(40):
        best = 180.0
        for n in (max(p - 1, 0), min(p + 1, 39)):
            a, b = track[p], track[n]
            theta = np.arccos(np.clip(a @ b, -1, 1))
            if theta < 1e-9:
                arc = a[None]
            else:
                arc = (np.sin((1 - shares) * theta) * a + np.sin(shares * theta) * b) / np.sin(theta)
            best = min(best, float(np.degrees(np.arccos(np.clip(arc @ query[p], -1, 1))).min()))
        assert got[p] == pytest.approx(best, abs=0.1)


def test_comparing_is_deterministic(raise_path):
    original, changed = with_bone_lowered(raise_path, "left_elbow", "left_wrist", 20.0, 4.0)
    first, second = (motionscope.compare(original, changed).as_dict() for _ in range(2))
    assert json.dumps(first) == json.dumps(second)


def test_without_dtaidistance_the_error_says_how_to_install_it(raise_take, monkeypatch):
    monkeypatch.setitem(sys.modules, "dtaidistance", None)  # import dtaidistance now raises ImportError
    with pytest.raises(OptionError, match=r"cannot import: pip install dtaidistance"):
        motionscope.compare(raise_take, raise_take)


def test_the_command_names_a_wrong_parts_choice(raise_path):
    assert "--parts hands: expected arms, legs or all" in one_line_error(
        run_cli("compare", str(raise_path), str(raise_path), "--parts", "hands")
    )
