"""motionscope.repetitions and ``compare --repetitions``: a real movement put into a take
several times, with still pauses between, is found each time, and nothing else is."""

from __future__ import annotations

import csv
import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

import motionscope
from motionscope.errors import OptionError
from motionscope.labels import labelled_spans, step_labels
from motionscope.motion import Motion
from tests.command import motionscope as run_cli
from tests.command import one_line_error

WAVE = "bvh/bandai-2/dataset-2_wave-both-hands_elderly_002.bvh"
WALK = "bvh/bandai-2/dataset-2_walk_normal_001.bvh"
TOLERANCE_S = 0.2
"""A repetition's start and end are found within this of where it was put."""


def still(motion: Motion, frame: int, seconds: float) -> Motion:
    """``seconds`` of ``motion``'s pose at ``frame``, held."""
    count = int(round(seconds * motion.fps))
    return dataclasses.replace(
        motion,
        positions=np.repeat(motion.positions[frame:frame + 1], count, axis=0),
        channel_values=np.repeat(motion.channel_values[frame:frame + 1], count, axis=0),
    )


def played(motion: Motion, slower: float = 1.0, fps: float | None = None) -> Motion:
    """``motion`` played ``slower`` times slower, sampled at ``fps`` (default its own):
    positions interpolated linearly in time, channels those of the nearest frame."""
    rate = motion.fps if fps is None else fps
    count = int(round(motion.duration_s * slower * rate)) + 1
    times = np.linspace(0.0, motion.n_frames - 1, count)
    frames = np.arange(motion.n_frames)
    flat = motion.positions.reshape(motion.n_frames, -1)
    positions = np.column_stack([np.interp(times, frames, flat[:, k]) for k in range(flat.shape[1])])
    return dataclasses.replace(
        motion,
        fps=rate,
        positions=positions.reshape(count, *motion.positions.shape[1:]),
        channel_values=motion.channel_values[np.rint(times).astype(int)],
    )


def routine(pieces: list[Motion], pause_s: float = 1.0) -> tuple[Motion, list[tuple[float, float]]]:
    """The pieces one after the other, each after ``pause_s`` of its first pose, the last
    followed by ``pause_s`` of its last pose; and each piece's ``(start_s, end_s)`` in it."""
    parts, spans, frames = [], [], 0
    for piece in pieces:
        pause = still(piece, 0, pause_s)
        parts += [pause, piece]
        spans.append(((frames + pause.n_frames) / piece.fps, (frames + pause.n_frames + piece.n_frames - 1) / piece.fps))
        frames += pause.n_frames + piece.n_frames
    parts.append(still(pieces[-1], pieces[-1].n_frames - 1, pause_s))
    joined = dataclasses.replace(
        pieces[0],
        positions=np.concatenate([p.positions for p in parts]),
        channel_values=np.concatenate([p.channel_values for p in parts]),
    )
    return joined, spans


@pytest.fixture(scope="module")
def wave(data_dir: Path) -> Motion:
    return motionscope.load(data_dir / WAVE)


@pytest.fixture(scope="module")
def walk(data_dir: Path) -> Motion:
    return motionscope.load(data_dir / WALK)


def assert_found_at(found, spans: list[tuple[float, float]]) -> None:
    assert len(found) == len(spans), [(r.start_s, r.end_s) for r in found]
    for repetition, (start_s, end_s) in zip(found, spans):
        assert abs(repetition.start_s - start_s) <= TOLERANCE_S
        assert abs(repetition.end_s - end_s) <= TOLERANCE_S


def test_three_copies_with_pauses_are_three_repetitions(wave):
    take, spans = routine([wave, wave, wave])
    found = motionscope.repetitions(wave, take)
    assert_found_at(found, spans)
    for repetition in found:
        assert repetition.score >= 99.0 and repetition.comparison.findings == []
        assert repetition.distance <= 0.01
        assert repetition.start_s == repetition.start_frame / take.fps
        assert repetition.end_s == repetition.end_frame / take.fps
        assert repetition.comparison.take_motion.n_frames == repetition.end_frame - repetition.start_frame + 1


def test_a_repetition_done_slower_is_still_found(wave):
    take, spans = routine([wave, played(wave, 1.3), wave])
    found = motionscope.repetitions(wave, take)
    assert_found_at(found, spans)
    slow = found[1]
    assert slow.comparison.tempo_ratio == pytest.approx(1.3, rel=0.05)
    assert slow.score >= 98.0  # the same poses, only slower
    assert slow.duration_s == pytest.approx(1.3 * wave.duration_s, abs=2 * TOLERANCE_S)


def test_another_movement_between_them_is_not_counted(wave, walk):
    take, spans = routine([wave, walk, wave, wave])
    found = motionscope.repetitions(wave, take)
    assert_found_at(found, [spans[0], spans[2], spans[3]])
    walking = spans[1]
    assert all(r.end_s < walking[0] or r.start_s > walking[1] for r in found)


def test_a_take_without_the_movement_has_no_repetition(wave, walk):
    take, _ = routine([walk, walk])
    assert motionscope.repetitions(wave, take) == []


