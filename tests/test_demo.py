"""The demo routine against its own ground truth, measured from the motion's positions."""

from __future__ import annotations

import numpy as np
import pytest

import motionscope
from motionscope.demo import routine, write_demo
from motionscope.roles import ROLE_NAMES

# Mirror in the body's midplane: the demo stands on the origin, its left toward +X (canonical).
MIRROR = np.array([-1.0, 1.0, 1.0])


@pytest.fixture(scope="module")
def demo():
    return routine()


def pose_speed(motion) -> np.ndarray:
    """``(F,)`` m/s, every joint's central-difference velocity taken together."""
    positions = motion.positions.reshape(motion.frames, -1)
    speed = np.zeros(motion.frames)
    speed[1:-1] = np.linalg.norm(positions[2:] - positions[:-2], axis=1) * motion.fps / 2
    return speed


def hand_speed(motion, frames: slice) -> np.ndarray:
    """Both wrists' forward-difference speeds (m/s) over ``frames``, ``(n - 1, 2)``."""
    hands = np.stack([motion.position("left_wrist"), motion.position("right_wrist")], axis=1)
    return np.linalg.norm(np.diff(hands[frames], axis=0), axis=-1) * motion.fps


def mirror_gap(motion) -> np.ndarray:
    """``(F,)`` metres between the right wrist and the left wrist mirrored in the body's midplane."""
    right = motion.position("right_wrist")
    left = motion.position("left_wrist") * MIRROR
    return np.linalg.norm(right - left, axis=1)


def test_the_body_is_a_170cm_humanoid_with_every_role_y_up_and_cm(demo):
    motion, _ = demo
    assert set(motion.roles) == set(ROLE_NAMES)
    assert (motion.source.up_axis.value, motion.source.up_axis.how) == ("+Y", "inferred")
    assert (motion.source.units.value, motion.source.units.how) == ("cm", "inferred")
    assert 1.6 <= motion.height_m <= 1.8
    assert motion.source.format == "demo" and motion.source.fps.how == "given"
    assert motion.fps == 30.0 and 20.0 <= motion.duration_s <= 40.0


def test_holds_and_movements_tile_the_motion(demo):
    motion, truth = demo
    assert len(truth.holds) == len(truth.movements) + 1
    assert truth.holds[0].start == 0 and truth.holds[-1].stop == motion.frames
    for before, movement, after in zip(truth.holds, truth.movements, truth.holds[1:]):
        assert before.stop == movement.start < movement.peak < movement.stop == after.start
    assert all(h.start <= f < h.stop for h, f in zip(truth.holds, truth.static_frames))
    assert truth.action_frames == tuple(m.peak for m in truth.movements)


def test_hands_are_still_in_holds_and_move_between_them(demo):
    motion, truth = demo
    for hold in truth.holds:
        assert hand_speed(motion, slice(hold.start, hold.stop)).max() < 1e-3, hold
    for movement in truth.movements:
        assert hand_speed(motion, slice(movement.start, movement.stop)).max() > 0.3, movement


def test_hands_are_highest_and_above_the_head_when_held_overhead(demo):
    motion, truth = demo
    crown = motion.positions[:, motion.skeleton.index("Head_end"), 2]
    overhead = [k for k, hold in enumerate(truth.holds) if hold.pose.startswith("overhead")]
    assert len(overhead) == 7
    for k in overhead:
        hold = truth.holds[k]
        for role in ("left_wrist", "right_wrist"):
            height = motion.position(role)[:, 2]
            assert height[hold.frame] > crown[hold.frame] + 0.05
            if hold.pose == "overhead":  # the arm straight up from the shoulder
                shoulder = motion.position(role.replace("wrist", "shoulder"))[hold.frame]
                reach = np.linalg.norm(motion.position(role)[hold.frame] - shoulder)
                assert height[hold.frame] - shoulder[2] > 0.98 * reach
            for movement in (truth.movements[k - 1], truth.movements[k]):
                if movement.name in ("raise_arms", "lower_arms"):
                    span = height[movement.start - 1 : movement.stop + 1]
                    assert height[hold.frame] == pytest.approx(span.max(), abs=1e-9)


def test_action_frames_are_where_the_pose_moves_fastest(demo):
    motion, truth = demo
    speed = pose_speed(motion)
    for movement in truth.movements:
        fastest = movement.start + int(np.argmax(speed[movement.start : movement.stop]))
        assert abs(fastest - movement.peak) <= 1, movement


def test_only_the_second_stretch_is_lopsided(demo):
    motion, truth = demo
    assert truth.asymmetric_repetitions == (("stretch", 1),)
    gap = mirror_gap(motion)
    height_gap = np.abs(motion.position("right_wrist")[:, 2] - motion.position("left_wrist")[:, 2])
    for movement in truth.movements:
        frames = slice(movement.start - 1, movement.stop + 1)
        if movement.asymmetric:
            assert height_gap[movement.peak] > 0.15, movement
        elif movement.side is None:
            assert gap[frames].max() < 1e-3, movement
    lopsided = [m for m in truth.movements if m.asymmetric]
    assert [m.name for m in lopsided] == ["raise_arms", "lower_arms"]
    assert gap[lopsided[0].stop : lopsided[1].start].min() > 0.1  # the hold between is lopsided too


