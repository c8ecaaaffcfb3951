"""Every command on real takes with frames left missing (markers lost too long to fill): each
shows the missing frames as missing (no invented value, no NaN in JSON, the viewer marks them,
plots break there) or says in one line what is missing.

The takes: UI-PRMD's m01_s05_e01 (STRN lost in frames 0-16: the thorax and all above it
missing, the pelvis and legs present), m10_s03_e01 (LASI and RASI lost in frames 0-9: the whole
body missing) and the Qualisys sample man_heaven_six.tsv (Radius-L lost in frames 2815-2829)."""

from __future__ import annotations

import base64
import csv
import json

import numpy as np
import pyarrow.parquet as pq
import pytest

import motionscope
from motionscope.comparison.run import compare
from motionscope.errors import frame_ranges
from motionscope.features.angles import bone_angle_rates
from motionscope.features.symmetry import symmetry_summary
from motionscope.features.table import feature_table
from motionscope.figures import compare_figure, plot
from motionscope.figures.compare import difference_strip
from motionscope.keyframes import extract_keyframes
from motionscope.viewer import write_viewer
from motionscope.viewer.comparison import comparison_payload, write_comparison
from motionscope.viewer.payload import MISSING_STEP, viewer_payload
from tests.command import motionscope as run_cli
from tests.command import one_line_error

READING = ("--markers", "plug-in-gait", "--fps", "100", "--units", "mm")
PRMD = {"markers": "plug-in-gait", "fps": 100.0, "units": "mm"}
THORAX_LOST = "ui-prmd/vicon/correct/m01_s05_e01_positions.txt.gz"
PELVIS_LOST = "ui-prmd/vicon/correct/m10_s03_e01_positions.txt.gz"
COMPLETE = "ui-prmd/vicon/correct/m01_s01_e01_positions.txt.gz"
QUALISYS = "tsv/qualisys/man_heaven_six.tsv"


def runs_of(mask: np.ndarray) -> list[list[int]]:
    return [list(run) for run in frame_ranges(np.flatnonzero(mask))]


@pytest.fixture(scope="module")
def thorax_lost(data_dir) -> motionscope.Motion:
    motion = motionscope.load(data_dir / THORAX_LOST, **PRMD)
    assert runs_of(motion.missing_frames) == [[0, 16]]  # the take the tests below are about
    return motion


@pytest.fixture(scope="module")
def pelvis_lost(data_dir) -> motionscope.Motion:
    motion = motionscope.load(data_dir / PELVIS_LOST, **PRMD)
    assert runs_of(motion.missing_frames) == [[0, 9]] and np.isnan(motion.positions[:10]).all()
    return motion


@pytest.mark.parametrize(("name", "reading", "runs"), [
    (THORAX_LOST, READING, [[0, 16]]), (PELVIS_LOST, READING, [[0, 9]]), (QUALISYS, (), [[2815, 2829]]),
])
def test_info_names_the_frames_left_missing(data_dir, name, reading, runs):
    facts = json.loads(run_cli("info", data_dir / name, *reading, "--json").stdout)
    assert facts["markers"]["missing_frames"] == [{"first": a, "last": b} for a, b in runs]
    text = run_cli("info", data_dir / name, *reading)
    assert text.returncode == 0 and "Traceback" not in text.stderr
    count = sum(b - a + 1 for a, b in runs)
    assert f"{runs[0][0]}-{runs[0][1]} ({count} of {facts['frames']}; markers lost too long to fill)" in " ".join(text.stdout.split())


@pytest.mark.parametrize(("name", "reading"), [(THORAX_LOST, READING), (QUALISYS, ())])
def test_exported_positions_leave_exactly_the_missing_cells_empty_in_csv_and_nan_in_parquet(data_dir, tmp_path, name, reading):
    motion = motionscope.load(data_dir / name, **(PRMD if reading else {}))
    for suffix in ("csv", "parquet"):
        result = run_cli("export", data_dir / name, *reading, "-o", tmp_path / f"out.{suffix}")
        assert result.returncode == 0, result.stderr
    with open(tmp_path / "out.csv", newline="") as handle:
        header, *rows = list(csv.reader(handle))
    empty = np.array([[cell == "" for cell in row] for row in rows])
    lost = np.isnan(motion.positions).reshape(motion.n_frames, -1)  # per joint and axis, after frame and time
    assert lost.any() and np.array_equal(empty[:, 2:], lost) and not empty[:, :2].any()
    assert not empty[~motion.missing_frames].any()  # a frame present has every cell
    parquet = pq.read_table(tmp_path / "out.parquet")
    assert parquet.column_names == header
    values = np.column_stack([np.asarray(parquet.column(name), dtype=np.float64) for name in header[2:]])
    assert np.array_equal(np.isnan(values), lost)


