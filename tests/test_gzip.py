"""gzip-compressed motion files read as the plain ones (BVH, ASF/AMC; the marker formats are in
test_marker_readers.py), a corrupt gzip is one clear error, and ``load``/the command send a
marker file to the marker readers."""

from __future__ import annotations

import gzip
import shutil
from pathlib import Path

import numpy as np
import pytest

import motionscope
from motionscope.errors import MotionFormatError
from motionscope.io.compressed import format_suffix, is_compressed
from tests.command import motionscope as run_motionscope
from tests.command import one_line_error

UI_PRMD = "ui-prmd/vicon/correct/m01_s01_e01_positions.txt.gz"


def packed(source: Path, folder: Path, name: str | None = None) -> Path:
    """A gzip copy of ``source`` in ``folder``, named ``name`` or ``source``'s name + ``.gz``."""
    target = folder / (name or source.name + ".gz")
    with open(source, "rb") as plain, gzip.open(target, "wb") as out:
        shutil.copyfileobj(plain, out)
    return target


def test_format_suffix_is_the_type_under_the_gz():
    assert format_suffix("walk.C3D.gz") == ".c3d" and format_suffix("take.bvh") == ".bvh"
    assert format_suffix("m01_s01_e01_positions.txt.gz") == ".txt" and format_suffix("data.gz") == ""
    assert is_compressed("a.BVH.GZ") and not is_compressed("a.bvh")


def test_a_bvh_gz_loads_as_the_bvh(data_dir, tmp_path):
    source = data_dir / "bvh/cmu/01_01.bvh"
    plain, compressed = motionscope.load(source), motionscope.load(packed(source, tmp_path))
    assert compressed.n_frames == plain.n_frames and compressed.joint_names == plain.joint_names
    np.testing.assert_array_equal(compressed.positions, plain.positions)
    assert compressed.source.path.endswith("01_01.bvh.gz")


def test_an_amc_gz_with_its_asf_gz_loads_as_the_plain_pair(data_dir, tmp_path):
    cmu = data_dir / "asf_amc/cmu"
    plain = motionscope.load(cmu / "02_01.amc")
    amc = packed(cmu / "02_01.amc", tmp_path)
    asf = packed(cmu / "02.asf", tmp_path)
    compressed = motionscope.load(amc, skeleton=asf)
    np.testing.assert_array_equal(compressed.positions, plain.positions)
    beside = motionscope.load(packed(cmu / "02_01.amc", tmp_path, "02_01.amc.gz"), skeleton=cmu / "02.asf")
    np.testing.assert_array_equal(beside.positions, plain.positions)


def test_a_truncated_bvh_gz_is_one_clear_error(data_dir, tmp_path):
    whole = gzip.compress((data_dir / "bvh/cmu/01_01.bvh").read_bytes())
    cut = tmp_path / "cut.bvh.gz"
    cut.write_bytes(whole[: len(whole) // 3])
    with pytest.raises(MotionFormatError, match=r"cut\.bvh\.gz: not a readable gzip file \(.*\): expected a whole gzip stream"):
        motionscope.load(cut)
    plain_named = tmp_path / "text.bvh.gz"
    plain_named.write_bytes(b"HIERARCHY\nROOT Hips\n")  # a name ending .gz on a file that is not gzip
    with pytest.raises(MotionFormatError, match=r"text\.bvh\.gz: not a readable gzip file"):
        motionscope.load(plain_named)


def test_load_sends_a_marker_table_to_the_readers_and_says_how_to_name_its_columns(data_dir):
    with pytest.raises(MotionFormatError, match=r"has no header row naming the markers.*--markers plug-in-gait"):
        motionscope.load(data_dir / UI_PRMD)


def test_load_names_the_marker_formats_among_those_it_reads(tmp_path):
    (tmp_path / "walk.xyz").write_text("1 2 3\n")
    with pytest.raises(MotionFormatError, match=r"unknown file type '\.xyz': expected one of \.bvh \(BVH\), \.amc \(ASF/AMC\), "
                       r"\.c3d \(C3D\), \.trc \(TRC\), \.tsv \(Qualisys TSV\), \.txt \(marker table\), \.csv \(marker table\)"):
        motionscope.load(tmp_path / "walk.xyz")


def test_the_command_says_how_to_read_a_headerless_table_in_one_line(data_dir):
    line = one_line_error(run_motionscope("info", data_dir / UI_PRMD))
    assert "m01_s01_e01_positions.txt.gz line 1: has no header row" in line and "--markers plug-in-gait --fps 100 --units mm" in line


def test_compare_takes_markers_for_both_sides_and_each():
    result = run_motionscope("compare", "--help")
    assert result.returncode == 0
    for option in ("--markers", "--reference-markers", "--take-markers"):
        assert option in result.stdout
