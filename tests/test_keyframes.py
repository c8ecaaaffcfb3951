"""Keyframes by the paper's rules and by ours (Hirao & Saitoh, sec. 3; Xiao et al. 2006), against motions whose
static and action states are known by construction, and on every real recording.

Scoring (``keyframes/evaluate.py``): a found frame matches a true one within
``TOLERANCE_S`` (one to one); precision, recall and F1 follow. The demo's true static frames
are its holds' middles (``Hold.frame``, the convention both methods follow by default), its
true action frames the movements' peaks.
"""

from __future__ import annotations

import dataclasses
import json
import re

import numpy as np
import pytest
from scipy.signal import find_peaks

import motionscope
from motionscope.demo import routine
from motionscope.features.angles import bone_angles
from motionscope.keyframes.evaluate import boundary_recall, match_events
from motionscope.keyframes.paper import paper_keyframes, sign_changes
from motionscope.keyframes.robust import robust_keyframes
from motionscope.synthetic import (
    ARMS_DOWN, ARMS_OUT, cone_take, constant_speed_take, held, mirrored, scripted, standing_body,
)
from tests.test_angles import jittered
from tests.test_corpus import recordings

TOLERANCE_S = 0.1
METHODS = {"paper": paper_keyframes, "robust": robust_keyframes}


def f1(found, truth, fps: float) -> float:
    """F1 of ``found`` frames against ``truth`` within ``TOLERANCE_S``."""
    return match_events(found, truth, round(TOLERANCE_S * fps))["f1"]


# --- synthetic takes (motionscope.synthetic) ------------------------------------------

def inside(frames: np.ndarray, start: int, stop: int) -> np.ndarray:
    return frames[(frames >= start) & (frames < stop)]


# --- the demo ----------------------------------------------------------------------------

@pytest.fixture(scope="module")
def demos():
    return {fps: routine(fps=fps) for fps in (30, 120)}


# Measured (static F1, action F1), jitter seed 0:
#                      30 fps clean   30 fps jitter   120 fps clean   120 fps jitter
#   paper              1.00 / 0.00    0.92 / 0.16     1.00 / 0.00     0.25 / 0.13
#   robust             1.00 / 1.00    1.00 / 1.00     1.00 / 1.00     1.00 / 1.00
# The paper's action state, the maximum acceleration, falls near a movement's start or end
# (a minimum-jerk movement accelerates hardest at 21 % and 79 % of it), never at its peak;
# without smoothing, jitter at 120 fps floods it with sign changes.
@pytest.mark.parametrize("fps", [30, 120])
@pytest.mark.parametrize("noisy", [False, True])
def test_demo_robust_finds_holds_and_peaks_and_beats_paper(demos, fps, noisy):
    motion, truth = demos[fps]
    motion = jittered(motion) if noisy else motion
    scores = {}
    for name, method in METHODS.items():
        found = method(motion)
        scores[name] = (
            f1(found.static, truth.static_frames, fps), f1(found.action, truth.action_frames, fps)
        )
    assert scores["robust"][0] >= 0.95 and scores["robust"][1] >= 0.95, scores
    assert scores["robust"][0] >= scores["paper"][0], scores
    assert scores["robust"][1] > scores["paper"][1] + 0.5, scores


# Measured robust (static F1, action F1) with jitter: half speed 0.95 / 1.00 (the first hold,
# which starts the take, is placed 0.15 s late: the slow raise after it lingers under the
# threshold), double speed 1.00 / 1.00.
@pytest.mark.parametrize(("fps", "played_at"), [(120, 60.0), (30, 60.0)])
def test_slow_and_fast_performers_need_no_new_thresholds(fps, played_at):
    """The demo played at half speed (120 fps frames at 60 fps) and at double (30 at 60)."""
    motion, truth = routine(fps=fps)
    found = robust_keyframes(jittered(dataclasses.replace(motion, fps=played_at)))
    assert f1(found.static, truth.static_frames, played_at) >= 0.9
    assert f1(found.action, truth.action_frames, played_at) >= 0.95


def test_holds_as_start_end_pairs(demos):
    motion, truth = demos[30]
    found = robust_keyframes(jittered(motion), pair_s=0.4)
    static = found.static
    assert len(static) == 2 * len(truth.holds)
    for hold, (first, last) in zip(truth.holds, static.reshape(-1, 2)):
        assert first <= hold.frame <= last
        assert hold.start - 0.2 * motion.fps <= first and last <= hold.stop - 1 + 0.2 * motion.fps
    assert f1(found.action, truth.action_frames, motion.fps) == 1.0
    assert found.parameters["pair_s"] == 0.4


