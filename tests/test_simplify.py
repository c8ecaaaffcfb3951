"""Xiao et al.'s layered curve simplification: the count it keeps, the layers, delta, and how
well its keyframes rebuild real takes against evenly spaced ones; and ``refine=True``, keys by
bottom-up merging and moving, against the best key set found by brute force."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest

import motionscope
from motionscope.demo import routine
from motionscope.errors import OptionError
from motionscope.keyframes.evaluate import reconstruction_error, uniform_frames
from motionscope.keyframes.merge import LerpErrors, merge_keys, move_keys
from motionscope.keyframes.result import Keyframes
from motionscope.keyframes.segments import SegmentErrors
from motionscope.keyframes.simplify import simplify_keyframes

REAL_TAKES = (
    "bvh/cmu/01_01.bvh",
    "asf_amc/cmu/02_01.amc",
    "asf_amc/cmu/11_01.amc",
    "bvh/bandai-1/dataset-1_kick_normal_001.bvh",
    "bvh/bandai-1/dataset-1_punch_normal_001.bvh",
    "bvh/bandai-1/dataset-1_bow_normal_001.bvh",
    "bvh/bandai-2/dataset-2_wave-both-hands_active_002.bvh",
)


@pytest.fixture(scope="module")
def demo():
    return routine()


@pytest.fixture(scope="module")
def truth_candidates(demo):
    """The demo's true static (hold middles) and action (peaks) states as candidates."""
    motion, truth = demo
    static, action = truth.static_frames, truth.action_frames
    return Keyframes(
        method="truth",
        fps=motion.fps,
        n_frames=motion.frames,
        frames=np.array(static + action),
        kinds=("static",) * len(static) + ("action",) * len(action),
        scores=np.arange(len(static) + len(action), dtype=float),
    )


@pytest.fixture(scope="module")
def real_ratios(data_dir):
    """Per real take, simplify's mean reconstruction error over uniform sampling's at 10 %."""
    ratios = []
    for path in REAL_TAKES:
        motion = motionscope.load(data_dir / path)
        found = simplify_keyframes(motion, rate=0.1)
        uniform = uniform_frames(motion.frames, len(found.frames))
        ratios.append(
            reconstruction_error(motion, found.frames)["mean_cm"] / reconstruction_error(motion, uniform)["mean_cm"]
        )
    return np.array(ratios)


def test_keeps_the_count_asked_for(demo, truth_candidates):
    motion, _ = demo
    n_frames = motion.frames
    for count in (2, 3, 20, 110, n_frames):
        found = simplify_keyframes(motion, count=count, candidates=truth_candidates)
        assert len(found.frames) == count == found.parameters["count"]
        assert found.frames[0] == 0 and found.frames[-1] == n_frames - 1
    for rate in (0.05, 0.1, 0.2):
        found = simplify_keyframes(motion, rate=rate, candidates=truth_candidates)
        assert len(found.frames) == round(rate * n_frames)
        assert found.parameters["rate"] == rate
    default = simplify_keyframes(motion)  # rate 0.1, robust candidates
    assert len(default.frames) == round(0.1 * n_frames)
    assert default.method == "simplify" and default.parameters["candidates"]["method"] == "robust"


def test_short_takes(demo):
    motion, _ = demo
    for n_frames, expected in ((1, [0]), (2, [0, 1]), (3, [0, 2])):
        short = dataclasses.replace(
            motion, channel_values=motion.channel_values[:n_frames], positions=motion.positions[:n_frames]
        )
        found = simplify_keyframes(short, count=min(n_frames, 2))
        assert found.frames.tolist() == expected and found.parameters["delta"] >= 0
    assert simplify_keyframes(short, rate=1.0).frames.tolist() == [0, 1, 2]


