"""``motionscope compare`` as a user runs it, on real takes: the readable output's layout, the
CSV of the matched pairs, each side's own reading options, inputs never overwritten, and bad
input (parts one take lacks, short, still, other frame rates, a reference longer than the take)."""

from __future__ import annotations

import csv
import dataclasses
import json
import shutil
from pathlib import Path

import numpy as np
import pytest

import motionscope
from motionscope.assemble import assemble
from motionscope.comparison.findings import FINDING_DEG, clock
from motionscope.comparison.result import PAIR_COLUMNS
from motionscope.io.bvh import read_bvh
from motionscope.raw import RawMotion
from motionscope.skeleton import Skeleton
from tests.command import motionscope as run_cli
from tests.command import one_line_error
from tests.test_compare import RAISE, with_bone_lowered

KICK = "asf_amc/hdm05/HDM_bd_kickLFront1Reps_001_120.amc"
CMU_BVH, CMU_AMC, CMU_ASF = "bvh/cmu/01_01.bvh", "asf_amc/cmu/01_01.amc", "asf_amc/cmu/01.asf"
HIPS = {"left_hip": "UpperLeg_L", "right_hip": "UpperLeg_R"}
"""Bandai's hip joints, for a copy whose legs end at the thigh (no knee to find them from)."""


@pytest.fixture(scope="module")
def lowered(data_dir: Path, tmp_path_factory) -> tuple[Path, Path]:
    """The Bandai take, and a copy (BVH) with its left forearm 30 deg lower around 4 s."""
    _, changed = with_bone_lowered(data_dir / RAISE, "left_elbow", "left_wrist", 30.0, 4.0)
    take = tmp_path_factory.mktemp("lowered") / "take.bvh"
    motionscope.save(changed, take)
    return data_dir / RAISE, take


def compared(*args: object) -> dict:
    """``compare ARGS --json``, which must succeed."""
    shown = run_cli("compare", *args, "--json")
    assert shown.returncode == 0, shown.stderr
    return json.loads(shown.stdout)


def without_joints(path: Path, below: set[str]) -> RawMotion:
    """The BVH at ``path`` with the joints named in ``below`` and everything under them cut off
    (their channels too): a real take whose skeleton lacks some body parts."""
    raw = read_bvh(path)
    bones = raw.skeleton
    keep = [j for j in range(bones.n_joints) if not any(bones.names[a] in below for a in (j, *bones.ancestors(j)))]
    index = {old: new for new, old in enumerate(keep)}
    columns = np.concatenate([bones.channel_starts[j] + np.arange(len(bones.channels[j])) for j in keep]).astype(int)
    skeleton = Skeleton(
        tuple(bones.names[j] for j in keep), np.array([index.get(int(bones.parents[j]), -1) for j in keep]),
        bones.offsets[keep], tuple(bones.channels[j] for j in keep), bones.end_sites[keep],
        tuple(bones.rotation_orders[j] for j in keep),
    )  # fmt: skip
    return dataclasses.replace(raw, skeleton=skeleton, channel_values=raw.channel_values[:, columns])


def roles_file(path: Path, roles: dict[str, str]) -> Path:
    path.write_text("".join(f'{role} = "{joint}"\n' for role, joint in roles.items()))
    return path


# ---------------------------------------------------------------- the readable output