# --- the paper's failure cases -----------------------------------------------------------

@pytest.mark.parametrize("fps", [30, 120])
@pytest.mark.parametrize("noisy", [False, True])
def test_cone_circling_is_not_a_pause(fps, noisy):
    """The right arm circles at a constant angle to the trunk: its bone angles stand still.
    The paper's unrefined candidates fall inside the circling, its refined ones and ours not."""
    take = cone_take(fps, arm="right")
    motion = jittered(take.motion) if noisy else take.motion
    start, stop = take.circling
    assert len(inside(paper_keyframes(motion, refine=False).static, start, stop))
    assert not len(inside(paper_keyframes(motion).static, start, stop))
    robust = robust_keyframes(motion)
    assert not len(inside(robust.static, start, stop))
    assert f1(robust.static, take.static, fps) == 1.0  # measured 1.00


def test_cone_circling_with_the_left_arm_needs_both_hands():
    """The paper refines with the right hand only, so a left arm circling slips through."""
    take = cone_take(30, arm="left")
    motion, (start, stop) = take.motion, take.circling
    assert len(inside(paper_keyframes(motion).static, start, stop))
    assert not len(inside(robust_keyframes(motion).static, start, stop))


@pytest.mark.parametrize("fps", [30, 120])
@pytest.mark.parametrize("noisy", [False, True])
def test_constant_speed_action_is_the_middle(fps, noisy):
    take = constant_speed_take(fps)
    motion = jittered(take.motion) if noisy else take.motion
    (middle,) = take.action
    robust, paper = robust_keyframes(motion), paper_keyframes(motion)
    assert f1(robust.static, take.static, fps) == 1.0
    assert len(robust.action) == 1 and abs(robust.action[0] - middle) <= TOLERANCE_S * fps
    # maximum acceleration is where the speed jumps, at either end of the movement (at 120 fps
    # with jitter the paper loses the holds to hand-speed noise, so it has no movement at all)
    assert not np.any(np.abs(paper.action - middle) <= 0.5 * fps)


@pytest.mark.parametrize("fps", [30, 120])
def test_a_turn_without_a_pause_is_a_static_state(fps):
    """Both arms swing out and back without stopping, the right 0.15 s behind the left, so
    the pose never stands still; each turn is a static state, midway between the arms'."""
    period_s, lag_s, seconds = 2.0, 0.15, 6.0
    t = np.arange(round(seconds * fps)) / fps

    def swing(time):
        out = (1 - np.cos(2 * np.pi * time / period_s)) / 2
        return ARMS_DOWN + out[:, None] * (ARMS_OUT - ARMS_DOWN)

    motion = jittered(standing_body(fps, swing(t), mirrored(swing(t - lag_s))))
    turns = (np.arange(1, 6) * period_s / 2 + lag_s / 2) * fps
    found = robust_keyframes(motion)
    away_from_ends = inside(found.static, round(0.5 * fps), len(t) - round(0.5 * fps))
    assert f1(away_from_ends, np.rint(turns), fps) == 1.0
    assert f1(found.action, np.rint(turns[:-1] + period_s / 4 * fps), fps) == 1.0


# --- real data ---------------------------------------------------------------------------

def raise_tops(motion, path) -> np.ndarray:
    """Frames where a raised hand (both for ``raise-up-both-hands``) is highest: peaks of its
    wrist's height at least 0.1 m above the lower of the valleys either side."""
    which = re.search(r"raise-up-(\w+?)-hands?_", path.name).group(1)
    sides = ("left", "right") if which == "both" else (which,)
    return np.concatenate([
        find_peaks(motion.position(f"{side}_wrist")[:, 2], prominence=0.1)[0] for side in sides
    ])


# Measured over the 42 takes (56 tops): robust 0.50, paper 0.41. Many tops are the overshoot
# as the arm arrives at the start of a long hold overhead, whose static state is its middle;
# with holds as start/end pairs (pair_s=0.4) robust finds 0.84 (paper 0.75).
def test_bandai_raise_tops_are_static(data_dir):
    paths = sorted((data_dir / "bvh/bandai-2").glob("dataset-2_raise-up-*_*.bvh"))
    assert len(paths) == 42
    hits, total = {name: 0 for name in METHODS}, 0
    for path in paths:
        motion = motionscope.load(path)
        tops = raise_tops(motion, path)
        total += len(tops)
        for name, method in METHODS.items():
            found = boundary_recall(method(motion).static, tops, round(0.2 * motion.fps))
            hits[name] += len(tops) * found
    recall = {name: hit / total for name, hit in hits.items()}
    assert total == 56
    assert recall["robust"] >= 0.48 and recall["robust"] >= recall["paper"], recall