def test_a_bend_to_the_right_mirrors_the_bend_to_the_left(demo):
    motion, truth = demo
    to_left = [m for m in truth.movements if m.side == "left"]
    to_right = [m for m in truth.movements if m.side == "right"]
    assert [m.name for m in to_left] == ["bend_left", "straighten"]
    assert [m.name for m in to_right] == ["bend_right", "straighten"]
    left, right = motion.position("left_wrist"), motion.position("right_wrist")
    for leftward, rightward in zip(to_left, to_right):
        np.testing.assert_allclose(
            right[rightward.start : rightward.stop], left[leftward.start : leftward.stop] * MIRROR, atol=1e-9
        )
        assert right[leftward.peak, 2] - left[leftward.peak, 2] > 0.05  # bending left lowers the left hand


def test_the_written_bvh_reads_back_as_the_same_motion(demo, tmp_path):
    motion, _ = demo
    path = write_demo(tmp_path / "out").bvh
    assert path == tmp_path / "out" / "demo.bvh"
    loaded = motionscope.load(path)
    assert (loaded.source.up_axis.value, loaded.source.up_axis.how) == ("+Y", "inferred")
    assert (loaded.source.units.value, loaded.source.units.how) == ("cm", "inferred")
    assert loaded.joint_names == motion.joint_names
    assert loaded.fps == pytest.approx(motion.fps, rel=1e-12)
    np.testing.assert_allclose(loaded.positions, motion.positions, rtol=0, atol=1e-9)


def test_the_routine_is_deterministic(demo):
    motion, truth = demo
    again, again_truth = routine()
    assert np.array_equal(again.channel_values, motion.channel_values)
    assert np.array_equal(again.positions, motion.positions)
    assert again_truth == truth


def test_the_timeline_in_seconds_does_not_depend_on_fps(demo):
    motion, truth = demo
    fast, fast_truth = routine(fps=60.0)
    assert fast.duration_s == pytest.approx(motion.duration_s, abs=2 / motion.fps)
    for slow_move, fast_move in zip(truth.movements, fast_truth.movements, strict=True):
        assert fast_move.peak / 60.0 == pytest.approx(slow_move.peak / 30.0, abs=1 / 60.0)


def test_fps_must_be_positive():
    with pytest.raises(ValueError, match="fps"):
        routine(fps=0.0)


def test_write_demo_builds_the_take_once_and_writes_everything_the_cli_shows(tmp_path, monkeypatch):
    """The CLI's demo is ``write_demo``: the routine assembled once and the learner's take once
    (no other build, no reload of a BVH written), the BVH, the five figures and the viewer
    written from the routine, then the learner's BVH, its comparison and its page."""
    import importlib

    from typer.testing import CliRunner

    import motionscope.demo as demo_module
    from motionscope.cli import app

    load_module = importlib.import_module("motionscope.io.load")  # the module: io exports its load()
    built = []

    def counted(assemble):
        def run(*args, **kwargs):
            built.append(assemble.__module__)
            return assemble(*args, **kwargs)

        return run

    monkeypatch.setattr(demo_module, "assemble", counted(demo_module.assemble))
    monkeypatch.setattr(load_module, "assemble", counted(load_module.assemble))
    result = CliRunner().invoke(app, ["demo", "-o", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert built == ["motionscope.assemble"] * 2
    names = ["demo.bvh", *(f"demo-{kind}.png" for kind in ("directions", "facing", "frontal", "angles", "keyframes")), "demo.html",
             "learner.bvh", "learner-compare.json", "learner-compare.html"]
    assert [line for line in result.stdout.splitlines() if line.startswith("wrote ")] == [f"wrote {tmp_path / n}" for n in names]
    files = write_demo(tmp_path / "again")
    assert [p.name for p in files.paths] == names and all(p.stat().st_size > 1000 for p in files.paths)
    assert files.motion.source.path == str(files.bvh)


def test_the_learners_take_has_its_three_differences_and_compare_finds_them():
    """``learner_routine``: the left arm 30 deg low at the first side swing, the third stretch's
    raise 0.5 s late, the bend to the left held 0.2 s instead of 0.6 s; compare says each."""
    from motionscope.demo import LEARNER, LEARNER_LATE_S, LEARNER_LOWER_DEG, LEARNER_SHORT_HOLD_S, learner_routine

    reference, truth = routine()
    learner, learned = learner_routine()
    fps = reference.fps
    assert learner.n_frames - reference.n_frames == round((LEARNER_LATE_S - (0.6 - LEARNER_SHORT_HOLD_S)) * fps)
    comparison = motionscope.compare(reference, learner)
    held_low = learned.holds[LEARNER["lower_arm"] + 1]  # the hold after the swing out
    lower = [f for f in comparison.findings if f.part == "left upper arm" and f.direction == "lower"]
    assert lower, [f.sentence for f in comparison.findings]
    assert learned.movements[LEARNER["lower_arm"]].start <= lower[0].frame < held_low.stop
    assert lower[0].value == pytest.approx(LEARNER_LOWER_DEG, abs=3)
    timing = [f for f in comparison.findings if f.quantity == "timing"]
    late = [f for f in timing if f.direction == "late"]
    started = learned.movements[LEARNER["late"]].start
    assert any(f.frame <= started <= f.end_frame and f.value == pytest.approx(LEARNER_LATE_S, abs=0.15) for f in late), timing
    short = learned.holds[LEARNER["short_hold"] + 1]
    early = [f for f in timing if f.direction == "early"]
    assert any(f.frame <= short.frame <= f.end_frame for f in early), timing
    assert truth.movements[LEARNER["late"]].start + round(LEARNER_LATE_S * fps) == started
