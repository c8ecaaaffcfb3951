"""BVH: every real file loads plausibly, round trips, and bad input gets a clear error."""

from __future__ import annotations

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