def test_the_output_leads_with_the_findings_then_the_table_then_the_score(lowered):
    reference, take = lowered
    result = compared(reference, take)
    lines = run_cli("compare", reference, take).stdout.splitlines()
    assert lines[0].startswith(f"{take.name} (") and f"against the instructor's {reference.name} (" in lines[0]
    assert lines[0].endswith("at the take's times:")
    sentences = [finding["text"] for finding in result["findings"]]
    assert lines[1 : 1 + len(sentences)] == [f"  {text}" for text in sentences]
    assert sentences[0].startswith(clock(result["findings"][0]["time_s"])) and "left forearm" in sentences[0]
    forearm = next(line for line in lines[1 + len(sentences) :] if " left forearm " in line)
    part = result["parts"]["left forearm"]
    assert f"{part['mean_deg']:.1f} deg" in forearm and f"{part['max_deg']:.1f} deg" in forearm
    assert clock(part["max_time_s"]) in forearm
    reach = next(line for line in lines if " left hand reach " in line)
    assert f"{result['parts']['left hand reach']['max_cm']:.1f} cm" in reach
    assert lines[-2].startswith("tempo: as fast, 1.00 s of the take")
    assert lines[-1].startswith(f"score {result['score']:.1f} / 100")


def test_a_take_like_the_instructors_says_no_part_differs(lowered):
    reference, _ = lowered
    lines = run_cli("compare", reference, reference).stdout.splitlines()
    assert lines[1] == f"  no part differs from the instructor's by more than {FINDING_DEG:g} deg, and the timing holds"
    assert lines[-1].startswith("score 100.0 / 100")


# ---------------------------------------------------------------- -o OUT.csv


def test_the_csv_holds_one_row_per_matched_pair_with_each_parts_difference(lowered, tmp_path):
    reference, take = lowered
    out = tmp_path / "pairs.csv"
    shown = run_cli("compare", reference, take, "-o", out)
    assert shown.returncode == 0, shown.stderr
    assert f"wrote {out}" in shown.stdout
    result = compared(reference, take)
    with open(out, newline="", encoding="utf-8") as handle:
        header, *rows = list(csv.reader(handle))
    parts = [name for name, m in result["parts"].items() if "max_deg" in m]
    reaches = [name for name, m in result["parts"].items() if "max_cm" in m]
    assert header == [*PAIR_COLUMNS, *(f"{p.replace(' ', '_')}_deg" for p in parts), *(f"{r.replace(' ', '_')}_cm" for r in reaches)]
    assert all(row[0].isdigit() and row[2].isdigit() for row in rows)  # frames as integers
    table = np.array(rows, dtype=float)
    corners = np.array(result["alignment"]["corners"])
    assert table[0, [0, 2]].tolist() == corners[0].tolist() and table[-1, [0, 2]].tolist() == corners[-1].tolist()
    assert np.all(np.diff(table[:, 0]) >= 0) and np.all(np.diff(table[:, 2]) >= 0)
    fps = result["reference_fps"]
    assert table[:, 1] == pytest.approx(table[:, 0] / fps) and table[:, 3] == pytest.approx(table[:, 2] / fps)
    for column, name in enumerate(parts + reaches, start=len(PAIR_COLUMNS)):  # each column's max is the table's
        key = "max_deg" if name in parts else "max_cm"
        assert table[:, column].max() == pytest.approx(result["parts"][name][key], abs=1e-6)
    top = result["findings"][0]
    at_top = table[table[:, 2] == top["frame"], header.index("left_forearm_deg")]
    assert at_top.max() == pytest.approx(top["value"], abs=1e-6)


def test_the_csv_has_the_reported_parts_only(lowered, tmp_path):
    reference, take = lowered
    out = tmp_path / "legs.csv"
    assert run_cli("compare", reference, take, "--parts", "legs", "-o", out).returncode == 0
    header = out.read_text().splitlines()[0].split(",")
    legs = ["left_thigh_deg", "left_shank_deg", "left_foot_deg", "right_thigh_deg", "right_shank_deg", "right_foot_deg"]
    assert header == [*PAIR_COLUMNS, *legs]


@pytest.mark.parametrize("name", ["out.txt", "out.parquet", "out"])
def test_an_output_of_another_kind_is_one_line_and_nothing_is_written(lowered, tmp_path, name):
    reference, take = lowered
    message = one_line_error(run_cli("compare", reference, take, "-o", tmp_path / name))
    assert message.endswith(f"-o {tmp_path / name}: expected a .json or .csv file")
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------- each side's reading options