def check(found, motion) -> None:
    """What every result promises: frames inside the take, one action between each two
    consecutive pauses at most, and parameters that survive JSON."""
    assert found.n_frames == motion.frames and found.fps == motion.fps
    static, action = found.static, found.action
    assert np.all(np.diff(static) > 0)
    assert len(action) < max(len(static), 1)
    assert all(((static > frame).any() and (static < frame).any()) for frame in action)
    assert np.isfinite(found.scores).all()
    json.dumps(found.as_dict(), allow_nan=False)


# Measured robust static states per second on the five CMU exercise takes: 0.80 to 1.22
# (paper 0.52 to 0.85); over all 308 recordings the median is 0.63 (waving: up to 4.7).
def test_every_recording_gives_keyframes(data_dir):
    for path, options in recordings(data_dir):
        motion = motionscope.load(path, **options)
        for method in METHODS.values():
            check(method(motion), motion)
        if "cmu_exercise" in str(path):
            assert 0.5 <= len(robust_keyframes(motion).static) / motion.duration_s <= 1.5, path.name


# --- results ------------------------------------------------------------------------------

@pytest.mark.parametrize("name", METHODS)
def test_deterministic_and_every_parameter_recorded(demos, name):
    motion = jittered(demos[30][0])
    first, second = METHODS[name](motion), METHODS[name](motion)
    assert np.array_equal(first.frames, second.frames) and first.kinds == second.kinds
    assert np.array_equal(first.scores, second.scores) and first.parameters == second.parameters
    keywords = METHODS[name].__kwdefaults__
    assert set(keywords) <= set(first.parameters)
    assert first.parameters["smoothing"]["method"] == ("none" if name == "paper" else "butterworth")
    assert json.loads(json.dumps(first.parameters)) == first.parameters


def test_scores_are_pause_lengths_and_pose_distances(demos):
    motion, truth = demos[30]
    robust = robust_keyframes(motion)
    is_static = np.array([kind == "static" for kind in robust.kinds])
    hold_s = np.array([(hold.stop - hold.start) / motion.fps for hold in truth.holds])
    # a pause is its hold and the slow tails of the movements either side (measured +0.07 to
    # +0.33 s)
    pause_s = robust.scores[is_static]
    assert np.all(pause_s >= hold_s) and np.all(pause_s <= hold_s + 0.4)
    # halfway in pose between the holds either side, to within a frame's step (measured 2.0)
    angles = bone_angles(motion)[1]
    halfway = [
        np.linalg.norm(angles[after.frame] - angles[before.frame]) / 2
        for before, after in zip(truth.holds[:-1], truth.holds[1:])
    ]
    assert np.allclose(robust.scores[~is_static], halfway, atol=3.0)
    paper = paper_keyframes(motion)
    assert np.all(paper.scores[[kind == "action" for kind in paper.kinds]] > 100)  # deg/s^2


def test_sign_changes_mark_the_frame_nearer_zero():
    velocity = np.array([[3.0, -1.0], [1.0, -2.0], [-2.0, 0.5], [-1.0, 0.0], [2.0, 0.0]])
    assert sign_changes(velocity).tolist() == [
        [False, False], [True, False], [False, True], [True, False], [False, False],
    ]


@pytest.mark.parametrize("fps", [30, 120])
def test_standing_still_with_jitter_is_one_pause(fps):
    motion = scripted("standing", fps, [held(ARMS_DOWN, 5.0)]).motion
    for seed in range(5):
        found = robust_keyframes(jittered(motion, seed))
        assert len(found.static) == 1 and abs(found.static[0] - 2.5 * fps) <= TOLERANCE_S * fps
        assert not len(found.action)


@pytest.mark.parametrize("name", METHODS)
def test_degenerate_takes(demos, name):
    motion, truth = demos[30]
    method = METHODS[name]

    def frames(selection):
        return dataclasses.replace(
            motion,
            positions=motion.positions[selection],
            channel_values=motion.channel_values[selection],
        )

    one = method(frames(slice(0, 1)))  # a single frame: one pause
    assert one.static.tolist() == [0] and not len(one.action)
    still = method(frames(slice(0, truth.holds[0].stop)))  # the first hold alone
    assert still.static.tolist() == [truth.holds[0].frame] and not len(still.action)
    peak = truth.movements[0].peak
    moving = frames(slice(peak - 5, peak + 5))  # shorter than the filter, never slowing down
    short = method(moving)
    assert short.parameters["smoothing"]["method"] == "none"
    assert not len(short.frames)
    check(short, moving)


