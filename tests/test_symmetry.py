"""Symmetry measures (Hirao & Saitoh, sec. 2.2): known geometry on the demo, invariance to where the body
stands and faces, mirror images, and one-handed against two-handed arm motions in Bandai 2."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

import motionscope
from motionscope.assemble import assemble
from motionscope.demo import routine
from motionscope.errors import OptionError
from motionscope.features.symmetry import (
    MIN_LAG_CORRELATION,
    FrontalPlane,
    frontal_plane,
    symmetry_index,
    symmetry_summary,
    timing_lag,
)
from motionscope.raw import RawMotion
from motionscope.motion import Decided, Motion
from motionscope.skeleton import Skeleton
from motionscope.transform import move_rigidly

MIRROR_Y = np.array([1.0, -1.0, 1.0])
MEASURES = {
    "mean_height_diff_m", "mean_abs_height_diff_m", "mean_abs_height_diff_rel",
    "mean_mirror_distance_m", "mean_mirror_distance_rel", "symmetry_index", "lag_s",
    "lag_correlation", "lag_note",
}
REAL_TAKES = ("bvh/cmu/01_01.bvh", "bvh/bandai-2/dataset-2_wave-both-hands_normal_001.bvh")
ONE_HANDED = ("left-hand", "right-hand")


@pytest.fixture(scope="module")
def demo():
    return routine()


@pytest.fixture(scope="module")
def demo_plane(demo):
    return frontal_plane(demo[0])


def rebuilt(motion: Motion, values: np.ndarray, skeleton: Skeleton | None = None, roles=None) -> Motion:
    """``motion`` with other channels (and skeleton, roles), its up axis and units kept."""
    raw = RawMotion(skeleton or motion.skeleton, values, Decided(motion.fps, "given"), None, "bvh")
    return assemble(raw, up=motion.source.up_axis.value, units=motion.source.metres_per_unit, roles=roles)


def mirrored(motion: Motion) -> Motion:
    """The mirror image of a BVH motion through a vertical plane, its left and right roles swapped.

    The source axis that becomes canonical Y is negated in every offset and root translation;
    a reflection keeps rotations about that axis and reverses those about the other two, in
    any Euler order (``M R_a M = R_a`` for the reflected axis ``a``, ``R_b^T`` for the others).
    """
    axis = "XYZ"[int(np.flatnonzero(motion.to_canonical[1])[0])]
    body = motion.skeleton
    signs = [-1.0 if (c[0] == axis) == c.endswith("position") else 1.0 for chans in body.channels for c in chans]
    flip = np.where(np.array(list("XYZ")) == axis, -1.0, 1.0)
    image = Skeleton(body.names, body.parents, body.offsets * flip, body.channels, body.end_sites, body.rotation_orders)
    return rebuilt(motion, motion.channel_values * signs, image, {swapped(r): motion.roles[r] for r in motion.roles})


def swapped(role: str) -> str:
    """``left_wrist`` <-> ``right_wrist`` and so on; trunk roles unchanged."""
    side, _, part = role.partition("_")
    other = {"left": "right", "right": "left"}
    return f"{other[side]}_{part}" if side in other else role


def repetitions(truth) -> dict[tuple[str, int], tuple[int, int, bool]]:
    """(exercise, repetition) -> (start, end exclusive, one-sided by design)."""
    reps: dict[tuple[str, int], tuple[int, int, bool]] = {}
    for m in truth.movements:
        start, end, sided = reps.get((m.exercise, m.repetition), (m.start, m.stop, False))
        reps[m.exercise, m.repetition] = (min(start, m.start), max(end, m.stop), sided or m.side is not None)
    return reps


# Known geometry on the demo -----------------------------------------------------------------


def test_symmetric_movements_have_no_height_difference_or_mirror_distance(demo, demo_plane):
    _, truth = demo
    symmetric = [m for m in truth.movements if not m.asymmetric and m.side is None]
    assert len(symmetric) >= 10
    for m in symmetric:
        frames = slice(m.start, m.stop)
        assert np.abs(demo_plane.height_difference_m[frames]).max() < 1e-9
        assert demo_plane.mirror_distance_m[frames].max() < 1e-9
        assert symmetry_index(demo_plane, frames) == pytest.approx(1.0, abs=1e-12)
    assert demo_plane.arm_length_m == pytest.approx(0.56)  # upper arm 30 cm + forearm 26 cm


def test_the_lopsided_stretch_is_asymmetric_by_the_demos_own_numbers(demo, demo_plane):
    # The left arm stops 45 degrees short: the right hand is 21 cm higher mid-movement, 16 cm
    # in the hold (the demo's docstring; 0.56 m * (1 - cos 45 deg) = 0.164 m with a vertical arm).
    _, truth = demo
    lopsided = [m for m in truth.movements if m.asymmetric]
    assert lopsided
    for m in lopsided:
        assert demo_plane.height_difference_m[m.peak] == pytest.approx(0.21, abs=0.01)
        assert demo_plane.mirror_distance_rel[m.peak] > 0.35
    hold = next(h for h in truth.holds if h.pose == "overhead_left_short")
    assert demo_plane.height_difference_m[hold.frame] == pytest.approx(0.164, abs=0.005)


def test_per_repetition_the_lopsided_one_is_the_least_symmetric(demo):
    motion, truth = demo
    reps = repetitions(truth)
    summary = symmetry_summary(motion, [(start, end) for start, end, _ in reps.values()])
    by_rep = dict(zip(reps, summary["segments"]))
    assert [(s["start"], s["end"]) for s in by_rep.values()] == [(a, b) for a, b, _ in reps.values()]
    (worst,) = truth.asymmetric_repetitions
    symmetric = [k for k, (_, _, sided) in reps.items() if not sided and k != worst]
    assert len(symmetric) == 4
    for key in symmetric:
        assert by_rep[key]["mean_mirror_distance_m"] < 1e-9 and by_rep[key]["symmetry_index"] > 1 - 1e-9
    assert by_rep[worst]["mean_mirror_distance_rel"] > 0.2 and by_rep[worst]["symmetry_index"] < 0.9
    # The side bends are one-sided by design: both hands go to one side, which the measures see.
    bends = [by_rep[k] for k, (_, _, sided) in reps.items() if sided]
    assert len(bends) == 2 and all(b["mean_mirror_distance_rel"] > 0.2 for b in bends)
    assert bends[0]["mean_height_diff_m"] == pytest.approx(-bends[1]["mean_height_diff_m"], abs=1e-9)


def test_a_delayed_left_arm_gives_its_lag_with_the_documented_sign(demo, demo_plane):
    motion, truth = demo
    first_stretch = slice(truth.holds[0].start, truth.holds[2].stop)
    for delay in (4, -7):  # frames the left arm runs late (negative: early)
        late = np.clip(np.arange(motion.frames) - delay, 0, motion.frames - 1)
        plane = FrontalPlane(demo_plane.right, demo_plane.left[late], demo_plane.arm_length_m)
        lag = timing_lag(plane, motion.fps, frames=first_stretch)
        assert lag.seconds == pytest.approx(delay / motion.fps) and lag.reason is None
        assert lag.correlation > 0.99
    assert timing_lag(demo_plane, motion.fps) == (0.0, pytest.approx(0.91, abs=0.01), None)


def delayed(plane: FrontalPlane, frames: int) -> FrontalPlane:
    """``plane`` with its left hand ``frames`` late (its first frame held)."""
    late = np.clip(np.arange(len(plane.left)) - frames, 0, len(plane.left) - 1)
    return FrontalPlane(plane.right, plane.left[late], plane.arm_length_m)


def test_a_lag_beyond_the_search_bound_is_undetermined_not_the_bound(demo, demo_plane):
    motion, truth = demo
    first_stretch = slice(truth.holds[0].start, truth.holds[2].stop)
    plane = delayed(demo_plane, 20)  # 0.67 s at 30 fps
    assert timing_lag(plane, motion.fps, frames=first_stretch).seconds == pytest.approx(20 / motion.fps)
    seconds, correlation, reason = timing_lag(plane, motion.fps, max_lag_s=0.3, frames=first_stretch)
    assert seconds is None and correlation < 0.99
    assert reason == "best shift +0.30 s is at the 0.3 s search bound"


def test_a_weak_fit_or_a_still_hand_leaves_the_lag_undetermined(demo, demo_plane):
    motion, _ = demo
    still = FrontalPlane(demo_plane.right, np.repeat(demo_plane.left[:1], motion.frames, axis=0),
                         demo_plane.arm_length_m)
    assert timing_lag(still, motion.fps) == (None, None, "a hand does not move")
    # The right hand against a left hand that moves differently: noise, whatever the best shift.
    rng = np.random.default_rng(9)
    noise = FrontalPlane(demo_plane.right, demo_plane.left + rng.normal(0, 0.3, demo_plane.left.shape),
                         demo_plane.arm_length_m)
    seconds, correlation, reason = timing_lag(noise, motion.fps)
    assert seconds is None and correlation < MIN_LAG_CORRELATION
    assert reason == f"weak fit (correlation {correlation:.2f} < 0.9)"


# Invariance and mirror images ---------------------------------------------------------------


@pytest.mark.parametrize("name", REAL_TAKES)
def test_back_to_hand_vectors_ignore_where_the_body_stands_and_faces(data_dir: Path, name: str):
    motion = motionscope.load(data_dir / name)
    t = motion.times
    turning = 0.7 + 2.5 * np.sin(t)  # radians, changing every frame
    walking = np.stack([3.0 * t, -1.0 + np.cos(t), 0.2 * np.sin(3 * t)], axis=1)  # metres
    for facing, yaw, shift in (("per_frame", turning, walking), ("global", 2.2, [4.0, -3.0, 0.5])):
        before = frontal_plane(motion, facing)
        after = frontal_plane(move_rigidly(motion, yaw, shift), facing)
        assert np.abs(after.right - before.right).max() < 1e-6
        assert np.abs(after.left - before.left).max() < 1e-6
        assert after.arm_length_m == pytest.approx(before.arm_length_m, abs=1e-9)


@pytest.fixture(scope="module")
def delayed_demo(demo):
    """The demo with its left arm's channels 5 frames late: a real motion with a known lag."""
    motion, _ = demo
    values = motion.channel_values.copy()
    body = motion.skeleton
    left_arm = [body.channel_column(body.index("LeftArm"), c) for c in body.channels[body.index("LeftArm")]]
    values[5:, left_arm] = values[:-5, left_arm]
    return rebuilt(motion, values)


