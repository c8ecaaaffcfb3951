"""The marker readers on every marker file of the shared data: frame and marker counts, rate and
units as MANIFEST.tsv and the files' own headers state them, positions checked against an
independent parse (ezc3d's raw arrays, plain string splitting), gaps as NaN; the UI-PRMD
layout; truncated, empty and garbage files as one clear ``MotionFormatError``."""

from __future__ import annotations

import csv
import gzip
import shutil
import struct
import sys
from pathlib import Path

import ezc3d  # the test extra installs it, as the c3d extra does for users
import numpy as np
import pytest

from motionscope.errors import MotionFileNotFoundError, MotionFormatError, MotionscopeError, OptionError
from motionscope.io.c3d import C3dSupportMissing, read_c3d
from motionscope.io.marker_table import PLUG_IN_GAIT, marker_layout, names_a_marker_set, read_marker_table
from motionscope.io.markers import read_markers
from motionscope.io.qualisys_tsv import read_qualisys_tsv
from motionscope.io.trc import read_trc

C3D_FILES = ["ezc3d/Qualisys.c3d", "ezc3d/Vicon.c3d", "numediart/135_02.c3d", "numediart/85_02.c3d",
             "numediart/HDM_bd_05-01_01_120.c3d", "numediart/HDM_mm_01-02_03_120.c3d"]  # fmt: skip
TRC_FILES = ["motion_capture_walk.trc", "subject01_static.trc", "subject01_walk1.trc", "subject02_running.trc"]
TSV = "tsv/qualisys/man_heaven_six.tsv"
UI_PRMD = "ui-prmd/vicon/correct/m01_s01_e01_positions.txt.gz"


def manifest(data_dir: Path) -> dict[str, dict[str, str]]:
    """MANIFEST.tsv's rows by path."""
    with open(data_dir / "MANIFEST.tsv", newline="", encoding="utf-8") as table:
        return {row["path"]: row for row in csv.DictReader(table, delimiter="\t")}


def assert_gaps_only_where_missing(recording) -> None:
    """A marker is all NaN or all finite in a frame: a gap never leaves part of a point."""
    nan = np.isnan(recording.positions)
    assert (nan.all(axis=2) == nan.any(axis=2)).all()
    assert np.isfinite(recording.positions[~recording.missing]).all()


# ---------------------------------------------------------------- C3D


@pytest.mark.parametrize("name", C3D_FILES)
def test_every_c3d_reads_as_its_header_and_ezc3d_state(data_dir, name):
    path = data_dir / "c3d" / name
    row = manifest(data_dir)[f"c3d/{name}"]
    recording = read_c3d(path)
    raw = ezc3d.c3d(str(path))
    labels = raw["parameters"]["POINT"]["LABELS"]["value"]
    first, last = struct.unpack_from("<HH", path.read_bytes(), 6)  # header words 4 and 5
    assert recording.n_frames == last - first + 1 == raw["parameters"]["POINT"]["FRAMES"]["value"][0]
    assert recording.n_frames == int(row["frames"] or recording.n_frames)  # MANIFEST lists some
    assert recording.fps.value == float(row["fps"]) and recording.fps.how == "read"
    assert recording.labels == tuple(label.strip() for label in labels)
    assert recording.units.value == "mm" and recording.metres_per_unit == 0.001
    assert recording.up_axis is None  # X_SCREEN/Y_SCREEN are no up axis: Qualisys says -Z and stands on +Z
    assert recording.format == "c3d" and recording.path == str(path)
    # the positions are ezc3d's, (3, M, F) -> (F, M, 3), NaN exactly where the residual is negative
    points = raw["data"]["points"][:3].transpose(2, 1, 0)
    seen = raw["data"]["meta_points"]["residuals"][0].T >= 0
    np.testing.assert_array_equal(recording.positions[seen], points[seen])
    assert np.isnan(recording.positions[~seen]).all()
    np.testing.assert_array_equal(recording.missing, ~seen)
    assert_gaps_only_where_missing(recording)


