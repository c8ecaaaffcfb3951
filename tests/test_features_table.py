"""The features table and the features / symmetry commands."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import motionscope
from motionscope.cli import app
from motionscope.features.angles import bone_angle_rates
from motionscope.features.speed import hand_speed
from motionscope.features.symmetry import frontal_plane
from motionscope.demo import routine
from motionscope.features.table import feature_table

DOCS = Path(__file__).resolve().parents[1] / "docs" / "features.md"
runner = CliRunner()


def documented(column: str, text: str) -> bool:
    """A column is documented if the docs name it, or name it with its side / axis / bone folded."""
    if f"`{column}`" in text:
        return True
    for spelled in re.findall(r"`([a-z0-9_<>/]+)`", text):
        pattern = re.escape(spelled).replace(r"<bone>", "[a-z_]+").replace(r"x/y/z", "[xyz]")
        if re.fullmatch(pattern, column):
            return True
    return False


def test_every_column_is_documented_and_matches_its_feature():
    motion, _ = routine()
    names, table = feature_table(motion)
    assert table.shape == (motion.frames, len(names)) and len(set(names)) == len(names)
    text = DOCS.read_text()
    assert [n for n in names if not documented(n, text)] == []
    column = dict(zip(names, table.T))
    np.testing.assert_array_equal(column["hand_speed_right_m_s"], hand_speed(motion, "right"))
    angles = bone_angle_rates(motion)
    np.testing.assert_array_equal(column["bone_velocity_left_forearm_deg_s"], angles.velocity_deg_s[:, angles.names.index("left_forearm")])
    plane = frontal_plane(motion)
    np.testing.assert_array_equal(column["back_to_hand_left_z"], plane.left[:, 2])
    np.testing.assert_array_equal(column["mirror_distance_rel"], plane.mirror_distance_m / plane.arm_length_m)
    assert np.isfinite(table).all()


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_features_command_writes_the_table(data_dir, tmp_path, suffix):
    path = data_dir / "bvh/bandai-2/dataset-2_wave-left-hand_normal_001.bvh"
    out = tmp_path / f"features{suffix}"
    result = runner.invoke(app, ["features", str(path), "-o", str(out)])
    assert result.exit_code == 0, result.output
    names, table = feature_table(motionscope.load(path))
    if suffix == ".csv":
        header = out.read_text().splitlines()[0].split(",")
        written = np.loadtxt(out, delimiter=",", skiprows=1)
        assert header == names
        np.testing.assert_allclose(written, table, atol=1e-7)
    else:
        import pyarrow.parquet as pq

        read = pq.read_table(out)
        assert read.column_names == names
        np.testing.assert_array_equal(read.column("yaw_deg").to_numpy(), table[:, names.index("yaw_deg")])


def test_symmetry_command(data_dir):
    folder = data_dir / "bvh/bandai-2"
    summaries = {}
    for action in ("raise-up-both-hands", "raise-up-left-hand"):
        result = runner.invoke(app, ["symmetry", str(folder / f"dataset-2_{action}_normal_001.bvh"), "--json"])
        assert result.exit_code == 0, result.output
        summaries[action] = json.loads(result.stdout)
    both, left = summaries["raise-up-both-hands"], summaries["raise-up-left-hand"]
    assert {"mean_abs_height_diff_m", "mean_mirror_distance_m", "mean_mirror_distance_rel", "symmetry_index", "lag_s", "segments"} <= set(both)
    assert both["mean_mirror_distance_rel"] * 3 < left["mean_mirror_distance_rel"]
    assert both["symmetry_index"] > left["symmetry_index"]
    readable = runner.invoke(app, ["symmetry", str(folder / "dataset-2_raise-up-left-hand_normal_001.bvh")])
    assert "% of arm length" in readable.stdout and "symmetry index" in readable.stdout
    bad = runner.invoke(app, ["symmetry", str(folder / "dataset-2_raise-up-left-hand_normal_001.bvh"), "--facing", "sideways"])
    assert bad.exit_code == 2 and "expected per_frame or global" in bad.stderr