@pytest.mark.parametrize("take", ["delayed demo", *REAL_TAKES, "bvh/bandai-2/dataset-2_raise-up-left-hand_normal_001.bvh"])
def test_a_mirror_image_swaps_the_hands_in_every_measure(data_dir: Path, delayed_demo, take: str):
    motion = delayed_demo if take == "delayed demo" else motionscope.load(data_dir / take)
    image = mirrored(motion)
    assert np.abs(image.positions - motion.positions * MIRROR_Y).max() < 1e-9  # a true mirror image
    plane, mirror = frontal_plane(motion), frontal_plane(image)
    assert np.abs(mirror.right - plane.left * MIRROR_Y).max() < 1e-9
    assert np.abs(mirror.left - plane.right * MIRROR_Y).max() < 1e-9
    np.testing.assert_allclose(mirror.height_difference_m, -plane.height_difference_m, atol=1e-9)
    np.testing.assert_allclose(mirror.mirror_distance_m, plane.mirror_distance_m, atol=1e-9)
    before, after = symmetry_summary(motion), symmetry_summary(image)
    assert after["mean_height_diff_m"] == pytest.approx(-before["mean_height_diff_m"], abs=1e-9)
    for key in MEASURES - {"mean_height_diff_m", "lag_s", "lag_note"}:
        assert after[key] == pytest.approx(before[key], abs=1e-9)
    swapped = {"+": "-", "-": "+"}
    assert after["lag_note"] == (before["lag_note"] and re.sub(r"[+-](?=\d)", lambda m: swapped[m[0]], before["lag_note"]))
    assert after["lag_s"] == (None if before["lag_s"] is None else -before["lag_s"])
    if take == "delayed demo":
        assert before["lag_s"] == pytest.approx(5 / motion.fps)