def test_c3d_gaps_prefixes_unnamed_markers_and_analog_channels(data_dir):
    vicon = read_c3d(data_dir / "c3d/ezc3d/Vicon.c3d")
    assert vicon.missing.sum() == 305  # the frames Vicon marked with a residual of -1
    assert "38 analog channels at 2000 Hz ignored" in vicon.notes
    assert vicon.labels[8] == "Daphnee:ASISr"  # the subject's prefix is kept: the body strips it
    qualisys = read_c3d(data_dir / "c3d/ezc3d/Qualisys.c3d")
    assert "69 analog channels at 2000 Hz ignored" in qualisys.notes
    assert any("Y_SCREEN -Z" in note for note in qualisys.notes)
    hdm = read_c3d(data_dir / "c3d/numediart/HDM_bd_05-01_01_120.c3d")
    assert hdm.labels[:4] == ("*0", "*1", "*2", "Bastian:LFHD")
    assert not any("analog" in note for note in hdm.notes)


def test_a_c3d_point_at_exactly_zero_is_a_gap(data_dir, tmp_path):
    """Write (0, 0, 0) into marker 5 of frames 10 to 19 of a copy (float data: 16 bytes a
    point, X Y Z then the residual word, which stays): those points, and only they, are NaN."""
    source = data_dir / "c3d/numediart/85_02.c3d"
    data = bytearray(source.read_bytes())
    points, first_block = struct.unpack_from("<H", data, 2)[0], struct.unpack_from("<H", data, 16)[0]
    start = (first_block - 1) * 512
    for frame in range(10, 20):
        offset = start + frame * points * 16 + 5 * 16
        data[offset:offset + 12] = bytes(12)
    copy = tmp_path / "zeros.c3d"
    copy.write_bytes(bytes(data))
    recording, original = read_c3d(copy), read_c3d(source)
    expected = np.zeros_like(recording.missing)
    expected[10:20, 5] = True
    np.testing.assert_array_equal(recording.missing, expected)
    np.testing.assert_array_equal(recording.positions[~expected], original.positions[~expected])


def test_labels2_continue_the_labels_past_255_points():
    from motionscope.io.c3d import _labels

    point = {"LABELS": {"value": [f"M{i}" for i in range(255)]}, "LABELS2": {"value": ["M255", "M256", ""]}}
    labels, notes = _labels(point, 258)
    assert labels[:3] == ("M0", "M1", "M2") and labels[254:] == ("M254", "M255", "M256", "#258")
    assert notes == ("1 of 258 points have no label: named #N by their place",)


def test_a_c3d_that_promises_frames_it_has_not_is_refused(data_dir):
    with pytest.raises(MotionFormatError) as refused:
        read_c3d(data_dir / "c3d/ezc3d/Optotrak.c3d")
    message = str(refused.value)
    assert message.startswith(str(data_dir / "c3d/ezc3d/Optotrak.c3d"))
    assert "promises 1149 frames" in message and "holds 29" in message


@pytest.mark.parametrize("share", [0.0, 0.001, 0.05, 0.2, 0.5, 0.9, 0.999])
def test_a_truncated_c3d_is_one_clear_error(data_dir, tmp_path, share):
    """ezc3d itself reads a truncated copy without a word (fewer frames); the header's promise
    says it is cut."""
    data = (data_dir / "c3d/ezc3d/Vicon.c3d").read_bytes()
    copy = tmp_path / "cut.c3d"
    copy.write_bytes(data[: int(len(data) * share)])
    with pytest.raises(MotionFormatError, match=r"cut\.c3d: (not a C3D file|truncated|corrupt parameters)"):
        read_c3d(copy)


def refused_with_a_byte_changed(data_dir, tmp_path, after: bytes, offset: int, was: int, value: int) -> None:
    """85_02.c3d with the byte ``offset`` past the parameter name ``after`` (which must hold
    ``was``) set to ``value``: the reader refuses it as corrupt parameters."""
    data = bytearray((data_dir / "c3d/numediart/85_02.c3d").read_bytes())
    at = data.index(after, 512) + offset
    assert data[at] == was
    data[at] = value
    copy = tmp_path / "changed.c3d"
    copy.write_bytes(bytes(data))
    with pytest.raises(MotionFormatError, match="corrupt parameters"):
        read_c3d(copy)


