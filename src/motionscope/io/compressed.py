"""Files that may be gzip-compressed: a name ending ``.gz`` is read through gzip, transparently.

``walk.c3d.gz`` is a C3D, ``take.bvh.gz`` a BVH, ``m01_s01_e01_positions.txt.gz`` a marker
table: ``format_suffix`` names the format under the ``.gz``. Readers that parse bytes take
``read_bytes``; a reader that needs a real file (ezc3d opens the path itself) takes
``plain_file``, which decompresses to a temporary file and removes it afterwards. A corrupt or
truncated gzip stream is a ``MotionFormatError`` naming the file.
"""

from __future__ import annotations

import contextlib
import gzip
import os
import shutil
import tempfile
import zlib
from collections.abc import Iterator
from pathlib import Path

from motionscope.errors import MotionFileNotFoundError, MotionFormatError

GZIP_SUFFIX = ".gz"
_GZIP_ERRORS = (gzip.BadGzipFile, EOFError, zlib.error)


def is_compressed(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` names a gzip-compressed file (its name ends ``.gz``)."""
    return Path(path).name.lower().endswith(GZIP_SUFFIX)


def format_suffix(path: str | os.PathLike[str]) -> str:
    """The lower-case suffix that names the file's format, under any ``.gz``:
    ``walk.C3D.gz`` -> ``".c3d"``, ``take.bvh`` -> ``".bvh"``."""
    path = Path(path)
    return (path.with_suffix("") if is_compressed(path) else path).suffix.lower()


def read_bytes(path: str | os.PathLike[str], what: str = "") -> bytes:
    """The file's bytes, decompressed when its name ends ``.gz``.

    Raises:
        MotionFileNotFoundError: no such file (``what`` names its kind: ``"AMC "``, ...).
        MotionFormatError: the gzip stream is corrupt or truncated.
    """
    path = Path(path)
    if not path.is_file():
        raise MotionFileNotFoundError(path, f"no such {what}file")
    if not is_compressed(path):
        return path.read_bytes()
    try:
        return gzip.decompress(path.read_bytes())
    except _GZIP_ERRORS as error:
        raise _corrupt(path, error) from None


def read_text(path: str | os.PathLike[str], what: str = "") -> str:
    """The file's text (UTF-8, a byte-order mark dropped, undecodable bytes replaced),
    decompressed when its name ends ``.gz``."""
    return read_bytes(path, what).decode("utf-8-sig", errors="replace")


@contextlib.contextmanager
def plain_file(path: str | os.PathLike[str]) -> Iterator[Path]:
    """``path`` itself, or for a ``.gz`` its contents decompressed to a temporary file with the
    format's suffix (``walk.c3d.gz`` -> ``/tmp/....c3d``), removed when the block ends."""
    path = Path(path)
    if not path.is_file():
        raise MotionFileNotFoundError(path, "no such file")
    if not is_compressed(path):
        yield path
        return
    handle, name = tempfile.mkstemp(prefix="motionscope-", suffix=format_suffix(path))
    try:
        with os.fdopen(handle, "wb") as plain, gzip.open(path, "rb") as packed:
            shutil.copyfileobj(packed, plain)
    except _GZIP_ERRORS as error:
        os.unlink(name)
        raise _corrupt(path, error) from None
    except BaseException:
        os.unlink(name)
        raise
    try:
        yield Path(name)
    finally:
        os.unlink(name)


def _corrupt(path: Path, error: Exception) -> MotionFormatError:
    return MotionFormatError(path, f"not a readable gzip file ({error}): expected a whole gzip stream, as gzip writes it")
