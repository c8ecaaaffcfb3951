"""The ASF/AMC reader on CMU's own files: frame counts, an independent ASF forward kinematics,
plausible bodies, every error a user can hit, the default skeleton and the frame rate."""

from __future__ import annotations

import csv
import math
import re
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from motionscope.errors import MotionFileNotFoundError, MotionFormatError
from motionscope.io.asf_amc import read_asf, read_asf_amc
from motionscope.channels import global_poses
from motionscope.motion import Decided


@pytest.fixture(scope="module")
def cmu(data_dir: Path) -> Path:
    return data_dir / "asf_amc" / "cmu"


@pytest.fixture(scope="module")
def exercise(data_dir: Path) -> Path:
    return data_dir / "asf_amc" / "cmu_exercise" / "amc"


def manifest_frames(data_dir: Path, folder: str) -> dict[str, int]:
    """``{file name: frames}`` of the AMC files MANIFEST.tsv lists under ``folder``."""
    with open(data_dir / "MANIFEST.tsv", newline="", encoding="utf-8") as table:
        rows = csv.DictReader(table, delimiter="\t")
        return {
            Path(row["path"]).name: int(row["frames"])
            for row in rows
            if row["format"] == "AMC" and str(Path(row["path"]).parent) == folder
        }


# --- 1, 2: every file reads, with the frame counts the manifest records -------------------


def test_every_cmu_pair_reads_with_manifest_frame_counts(data_dir, cmu):
    expected = manifest_frames(data_dir, "asf_amc/cmu")
    assert set(expected) == {p.name for p in cmu.glob("*.amc")}
    read = {}
    for name in expected:
        raw = read_asf_amc(cmu / name)
        assert raw.format == "asf/amc" and raw.path == str(cmu / name)
        assert raw.channel_values.dtype == np.float64
        assert raw.channel_values.shape[1] == raw.skeleton.n_channels == 62
        assert np.isfinite(raw.channel_values).all()
        read[name] = raw.channel_values.shape[0]
    assert read == expected


def test_exercise_amcs_read_with_subject_02_skeleton(data_dir, cmu, exercise):
    expected = manifest_frames(data_dir, "asf_amc/cmu_exercise/amc")
    assert set(expected) == {p.name for p in exercise.glob("*.amc")}
    read = {}
    for name in expected:
        raw = read_asf_amc(exercise / name, skeleton=cmu / "02.asf")
        assert np.isfinite(raw.channel_values).all()
        read[name] = raw.channel_values.shape[0]
    assert read == expected


def test_long_amc_reads_every_frame_with_a_given_skeleton(cmu, exercise):
    asf = read_asf(cmu / "02.asf")
    raw = read_asf_amc(exercise / "13_29.amc", skeleton=asf)
    assert raw.channel_values.shape == (4592, 62)


def test_skeleton_layout_follows_hierarchy_and_dof_lines(cmu):
    raw = read_asf_amc(cmu / "02_01.amc")
    skeleton = raw.skeleton
    assert skeleton.names[:8] == (
        "root", "lhipjoint", "lfemur", "ltibia", "lfoot", "ltoes", "ltoes_end", "rhipjoint",
    )  # fmt: skip
    leaves = {"ltoes", "rtoes", "head", "lfingers", "lthumb", "rfingers", "rthumb"}
    assert {n for n, e in zip(skeleton.names, skeleton.end_sites) if e} == {f"{b}_end" for b in leaves}
    assert skeleton.n_joints == 31 + len(leaves)
    root, lfoot, lhip = (skeleton.index(n) for n in ("root", "lfoot", "lhipjoint"))
    assert skeleton.channels[root] == (
        "Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation",
    )  # fmt: skip
    assert skeleton.channels[lfoot] == ("Xrotation", "Zrotation")
    assert skeleton.rotation_orders[lfoot] == "ZX"  # axis XYZ, fixed axes x then z
    assert skeleton.channels[lhip] == ()
    # the offset of a joint is its parent bone's direction * length (lfemur: 7.59371 along ...)
    ltibia = skeleton.index("ltibia")
    assert np.allclose(skeleton.offsets[ltibia], 7.59371 * np.array([0.34202, -0.939693, 0]))
    lfemur_offset = 2.52691 * np.array([0.655637, -0.713449, 0.247245])  # lhipjoint's bone
    assert np.allclose(skeleton.offsets[skeleton.index("lfemur")], lfemur_offset)
    assert np.array_equal(skeleton.offsets[lhip], np.zeros(3))  # the root's children start at it
    # AMC values land in their columns: frame 1 line "lfemur -28.0191 -1.02078 -20.1783"
    lfemur = skeleton.index("lfemur")
    row = raw.channel_values[0]
    assert row[skeleton.channel_column(lfemur, "Xrotation")] == -28.0191
    assert row[skeleton.channel_column(lfemur, "Zrotation")] == -20.1783
    assert row[skeleton.channel_column(root, "Yposition")] == 16.7048
    assert raw.metres_per_unit == pytest.approx(0.0254 / 0.45)
    assert raw.units.value == "asf" and raw.units.how == "read" and "0.45" in raw.units.note