# The summary --------------------------------------------------------------------------------


def test_the_summary_is_json_with_the_documented_keys(demo):
    motion, truth = demo
    summary = json.loads(json.dumps(symmetry_summary(motion)))
    assert MEASURES <= set(summary) and summary["segments"] == []
    assert summary["arm_length_m"] == pytest.approx(0.56) and summary["facing"] == "per_frame"
    hold = truth.holds[1]
    (segment,) = symmetry_summary(motion, [(hold.start, hold.stop)], facing="global")["segments"]
    assert set(segment) == MEASURES | {"start", "end"} and (segment["start"], segment["end"]) == (hold.start, hold.stop)
    for bad in [(5, 5), (-1, 3), (0, motion.frames + 1)]:
        with pytest.raises(OptionError, match="end exclusive"):
            symmetry_summary(motion, [bad])


def test_a_single_frame_take_gives_a_result(demo):
    motion, _ = demo
    single = rebuilt(motion, motion.channel_values[:1])
    summary = symmetry_summary(single, [(0, 1)])
    for measures in (summary, summary["segments"][0]):
        assert measures["lag_s"] is None and measures["lag_note"] == "a hand does not move"
    assert summary["mean_mirror_distance_m"] < 1e-9 and summary["symmetry_index"] == pytest.approx(1.0)