def test_candidates_are_the_upper_layer(demo, truth_candidates):
    """A segment with a candidate inside is split at a candidate, so a shape frame only ever
    lies between two kept candidates (or take ends) with no other candidate between them."""
    motion, _ = demo
    kind_of = dict(zip(truth_candidates.frames.tolist(), truth_candidates.kinds))
    score_of = dict(zip(truth_candidates.frames.tolist(), truth_candidates.scores.tolist()))
    for count in (10, 30, 60, 200):
        found = simplify_keyframes(motion, count=count, candidates=truth_candidates)
        kept = found.frames.tolist()
        anchors = [0] + [f for f in kept if f in kind_of] + [motion.frames - 1]
        for a, b in zip(anchors[:-1], anchors[1:]):
            shape_inside = any(a < f < b and f not in kind_of for f in kept)
            candidate_left_out = any(a < f < b for f in kind_of)
            assert not (shape_inside and candidate_left_out), (count, a, b)
        for frame, kind, score in zip(found.frames, found.kinds, found.scores):
            if frame in kind_of:
                assert (kind, score) == (kind_of[frame], score_of[frame])
            else:
                assert kind == "shape" and 0 <= score <= 1
        assert found.parameters["candidates"]["kept"] == sum(f in kind_of for f in kept)
    # Below the number of candidates every frame added is one.
    few = simplify_keyframes(motion, count=12, candidates=truth_candidates)
    assert all(kind != "shape" for frame, kind in zip(few.frames, few.kinds) if 0 < frame < motion.frames - 1)
    assert few.kinds[0] == few.kinds[-1] == "shape" and few.scores[0] == few.scores[-1] == 0


def remaining_delta(curve: np.ndarray, kept: np.ndarray, upper: np.ndarray) -> float:
    """The largest relative distance (weighted by the segment's share of the take) of the
    frame each segment between ``kept`` frames would split at, frame by frame."""
    take_range = np.linalg.norm(curve.max(axis=0) - curve.min(axis=0))
    largest = 0.0
    for a, b in zip(kept[:-1], kept[1:]):
        inside = [i for i in range(a + 1, b) if upper[i]] or list(range(a + 1, b))
        for i in inside:
            on_chord = curve[a] + (i - a) / (b - a) * (curve[b] - curve[a])
            relative = np.linalg.norm(curve[i] - on_chord) / take_range * (b - a) / (len(curve) - 1)
            largest = max(largest, relative)
    return largest


def test_delta_is_the_largest_relative_distance_left(demo, truth_candidates):
    motion, _ = demo
    curve = 100 * motion.positions.reshape(motion.frames, -1)
    upper = np.zeros(motion.frames, dtype=bool)
    upper[truth_candidates.frames] = True
    previous = np.inf
    for count in (20, 60, 120):
        found = simplify_keyframes(motion, count=count, candidates=truth_candidates)
        delta = found.parameters["delta"]
        assert delta == pytest.approx(remaining_delta(curve, found.frames, upper), rel=1e-9)
        assert delta < previous
        previous = delta


def test_is_deterministic(demo):
    motion, _ = demo
    first, second = simplify_keyframes(motion, rate=0.1), simplify_keyframes(motion, rate=0.1)
    assert np.array_equal(first.frames, second.frames) and first.kinds == second.kinds
    assert np.array_equal(first.scores, second.scores) and first.parameters == second.parameters


def test_options(demo, truth_candidates):
    motion, _ = demo
    for options in ({"rate": 0.1, "count": 10}, {"rate": 0.0}, {"rate": 1.5}, {"count": 1},
                    {"count": motion.frames + 1}, {"features": "speeds"}):
        with pytest.raises(OptionError):
            simplify_keyframes(motion, candidates=truth_candidates, **options)
    shorter = Keyframes("given", motion.fps, motion.frames - 1, np.array([5]), ("static",), np.array([1.0]))
    with pytest.raises(OptionError):
        simplify_keyframes(motion, candidates=shorter)


def test_positions_follow_what_bone_angles_miss(demo):
    """Bone angles barely change while the trunk bends with the arms overhead, so keyframes
    following them leave the side bends to one chord each; joint positions see the bends.
    Measured at 20 %: 1.47 cm mean error following the angles, 0.05 cm following positions."""
    motion, _ = demo
    by_angles = simplify_keyframes(motion, rate=0.2, features="angles")
    by_positions = simplify_keyframes(motion, rate=0.2)
    angles_cm = reconstruction_error(motion, by_angles.frames)["mean_cm"]
    positions_cm = reconstruction_error(motion, by_positions.frames)["mean_cm"]
    assert positions_cm < 0.1 * angles_cm
    assert by_angles.parameters["features"] == "angles"