@pytest.mark.parametrize(
    ("options", "tempo"),
    [
        ((), 1.0),
        (("--take-fps", "60"), 0.5),  # the take's frames played twice as fast
        (("--reference-fps", "60"), 2.0),
        (("--fps", "60"), 1.0),  # both
        (("--fps", "60", "--take-fps", "30"), 2.0),  # the take's own wins over the plain one
    ],
)
def test_plain_options_read_both_takes_and_side_options_one(data_dir, options, tempo):
    path = data_dir / RAISE
    result = compared(path, path, *options)
    assert result["timing"]["tempo_ratio"] == pytest.approx(tempo, rel=0.02)
    assert result["score"] >= 98
    assert [f for f in result["findings"] if f["quantity"] != "timing"] == []
    assert any(f["quantity"] == "timing" for f in result["findings"]) == (tempo != 1.0)  # a tempo is a timing finding


def test_units_given_for_one_side_reach_that_side_only(data_dir):
    """centimetres are right for the Bandai BVH and wrong for the HDM05 AMC: given for both, or
    for the take (the AMC), they are refused for it with a warning; for the reference, not."""
    bvh, amc = data_dir / RAISE, data_dir / KICK
    warned = {}
    for options in (("--units", "cm"), ("--take-units", "cm"), ("--reference-units", "cm"), ("--reference-up", "y")):
        shown = run_cli("compare", bvh, amc, "--json", *options)
        assert shown.returncode == 0, shown.stderr
        warned[options] = [line for line in shown.stderr.splitlines() if line.startswith("motionscope: warning: units 'cm'")]
    assert len(warned[("--units", "cm")]) == len(warned[("--take-units", "cm")]) == 1
    assert warned[("--reference-units", "cm")] == warned[("--reference-up", "y")] == []


def test_an_instructors_bvh_against_a_learners_amc_with_its_own_skeleton(data_dir, tmp_path):
    """The same CMU take as BVH (Y up) and as AMC, the AMC's .asf elsewhere: the skeleton is
    needed for the take alone, and the two compare as one movement."""
    learner = tmp_path / "learner"
    learner.mkdir()
    shutil.copy(data_dir / CMU_AMC, learner)
    amc = learner / Path(CMU_AMC).name
    message = one_line_error(run_cli("compare", data_dir / CMU_BVH, amc, "--reference-up", "y"))
    assert message.endswith("Pass the skeleton with --take-skeleton SKELETON.asf")
    both = (data_dir / CMU_BVH, amc, "--reference-up", "y", "--take-skeleton", data_dir / CMU_ASF)
    result = compared(*both)
    # the BVH conversion put LeftFingerBase on LeftHand (OFFSET 0 0 0), dropping the .asf's lwrist
    # bone: the hands' bones differ between the files (16 deg on average), every other part is one
    hands = {"left hand", "right hand"}
    assert {finding["part"] for finding in result["findings"]} <= hands
    assert all(measure["mean_deg"] < 0.1 for part, measure in result["parts"].items() if "mean_deg" in measure and part not in hands)
    assert compared(*both, "--parts", "legs")["score"] >= 98
    assert result["timing"]["tempo_ratio"] == pytest.approx(1.0, rel=0.02)
    swapped = one_line_error(run_cli("compare", amc, data_dir / CMU_BVH))
    assert swapped.endswith("Pass the skeleton with --reference-skeleton SKELETON.asf")


def test_the_help_names_each_sides_options():
    shown = run_cli("compare", "--help")
    assert shown.returncode == 0
    for side in ("reference", "take"):
        for name in ("skeleton", "roles", "up", "units", "fps"):
            assert f"--{side}-{name}" in shown.stdout


# ---------------------------------------------------------------- inputs are never replaced


