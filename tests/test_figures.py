"""Figures: every kind for real takes and the demo, the paper's colours, frame windows, saving."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from matplotlib.colors import to_rgba_array
from matplotlib.lines import Line2D
from mpl_toolkits.mplot3d import Axes3D
from PIL import Image

import motionscope
from motionscope.demo import routine
from motionscope.errors import OptionError
from motionscope.figures import KINDS, plot, save_figure
from motionscope.figures import stick
from motionscope.figures.style import MAX_DOTS

BVH_CMU = ("cmu/01_01.bvh",)
BVH_BANDAI = (  # a fixed sample: symmetric and one-sided arm motions, turns, steps, a dance
    "bandai-1/dataset-1_bow_old_001.bvh",
    "bandai-1/dataset-1_dance-short_normal_001.bvh",
    "bandai-1/dataset-1_kick_normal_001.bvh",
    "bandai-1/dataset-1_walk-back_normal_001.bvh",
    "bandai-2/dataset-2_raise-up-left-hand_elderly_001.bvh",
    "bandai-2/dataset-2_wave-both-hands_active_001.bvh",
    "bandai-2/dataset-2_walk-turn-left_normal_001.bvh",
    "bandai-2/dataset-2_run_masculine_001.bvh",
)
pytestmark = pytest.mark.filterwarnings("error")  # drawing and saving too: no warnings at all

UNIT = re.compile(r"\([^)]+\)|\[[^\]]+\]")
PAPER_COLOURS = {"right_hand": 0, "left_hand": 1, "body_front": 2}  # gid prefix -> dominant RGB channel


@pytest.fixture(scope="module")
def demo():
    return routine()[0]


@pytest.fixture(scope="module")
def real_takes(data_dir):
    paths = sorted((data_dir / "bvh/cmu").glob("*.bvh")) + [data_dir / "bvh" / name for name in BVH_BANDAI]
    return [motionscope.load(path) for path in paths]


def check_figure(fig, name: str) -> None:
    """Titled, every axis labelled with a unit, every labelled series in a legend."""
    assert name in fig.get_suptitle()
    legend_texts = {t.get_text() for legend in fig.legends for t in legend.get_texts()}
    for ax in fig.axes:
        assert ax.get_title()
        if ax.get_legend():
            legend_texts |= {t.get_text() for t in ax.get_legend().get_texts()}
        shared = [ax, *ax.get_shared_x_axes().get_siblings(ax)]
        x_label = next((a.get_xlabel() for a in shared if a.get_xlabel()), "")
        labels = [x_label, ax.get_ylabel()] + ([ax.get_zlabel()] if isinstance(ax, Axes3D) else [])
        assert all(UNIT.search(label) for label in labels), (ax.get_title(), labels)
    labelled = {label for ax in fig.axes for label in ax.get_legend_handles_labels()[1]}
    assert legend_texts, "no legend"
    assert labelled <= legend_texts, labelled - legend_texts


def check_saved(fig, folder: Path, stem: str) -> None:
    png = save_figure(fig, folder / f"{stem}.png")
    assert png.stat().st_size > 0
    with Image.open(png) as image:
        image.verify()
        assert image.format == "PNG"
    svg = save_figure(fig, folder / f"{stem}.svg")
    assert svg.stat().st_size > 0
    root = ET.parse(svg).getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    ids = [element.get("id") for element in root.iter() if element.get("id")]
    assert len(ids) == len(set(ids)), "duplicate SVG ids"


@pytest.mark.parametrize("kind", KINDS)
def test_every_kind_renders_real_takes(real_takes, kind, tmp_path):
    for motion in real_takes:
        name = Path(motion.source.path).name
        fig = plot(motion, kind)
        check_figure(fig, name)
        check_saved(fig, tmp_path, f"{name}_{kind}")


@pytest.mark.parametrize("kind", KINDS)
def test_every_kind_renders_the_demo(demo, kind, tmp_path):
    fig = plot(demo, kind)
    check_figure(fig, "demo")
    check_saved(fig, tmp_path, kind)


def with_gid(fig, prefix: str) -> list:
    """The figure's artists whose id starts with ``prefix``."""
    return fig.findobj(lambda artist: (artist.get_gid() or "").startswith(prefix))


def colours(artist) -> np.ndarray:
    """``(N, 3)`` the RGB an artist is drawn in (its line, or its faces and edges)."""
    if isinstance(artist, Line2D):
        rgba = to_rgba_array(artist.get_color())
    else:
        rgba = np.concatenate([to_rgba_array(artist.get_facecolor()), to_rgba_array(artist.get_edgecolor())])
    return rgba[rgba[:, 3] > 0, :3]


@pytest.mark.parametrize("kind, shown", [
    ("directions", ("right_hand", "left_hand", "body_front")),
    ("facing", ("right_hand", "left_hand", "body_front")),
    ("frontal", ("right_hand", "left_hand")),
])
def test_right_red_left_green_front_blue(demo, kind, shown):
    fig = plot(demo, kind, (100, 400))
    for prefix in shown:
        channel = PAPER_COLOURS[prefix]
        artists = with_gid(fig, prefix)
        assert artists, prefix
        for artist in artists:
            rgb = colours(artist)
            assert len(rgb), artist.get_gid()
            others = np.delete(rgb, channel, axis=1)
            assert np.all(rgb[:, channel] > 1.4 * others.max(axis=1)), (artist.get_gid(), rgb)


