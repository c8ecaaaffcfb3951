"""BVH: every real file loads plausibly, round trips, and bad input gets a clear error."""

from __future__ import annotations

import os
import re

import numpy as np
import pytest

import motionscope
from motionscope.errors import MotionFileNotFoundError, MotionFormatError
from motionscope.io.bvh import read_bvh, write_bvh
from motionscope.roles import resolve_roles
from tests.bvh_text import chain_bvh


def all_bvh(data_dir):
    files = sorted((data_dir / "bvh").rglob("*.bvh"))
    assert len(files) > 250, f"expected the shared BVH corpus, found {len(files)} files"
    return files


@pytest.mark.parametrize(
    "relative, frames, fps, units",
    [
        ("bvh/cmu/01_01.bvh", 2752, 120.0, "asf"),
        ("bvh/bandai-1/dataset-1_bow_active_001.bvh", 128, 30.0, "cm"),
        ("bvh/misc/AV_8Walk_Meredith_HVHA_Rep1.bvh", 1064, 120.005, "in"),
        ("bvh/misc/example.bvh", 2, 30.0, "in"),
        ("bvh/misc/test_freebvh.bvh", 69, 30.0, "cm"),
        ("bvh/misc/test_mocapbank.bvh", 455, 30.0, "cm"),
    ],
)
def test_header_facts(data_dir, relative, frames, fps, units):
    motion = motionscope.load(data_dir / relative)
    assert motion.frames == frames
    assert motion.fps == pytest.approx(fps, rel=1e-4)
    assert motion.source.units.value == units


ROLES = {
    "bvh/cmu/01_01.bvh": dict(
        waist="Hips", back="Spine1", head="Head", left_clavicle="LeftShoulder", left_shoulder="LeftArm",
        left_elbow="LeftForeArm", left_wrist="LeftHand", left_hip="LeftUpLeg", left_knee="LeftLeg",
        left_ankle="LeftFoot", left_toe="LeftToeBase", right_shoulder="RightArm", right_wrist="RightHand",
    ),
    "bvh/bandai-1/dataset-1_bow_active_001.bvh": dict(
        waist="Hips", back="Chest", neck="Neck", head="Head", left_clavicle="Shoulder_L",
        left_shoulder="UpperArm_L", left_elbow="LowerArm_L", left_wrist="Hand_L", left_hip="UpperLeg_L",
        left_knee="LowerLeg_L", left_ankle="Foot_L", right_shoulder="UpperArm_R", right_wrist="Hand_R",
    ),
    "bvh/misc/test_freebvh.bvh": {
        "waist": "mixamorig:Hips", "back": "mixamorig:Spine2", "left_clavicle": "mixamorig:LeftShoulder",
        "left_shoulder": "mixamorig:LeftArm", "left_wrist": "mixamorig:LeftHand",
        "right_ankle": "mixamorig:RightFoot",
    },
    "bvh/misc/test_mocapbank.bvh": dict(
        back="Chest2", left_clavicle="LeftCollar", left_shoulder="LeftShoulder", left_elbow="LeftElbow",
        left_wrist="LeftWrist", left_hip="LeftHip", left_ankle="LeftAnkle", right_shoulder="RightShoulder",
    ),
    "bvh/misc/example.bvh": dict(
        back="Chest", left_clavicle="LeftCollar", left_shoulder="LeftUpArm", left_elbow="LeftLowArm",
        left_wrist="LeftHand", right_knee="RightLowLeg",
    ),
    "bvh/misc/AV_8Walk_Meredith_HVHA_Rep1.bvh": dict(
        back="Spine", left_clavicle="LeftShoulder", left_shoulder="LeftArm", left_wrist="LeftHand",
    ),
}


@pytest.mark.parametrize("relative", sorted(ROLES))
def test_roles_of_each_dialect(data_dir, relative):
    roles = motionscope.load(data_dir / relative).roles
    for role, joint in ROLES[relative].items():
        assert roles[role] == joint, role


