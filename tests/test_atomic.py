"""Outputs: nothing a user has is lost (inputs, partial files, modes, symlinks, errors)."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import motionscope
from typer.testing import CliRunner

from motionscope.cli import app
from motionscope.errors import OptionError
from motionscope.io.atomic import atomic_output, protected_inputs

SRC = Path(__file__).resolve().parents[1] / "src"
runner = CliRunner()


def temporaries(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


# ---------------------------------------------------------------- never over an input


def test_an_output_that_is_an_input_is_refused_through_a_symlink_and_a_hard_link(tmp_path):
    source = tmp_path / "take.bvh"
    source.write_text("recording")
    (tmp_path / "link.html").symlink_to(source)
    os.link(source, tmp_path / "hard.html")
    with protected_inputs([source]):
        for output in ("take.bvh", "link.html", "hard.html"):
            with pytest.raises(OptionError, match="input"), atomic_output(tmp_path / output) as out:
                out.write("html")
        with atomic_output(tmp_path / "other.html") as out:  # another file is written as usual
            out.write("html")
    with pytest.raises(OptionError), atomic_output(source, inputs=[tmp_path / "link.html"]) as out:
        out.write("html")
    assert source.read_text() == "recording"
    assert (tmp_path / "other.html").read_text() == "html"
    assert temporaries(tmp_path) == []


@pytest.fixture
def demo_take(tmp_path) -> Path:
    from motionscope.demo import routine

    motion, _ = routine()
    return motionscope.save(motion, tmp_path / "demo.bvh")


@pytest.mark.parametrize(
    "command",
    [
        ("view", "{take}", "-o", "{take}"),
        ("export", "{take}", "-o", "{take}"),
        ("features", "{take}", "-o", "{alias}"),
        ("keyframes", "{take}", "-o", "{alias}"),
        ("plot", "{take}", "--kind", "facing", "-o", "{alias}"),
    ],
)
def test_the_cli_never_writes_over_its_motion_file(demo_take, command):
    alias = demo_take.with_name("alias.csv")
    alias.symlink_to(demo_take)
    if command[0] == "plot":
        alias = demo_take.with_name("alias.png")
        alias.symlink_to(demo_take)
    before = demo_take.read_bytes()
    result = runner.invoke(app, [part.format(take=demo_take, alias=alias) for part in command])
    assert result.exit_code == 2, result.output
    assert "refusing to write over it" in result.output and len(result.output.strip().splitlines()) == 1
    assert demo_take.read_bytes() == before


def test_view_of_an_amc_never_writes_over_its_skeleton(data_dir, tmp_path):
    for name in ("02.asf", "02_01.amc"):
        shutil.copy(data_dir / "asf_amc/cmu" / name, tmp_path / name)
    before = (tmp_path / "02.asf").read_bytes()
    result = runner.invoke(app, ["view", str(tmp_path / "02_01.amc"), "-o", str(tmp_path / "02.asf")])
    assert result.exit_code == 2 and "02.asf" in result.output and "refusing" in result.output
    assert (tmp_path / "02.asf").read_bytes() == before
    given = runner.invoke(app, ["export", str(tmp_path / "02_01.amc"), "--skeleton", str(tmp_path / "02.asf"),
                                "-o", str(tmp_path / "02.asf")])
    assert given.exit_code == 2 and (tmp_path / "02.asf").read_bytes() == before


# ---------------------------------------------------------------- signals and stale temporaries

SLOW_WRITER = textwrap.dedent(
    """
    import sys, time
    from motionscope.io.atomic import atomic_output
    with atomic_output(sys.argv[1]) as out:
        out.write("partial")
        out.flush()
        print("writing", flush=True)
        time.sleep(60)
    """
)


def start_slow_writer(output: Path) -> subprocess.Popen:
    writer = subprocess.Popen(
        [sys.executable, "-c", SLOW_WRITER, str(output)],
        env={**os.environ, "PYTHONPATH": str(SRC)},
        stdout=subprocess.PIPE,
        text=True,
    )
    assert writer.stdout.readline().strip() == "writing"  # the temporary exists now
    return writer


def test_sigterm_during_a_write_removes_the_temporary_and_keeps_the_old_file(tmp_path):
    output = tmp_path / "out.txt"
    output.write_text("old")
    writer = start_slow_writer(output)
    assert len(temporaries(tmp_path)) == 1
    writer.send_signal(signal.SIGTERM)
    assert writer.wait(timeout=30) == -signal.SIGTERM  # it still ends by SIGTERM
    assert temporaries(tmp_path) == []
    assert output.read_text() == "old"


def test_a_temporary_left_by_sigkill_is_removed_by_the_next_write(tmp_path):
    output = tmp_path / "out.txt"
    writer = start_slow_writer(output)
    writer.kill()
    writer.wait(timeout=30)
    left = temporaries(tmp_path)
    assert len(left) == 1 and f"motionscope-{writer.pid}-" in left[0]
    unrelated = tmp_path / ".out.txt.12345.tmp"  # not ours: left alone
    unrelated.write_text("someone else's")
    with atomic_output(output) as out:
        out.write("new")
    assert output.read_text() == "new"
    assert temporaries(tmp_path) == [unrelated.name]


def test_sigterm_handler_is_restored_after_a_write(tmp_path):
    with atomic_output(tmp_path / "out.txt") as out:
        assert signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL
        out.write("x")
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL


# ---------------------------------------------------------------- modes and symlinks


def test_replacing_keeps_the_mode_and_a_new_file_gets_the_umask_default(tmp_path):
    private = tmp_path / "private.csv"
    private.write_text("old")
    private.chmod(0o600)
    with atomic_output(private) as out:
        out.write("new")
    assert private.stat().st_mode & 0o777 == 0o600 and private.read_text() == "new"
    mask = os.umask(0o027)
    try:
        with atomic_output(tmp_path / "fresh.csv") as out:
            out.write("x")
        open(tmp_path / "plain.csv", "w").close()
    finally:
        os.umask(mask)
    assert (tmp_path / "fresh.csv").stat().st_mode & 0o777 == (tmp_path / "plain.csv").stat().st_mode & 0o777 == 0o640


def test_writing_to_a_symlink_writes_its_target(tmp_path):
    (tmp_path / "data").mkdir()
    target = tmp_path / "data" / "real.csv"
    target.write_text("old")
    link = tmp_path / "link.csv"
    link.symlink_to(Path("data") / "real.csv")
    with atomic_output(link) as out:
        out.write("new")
    assert link.is_symlink() and os.readlink(link) == str(Path("data") / "real.csv")
    assert target.read_text() == "new"
    assert temporaries(tmp_path) == [] and temporaries(tmp_path / "data") == []


# ---------------------------------------------------------------- errors name the file


def test_an_output_that_is_a_folder_is_named_not_the_temporary(tmp_path):
    """Putting the temporary in place over a folder fails; the error named the temporary, which
    the user never wrote, and the folder as its second name."""
    (tmp_path / "out.csv").mkdir()
    with pytest.raises(IsADirectoryError) as raised, atomic_output(tmp_path / "out.csv") as stream:
        stream.write("a,b\n")
    assert str(raised.value) == f"[Errno 21] Is a directory: '{tmp_path / 'out.csv'}'"
    assert [path.name for path in tmp_path.iterdir()] == ["out.csv"] and not any((tmp_path / "out.csv").iterdir())


def test_file_too_large_names_the_output_in_one_line(demo_take, tmp_path):
    """Under RLIMIT_FSIZE a write fails with EFBIG ([Errno 27]); the CLI says which file."""
    output = tmp_path / "positions.csv"
    limited = textwrap.dedent(
        """
        import resource, signal, sys
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (20000, 20000))
        from motionscope.cli import main
        sys.argv = ["motionscope", *sys.argv[1:]]
        main()
        """
    )
    result = subprocess.run(
        [sys.executable, "-c", limited, "export", str(demo_take), "-o", str(output)],
        check=False, env={**os.environ, "PYTHONPATH": str(SRC)}, capture_output=True, text=True, timeout=120,
    )
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "[Errno 27]" in lines[0] and str(output) in lines[0], result.stderr
    assert not output.exists() and temporaries(tmp_path) == []