# --- 3: an independent forward kinematics, straight from the ASF specification ------------


def parse_asf_text(text: str) -> dict:
    """The parts of an ASF that define the pose, parsed from its text for this test alone."""
    parts = re.split(r"^\s*:(\w+)", text, flags=re.M)
    sections = dict(zip(parts[1::2], parts[2::2]))
    root_lines = [line.split() for line in sections["root"].splitlines() if line.strip()]
    root = {words[0]: words[1:] for words in root_lines}
    bones = {}
    for block in re.findall(r"\bbegin\b(.*?)\bend\b", sections["bonedata"], flags=re.S):
        fields = {}
        for line in block.splitlines():
            words = line.replace("(", " ").replace(")", " ").split()
            if words:
                fields.setdefault(words[0], words[1:])
        bones[fields["name"][0]] = {
            "direction": np.array(fields["direction"], dtype=float),
            "length": float(fields["length"][0]),
            "axis": (np.array(fields["axis"][:3], dtype=float), fields["axis"][3]),
            "dof": fields.get("dof", []),
        }
    children: dict[str, list[str]] = {}
    for line in sections["hierarchy"].splitlines():
        words = line.split()
        if words and words[0] not in ("begin", "end"):
            children.setdefault(words[0], []).extend(words[1:])
    degrees = "angle deg" in " ".join(sections["units"].split())
    return {"root": root, "bones": bones, "children": children, "degrees": degrees}


def parse_amc_frames(text: str) -> list[dict[str, list[float]]]:
    frames: list[dict[str, list[float]]] = []
    for line in text.splitlines():
        words = line.split()
        if not words or words[0][0] in "#:":
            continue
        if len(words) == 1 and words[0].isdigit():
            frames.append({})
        else:
            frames[-1][words[0]] = [float(w) for w in words[1:]]
    return frames


def fixed_axes(angles: dict[str, float], order: str, degrees: bool) -> np.ndarray:
    """Rotations about the fixed X, Y, Z axes applied one after another in ``order``."""
    matrix = np.eye(3)
    for axis in order.lower():
        if axis in angles:
            step = Rotation.from_euler(axis, angles[axis], degrees=degrees).as_matrix()
            matrix = step @ matrix
    return matrix