# Real data: Bandai dataset 2 ----------------------------------------------------------------


@pytest.fixture(scope="module")
def bandai(data_dir: Path) -> dict[tuple[str, str, str, str], tuple[dict, FrontalPlane]]:
    """(action, hands, style, take) -> (summary, plane) for every raise-up and wave take."""
    takes = {}
    for path in sorted((data_dir / "bvh" / "bandai-2").glob("dataset-2_*-hand*_*_00[12].bvh")):
        _, content, style, take = path.stem.split("_")
        *words, side, hand = content.split("-")  # raise-up-both-hands, wave-left-hand, ...
        action, hands = "-".join(words), f"{side}-{hand}"
        motion = motionscope.load(path)
        takes[action, hands, style, take] = (symmetry_summary(motion), frontal_plane(motion))
    return takes


def test_both_hands_takes_are_more_symmetric_than_one_handed_ones_in_every_style(bandai):
    styles = sorted({style for _, _, style, _ in bandai})
    assert len(styles) == 7 and len(bandai) == 7 * 2 * 3 * 2
    for action in ("raise-up", "wave"):
        for style in styles:
            both = [bandai[action, "both-hands", style, t][0] for t in ("001", "002")]
            one = [bandai[action, h, style, t][0] for h in ONE_HANDED for t in ("001", "002")]
            worst_both = max(s["mean_mirror_distance_rel"] for s in both)
            best_one = min(s["mean_mirror_distance_rel"] for s in one)
            assert best_one > 3 * worst_both, (action, style, best_one, worst_both)
            assert min(s["symmetry_index"] for s in both) > max(s["symmetry_index"] for s in one)


def test_the_raised_hand_is_the_higher_one(bandai):
    for (action, hands, style, take), (_, plane) in bandai.items():
        if hands not in ONE_HANDED:
            continue
        top = np.maximum(plane.right[:, 2], plane.left[:, 2])
        raised = top > (top.min() + top.max()) / 2  # the upper half of the higher hand's range
        right_higher_by = plane.height_difference_rel[raised].mean()  # arm lengths
        if hands == "left-hand":
            assert right_higher_by < -0.5, (action, style, take, right_higher_by)
        else:
            assert right_higher_by > 0.5, (action, style, take, right_higher_by)


def test_the_lag_is_undetermined_in_one_handed_takes_and_found_in_two_handed_ones(bandai):
    at_bound = []
    for (action, hands, style, take), (summary, _) in bandai.items():
        if hands in ONE_HANDED:  # the other hand barely moves: its timing is noise
            assert summary["lag_s"] is None, (action, hands, style, take, summary["lag_correlation"])
            assert summary["lag_note"].startswith(("weak fit", "best shift")), summary["lag_note"]
            at_bound += [summary["lag_note"]] if "the 1 s search bound" in summary["lag_note"] else []
        else:  # in time to within one frame, with a close fit
            assert summary["lag_note"] is None and abs(summary["lag_s"]) <= 1 / 30 + 1e-6
            assert summary["lag_correlation"] > 0.95
    assert at_bound, "no one-handed take whose best shift is the 1 s bound"  # the +1.000 s once reported
    (summary, _) = bandai["wave", "right-hand", "elderly", "001"]
    assert summary["lag_note"] == "best shift +1.00 s is at the 1 s search bound"


def test_the_command_says_undetermined_and_why(data_dir: Path):
    from typer.testing import CliRunner

    from motionscope.cli import app

    take = data_dir / "bvh/bandai-2/dataset-2_wave-right-hand_elderly_001.bvh"
    result = CliRunner().invoke(app, ["symmetry", str(take)], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    assert "timing lag undetermined (best shift +1.00 s is at the 1 s search bound)" in " ".join(result.output.split())
    parts = CliRunner().invoke(app, ["symmetry", str(take), "--segments", "0:40,40:"], env={"COLUMNS": "200"})
    assert parts.exit_code == 0 and parts.output.count("undetermined (") == 3, parts.output