def test_corrupt_c3d_parameters_are_refused_before_ezc3d_sees_them(data_dir, tmp_path):
    """A description length past its record made ezc3d hang (found by mutating 85_02.c3d): the
    parameter walk refuses it."""
    refused_with_a_byte_changed(data_dir, tmp_path, b"TRIAL", 5 + 2, 0, 165)  # past the group's offset field: its description length


def test_a_c3d_parameter_of_too_many_dimensions_is_refused_before_ezc3d_crashes_on_it(data_dir, tmp_path):
    """DISPLAY_SETS' two dimensions made 193 (found by mutating 85_02.c3d): ezc3d ends the
    process with a segmentation fault; C3D allows at most 7."""
    # past the name, its offset and its type: the dimensions
    refused_with_a_byte_changed(data_dir, tmp_path, b"DISPLAY_SETS", len("DISPLAY_SETS") + 2 + 1, 2, 193)


def test_a_c3d_parameter_turned_group_is_refused_before_ezc3d_crashes_on_it(data_dir, tmp_path):
    """MODEL_PARAMS's group id made negative (found by mutation): the record now reads as a
    group whose description ends long before the next record, and ezc3d ends the process with
    a segmentation fault. Every writer makes records contiguous: one that is not is refused."""
    refused_with_a_byte_changed(data_dir, tmp_path, b"MODEL_PARAMS", -1, 2, 140)  # the group id, before the name: -116 as int8


def test_c3d_without_ezc3d_says_how_to_install_it(data_dir, monkeypatch):
    monkeypatch.setitem(sys.modules, "ezc3d", None)  # import ezc3d now raises ImportError
    with pytest.raises(C3dSupportMissing, match=r'pip install "motionscope\[c3d\]"') as missing:
        read_c3d(data_dir / "c3d/numediart/85_02.c3d")
    assert isinstance(missing.value, MotionscopeError)


# ---------------------------------------------------------------- TRC


@pytest.mark.parametrize("name", TRC_FILES)
def test_every_trc_reads_as_its_header_states(data_dir, name):
    path = data_dir / "trc/opensim" / name
    row = manifest(data_dir)[f"trc/opensim/{name}"]
    lines = path.read_text().splitlines()
    header = dict(zip(lines[1].split(), lines[2].split()))
    count = int(header["NumMarkers"])
    recording = read_trc(path)
    assert recording.n_frames == int(header["NumFrames"]) == int(row["frames"])
    assert recording.fps.value == float(header["DataRate"]) == float(row["fps"])
    assert len(recording.labels) == count and recording.labels[0] == lines[3].split("\t")[2].strip()
    assert recording.units.value == header["Units"] == "mm"
    assert recording.up_axis.value == "+Y" and recording.up_axis.how == "default"
    rows = [line.split("\t") for line in lines[5:] if line.strip()]
    raw = np.array([[float(c) if c.strip() else np.nan for c in cells[2:2 + 3 * count]] for cells in rows]).reshape(-1, count, 3)
    gaps = np.isnan(raw).any(axis=2) | (raw == 0).all(axis=2)  # a blank cell, or a point written 0 0 0
    np.testing.assert_array_equal(recording.missing, gaps)
    np.testing.assert_array_equal(recording.positions[~gaps], raw[~gaps])
    assert_gaps_only_where_missing(recording)


def test_trc_blank_cells_are_gaps(data_dir, tmp_path):
    path = data_dir / "trc/opensim/subject01_walk1.trc"
    lines = path.read_text().splitlines()
    data_start = 6  # line 6 is blank in this file
    for frame in range(20, 30):  # marker 3 (0-based 2) not seen in frames 20 to 29
        cells = lines[data_start + frame].split("\t")
        cells[2 + 3 * 2:2 + 3 * 2 + 3] = ["", "", ""]
        lines[data_start + frame] = "\t".join(cells)
    copy = tmp_path / "gaps.trc"
    copy.write_text("\n".join(lines) + "\n")
    recording = read_trc(copy)
    expected = np.zeros((recording.n_frames, len(recording.labels)), dtype=bool)
    expected[20:30, 2] = True
    np.testing.assert_array_equal(recording.missing, expected)
    np.testing.assert_array_equal(recording.positions[~expected], read_trc(path).positions[~expected])