def test_beats_uniform_sampling_on_the_demo(demo):
    motion, _ = demo
    found = simplify_keyframes(motion, rate=0.1)
    uniform = uniform_frames(motion.frames, len(found.frames))
    simplified_cm = reconstruction_error(motion, found.frames)["mean_cm"]
    assert simplified_cm < 0.9 * reconstruction_error(motion, uniform)["mean_cm"]  # 0.30 against 0.36


def test_beats_uniform_sampling_on_real_takes(real_ratios):
    """At 10 % of frames, over 3 CMU and 4 Bandai takes: ratios 0.64-1.04, median 0.83."""
    assert np.median(real_ratios) <= 0.9
    assert real_ratios.max() <= 1.1


# ---------------------------------------------------------------- refine=True

RAISE = "bvh/bandai-2/dataset-2_raise-up-both-hands_normal_001.bvh"


def window(motion, start: int, frames: int):
    """Frames ``start .. start + frames - 1`` of ``motion`` as a take of their own."""
    part = slice(start, start + frames)
    return dataclasses.replace(motion, channel_values=motion.channel_values[part], positions=motion.positions[part])


def brute_force_optimum(motion, count: int) -> float:
    """The least ``reconstruction_error`` mean over every choice of ``count`` keys (the first
    and last frame among them), trying each one."""
    last = motion.frames - 1
    return min(
        reconstruction_error(motion, (0, *inner, last))["mean_cm"]
        for inner in itertools.combinations(range(1, last), count - 2)
    )


@pytest.fixture(scope="module")
def raise_take(data_dir):
    return motionscope.load(data_dir / RAISE)


def test_refined_keys_reach_the_brute_force_optimum_on_tiny_takes(raise_take):
    """Two 24-frame windows of a real raise, 4 keys (231 key sets each): on one the refined keys
    are the best set, on the other 2.2 % above it (moving one key at a time is a local search)."""
    ratios = []
    for start in (10, 0):
        tiny = window(raise_take, start, 24)
        refined = simplify_keyframes(tiny, count=4, refine=True)
        ratios.append(reconstruction_error(tiny, refined.frames)["mean_cm"] / brute_force_optimum(tiny, 4))
    assert ratios[0] == pytest.approx(1.0, abs=1e-12)
    assert 1.0 <= ratios[1] <= 1.05


def test_refining_never_raises_the_error(data_dir):
    """On real takes at 10 %: moving keys by the error itself never raises it, from merged,
    uniform or the default's keys, and the refined keys rebuild better than the default's."""
    for path in ("bvh/bandai-1/dataset-1_bow_normal_001.bvh", "asf_amc/cmu/02_01.amc", RAISE):
        motion = motionscope.load(data_dir / path)
        count = round(0.1 * motion.frames)
        errors = SegmentErrors(motion)
        default = simplify_keyframes(motion, count=count).frames
        starts = (merge_keys(LerpErrors(100 * motion.positions), motion.frames, count), uniform_frames(motion.frames, count), default)
        for keys in starts:
            moved, _ = move_keys(errors, keys)
            assert len(moved) == count and moved[0] == 0 and moved[-1] == motion.frames - 1
            before, after = (reconstruction_error(motion, k)["mean_cm"] for k in (keys, moved))
            assert after <= before * (1 + 1e-12), path
        refined = reconstruction_error(motion, simplify_keyframes(motion, count=count, refine=True).frames)["mean_cm"]
        assert refined < reconstruction_error(motion, default)["mean_cm"], path


def test_moved_keys_cannot_move_alone_to_a_better_frame(raise_take):
    """After moving, no key, between its neighbours, has a frame that rebuilds the take better
    (checked by ``reconstruction_error`` for every alternative)."""
    motion = window(raise_take, 0, 40)
    keys = simplify_keyframes(motion, count=6, refine=True).frames
    error = reconstruction_error(motion, keys)["mean_cm"]
    for rank in range(1, len(keys) - 1):
        for frame in range(keys[rank - 1] + 1, keys[rank + 1]):
            other = keys.copy()
            other[rank] = frame
            assert reconstruction_error(motion, other)["mean_cm"] >= error * (1 - 1e-12), (rank, frame)


