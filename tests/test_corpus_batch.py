"""``motionscope batch``: a folder of good, bad and unsupported files analysed on Dask into three
tables, the same with 1 and 2 workers and on a real scheduler with a worker started apart,
resumed, and every bad input told in one line."""

from __future__ import annotations

import os
import re
import shutil
import socket
import subprocess
import sys
from pathlib import Path

import pyarrow.parquet as pq
import pytest

import motionscope
from motionscope.corpus.tables import companions
from tests.command import SRC, one_line_error
from tests.command import motionscope as run_cli

if os.environ.get("CI", "").lower() != "true":  # on CI the test extra installs Dask: missing, these fail
    pytest.importorskip("dask.distributed", reason="batch runs on Dask: pip install \"motionscope[corpus]\"")

GOOD_BVH = ("dataset-2_raise-up-left-hand_active_001.bvh", "dataset-2_raise-up-both-hands_active_001.bvh")
AMC = "HDM_bk_hopBothLegs1hops_020_120.amc"
ASF = "HDM_bk.asf"


@pytest.fixture(scope="module")
def corpus_folder(data_dir: Path, tmp_path_factory) -> Path:
    """Two Bandai takes and an HDM05 clip with its skeleton (good), a truncated copy and a file
    of noise (bad), and a label file and an FBX (unsupported), some in a sub-folder."""
    folder = tmp_path_factory.mktemp("corpus")
    (folder / "deeper").mkdir()
    for name in GOOD_BVH:
        shutil.copy(data_dir / "bvh" / "bandai-2" / name, folder / name)
    shutil.copy(data_dir / "asf_amc" / "hdm05" / AMC, folder / "deeper" / AMC)
    shutil.copy(data_dir / "asf_amc" / "hdm05" / ASF, folder / "deeper" / ASF)
    whole = (data_dir / "bvh" / "bandai-2" / GOOD_BVH[0]).read_bytes()
    (folder / "truncated.bvh").write_bytes(whole[: len(whole) // 2])
    (folder / "deeper" / "noise.amc").write_bytes(bytes(range(256)) * 8)
    (folder / "labels.json").write_text('{"label": "raise"}')
    (folder / "take.fbx").write_bytes(b"Kaydara FBX Binary  \x00")
    return folder


@pytest.fixture(scope="module")
def one_worker(corpus_folder: Path, tmp_path_factory) -> tuple[Path, motionscope.corpus.Corpus]:
    output = tmp_path_factory.mktemp("one") / "corpus.parquet"
    return output, motionscope.batch([corpus_folder, corpus_folder / "take.fbx"], output, workers=1)


def test_the_good_takes_have_rows_and_each_bad_file_one_error(corpus_folder, one_worker):
    output, corpus = one_worker
    takes = corpus.takes.to_pylist()
    assert [row["path"] for row in takes] == sorted(str(corpus_folder / name) for name in (f"deeper/{AMC}", *GOOD_BVH))
    assert [row["format"] for row in takes] == ["asf/amc" if row["path"].endswith(".amc") else "bvh" for row in takes]
    for row in takes:
        motion = motionscope.load(row["path"])
        assert row["frames"] == motion.n_frames and row["fps"] == pytest.approx(motion.fps)
        assert 1.0 < row["height_m"] < 2.4 and {"left_wrist", "right_wrist", "waist"} <= set(row["roles"])
        assert 0 <= row["symmetry_index"] <= 1
        assert row["keyframes"] == len(row["keyframe_frames"]) == len(row["keyframe_times_s"]) == row["static"] + row["action"]
        assert row["keyframe_times_s"] == pytest.approx([f / motion.fps for f in row["keyframe_frames"]])
    segments = corpus.segments.to_pylist()
    for row in takes:  # the segments tile each take between its first and last static state
        own = [s for s in segments if s["path"] == row["path"]]
        assert len(own) == row["segments"] >= 1
        assert all(a["end_frame"] == b["start_frame"] for a, b in zip(own, own[1:]))
    errors = {Path(row["path"]).name: row for row in corpus.errors.to_pylist()}
    assert set(errors) == {"truncated.bvh", "noise.amc", "take.fbx"}
    assert errors["take.fbx"]["kind"] == "unsupported"
    assert errors["truncated.bvh"]["kind"] == errors["noise.amc"]["kind"] == "unreadable"
    assert "truncated.bvh" in errors["truncated.bvh"]["error"] and "\n" not in errors["truncated.bvh"]["error"]
    assert corpus.passed_over == 3  # in the folder: labels.json, the skeleton and the FBX (named on its own too)
    for path, table in zip(corpus.written, (corpus.takes, corpus.segments, corpus.errors)):
        assert pq.read_table(path).equals(table)
    assert corpus.written == (output, *companions(output))


def test_two_workers_give_the_same_tables(corpus_folder, one_worker, tmp_path):
    _, one = one_worker
    two = motionscope.batch([corpus_folder, corpus_folder / "take.fbx"], tmp_path / "two.parquet", workers=2)
    assert two.takes.equals(one.takes) and two.segments.equals(one.segments) and two.errors.equals(one.errors)


def test_a_rerun_reuses_the_unchanged_takes_and_analyses_a_changed_one(corpus_folder, one_worker, tmp_path):
    output, first = one_worker
    shutil.copytree(corpus_folder, tmp_path / "copy")
    resumed = tmp_path / "resumed.parquet"
    motionscope.batch([tmp_path / "copy"], resumed, workers=1)
    again = motionscope.batch([tmp_path / "copy"], resumed, workers=1)
    assert again.reused == 3 and again.takes.equals(pq.read_table(resumed))
    changed = tmp_path / "copy" / GOOD_BVH[1]
    stat = changed.stat()
    changed.write_bytes(changed.read_bytes().replace(b"\n", b"\r\n", 1))  # another file, same motion
    os.utime(changed, ns=(stat.st_atime_ns, stat.st_mtime_ns))  # even with its old time
    third = motionscope.batch([tmp_path / "copy"], resumed, workers=1)
    assert third.reused == 2
    now, before, at_first = (by_name(corpus) for corpus in (third, again, first))
    assert now[GOOD_BVH[1]]["sha256"] != before[GOOD_BVH[1]]["sha256"]
    assert now[GOOD_BVH[1]]["keyframe_frames"] == at_first[GOOD_BVH[1]]["keyframe_frames"]
    other_method = motionscope.batch([tmp_path / "copy"], resumed, workers=1, method="paper")
    assert other_method.reused == 0 and set(other_method.takes.column("method").to_pylist()) == {"paper"}


def test_a_write_that_failed_after_the_segments_leaves_no_mismatched_tables_to_reuse(corpus_folder, tmp_path, monkeypatch):
    """A paper batch whose takes file could not be written (the disk full after its segments)
    left the robust takes beside the paper segments; a robust rerun reused those takes with the
    paper segments, a wrong table with no word said."""
    from motionscope.corpus import tables

    folder = tmp_path / "takes"
    folder.mkdir()
    for name in GOOD_BVH:
        shutil.copy(corpus_folder / name, folder / name)
    output = tmp_path / "c.parquet"
    robust = motionscope.batch([folder], output, workers=1)
    writable = tables.atomic_output

    def full_at_the_takes(path, mode="w", **options):
        if Path(path) == output:
            raise OSError(28, "No space left on device", str(output))
        return writable(path, mode, **options)

    monkeypatch.setattr(tables, "atomic_output", full_at_the_takes)
    with pytest.raises(OSError, match="No space left"):
        motionscope.batch([folder], output, workers=1, method="paper")
    monkeypatch.undo()
    assert pq.read_table(output).equals(robust.takes)
    assert not pq.read_table(companions(output)[0]).equals(robust.segments)  # the paper batch's
    again = motionscope.batch([folder], output, workers=1)
    assert again.reused == 0 and again.segments.equals(robust.segments) and again.takes.equals(robust.takes)
    assert motionscope.batch([folder], output, workers=1).reused == len(GOOD_BVH)  # one write's tables are reused


def test_a_rerun_with_nothing_to_analyse_still_refuses_a_bad_worker_option(one_worker, tmp_path):
    """Every take reused, no cluster is started: --workers 0 was accepted without a word."""
    takes = one_worker[1].takes.column("path").to_pylist()
    output = tmp_path / "c.parquet"
    motionscope.batch(takes, output, workers=1)
    written = {path: path.read_bytes() for path in tmp_path.iterdir()}
    for options, expected in ((["--workers", "0"], "--workers 0: expected a whole number, 1 or more"),
                              (["--workers", "1", "--scheduler", "tcp://127.0.0.1:1"], "give one of them")):
        assert expected in one_line_error(run_cli("batch", *takes, "-o", output, *options, "--quiet"))
    assert {path: path.read_bytes() for path in tmp_path.iterdir()} == written


@pytest.mark.parametrize("option, value, expected", [
    ("k", 2.5, "-k 2.5: expected a whole number, 1 or more"), ("k", "3", "-k '3': expected a whole number, 1 or more"),
    ("time_limit_s", "5", "--time-limit '5': expected seconds above 0"), ("time_limit_s", True, "--time-limit True: expected"),
])
def test_the_python_api_refuses_an_option_of_the_wrong_kind(option, value, expected, corpus_folder):
    """Each ended in a TypeError from a comparison or a slice."""
    from motionscope.corpus.match import match
    from motionscope.errors import OptionError

    with pytest.raises(OptionError, match=f"^{re.escape(expected)}"):
        if option == "k":
            match(corpus_folder / GOOD_BVH[0], corpus_folder / GOOD_BVH[1], k=value, workers=1)
        else:
            motionscope.batch(corpus_folder / GOOD_BVH[0], workers=1, time_limit_s=value)


@pytest.mark.parametrize("workers", [0, 1.5, "2", True])
def test_workers_must_be_a_whole_number_from_1(workers, corpus_folder):
    """``workers="2"`` ended in a TypeError from a comparison, 1.5 inside Dask."""
    from motionscope.errors import OptionError

    with pytest.raises(OptionError, match=r"^--workers .*: expected a whole number, 1 or more$"):
        motionscope.batch(corpus_folder / GOOD_BVH[0], workers=workers)


def test_a_lone_input_is_one_input_not_a_sequence_of_letters(corpus_folder):
    """``batch("takes")`` read the letters of the string as inputs: 't: no such file or folder'."""
    from motionscope.corpus.inputs import find_inputs

    folder = corpus_folder / "deeper"
    assert find_inputs(str(folder)) == find_inputs(folder) == find_inputs([folder])
    assert find_inputs(str(folder)).takes == (folder / AMC, folder / "noise.amc")
    alone = motionscope.batch(str(folder / AMC), workers=1)
    assert alone.takes.column("path").to_pylist() == [str(folder / AMC)] and alone.errors.num_rows == 0


def by_name(corpus) -> dict[str, dict]:
    return {Path(row["path"]).name: row for row in corpus.takes.to_pylist()}


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_a_real_scheduler_and_worker_started_apart_give_the_same_tables(corpus_folder, one_worker, tmp_path):
    port = free_port()
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(SRC), os.environ.get("PYTHONPATH")])))
    dask = [sys.executable, "-m", "dask"]
    started = [subprocess.Popen([*dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                                env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        started.append(subprocess.Popen([*dask, "worker", f"tcp://127.0.0.1:{port}", "--nworkers", "1", "--nthreads", "1",
                                         "--no-dashboard"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        _, local = one_worker
        remote = motionscope.batch([corpus_folder, corpus_folder / "take.fbx"], tmp_path / "remote.parquet",
                                   scheduler=f"tcp://127.0.0.1:{port}")
        assert remote.takes.equals(local.takes) and remote.segments.equals(local.segments) and remote.errors.equals(local.errors)
    finally:
        for process in reversed(started):
            process.terminate()
        for process in reversed(started):
            try:
                process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()


def test_a_take_over_the_time_limit_is_reported_and_the_batch_goes_on(corpus_folder, tmp_path):
    corpus = motionscope.batch([corpus_folder / GOOD_BVH[0], corpus_folder / GOOD_BVH[1]], workers=1, time_limit_s=1e-6)
    assert corpus.takes.num_rows == 0
    assert corpus.errors.column("kind").to_pylist() == ["timeout", "timeout"]
    assert all("time limit of 1e-06 s" in error for error in corpus.errors.column("error").to_pylist())


def test_compressed_takes_are_found_in_folders_and_named_and_read_as_load_reads_them(corpus_folder, one_worker, tmp_path):
    """A gzipped copy of a take (``take.bvh.gz``), in a folder and named on its own, is a take
    like the plain one: the same row but for its path and file."""
    import gzip

    folder = tmp_path / "compressed"
    (folder / "deeper").mkdir(parents=True)
    plain = corpus_folder / GOOD_BVH[0]
    packed = folder / "deeper" / f"{plain.name}.gz"
    packed.write_bytes(gzip.compress(plain.read_bytes()))
    in_folder, named = motionscope.batch([folder], workers=1), motionscope.batch([packed], workers=1)
    _, first = one_worker
    expected = {k: v for k, v in by_name(first)[plain.name].items() if k not in ("path", "size_bytes", "mtime_ns", "sha256")}
    for corpus in (in_folder, named):
        assert corpus.errors.num_rows == 0 and corpus.takes.column("path").to_pylist() == [str(packed)]
        row = corpus.takes.to_pylist()[0]
        assert {k: v for k, v in row.items() if k in expected} == expected


@pytest.mark.parametrize("name", [AMC, f"{AMC}.gz"])
def test_an_amcs_identity_covers_the_skeleton_beside_it_compressed_or_not(data_dir, tmp_path, name):
    """A rerun must analyse an AMC again when only its skeleton changed: the take's hash covers
    the ``.asf`` that ``load`` finds beside it, for ``take.amc.gz`` as for ``take.amc``."""
    import gzip

    from motionscope.corpus.identity import identify

    clip = (data_dir / "asf_amc" / "hdm05" / AMC).read_bytes()
    (tmp_path / name).write_bytes(gzip.compress(clip) if name.endswith(".gz") else clip)
    skeleton = tmp_path / ASF
    skeleton.write_bytes((data_dir / "asf_amc" / "hdm05" / ASF).read_bytes())
    before = identify(tmp_path / name, {})
    skeleton.write_bytes(skeleton.read_bytes() + b"\n")
    assert identify(tmp_path / name, {}).sha256 != before.sha256


def test_the_command_writes_the_tables_and_says_what_it_did(corpus_folder, tmp_path):
    output = tmp_path / "out.parquet"
    result = run_cli("batch", corpus_folder / GOOD_BVH[0], corpus_folder / "take.fbx", "-o", output, "--workers", "1", "--quiet")
    assert result.returncode == 0, result.stderr[-2000:]
    segments = pq.read_table(output.with_name("out.segments.parquet")).num_rows
    assert result.stdout.splitlines() == [
        f"wrote {output} (1 take, 0 reused unchanged), {output.with_name('out.segments.parquet')} "
        f"({segments} segment{'' if segments == 1 else 's'}), {output.with_name('out.errors.parquet')} (1 failure)"
    ]
    assert result.stderr.splitlines() == [f"motionscope: failed: {corpus_folder / 'take.fbx'}: unsupported: take.fbx: "
                                          "not a motion file motionscope reads"]


def test_an_amc_without_its_skeleton_is_told_how_to_give_one_and_read_with_skeleton(corpus_folder, data_dir, tmp_path):
    """A batch's errors table is read from Python and from the command line: it names both
    ways to pass the skeleton, and the usual one in a corpus, an .asf beside the AMC."""
    alone = tmp_path / "alone"
    alone.mkdir()
    shutil.copy(corpus_folder / "deeper" / AMC, alone / AMC)
    result = run_cli("batch", alone, "-o", tmp_path / "without.parquet", "--workers", "1", "--quiet")
    assert result.returncode == 0, result.stderr[-2000:]
    [error] = pq.read_table(tmp_path / "without.errors.parquet").to_pylist()
    assert error["kind"] == "unreadable" and "there is no .asf beside it" in error["error"]
    assert error["error"].endswith("Pass the skeleton with --skeleton SKELETON.asf (skeleton='SKELETON.asf' in Python), or put it beside the AMC")
    output = tmp_path / "with.parquet"
    result = run_cli("batch", alone, "-o", output, "--workers", "1", "--quiet", "--skeleton", corpus_folder / "deeper" / ASF)
    assert result.returncode == 0, result.stderr[-2000:]
    [row] = pq.read_table(output).to_pylist()
    assert row["frames"] == motionscope.load(alone / AMC, skeleton=corpus_folder / "deeper" / ASF).n_frames
    assert pq.read_table(companions(output)[1]).num_rows == 0


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no named pipes here")
def test_what_is_not_a_file_is_reported_and_never_waited_for(corpus_folder, tmp_path):
    """A named pipe with a take's name, in a folder or named on its own, would wait for ever for a
    writer to hash it (the command's own timeout, 120 s, ends the test then); a link to nothing
    is told as a missing file is."""
    folder = tmp_path / "odd"
    folder.mkdir()
    shutil.copy(corpus_folder / GOOD_BVH[0], folder / GOOD_BVH[0])
    os.mkfifo(folder / "pipe.bvh")
    os.mkfifo(tmp_path / "alone.amc")
    (folder / "gone.bvh").symlink_to(tmp_path / "nowhere.bvh")
    (tmp_path / "matched.bvh").symlink_to(tmp_path / "nowhere.bvh")  # by the glob
    output = tmp_path / "out.parquet"
    result = run_cli("batch", folder, tmp_path / "alone.amc", str(tmp_path / "*.bvh"), "-o", output, "--workers", "1", "--quiet")
    assert result.returncode == 0, result.stderr[-2000:]
    assert [Path(row["path"]).name for row in pq.read_table(output).to_pylist()] == [GOOD_BVH[0]]
    not_a_file = "not a file but a named pipe (a corpus's takes are files)"
    assert pq.read_table(companions(output)[1]).to_pylist() == [
        {"path": str(tmp_path / "alone.amc"), "kind": "unreadable", "error": f"alone.amc: {not_a_file}"},
        {"path": str(tmp_path / "matched.bvh"), "kind": "unreadable", "error": f"{tmp_path / 'matched.bvh'}: no such file or directory"},
        {"path": str(folder / "gone.bvh"), "kind": "unreadable", "error": f"{folder / 'gone.bvh'}: no such file or directory"},
        {"path": str(folder / "pipe.bvh"), "kind": "unreadable", "error": f"pipe.bvh: {not_a_file}"},
    ]


@pytest.mark.parametrize(
    "case", ["empty folder", "glob matching nothing", "output in no folder", "output under a file", "not parquet", "missing input",
             "a folder where a table beside goes"]
)
def test_bad_input_is_one_line_and_nothing_is_written(case, tmp_path, corpus_folder):
    (tmp_path / "empty").mkdir()
    (tmp_path / "s.segments.parquet").mkdir()  # it failed only when the tables were written, naming a temporary
    inputs, output, expected = {
        "empty folder": ([tmp_path / "empty"], tmp_path / "c.parquet", "no motion file in this folder"),
        "glob matching nothing": ([str(tmp_path / "*.bvh")], tmp_path / "c.parquet", "the pattern matches no file"),
        "output in no folder": ([corpus_folder], tmp_path / "nowhere" / "c.parquet", "no folder"),
        "output under a file": ([corpus_folder], corpus_folder / "labels.json" / "c.parquet", "to write it in"),
        "not parquet": ([corpus_folder], tmp_path / "c.csv", "expected a .parquet file"),
        "missing input": ([tmp_path / "nowhere.bvh"], tmp_path / "c.parquet", "no such file or folder"),
        "a folder where a table beside goes": ([corpus_folder], tmp_path / "s.parquet", "s.segments.parquet, to be written beside it, is a folder"),
    }[case]
    line = one_line_error(run_cli("batch", *inputs, "-o", output))
    assert expected in line
    assert not output.exists()


def test_a_failure_is_told_on_one_line_even_when_its_file_name_has_a_line_break(corpus_folder, tmp_path):
    folder = tmp_path / "odd"
    folder.mkdir()
    shutil.copy(corpus_folder / "truncated.bvh", folder / "cut\nshort.bvh")
    output = tmp_path / "c.parquet"
    result = run_cli("batch", folder, "-o", output, "--quiet")
    assert result.returncode == 0, result.stderr[-2000:]
    assert result.stderr.splitlines() == [line for line in result.stderr.splitlines() if line.startswith("motionscope: failed: ")]
    assert result.stderr.startswith(f"motionscope: failed: {folder}/cut short.bvh: unreadable: ")
    assert pq.read_table(companions(output)[1]).column("path").to_pylist() == [str(folder / "cut\nshort.bvh")]


@pytest.mark.parametrize("command", ["batch", "match --all"])
@pytest.mark.parametrize("option, value, expected", [
    ("--roles", "ROLES", "unknown role 'left_hnd' (did you mean left_hand_tip, left_hip, left_knee?)"),
    ("--roles", "nowhere.json", "nowhere.json: no such roles file"),
    ("--skeleton", "nowhere.asf", "nowhere.asf: no such ASF skeleton file"),
    ("--units", "furlong", "units 'furlong' is neither one of"),
    ("--up", "W", "up axis 'W' is not one of +X, -X, +Y, -Y, +Z, -Z"),
    ("--fps", "0", "expected a finite frame rate from 0.01 to 10000 fps"),
])
def test_a_load_option_no_take_can_be_read_with_is_one_error_before_any_take(command, option, value, expected, corpus_folder, tmp_path):
    """Each was every take's failure, in a batch that said it succeeded after reading them all."""
    roles = tmp_path / "roles.json"
    roles.write_text('{"left_hnd": "LeftHand"}')
    value = {"ROLES": roles, "nowhere.json": tmp_path / "nowhere.json", "nowhere.asf": tmp_path / "nowhere.asf"}.get(value, value)
    output = tmp_path / "out" / "c.parquet"
    output.parent.mkdir()
    line = one_line_error(run_cli(*command.split(), corpus_folder, "-o", output, option, value, "--quiet"))
    assert expected in line
    assert list(output.parent.iterdir()) == []


def test_load_options_any_take_could_be_read_with_pass_the_check(corpus_folder):
    from motionscope.io.load import check_load_options

    check_load_options(skeleton=corpus_folder / "deeper" / ASF, roles={"left_wrist": "NoSuchJoint"}, up="y", units="2.54",
                       fps=120, markers="no such set")  # a joint's name and the markers are each take's to judge


@pytest.mark.parametrize("command", ["batch", "match --all"])
@pytest.mark.parametrize("written", ["c.parquet", "c.errors.parquet"])
def test_an_output_that_links_to_a_take_is_refused_and_the_take_kept(command, written, corpus_folder, tmp_path):
    """The tables are written through links: a batch wrote its Parquet over the take it had read."""
    take = tmp_path / GOOD_BVH[0]
    shutil.copy(corpus_folder / GOOD_BVH[0], take)
    (tmp_path / written).symlink_to(take.name)
    line = one_line_error(run_cli(*command.split(), tmp_path, "-o", tmp_path / "c.parquet", "--quiet"))
    assert line == (f"motionscope: error: {tmp_path / written}: is an input of this command (the same file as {take}); "
                    "refusing to write over it, choose another output")
    assert take.read_bytes() == (corpus_folder / GOOD_BVH[0]).read_bytes()
    assert sorted(path.name for path in tmp_path.iterdir()) == sorted([take.name, written])


def test_a_glob_never_follows_a_link_to_a_folder_as_a_folder_walk_does_not(corpus_folder, tmp_path):
    """Two links up the tree made ``glob``'s ``**`` walk for ever (the command's timeout, 120 s,
    ends the test then); hidden entries are skipped as in a folder, unless the pattern names one;
    ``**`` within a name is a ``*``, as for ``glob`` (pathlib refuses it)."""
    (tmp_path / "takes" / "sub").mkdir(parents=True)
    (tmp_path / "takes" / ".hidden").mkdir()
    for folder in ("sub", ".hidden"):
        shutil.copy(corpus_folder / GOOD_BVH[0], tmp_path / "takes" / folder / GOOD_BVH[0])
    (tmp_path / "takes" / "sub" / "up").symlink_to("..")
    (tmp_path / "takes" / "again").symlink_to(tmp_path / "takes")
    taken = []
    for n, pattern in enumerate(["takes/**/*.bvh", "takes/**", "t**s/s*/**.bvh", "takes/.hidden/*.bvh"]):
        output = tmp_path / f"c{n}.parquet"
        result = run_cli("batch", str(tmp_path / pattern), "-o", output, "--quiet", "--workers", "1")
        assert result.returncode == 0, result.stderr[-2000:]
        taken.append([Path(path).relative_to(tmp_path).as_posix() for path in pq.read_table(output).column("path").to_pylist()])
    assert taken == [[f"takes/sub/{GOOD_BVH[0]}"]] * 3 + [[f"takes/.hidden/{GOOD_BVH[0]}"]]


@pytest.mark.parametrize("limit", ["0", "-1", "nan", "inf"])
def test_a_time_limit_must_be_seconds_above_0(limit, tmp_path, corpus_folder):
    """``inf`` reached Dask's own parser and came out as an internal error."""
    line = one_line_error(run_cli("batch", corpus_folder / GOOD_BVH[0], "-o", tmp_path / "c.parquet", "--time-limit", limit))
    assert line == f"motionscope: error: --time-limit {float(limit)}: expected seconds above 0 (no limit: leave it out)"
    assert list(tmp_path.iterdir()) == []


def test_without_dask_batch_says_how_to_install_it(tmp_path, corpus_folder):
    blocked = "import sys; sys.modules['dask'] = sys.modules['distributed'] = None; from motionscope.cli import main; main()"
    env = dict(os.environ, PYTHONPATH=str(SRC))
    result = subprocess.run([sys.executable, "-c", blocked, "batch", corpus_folder, "-o", tmp_path / "c.parquet"],
                            capture_output=True, text=True, env=env, timeout=120, check=False)
    assert one_line_error(result) == 'motionscope: error: the batch runs on Dask, which is not installed: pip install "motionscope[corpus]"'


def test_starting_motionscope_imports_none_of_the_heavy_libraries():
    """``import motionscope`` and the command's start (``--help``, parsing options) import no
    numpy, scipy, matplotlib, pyarrow, dtaidistance or Dask: each command imports what it needs."""
    heavy = "{'numpy', 'scipy', 'matplotlib', 'pyarrow', 'dtaidistance', 'dask'}"
    code = ("import sys, motionscope; first = sorted({m.split('.')[0] for m in sys.modules} & HEAVY); import motionscope.cli; "
            "print(first, sorted({m.split('.')[0] for m in sys.modules} & HEAVY))").replace("HEAVY", heavy)
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env={"PYTHONPATH": str(SRC)})
    assert result.stdout.strip() == "[] []"


def test_every_public_name_still_resolves():
    for name in motionscope.__all__:
        assert getattr(motionscope, name) is not None
    assert motionscope.load.__module__ == "motionscope.io.load" and "batch" in dir(motionscope)
    with pytest.raises(AttributeError):
        motionscope.no_such_name  # noqa: B018


# ---------------------------------------------------------------- match: retrieval by compare's distance

QUERY = "dataset-2_raise-up-left-hand_normal_001.bvh"
OTHERS = ("dataset-2_raise-up-both-hands_normal_001.bvh", "dataset-2_wave-right-hand_normal_001.bvh")


@pytest.fixture(scope="module")
def match_folder(data_dir: Path, tmp_path_factory) -> Path:
    """A query take, its exact copy, a copy played 1.3x slower, and two takes of other movements."""
    from motionscope.injected import played_slower

    folder = tmp_path_factory.mktemp("match")
    query = data_dir / "bvh" / "bandai-2" / QUERY
    shutil.copy(query, folder / QUERY)
    shutil.copy(query, folder / "copy.bvh")
    motionscope.save(played_slower(motionscope.load(query), 1.3), folder / "slower.bvh")
    for name in OTHERS:
        shutil.copy(data_dir / "bvh" / "bandai-2" / name, folder / name)
    return folder


def test_match_finds_the_takes_own_copy_first_and_its_time_stretched_copy_next(match_folder):
    result = run_cli("match", match_folder / QUERY, match_folder, "-k", "3", "--json", "--workers", "1")
    assert result.returncode == 0, result.stderr[-2000:]
    import json

    found = json.loads(result.stdout)
    assert found["query"] == str(match_folder / QUERY) and found["errors"] == []
    assert [Path(m["path"]).name for m in found["matches"][:2]] == ["copy.bvh", "slower.bvh"]
    assert [m["rank"] for m in found["matches"]] == [1, 2, 3]
    distances = [m["distance"] for m in found["matches"]]
    assert distances == sorted(distances) and distances[0] == pytest.approx(0, abs=1e-9)
    assert distances[2] == pytest.approx(motionscope.compare(match_folder / QUERY, found["matches"][2]["path"]).distance)


def test_match_all_gives_every_pair_once(match_folder, tmp_path):
    from motionscope.corpus.match import match_all

    output = tmp_path / "distances.parquet"
    distances = match_all([match_folder], output, workers=2)
    rows = distances.pairs.to_pylist()
    names = sorted(str(path) for path in match_folder.iterdir())
    assert [(r["reference"], r["take"]) for r in rows] == [(a, b) for i, a in enumerate(names) for b in names[i + 1:]]
    assert all(r["error"] is None and r["distance"] >= 0 for r in rows)
    pair = {frozenset((Path(r["reference"]).name, Path(r["take"]).name)): r["distance"] for r in rows}
    assert pair[frozenset((QUERY, "slower.bvh"))] < min(pair[frozenset((QUERY, other))] for other in OTHERS)
    assert distances.written == (output, companions(output)[1]) and distances.errors.num_rows == 0
    assert pq.read_table(output).equals(distances.pairs) and pq.read_table(companions(output)[1]).equals(distances.errors)


def test_match_all_reports_every_input_it_cannot_compare(corpus_folder, tmp_path):
    """A truncated take is an error row and makes its pairs' errors; an unsupported file and a
    named pipe, named, have no pairs but are error rows too (they were left out in silence)."""
    folder = tmp_path / "mixed"
    folder.mkdir()
    for name in (*GOOD_BVH, "truncated.bvh"):
        shutil.copy(corpus_folder / name, folder / name)
    os.mkfifo(folder / "pipe.bvh")
    output = tmp_path / "distances.parquet"
    result = run_cli("match", "--all", folder, corpus_folder / "take.fbx", "-o", output, "--workers", "1", "--quiet")
    assert result.returncode == 0, result.stderr[-2000:]
    errors = {Path(row["path"]).name: row for row in pq.read_table(companions(output)[1]).to_pylist()}
    assert {name: row["kind"] for name, row in errors.items()} == {
        "truncated.bvh": "unreadable", "pipe.bvh": "unreadable", "take.fbx": "unsupported"}
    assert errors["pipe.bvh"]["error"] == "pipe.bvh: not a file but a named pipe (a corpus's takes are files)"
    assert errors["truncated.bvh"]["error"].startswith(f"{folder / 'truncated.bvh'} line ")
    assert "but only 18 rows of values" in errors["truncated.bvh"]["error"]
    pairs = {(Path(r["reference"]).name, Path(r["take"]).name): r for r in pq.read_table(output).to_pylist()}
    good = tuple(sorted(GOOD_BVH))
    assert sorted(pairs) == sorted([good, *((name, "truncated.bvh") for name in good)])
    assert pairs[good]["distance"] == pytest.approx(motionscope.compare(folder / good[0], folder / good[1]).distance)
    for name in good:
        assert pairs[name, "truncated.bvh"]["distance"] is None
        assert pairs[name, "truncated.bvh"]["error"] == errors["truncated.bvh"]["error"]
    assert result.stderr.count("motionscope: failed: ") == 3
    assert result.stdout.strip() == f"wrote {output} (3 pairs), {companions(output)[1]} (3 failures)"


@pytest.mark.parametrize("options, expected", [
    (["--all"], "--all writes every pair's distance: give -o OUT.parquet"),
    (["--all", "-o", "OUT", "--json"], "--json is for the nearest takes to a query; --all writes every pair to -o OUT.parquet"),
    (["--all", "-o", "OUT", "-k", "3"], "-k is for the nearest takes to a query; --all writes every pair to -o OUT.parquet"),
    (["-o", "OUT"], "-o writes the --all table: without --all the matches are printed (--json for JSON)"),
    (["-k", "0"], "-k 0: expected a whole number, 1 or more"),
])
def test_match_refuses_options_that_would_do_nothing(options, expected, match_folder, tmp_path):
    """--json and -k with --all were ignored without a word; each misuse is one line, and nothing is written."""
    output = tmp_path / "d.parquet"
    result = run_cli("match", match_folder / QUERY, match_folder, *(output if option == "OUT" else option for option in options))
    assert one_line_error(result) == f"motionscope: error: {expected}"
    assert list(tmp_path.iterdir()) == []


def test_a_take_that_kills_its_worker_is_retried_once_then_reported_and_the_others_are_kept(corpus_folder):
    """Nine real takes and a job that ends its worker's process, in chunks of two: the killer's
    chunk partner is handed out again alone and analysed; the killer, twice fatal, is reported."""
    import functools

    from motionscope.corpus.engine import dask_client, run_takes
    from motionscope.corpus.take import analyse_take

    good = [str(corpus_folder / name) for name in GOOD_BVH] * 4 + [str(corpus_folder / "deeper" / AMC)]
    jobs = {f"{path}#{n}": functools.partial(analyse_take, path, "robust", {}) for n, path in enumerate(good)}
    jobs["killer"] = functools.partial(os._exit, 3)
    outcomes = []
    with dask_client(1, None) as client:
        run_takes(client, jobs, None, outcomes.append)
    failed = [o for o in outcomes if o.row is None]
    assert [(o.path, o.kind, o.error) for o in failed] == [("killer", "worker", "its worker died 2 times while analysing it")]
    assert sorted(o.path for o in outcomes if o.row is not None) == sorted(good)