def test_a_trc_with_fewer_rows_than_numframes_is_refused(data_dir, tmp_path):
    lines = (data_dir / "trc/opensim/subject01_walk1.trc").read_text().splitlines()
    copy = tmp_path / "short.trc"
    copy.write_text("\n".join(lines[:100]) + "\n")
    with pytest.raises(MotionFormatError, match=r"short\.trc line 100: truncated: NumFrames promises 151 frames, the file holds 94"):
        read_trc(copy)
    cut = tmp_path / "cut.trc"
    cut.write_text("\n".join(lines[:50]) + "\n" + lines[50][:300] + "\n")
    with pytest.raises(MotionFormatError, match=r"cut\.trc line 51: expected 2 \+ 3 x 41 tab-separated cells .*, got \d+ cells"):
        read_trc(cut)


# ---------------------------------------------------------------- Qualisys TSV


def test_the_qualisys_tsv_reads_as_its_header_states(data_dir):
    path = data_dir / TSV
    lines = path.read_text().splitlines()
    header = {line.split("\t")[0]: line.split("\t")[1:] for line in lines[:10]}
    recording = read_qualisys_tsv(path)
    assert recording.n_frames == int(header["NO_OF_FRAMES"][0]) == int(manifest(data_dir)[TSV]["frames"]) == 3150
    assert recording.fps.value == float(header["FREQUENCY"][0]) == 60.0
    assert recording.labels == tuple(header["MARKER_NAMES"]) and len(recording.labels) == 27
    assert recording.units.value == "mm" and recording.units.how == "default"
    raw = np.array([[float(c) for c in line.split("\t")] for line in lines[10:]]).reshape(3150, 27, 3)
    zero = (raw == 0).all(axis=2)
    assert zero.sum() == 19  # the points Qualisys wrote as 0 0 0: not seen
    np.testing.assert_array_equal(recording.missing, zero)
    np.testing.assert_array_equal(recording.positions[~zero], raw[~zero])
    assert_gaps_only_where_missing(recording)


def test_a_newer_qualisys_tsv_with_trajectory_types_and_a_column_header(data_dir, tmp_path):
    """QTM's newer export: a TRAJECTORY_TYPES line, a ``Frame Time <name> X ...`` header and
    the frame and time leading every row; the same positions as the older export."""
    path = data_dir / TSV
    lines = path.read_text().splitlines()
    names = lines[9].split("\t")[1:]
    columns = ["Frame", "Time"] + [f"{name} {axis}" for name in names for axis in "XYZ"]
    rows = [f"{i + 1}\t{i / 60:.5f}\t{line}" for i, line in enumerate(lines[10:])]
    copy = tmp_path / "newer.tsv"
    copy.write_text("\n".join(lines[:10] + ["TRAJECTORY_TYPES\t" + "\t".join(["Measured"] * 27), "\t".join(columns)] + rows) + "\n")
    newer, older = read_qualisys_tsv(copy), read_qualisys_tsv(path)
    assert newer.labels == older.labels
    np.testing.assert_array_equal(newer.positions, older.positions)


def test_a_truncated_qualisys_tsv_is_refused(data_dir, tmp_path):
    lines = (data_dir / TSV).read_text().splitlines()
    copy = tmp_path / "short.tsv"
    copy.write_text("\n".join(lines[:1000]) + "\n")
    with pytest.raises(MotionFormatError, match=r"short\.tsv line 1000: truncated: NO_OF_FRAMES promises 3150 frames, the file holds 990"):
        read_qualisys_tsv(copy)
    headless = tmp_path / "headless.tsv"
    headless.write_text("\n".join(lines[10:20]) + "\n")
    with pytest.raises(MotionFormatError, match=r"header key NO_OF_MARKERS is missing: expected a number"):
        read_qualisys_tsv(headless)


# ---------------------------------------------------------------- plain tables, UI-PRMD


def ui_prmd_files(data_dir: Path) -> list[Path]:
    files = sorted((data_dir / "ui-prmd/vicon").glob("*/*.txt.gz"))
    assert len(files) == 294
    return files