def asf_forward_kinematics(asf: dict, values: dict[str, list[float]]) -> dict[str, np.ndarray]:
    """Global start and end of every bone for one AMC frame: ``M = M_parent C Mdof C^-1``."""
    degrees = asf["degrees"]
    root = asf["root"]
    root_values = dict(zip((t.lower() for t in root["order"]), values["root"]))
    root_orientation = dict(zip("xyz", map(float, root["orientation"])))
    c = fixed_axes(root_orientation, root["axis"][0], degrees)
    rotation_order = "".join(t[1] for t in root["order"] if t.lower().startswith("r"))
    mdof = fixed_axes({k[1]: v for k, v in root_values.items() if k[0] == "r"}, rotation_order, degrees)
    origin = np.array([root_values["tx"], root_values["ty"], root_values["tz"]])
    points = {"root": origin}
    stack = [(kid, c @ mdof @ c.T, origin) for kid in reversed(asf["children"]["root"])]
    while stack:
        name, parent_matrix, start = stack.pop()
        bone = asf["bones"][name]
        angles, order = bone["axis"]
        c = fixed_axes(dict(zip("xyz", angles)), order, degrees)
        dof_angles = dict(zip((d[1] for d in bone["dof"]), values.get(name, [])))
        matrix = parent_matrix @ c @ fixed_axes(dof_angles, order, degrees) @ c.T
        end = start + matrix @ bone["direction"] * bone["length"]
        points[name] = start
        points[f"{name}_end"] = end
        stack.extend((kid, matrix, end) for kid in reversed(asf["children"].get(name, [])))
    return points


def assert_matches_asf_fk(asf_path: Path, amc_path: Path, frames: list[int]) -> None:
    asf = parse_asf_text(asf_path.read_text())
    amc = parse_amc_frames(amc_path.read_text())
    raw = read_asf_amc(amc_path, skeleton=asf_path)
    positions, _ = global_poses(raw.skeleton, raw.channel_values[frames])
    for row, frame in enumerate(frames):
        expected = asf_forward_kinematics(asf, amc[frame])
        names = [n for n in expected if n in raw.skeleton.names]
        assert len(names) == raw.skeleton.n_joints  # every joint checked; leaf ends included
        want = np.array([expected[n] for n in names])
        got = positions[row, [raw.skeleton.index(n) for n in names]]
        scale = np.abs(want).max()
        assert np.abs(got - want).max() <= 1e-9 * scale, f"frame {frame}"


