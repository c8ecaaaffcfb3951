"""The alignment of long takes (comparison/align.py, corridor.py): the corridor search is exact,
the pyramid finds the band's path on real takes of other performers, and a long time-warped
take is aligned with its known warp."""

from __future__ import annotations

import dataclasses
import functools
import re
from pathlib import Path

import numpy as np
import pytest

import motionscope
from motionscope.comparison import run
from motionscope.comparison.align import MAX_BAND_CELLS, STEP_PENALTY, align, band, band_bounds, band_cells, banded_path
from motionscope.comparison.corridor import corridor_path
from motionscope.comparison.parts import body_features
from motionscope.motion import Motion

HDM05 = "asf_amc/hdm05"
WAVE = "bvh/bandai-2/dataset-2_wave-both-hands_elderly_002.bvh"


def features(take: Motion) -> np.ndarray:
    """``(F, D)`` the take's directions and reaches side by side, as the alignment gets them."""
    body = body_features(take)
    return np.hstack([*body.directions.values(), *body.reaches.values()])


def with_steps(path: np.ndarray, first: np.ndarray, second: np.ndarray) -> float:
    """The path's total cost as the search sees it: its cells' costs and its steps off the diagonal."""
    off_diagonal = np.count_nonzero(np.any(np.diff(path, axis=0) != 1, axis=1))
    return float(np.sum((first[path[:, 0]] - second[path[:, 1]]) ** 2) + off_diagonal * STEP_PENALTY**2)


def first_clips(data_dir: Path, actor: str) -> dict[str, Path]:
    """HDM05 class -> the actor's first clip of it."""
    clips: dict[str, Path] = {}
    for path in sorted((data_dir / HDM05).glob(f"HDM_{actor}_*_120.amc")):
        clips.setdefault(re.fullmatch(rf"HDM_{actor}_(\w+)_\d+_120\.amc", path.name)[1], path)
    return clips


def joined(paths: list[Path]) -> Motion:
    """The clips (of one actor, one skeleton) one after the other as one take."""
    takes = [motionscope.load(path) for path in paths]
    return dataclasses.replace(
        takes[0],
        positions=np.concatenate([take.positions for take in takes]),
        channel_values=np.concatenate([take.channel_values for take in takes]),
    )


def routine(data_dir: Path, actor: str, other: str) -> tuple[Motion, Motion]:
    """Each class both actors have, in name order, one clip each: two takes of 20-30 s."""
    mine, theirs = first_clips(data_dir, actor), first_clips(data_dir, other)
    classes = sorted(set(mine) & set(theirs))
    return joined([mine[c] for c in classes]), joined([theirs[c] for c in classes])


@pytest.mark.parametrize("names", [("HDM_bd_squat1Reps_001_120.amc", "HDM_bk_squat1Reps_013_120.amc"),
                                   ("HDM_bd_throwBasketball_001_120.amc", "HDM_bd_kickLFront1Reps_001_120.amc")])
def test_in_the_whole_band_the_corridor_search_finds_dtaidistances_path(data_dir, names):
    first, second = (features(motionscope.load(data_dir / HDM05 / name)) for name in names)
    n, m = len(first), len(second)
    window = band(n, m, 120.0) // 4  # narrower than the takes, so the band has edges
    lo, hi = band_bounds(n, m, window)
    assert np.array_equal(corridor_path(first, second, lo, hi, STEP_PENALTY**2), banded_path(first, second, window))


