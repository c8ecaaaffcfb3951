"""Write outputs so that nothing a user has is lost.

``atomic_output`` writes a temporary file beside the output and puts it in place in one step,
so a crash leaves the old file whole, never half a new one. Beyond that it:

- refuses an output that is the same file as an input (through symlinks and hard links), given
  as ``inputs=`` or by an enclosing ``protected_inputs`` block (the CLI puts each command in one);
- removes its temporary on SIGTERM as on SIGINT (the process then ends by SIGTERM as it would
  have), and removes stale temporaries of its own left by a killed process;
- keeps an existing output's permission bits, gives a new one the umask's default (as ``open``);
- writes through a symlink to its target (the link stays a link);
- names the output in an ``OSError`` raised while writing (``[Errno 27] File too large: 'x.csv'``).
"""

from __future__ import annotations

import contextlib
import contextvars
import os
import re
import signal
import stat
import threading
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import IO

from motionscope.errors import OptionError

_PROTECTED: contextvars.ContextVar[tuple[Path, ...]] = contextvars.ContextVar("protected_inputs", default=())
_TEMPORARY = re.compile(r"\.(?P<name>.+)\.motionscope-(?P<pid>\d+)-[0-9a-f]+\.tmp\Z")


@contextlib.contextmanager
def protected_inputs(paths: Iterable[str | os.PathLike[str] | None]) -> Iterator[None]:
    """Within this block, ``atomic_output`` refuses to write over any of ``paths`` (None skipped)."""
    token = _PROTECTED.set(_PROTECTED.get() + tuple(Path(p) for p in paths if p is not None))
    try:
        yield
    finally:
        _PROTECTED.reset(token)


@contextlib.contextmanager
def atomic_output(
    path: str | os.PathLike[str], mode: str = "w", *, inputs: Iterable[str | os.PathLike[str]] = ()
) -> Iterator[IO]:
    """Open a temporary file beside ``path``; on success it replaces ``path`` in one step.

    ``mode`` is ``"w"`` (text, UTF-8, ``\\n`` line ends) or ``"wb"``. On any error (and on
    SIGTERM) the temporary file is removed and ``path`` is left as it was.

    Raises:
        OptionError: ``path`` is the same file as one of ``inputs`` or of the enclosing
            ``protected_inputs``.
        OSError: the file cannot be written; its ``filename`` is the output.
    """
    refuse_inputs(Path(path), (*_PROTECTED.get(), *map(Path, inputs)))
    target = Path(os.path.realpath(path))  # through a symlink: the link stays, its target changes
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        existing = _mode_of(target)
        _remove_stale_temporaries(target)
        tmp, fd = _create_temporary(target)
    except OSError as error:
        raise _naming(error, path) from None
    with _sigterm_cleans_up():
        try:
            if existing is not None:
                os.fchmod(fd, existing)
            if "b" in mode:
                handle = os.fdopen(fd, mode)
            else:
                handle = os.fdopen(fd, mode, encoding="utf-8", newline="\n")
            with handle:
                yield handle
            os.replace(tmp, target)
        except BaseException as error:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
            if isinstance(error, OSError):
                raise _naming(error, path, tmp) from None
            raise


def refuse_inputs(output: Path, inputs: Iterable[Path]) -> None:
    """Refuse ``output`` where it exists and is the same file as an existing input (through
    symlinks and hard links): for a command that finds its inputs, before it reads them.

    Raises:
        OptionError: naming the output and the input.
    """
    try:
        written = output.stat()
    except OSError:
        return  # a file that does not exist yet is no input
    for source in inputs:
        try:
            read = source.stat()
        except OSError:
            continue
        if (written.st_dev, written.st_ino) == (read.st_dev, read.st_ino):
            same = "" if output == source else f" (the same file as {source})"
            raise OptionError(f"{output}: is an input of this command{same}; refusing to write over it, choose another output")


def _mode_of(target: Path) -> int | None:
    """The permission bits of an existing regular file, else None (a new file)."""
    try:
        info = target.stat()
    except FileNotFoundError:
        return None
    return stat.S_IMODE(info.st_mode) if stat.S_ISREG(info.st_mode) else None


def _create_temporary(target: Path) -> tuple[Path, int]:
    """``.<name>.motionscope-<pid>-<random>.tmp`` beside ``target``, created as ``open`` would
    (mode 0666 less the umask), never over an existing file."""
    while True:
        tmp = target.with_name(f".{target.name}.motionscope-{os.getpid()}-{os.urandom(4).hex()}.tmp")
        try:
            return tmp, os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0), 0o666)
        except FileExistsError:
            continue


def _remove_stale_temporaries(target: Path) -> None:
    """Remove temporaries of ``target`` left by motionscope processes that no longer run."""
    try:
        entries = list(os.scandir(target.parent))
    except OSError:
        return
    for entry in entries:
        match = _TEMPORARY.match(entry.name)
        if match is None or match["name"] != target.name or _alive(int(match["pid"])):
            continue
        with contextlib.suppress(FileNotFoundError):
            os.unlink(entry.path)


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True  # another write of ours, in another thread
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # someone else's process
    return True


class _Terminated(BaseException):
    """SIGTERM arrived during a write (raised so that the write's cleanup runs)."""


@contextlib.contextmanager
def _sigterm_cleans_up() -> Iterator[None]:
    """While the block runs, SIGTERM raises ``_Terminated``; after the block's cleanup the process
    ends by SIGTERM as it would have. Only where SIGTERM has its default action and only in the
    main thread (where Python runs signal handlers); the old handler is restored after."""
    if threading.current_thread() is not threading.main_thread() or signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL:
        yield
        return

    def terminate(signum, frame):
        raise _Terminated

    signal.signal(signal.SIGTERM, terminate)
    try:
        yield
    except _Terminated:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        signal.raise_signal(signal.SIGTERM)
        raise
    finally:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _naming(error: OSError, path: str | os.PathLike[str], tmp: Path | None = None) -> OSError:
    """``error`` with the output as its filename where it names none (ENOSPC, EFBIG on write)
    or names the temporary (putting it in place over a folder): the user knows no temporary."""
    if error.strerror is not None and (error.filename is None or (tmp is not None and error.filename == os.fspath(tmp))):
        return type(error)(error.errno, error.strerror, os.fspath(path))
    return error