def test_a_take_shorter_than_half_the_reference_has_no_repetition(wave):
    assert motionscope.repetitions(wave, wave.segment(0, int(0.4 * wave.n_frames))) == []


def test_a_take_against_itself_is_one_repetition_scoring_100(wave):
    (found,) = motionscope.repetitions(wave, wave)
    assert (found.start_frame, found.end_frame) == (0, wave.n_frames - 1)
    assert found.score == 100.0 and found.distance == 0.0


def test_frames_are_the_takes_own_at_another_rate(wave):
    take, spans = routine([wave, wave, wave])
    faster = played(take, fps=2.5 * take.fps)  # the same movement sampled at 75 fps
    found = motionscope.repetitions(wave, faster)
    assert_found_at(found, spans)
    assert all(r.start_s == r.start_frame / faster.fps and r.end_s == r.end_frame / faster.fps for r in found)
    assert all(r.score >= 99.0 for r in found)


def test_repetitions_do_not_overlap_and_run_in_time_order(wave, walk):
    take, _ = routine([wave, played(wave, 0.7), walk, wave])
    found = motionscope.repetitions(wave, take)
    assert len(found) == 3
    for before, after in zip(found, found[1:]):
        assert before.end_frame < after.start_frame


def test_finding_repetitions_is_deterministic(wave, walk):
    take, _ = routine([wave, played(wave, 1.3), walk, wave])
    first, second = ([r.as_dict() for r in motionscope.repetitions(wave, take)] for _ in range(2))
    assert json.dumps(first) == json.dumps(second)


def pose_distance(reference: Motion, take: Motion, mirror: bool) -> float:
    """``compare``'s distance over the poses alone (no velocities), per reference frame: what a
    repetition's distance is, found by aligning the two takes whole."""
    from motionscope.comparison.align import align
    from motionscope.comparison.run import _stacked, alignment_features

    ref, learner, shared = alignment_features(reference, take, mirror)
    first, second = _stacked(ref, shared, movement=False), _stacked(learner, shared, movement=False)
    path = align(first, second, ref.fps)
    return float(np.sqrt(path.cost / (len(first) * first.shape[1] / 3)))


def test_mirror_finds_the_other_sides_repetitions(data_dir):
    """A raise of the left hand against three of the right (another recording of the same
    performer): mirrored, they are found where they are (distance 0.41 measured, as their
    poses aligned whole); not mirrored, the nearest matches are further off (0.47) and elsewhere."""
    left = motionscope.load(data_dir / "bvh/bandai-2/dataset-2_raise-up-left-hand_elderly_001.bvh")
    right = motionscope.load(data_dir / "bvh/bandai-2/dataset-2_raise-up-right-hand_elderly_001.bvh")
    take, spans = routine([right, right, right])
    mirrored = motionscope.repetitions(left, take, mirror=True, cutoff=0.44)
    assert len(mirrored) == 3
    for repetition, (start_s, end_s) in zip(mirrored, spans):
        assert start_s <= (repetition.start_s + repetition.end_s) / 2 <= end_s
        assert repetition.duration_s >= 0.8 * (end_s - start_s)
        assert repetition.comparison.mirror
        assert repetition.distance == pytest.approx(pose_distance(left, right, mirror=True), abs=0.05)
    assert motionscope.repetitions(left, take, cutoff=0.44) == []


def test_the_starts_are_those_of_dtaidistances_best_paths(wave, walk):
    from dtaidistance.subsequence.dtw import subsequence_alignment

    from motionscope.comparison.align import STEP_PENALTY
    from motionscope.comparison.repetitions import match_starts
    from motionscope.comparison.run import _stacked, alignment_features

    take, _ = routine([wave, walk, played(wave, 1.3)])
    reference, features, shared = alignment_features(wave, take)
    alignment = subsequence_alignment(_stacked(reference, shared), _stacked(features, shared), penalty=STEP_PENALTY, use_c=True)
    ends = np.arange(0, features.n_frames, 7)
    starts = match_starts(alignment.warping_paths(), alignment.settings.adj_penalty, ends)
    assert starts.tolist() == [alignment.get_match(int(end)).segment[0] for end in ends]


def test_unknown_parts_is_an_option_error(wave):
    with pytest.raises(OptionError, match="parts hands: expected arms, legs or all$"):
        motionscope.repetitions(wave, wave, parts="hands")


@pytest.fixture(scope="module")
def routine_path(wave, walk, tmp_path_factory) -> Path:
    take, _ = routine([wave, walk, wave, wave])
    path = tmp_path_factory.mktemp("routine") / "routine.bvh"
    motionscope.save(take, path)
    return path


def test_the_command_prints_a_table_of_repetitions(data_dir, routine_path):
    shown = run_cli("compare", data_dir / WAVE, routine_path, "--repetitions")
    assert shown.returncode == 0, shown.stderr
    assert shown.stdout.startswith("3 repetitions of")
    lines = [line.replace("┃", "│") for line in shown.stdout.splitlines()]  # rich's header rule is heavier
    cells = [[cell.strip() for cell in line.strip("│ ").split("│")] for line in lines if "│" in line]
    assert cells[0] == ["n", "start (s)", "end (s)", "duration (s)", "score"]
    found = motionscope.repetitions(motionscope.load(data_dir / WAVE), motionscope.load(routine_path))
    assert cells[1:] == [
        [str(n), f"{r.start_s:.2f}", f"{r.end_s:.2f}", f"{r.duration_s:.2f}", f"{r.score:.1f}"] for n, r in enumerate(found, 1)
    ]