@pytest.mark.parametrize(("name", "after"), [(THORAX_LOST, 17), (PELVIS_LOST, 10)])
def test_the_features_csv_is_empty_exactly_where_a_feature_is_missing(data_dir, tmp_path, name, after):
    """Nothing after the gap is missing (a speed also in the frame after it); before, a pelvis
    lost in the first frames made the heading, and with it 7 of the 50 columns, NaN in every frame."""
    motion = motionscope.load(data_dir / name, **PRMD)
    result = run_cli("features", data_dir / name, *READING, "-o", tmp_path / "features.csv")
    assert result.returncode == 0, result.stderr
    names, table = feature_table(motion)
    with open(tmp_path / "features.csv", newline="") as handle:
        header, *rows = list(csv.reader(handle))
    assert header == names
    empty = np.array([[cell == "" for cell in row] for row in rows])
    assert np.array_equal(empty, np.isnan(table))
    assert empty[:after].any(axis=0).sum() > len(names) // 2  # the loss reaches most features
    assert not empty[after + 1 :].any()


def test_writing_bvh_is_a_one_line_error_naming_the_missing_frames(data_dir, tmp_path):
    line = one_line_error(run_cli("export", data_dir / THORAX_LOST, *READING, "-o", tmp_path / "out.bvh"))
    assert "frames 0-16 missing (17 of 339): writing BVH needs every frame" in line
    assert not (tmp_path / "out.bvh").exists()


def test_keyframes_of_every_method_skip_the_missing_frames_and_say_so(data_dir, tmp_path):
    for method in ("paper", "robust", "simplify"):
        result = run_cli("keyframes", data_dir / PELVIS_LOST, *READING, "--method", method, "-o", tmp_path / f"{method}.json")
        assert result.returncode == 0, result.stderr
        found = json.loads((tmp_path / f"{method}.json").read_text())
        assert found["keyframes"] and min(found["keyframes"]) >= 10, method
        assert found["parameters"]["stretches"] == [[10, found["n_frames"]]]
        assert "frames 0-9 missing (markers lost too long to fill)" in found["notes"][0]


def test_symmetry_is_measured_over_the_frames_present_and_names_those_skipped(data_dir, thorax_lost):
    """Over the frames present it is the symmetry of the stretch without the missing frames: no
    NaN mean, no invented index (the summary said index 1.000 and NaN means before)."""
    summary = symmetry_summary(thorax_lost)
    alone = symmetry_summary(thorax_lost.segment(17, thorax_lost.n_frames))
    assert summary["skipped"] == [[0, 16]] and alone["skipped"] == []
    for key in ("mean_height_diff_m", "mean_abs_height_diff_m", "mean_mirror_distance_m", "symmetry_index", "lag_correlation"):
        assert np.isfinite(summary[key]) and summary[key] == pytest.approx(alone[key], rel=1e-9, abs=1e-12), key
    assert summary["symmetry_index"] < 0.999
    assert (summary["lag_s"], summary["lag_note"]) == (alone["lag_s"], alone["lag_note"])
    whole_body = symmetry_summary(motionscope.load(data_dir / PELVIS_LOST, **PRMD), segments=[(0, 10), (5, 60)])
    assert whole_body["skipped"] == [[0, 9]]
    none, some = whole_body["segments"]
    assert np.isnan(none["symmetry_index"]) and none["lag_note"] == "no frame has both hands"  # no frame present
    assert np.isfinite(some["symmetry_index"])
    table = run_cli("symmetry", data_dir / PELVIS_LOST, *READING, "--segments", "0:10,5:60")
    none_row = next(line for line in table.stdout.splitlines() if "0-10" in line)
    assert "nan" not in table.stdout.lower() and none_row.count("missing") == 3  # no frame of 0-10 present
    text = run_cli("symmetry", data_dir / THORAX_LOST, *READING, "--json")
    assert "NaN" not in text.stdout and json.loads(text.stdout)["skipped"] == [[0, 16]]
    assert "frames left missing (markers lost too long to fill; motionscope info lists the gaps): frames 0-16" in " ".join(
        run_cli("symmetry", data_dir / THORAX_LOST, *READING).stdout.split())