def test_role_override_and_missing_role_error(data_dir):
    path = data_dir / "bvh/cmu/01_01.bvh"
    roles = motionscope.load(path, roles={"left_wrist": "LeftFingerBase"}).roles
    assert roles["left_wrist"] == "LeftFingerBase" and roles.how("left_wrist") == "given"
    assert roles.how("left_elbow") == "inferred"
    elbow = motionscope.load(path, roles={"left_elbow": "LeftArm"}).roles
    assert elbow["left_shoulder"] == "LeftShoulder"  # the hierarchy follows the given elbow
    with pytest.raises(motionscope.RoleError, match="lacks; similar: LeftHand"):
        motionscope.load(path, roles={"left_wrist": "LeftHnd"})
    raw = read_bvh(data_dir / "bvh/misc/example.bvh")
    with pytest.raises(motionscope.RoleError, match="left_toe.*could be"):
        resolve_roles(raw.skeleton).index("left_toe")


def test_overrides_of_up_units_and_fps(data_dir):
    path = data_dir / "bvh/bandai-1/dataset-1_bow_active_001.bvh"
    inferred = motionscope.load(path)
    with pytest.warns(motionscope.UnitsWarning, match=r"'mm' make the body 0.156 m tall.*'cm', which gives 1.56 m"):
        given = motionscope.load(path, up="y", units="mm", fps=60)
    assert given.source.up_axis.how == given.source.units.how == given.source.fps.how == "given"
    assert given.fps == 60 and given.duration_s == pytest.approx(inferred.duration_s / 2, rel=1e-5)
    np.testing.assert_allclose(given.positions * 10, inferred.positions, atol=1e-12)
    sideways = motionscope.load(path, up="+Z")
    assert np.ptp(sideways.positions[..., 2]) < np.ptp(inferred.positions[..., 2]) / 2


@pytest.mark.parametrize(
    "relative",
    ["bvh/cmu/01_01.bvh", "bvh/bandai-1/dataset-1_bow_active_001.bvh", "bvh/misc/test_mocapbank.bvh",
     "bvh/misc/test_freebvh.bvh", "bvh/misc/example.bvh"],
)
def test_round_trip_is_exact(data_dir, tmp_path, relative):
    original = read_bvh(data_dir / relative)
    out = tmp_path / "again.bvh"
    write_bvh(out, original.skeleton, original.channel_values, original.fps.value)
    again = read_bvh(out)
    assert again.skeleton.names == original.skeleton.names
    assert again.skeleton.channels == original.skeleton.channels
    np.testing.assert_array_equal(again.skeleton.parents, original.skeleton.parents)
    np.testing.assert_array_equal(again.skeleton.offsets, original.skeleton.offsets)
    np.testing.assert_array_equal(again.channel_values, original.channel_values)
    assert again.fps.value == pytest.approx(original.fps.value, rel=1e-12)


def test_dialects_tabs_crlf_and_frame_time_spelling(tmp_path):
    text, values = chain_bvh("ZXY", frames=5)
    text = text.replace("Frame Time: ", "Frame Time:\t").replace("Frames: 5", "Frames:    5")
    crlf = tmp_path / "crlf.bvh"
    crlf.write_bytes(text.replace("\n", "\r\n").replace(" ", "\t").replace("Frame\tTime", "Frame Time").encode())
    np.testing.assert_allclose(read_bvh(crlf).channel_values, values)


def bad_file(tmp_path, edit) -> tuple:
    text, _ = chain_bvh("ZXY", frames=4)
    lines = text.splitlines()
    path = tmp_path / "bad.bvh"
    path.write_text("\n".join(edit(lines)) + "\n")
    return path, lines


FIRST_ROW = 32  # 0-based index of the first frame's line in chain_bvh's text (line 33)


