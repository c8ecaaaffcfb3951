"""Each finding carries its episode (``start_s``/``end_s``, ``start_frame``/``end_frame``, the
take's time and own frames; docs/compare.md): for a part, the run of matched pairs around its
peak where it differs by more than ``FINDING_DEG``. Known from the injected difference: a bone
lowered by ``D`` deg times ``sin^2`` over 0.7 s (``motionscope.injected.bump``) differs by more
than 5 deg where ``D sin^2(pi phase) > 5``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import motionscope
from motionscope.comparison.findings import FINDING_DEG
from tests.test_compare import RAISE, with_bone_lowered
from tests.test_compare_references import WAVE, lowered

SPAN_S = 0.7
"""The injected bump's length (``with_bone_lowered``'s default)."""
EDGE_FRAMES = 2
"""How far an episode's ends may lie from the bump's crossing of FINDING_DEG: the alignment's
and the bridging's frame (at 30 fps, 0.07 s)."""


def half_width_s(excess_deg: float) -> float:
    """Half the time a bump of ``excess_deg`` at its middle stays above FINDING_DEG."""
    phase = np.arcsin(np.sqrt(FINDING_DEG / excess_deg)) / np.pi  # where sin^2 reaches the threshold
    return float((0.5 - phase) * SPAN_S)


def assert_episode(finding: dict, fps: float, middle_s: float, excess_deg: float) -> None:
    assert finding["start_s"] <= finding["time_s"] <= finding["end_s"], finding
    assert finding["start_frame"] <= finding["frame"] <= finding["end_frame"], finding
    assert finding["start_frame"] == round(finding["start_s"] * fps) and finding["end_frame"] == round(finding["end_s"] * fps)
    half = half_width_s(excess_deg)
    assert finding["start_s"] == pytest.approx(middle_s - half, abs=EDGE_FRAMES / fps), (finding, middle_s - half)
    assert finding["end_s"] == pytest.approx(middle_s + half, abs=EDGE_FRAMES / fps), (finding, middle_s + half)


def test_a_pose_findings_episode_is_where_its_part_differs_by_more_than_the_threshold(data_dir: Path, tmp_path):
    original, changed = with_bone_lowered(data_dir / RAISE, "left_elbow", "left_wrist", 30.0, 4.0)
    result = motionscope.compare(original, changed)
    result.write(tmp_path / "result.json")
    findings = json.loads((tmp_path / "result.json").read_text(encoding="utf-8"))["findings"]
    assert findings[0]["part"] == "left forearm"
    assert_episode(findings[0], result.take_fps, 4.0, 30.0)
    assert findings[0] == result.findings[0].as_dict()
    for finding in findings:  # every finding's episode holds its moment
        assert finding["start_s"] <= finding["time_s"] <= finding["end_s"], finding


def test_a_finding_beyond_the_references_spread_carries_its_episode(data_dir: Path):
    """Two references 20 deg apart and a learner 40 deg off the first: 20 deg beyond their spread."""
    wave = data_dir / WAVE
    middle_s = motionscope.load(wave).duration_s / 2
    references = with_bone_lowered(wave, "left_elbow", "left_wrist", 20.0, middle_s)
    result = motionscope.compare(list(references), lowered(wave, 40.0, middle_s))
    top = result.findings[0].as_dict()
    assert top["part"] == "left forearm" and result.references == 2
    assert_episode(top, result.take_fps, middle_s, 20.0)