def test_the_corridor_path_keeps_to_its_corridor_in_unit_steps(data_dir):
    first = features(motionscope.load(data_dir / WAVE))
    second = first[::2]  # played twice as fast
    rows = np.arange(len(first))
    lo = np.clip(rows // 2 - 5, 0, None)
    hi = np.clip(rows // 2 + 5, None, len(second) - 1)
    path = corridor_path(first, second, lo, hi, STEP_PENALTY**2)
    assert path[0].tolist() == [0, 0] and path[-1].tolist() == [len(first) - 1, len(second) - 1]
    assert np.all(lo[path[:, 0]] <= path[:, 1]) and np.all(path[:, 1] <= hi[path[:, 0]])
    steps = np.diff(path, axis=0)
    assert np.all((steps >= 0) & (steps <= 1)) and np.all(steps.sum(axis=1) >= 1)


@pytest.mark.parametrize("actors", [("bd", "bk"), ("bd", "dg"), ("dg", "bk")])
@pytest.mark.parametrize("max_cells", [MAX_BAND_CELLS, 0])
def test_the_pyramid_gives_the_bands_comparison_on_real_takes_of_other_performers(data_dir, monkeypatch, actors,
                                                                                 max_cells):
    """By default (the band at 12 fps, refined at 120) and forced to its deepest (a top level of
    3 frames), the path was the band's on these three; on 15 random sequences of clips, its cost
    was at most 0.11 % higher."""
    reference, take = routine(data_dir, *actors)
    first, second = features(reference), features(take)
    assert band_cells(len(first), len(second), 120.0) > MAX_BAND_CELLS  # long enough for the pyramid by default
    pyramid = functools.partial(align, max_cells=max_cells)
    whole = functools.partial(align, max_cells=len(first) * len(second))
    found, best = pyramid(first, second, 120.0), whole(first, second, 120.0)
    cost = with_steps(np.column_stack((found.reference, found.take)), first, second)
    assert cost <= with_steps(np.column_stack((best.reference, best.take)), first, second) * 1.001
    monkeypatch.setattr(run, "align", whole)
    expected = motionscope.compare(reference, take)
    monkeypatch.setattr(run, "align", pyramid)
    result = motionscope.compare(reference, take)
    assert result.score == pytest.approx(expected.score, abs=0.1)
    assert result.distance == pytest.approx(expected.distance, rel=0.001)
    assert [f.part for f in result.findings[:3]] == [f.part for f in expected.findings[:3]]
    for name, measured in expected.parts.items():
        assert result.parts[name].get("mean_deg", 0.0) == pytest.approx(measured.get("mean_deg", 0.0), abs=0.1)


def warped(reference: np.ndarray, fps: float, slower: float, still_s: float) -> tuple[np.ndarray, np.ndarray]:
    """A copy of ``reference`` ``(N, D)`` played ``slower`` times slower, its tempo swinging
    +/- 20 % over 7 s, after ``still_s`` of its first frame; and the reference frame each of
    its frames shows (fractional), NaN while still."""
    period_s, swing = 7.0, 0.2
    seconds = np.arange(int((len(reference) * slower / fps + still_s) * fps)) / fps
    moving = np.maximum(seconds - still_s, 0.0)
    shown = fps / slower * (moving + swing * period_s / (2 * np.pi) * np.sin(2 * np.pi * moving / period_s))
    shown = shown[shown <= len(reference) - 1]
    below = np.floor(shown).astype(int)
    weight = (shown - below)[:, None]
    copy = reference[below] * (1 - weight) + reference[np.minimum(below + 1, len(reference) - 1)] * weight
    return copy, np.where(seconds[: len(shown)] >= still_s, shown, np.nan)


@pytest.mark.parametrize(("slower", "still_s"), [(1.0, 0.0), (2.0, 3.0), (0.5, 3.0)])
def test_a_long_time_warped_copy_is_aligned_with_its_known_warp(data_dir, slower, still_s):
    take = motionscope.load(data_dir / WAVE)
    reference = np.tile(features(take), (100, 1))  # 24,000 frames, 13 min at 30 fps
    copy, shown = warped(reference, take.fps, slower, still_s)
    path = align(reference, copy, take.fps)
    moving = ~np.isnan(shown[path.take])
    error = np.abs(path.reference[moving] - shown[path.take][moving])
    assert np.percentile(error, 99) <= 1.5  # measured: 0.50-1.22 frames
    assert np.mean(error <= 2.0) >= 0.999