def test_every_ui_prmd_take_reads_with_the_plug_in_gait_layout(data_dir):
    """39 markers, 100 Hz, mm, Z up, a point written 0 0 0 a gap; as the README checked: left
    markers lie to the body's left of their right partners, head markers above the trunk and
    legs (the arms may be raised above them), foot markers lowest."""
    rows = manifest(data_dir)
    layout = marker_layout("plug-in-gait")
    index = {name: i for i, name in enumerate(PLUG_IN_GAIT)}
    head = [index[m] for m in ("LFHD", "RFHD", "LBHD", "RBHD")]
    arms = [i for i, name in enumerate(PLUG_IN_GAIT) if name[1:] in ("SHO", "UPA", "ELB", "FRM", "WRA", "WRB", "FIN")]
    body = [i for i in range(len(PLUG_IN_GAIT)) if i not in head + arms]
    gaps = 0
    for path in ui_prmd_files(data_dir):
        recording = read_marker_table(path, layout)
        lines = gzip.decompress(path.read_bytes()).decode().splitlines()
        raw = np.array(",".join(lines).split(","), dtype=np.float64).reshape(len(lines), 39, 3)
        assert recording.n_frames == len(lines) == int(rows[str(path.relative_to(data_dir))]["frames"])
        assert recording.labels == PLUG_IN_GAIT and recording.fps.value == 100.0
        assert recording.units.value == "mm" and recording.up_axis.value == "+Z"
        zero = (raw == 0).all(axis=2)
        np.testing.assert_array_equal(recording.missing, zero)
        np.testing.assert_array_equal(recording.positions[~zero], raw[~zero])
        assert_gaps_only_where_missing(recording)
        gaps += zero.sum()
        seen = ~zero.all(axis=0)  # some takes miss a marker throughout (STRN, CLAV)
        pose = np.full((39, 3), np.nan)
        pose[seen] = np.nanmedian(recording.positions[:, seen], axis=0)
        forward = pose[[index["LASI"], index["RASI"]]].mean(axis=0) - pose[[index["LPSI"], index["RPSI"]]].mean(axis=0)
        left = np.cross([0, 0, 1], forward)
        for part in ("FHD", "SHO", "ELB", "WRA", "ASI", "KNE", "ANK", "TOE"):
            if seen[index["L" + part]] and seen[index["R" + part]]:
                assert (pose[index["L" + part]] - pose[index["R" + part]]) @ left > 0, (path.name, part)
        height = pose[:, 2]
        assert np.nanmin(height[head]) > np.nanmax(height[body]), path.name
        assert PLUG_IN_GAIT[int(np.nanargmin(height))][1:] in ("TOE", "HEE", "ANK"), path.name
    assert gaps > 0  # Vicon wrote the markers it did not see as 0 0 0: they are gaps, not the origin


def test_a_headerless_table_without_a_layout_says_how_to_give_one(data_dir):
    with pytest.raises(MotionFormatError, match=r"line 1: has no header row naming the markers.*"
                       r"--markers plug-in-gait --fps 100 --units mm"):
        read_markers(data_dir / UI_PRMD)


def test_a_layout_of_another_width_is_a_clear_error(data_dir, tmp_path):
    layout_file = tmp_path / "short.toml"
    layout_file.write_text("markers = [" + ", ".join(f'"{m}"' for m in PLUG_IN_GAIT[:38]) + "]\nfps = 100\n")
    with pytest.raises(MotionFormatError, match=r"positions\.txt\.gz line 1: expected 3 x 38 = 114 cells, X Y Z for each marker of "
                       r"the layout short\.toml, got 117 cells"):
        read_marker_table(data_dir / UI_PRMD, marker_layout(layout_file))