@pytest.mark.parametrize("subject, trial", [("02", "02_01"), ("01", "01_01")])
def test_forward_kinematics_matches_the_asf_specification(cmu, subject, trial):
    amc_path = cmu / f"{trial}.amc"
    count = len(parse_amc_frames(amc_path.read_text()))
    assert_matches_asf_fk(cmu / f"{subject}.asf", amc_path, [0, 1, count // 3, count // 2, count - 1])


def test_axis_and_order_tokens_other_than_xyz_are_honoured(cmu, tmp_path):
    """Rewritten tokens (bones ZXY, root rotations listed RZ RX RY) give a different pose that
    still matches the specification's kinematics."""
    head, bones = (cmu / "02.asf").read_text().split(":bonedata")
    head = head.replace("order TX TY TZ RX RY RZ", "order TX TY TZ RZ RX RY")
    text = head + ":bonedata" + re.sub(r"(axis [^\n]*?)XYZ", r"\1ZXY", bones)
    asf_path = tmp_path / "02.asf"
    asf_path.write_text(text)
    amc_path = tmp_path / "02_01.amc"
    amc_path.write_text((cmu / "02_01.amc").read_text())
    assert_matches_asf_fk(asf_path, amc_path, [0, 100, 342])
    rewritten = read_asf(asf_path).skeleton
    assert rewritten.rotation_orders[rewritten.index("lfoot")] == "XZ"  # fixed z then x
    assert rewritten.rotation_orders[0] == "YXZ"  # fixed z, x, y
    original = read_asf_amc(cmu / "02_01.amc")
    moved, _ = global_poses(rewritten, original.channel_values[:1])
    base, _ = global_poses(original.skeleton, original.channel_values[:1])
    assert np.abs(moved - base).max() > 1.0


def test_radians_are_converted_to_degrees(cmu, tmp_path):
    """The same motion written in radians (ASF axis angles and AMC values) reads the same."""

    def to_radians(match: re.Match) -> str:
        angles = " ".join(repr(math.radians(float(v))) for v in match.group(2).split())
        return f"{match.group(1)}{angles} {match.group(3)}"

    asf_text = (cmu / "02.asf").read_text().replace("angle deg", "angle rad")
    asf_text = re.sub(r"(\baxis )(\S+ \S+ \S+)\s+(XYZ)", to_radians, asf_text)
    assert "angle rad" in asf_text and "axis 0.0 0.0 0.3490658503988659 XYZ" in asf_text
    amc_lines = []
    for line in (cmu / "02_01.amc").read_text().splitlines()[:3 + 30 * 5]:
        words = line.split()
        if line.startswith(":DEGREES"):
            line = ":RADIANS"
        elif len(words) > 1 and not line.startswith("#"):
            first = 4 if words[0] == "root" else 1
            words[first:] = [repr(math.radians(float(w))) for w in words[first:]]
            line = " ".join(words)
        amc_lines.append(line)
    (tmp_path / "02.asf").write_text(asf_text)
    (tmp_path / "02_01.amc").write_text("\n".join(amc_lines) + "\n")
    radians = read_asf_amc(tmp_path / "02_01.amc")
    degrees = read_asf_amc(cmu / "02_01.amc")
    assert np.allclose(radians.channel_values, degrees.channel_values[:5], rtol=1e-12, atol=1e-12)
    assert np.allclose(radians.skeleton.axes, degrees.skeleton.axes, atol=1e-12)
    got, _ = global_poses(radians.skeleton, radians.channel_values)
    want, _ = global_poses(degrees.skeleton, degrees.channel_values[:5])
    assert np.allclose(got, want, atol=1e-9)


# --- 4: plausible bodies in metres --------------------------------------------------------


@pytest.mark.parametrize(
    "amc, asf",
    [
        ("cmu/01_01.amc", None),
        ("cmu/02_01.amc", None),
        ("cmu/11_01.amc", None),
        ("cmu_exercise/amc/13_29.amc", "cmu/02.asf"),
        ("cmu_exercise/amc/14_14.amc", "cmu/02.asf"),
    ],
)
def test_head_above_feet_and_standing_height_in_metres(data_dir, amc, asf):
    folder = data_dir / "asf_amc"
    raw = read_asf_amc(folder / amc, skeleton=None if asf is None else folder / asf)
    positions, _ = global_poses(raw.skeleton, raw.channel_values)
    up = positions[..., 1] * raw.metres_per_unit  # CMU records Y up
    height_of = {name: up[:, raw.skeleton.index(name)] for name in raw.skeleton.names}
    for foot in ("lfoot", "rfoot", "ltoes_end", "rtoes_end"):
        assert height_of["head"].mean() > height_of[foot].mean() + 1.0
    lowest_toe = np.minimum(height_of["ltoes_end"], height_of["rtoes_end"])
    standing = np.percentile(height_of["head_end"] - lowest_toe, 95)
    assert 1.4 < standing < 2.1


# --- 5: errors name the file, the line and what was expected ------------------------------


@pytest.fixture()
def texts(cmu) -> tuple[list[str], list[str]]:
    """The lines of 02.asf and of the first three frames of 02_01.amc."""
    asf = (cmu / "02.asf").read_text().splitlines()
    amc = (cmu / "02_01.amc").read_text().splitlines()
    return asf, amc[: 3 + 3 * 30]


def write(folder: Path, name: str, lines: list[str]) -> Path:
    path = folder / name
    path.write_text("\n".join(lines) + "\n")
    return path


def line_number(lines: list[str], text: str, occurrence: int = 1) -> int:
    """The 1-based number of the ``occurrence``-th line that reads ``text`` (stripped)."""
    found = [n for n, line in enumerate(lines, start=1) if line.strip() == text]
    return found[occurrence - 1]


def starting(lines: list[str], prefix: str, occurrence: int = 1) -> int:
    found = [n for n, line in enumerate(lines, start=1) if line.strip().startswith(prefix)]
    return found[occurrence - 1]


def expect_error(path: Path, line: int, *phrases: str, asf: Path | None = None):
    with pytest.raises(MotionFormatError) as caught:
        read_asf_amc(path, skeleton=asf)
    message = str(caught.value)
    assert caught.value.path == str(path) and message.startswith(f"{path} line {line}: ")
    assert caught.value.line == line
    assert "expected" in message
    for phrase in phrases:
        assert phrase in message
    return caught.value


def amc_with(tmp_path: Path, asf_lines: list[str], amc_lines: list[str]) -> Path:
    write(tmp_path, "02.asf", asf_lines)
    return write(tmp_path, "02_01.amc", amc_lines)


def test_amc_bone_the_asf_lacks(tmp_path, texts):
    asf, amc = texts
    n = starting(amc, "lowerback ", 2)
    amc[n - 1] = amc[n - 1].replace("lowerback", "lowerbak")
    error = expect_error(amc_with(tmp_path, asf, amc), n, "'lowerbak'", "wrong skeleton", "02.asf")
    assert "lowerbak" in error.detail


def test_amc_wrong_value_count(tmp_path, texts):
    asf, amc = texts
    n = starting(amc, "lfemur ", 2)
    amc[n - 1] = " ".join(amc[n - 1].split()[:-1])
    expect_error(amc_with(tmp_path, asf, amc), n, "'lfemur'", "2 values", "expected 3")


def test_amc_non_numeric_value(tmp_path, texts):
    asf, amc = texts
    n = starting(amc, "rtibia ", 3)
    amc[n - 1] = "rtibia abc"
    expect_error(amc_with(tmp_path, asf, amc), n, "'abc'", "expected a number", "rtibia")


def test_amc_without_frames(tmp_path, texts):
    asf, amc = texts
    header = amc[: line_number(amc, "1") - 1]
    expect_error(amc_with(tmp_path, asf, header), len(header), "no frames", "frame number")


def test_amc_frame_numbers_not_consecutive(tmp_path, texts):
    asf, amc = texts
    n = line_number(amc, "3")
    amc[n - 1] = "4"
    expect_error(amc_with(tmp_path, asf, amc), n, "frame number 4 follows 2", "expected 3")


def test_amc_frame_missing_a_bone(tmp_path, texts):
    asf, amc = texts
    del amc[starting(amc, "head ", 2) - 1]
    frame_line = line_number(amc, "2")
    error = expect_error(amc_with(tmp_path, asf, amc), frame_line, "head", "one line per bone")
    assert error.frame == 1


def test_asf_without_bonedata(tmp_path, texts):
    asf, amc = texts
    asf = asf[: line_number(asf, ":bonedata") - 1] + asf[line_number(asf, ":hierarchy") - 1 :]
    asf_path = write(tmp_path, "02.asf", asf)
    amc_path = write(tmp_path, "02_01.amc", amc)
    expect_error_in_asf(asf_path, amc_path, len(asf), "no :bonedata section", ":bonedata")


def test_asf_without_hierarchy(tmp_path, texts):
    asf, amc = texts
    asf = asf[: line_number(asf, ":hierarchy") - 1]
    asf_path = write(tmp_path, "02.asf", asf)
    amc_path = write(tmp_path, "02_01.amc", amc)
    expect_error_in_asf(asf_path, amc_path, len(asf), "no :hierarchy section")


def test_asf_hierarchy_names_an_unknown_bone(tmp_path, texts):
    asf, amc = texts
    n = line_number(asf, "lfemur ltibia")
    asf[n - 1] = "    lfemur ltibiaa"
    asf_path = write(tmp_path, "02.asf", asf)
    amc_path = write(tmp_path, "02_01.amc", amc)
    expect_error_in_asf(asf_path, amc_path, n, "'ltibiaa'", "expected a bone from :bonedata")


def test_asf_length_dof_is_refused(tmp_path, texts):
    asf, amc = texts
    n = starting(asf, "dof rx", 2)  # ltibia's "dof rx"
    assert asf[n - 1].split() == ["dof", "rx"]
    asf[n - 1] = "    dof rx l"
    asf_path = write(tmp_path, "02.asf", asf)
    amc_path = write(tmp_path, "02_01.amc", amc)
    expect_error_in_asf(asf_path, amc_path, n, "'l'", "not supported")


def expect_error_in_asf(asf_path: Path, amc_path: Path, line: int, *phrases: str) -> None:
    with pytest.raises(MotionFormatError) as caught:
        read_asf_amc(amc_path, skeleton=asf_path)
    message = str(caught.value)
    assert message.startswith(f"{asf_path} line {line}: ") and caught.value.line == line
    assert "expected" in message or "not supported" in message
    for phrase in phrases:
        assert phrase in message


def test_missing_files(tmp_path, cmu):
    with pytest.raises(MotionFileNotFoundError) as caught:
        read_asf_amc(tmp_path / "99_01.amc", skeleton=cmu / "02.asf")
    assert str(tmp_path / "99_01.amc") in str(caught.value)
    assert isinstance(caught.value, FileNotFoundError)
    with pytest.raises(MotionFileNotFoundError) as caught:
        read_asf_amc(cmu / "02_01.amc", skeleton=tmp_path / "nope.asf")
    assert str(tmp_path / "nope.asf") in str(caught.value)


# --- 6: the default skeleton and the frame rate --------------------------------------------


def test_default_asf_is_the_subject_file_beside_the_amc(tmp_path, cmu):
    beside = read_asf_amc(cmu / "02_01.amc")
    given = read_asf_amc(cmu / "02_01.amc", skeleton=cmu / "02.asf")
    assert np.array_equal(beside.skeleton.offsets, given.skeleton.offsets)
    assert np.array_equal(beside.channel_values, given.channel_values)
    # subject 07's AMC beside a 07.asf (here subject 01's skeleton) and a decoy 02.asf
    (tmp_path / "07.asf").write_text((cmu / "01.asf").read_text())
    (tmp_path / "02.asf").write_text((cmu / "02.asf").read_text())
    amc = tmp_path / "07_03.amc"
    amc.write_text("\n".join((cmu / "02_01.amc").read_text().splitlines()[:63]) + "\n")
    raw = read_asf_amc(amc)
    assert np.array_equal(raw.skeleton.offsets, read_asf(cmu / "01.asf").skeleton.offsets)
    assert not np.allclose(raw.skeleton.offsets, given.skeleton.offsets)


def test_the_skeleton_is_found_as_users_name_it(data_dir, tmp_path, cmu):
    """HDM05 names its skeleton by the subject's whole prefix (HDM_dg.asf beside
    HDM_dg_*.amc, with HDM_bd.asf and HDM_bk.asf there too): the longest ASF whose name starts
    the AMC's is taken; in a folder with one ASF of another name, that one."""
    hdm05 = data_dir / "asf_amc/hdm05"
    amc = min(hdm05.glob("HDM_dg_*.amc"))
    assert (hdm05 / "HDM_bd.asf").is_file() and (hdm05 / "HDM_bk.asf").is_file()
    found = read_asf_amc(amc)
    given = read_asf_amc(amc, skeleton=hdm05 / "HDM_dg.asf")
    assert np.array_equal(found.skeleton.offsets, given.skeleton.offsets)
    assert not np.allclose(found.skeleton.offsets, read_asf(hdm05 / "HDM_bd.asf").skeleton.offsets)
    # "HDM.asf" also starts the AMC's name, but "HDM_dg.asf" is the longer match
    (tmp_path / "HDM.asf").write_bytes((hdm05 / "HDM_bd.asf").read_bytes())
    (tmp_path / "HDM_dg.asf").write_bytes((hdm05 / "HDM_dg.asf").read_bytes())
    (tmp_path / amc.name).write_bytes(amc.read_bytes())
    assert np.array_equal(read_asf_amc(tmp_path / amc.name).skeleton.offsets, given.skeleton.offsets)
    # the only ASF in a folder, whatever its name
    alone = tmp_path / "alone"
    alone.mkdir()
    (alone / "skeleton.asf").write_text((cmu / "02.asf").read_text())
    (alone / "walk.amc").write_text((cmu / "02_01.amc").read_text())
    assert np.array_equal(read_asf_amc(alone / "walk.amc").channel_values, read_asf_amc(cmu / "02_01.amc").channel_values)


def test_no_fitting_asf_says_what_fits_and_how_to_pass_one(tmp_path, cmu):
    from motionscope.io.asf_amc import SkeletonNotFoundError

    amc = tmp_path / "02_01.amc"
    amc.write_text((cmu / "02_01.amc").read_text())
    with pytest.raises(MotionFileNotFoundError) as caught:
        read_asf_amc(amc)
    message = str(caught.value)
    assert message.startswith(f"{amc}: no skeleton found: expected an .asf whose name starts '02_01'")
    assert "there is no .asf beside it" in message and message.endswith("skeleton='SKELETON.asf'")
    (tmp_path / "07.asf").write_text("")
    (tmp_path / "11.asf").write_text("")
    with pytest.raises(SkeletonNotFoundError) as caught:
        read_asf_amc(amc)
    assert "none of the .asf files beside it (07.asf, 11.asf) fits" in str(caught.value)
    assert str(caught.value.on_command_line()).endswith("Pass the skeleton with --skeleton SKELETON.asf")


def test_frame_rate_default_and_override(cmu):
    default = read_asf_amc(cmu / "02_03.amc")
    assert default.fps == Decided(120.0, "default", "AMC stores no frame rate; CMU captures at 120 fps")
    assert read_asf_amc(cmu / "02_03.amc", fps=60).fps == Decided(60.0, "given")
    with pytest.raises(ValueError, match="fps"):
        read_asf_amc(cmu / "02_03.amc", fps=0)


def test_the_command_line_finds_hdm05_skeletons_and_names_its_option(data_dir, tmp_path, cmu):
    from tests.command import motionscope, one_line_error

    amc = min((data_dir / "asf_amc/hdm05").glob("HDM_dg_*.amc"))
    found = motionscope("info", amc, "--json")
    assert found.returncode == 0, found.stderr
    assert '"format": "asf/amc"' in found.stdout
    lonely = tmp_path / "02_01.amc"
    lonely.write_text((cmu / "02_01.amc").read_text())
    message = one_line_error(motionscope("info", lonely))
    assert message.endswith("Pass the skeleton with --skeleton SKELETON.asf") and "skeleton=" not in message
    message = one_line_error(motionscope("info", cmu / "02.asf"))
    assert message == (
        f"motionscope: error: {cmu / '02.asf'}: an ASF is a skeleton, not a motion: "
        f"expected the .amc motion as the file, with --skeleton {cmu / '02.asf'}"
    )


def test_an_asf_given_as_the_motion_says_to_pass_it_as_the_skeleton(cmu):
    import motionscope

    with pytest.raises(MotionFormatError, match=r"02.asf: an ASF is a skeleton, not a motion: expected the "
                       r"\.amc motion as the file, with skeleton='.*02.asf'$"):  # fmt: skip
        motionscope.load(cmu / "02.asf")


# --- what fuzzing the reader found ----------------------------------------------------------


@pytest.mark.parametrize(
    "old, new, expected",
    [
        ("length 2.52691", "length nan", "'length': expected 1 finite number"),
        ("length 2.52691", "length inf", "'length': expected 1 finite number"),
        ("length 2.52691", "length -2", "'length' is -2: expected a length of 0 or more"),
        ("direction 0.655637 -0.713449 0.247245", "direction 0.655637 nan 0.247245", "'direction': expected 3 finite number"),
        ("direction 0.655637 -0.713449 0.247245", "direction -inf 0 1", "'direction': expected 3 finite number"),
        ("direction 0.655637 -0.713449 0.247245", "direction 1e308 0 1", "'direction': expected 3 finite number.* of at most 1e\\+06"),
        ("length 0.45", "length inf", "'length': expected 1 finite number"),
        ("length 0.45", "length 1e-320", "':units length': expected a positive finite number"),
        ("position 0 0 0", "position nan 0 0", "'position': expected 3 finite number"),
        ("orientation 0 0 0", "orientation 0 inf 0", "'orientation': expected 3 finite number"),
    ],
    ids=["length-nan", "length-inf", "length-negative", "direction-nan", "direction-inf", "direction-huge",
         "units-length-inf", "units-length-denormal", "root-position-nan", "root-orientation-inf"],
)
def test_non_finite_or_absurd_geometry_is_refused_with_its_line(tmp_path, texts, old, new, expected):
    asf, amc = texts
    n = starting(asf, old)
    asf[n - 1] = asf[n - 1].replace(old, new)
    asf_path = write(tmp_path, "02.asf", asf)
    with pytest.raises(MotionFormatError, match=expected) as caught:
        read_asf_amc(write(tmp_path, "02_01.amc", amc))
    assert str(caught.value).startswith(f"{asf_path} line {n}: ")


def chain_asf(bones: int, length: float) -> tuple[str, str]:
    """An ASF of ``bones`` bones chained straight up from the root (+Y), each ``length``
    inches, and an AMC of one frame at rest."""
    asf = [":version 1.10", ":name chain", ":units", "  length 1", "  angle deg", ":root",
           "  order TX TY TZ RX RY RZ", "  axis XYZ", "  position 0 0 0", "  orientation 0 0 0", ":bonedata"]  # fmt: skip
    for bone in range(1, bones + 1):
        asf += ["  begin", f"    id {bone}", f"    name b{bone}", "    direction 0 1 0", f"    length {length!r}",
                "    axis 0 0 0 XYZ", "    dof rx ry rz", "  end"]  # fmt: skip
    asf += [":hierarchy", "  begin", "    root b1"] + [f"    b{b} b{b + 1}" for b in range(1, bones)] + ["  end"]
    amc = [":FULLY-SPECIFIED", ":DEGREES", "1", "root 0 0 0 0 0 0"] + [f"b{b} 0 0 0" for b in range(1, bones + 1)]
    return "\n".join(asf) + "\n", "\n".join(amc) + "\n"


def test_1500_chained_bones_load(tmp_path):
    """Depth is not limited by Python's stack (the fuzzer hit it at 950 through the CLI): 1,500
    bones of 1.7 m / 1,500 make a column 1.7 m tall."""
    bones, length = 1500, 1.7 / 0.0254 / 1500
    asf, amc = chain_asf(bones, length)
    (tmp_path / "chain.asf").write_text(asf)
    (tmp_path / "chain_01.amc").write_text(amc)
    import motionscope

    motion = motionscope.load(tmp_path / "chain_01.amc")
    assert motion.skeleton.n_joints == bones + 2  # root, the bones, the last one's end site
    expected = np.concatenate(([0.0], np.arange(bones + 1) * length * 0.0254))
    np.testing.assert_allclose(motion.positions[0, :, 2], expected, rtol=1e-9, atol=1e-12)


def test_a_loop_in_the_hierarchy_is_named(tmp_path):
    asf, amc = chain_asf(4, 10.0)
    asf = asf.replace("    b3 b4\n", "    b3 b4\n    b4 b1\n").replace("    root b1\n", "")
    (tmp_path / "chain.asf").write_text(asf)
    (tmp_path / "chain_01.amc").write_text(amc)
    with pytest.raises(MotionFormatError, match=r"bone 'b1' is not connected to the root: expected a chain"):
        read_asf_amc(tmp_path / "chain_01.amc")


def test_a_frame_number_of_thousands_of_digits_is_refused(tmp_path, texts):
    """Found by fuzzing: int() refuses strings past 4,300 digits with a ValueError of its own."""
    asf, amc = texts
    n = line_number(amc, "2")
    amc[n - 1] = "2" * 5000
    expect_error(amc_with(tmp_path, asf, amc), n, "frame number " + "2" * 40 + "…", "at most 18 digits")


def test_radians_too_large_for_degrees_are_named_without_a_numpy_warning(tmp_path, texts):
    """Found by review: 1e307 rad overflowed in the conversion with a RuntimeWarning."""
    import warnings

    import motionscope

    asf, amc = texts
    amc = [":RADIANS" if line.startswith(":DEGREES") else line for line in amc]
    amc[starting(amc, "lfemur ") - 1] = "lfemur 1e307 0 0"
    path = amc_with(tmp_path, asf, amc)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(MotionFormatError, match=r"frame 0: Xrotation of joint 'lfemur' is inf: expected a finite number"):
            motionscope.load(path)
