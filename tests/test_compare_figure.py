"""The comparison figure (``compare --plot``): heat strip, warping path and the poses at the
findings, on a Bandai take with a lowered forearm and on two HDM05 actors' kicks."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.collections import LineCollection, QuadMesh
from PIL import Image

import motionscope
from motionscope.comparison.parts import PARTS
from motionscope.errors import OptionError
from motionscope.features.facing import face_front
from motionscope.figures import compare_figure
from motionscope.figures.compare import MAX_MOMENTS, moment_pair
from motionscope.stick import bones
from tests.command import motionscope as run_cli
from tests.command import one_line_error
from tests.test_compare import RAISE, with_bone_lowered
from tests.test_figures import check_layout, check_saved, drawn

KICKS = ("asf_amc/hdm05/HDM_bd_kickLFront1Reps_001_120.amc", "asf_amc/hdm05/HDM_bk_kickLFront1Reps_007_120.amc")
pytestmark = pytest.mark.filterwarnings("error")


@pytest.fixture(scope="module")
def lowered(data_dir: Path):
    """The Bandai take, a copy with its left forearm 30 deg lower around 4 s, and their comparison."""
    original, changed = with_bone_lowered(data_dir / RAISE, "left_elbow", "left_wrist", 30.0, 4.0)
    return original, changed, motionscope.compare(original, changed)


@pytest.fixture(scope="module")
def kicks(data_dir: Path):
    reference, take = (motionscope.load(data_dir / name) for name in KICKS)
    return reference, take, motionscope.compare(reference, take)


def gid_artists(fig, gid: str) -> list:
    return [a for a in fig.findobj(lambda a: a.get_gid() == gid)]


def test_the_heat_strip_has_a_row_per_compared_part_and_the_findings_values(lowered):
    _, _, comparison = lowered
    fig = compare_figure(comparison)
    (strip,) = gid_artists(fig, "compare.strip")
    assert isinstance(strip, QuadMesh)
    values = np.asarray(strip.get_array()).reshape(len(comparison.differences_deg), -1)
    parts = [name for name, m in comparison.parts.items() if "max_deg" in m]
    ax = strip.axes
    assert [t.get_text() for t in ax.get_yticklabels()] == parts
    assert values.shape[1] == comparison.alignment.take.max() + 1
    top = comparison.findings[0]
    assert top.part == "left forearm"
    column = int(round(top.time_s * comparison.reference_fps))
    assert values[parts.index(top.part), column] == pytest.approx(top.value)
    for name in parts:  # each row's largest value is the part's max in the per-part table
        assert values[parts.index(name)].max() == pytest.approx(comparison.parts[name]["max_deg"])
    assert strip.get_cmap().name == "viridis"


def test_the_path_runs_from_both_starts_to_both_ends_beside_the_diagonal(kicks):
    reference, take, comparison = kicks
    assert reference.n_frames != take.n_frames
    fig = compare_figure(comparison)
    (path,) = gid_artists(fig, "compare.path")
    xy = path.get_xydata()
    assert xy[0] == pytest.approx([0.0, 0.0])
    assert xy[-1] == pytest.approx([reference.duration_s - 1 / reference.fps, take.duration_s - 1 / take.fps], abs=1.5 / take.fps)
    assert "same tempo" in path.axes.get_legend_handles_labels()[1]


def pose_heights(fig, slot: int, panel: int) -> np.ndarray:
    (collection,) = gid_artists(fig, f"compare.pose.{panel}.{slot}")
    assert isinstance(collection, LineCollection)
    return np.stack([segment[:, 1] for segment in collection.get_segments()])


def panels(fig) -> int:
    return len([a for a in fig.findobj(lambda a: str(a.get_gid()).startswith("compare.pose.") and str(a.get_gid()).endswith(".0"))])


def test_the_poses_are_the_reference_and_take_at_the_findings_frames(lowered):
    original, changed, comparison = lowered
    fig = compare_figure(comparison)
    moments = comparison.findings[:MAX_MOMENTS]
    assert 1 <= len(moments) == panels(fig)
    for panel, finding in enumerate(moments):
        # the copy keeps the original's timing: both poses are at the finding's own frame
        for slot, motion in ((0, original), (1, changed)):
            expected = bones(face_front(motion), np.array([finding.frame]))[0][..., 2]
            assert pose_heights(fig, slot, panel) == pytest.approx(expected, abs=1e-9)
    titles = [" ".join(ax.get_title().split()) for ax in fig.axes]
    assert all(any(finding.sentence == title for title in titles) for finding in moments)


def test_another_actors_take_is_drawn_at_its_finding_frame_and_the_references_height(kicks):
    reference, take, comparison = kicks
    fig = compare_figure(comparison)
    for panel, finding in enumerate(comparison.findings[:MAX_MOMENTS]):
        expected = bones(face_front(take), np.array([finding.frame]))[0][..., 2] * reference.height_m / take.height_m
        assert pose_heights(fig, 1, panel) == pytest.approx(expected, abs=1e-9)


def test_every_text_is_inside_the_figure_and_it_saves(lowered, kicks, tmp_path):
    for name, (_, _, comparison) in (("lowered", lowered), ("kicks", kicks)):
        fig = compare_figure(comparison)
        check_layout(fig)
        check_saved(fig, tmp_path, name)
        assert panels(fig) == min(MAX_MOMENTS, len(comparison.findings))


def test_a_take_against_itself_draws_no_poses(lowered):
    original, _, _ = lowered
    fig = compare_figure(motionscope.compare(original, original))
    drawn(fig)
    assert panels(fig) == 0
    assert any("no poses to show" in ax.get_title() for ax in fig.axes)


def test_a_comparison_without_its_takes_is_an_option_error(lowered):
    import dataclasses

    with pytest.raises(OptionError, match="motionscope.compare"):
        compare_figure(dataclasses.replace(lowered[2], take_motion=None))


def test_the_command_writes_the_plot_and_refuses_an_input_as_output(data_dir, tmp_path):
    reference, take = (data_dir / name for name in KICKS)
    out = tmp_path / "compare.png"
    shown = run_cli("compare", reference, take, "--plot", out)
    assert shown.returncode == 0, shown.stderr
    assert f"wrote {out}" in shown.stdout
    with Image.open(out) as image:
        assert image.format == "PNG" and image.size[0] > 1000
    assert "expected a figure file" in one_line_error(run_cli("compare", reference, take, "--plot", tmp_path / "c.gif"))


def test_the_plot_never_replaces_an_input(data_dir, tmp_path):
    """A --plot path that is the reference or the take (through a link named .png) is refused
    and the input is left as it was."""
    reference, take = tmp_path / "reference.bvh", tmp_path / "take.bvh"
    for copy in (reference, take):
        copy.write_bytes((data_dir / RAISE).read_bytes())
    for victim in (reference, take):
        alias = tmp_path / f"{victim.stem}.png"
        alias.symlink_to(victim)
        before = victim.read_bytes()
        message = one_line_error(run_cli("compare", reference, take, "--plot", alias))
        assert victim.name in message or alias.name in message, message
        assert victim.read_bytes() == before


MIRRORED = ("bvh/bandai-2/dataset-2_raise-up-left-hand_elderly_001.bvh", "bvh/bandai-2/dataset-2_raise-up-right-hand_elderly_001.bvh")


def drawn_points(fig, gid: str) -> np.ndarray:
    """``(N, 2)`` the points of the one line with ``gid``."""
    (line,) = gid_artists(fig, gid)
    return np.asarray(line.get_xydata())


def test_under_mirror_the_reference_is_drawn_as_recorded_with_its_other_sides_part(data_dir):
    """An instructor raising the left hand, a learner raising the right facing them: the
    instructor's pose is the recorded one (the raised hand is its left, drawn green on the
    viewer's left), and a finding on the take's right arm is highlighted on the instructor's left."""
    reference, take = (motionscope.load(data_dir / name) for name in MIRRORED)
    comparison = motionscope.compare(reference, take, mirror=True)
    sided = [f for f in comparison.findings[:MAX_MOMENTS] if f.part.startswith(("left ", "right "))]
    assert sided and sided[0].part.startswith("right ")  # the learner's raised arm
    fig = compare_figure(comparison)
    for finding in sided:
        panel = comparison.findings.index(finding)
        reference_frame, _ = moment_pair(comparison, finding.part, finding.time_s)
        front = face_front(reference)
        segments = bones(front, np.array([reference_frame]))[0]
        # the reference's pose is its own, unmirrored: heights and sides as recorded
        assert pose_heights(fig, 0, panel) == pytest.approx(segments[..., 2], abs=1e-9)
        offset = segments[..., 1].max()  # the first pose starts at x = 0: x = -y + offset
        hands = {side: drawn_points(fig, f"{side}_hand.compare.{panel}.0")[0] for side in ("left", "right")}
        for side, point in hands.items():
            wrist = front.position(f"{side}_wrist")[reference_frame]
            assert point == pytest.approx([-wrist[1] + offset, wrist[2]], abs=1e-9)
        assert hands["left"][0] < hands["right"][0]  # seen from the front, its left is on the viewer's left
        # the highlighted part is the reference's other side, the take's own side
        side, _, bone = finding.part.partition(" ")
        other = f"{'left' if side == 'right' else 'right'} {bone}"
        ends = np.stack([front.position(role)[reference_frame] for role in PARTS[other]])
        assert drawn_points(fig, f"compare.part.{panel}.0") == pytest.approx(np.column_stack([-ends[:, 1] + offset, ends[:, 2]]), abs=1e-9)
        take_ends = np.stack([face_front(take).position(role)[finding.frame] for role in PARTS[finding.part]])
        scale = reference.height_m / take.height_m
        assert drawn_points(fig, f"compare.part.{panel}.1")[:, 1] == pytest.approx(take_ends[:, 2] * scale, abs=1e-9)
    check_layout(fig)
