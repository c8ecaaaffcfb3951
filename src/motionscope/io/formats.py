"""The file types motionscope reads, by suffix: what ``load`` dispatches on, importing only
the reader a file needs, and what a path may name that is no file at all."""

from __future__ import annotations

import os
import stat

MARKER_FORMATS = {".c3d": "C3D", ".trc": "TRC", ".tsv": "Qualisys TSV", ".txt": "marker table", ".csv": "marker table"}
"""Marker file suffixes (each also as ``.gz``) -> the format's name."""

FORMATS = {".bvh": "BVH", ".amc": "ASF/AMC"} | MARKER_FORMATS
"""Motion file suffixes (each also as ``.gz``: ``take.bvh.gz``, ``walk.c3d.gz``) -> the format's name."""

NOT_FILES = {stat.S_IFIFO: "a named pipe", stat.S_IFSOCK: "a socket", stat.S_IFCHR: "a character device", stat.S_IFBLK: "a block device"}
"""What a path that exists but is neither a file nor a folder can name, in words."""


def not_a_file(path: str | os.PathLike[str]) -> str | None:
    """What ``path`` names, in words (``NOT_FILES``), if it exists and is neither a file nor a
    folder; else None (a file, a folder, nothing, or a link to nothing)."""
    try:
        mode = os.stat(path).st_mode
    except OSError:
        return None
    return NOT_FILES.get(stat.S_IFMT(mode))
