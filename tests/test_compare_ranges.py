"""compare's range of motion against several references: each part's ``range_deg``,
``reference_range_deg`` and ``range_deviation``, the take's ``range_deviation`` and
``combined_deviation`` (docs/compare.md, "Several references"; docs/markers.md, UI-PRMD), and
``parts=`` naming parts (the instructor's protocol)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import motionscope
from motionscope.comparison.parts import body_features
from motionscope.errors import OptionError
from motionscope.injected import with_bone_turned
from tests.command import motionscope as run_cli
from tests.command import one_line_error
from tests.test_compare_deviation import PRMD, PRMD_READING, WAVE, prmd


@pytest.fixture(scope="module")
def shank(data_dir: Path):
    """The Bandai wave (its legs all but still) and a function giving a copy with the left shank
    swung forward by ``degrees`` at a frame in the middle (a sin^2 bump over 0.7 s, 0 at the start)."""
    original = motionscope.load(data_dir / WAVE)
    middle_s = round(original.duration_s / 2 * original.fps) / original.fps  # the bump's top on a frame
    return original, lambda degrees: with_bone_turned(original, "left_knee", "left_ankle", degrees, middle_s, 0.7, "forward")


def test_a_shank_swung_forward_by_a_known_angle_ranges_that_far_from_its_start(shank):
    """The copy's shank at the bump's top is the original's turned by 30 deg, and its first frame
    is the original's: by the triangle inequality its range lies within the original's range
    ``r0`` of 30 deg. Against the original and a copy swung 10 deg (two references, so each one's
    own deviation is their difference), its range deviation is its distance from their mean range
    over that difference (about (30 - 5) / 10)."""
    original, swung = shank
    references = [original, swung(10.0)]
    r0 = motionscope.compare(references, original).parts["left shank"]["range_deg"]
    assert r0 < 3.0  # the premise: the wave hardly moves the shank
    turned = motionscope.compare(references, swung(30.0)).parts["left shank"]
    assert 30.0 - r0 <= turned["range_deg"] <= 30.0 + r0
    ten = motionscope.compare(references, swung(10.0)).parts["left shank"]["range_deg"]
    assert 10.0 - r0 <= ten <= 10.0 + r0
    assert turned["reference_range_deg"] == pytest.approx((r0 + ten) / 2)
    assert turned["range_deviation"] == pytest.approx(abs(turned["range_deg"] - (r0 + ten) / 2) / (ten - r0))
    assert 2.0 < turned["range_deviation"] < 3.5


def test_with_two_references_each_of_them_deviates_in_range_by_one_half(shank):
    """Two references' ranges lie half their difference from their mean, and each one's own
    deviation (to the other) is the whole difference: every part that ranges differently, 0.5."""
    original, swung = shank
    result = motionscope.compare([original, swung(10.0)], original)
    values = [m["range_deviation"] for m in result.parts.values() if m.get("range_deviation") is not None]
    assert values and values == pytest.approx([0.5] * len(values))
    assert result.range_deviation == pytest.approx(0.5)
    assert result.combined_deviation == pytest.approx(result.deviation + 0.5)


def test_one_reference_has_no_range_deviation(shank):
    original, swung = shank
    result = motionscope.compare(original, swung(20.0))
    assert result.range_deviation is None and result.combined_deviation is None
    assert result.as_dict()["range_deviation"] is None and result.as_dict()["combined_deviation"] is None
    assert all("range_deviation" not in measures for measures in result.parts.values())


def largest_angle_from_first_deg(directions: np.ndarray) -> float:
    """The independent computation: arccos of the unit vectors' dot products with the first."""
    unit = directions / np.linalg.norm(directions, axis=1, keepdims=True)
    return float(np.degrees(np.arccos(np.clip(unit @ unit[0], -1.0, 1.0))).max())