def test_no_output_replaces_a_motion_a_skeleton_or_a_roles_file(data_dir, tmp_path):
    """-o and --plot through a link to any file the command reads (both motions, the AMC's
    skeleton, found beside it or given, and both roles files) are refused, the file intact."""
    reference = tmp_path / "reference.bvh"
    shutil.copy(data_dir / RAISE, reference)
    beside, elsewhere = tmp_path / "beside", tmp_path / "skeletons"
    for folder in (beside, elsewhere):
        folder.mkdir()
    amc = beside / Path(KICK).name
    shutil.copy(data_dir / KICK, amc)
    shutil.copy(data_dir / "asf_amc/hdm05/HDM_bd.asf", beside)
    shutil.copy(data_dir / "asf_amc/hdm05/HDM_bd.asf", elsewhere)
    roles = ["--reference-roles", roles_file(tmp_path / "reference.toml", {"left_wrist": "Hand_L"}),
             "--take-roles", roles_file(tmp_path / "take.toml", {"left_wrist": "lwrist"})]  # fmt: skip
    cases = [(file, ()) for file in (reference, amc, beside / "HDM_bd.asf", tmp_path / "reference.toml", tmp_path / "take.toml")]
    cases.append((elsewhere / "HDM_bd.asf", ("--take-skeleton", elsewhere / "HDM_bd.asf")))
    outputs = [("-o", ".csv"), ("-o", ".json"), ("--plot", ".png")]
    for number, (victim, options) in enumerate(cases):
        before = victim.read_bytes()
        option, suffix = outputs[number % len(outputs)]  # each kind of output for two of the inputs
        alias = tmp_path / f"alias{number}{suffix}"
        alias.symlink_to(victim)
        message = one_line_error(run_cli("compare", reference, amc, *roles, *options, option, alias))
        assert "is an input of this command" in message, message
        assert victim.read_bytes() == before


# ---------------------------------------------------------------- bad input


def test_parts_a_take_lacks_are_left_out_and_named(data_dir, tmp_path):
    """The reference without its head, the take with its legs cut at the thighs (its hips named
    by a roles file): the other parts compare as one take, and the missing ones are named."""
    headless, legless = tmp_path / "headless.bvh", tmp_path / "legless.bvh"
    motionscope.save(assemble(without_joints(data_dir / RAISE, {"Head"})), headless)
    motionscope.save(assemble(without_joints(data_dir / RAISE, {"LowerLeg_L", "LowerLeg_R"}), roles=HIPS), legless)
    hips = ("--take-roles", roles_file(tmp_path / "hips.toml", HIPS))
    result = compared(headless, legless, *hips)
    legs = ("left thigh", "left shank", "left foot", "right thigh", "right shank", "right foot")
    hands = dict.fromkeys(("left hand", "right hand"), "neither take has the roles it needs")  # Bandai has no hand tips
    lacking = {"head": "the reference lacks a role it needs"} | dict.fromkeys(legs, "the take lacks a role it needs")
    assert result["left_out"] == lacking | hands
    assert set(result["parts"]) == {"trunk", "left upper arm", "left forearm", "right upper arm", "right forearm",
                                    "left hand reach", "right hand reach"}  # fmt: skip
    assert result["score"] == 100.0 and result["findings"] == []
    lines = run_cli("compare", headless, legless, *hips).stdout.splitlines()
    (said,) = [line for line in lines if line.startswith("left out")]
    assert "head, the reference lacks a role it needs" in said and "left shank, the take lacks a role it needs" in said
    assert not any(" head " in line or " left thigh " in line for line in lines if line.startswith("│"))
    # without the roles file the take has no hips: no body front to face, said in one line
    assert "'left_hip' is not resolved" in one_line_error(run_cli("compare", headless, legless))


@pytest.mark.parametrize("side", ["reference", "take"])
def test_a_take_shorter_than_a_second_is_one_line(data_dir, side):
    """The 8 s Bandai take read at 1000 fps lasts 0.24 s."""
    path = data_dir / RAISE
    message = one_line_error(run_cli("compare", path, path, f"--{side}-fps", "1000"))
    assert f"the {side} lasts 0.24 s" in message and "at least 1 s" in message


