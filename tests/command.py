"""The ``motionscope`` command run as a user runs it: a new process, stdout and stderr apart."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"


def motionscope(*args: object) -> subprocess.CompletedProcess:
    """Run ``python -m motionscope.cli ARGS`` with this checkout's code first on the path."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(SRC), os.environ.get("PYTHONPATH")])))
    return subprocess.run(
        [sys.executable, "-c", "from motionscope.cli import main; main()", *map(str, args)],
        capture_output=True, text=True, env=env, timeout=120, check=False,
    )  # fmt: skip


def one_line_error(result: subprocess.CompletedProcess) -> str:
    """The single stderr line of a command that failed as promised (exit 2, no traceback)."""
    assert result.returncode == 2, (result.returncode, result.stderr[-2000:])
    assert "Traceback" not in result.stderr and result.stdout == "", result.stderr[-2000:]
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("motionscope: error: "), result.stderr[-2000:]
    return lines[0]