@pytest.mark.parametrize(
    "edit, line, expected",
    [
        (lambda ls: ls[:29], 29, "no MOTION block"),
        (lambda ls: ls[:-1], FIRST_ROW + 4, r"truncated: 'Frames: 4' but only 3 rows"),
        (lambda ls: ls[: FIRST_ROW] + [ls[FIRST_ROW] + " 1.0"] + ls[FIRST_ROW + 1 :], FIRST_ROW + 1, "expected 15 values .*got 16"),
        (lambda ls: ls[: FIRST_ROW] + [ls[FIRST_ROW].rsplit(" ", 1)[0]] + ls[FIRST_ROW + 1 :], FIRST_ROW + 1, "expected 15 values .*got 14"),
        (lambda ls: ls[: FIRST_ROW + 2] + [ls[FIRST_ROW + 2].replace(" ", " abc ", 1).rsplit(" ", 1)[0]] + ls[FIRST_ROW + 3 :], FIRST_ROW + 3, "value 2 is 'abc': expected a number"),
        (lambda ls: [l.replace("Zrotation", "Zrot", 1) if l.strip().startswith("CHANNELS") else l for l in ls], 5, "unknown channel 'Zrot'"),
        (lambda ls: [l for i, l in enumerate(ls) if i != 18], 28, "unbalanced braces: the hierarchy ends with a '\\{' left open"),
        (lambda ls: ls[:29] + ["}"] + ls[29:], 30, "unbalanced braces"),
        (lambda ls: [l.replace("JOINT C", "JOINT A") for l in ls], 20, "duplicate joint name 'A' \\(first at line 6\\)"),
        (lambda ls: [l.replace("Frames: 4", "Frames: 0") for l in ls], 31, "0 frames: expected at least one"),
        (lambda ls: [l.replace("Frame Time: ", "Frame Time: -") for l in ls], 32, "Frame Time must be positive"),
        (lambda ls: [l.replace("Frame Time: ", "Frame Time: 0*") for l in ls], 32, "expected a frame time in seconds"),
        (lambda ls: [l.replace("Frames: 4", "Frames: four") for l in ls], 31, "expected a whole number of frames"),
    ],
    ids=["no-motion", "truncated", "too-many", "too-few", "non-numeric", "unknown-channel",
         "unbalanced-missing", "unbalanced-extra", "duplicate-joint", "zero-frames", "negative-frame-time",
         "bad-frame-time", "bad-frame-count"],
)
def test_bad_input_names_file_line_and_expectation(tmp_path, edit, line, expected):
    path, _ = bad_file(tmp_path, edit)
    with pytest.raises(MotionFormatError, match=expected) as error:
        motionscope.load(path)
    assert str(error.value).startswith(f"{path} line {line}:"), str(error.value)
    assert error.value.line == line


def test_missing_file_and_unknown_type(tmp_path):
    with pytest.raises(MotionFileNotFoundError, match="nope.bvh: no such file"):
        motionscope.load(tmp_path / "nope.bvh")
    other = tmp_path / "walk.xyz"
    other.write_text("x")
    with pytest.raises(MotionFormatError, match="unknown file type '.xyz'"):
        motionscope.load(other)


def test_a_failed_write_leaves_the_old_file_whole(tmp_path, data_dir):
    raw = read_bvh(data_dir / "bvh/misc/example.bvh")
    out = tmp_path / "keep.bvh"
    out.write_text("precious")
    with pytest.raises(TypeError):
        write_bvh(out, raw.skeleton, raw.channel_values, raw.fps)  # a Decided, not a float: fails mid-write
    assert out.read_text() == "precious"
    assert list(tmp_path.iterdir()) == [out]


def test_rows_equal_python_float_on_every_real_file(data_dir):
    """The row reader gives exactly what Python's float() makes of every value, line by line."""
    from motionscope.io import bvh

    for path in all_bvh(data_dir):
        data = path.read_bytes()
        _, _, start = bvh._parse_motion_header(path, data, bvh._MOTION_LINE.search(data).end(), 1)
        rows = [[float(value) for value in line.split()] for line in data[start:].splitlines() if line.strip()]
        np.testing.assert_array_equal(read_bvh(path).channel_values, np.array(rows), err_msg=path.name)


def wide_bvh(joints: int, frames: int, seed: int = 0) -> tuple[str, np.ndarray]:
    """A root with ``joints`` children of 3 rotation channels each, values known."""
    rng = np.random.default_rng(seed)
    lines = ["HIERARCHY", "ROOT Hips", "{", "OFFSET 0 0 0", "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"]
    for joint in range(joints):
        lines += [f"JOINT J{joint}", "{", "OFFSET 1 0 0", "CHANNELS 3 Zrotation Xrotation Yrotation", "}"]
    values = np.round(rng.uniform(-180, 180, size=(frames, 6 + 3 * joints)), 4)
    lines += ["}", "MOTION", f"Frames: {frames}", "Frame Time: 0.0333333"]
    lines += [" ".join(map(repr, row)) for row in values.tolist()]
    return "\n".join(lines) + "\n", values


