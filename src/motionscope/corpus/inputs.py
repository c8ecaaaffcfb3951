"""The takes a batch reads: files, folders (recursive) and globs, as a user gives them.

A folder gives every file in it, at any depth, of a format ``motionscope.load`` reads; its
other files (an AMC's ``.asf``, labels, notes) are passed over and counted. A file or glob
match named on its own that is of no such format is *unsupported*: it is reported with the
failures, not dropped in silence. So is what is not a file at all (a named pipe, a socket, a
device) but has a motion file's name in a folder, or is named or matched on its own: a take is
read twice, for its content hash and for its motion, and a pipe would wait for ever for a
writer, or give its data to one read only.
"""

from __future__ import annotations

import os
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from motionscope.errors import MotionFileNotFoundError, OptionError
from motionscope.io.compressed import format_suffix
from motionscope.io.formats import FORMATS, not_a_file

GLOB_CHARACTERS = frozenset("*?[")


@dataclass(frozen=True)
class Inputs:
    """What the inputs name, each path absolute and resolved, each list sorted.

    Attributes:
        takes: the motion files to analyse.
        unsupported: files named (or matched by a glob) of a format motionscope does not read.
        passed_over: how many other files the folders held.
        not_files: what is neither a file nor a folder, named or matched on its own, or with a
            motion file's name in a folder, each with what it is (``io.formats.NOT_FILES``).
    """

    takes: tuple[Path, ...]
    unsupported: tuple[Path, ...]
    passed_over: int
    not_files: tuple[tuple[Path, str], ...] = ()

    def errors(self) -> list[dict[str, str | None]]:
        """The errors-table rows (``path``, ``kind``, ``error``) of what the inputs name but no
        take can be read from: ``unsupported`` files, and ``unreadable`` ``not_files``."""
        unsupported = [(path, "unsupported", "not a motion file motionscope reads") for path in self.unsupported]
        not_files = [(path, "unreadable", f"not a file but {what} (a corpus's takes are files)") for path, what in self.not_files]
        return [{"path": str(path), "kind": kind, "error": f"{path.name}: {why}"} for path, kind, why in unsupported + not_files]


def is_motion_file(path: Path) -> bool:
    """Whether ``load`` reads ``path`` by its suffix, under any ``.gz`` (``take.bvh.gz``)."""
    return format_suffix(path) in FORMATS


Named = str | os.PathLike[str] | Sequence[str | os.PathLike[str]]
"""What a corpus is given as: a file, folder or glob, or a sequence of them."""


def find_inputs(inputs: Named) -> Inputs:
    """The takes of ``inputs``: files, folders (walked recursively, hidden entries skipped) and
    globs (``**`` reaches into sub-folders); one of them alone, or a sequence of them (a lone
    string is one input, not a sequence of one-letter names).

    Raises:
        OptionError: no input, a folder with no motion file, or a glob that matches nothing.
        MotionFileNotFoundError: a named file or folder that does not exist.
    """
    if isinstance(inputs, (str, os.PathLike)):
        inputs = [inputs]
    if not inputs:
        raise OptionError("no input: give motion files, folders or globs")
    takes: set[Path] = set()
    unsupported: set[Path] = set()
    not_files: set[tuple[Path, str]] = set()
    passed_over = 0

    def add(path: Path) -> None:
        if (what := not_a_file(path)) is not None:
            not_files.add((_absolute(path), what))
        else:
            (takes if is_motion_file(path) else unsupported).add(_absolute(path))

    for given in map(str, inputs):
        if os.path.isdir(given):
            found, unfit, others = _walk(Path(given))
            if not found and not unfit:
                raise OptionError(f"{given}: no motion file in this folder ({', '.join(FORMATS)}), {others} other files")
            takes.update(found)
            not_files.update(unfit)
            passed_over += others
        elif os.path.exists(given):
            add(Path(given))
        elif GLOB_CHARACTERS & set(given):
            # a link to nothing is kept, as in a folder: its analysis tells it missing
            matched = [path for path in _matches(given) if os.path.lexists(path) and not os.path.isdir(path)]
            if not matched:
                raise OptionError(f"{given}: the pattern matches no file")
            for path in matched:
                add(path)
        else:
            raise MotionFileNotFoundError(given, "no such file or folder")
    return Inputs(tuple(sorted(takes)), tuple(sorted(unsupported - takes)), passed_over, tuple(sorted(not_files)))


def _matches(pattern: str) -> list[Path]:
    """What ``pattern`` matches, ``**`` at any depth, as ``glob.glob(pattern, recursive=True)``
    but never through a link to a folder, as a folder is walked: ``glob`` follows such links,
    and a link to a folder above it made it walk for ever. Hidden entries are skipped, as in a
    folder and by ``glob``, unless the pattern names one; a ``**`` at the end matches files too,
    and within a name (``take**.bvh``) is a ``*``, as for ``glob``."""
    parts = Path(pattern).parts
    first = next(index for index, part in enumerate(parts) if GLOB_CHARACTERS & set(part))
    root = Path(*parts[:first])
    wild = tuple(part if part == "**" else re.sub(r"\*+", "*", part) for part in parts[first:])
    if wild[-1] == "**":
        wild += ("*",)
    hidden_named = any(part.startswith(".") for part in wild)
    return [path for path in root.glob(str(Path(*wild)))
            if hidden_named or not any(part.startswith(".") for part in path.relative_to(root).parts)]


def _walk(folder: Path) -> tuple[list[Path], list[tuple[Path, str]], int]:
    """The motion files under ``folder``, what has a motion file's name there but is not a
    file, with what it is (``io.formats.NOT_FILES``), and the number of its other files."""
    found, unfit, others = [], [], 0
    for root, folders, files in os.walk(folder):
        folders[:] = [name for name in folders if not name.startswith(".")]
        for name in files:
            if name.startswith("."):
                continue
            path = Path(root, name)
            if not is_motion_file(path):
                others += 1
            elif (what := not_a_file(path)) is not None:
                unfit.append((_absolute(path), what))
            else:
                found.append(_absolute(path))
    return found, unfit, others


def _absolute(path: Path) -> Path:
    return Path(os.path.abspath(path))
