"""motionscope.compare against several references: a difference inside the references' own
spread is no finding, one beyond it is told by the excess (docs/compare.md, "Several
references")."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import motionscope
from motionscope.errors import OptionError
from tests.command import motionscope as run_cli
from tests.command import one_line_error
from tests.test_compare import bone_angle_deg, with_bone_lowered

WAVE = "bvh/bandai-2/dataset-2_wave-both-hands_elderly_002.bvh"
HDM05 = Path("asf_amc/hdm05")


@pytest.fixture(scope="module")
def wave_path(data_dir: Path) -> Path:
    return data_dir / WAVE


@pytest.fixture(scope="module")
def middle_s(wave_path: Path) -> float:
    return motionscope.load(wave_path).duration_s / 2


@pytest.fixture(scope="module")
def references(wave_path, middle_s):
    """A real take and a copy with the left forearm 20 deg lower around the middle: two correct
    performances 20 deg apart there."""
    return with_bone_lowered(wave_path, "left_elbow", "left_wrist", 20.0, middle_s)


def lowered(path: Path, degrees: float, middle_s: float):
    return with_bone_lowered(path, "left_elbow", "left_wrist", degrees, middle_s)[1]


def test_a_learner_inside_the_references_spread_is_not_told_to_change(references, wave_path, middle_s):
    original, other = references
    take = lowered(wave_path, 15.0, middle_s)  # between the two references, on their great circle
    alone = motionscope.compare(original, take)
    assert alone.findings[0].part == "left forearm"  # against one reference, it would be told
    both = motionscope.compare([original, other], take)
    assert both.references == 2 and both.as_dict()["references"] == 2
    assert "left forearm" not in {finding.part for finding in both.findings}
    assert both.findings == []
    assert both.parts["left forearm"]["max_deg"] < 1.0
    # the spread is the references' own difference where they differ, 0 where they do not
    spread = both.parts["left forearm"]["spread_deg"]
    assert 0.0 < spread < 20.0
    # (the velocities in the alignment shift the path by a frame about the lowered forearm: 0.03 deg measured)
    assert both.parts["right forearm"]["spread_deg"] == pytest.approx(0.0, abs=0.1)
    assert both.score > alone.score


def test_a_learner_beyond_the_spread_is_told_the_excess(references, wave_path, middle_s):
    original, other = references
    take = lowered(wave_path, 40.0, middle_s)
    middle = int(round(middle_s * original.fps))
    beyond_nearest = bone_angle_deg(other, take, "left_elbow", "left_wrist", middle)  # from the positions alone
    assert beyond_nearest == pytest.approx(20.0, abs=0.5)
    both = motionscope.compare([original, other], take)
    top = both.findings[0]
    assert top.part == "left forearm" and top.direction == "lower"
    assert top.value == pytest.approx(beyond_nearest, abs=1.0)
    assert abs(top.time_s - middle_s) <= 0.2
    alone = motionscope.compare(original, take)
    assert alone.findings[0].value == pytest.approx(40.0, abs=3.0)
    # the references' region is centred between them: the other way from both is not excused
    raised = lowered(wave_path, -20.0, middle_s)
    away = motionscope.compare([original, other], raised)
    assert away.findings[0].part == "left forearm"
    assert away.findings[0].value == pytest.approx(motionscope.compare(original, raised).findings[0].value, abs=1.0)


def test_a_single_reference_in_a_list_is_the_single_reference_result(references, wave_path, middle_s):
    original, _ = references
    take = lowered(wave_path, 40.0, middle_s)
    single = motionscope.compare(original, take).as_dict()
    assert json.dumps(motionscope.compare([original], take).as_dict()) == json.dumps(single)
    assert single["references"] == 1
    assert all("spread_deg" not in measures for measures in single["parts"].values())


def test_a_reference_against_itself_twice_is_the_single_reference_result(references, wave_path, middle_s):
    """Two identical references spread by nothing: the numbers are those of one."""
    original, _ = references
    take = lowered(wave_path, 30.0, middle_s)
    single = motionscope.compare(original, take)
    twice = motionscope.compare([original, original], take)
    assert twice.score == pytest.approx(single.score, abs=1e-9)
    for name, measures in single.parts.items():
        key = "max_deg" if "max_deg" in measures else "max_cm"
        assert twice.parts[name][key] == pytest.approx(measures[key], abs=1e-6)
    assert [f.sentence for f in twice.findings] == [f.sentence for f in single.findings]


def mean_difference_deg(result) -> float:
    return float(np.mean([measures["mean_deg"] for measures in result.parts.values() if "mean_deg" in measures]))


@pytest.mark.parametrize("movement", ["kickLFront1Reps", "throwBasketball", "depositFloorR"])
def test_two_actors_as_references_judge_a_third_more_leniently(data_dir, movement):
    """HDM05: the first clip of a movement by actors bd and bk as the references, dg's as the
    take. Real people differ from each other; the take differs less from their spread than from
    either of them alone."""
    bd, bk, dg = (motionscope.load(sorted((data_dir / HDM05).glob(f"HDM_{actor}_{movement}_*_120.amc"))[0])
                  for actor in ("bd", "bk", "dg"))
    both = motionscope.compare([bd, bk], dg)
    alone = [motionscope.compare(reference, dg) for reference in (bd, bk)]
    assert both.references == 2
    assert np.mean([m["spread_deg"] for m in both.parts.values() if "spread_deg" in m]) > 5.0  # they do differ
    assert mean_difference_deg(both) < 0.7 * min(mean_difference_deg(one) for one in alone)
    assert both.score > max(one.score for one in alone)
    assert both.findings[0].value < alone[0].findings[0].value


def test_an_empty_list_of_references_is_an_option_error(references):
    with pytest.raises(OptionError, match="at least one reference"):
        motionscope.compare([], references[0])


def test_mirror_swaps_every_references_sides(data_dir):
    left = [motionscope.load(data_dir / f"bvh/bandai-2/dataset-2_raise-up-left-hand_{style}_001.bvh") for style in ("elderly", "normal")]
    right = motionscope.load(data_dir / "bvh/bandai-2/dataset-2_raise-up-right-hand_elderly_001.bvh")
    plain = motionscope.compare(left, right)
    mirrored = motionscope.compare(left, right, mirror=True)
    assert mirrored.score > plain.score + 10


def test_several_references_are_deterministic(references, wave_path, middle_s):
    take = lowered(wave_path, 40.0, middle_s)
    first, second = (json.dumps(motionscope.compare(list(references), take).as_dict()) for _ in range(2))
    assert first == second


def test_the_command_takes_more_references(references, wave_path, middle_s, tmp_path):
    original, other = references
    paths = {name: tmp_path / f"{name}.bvh" for name in ("other", "inside", "beyond")}
    motionscope.save(other, paths["other"])
    motionscope.save(lowered(wave_path, 15.0, middle_s), paths["inside"])
    motionscope.save(lowered(wave_path, 40.0, middle_s), paths["beyond"])
    inside = run_cli("compare", wave_path, paths["inside"], "--reference", paths["other"], "--json")
    assert inside.returncode == 0, inside.stderr
    written = json.loads(inside.stdout)
    assert written["references"] == 2 and written["findings"] == []
    assert written["parts"]["left forearm"]["spread_deg"] > 0
    shown = run_cli("compare", wave_path, paths["beyond"], "--reference", paths["other"], "--reference", wave_path)
    assert shown.returncode == 0, shown.stderr
    assert "left forearm 20 deg lower than the instructor's" in shown.stdout
    assert "2 more references" in shown.stdout and "spread" in shown.stdout


def test_the_command_refuses_a_reference_it_cannot_read_and_never_writes_over_one(references, wave_path, tmp_path):
    broken = tmp_path / "broken.bvh"
    broken.write_text("HIERARCHY\nnot a skeleton\n")
    assert "broken.bvh" in one_line_error(run_cli("compare", wave_path, wave_path, "--reference", broken))
    assert "missing.bvh" in one_line_error(run_cli("compare", wave_path, wave_path, "--reference", tmp_path / "missing.bvh"))
    other = tmp_path / "other.bvh"
    motionscope.save(references[1], other)
    alias = tmp_path / "out.json"  # an output that is the extra reference, through a link
    alias.symlink_to(other)
    before = other.read_bytes()
    refused = one_line_error(run_cli("compare", wave_path, wave_path, "--reference", other, "-o", alias))
    assert "other.bvh" in refused or "out.json" in refused, refused
    assert other.read_bytes() == before