def test_a_wide_file_reads_its_values(tmp_path):
    text, values = wide_bvh(joints=5_000, frames=8)
    (tmp_path / "wide.bvh").write_text(text)
    read = read_bvh(tmp_path / "wide.bvh").channel_values
    assert read.shape == (8, 15_006)
    np.testing.assert_array_equal(read, values)


def test_rows_ended_by_a_lone_cr_or_no_final_newline_read_the_same(tmp_path):
    text, values = chain_bvh("ZXY", frames=5)
    head, rows = text.split("Frame Time: ")
    time_line, *rows = rows.splitlines()
    for name, block in (("cr", "\r".join(rows) + "\r"), ("unended", "\n".join(rows))):
        (tmp_path / f"{name}.bvh").write_text(head + "Frame Time: " + time_line + "\n" + block, newline="")
        np.testing.assert_array_equal(read_bvh(tmp_path / f"{name}.bvh").channel_values, values, err_msg=name)


def test_a_row_short_by_one_and_the_next_long_by_one_is_named(tmp_path):
    """The totals agree, so only a count per line finds it."""
    text, _ = chain_bvh("ZXY", frames=5)
    head, rows = text.split("Frame Time: ")
    time_line, *rows = rows.splitlines()
    first, second = rows[1].split(), rows[2].split()
    rows[1], rows[2] = " ".join(first[:-1]), " ".join([first[-1], *second])
    (tmp_path / "shifted.bvh").write_text(head + "Frame Time: " + time_line + "\n" + "\n".join(rows) + "\n")
    with pytest.raises(MotionFormatError, match=f"expected {len(first)} values"):
        read_bvh(tmp_path / "shifted.bvh")


@pytest.mark.parametrize(
    "spacing",
    [lambda row: row, lambda row: row + " ", lambda row: " " + row, lambda row: row.replace(" ", "  "),
     lambda row: row.replace(" ", "\t"), lambda row: row + "\r"],
    ids=["single", "trailing", "leading", "double", "tabs", "crlf"],
)
def test_row_spacing_dialects_read_the_same(tmp_path, spacing):
    text, values = chain_bvh("XYZ", frames=6)
    head, rows = text.split("Frame Time: ")
    time_line, *rows = rows.splitlines()
    path = tmp_path / "spaced.bvh"
    path.write_text(head + "Frame Time: " + time_line + "\n" + "\n".join(spacing(r) for r in rows) + "\n\n")
    np.testing.assert_array_equal(read_bvh(path).channel_values, values)


def test_outputs_are_readable_by_others_as_umask_allows(tmp_path, data_dir):
    raw = read_bvh(data_dir / "bvh/misc/example.bvh")
    out = tmp_path / "shared.bvh"
    write_bvh(out, raw.skeleton, raw.channel_values, raw.fps.value)
    import os

    mask = os.umask(0o022)
    os.umask(mask)
    assert out.stat().st_mode & 0o777 == 0o666 & ~mask


def test_a_non_finite_value_is_named_by_frame_and_channel(tmp_path):
    text, _ = chain_bvh("ZXY", frames=4)
    lines = text.splitlines()
    row = lines[34].split()
    row[6] = "nan"  # frame 2, joint A's first channel (after the root's six)
    lines[34] = " ".join(row)
    path = tmp_path / "nan.bvh"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(MotionFormatError, match=r"nan.bvh frame 2: Zrotation of joint 'A' is nan: expected a finite number"):
        motionscope.load(path)


def test_a_joint_name_with_spaces_runs_to_the_end_of_its_line(tmp_path):
    text, values = chain_bvh("ZXY", frames=3)
    text = text.replace("JOINT B", "JOINT Left Fore Arm", 1).replace("JOINT C\n", "JOINT <img src=x onerror=alert(1)>\n", 1)
    path = tmp_path / "named.bvh"
    path.write_text(text)
    motion = motionscope.load(path)
    assert motion.skeleton.names[:4] == ("Hips", "A", "Left Fore Arm", "Left Fore Arm_end")
    assert "<img src=x onerror=alert(1)>" in motion.skeleton.names
    write_bvh(tmp_path / "again.bvh", motion.skeleton, motion.channel_values, motion.fps)
    again = motionscope.load(tmp_path / "again.bvh")
    assert again.skeleton.names == motion.skeleton.names
    np.testing.assert_allclose(again.channel_values, values, atol=1e-6)