def test_ranges_on_ui_prmd_match_an_independent_computation(data_dir):
    """UI-PRMD m07 (shoulder abduction), subject 1's incorrect repetition against the first correct
    repetitions of subjects 2-5 (no frames missing in any): each part's range is the largest
    angle from the first frame of its body-frame direction, the learner's and each reference's
    over all its frames; the deviation is ``|learner - mean| / (R / (R - 1) * std)`` (each
    reference's range minus the mean of the others' is R / (R - 1) times its distance from the mean)."""
    references = [prmd(data_dir, "07", subject, "01") for subject in ("02", "03", "04", "05")]
    take = prmd(data_dir, "07", "01", "01", correct=False)
    assert not any(m.missing_frames.any() for m in (*references, take))
    result = motionscope.compare(references, take)
    assert not result.mirror and len(np.unique(result.alignment.take)) == take.n_frames
    learner, refs = body_features(take), [body_features(r) for r in references]
    deviations = []
    for name, measures in result.parts.items():
        if "range_deg" not in measures:
            continue
        ranges = np.array([largest_angle_from_first_deg(r.directions[name]) for r in refs])
        assert measures["range_deg"] == pytest.approx(largest_angle_from_first_deg(learner.directions[name]), abs=1e-5)
        assert measures["reference_range_deg"] == pytest.approx(ranges.mean(), abs=1e-5)
        expected = abs(measures["range_deg"] - ranges.mean()) / (len(ranges) / (len(ranges) - 1) * ranges.std())
        assert measures["range_deviation"] == pytest.approx(expected, rel=1e-5)
        deviations.append(expected)
    assert len(deviations) == 14  # every part of the Plug-in Gait body
    assert result.range_deviation == pytest.approx(np.mean(deviations), rel=1e-5)
    assert result.combined_deviation == pytest.approx(result.deviation + result.range_deviation)
    # the incorrect abduction: the arm does not range as the references' do
    assert result.parts["right upper arm"]["range_deviation"] > 1.0


def test_parts_by_name_report_and_judge_those_parts_alone(data_dir):
    """``parts=`` a list of part names: only they (and the reach of an arm among them) are
    reported, and the alignment does not change, so their measures and the take's deviations
    are those of the comparison over every part, aggregated over them alone."""
    references = [prmd(data_dir, "07", subject, "01") for subject in ("02", "03", "04", "05")]
    take = prmd(data_dir, "07", "01", "02", correct=False)
    chosen = ["right upper arm", "trunk", "right forearm"]
    every, named = motionscope.compare(references, take), motionscope.compare(references, take, parts=chosen)
    assert set(named.parts) == {"trunk", "right upper arm", "right forearm", "right hand reach"}
    for name, measures in named.parts.items():
        assert measures == pytest.approx(every.parts[name])
    parts = [every.parts[name] for name in chosen]
    weighted = sum(m["deviation"] * m["moved_deg"] for m in parts) / sum(m["moved_deg"] for m in parts)
    assert named.deviation == pytest.approx(weighted)
    assert named.range_deviation == pytest.approx(np.mean([m["range_deviation"] for m in parts]))
    assert named.combined_deviation == pytest.approx(weighted + named.range_deviation)


@pytest.mark.parametrize("parts", [["right elbow"], [], "hands"])
def test_an_unknown_part_name_is_an_option_error(shank, parts):
    original, swung = shank
    with pytest.raises(OptionError, match="expected"):
        motionscope.compare(original, swung(10.0), parts=parts)


def test_the_command_prints_and_writes_the_range_deviations_and_takes_part_names(data_dir, tmp_path):
    files = [data_dir / PRMD / "correct" / f"m07_s{subject}_e01_positions.txt.gz" for subject in ("02", "03", "04")]
    take = data_dir / PRMD / "incorrect" / "m07_s01_e01_positions_inc.txt.gz"
    reading = ["--markers", PRMD_READING["markers"], "--fps", "100", "--units", "mm"]
    out = tmp_path / "compare.json"
    more = ["--reference", files[1], "--reference", files[2]]
    result = run_cli("compare", files[0], take, *more, *reading, "--parts", "right upper arm, right forearm", "-o", out)
    assert result.returncode == 0, result.stderr
    written = json.loads(out.read_text())
    assert set(written["parts"]) == {"right upper arm", "right forearm", "right hand reach"}
    assert written["combined_deviation"] == pytest.approx(written["deviation"] + written["range_deviation"])
    assert {"range_deg", "reference_range_deg", "range_deviation"} <= set(written["parts"]["right forearm"])
    assert f"range deviation {written['range_deviation']:.2f}" in result.stdout
    assert f"combined {written['combined_deviation']:.2f}" in result.stdout
    error = one_line_error(run_cli("compare", files[0], take, *reading, "--parts", "right thigh,right elbow"))
    assert "--parts right thigh,right elbow: expected arms, legs or all, or part names" in error
