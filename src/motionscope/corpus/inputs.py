"""The takes a batch reads: files, folders (recursive) and globs, as a user gives them.

A folder gives every file in it, at any depth, of a format ``motionscope.load`` reads; its
other files (an AMC's ``.asf``, labels, notes) are passed over and counted. A file or glob
match named on its own that is of no such format is *unsupported*: it is reported with the
failures, not dropped in silence.
"""

from __future__ import annotations

import glob
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from motionscope.errors import MotionFileNotFoundError, OptionError
from motionscope.io.compressed import format_suffix
from motionscope.io.formats import FORMATS

GLOB_CHARACTERS = frozenset("*?[")


@dataclass(frozen=True)
class Inputs:
    """What the inputs name, each path absolute and resolved, each list sorted.

    Attributes:
        takes: the motion files to analyse.
        unsupported: files named (or matched by a glob) of a format motionscope does not read.
        passed_over: how many other files the folders held.
    """

    takes: tuple[Path, ...]
    unsupported: tuple[Path, ...]
    passed_over: int


def is_motion_file(path: Path) -> bool:
    """Whether ``load`` reads ``path`` by its suffix, under any ``.gz`` (``take.bvh.gz``)."""
    return format_suffix(path) in FORMATS


def find_inputs(inputs: Sequence[str | os.PathLike[str]]) -> Inputs:
    """The takes of ``inputs``: files, folders (walked recursively, hidden entries skipped) and
    globs (``**`` reaches into sub-folders).

    Raises:
        OptionError: no input, a folder with no motion file, or a glob that matches nothing.
        MotionFileNotFoundError: a named file or folder that does not exist.
    """
    if not inputs:
        raise OptionError("no input: give motion files, folders or globs")
    takes: set[Path] = set()
    unsupported: set[Path] = set()
    passed_over = 0
    for given in map(str, inputs):
        if os.path.isdir(given):
            found, others = _walk(Path(given))
            if not found:
                raise OptionError(f"{given}: no motion file in this folder ({', '.join(FORMATS)}), {others} other files")
            takes.update(found)
            passed_over += others
        elif os.path.isfile(given):
            (takes if is_motion_file(Path(given)) else unsupported).add(_absolute(Path(given)))
        elif GLOB_CHARACTERS & set(given):
            matched = [Path(m) for m in glob.glob(given, recursive=True) if os.path.isfile(m)]
            if not matched:
                raise OptionError(f"{given}: the pattern matches no file")
            for path in matched:
                (takes if is_motion_file(path) else unsupported).add(_absolute(path))
        else:
            raise MotionFileNotFoundError(given, "no such file or folder")
    return Inputs(tuple(sorted(takes)), tuple(sorted(unsupported - takes)), passed_over)


def _walk(folder: Path) -> tuple[list[Path], int]:
    """The motion files under ``folder`` and the number of its other files."""
    found, others = [], 0
    for root, folders, files in os.walk(folder):
        folders[:] = [name for name in folders if not name.startswith(".")]
        for name in files:
            if name.startswith("."):
                continue
            path = Path(root, name)
            if is_motion_file(path):
                found.append(_absolute(path))
            else:
                others += 1
    return found, others


def _absolute(path: Path) -> Path:
    return Path(os.path.abspath(path))