def test_a_still_take_is_one_line(data_dir, tmp_path):
    motion = motionscope.load(data_dir / RAISE)
    still = tmp_path / "still.bvh"
    held = np.repeat(motion.channel_values[:1], 60, axis=0)
    motionscope.save(dataclasses.replace(motion, channel_values=held, positions=np.repeat(motion.positions[:1], 60, axis=0)), still)
    for reference, take, who in ((data_dir / RAISE, still, "take"), (still, data_dir / RAISE, "reference")):
        assert f"the {who} does not move" in one_line_error(run_cli("compare", reference, take))


def test_takes_of_other_frame_rates_are_resampled(data_dir, tmp_path):
    """The HDM05 kick (AMC, 120 fps) against itself written as BVH at 60 fps (every other frame)."""
    kick = motionscope.load(data_dir / KICK)
    half = tmp_path / "kick60.bvh"
    motionscope.save(dataclasses.replace(kick, channel_values=kick.channel_values[::2], positions=kick.positions[::2],
                                         fps=kick.fps / 2), half)  # fmt: skip
    out = tmp_path / "pairs.csv"
    result = compared(data_dir / KICK, half, "-o", out)
    assert result["take_fps"] == pytest.approx(60.0) and result["reference_fps"] == pytest.approx(120.0)
    assert result["score"] >= 98 and result["findings"] == []
    assert max(part.get("max_deg", 0.0) for part in result["parts"].values()) <= 3.0
    assert result["timing"]["tempo_ratio"] == pytest.approx(1.0, rel=0.02)
    table = np.loadtxt(out, delimiter=",", skiprows=1)
    take_frames, take_times = table[:, 2], table[:, 3]
    assert take_frames.max() <= (kick.n_frames + 1) // 2 - 1  # the take's own frames, at 60 fps
    assert np.abs(take_frames / 60.0 - take_times).max() <= 0.5 / 60 + 1e-6  # rounded; 7 decimals
    reverse = compared(half, data_dir / KICK)
    assert reverse["score"] >= 98 and reverse["findings"] == []


def test_a_reference_much_longer_than_the_take_is_compared_and_noted(data_dir, tmp_path):
    """The take holds the first 40 % of the reference's movement: a result, with a note that the
    lengths are beyond the tempos the alignment allows; at 60 % there is no note."""
    motion = motionscope.load(data_dir / RAISE)
    notes = {}
    for share in (0.4, 0.6):
        frames = int(motion.n_frames * share)
        part = tmp_path / f"first{share}.bvh"
        motionscope.save(dataclasses.replace(motion, channel_values=motion.channel_values[:frames],
                                             positions=motion.positions[:frames]), part)  # fmt: skip
        shown = run_cli("compare", data_dir / RAISE, part)
        assert shown.returncode == 0 and "Traceback" not in shown.stderr, shown.stderr
        notes[share] = [line for line in shown.stdout.splitlines() if line.startswith("note:")]
    assert len(notes[0.4]) == 1 and "0.40x as long as the instructor's" in notes[0.4][0]
    assert notes[0.6] == []


def test_a_comparison_writes_json_or_csv_only_and_times_read_as_the_findings_say(data_dir, tmp_path):
    from motionscope.errors import OptionError

    motion = motionscope.load(data_dir / RAISE)
    with pytest.raises(OptionError, match=r"expected a comparison ending in \.json or \.csv"):
        motionscope.compare(motion, motion).write(tmp_path / "x.txt")
    assert list(tmp_path.iterdir()) == []
    assert [clock(t) for t in (0.0, 3.24, 59.96, 65.0, 600.04)] == ["0:00.0", "0:03.2", "1:00.0", "1:05.0", "10:00.0"]
