"""What motionscope writes is read back as written: CSV safe in spreadsheets, JSON that is JSON."""

from __future__ import annotations

import csv
import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import motionscope
from typer.testing import CliRunner

from motionscope import cli
from motionscope.io.jsontext import finite_or_none, json_text
from motionscope.io.load import load
from motionscope.io.table import position_table, write_table
from motionscope.keyframes import Keyframes
from motionscope.viewer.page import viewer_html

from .bvh_text import chain_bvh

runner = CliRunner()
SRC = Path(__file__).resolve().parents[1] / "src"


def strict_json(text: str):
    """``json.loads`` that refuses NaN, Infinity and -Infinity, as every other parser does."""

    def refuse(constant: str):
        raise ValueError(f"not JSON: {constant}")

    return json.loads(text, parse_constant=refuse)


# ---------------------------------------------------------------- CSV


NAMES = ["frame", 'say "hi"', "=HYPERLINK(\"http://x\")", "+1", "-cmd", "@SUM(A1)", "\ttab", "\rcr", "a,b", "plain"]


def test_csv_text_fields_read_back_safe_and_numbers_unchanged(tmp_path):
    rng = np.random.default_rng(3)
    table = np.column_stack([np.arange(6), rng.uniform(-5, 5, size=(6, len(NAMES) - 1))])
    write_table(tmp_path / "t.csv", NAMES, table)
    with open(tmp_path / "t.csv", newline="", encoding="utf-8") as handle:
        rows = list(csv.reader(handle))
    assert rows[0] == ["frame", 'say "hi"', "'=HYPERLINK(\"http://x\")", "'+1", "'-cmd", "'@SUM(A1)",
                       "'\ttab", "'\rcr", "a,b", "plain"]
    values = np.array(rows[1:], dtype=float)  # negative numbers were not prefixed
    assert (table[:, 1:] < 0).any()
    np.testing.assert_allclose(values, table, atol=5e-8)


def test_a_quote_and_a_formula_in_a_joint_name_survive_export(tmp_path):
    text, _ = chain_bvh("ZXY", frames=4)
    text = text.replace("JOINT A", 'JOINT =cmd|"/c calc"!A0').replace("JOINT C", 'JOINT say"hi')
    (tmp_path / "odd.bvh").write_text(text)
    motion = load(tmp_path / "odd.bvh")
    result = runner.invoke(cli.app, ["export", str(tmp_path / "odd.bvh"), "-o", str(tmp_path / "odd.csv")])
    assert result.exit_code == 0, result.output
    with open(tmp_path / "odd.csv", newline="", encoding="utf-8") as handle:
        rows = list(csv.reader(handle))
    names, table = position_table(motion)
    assert rows[0] == [("'" + n if n.startswith("=") else n) for n in names]
    assert "'=cmd|\"/c calc\"!A0_x" in rows[0] and 'say"hi_x' in rows[0]
    np.testing.assert_allclose(np.array(rows[1:], dtype=float), table, atol=5e-8)


