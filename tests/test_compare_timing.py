"""The comparison's timing on real takes: the reference's keyframes matched in the take, the
learner's lag at each, and early / late findings, against copies of a take whose timing is
known (delayed, played slower or faster, slowed in one span)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import motionscope
from motionscope.comparison.timing import LATE_S, NEAR_S, ordinal
from motionscope.keyframes import extract_keyframes
from motionscope.motion import Motion
from tests.command import motionscope as run_cli
from motionscope.injected import delayed, retimed
from tests.test_compare import with_bone_lowered

WAVES = [
    "bvh/bandai-2/dataset-2_wave-both-hands_elderly_002.bvh",  # 15 keyframes
    "bvh/bandai-2/dataset-2_wave-both-hands_youthful_001.bvh",  # 37
]
RAISE = "bvh/bandai-2/dataset-2_raise-up-left-hand_elderly_001.bvh"  # one static state, arms up
TOLERANCE_S = 0.1
"""Issue 10's goal for a timing finding's size; on real takes the lag at a keyframe is within
0.033 s of the truth (docs/compare.md, benchmarks/bench_compare_timing.py)."""


def timing(result) -> list:
    return [finding for finding in result.findings if finding.quantity == "timing"]


@pytest.fixture(scope="module")
def waves(data_dir: Path) -> list[Motion]:
    return [motionscope.load(data_dir / name) for name in WAVES]


def test_a_take_against_itself_is_on_time_at_every_keyframe(waves):
    for take in waves:
        result = motionscope.compare(take, take)
        assert len(result.keyframes) > 10
        assert all(match.lag_s == 0.0 and match.take_frame == match.reference_frame for match in result.keyframes)
        assert all(value == 0.0 for match in result.keyframes for value in match.parts.values())
        assert timing(result) == [] and result.findings == []


def test_the_keyframes_key_has_each_reference_keyframe_matched_inside_the_take(waves, data_dir):
    reference, take = waves[0], motionscope.load(data_dir / WAVES[0], fps=24.0)
    result = motionscope.compare(reference, take, parts="arms")
    found = extract_keyframes(reference, "robust")
    as_json = json.loads(json.dumps(result.as_dict()))
    keyframes = as_json["keyframes"]
    assert [k["reference_frame"] for k in keyframes] == found.frames.tolist()
    assert [k["kind"] for k in keyframes] == list(found.kinds)
    assert [k["index"] for k in keyframes] == list(range(len(found.frames)))
    for kind in ("static", "action"):
        labels = [k["label"] for k in keyframes if k["kind"] == kind]
        assert labels == [f"{ordinal(n)} {kind} state" for n in range(1, len(labels) + 1)]
    for k in keyframes:
        assert 0 <= k["take_frame"] < take.n_frames
        assert k["take_time_s"] == pytest.approx(k["take_frame"] / take.fps, abs=0.5 / take.fps)
        assert k["reference_time_s"] == pytest.approx(k["reference_frame"] / reference.fps)
        assert k["lag_s"] == pytest.approx(k["take_time_s"] - k["reference_time_s"])
        assert set(k["parts"]) == {"left upper arm", "left forearm", "right upper arm", "right forearm"}
    # the take frames follow the reference's order, and the lags are those of the timing key
    assert np.all(np.diff([k["take_frame"] for k in keyframes]) >= 0)
    assert as_json["timing"]["lag_s"] == [k["lag_s"] for k in keyframes]


@pytest.mark.parametrize("seconds", [0.3, 0.5])
@pytest.mark.parametrize("name", [*WAVES, RAISE])
def test_a_delayed_take_is_late_by_the_delay_at_every_keyframe(data_dir, name, seconds):
    reference = motionscope.load(data_dir / name)
    result = motionscope.compare(reference, delayed(reference, seconds))
    assert result.keyframes
    assert all(abs(match.lag_s - seconds) <= TOLERANCE_S for match in result.keyframes)
    (late,) = timing(result)
    assert late.direction == "late" and late.unit == "s" and late.part == "whole body"
    assert abs(late.value - seconds) <= TOLERANCE_S
    first = result.keyframes[0]  # from the common start to the first keyframe, in the take's time
    assert late.time_s == 0.0 and late.end_time_s == pytest.approx(first.take_time_s)
    assert late.keyframe == 0 and late.sentence.startswith(f"0:00.0-0:{first.take_time_s:04.1f}: {late.value:.1f} s late ")
    assert result.pose_findings == []


@pytest.mark.parametrize("fps, slower", [(24.0, 1.25), (37.5, 0.8)])  # the same frames played 1.25x slower, 0.8x
@pytest.mark.parametrize("name", WAVES)
def test_a_time_warped_take_falls_behind_as_it_goes(data_dir, name, fps, slower):
    reference, take = motionscope.load(data_dir / name), motionscope.load(data_dir / name, fps=fps)
    result = motionscope.compare(reference, take)
    truth = [(slower - 1.0) * match.reference_time_s for match in result.keyframes]  # take time = slower x reference time
    assert all(abs(match.lag_s - lag) <= TOLERANCE_S for match, lag in zip(result.keyframes, truth))
    (drift,) = timing(result)  # one finding for the whole drift, not one per keyframe
    assert drift.direction == ("late" if slower > 1 else "early")
    assert abs(drift.value - abs(slower - 1.0) * reference.duration_s) <= TOLERANCE_S  # by the reference's end
    assert drift.time_s == 0.0 and drift.keyframe is None and abs(drift.end_time_s - take.duration_s) <= TOLERANCE_S
    assert drift.sentence.endswith(" over the whole take")
    assert result.pose_findings == []


@pytest.mark.parametrize("name", WAVES)
def test_a_span_played_slower_is_late_there_and_only_there(waves, name):
    reference = waves[WAVES.index(name)]
    start, length, slower = 0.4 * reference.duration_s, 0.8, 1.4  # reference seconds played 1.4x slower
    take = retimed(reference, [0.0, start, start + slower * length], [0.0, start, start + length])
    added = (slower - 1.0) * length
    result = motionscope.compare(reference, take)
    (late,) = timing(result)
    assert late.direction == "late" and abs(late.value - added) <= TOLERANCE_S
    assert late.time_s < start + slower * length and late.end_time_s > start  # overlaps the slowed span
    assert start - 0.5 <= late.time_s and late.end_time_s <= start + slower * length + 0.5
    for match in result.keyframes:
        expected = np.clip(match.reference_time_s - start, 0.0, length) * (slower - 1.0)
        assert abs(match.lag_s - expected) <= TOLERANCE_S
    assert result.pose_findings == []


def test_catching_up_is_early_back_on_time(waves):
    reference = waves[1]
    a, b, length = 2.0, 5.0, 1.0  # 1 s played 1.5x slower from 2 s, then 1 s 1.5x faster from 5 s
    take = retimed(reference, [0.0, a, a + 1.5 * length, b + 0.5 * length, b + 0.5 * length + length / 1.5],
                   [0.0, a, a + length, b, b + length])
    result = motionscope.compare(reference, take)
    late, early = sorted(timing(result), key=lambda finding: finding.time_s)
    assert late.direction == "late" and abs(late.value - 0.5) <= TOLERANCE_S
    assert early.direction == "early" and abs(early.value - (length - length / 1.5)) <= TOLERANCE_S
    assert abs(early.lag_s - (0.5 - (length - length / 1.5))) < LATE_S
    assert early.sentence.startswith(f"0:{early.time_s:04.1f}-0:{early.end_time_s:04.1f}: {early.value:.1f} s earlier ")
    assert early.sentence.endswith(", back on time") is (abs(early.lag_s) < LATE_S)
    assert late.time_s < early.time_s


def test_a_pose_finding_names_the_reference_keyframe_it_belongs_to(data_dir):
    path = data_dir / WAVES[0]
    original, changed = with_bone_lowered(path, "left_elbow", "left_wrist", 30.0, 4.0)
    result = motionscope.compare(original, changed)
    top = result.findings[0]
    assert top.part == "left forearm" and timing(result) == []
    times = np.array([match.reference_time_s for match in result.keyframes])
    nearest = result.keyframes[int(np.argmin(np.abs(times - top.time_s)))]  # the take's time is the reference's here
    assert top.keyframe == nearest.index and top.as_dict()["keyframe"] == nearest.index
    assert abs(nearest.reference_time_s - top.time_s) <= NEAR_S and top.context == nearest.label
    assert top.sentence.startswith(f"0:{top.time_s:04.1f} ({nearest.label}): left forearm ")
    assert nearest.parts["left forearm"] == pytest.approx(result.differences_deg["left forearm"][nearest.pair])


def test_a_pose_finding_far_from_every_keyframe_says_how_far(data_dir):
    path = data_dir / RAISE  # its one keyframe is the arms' hold at 2.0 s
    original, changed = with_bone_lowered(path, "left_elbow", "left_wrist", 30.0, 3.4)
    result = motionscope.compare(original, changed)
    (keyframe,) = result.keyframes
    top = result.findings[0]
    pair = np.flatnonzero((result.alignment.take == round(top.time_s * result.reference_fps))
                          & (result.differences_deg["left forearm"] == top.value))[0]
    gap = result.alignment.reference[pair] / result.reference_fps - keyframe.reference_time_s  # reference time
    assert top.part == "left forearm" and gap > NEAR_S
    assert top.context == f"{gap:.1f} s after the 1st static state"


def test_ordinals():
    assert [ordinal(n) for n in (1, 2, 3, 4, 10, 11, 12, 13, 21, 22, 23, 101, 111, 112)] == [
        "1st", "2nd", "3rd", "4th", "10th", "11th", "12th", "13th", "21st", "22nd", "23rd", "101st", "111th", "112th",
    ]


def test_the_command_says_when_the_learner_is_late(data_dir, tmp_path):
    reference = data_dir / RAISE
    take = tmp_path / "late.bvh"
    motionscope.save(delayed(motionscope.load(reference), 0.5), take)
    shown = run_cli("compare", str(reference), str(take))
    assert shown.returncode == 0, shown.stdout
    assert "0:00.0-0:02.5: 0.5 s late on the way up" in shown.stdout
    assert "lag at the reference's 1 keyframe: 0.5 s (positive: later than the instructor)" in shown.stdout
    printed = json.loads(run_cli("compare", str(reference), str(take), "--json").stdout)
    assert printed["timing"]["lag_s"] == [pytest.approx(0.5, abs=TOLERANCE_S)]
    (late,) = [finding for finding in printed["findings"] if finding["quantity"] == "timing"]
    assert late["unit"] == "s" and late["direction"] == "late" and late["keyframe"] == 0
    assert late["time_s"] == 0.0 and late["end_time_s"] == pytest.approx(printed["keyframes"][0]["take_time_s"])
    assert late["end_frame"] == printed["keyframes"][0]["take_frame"] and late["lag_s"] == pytest.approx(0.5, abs=TOLERANCE_S)


def test_late_then_on_the_beat_then_later_again_is_two_findings(waves):
    reference = waves[1]
    take = retimed(delayed(reference, 0.5), [0.0, 3.5, 4.5], [0.0, 3.5, 4.0])  # 0.5 s late, then 0.5 s more from 3 s
    first, second = sorted(timing(motionscope.compare(reference, take)), key=lambda finding: finding.time_s)
    assert first.time_s == 0.0 and abs(first.value - 0.5) <= TOLERANCE_S
    assert second.direction == "late" and abs(second.value - 0.5) <= TOLERANCE_S and abs(second.lag_s - 1.0) <= TOLERANCE_S
    assert first.end_time_s < 3.5 and 3.0 <= second.time_s < 4.5
    assert second.sentence.endswith(f", {second.lag_s:.1f} s late in all")


def test_after_the_last_keyframe_the_reference_end_is_the_landmark(data_dir):
    reference = motionscope.load(data_dir / RAISE)  # arms held up at 2.0 s (its one keyframe), then lowered
    (keyframe,) = motionscope.compare(reference, reference).keyframes
    start = keyframe.reference_time_s + 0.3
    take = retimed(reference, [0.0, start, start + 1.4 * 0.8], [0.0, start, start + 0.8])  # the way down 1.4x slower
    result = motionscope.compare(reference, take)
    (late,) = timing(result)
    assert late.direction == "late" and abs(late.value - 0.4 * 0.8) <= TOLERANCE_S
    assert late.keyframe is None and late.time_s == pytest.approx(result.keyframes[0].take_time_s)
    assert abs(late.end_time_s - take.duration_s) <= TOLERANCE_S
    assert late.sentence == f"0:{late.time_s:04.1f}-0:{late.end_time_s:04.1f}: {late.value:.1f} s late on the way down"


def test_a_hold_held_longer_is_on_time_reaching_it_and_late_leaving_it(waves):
    """The same pose held 0.6 s by the instructor and 1.1 s by the learner, at 2 s into a real
    take: the learner reaches it on time and leaves it 0.5 s late (``held_on_arrival``), the way
    a teacher says it, not late somewhere inside the hold."""
    take = waves[1]
    at, held, longer = 2.0, 0.6, 0.5
    reference = retimed(take, [0.0, at, at + held], [0.0, at, at])
    learner = retimed(take, [0.0, at, at + held + longer], [0.0, at, at])
    result = motionscope.compare(reference, learner)
    for match in result.keyframes:
        expected = 0.0 if match.reference_time_s <= at + held else longer
        assert abs(match.lag_s - expected) <= TOLERANCE_S, (match.label, match.reference_time_s, match.lag_s)
    (late,) = timing(result)
    assert late.direction == "late" and abs(late.value - longer) <= TOLERANCE_S
    assert at - TOLERANCE_S <= late.time_s and late.end_time_s >= at + held + longer