def test_a_toml_layout_and_the_options_over_it(data_dir, tmp_path):
    layout_file = tmp_path / "pig.toml"
    layout_file.write_text("markers = [" + ", ".join(f'"{m}"' for m in PLUG_IN_GAIT) + ']\nunits = "mm"\nup = "z"\nfps = 100\n')
    built_in = read_marker_table(data_dir / UI_PRMD, marker_layout("plug-in-gait"))
    from_file = read_marker_table(data_dir / UI_PRMD, marker_layout(layout_file))
    np.testing.assert_array_equal(from_file.positions, built_in.positions)
    assert from_file.labels == built_in.labels and from_file.up_axis.value == "+Z" and from_file.fps.value == 100
    slower = read_marker_table(data_dir / UI_PRMD, marker_layout(layout_file, fps=50, units="cm"))
    assert slower.fps.value == 50 and slower.units.value == "cm" and slower.metres_per_unit == 0.01
    assert "fps given" in slower.fps.note
    assert not names_a_marker_set(layout_file)  # a layout only: the body recognises the set from the labels
    assert names_a_marker_set("plug-in-gait")


@pytest.mark.parametrize(("text", "complaint"), [
    ('markers = "LFHD"\n', "markers must be a list of marker names"),
    ("fps = 'fast'\n", "fps = 'fast' is not a number"),
    ("rate = 100\n", "unknown key"),
    ("markers = [\n", "is not valid TOML"),
])  # fmt: skip
def test_a_bad_layout_file_is_an_option_error(tmp_path, text, complaint):
    layout_file = tmp_path / "bad.toml"
    layout_file.write_text(text)
    with pytest.raises(OptionError, match=complaint):
        marker_layout(layout_file)


def test_a_marker_set_name_that_is_no_layout_names_no_columns(data_dir, tmp_path):
    """``--markers qualisys-isb`` names the body's marker set: for a table whose header names
    the markers it is no error, for a headerless one it says which layouts there are."""
    with pytest.raises(MotionFormatError, match=r"no layout names them \(marker set 'qualisys-isb', which is no layout; "
                       r"built in: plug-in-gait\): give the marker order"):
        read_marker_table(data_dir / UI_PRMD, marker_layout("qualisys-isb"))
    table = tmp_path / "named.csv"
    table.write_text("Time,A_X,A_Y,A_Z\n0,1,2,3\n0.01,1,2,4\n")
    recording = read_marker_table(table, marker_layout("qualisys-isb"))
    assert recording.labels == ("A",) and recording.fps.value == pytest.approx(100)


def test_a_table_with_a_header_row_names_its_markers_and_its_time_gives_the_rate(data_dir, tmp_path):
    built_in = read_marker_table(data_dir / UI_PRMD, marker_layout("plug-in-gait"))
    lines = gzip.decompress((data_dir / UI_PRMD).read_bytes()).decode().splitlines()
    header = ["Frame", "Time"] + [f"{name}_{axis}" for name in PLUG_IN_GAIT for axis in "xyz"]
    rows = [f"{i},{i * 0.008:.3f},{line}" for i, line in enumerate(lines)]
    table = tmp_path / "named.csv"
    table.write_text("\n".join([",".join(header)] + rows) + "\n")
    recording = read_markers(table)
    assert recording.labels == PLUG_IN_GAIT and recording.units is None and recording.up_axis is None
    assert recording.fps.value == pytest.approx(125.0) and recording.fps.how == "read"
    np.testing.assert_array_equal(recording.positions, built_in.positions)


def test_a_whitespace_table_with_gaps_written_as_nan(data_dir, tmp_path):
    lines = gzip.decompress((data_dir / UI_PRMD).read_bytes()).decode().splitlines()
    cells = [line.split(",") for line in lines]
    for row in cells[5:8]:
        row[3:6] = ["NaN"] * 3  # marker 2 (RFHD) missing in frames 5 to 7
    table = tmp_path / "spaced.txt"
    table.write_text("\n".join(" ".join(row) for row in cells) + "\n")
    recording = read_markers(table, layout=marker_layout("plug-in-gait"))
    assert recording.missing.sum() == 3 and recording.missing[5:8, 1].all()


# ---------------------------------------------------------------- gzip, dispatch, errors