def test_segment_errors_add_up_to_the_reconstruction_error(raise_take):
    """The stretches' errors between consecutive keys, over the frames, are
    ``reconstruction_error``'s mean (keys rebuild themselves exactly)."""
    rng = np.random.default_rng(5)
    errors = SegmentErrors(raise_take)
    last = raise_take.frames - 1
    for keys in (uniform_frames(raise_take.frames, 6), np.sort(np.r_[0, rng.choice(np.arange(1, last), 7, replace=False), last])):
        total = errors(keys[:-1], keys[1:]).sum() / raise_take.frames
        assert total == pytest.approx(reconstruction_error(raise_take, keys)["mean_cm"], rel=1e-9)


def test_lerp_errors_is_the_per_joint_estimate():
    """``sum_j sqrt(m S_j) / J`` from prefix sums against the same sum taken frame by frame."""
    rng = np.random.default_rng(0)
    positions = np.cumsum(rng.normal(0, 1, (60, 5, 3)), axis=0) + 500.0  # far from 0: rounding shows
    estimate = LerpErrors(positions)
    starts, ends = np.array([0, 3, 10, 20, 7]), np.array([1, 9, 50, 22, 59])
    for a, b, found in zip(starts, ends, estimate(starts, ends)):
        inner = np.arange(a + 1, b)
        line = positions[a] + ((inner - a) / (b - a))[:, None, None] * (positions[b] - positions[a])
        squared = ((positions[inner] - line) ** 2).sum(axis=(0, 2))  # (J,)
        assert found == pytest.approx(np.sqrt(len(inner) * squared).mean(), rel=1e-7, abs=1e-9)


def test_refined_result(raise_take):
    """Every key a shape frame, scored by how much the take's mean error grows without it."""
    found = simplify_keyframes(raise_take, rate=0.1, refine=True)
    assert len(found.frames) == round(0.1 * raise_take.frames) and set(found.kinds) == {"shape"}
    assert found.parameters["refine"] is True and found.parameters["features"] == "positions"
    assert set(found.score_units) == {"cm"} and found.scores[0] == found.scores[-1] == 0
    error = reconstruction_error(raise_take, found.frames)["mean_cm"]
    for rank in range(1, len(found.frames) - 1):
        without = reconstruction_error(raise_take, np.delete(found.frames, rank))["mean_cm"]
        assert found.scores[rank] == pytest.approx(without - error, rel=1e-9)
    for options in ({"features": "angles"}, {"candidates": found}):
        with pytest.raises(OptionError, match="refine"):
            simplify_keyframes(raise_take, refine=True, **options)
    for n_frames, count, expected in ((1, 1, [0]), (2, 2, [0, 1]), (3, 2, [0, 2]), (3, 3, [0, 1, 2])):
        short = window(raise_take, 0, n_frames)
        assert simplify_keyframes(short, count=count, refine=True).frames.tolist() == expected


SPATIAL_IMPORTS = (
    "import sys, motionscope\n"
    "from motionscope.features.table import feature_table\n"
    "from motionscope.keyframes import extract_keyframes\n"
    "from motionscope.keyframes.simplify import simplify_keyframes\n"
    "motion = motionscope.load(sys.argv[1])\n"
    "feature_table(motion)\n"
    "for method in ('paper', 'robust', 'simplify'):\n"
    "    extract_keyframes(motion, method)\n"
    "before = sorted(m for m in sys.modules if m.startswith('scipy.spatial'))\n"
    "simplify_keyframes(motion.segment(0, 40), count=4, refine=True)\n"
    "print(before, 'scipy.spatial.transform' in sys.modules)\n"
)


@pytest.mark.parametrize("take", ["bvh/bandai-2/dataset-2_raise-up-left-hand_normal_001.bvh",
                                  "asf_amc/hdm05/HDM_bd_depositFloorR_001_120.amc"], ids=["bvh", "asf_amc"])
def test_a_takes_analysis_imports_scipy_spatial_only_to_refine(data_dir, take):
    """scipy's ``Rotation`` (about 90 ms to import, with scipy.spatial and scipy.special) is for
    the reconstruction error that ``refine=True`` searches by: reading a BVH or an ASF/AMC take
    (whose bones' axes numpy turns), the features and the three methods go without it."""
    import subprocess
    import sys

    result = subprocess.run([sys.executable, "-c", SPATIAL_IMPORTS, str(data_dir / take)], capture_output=True, text=True, check=True)
    assert result.stdout.strip() == "[] True"