def test_the_command_writes_and_prints_the_repetitions_as_json(data_dir, routine_path, tmp_path):
    out = tmp_path / "reps.json"
    shown = run_cli("compare", data_dir / WAVE, routine_path, "--repetitions", "--json", "-o", out)
    assert shown.returncode == 0, shown.stderr
    printed = json.loads(shown.stdout)
    assert printed == json.loads(out.read_text())
    assert len(printed["repetitions"]) == 3
    for repetition in printed["repetitions"]:
        assert {"start_frame", "end_frame", "start_s", "end_s", "distance", "score", "comparison"} <= set(repetition)
        assert repetition["score"] == repetition["comparison"]["score"] >= 99.0
    assert [r["start_frame"] for r in printed["repetitions"]] == sorted(r["start_frame"] for r in printed["repetitions"])


def test_the_command_says_when_there_is_no_repetition(data_dir, tmp_path, walk):
    take, _ = routine([walk, walk])
    path = tmp_path / "walks.bvh"
    motionscope.save(take, path)
    shown = run_cli("compare", data_dir / WAVE, path, "--repetitions")
    assert shown.returncode == 0, shown.stderr
    assert shown.stdout.strip() == f"no repetition of {Path(WAVE).name} found in walks.bvh"
    printed = run_cli("compare", data_dir / WAVE, path, "--repetitions", "--json")
    assert json.loads(printed.stdout) == {"repetitions": []}


def test_the_command_writes_the_repetitions_as_csv(data_dir, routine_path, tmp_path):
    out = tmp_path / "reps.csv"
    shown = run_cli("compare", data_dir / WAVE, routine_path, "--repetitions", "-o", out)
    assert shown.returncode == 0, shown.stderr
    rows = list(csv.DictReader(out.read_text().splitlines()))
    found = motionscope.repetitions(motionscope.load(data_dir / WAVE), motionscope.load(routine_path))
    assert [(int(r["start_frame"]), int(r["end_frame"])) for r in rows] == [(f.start_frame, f.end_frame) for f in found]
    assert [float(r["score"]) for r in rows] == pytest.approx([f.score for f in found], abs=1e-6)
    assert list(rows[0]) == ["start_frame", "end_frame", "start_s", "end_s", "distance", "score"]


def test_the_command_refuses_a_plot_or_more_references_with_repetitions(data_dir, tmp_path):
    shown = run_cli("compare", data_dir / WAVE, data_dir / WAVE, "--repetitions", "--plot", tmp_path / "out.png")
    assert "--plot draws one comparison" in one_line_error(shown)
    assert not (tmp_path / "out.png").exists()
    shown = run_cli("compare", data_dir / WAVE, data_dir / WAVE, "--repetitions", "--reference", data_dir / WAVE)
    assert "--repetitions searches for one reference" in one_line_error(shown)


EXERCISE_PAIRS = [("14_14", "14_20"), ("14_20", "14_14"), ("13_29", "13_31"), ("13_30", "13_29")]
"""CMU exercise trials of one subject: (the reference's trial, the take's)."""


def exercise(data_dir: Path, trial: str) -> tuple[Motion, np.ndarray]:
    """A CMU exercise trial (AMC on subject 02's ASF, as the data's README says) and its
    exercise label per frame (the labels are per 12 frames)."""
    folder = data_dir / "asf_amc/cmu_exercise"
    motion = motionscope.load(folder / f"amc/{trial}.amc", skeleton=data_dir / "asf_amc/cmu/02.asf")
    return motion, step_labels(folder / f"truelabels/{trial}.txt", motion.n_frames)


def test_a_real_routine_is_cut_by_example(data_dir):
    """Two seconds from the middle of each labelled exercise (of at least 4 s) of one trial,
    searched in another trial of the same subject: every repetition found lies in the same
    exercise, an exercise the take does not have is not found, and most that it has are."""
    present = found_present = 0
    for reference_trial, take_trial in EXERCISE_PAIRS:
        reference, reference_labels = exercise(data_dir, reference_trial)
        take, take_labels = exercise(data_dir, take_trial)
        for start, stop, label in labelled_spans(reference_labels):
            if stop - start < 4 * reference.fps:
                continue
            middle = (start + stop) // 2
            found = motionscope.repetitions(reference.segment(middle - int(reference.fps), middle + int(reference.fps)), take)
            for repetition in found:
                covered, counts = np.unique(take_labels[repetition.start_frame:repetition.end_frame + 1], return_counts=True)
                assert covered[np.argmax(counts)] == label, (reference_trial, label, repetition.start_s)
            if label in take_labels:
                present += 1
                found_present += bool(found)
            else:
                assert found == []
    assert present == 12 and found_present >= 10  # measured: 10 of 12