def test_a_folder_is_named_as_a_folder_with_what_to_pass(data_dir):
    folder = data_dir / "bvh/cmu"
    with pytest.raises(MotionFormatError) as caught:
        motionscope.load(folder)
    assert str(caught.value) == (f"{folder}: is a folder: expected a motion file in it (.bvh (BVH), .amc (ASF/AMC), "
                                 ".c3d (C3D), .trc (TRC), .tsv (Qualisys TSV), .txt (marker table), .csv (marker table))")
    assert not isinstance(caught.value, FileNotFoundError)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no named pipes here")
def test_a_named_pipe_is_named_as_one_and_never_waited_for(tmp_path):
    """Opened, a pipe with no writer would wait for ever: it is told before any read."""
    pipe = tmp_path / "take.bvh"
    os.mkfifo(pipe)
    with pytest.raises(MotionFormatError) as caught:
        motionscope.load(pipe)
    assert str(caught.value).startswith(f"{pipe}: is not a file but a named pipe: expected a motion file (.bvh (BVH), ")
    assert not isinstance(caught.value, FileNotFoundError)


def test_given_units_that_make_an_implausible_body_warn_with_the_inferred_unit(data_dir):
    """CMU's BVH is in the ASF unit (0.0564 m): read as cm its subject is 0.27 m tall."""
    path = data_dir / "bvh/cmu/01_01.bvh"
    inferred = motionscope.load(path)
    assert inferred.source.units.value == "asf"
    with pytest.warns(motionscope.UnitsWarning) as caught:
        given = motionscope.load(path, units="cm")
    assert issubclass(motionscope.UnitsWarning, UserWarning) and len(caught) == 1
    expected_cm = inferred.height_m / (0.0254 / 0.45) * 0.01
    assert given.height_m == pytest.approx(expected_cm, rel=1e-9)
    assert str(caught[0].message) == (
        f"units 'cm' make the body {expected_cm:.3g} m tall, outside the plausible 1.0-2.4 m; "
        f"inferred from the body instead: 'asf', which gives {inferred.height_m:.2f} m"
    )
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        motionscope.load(path, units="asf")  # a plausible given unit: no warning


def test_the_command_line_shows_the_units_warning_as_one_line(data_dir):
    from tests.command import motionscope as command

    result = command("info", data_dir / "bvh/cmu/01_01.bvh", "--units", "cm", "--json")
    assert result.returncode == 0, result.stderr
    assert result.stderr.splitlines() == [
        (
            "motionscope: warning: units 'cm' make the body 0.268 m tall, outside the plausible 1.0-2.4 m; "
            "inferred from the body instead: 'asf', which gives 1.51 m"
        )
    ]


# --- what fuzzing the reader found: each a one-line error naming the line, or a plain read ---

FRAME_TIME = b"Frame Time: 0.03333333333333333"