def test_directions_draws_arrows_and_sphere_traces_for_each_direction(demo):
    fig = plot(demo, "directions")
    for prefix in PAPER_COLOURS:
        gids = [artist.get_gid() for artist in with_gid(fig, prefix)]
        assert sum(".arrow." in gid for gid in gids) == 4
        assert {f"{prefix}.trace", f"{prefix}.start", f"{prefix}.end"} <= set(gids)


def test_stick_figure_joins_body_joints_to_their_parents(demo, data_dir):
    (segments,) = stick.bones(demo, np.array([0]))
    assert len(segments) == demo.skeleton.n_joints - 1  # the demo's root is its waist; no bone is empty
    bandai = motionscope.load(data_dir / "bvh" / BVH_BANDAI[0])
    (segments,) = stick.bones(bandai, np.array([0]))
    root = bandai.positions[0, 0]  # joint_Root, on the floor below the hips: not a body bone
    assert not np.any(np.all(np.isclose(segments, root), axis=-1))
    assert np.all(np.linalg.norm(segments[:, 1] - segments[:, 0], axis=-1) > stick.MIN_BONE_M)
    assert len(segments) < bandai.skeleton.n_joints - 1


def trace(fig, gid: str) -> np.ndarray:
    """``(N, 2 or 3)`` the points of the line with id ``gid``."""
    (line,) = fig.findobj(lambda artist: artist.get_gid() == gid)
    return np.asarray(line.get_data_3d() if hasattr(line, "get_data_3d") else line.get_data()).T


def test_frame_window_limits_what_is_drawn(demo):
    start, stop = 100, 160
    directions = plot(demo, "directions", (start, stop))
    assert "frames 100 to 159" in directions.get_suptitle()
    for prefix in PAPER_COLOURS:
        assert len(trace(directions, f"{prefix}.trace")) == stop - start
    arrows = {int(arrow.get_gid().rsplit(".", 1)[1]) for arrow in with_gid(directions, "right_hand.arrow.")}
    assert min(arrows) == start and max(arrows) == stop - 1

    frontal = plot(demo, "frontal", (start, stop))
    right = trace(frontal, "right_hand.trace")
    assert len(right) == stop - start
    assert np.allclose(trace(frontal, "right_hand.start"), right[0])

    angle_ax = plot(demo, "angles", (start, stop)).axes[0]
    assert len(angle_ax.get_lines()) == 8
    for line in angle_ax.get_lines():
        assert np.allclose(line.get_xdata(), demo.times[start:stop])


def test_open_ended_and_single_frame_windows(demo):
    assert "frames 0 to 9" in plot(demo, "facing", (None, 10)).get_suptitle()
    last = demo.frames - 1
    assert f"frames {last - 9} to {last}" in plot(demo, "angles", (last - 9, None)).get_suptitle()
    for kind in KINDS:
        assert "frame 5 (0.17 s)" in plot(demo, kind, (5, 6)).get_suptitle()


@pytest.mark.parametrize("frames", [(5, 5), (10, 3), (-1, 10), (0, 10**6), (10**6, None)])
def test_bad_windows_raise_a_clear_error(demo, frames):
    with pytest.raises(OptionError) as caught:
        plot(demo, "directions", frames)
    assert isinstance(caught.value, ValueError)
    assert f"0 <= A < B <= {demo.frames}" in str(caught.value)


def test_unknown_kind_names_the_kinds(demo):
    expected = "unknown figure kind 'sphere': expected one of directions, facing, frontal, angles"
    with pytest.raises(OptionError, match=expected):
        plot(demo, "sphere")


def test_a_long_take_draws_every_frame_but_fewer_dots(tmp_path):
    motion, _ = routine(fps=275)
    assert motion.frames >= 10_000
    figures = {kind: plot(motion, kind) for kind in KINDS}
    for kind, fig in figures.items():
        save_figure(fig, tmp_path / f"{kind}.png")
    (line,) = with_gid(figures["directions"], "right_hand.trace")
    assert len(line.get_data_3d()[0]) == motion.frames
    assert motion.frames / line.get_markevery() <= MAX_DOTS


def test_save_formats_by_suffix(demo, tmp_path):
    fig = plot(demo, "angles", (0, 30))
    assert save_figure(fig, tmp_path / "a.PDF").read_bytes().startswith(b"%PDF")
    assert save_figure(fig, tmp_path / "deeper/a.png").read_bytes().startswith(b"\x89PNG\r\n\x1a\n")


def test_a_failing_save_leaves_the_old_file(demo, tmp_path, monkeypatch):
    fig = plot(demo, "angles", (0, 30))
    old = tmp_path / "figure.gif"
    old.write_bytes(b"old")
    with pytest.raises(OptionError, match=r"figure.gif: expected a figure file ending in \.png, \.svg, \.pdf"):
        save_figure(fig, old)
    assert old.read_bytes() == b"old"

    png = tmp_path / "figure.png"
    png.write_bytes(b"old")

    def half_written(handle, **_):
        handle.write(b"\x89PNG half")
        raise OSError("disk full")

    monkeypatch.setattr(fig, "savefig", half_written)
    with pytest.raises(OSError, match="disk full"):
        save_figure(fig, png)
    assert png.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["figure.gif", "figure.png"]