def _nan_frames(line, motion) -> np.ndarray:
    """The frames (from the line's x, times in seconds) where the line's y is NaN."""
    x, y = (np.asarray(values, dtype=np.float64) for values in line.get_data())
    return np.rint(x[np.isnan(y)] * motion.fps).astype(int)


def test_the_figures_break_their_lines_and_shade_exactly_the_missing_frames(thorax_lost):
    missing = np.flatnonzero(thorax_lost.missing_frames)
    frontal = plot(thorax_lost, "frontal")
    time_ax = frontal.axes[1]
    (height,) = [line for line in time_ax.get_lines() if line.get_label().startswith("height difference")]
    assert np.array_equal(_nan_frames(height, thorax_lost), missing)
    (shade,) = [patch for patch in time_ax.patches if patch.get_gid() == "missing.0"]
    box = shade.get_bbox()  # the frames 0-16, each the half frame either side of its time
    assert (box.x0, box.x1) == pytest.approx((-0.5 / thorax_lost.fps, 16.5 / thorax_lost.fps))
    assert time_ax.get_xlim()[0] == 0.0
    assert "frames 0-16 missing (markers lost too long to fill): not drawn" in frontal.texts[0].get_text()
    angles = plot(thorax_lost, "angles")
    lost = bone_angle_rates(thorax_lost).angles_deg
    for k, line in enumerate(angles.axes[0].get_lines()[: lost.shape[1]]):
        assert np.array_equal(_nan_frames(line, thorax_lost), np.flatnonzero(np.isnan(lost[:, k])))
        assert set(_nan_frames(line, thorax_lost)) <= set(missing)
    directions = plot(thorax_lost, "directions")  # crashed on NaN axis limits before
    poses = [ax.get_title() for ax in directions.axes[:4]]
    assert poses[0] == "frame 17 (0.17 s)" and all(int(title.split()[1]) >= 17 for title in poses)
    assert plot(thorax_lost, "facing") is not None and plot(thorax_lost, "keyframes") is not None


def test_a_figure_of_a_window_wholly_missing_is_a_one_line_error(data_dir, tmp_path):
    line = one_line_error(run_cli("plot", data_dir / THORAX_LOST, *READING, "--kind", "directions", "--frames", "0:10",
                                  "-o", tmp_path / "d.png"))
    assert "frames 0:10: every frame of the window is missing" in line and not (tmp_path / "d.png").exists()
    result = run_cli("plot", data_dir / THORAX_LOST, *READING, "--kind", "directions", "--frames", "0:30", "-o", tmp_path / "d.png")
    assert result.returncode == 0, result.stderr


def test_the_stick_figure_keeps_bones_whose_joints_are_missing_in_some_frames(thorax_lost, data_dir):
    from motionscope.stick import body_bones

    complete = motionscope.load(data_dir / COMPLETE, **PRMD)
    assert body_bones(thorax_lost).tolist() == body_bones(complete).tolist()  # before, the whole upper body was dropped


def _steps(entry: dict) -> np.ndarray:
    return np.frombuffer(base64.b64decode(entry["data"]), dtype="<i2").reshape(entry["shape"])


def test_the_viewer_payload_marks_exactly_the_missing_frames(pelvis_lost, thorax_lost):
    for motion in (pelvis_lost, thorax_lost):
        payload = viewer_payload(motion, extract_keyframes(motion))
        assert payload["missing_frames"] == runs_of(motion.missing_frames)
        steps = _steps(payload["positions"])
        assert np.array_equal(steps == MISSING_STEP, np.isnan(motion.positions))
        decoded = np.asarray(payload["positions"]["origin"]) + payload["positions"]["step"] * steps
        present = ~np.isnan(motion.positions)
        assert np.abs(decoded[present] - motion.positions[present]).max() <= payload["positions"]["step"] / 2 + 1e-12
        for side in ("right", "left"):
            assert np.array_equal((_steps(payload["directions"][side]) == MISSING_STEP).all(axis=1), motion.missing_frames)
        json.loads(json.dumps(payload), parse_constant=lambda name: pytest.fail(f"{name} in the payload"))