# --- notes, units and the command's summary -----------------------------------------------

BYEBYE = "bvh/bandai-1/dataset-1_byebye_angry_001.bvh"  # 55 frames, the right hand never still
HDM05 = "asf_amc/hdm05"


def hdm05(data_dir, take: str):
    """An HDM05 clip with its performer's skeleton (``HDM_bd.asf`` for ``HDM_bd_...``)."""
    folder = data_dir / HDM05
    return motionscope.load(folder / f"{take}.amc", skeleton=folder / f"{take[:6]}.asf")


def test_paper_says_why_it_found_nothing(data_dir):
    motion = motionscope.load(data_dir / BYEBYE)
    found = paper_keyframes(motion)
    assert not len(found.frames) and len(found.notes) == 1
    note = found.notes[0]
    assert note.startswith("no static state: the right-hand refinement rejected each of the 49 candidate frames")
    assert "refine=False keeps them" in note and "no action state either" in note
    unrefined = paper_keyframes(motion, refine=False)  # the candidates exist: 49 of 55 frames, one pause
    assert len(unrefined.static) == 1 and unrefined.notes[0].startswith("one pause only")
    clip = hdm05(data_dir, "HDM_dg_jogLeftCircle4StepsRstart_008_120")  # 203 frames, jogging
    for method in (paper_keyframes, robust_keyframes):
        found = method(clip)
        assert not len(found.frames) and found.notes[0].startswith("no static state: ")
    assert "the motion level never fell below still = 0.1" in robust_keyframes(clip).notes[0]


def test_notes_on_one_pause_and_an_unsmoothed_take(demos):
    motion, truth = demos[30]
    assert paper_keyframes(motion).notes == () == robust_keyframes(motion).notes
    hold = truth.holds[0]
    first_hold = dataclasses.replace(
        motion, positions=motion.positions[: hold.stop], channel_values=motion.channel_values[: hold.stop]
    )
    assert robust_keyframes(first_hold).notes == ("one pause only, so no action state (an action state lies between two pauses)",)
    peak = truth.movements[0].peak
    moving = dataclasses.replace(
        motion, positions=motion.positions[peak - 5 : peak + 5], channel_values=motion.channel_values[peak - 5 : peak + 5]
    )
    notes = robust_keyframes(moving).notes
    assert notes[0] == "the take's 10 frames are too few for the butterworth filter, so the bone angles were not smoothed"
    assert notes[1].startswith("no static state: ")


def test_score_units(demos):
    motion, _ = demos[30]
    for method, action_unit in ((paper_keyframes, "deg/s^2"), (robust_keyframes, "deg")):
        found = method(motion)
        assert found.score_units == tuple({"static": "s", "action": action_unit}[kind] for kind in found.kinds)


def test_keyframes_command_says_why_and_counts_in_words(data_dir, tmp_path):
    from tests.test_cli import run

    result = run("keyframes", data_dir / BYEBYE, "--method", "paper")
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert lines[0] == "0 keyframes (0 static, 0 action) in 55 frames; one segment, the whole take (fewer than 2 static states)"
    assert lines[1] == "note: " + paper_keyframes(motionscope.load(data_dir / BYEBYE)).notes[0]
    found = json.loads(run("keyframes", data_dir / BYEBYE, "--method", "paper", "--json").stdout)
    assert found["notes"] == [lines[1].removeprefix("note: ")] and found["score_units"] == []
    folder = data_dir / HDM05
    clip = folder / "HDM_bd_depositFloorR_002_120.amc"  # robust: 2 static states, 1 action
    out = tmp_path / "keys.csv"
    summary = run("keyframes", clip, "--skeleton", folder / "HDM_bd.asf", "-o", out).stdout
    assert summary.splitlines()[-1] == "3 keyframes (2 static, 1 action) in 370 frames; 1 segment between static states"
    rows = [row.split(",") for row in out.read_text().splitlines()]
    assert rows[0] == ["frame", "time_s", "kind", "score", "score_unit"]
    assert [(kind, unit) for _, _, kind, _, unit in rows[1:]] == [("static", "s"), ("action", "deg"), ("static", "s")]
