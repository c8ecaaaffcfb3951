"""Figures: every kind for real takes and the demo, the paper's colours, frame windows, saving."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from itertools import pairwise
from pathlib import Path

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgba_array
from matplotlib.lines import Line2D
from matplotlib.text import Text
from mpl_toolkits.mplot3d import Axes3D
from mpl_toolkits.mplot3d.art3d import Line3D
from PIL import Image

import motionscope
from motionscope.demo import routine
from motionscope.errors import OptionError
from motionscope.figures import KINDS, plot, save_figure, stick
from motionscope.figures.keyframes import STRIP_POSES
from motionscope.figures.style import FADE_PIECES, MAX_DOTS, spread
from motionscope.keyframes import extract_keyframes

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


def drawn(fig):
    """Lay ``fig`` out and draw it (Agg); returns the renderer, for window extents."""
    renderer = FigureCanvasAgg(fig).get_renderer()
    fig.draw(renderer)
    return renderer


def on_screen(line: Line2D) -> np.ndarray:
    """``(N, 2)`` pixels: where a drawn line's points are (a 3-D line's as projected)."""
    xy = line.get_xydata() if not isinstance(line, Line3D) else np.column_stack(line.get_data())
    xy = np.asarray(xy, dtype=float)
    return line.get_transform().transform(xy[np.isfinite(xy).all(axis=1)])


def check_layout(fig) -> None:
    """Nothing cut off or in the way: every text inside the figure, a 3-D panel's axis labels
    inside its panel, no legend over a data point."""
    renderer = drawn(fig)
    page = fig.bbox
    hidden = set()  # tick labels of ticks beyond the axis' limits, which are not drawn
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis, *((ax.zaxis,) if isinstance(ax, Axes3D) else ())):
            low, high = sorted(axis.get_view_interval())
            span = high - low
            for tick in axis.get_major_ticks():
                if not low - 1e-9 * span <= tick.get_loc() <= high + 1e-9 * span:
                    hidden |= {id(tick.label1), id(tick.label2)}
    for text in fig.findobj(Text):
        if text.get_visible() and text.get_text().strip() and id(text) not in hidden:
            box = text.get_window_extent(renderer)
            assert page.x0 - 1 <= box.x0 and box.x1 <= page.x1 + 1 and page.y0 - 1 <= box.y0 and box.y1 <= page.y1 + 1, \
                (text.get_text(), box, page)
    for ax in fig.axes:
        if isinstance(ax, Axes3D):
            panel = ax.get_window_extent(renderer)
            for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
                box = axis.label.get_window_extent(renderer)
                assert panel.x0 <= box.x0 and box.x1 <= panel.x1 and panel.y0 <= box.y0 and box.y1 <= panel.y1, \
                    (ax.get_title(), axis.label.get_text(), box, panel)
    legends = [*fig.legends, *(ax.get_legend() for ax in fig.axes if ax.get_legend())]
    for legend in legends:
        box = legend.get_window_extent(renderer)
        for ax in fig.axes:
            for line in ax.get_lines():
                if line.get_visible():
                    xy = on_screen(line)
                    inside = (xy[:, 0] > box.x0) & (xy[:, 0] < box.x1) & (xy[:, 1] > box.y0) & (xy[:, 1] < box.y1)
                    assert not inside.any(), (legend.get_texts()[0].get_text(), line.get_label(), line.get_gid())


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
        check_layout(fig)
        check_saved(fig, tmp_path, f"{name}_{kind}")


@pytest.mark.parametrize("kind", KINDS)
def test_every_kind_renders_the_demo(demo, kind, tmp_path):
    fig = plot(demo, kind)
    check_figure(fig, "demo")
    check_layout(fig)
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
        assert {f"{prefix}.trace.0", f"{prefix}.start", f"{prefix}.end"} <= set(gids)


def test_stick_figure_joins_body_joints_to_their_parents(demo, data_dir):
    (segments,) = stick.bones(demo, np.array([0]))
    assert len(segments) == demo.skeleton.n_joints - 1  # the demo's root is its waist; no bone is empty
    bandai = motionscope.load(data_dir / "bvh" / BVH_BANDAI[0])
    (segments,) = stick.bones(bandai, np.array([0]))
    root = bandai.positions[0, 0]  # joint_Root, on the floor below the hips: not a body bone
    assert not np.any(np.all(np.isclose(segments, root), axis=-1))
    assert np.all(np.linalg.norm(segments[:, 1] - segments[:, 0], axis=-1) > stick.MIN_BONE_M)
    assert len(segments) < bandai.skeleton.n_joints - 1


def pieces(fig, gid: str) -> list[Line2D]:
    """The lines ``gid.0``, ``gid.1``, ... of a faded trace, in order."""
    lines = fig.findobj(lambda artist: re.fullmatch(rf"{re.escape(gid)}\.\d+", artist.get_gid() or "") is not None)
    return sorted(lines, key=lambda line: int(line.get_gid().rsplit(".", 1)[1]))


def points(line: Line2D) -> np.ndarray:
    return np.asarray(line.get_data_3d() if hasattr(line, "get_data_3d") else line.get_data()).T


def trace(fig, gid: str) -> np.ndarray:
    """``(N, 2 or 3)`` the points of the line with id ``gid``, or of the faded trace ``gid.0``, ``gid.1``, ...
    (each piece shares its last point with the next)."""
    lines = fig.findobj(lambda artist: artist.get_gid() == gid)
    if lines:
        (line,) = lines
        return points(line)
    parts = [points(line) for line in pieces(fig, gid)]
    assert parts, gid
    for before, after in pairwise(parts):
        np.testing.assert_array_equal(before[-1], after[0])
    return np.concatenate([parts[0], *(part[1:] for part in parts[1:])])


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
    right = pieces(figures["directions"], "right_hand.trace")
    assert len(trace(figures["directions"], "right_hand.trace")) == motion.frames
    every = -(-motion.frames // MAX_DOTS)
    dotted, first = set(), 0
    for line in right:  # the pieces' dots fall on every every-th frame of the whole trace
        offset, step = line.get_markevery()
        dotted |= set(range(first + offset, first + len(points(line)), step))
        first += len(points(line)) - 1
    assert step == every and sorted(dotted) == list(range(0, motion.frames, every))
    assert len(dotted) <= MAX_DOTS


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


def strip_of(fig):
    (strip,) = [ax for ax in fig.axes if "keyframe pose" in ax.get_title()]
    return strip


@pytest.mark.parametrize("take", ["demo", "bvh/cmu/01_01.bvh", "bvh/bandai-2/dataset-2_raise-up-both-hands_normal_001.bvh"])
def test_the_keyframe_strip_shows_whole_poses_and_says_how_many(demo, data_dir, take):
    motion = demo if take == "demo" else motionscope.load(data_dir / take)
    keys = extract_keyframes(motion)
    fig = plot(motion, "keyframes", keyframes=keys)
    strip = strip_of(fig)
    shown = min(STRIP_POSES, len(keys.frames))
    assert len(keys.frames) > STRIP_POSES or take != "demo"
    expected = (f"{shown} of {len(keys.frames)} keyframe poses (evenly spread)" if shown < len(keys.frames)
                else "the only keyframe pose" if shown == 1 else f"all {shown} keyframe poses")
    assert strip.get_title().startswith(f"{expected} seen from the front")
    renderer = drawn(fig)
    panel = strip.get_window_extent(renderer)
    poses = sorted(with_gid(fig, "keyframes.pose."), key=lambda c: int(c.get_gid().rsplit(".", 1)[1]))
    assert len(poses) == shown
    boxes = []
    for pose in poses:  # every bone of every pose inside the panel, raised arms and all
        xy = strip.transData.transform(np.concatenate(pose.get_segments()))
        assert np.all((xy >= [panel.x0, panel.y0]) & (xy <= [panel.x1, panel.y1])), pose.get_gid()
        boxes.append((xy.min(axis=0), xy.max(axis=0)))
    for (_, right_end), (left_end, _) in pairwise(boxes):  # side by side, in order, apart
        assert right_end[0] < left_end[0]
    top = max(high[1] for _, high in boxes)
    bottom = min(low[1] for low, _ in boxes)
    assert (top - bottom) / panel.height > 0.75, "a gap above or below the poses"
    # Each pose's frame and time under it, clear of the axis label.
    label = strip.xaxis.label.get_window_extent(renderer)
    ticks = [t for t in strip.get_xticklabels() if t.get_text()]
    assert [t.get_text().split("\n")[0] for t in ticks] == [str(f) for f in keys.frames[spread(range(len(keys.frames)), STRIP_POSES)]] \
        if shown < len(keys.frames) else [str(f) for f in keys.frames]
    for tick in ticks:
        assert not tick.get_window_extent(renderer).overlaps(label), tick.get_text()
    # The legends stand beside their panels, clear of every panel.
    for ax in fig.axes:
        if ax.get_legend():
            box = ax.get_legend().get_window_extent(renderer)
            assert not any(box.overlaps(other.get_window_extent(renderer)) for other in fig.axes), ax.get_title()


def test_a_window_with_few_keyframes_shows_them_all(demo):
    keys = extract_keyframes(demo)
    fig = plot(demo, "keyframes", (0, 200), keyframes=keys)
    inside = int(np.sum(keys.frames < 200))
    assert 0 < inside <= STRIP_POSES
    assert strip_of(fig).get_title().startswith(f"all {inside} keyframe poses")


@pytest.mark.parametrize("kind, gids", [
    ("directions", ("right_hand.trace", "left_hand.trace", "body_front.trace")),
    ("frontal", ("right_hand.trace", "left_hand.trace", "left_hand.mirrored")),
])
def test_traces_fade_in_with_time(demo, kind, gids):
    fig = plot(demo, kind)
    for gid in gids:
        lines = pieces(fig, gid)
        alphas = [line.get_alpha() for line in lines]
        assert len(lines) == FADE_PIECES and alphas[-1] == 1.0
        assert alphas[0] < 0.2 and all(a < b for a, b in pairwise(alphas)), (gid, alphas)
        assert len(trace(fig, gid)) == demo.frames
    assert any("fainter the earlier" in ax.get_title() for ax in fig.axes)