@pytest.mark.parametrize("name", ["c3d/numediart/85_02.c3d", "trc/opensim/subject01_walk1.trc", TSV])
def test_a_gzip_compressed_marker_file_reads_as_the_plain_one(data_dir, tmp_path, monkeypatch, name):
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path))  # where a .c3d.gz is decompressed
    packed = tmp_path / (Path(name).name + ".gz")
    packed.write_bytes(gzip.compress((data_dir / name).read_bytes()))
    plain, compressed = read_markers(data_dir / name), read_markers(packed)
    assert compressed.labels == plain.labels and compressed.fps == plain.fps
    np.testing.assert_array_equal(compressed.positions, plain.positions)
    assert compressed.path == str(packed)
    assert sorted(p.name for p in tmp_path.iterdir()) == [packed.name]  # no temporary left


def test_an_unknown_marker_type_and_a_missing_file(tmp_path):
    with pytest.raises(MotionFormatError, match=r"unknown marker file type '\.xyz': expected one of \.c3d \(C3D\), .*or any as \.gz"):
        read_markers(tmp_path / "walk.xyz")
    with pytest.raises(MotionFileNotFoundError, match="no such file"):
        read_markers(tmp_path / "walk.c3d.gz")


FORMAT_FILES = ["c3d/numediart/85_02.c3d", "trc/opensim/subject01_walk1.trc", TSV, UI_PRMD]


@pytest.mark.parametrize("name", FORMAT_FILES)
@pytest.mark.parametrize("share", [0.0, 0.02, 0.4, 0.77, 0.995])
def test_a_truncated_marker_file_reads_whole_frames_or_is_one_clear_error(data_dir, tmp_path, name, share):
    """C3D, TRC and TSV state their frame count, so a cut copy is refused; a plain table does
    not, so a copy cut at a row's end reads those rows and one cut inside a row is refused."""
    data = (data_dir / name).read_bytes()
    if name.endswith(".gz"):
        data = gzip.decompress(data)
    copy = tmp_path / Path(name).name.removesuffix(".gz")
    copy.write_bytes(data[: int(len(data) * share)])
    layout = marker_layout("plug-in-gait") if name == UI_PRMD else None
    try:
        recording = read_markers(copy, layout=layout)
    except MotionFormatError as error:
        assert str(error).startswith(str(copy)) and "\n" not in str(error)
        return
    assert name == UI_PRMD and data[: int(len(data) * share)].endswith(b"\n")
    assert recording.n_frames == data[: int(len(data) * share)].count(b"\n")


@pytest.mark.parametrize("suffix", [".c3d", ".trc", ".tsv", ".csv", ".c3d.gz", ".trc.gz", ".txt.gz"])
@pytest.mark.parametrize("content", [b"", b"\x00" * 700, bytes(range(256)) * 9, b"hello\nworld\n"])
def test_empty_and_garbage_files_are_one_clear_error(tmp_path, suffix, content):
    path = tmp_path / f"junk{suffix}"
    path.write_bytes(content)
    with pytest.raises(MotionFormatError) as refused:
        read_markers(path, layout=marker_layout("plug-in-gait"))
    assert str(refused.value).startswith(str(path)) and "\n" not in str(refused.value)