def test_keyframes_csv_reads_back(tmp_path):
    found = Keyframes("robust", 30.0, 100, np.array([3, 50, 90]), ("static", "action", "static"),
                      np.array([-1.25, 0.5, 2.0]))
    found.write(tmp_path / "k.csv")
    with open(tmp_path / "k.csv", newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    assert [int(r["frame"]) for r in rows] == [3, 50, 90]
    assert [r["kind"] for r in rows] == ["static", "action", "static"]
    assert [float(r["score"]) for r in rows] == [-1.25, 0.5, 2.0]


# ---------------------------------------------------------------- JSON


def test_finite_or_none_replaces_every_non_finite_number_at_any_depth():
    value = {"a": math.nan, "b": [1.0, math.inf, (np.float64(-np.inf), 2)], "c": np.array([[np.nan, 3.5]]),
             "d": np.float32(4.5), "e": "NaN", "f": None, "g": np.int64(7)}
    cleaned = finite_or_none(value)
    assert cleaned == {"a": None, "b": [1.0, None, [None, 2]], "c": [[None, 3.5]], "d": 4.5, "e": "NaN", "f": None, "g": 7}
    assert strict_json(json_text(value)) == cleaned


def test_keyframes_json_file_and_cli_json_are_json(tmp_path, monkeypatch):
    found = Keyframes("simplify", 30.0, 10, np.array([0, 9]), ("shape", "shape"), np.array([np.nan, np.inf]),
                      parameters={"tolerance": math.inf})
    found.write(tmp_path / "k.json")
    written = strict_json((tmp_path / "k.json").read_text())
    assert written["scores"] == [None, None] and written["parameters"] == {"tolerance": None}

    text, _ = chain_bvh("ZXY", frames=40)
    (tmp_path / "t.bvh").write_text(text)
    monkeypatch.setattr(cli, "motion_info", lambda motion: {"height_m": math.nan, "frames": motion.frames})
    info = runner.invoke(cli.app, ["info", str(tmp_path / "t.bvh"), "--json"])
    assert info.exit_code == 0 and strict_json(info.stdout) == {"height_m": None, "frames": 40}
    import motionscope.keyframes

    monkeypatch.setattr(motionscope.keyframes, "extract_keyframes", lambda *a, **k: found)
    keyframes = runner.invoke(cli.app, ["keyframes", str(tmp_path / "t.bvh"), "--json"])
    assert keyframes.exit_code == 0, keyframes.output
    assert strict_json(keyframes.stdout)["scores"] == [None, None]


def test_symmetry_json_with_an_undetermined_lag_is_json(tmp_path, monkeypatch):
    from motionscope.features import symmetry

    text, _ = chain_bvh("ZXY", frames=40)
    (tmp_path / "t.bvh").write_text(text)
    monkeypatch.setattr(symmetry, "symmetry_summary", lambda *a, **k: {"lag_s": math.nan, "segments": []})
    result = runner.invoke(cli.app, ["symmetry", str(tmp_path / "t.bvh"), "--json"])
    assert result.exit_code == 0, result.output
    assert strict_json(result.stdout) == {"lag_s": None, "segments": []}


def test_viewer_payload_with_non_finite_values_is_json():
    payload = {"name": "x", "summary": {"lag_s": math.nan, "values": [1.0, -math.inf]}}
    page = viewer_html(payload)
    inlined = re.search(r'<script[^>]*id="motionscope-data"[^>]*>(.*?)</script>', page, re.DOTALL)
    assert inlined is not None
    assert strict_json(inlined.group(1))["summary"] == {"lag_s": None, "values": [1.0, None]}


# ---------------------------------------------------------------- no native threads left at exit

THREADS_AFTER_LOAD = """
import os, sys
from motionscope.cli import app
from motionscope.features.symmetry import symmetry_summary
from motionscope.io.load import load
before = sorted(os.listdir("/proc/self/task"))
symmetry_summary(load(sys.argv[1]))
after = sorted(os.listdir("/proc/self/task"))
print(len(before), len(after))
"""


@pytest.mark.skipif(not os.path.isdir("/proc/self/task"), reason="counts threads in /proc")
def test_loading_a_take_starts_no_thread(tmp_path):
    """A native thread pool alive at interpreter exit can abort the process after its output
    (``terminate called without an active exception``): reading a take starts none."""
    from motionscope.demo import routine

    take = motionscope.save(routine()[0], tmp_path / "demo.bvh")
    done = subprocess.run([sys.executable, "-c", THREADS_AFTER_LOAD, str(take)], capture_output=True, text=True,
                          env={**os.environ, "PYTHONPATH": str(SRC)}, check=False, timeout=120)
    assert done.returncode == 0, done.stderr
    before, after = map(int, done.stdout.split())
    assert after == before


def test_text_table_lines_up_columns_under_a_rule():
    from motionscope.text import text_table

    table = text_table([("left_wrist", "12.5 %", "3-9"), ("head", "100.0 %", "")], title="markers",
                       header=("marker", "present", "gaps"), right=(1,))
    assert table.splitlines() == [
        "markers",
        "  marker      present  gaps",
        "  ----------  -------  ----",
        "  left_wrist   12.5 %  3-9",
        "  head        100.0 %",
    ]