@pytest.mark.parametrize("who", ["take", "reference"])
def test_compare_with_a_gapped_take_on_either_side_draws_and_pages_it_as_missing(data_dir, tmp_path, thorax_lost, who):
    complete = motionscope.load(data_dir / COMPLETE, **PRMD)
    reference, take = (complete, thorax_lost) if who == "take" else (thorax_lost, complete)
    result = compare(reference, take)
    assert result.skipped == {who: [(0, 16)]}
    names, strip = difference_strip(result)
    paired = np.zeros(strip.shape[1], bool)  # the same rate: a strip column is a take frame
    paired[result.alignment.take] = True
    assert np.array_equal(np.isnan(strip).all(axis=0), ~paired) and not np.isnan(strip[:, paired]).any()  # blank, not 0 deg
    assert not paired[take.missing_frames[: len(paired)]].any()
    assert compare_figure(result) is not None
    payload = comparison_payload(result)
    assert payload[who]["missing_frames"] == [[0, 16]]
    for name in names:
        missing = _steps(payload["differences_deg"][name]) == MISSING_STEP
        assert np.array_equal(missing, take.missing_frames)
    json.loads(json.dumps(payload), parse_constant=lambda name: pytest.fail(f"{name} in the payload"))
    files = (data_dir / COMPLETE, data_dir / THORAX_LOST) if who == "take" else (data_dir / THORAX_LOST, data_dir / COMPLETE)
    text = run_cli("compare", *files, *READING, "--json", "--plot", tmp_path / "c.png", "--html", tmp_path / "c.html")
    assert text.returncode == 0 and "Traceback" not in text.stderr and "warning" not in text.stderr, text.stderr
    assert json.loads(text.stdout)["skipped"] == {who: [[0, 16]]}


def test_the_viewer_marks_the_missing_frames_and_draws_only_what_is_there(page_for, tmp_path, pelvis_lost):
    viewer = page_for(write_viewer(pelvis_lost, tmp_path / "gapped.html"))
    assert viewer.evaluate("() => window.motionscope.missingFrames") == [[0, 9]]
    viewer.evaluate("() => window.motionscope.seek(3)")
    note = viewer.page.locator("#missing-note")
    assert note.is_visible() and "frame 3: markers missing (frames 0–9" in note.text_content()
    assert "missing" in viewer.page.locator("#height-diff").text_content()
    assert all(np.isnan(joint).all() for joint in viewer.evaluate("() => window.motionscope.pose(3)"))
    assert "frames missing0–9 (10 of" in viewer.page.locator("#facts").text_content()
    viewer.evaluate("() => window.motionscope.seek(60)")
    assert not note.is_visible()
    pose = np.array(viewer.evaluate("() => window.motionscope.pose(60)"))
    assert np.isfinite(pose).all() and np.abs(pose - pelvis_lost.positions[60]).max() < 0.002
    viewer.evaluate("() => { window.motionscope.facing = true; window.motionscope.seek(0); window.motionscope.play(); }")
    viewer.page.wait_for_function("() => window.motionscope.frame > 20")
    assert np.isfinite(viewer.evaluate("() => window.motionscope.camera.azimuth"))
    assert not viewer.problems


def test_the_comparison_page_of_a_gapped_take_opens_without_a_problem(page_for, tmp_path, data_dir, thorax_lost):
    result = compare(motionscope.load(data_dir / COMPLETE, **PRMD), thorax_lost)
    viewer = page_for(write_comparison(result, tmp_path / "compare.html"))
    for frame in (5, 100):
        viewer.evaluate(f"() => window.motionscope.seek({frame})")
    assert not viewer.problems


@pytest.mark.parametrize(("name", "options"), [(THORAX_LOST, PRMD), (PELVIS_LOST, PRMD), (QUALISYS, {})])
def test_the_joints_marked_missing_are_those_forward_kinematics_leaves_nan_or_without_a_rotation(data_dir, name, options):
    """``missing_joints`` (a mask passed down the tree) against forward kinematics run here."""
    from motionscope.channels import global_poses
    from motionscope.markers.body import missing_joints

    motion = motionscope.load(data_dir / name, **options)
    skeleton, values = motion.skeleton, motion.channel_values
    positions, _ = global_poses(skeleton, values, with_orientations=False)
    no_channel = np.stack([np.isnan(values[:, start : start + len(channels)]).any(axis=1)
                           for start, channels in zip(skeleton.channel_starts, skeleton.channels, strict=True)], axis=1)
    expected = np.isnan(positions).any(axis=2) | no_channel
    assert expected.any() and not expected.all()  # the take has joints missing in some frames only
    np.testing.assert_array_equal(missing_joints(skeleton, values), expected)
    np.testing.assert_array_equal(motion.missing_frames, expected.any(axis=1))