@pytest.mark.parametrize(
    "edit, line, expected",
    [
        (lambda b: b.replace(b"CHANNELS 3", b"CHANNELS inf", 1), 9, "CHANNELS of joint 'A' is followed by 'inf': expected a channel count from 0 to 6"),
        (lambda b: b.replace(b"CHANNELS 3", b"CHANNELS nan", 1), 9, "followed by 'nan': expected a channel count"),
        (lambda b: b.replace(b"CHANNELS 3", b"CHANNELS 99999999999999999999", 1), 9, "expected a channel count from 0 to 6"),
        (lambda b: b.replace(b"CHANNELS 3 Z", b"CHANNELS 3 Zrotation Zrotation Z", 1), 9, "lists a channel twice"),
        (lambda b: b.replace(b"Frames: 4", b"Frames: 4\xff"), 31, "expected a whole number of frames, found '4\ufffd'"),
        (lambda b: b.replace(FRAME_TIME, b"Frame Time: 0.0\xe93"), 32, "expected a frame time in seconds, found '0.0\ufffd3'"),
        (lambda b: b.replace(FRAME_TIME, b"Frame Time: inf"), 32, "Frame Time inf s gives 0 fps: expected a finite frame rate from 0.01 to 10000 fps"),
        (lambda b: b.replace(FRAME_TIME, b"Frame Time: 1e-320"), 32, "Frame Time 1e-320 s gives inf fps: expected a finite"),
        (lambda b: b.replace(FRAME_TIME, b"Frame Time: 1e308"), 32, "Frame Time 1e308 s gives 1e-308 fps: expected"),
        (lambda b: b.replace(FRAME_TIME, b"Frame Time: nan"), 32, "Frame Time must be positive"),
        (lambda b: b.replace(b"OFFSET 0 0 0", b"OFFSET nan 0 0"), 4, "OFFSET is nan: expected a finite length of at most 1e\\+06"),
        (lambda b: b.replace(b"OFFSET 0 0 0", b"OFFSET 0 -inf 0"), 4, "OFFSET is -inf: expected a finite length"),
        (lambda b: b.replace(b"OFFSET 0 0 0", b"OFFSET 0 0 1e308"), 4, "OFFSET is 1e308: expected a finite length"),
    ],
    ids=["channels-inf", "channels-nan", "channels-huge", "channel-twice", "frames-not-utf8", "frame-time-not-utf8",
         "frame-time-inf", "frame-time-denormal", "frame-time-huge", "frame-time-nan", "offset-nan", "offset-inf",
         "offset-huge"],
)
def test_fuzzed_headers_name_the_line(tmp_path, edit, line, expected):
    text, _ = chain_bvh("ZXY", frames=4)
    path = tmp_path / "fuzzed.bvh"
    path.write_bytes(edit(text.encode()))
    with pytest.raises(MotionFormatError, match=expected) as error:
        motionscope.load(path)
    assert str(error.value).startswith(f"{path} line {line}:"), str(error.value)


def with_root_x(folder, frame: int, x: str):
    """chain_bvh's 4 frames with the root's Xposition in ``frame`` set to ``x``."""
    text, _ = chain_bvh("ZXY", frames=4)
    lines = text.splitlines()
    lines[FIRST_ROW + frame] = f"{x} " + lines[FIRST_ROW + frame].split(" ", 1)[1]
    path = folder / f"root_x_{x}.bvh"
    path.write_text("\n".join(lines) + "\n")
    return path


def test_a_root_position_beyond_reach_is_named_by_frame_and_joint(tmp_path):
    path = with_root_x(tmp_path, 2, "1e308")
    with pytest.raises(MotionFormatError) as error:
        motionscope.load(path)
    assert re.fullmatch(
        rf"{re.escape(str(path))} frame 2: joint 'Hips' is at \(1e\+308, [-0-9.e+]+, [-0-9.e+]+\) source units: "
        r"expected a finite position within 1e\+08 source units of the origin",
        str(error.value),
    ), str(error.value)
    assert error.value.frame == 2
    path = with_root_x(tmp_path, 1, "5e7")  # 50,000 km as metres: finite, but no capture
    with pytest.warns(motionscope.UnitsWarning), pytest.raises(
        MotionFormatError, match=r"frame 1: joint 'Hips' is at \(5e\+07, .*\) m: expected a finite position within 100000 m"
    ):
        motionscope.load(path, units="m")


def test_given_fps_outside_a_capture_rate_is_refused(tmp_path):
    text, _ = chain_bvh("ZXY", frames=4)
    path = tmp_path / "ok.bvh"
    path.write_text(text)
    for fps in (float("inf"), float("nan"), 0.0, 1e-9, 1e5):
        with pytest.raises(motionscope.errors.OptionError, match="expected a finite frame rate from 0.01 to 10000 fps"):
            motionscope.load(path, fps=fps)
    assert motionscope.load(path, fps=10_000).fps == 10_000


