"""The command line: what a user types and sees."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import motionscope
from motionscope.cli import app

runner = CliRunner()


def run(*args: str):
    return runner.invoke(app, [str(a) for a in args])


def test_info_json_reports_the_facts(data_dir):
    path = data_dir / "bvh/bandai-1/dataset-1_bow_active_001.bvh"
    result = run("info", path, "--json")
    assert result.exit_code == 0, result.output
    facts = json.loads(result.stdout)
    assert {"format", "frames", "fps", "duration_s", "joints", "roles", "up_axis", "units", "height_m"} <= set(facts)
    assert facts["format"] == "bvh" and facts["frames"] == 128
    assert facts["fps"] == pytest.approx(30.0, rel=1e-5)
    assert facts["duration_s"] == pytest.approx(127 / 30, rel=1e-5)
    assert facts["up_axis"] == "+Y" and facts["units"] == "cm"
    assert facts["decided"]["units"]["how"] == "inferred"
    assert facts["roles"]["left_wrist"] == "Hand_L" and "Hand_L" in facts["joints"]
    assert 1.4 < facts["height_m"] < 2.1


def test_info_readable_summary(data_dir):
    result = run("info", data_dir / "bvh/cmu/01_01.bvh")
    assert result.exit_code == 0
    assert "120.000 fps" in result.stdout and "left_wrist" in result.stdout and "LeftHand" in result.stdout


ENDS_AT_ONCE = (
    "import atexit, sys\n"
    "class Teardown:\n"
    "    def __del__(self):\n"
    "        print('torn down', file=sys.stderr)\n"
    "kept = Teardown()\n"
    "from motionscope.cli import main\n"
    "sys.argv = ['motionscope', *sys.argv[1:]]\n"
    "try:\n    main()\n"
    "finally:\n    atexit.register(print, 'exit handler ran', file=sys.stderr)\n"
)


@pytest.mark.parametrize(("args", "status"), [(["info", "TAKE", "--json"], 0), (["info", "MISSING.bvh"], 2), (["infoo"], 2)],
                         ids=["done", "bad-file", "bad-command"])
def test_the_process_ends_with_the_commands_status_after_its_exit_handlers_without_teardown(data_dir, tmp_path, args, status):
    """The exit handlers run, stdout (a pipe, so buffered) is flushed whole and the status is the
    command's; the teardown, which would delete ``kept`` and print ``torn down``, is left out."""
    take = data_dir / "bvh/bandai-1/dataset-1_bow_active_001.bvh"
    named = {"TAKE": str(take), "MISSING.bvh": str(tmp_path / "missing.bvh")}
    result = subprocess.run([sys.executable, "-c", ENDS_AT_ONCE, *(named.get(arg, arg) for arg in args)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == status, result.stderr
    assert result.stderr.splitlines()[-1] == "exit handler ran" and "torn down" not in result.stderr
    if status == 0:
        assert json.loads(result.stdout)["frames"] == motionscope.load(take).n_frames


READ_ONLY_THREADS = (
    "import os, sys\n"
    "from motionscope.cli import main\n"
    "sys.argv = ['motionscope', *sys.argv[1:]]\n"
    "try:\n    main()\nexcept SystemExit:\n    pass\n"
    "print(os.environ.get('OPENBLAS_NUM_THREADS'), len(os.listdir('/proc/self/task')), file=sys.stderr)\n"
)


def numpy_blas() -> str:
    """The BLAS numpy was built with, as numpy names it (``scipy-openblas`` for the wheels)."""
    return str(np.show_config(mode="dicts")["Build Dependencies"]["blas"]["name"])


@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="counts threads in /proc (Linux)")
@pytest.mark.skipif("openblas" not in numpy_blas(), reason="OPENBLAS_NUM_THREADS is OpenBLAS's: numpy here uses another BLAS")
@pytest.mark.parametrize("command", [["info"], ["export", "-o", "OUT.csv"]], ids=["info", "export"])
def test_info_and_export_run_numpy_without_blas_helper_threads_unless_the_user_chose(data_dir, tmp_path, command):
    take = str(data_dir / "bvh/bandai-1/dataset-1_bow_active_001.bvh")
    args = [command[0], take, *(str(tmp_path / arg) if arg.startswith("OUT") else arg for arg in command[1:])]
    env = {name: value for name, value in os.environ.items() if name != "OPENBLAS_NUM_THREADS"}
    ours = subprocess.run([sys.executable, "-c", READ_ONLY_THREADS, *args], env=env, capture_output=True, text=True, check=True)
    assert ours.stderr.split()[-2:] == ["1", "1"], "one thread: numpy's OpenBLAS started no helper"
    theirs = subprocess.run([sys.executable, "-c", READ_ONLY_THREADS, *args], env=env | {"OPENBLAS_NUM_THREADS": "2"},
                            capture_output=True, text=True, check=True)
    assert theirs.stderr.split()[-2] == "2", "the user's own setting is kept"
    if command[0] == "export":
        assert (tmp_path / "OUT.csv").stat().st_size > 0


COMMANDS = ("info", "export", "features", "symmetry", "keyframes", "view", "plot", "compare", "demo", "batch", "match")


@pytest.mark.parametrize("args", [
    *([name, "--help"] for name in COMMANDS),
    *([name, "--no-such-option"] for name in COMMANDS),
    ["info"], ["compare", "only-one.bvh"], ["--help"], [], ["inf"], ["--version"],
])
def test_the_app_built_for_the_named_command_answers_as_the_whole_app(args):
    from motionscope.cli import named_app

    whole, named = runner.invoke(app, args), runner.invoke(named_app(args[:1]), args)
    assert (named.exit_code, named.output) == (whole.exit_code, whole.output)
    expected = [command.callback.__name__ for command in app.registered_commands]
    assert len(expected) == len(COMMANDS) and set(expected) == set(COMMANDS)
    built = [command.callback.__name__ for command in named_app(args[:1]).registered_commands]
    assert built == ([args[0]] if args[:1] and args[0] in COMMANDS else expected)


def test_the_named_command_runs_on_a_real_take_as_through_the_whole_app(data_dir):
    from motionscope.cli import named_app

    args = ["info", str(data_dir / "bvh/cmu/01_01.bvh"), "--json"]
    whole, named = runner.invoke(app, args), runner.invoke(named_app(args[:1]), args)
    assert named.exit_code == whole.exit_code == 0
    assert json.loads(named.stdout) == json.loads(whole.stdout)


def test_roles_file_override(data_dir, tmp_path):
    roles = tmp_path / "roles.toml"
    roles.write_text('[roles]\nleft_wrist = "LeftFingerBase"\n')
    result = run("info", data_dir / "bvh/cmu/01_01.bvh", "--json", "--roles", roles)
    assert json.loads(result.stdout)["roles"]["left_wrist"] == "LeftFingerBase"


@pytest.mark.parametrize(
    "args, message",
    [
        (["info", "missing.bvh"], "missing.bvh: no such file"),
        (["info", "BAD"], "BAD line 4: expected 'OFFSET', found 'CHANNELS'"),
        (["info", "GOOD", "--units", "furlong"], "units 'furlong'"),
        (["info", "GOOD", "--roles", "ROLES"], "unknown role 'left_hnd'"),
        (["export", "GOOD", "-o", "out.xlsx"], "cannot save as '.xlsx': expected a path ending in .bvh, .csv, .parquet"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(data_dir, tmp_path, args, message):
    bad = tmp_path / "bad\nname.bvh"  # a line break in a file's name still makes one line
    bad.write_text("HIERARCHY\nROOT Hips\n{\nCHANNELS 3 Xrotation Yrotation Zrotation\n}\nMOTION\n")
    roles = tmp_path / "roles.json"
    roles.write_text('{"left_hnd": "LeftHand"}')
    substitute = {"BAD": bad, "GOOD": data_dir / "bvh/misc/example.bvh", "ROLES": roles,
                  "missing.bvh": tmp_path / "missing.bvh", "out.xlsx": tmp_path / "out.xlsx"}
    result = run(*[substitute.get(a, a) for a in args])
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and message.replace("BAD", str(bad).replace("\n", " ")) in lines[0], result.stderr
    assert "Traceback" not in result.output


def test_export_csv_holds_every_joint_in_metres(data_dir, tmp_path):
    path = data_dir / "bvh/cmu/01_01.bvh"
    out = tmp_path / "positions.csv"
    assert run("export", path, "-o", out).exit_code == 0
    motion = motionscope.load(path)
    header = out.read_text().splitlines()[0].split(",")
    assert header[:5] == ["frame", "time_s", "Hips_x", "Hips_y", "Hips_z"]
    assert len(header) == 2 + 3 * len(motion.joint_names)
    table = np.loadtxt(out, delimiter=",", skiprows=1)
    np.testing.assert_array_equal(table[:, 0], np.arange(motion.frames))
    np.testing.assert_allclose(table[:, 1], motion.times, atol=1e-6)
    np.testing.assert_allclose(table[:, 2:].reshape(motion.frames, -1, 3), motion.positions, atol=1e-7)


def test_export_parquet(data_dir, tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    path = data_dir / "bvh/bandai-1/dataset-1_bow_active_001.bvh"
    out = tmp_path / "positions.parquet"
    assert run("export", path, "-o", out).exit_code == 0
    table = pq.read_table(out)
    motion = motionscope.load(path)
    assert table.column_names[0] == "frame" and table.num_rows == motion.frames
    wrist = motion.roles["left_wrist"]
    np.testing.assert_array_equal(table.column(f"{wrist}_z").to_numpy(), motion.position("left_wrist")[:, 2])


def test_export_bvh_reloads_to_the_same_positions(data_dir, tmp_path):
    path = data_dir / "bvh/misc/test_mocapbank.bvh"
    out = tmp_path / "copy.bvh"
    assert run("export", path, "-o", out).exit_code == 0
    np.testing.assert_allclose(motionscope.load(out).positions, motionscope.load(path).positions, atol=1e-12)


def test_amc_exports_as_bvh_with_the_same_poses(data_dir, tmp_path):
    amc = data_dir / "asf_amc/cmu/02_01.amc"
    out = tmp_path / "02_01.bvh"
    assert run("export", amc, "-o", out).exit_code == 0
    original = motionscope.load(amc)
    again = motionscope.load(out, units=original.source.metres_per_unit)
    assert again.joint_names == original.joint_names
    np.testing.assert_allclose(again.positions, original.positions, atol=1e-9)


def test_info_on_amc_with_explicit_skeleton(data_dir):
    amc = data_dir / "asf_amc/cmu_exercise/amc/13_29.amc"
    result = run("info", amc, "--json", "--skeleton", data_dir / "asf_amc/cmu/02.asf")
    facts = json.loads(result.stdout)
    assert facts["format"] == "asf/amc" and facts["frames"] == 4592 and facts["fps"] == 120
    assert facts["decided"]["fps"]["how"] == "default" and facts["decided"]["units"]["how"] == "read"
    assert facts["roles"]["left_shoulder"] == "lhumerus" and facts["roles"]["left_wrist"] == "lwrist"


def test_demo_writes_a_bvh_that_reads_back(tmp_path):
    result = run("demo", "-o", tmp_path / "demo")
    assert result.exit_code == 0, result.output
    written = tmp_path / "demo" / "demo.bvh"
    assert f"wrote {written}" in result.stdout and "1.70 m" in result.stdout
    assert motionscope.load(written).frames == 1099


def test_plot_command_writes_a_figure_and_rejects_bad_windows(data_dir, tmp_path):
    path = data_dir / "bvh/bandai-2/dataset-2_raise-up-left-hand_normal_001.bvh"
    out = tmp_path / "frontal.png"
    result = run("plot", path, "--kind", "frontal", "-o", out, "--frames", "10:")
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for args, message in [
        (["--kind", "frontal", "--frames", "50"], "expected START:STOP"),
        (["--kind", "frontal", "--frames", "90:20"], "empty or outside the take"),
        (["--kind", "sideways"], "unknown figure kind 'sideways'"),
    ]:
        bad = run("plot", path, "-o", tmp_path / "x.png", *args)
        assert bad.exit_code == 2 and message in bad.stderr, bad.stderr
    assert not (tmp_path / "x.png").exists()


def test_demo_writes_its_figures(tmp_path):
    result = run("demo", "-o", tmp_path)
    assert result.exit_code == 0, result.output
    for kind in ("directions", "facing", "frontal", "angles", "keyframes"):
        assert (tmp_path / f"demo-{kind}.png").stat().st_size > 10_000


def test_demo_writes_its_viewer_and_says_where(tmp_path):
    result = run("demo", "-o", tmp_path)
    assert result.exit_code == 0, result.output
    page = tmp_path / "demo.html"
    assert page.read_text().startswith("<!doctype html>")
    assert f"open {page.resolve().as_uri()} in a browser" in result.output


def embedded_keyframes(page) -> dict:
    text = page.read_text()
    start = text.index('id="motionscope-data">') + len('id="motionscope-data">')
    return json.loads(text[start : text.index("</script>", start)])["keyframes"]


def test_view_writes_beside_the_file_with_the_chosen_keyframes(data_dir, tmp_path):
    from motionscope.keyframes import extract_keyframes

    source = tmp_path / "take.bvh"
    source.write_bytes((data_dir / "bvh/cmu/01_01.bvh").read_bytes())
    result = run("view", source, "--method", "paper")
    assert result.exit_code == 0, result.output
    expected = extract_keyframes(motionscope.load(source), "paper")
    shown = embedded_keyframes(tmp_path / "take.html")
    assert shown["method"] == "paper" and shown["frames"] == expected.frames.tolist()
    assert shown["kinds"] == list(expected.kinds)


def test_view_of_a_bad_file_leaves_an_existing_page_whole(tmp_path):
    page = tmp_path / "kept.html"
    page.write_text("my notes")
    broken = tmp_path / "broken.bvh"
    broken.write_text("HIERARCHY\nROOT Hips\n{\n")
    result = run("view", broken, "-o", page)
    assert result.exit_code == 2 and "broken.bvh" in result.stderr
    assert page.read_text() == "my notes"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["broken.bvh", "kept.html"]


def test_symmetry_per_given_segments(data_dir):
    path = data_dir / "bvh/bandai-2/dataset-2_raise-up-left-hand_normal_001.bvh"
    result = run("symmetry", path, "--json", "--segments", "0:25,25:")
    assert result.exit_code == 0, result.output
    segments = json.loads(result.stdout)["segments"]
    assert [(s["start"], s["end"]) for s in segments] == [(0, 25), (25, motionscope.load(path).frames)]
    bad = run("symmetry", path, "--segments", "5")
    assert bad.exit_code == 2 and "--segments 5: expected START:STOP" in bad.stderr


@pytest.mark.parametrize("method", ["paper", "robust"])
def test_keyframes_command(data_dir, tmp_path, method):
    path = data_dir / "bvh/bandai-2/dataset-2_raise-up-both-hands_normal_001.bvh"
    result = run("keyframes", path, "--method", method, "--json")
    assert result.exit_code == 0, result.output
    found = json.loads(result.stdout)
    assert {"method", "fps", "static", "action", "keyframes", "segments"} <= set(found)
    assert found["method"] == method and sorted(found["static"] + found["action"]) == found["keyframes"]
    assert [(s["start"], s["end"]) for s in found["segments"]] == list(zip(found["static"][:-1], found["static"][1:])) or len(found["static"]) < 2
    out = tmp_path / "keys.csv"
    assert run("keyframes", path, "--method", method, "-o", out).exit_code == 0
    rows = out.read_text().splitlines()
    assert rows[0] == "frame,time_s,kind,score,score_unit" and len(rows) == 1 + len(found["keyframes"])
    figure = tmp_path / "keys.png"
    assert run("plot", path, "--kind", "keyframes", "--method", method, "-o", figure).exit_code == 0
    assert figure.stat().st_size > 10_000
    bad = run("keyframes", path, "--method", method, "--rate", "0.1")
    assert bad.exit_code == 2 and "go with method simplify" in bad.stderr


def test_symmetry_per_keyframe_segment_finds_the_lopsided_raise(tmp_path):
    from motionscope.demo import routine

    run("demo", "-o", tmp_path)
    result = run("symmetry", tmp_path / "demo.bvh", "--json", "--segments", "keyframes")
    assert result.exit_code == 0, result.output
    segments = json.loads(result.stdout)["segments"]
    _, truth = routine()
    lopsided = [m for m in truth.movements if m.asymmetric]
    for part in segments:
        holds_lopsided = any(part["start"] <= m.peak < part["end"] for m in lopsided)
        symmetric_raise = not holds_lopsided and part["end"] <= truth.movements[6].start
        if holds_lopsided:
            assert part["mean_abs_height_diff_m"] > 0.08
        elif symmetric_raise:
            assert part["mean_abs_height_diff_m"] < 1e-6


@pytest.mark.parametrize("command", [["features", "-o", "OUT.csv"], ["symmetry"], ["keyframes"], ["plot", "--kind", "directions", "-o", "OUT.png"], ["view"]])
def test_a_skeleton_without_the_needed_roles_gets_one_line(tmp_path, command):
    from tests.bvh_text import chain_bvh

    path = tmp_path / "chain.bvh"
    path.write_text(chain_bvh("ZXY", frames=30)[0])
    args = [str(tmp_path / a) if a.startswith("OUT") else a for a in command]
    result = run(command[0], path, *args[1:])
    assert result.exit_code == 2, result.output
    assert "is not resolved" in result.stderr and "--roles FILE" in result.stderr
    assert "Traceback" not in result.output
