"""What makes a take's result reusable: its file's size, modification time and content hash,
and the options it was analysed with."""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from motionscope.errors import MotionscopeError
from motionscope.io.asf_amc import default_asf
from motionscope.io.compressed import format_suffix

CHUNK = 1 << 20
"""Bytes hashed at a time."""


@dataclass(frozen=True)
class FileIdentity:
    """A take's file as it is now.

    Attributes:
        size_bytes: the motion file's size.
        mtime_ns: its modification time, nanoseconds since the epoch.
        sha256: hex SHA-256 of its content, followed by its skeleton's (an AMC's ``.asf``,
            given or found beside it), so a changed skeleton is a changed take.
    """

    size_bytes: int
    mtime_ns: int
    sha256: str


def stat_of(path: Path) -> tuple[int, int]:
    """``(size_bytes, mtime_ns)`` of ``path``."""
    status = os.stat(path)
    return status.st_size, status.st_mtime_ns


def identify(path: Path, load_options: Mapping[str, Any]) -> FileIdentity:
    """The identity of the take at ``path`` read with ``load_options``."""
    digest = hashlib.sha256()
    for file in _take_files(path, load_options):
        with open(file, "rb") as stream:
            while chunk := stream.read(CHUNK):
                digest.update(chunk)
    return FileIdentity(*stat_of(path), digest.hexdigest())


def options_key(method: str, load_options: Mapping[str, Any]) -> str:
    """The analysis options as one canonical JSON text: equal options, equal text."""
    given = {name: str(value) for name, value in load_options.items() if value is not None}
    return json.dumps({"method": method, "load": given}, sort_keys=True)


def _take_files(path: Path, load_options: Mapping[str, Any]) -> list[Path]:
    files = [path]
    if load_options.get("skeleton"):
        files.append(Path(load_options["skeleton"]))
    elif format_suffix(path) == ".amc":  # also take.amc.gz
        with contextlib.suppress(MotionscopeError):  # no skeleton: the take's analysis says so
            files.append(default_asf(path))
    return files