def test_no_numpy_warning_before_the_error_of_a_motion_without_rows(tmp_path):
    import warnings

    text, _ = chain_bvh("ZXY", frames=4)
    path = tmp_path / "empty.bvh"
    path.write_text(text.split("Frame Time")[0] + "Frame Time: 0.1\n")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(MotionFormatError, match="truncated: 'Frames: 4' but only 0 rows"):
            motionscope.load(path)


def test_an_echoed_token_is_cut_to_forty_characters(tmp_path):
    text, _ = chain_bvh("ZXY", frames=4)
    path = tmp_path / "long.bvh"
    path.write_text(text.replace("Zrotation", "Z" * 10**6, 1))
    with pytest.raises(MotionFormatError) as error:
        motionscope.load(path)
    assert f"unknown channel '{'Z' * 40}…' of joint 'Hips'" in str(error.value)
    assert len(str(error.value)) < 300 + len(str(path))


@pytest.mark.parametrize(
    "dialect",
    [lambda t: "\ufeff" + t, lambda t: t.replace("\n", "\r"),
     lambda t: t.replace("MOTION", "motion").replace("Frames:", "frames:").replace("Frame Time", "FRAME TIME"),
     lambda t: t.replace("HIERARCHY", "hierarchy").replace("OFFSET", "offset").replace("End Site", "end site")],
    ids=["bom", "cr-only", "lowercase-motion", "lowercase-hierarchy"],
)
def test_what_other_tools_write_is_read_the_same(tmp_path, dialect):
    text, values = chain_bvh("ZXY", frames=4)
    path = tmp_path / "dialect.bvh"
    path.write_bytes(dialect(text).encode())
    raw = read_bvh(path)
    np.testing.assert_array_equal(raw.channel_values, values)
    assert raw.skeleton.names == read_bvh(_plain(tmp_path, text)).skeleton.names


def _plain(folder, text: str):
    path = folder / "plain.bvh"
    path.write_text(text)
    return path


def deep_bvh(depth: int, step: float) -> str:
    """A root and ``depth`` nested joints, each ``step`` above its parent, one frame at rest."""
    lines = ["HIERARCHY", "ROOT J0", "{", "OFFSET 0 0 0", "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"]
    for joint in range(1, depth + 1):
        lines += [f"JOINT J{joint}", "{", f"OFFSET 0 {step!r} 0", "CHANNELS 3 Zrotation Xrotation Yrotation"]
    lines += ["End Site", "{", f"OFFSET 0 {step!r} 0", "}"] + ["}"] * (depth + 1)
    lines += ["MOTION", "Frames: 1", "Frame Time: 0.01", " ".join(["0"] * (6 + 3 * depth))]
    return "\n".join(lines) + "\n"


def test_a_thousand_nested_joints_load_and_write_back(tmp_path):
    """Depth is not limited by Python's stack: 1,000 joints each 1.7 mm above the last make a
    1.7 m column, read as metres (cm would give 1.7 cm), Y up turned to Z up."""
    depth, step = 1000, 0.0017
    path = tmp_path / "deep.bvh"
    path.write_text(deep_bvh(depth, step))
    motion = motionscope.load(path)
    assert motion.skeleton.n_joints == depth + 2 and motion.source.units.value == "m"
    np.testing.assert_allclose(motion.positions[0, :, 2], np.arange(depth + 2) * step, rtol=1e-9, atol=1e-12)
    raw = read_bvh(path)
    out = tmp_path / "again.bvh"
    write_bvh(out, raw.skeleton, raw.channel_values, raw.fps.value)
    again = read_bvh(out)
    np.testing.assert_array_equal(again.skeleton.parents, raw.skeleton.parents)
    np.testing.assert_array_equal(again.skeleton.offsets, raw.skeleton.offsets)


def test_a_channel_count_of_thousands_of_digits_is_refused(tmp_path):
    """Found by fuzzing: int() refuses strings past 4,300 digits with a ValueError of its own."""
    text, _ = chain_bvh("ZXY", frames=4)
    path = tmp_path / "digits.bvh"
    path.write_text(text.replace("CHANNELS 3", "CHANNELS " + "3" * 5000, 1))
    with pytest.raises(MotionFormatError, match=r"line 9: CHANNELS of joint 'A' is followed by '3{40}…': expected a channel count from 0 to 6"):
        motionscope.load(path)