def test_a_corrupt_gzip_is_one_clear_error(data_dir, tmp_path):
    packed = (data_dir / UI_PRMD).read_bytes()
    cut = tmp_path / "cut.txt.gz"
    cut.write_bytes(packed[: len(packed) // 2])
    with pytest.raises(MotionFormatError, match=r"cut\.txt\.gz: not a readable gzip file"):
        read_markers(cut, layout=marker_layout("plug-in-gait"))
    flipped = bytearray(gzip.compress((data_dir / "c3d/numediart/85_02.c3d").read_bytes()))
    flipped[len(flipped) // 2] ^= 0xFF  # a byte of the deflate stream: bad data, or a CRC that fails
    bad = tmp_path / "flipped.c3d.gz"
    bad.write_bytes(bytes(flipped))
    with pytest.raises(MotionFormatError, match=r"flipped\.c3d\.gz: not a readable gzip file"):
        read_markers(bad)


def test_ezc3d_temporary_is_removed_when_reading_fails(data_dir, tmp_path, monkeypatch):
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    packed = tmp_path / "Optotrak.c3d.gz"
    with open(data_dir / "c3d/ezc3d/Optotrak.c3d", "rb") as plain, gzip.open(packed, "wb") as out:
        shutil.copyfileobj(plain, out)
    with pytest.raises(MotionFormatError, match=r"Optotrak\.c3d\.gz: truncated: the header promises 1149 frames"):
        read_markers(packed)
    assert list((tmp_path / "tmp").iterdir()) == []


def test_the_layout_file_documented_in_docs_reads_as_it_says(tmp_path):
    text = (Path(__file__).resolve().parents[1] / "docs/markers.md").read_text(encoding="utf-8")
    blocks = [part.split("```", 1)[0] for part in text.split("```toml\n")[1:]]
    block = next(b for b in blocks if b.startswith("markers = ["))  # the layout's, among the marker sets'
    layout_file = tmp_path / "documented.toml"
    layout_file.write_text(block)
    layout = marker_layout(layout_file)
    assert layout.names == ("LFHD", "RFHD", "LBHD", "RBHD", "C7")
    assert (layout.units, layout.up, layout.fps) == ("mm", "+Z", 100.0)


def test_a_c3d_header_pointing_at_block_0_is_no_c3d(data_dir, tmp_path):
    data = bytearray((data_dir / "c3d/numediart/85_02.c3d").read_bytes())
    data[0] = 0  # the parameter section's block: 1-based, so 0 is nowhere
    copy = tmp_path / "nowhere.c3d"
    copy.write_bytes(bytes(data))
    with pytest.raises(MotionFormatError, match=r"nowhere\.c3d: not a C3D file"):
        read_c3d(copy)


def test_an_infinite_coordinate_is_refused_with_its_line(data_dir, tmp_path):
    lines = gzip.decompress((data_dir / UI_PRMD).read_bytes()).decode().splitlines()
    cells = lines[3].split(",")
    cells[9] = "1e999"  # overflows to inf: no coordinate
    lines[3] = ",".join(cells)
    table = tmp_path / "far.txt"
    table.write_text("\n".join(lines) + "\n")
    with pytest.raises(MotionFormatError, match=r"far\.txt line 4: cell 10 is inf: expected a finite number or a blank"):
        read_markers(table, layout=marker_layout("plug-in-gait"))


MUTATED = 60  # mutated copies per format; scripts in /tmp found the C3D faults above with a few hundred


def mutated(data: bytes, rng: np.random.Generator, header_end: int) -> bytes:
    """``data`` with one mutation: bytes flipped (in the first ``header_end`` bytes, where a
    C3D's header and parameters are), a cut, an inserted token, a line deleted or repeated."""
    kind = rng.integers(5)
    copy = bytearray(data)
    if kind == 0:
        for at in rng.integers(0, min(header_end, len(copy)), size=rng.choice([1, 3, 10])):
            copy[at] = int(rng.integers(256))
        return bytes(copy)
    if kind == 1:
        return bytes(copy[: int(rng.integers(len(copy)))])
    if kind == 2:
        at = int(rng.integers(len(copy)))
        return bytes(copy[:at]) + [b"\t", b",", b"nan", b"1e999", b"\n", b"-", b"\x00"][int(rng.integers(7))] + bytes(copy[at:])
    lines = bytes(copy).split(b"\n")
    at = int(rng.integers(len(lines)))
    lines[at:at + 1] = [] if kind == 3 else [lines[at], lines[at]]
    return b"\n".join(lines)


@pytest.mark.parametrize("name", FORMAT_FILES)
def test_a_mutated_marker_file_reads_or_is_one_clear_error(data_dir, tmp_path, name):
    data = (data_dir / name).read_bytes()
    if name.endswith(".gz"):
        data = gzip.decompress(data)
    header_end = 512 * 18 if name.endswith(".c3d") else 2000
    rng = np.random.default_rng(12)
    copy = tmp_path / Path(name).name.removesuffix(".gz")
    for _ in range(MUTATED):
        copy.write_bytes(mutated(data, rng, header_end))
        try:
            recording = read_markers(copy, layout=marker_layout("plug-in-gait") if name == UI_PRMD else None)
        except MotionFormatError as error:
            assert str(error).startswith(str(copy)) and "\n" not in str(error)
            continue
        assert recording.positions.shape == (recording.n_frames, len(recording.labels), 3)
        assert_gaps_only_where_missing(recording)
