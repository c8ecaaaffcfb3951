"""Errors a user can act on: each names the file, the line or frame, and what was expected.

Every error motionscope raises on purpose is a ``MotionscopeError``; each kind also keeps the
built-in base that code written before it expects (``ValueError``, ``LookupError``,
``FileNotFoundError``). Warnings motionscope gives on purpose are ``MotionscopeWarning``.
"""

from __future__ import annotations

from os import PathLike


class MotionscopeError(Exception):
    """The base of every error motionscope raises on purpose: catch it to catch them all."""


class MotionscopeWarning(UserWarning):
    """Something motionscope did on its own that the user should know of (a frame it could not
    measure and filled in, a unit it did not believe)."""


class MotionFormatError(MotionscopeError, ValueError):
    """A motion file that cannot be read as what it claims to be.

    The message reads ``walk.bvh line 5012: expected 96 values, got 95``.
    ``path``, ``line`` (1-based) and ``frame`` (0-based) are kept as attributes.
    """

    def __init__(
        self,
        path: str | PathLike[str] | None,
        message: str,
        *,
        line: int | None = None,
        frame: int | None = None,
    ) -> None:
        self.path = None if path is None else str(path)
        self.line = line
        self.frame = frame
        self.detail = message
        where = self.path or "<motion>"
        if line is not None:
            where += f" line {line}"
        elif frame is not None:
            where += f" frame {frame}"
        super().__init__(f"{where}: {message}")


class MotionFileNotFoundError(MotionFormatError, FileNotFoundError):
    """The motion (or skeleton) file does not exist."""


class RoleError(MotionscopeError, LookupError):
    """A body role (``left_wrist``, ``back``, ...) that a feature needs is not resolved."""

    def __init__(self, role: str, message: str) -> None:
        self.role = role
        super().__init__(message)

    def __str__(self) -> str:  # LookupError would quote the message
        return self.args[0]


class OptionError(MotionscopeError, ValueError):
    """An option the user gave (``up``, ``units``, ``fps``, an output type) is not usable."""


class MissingFramesError(MotionscopeError, ValueError):
    """A motion with missing frames (a body derived from markers, where markers were missing
    too long to fill) given to something that needs every frame.

    The message reads ``walk.c3d: frames 120-180 and 300 missing (61 of 900): ...``;
    ``frames`` keeps the missing frame indices.
    """

    def __init__(self, path: str | None, purpose: str, frames, n_frames: int) -> None:
        self.path = path
        self.frames = [int(f) for f in frames]
        super().__init__(
            f"{path or '<motion>'}: frames {ranges_text(self.frames)} missing ({len(self.frames)} of {n_frames}): "
            f"{purpose} needs every frame; the markers there were missing too long to fill "
            "(motionscope info lists the gaps); cut the take to a stretch without them"
        )


def ranges_text(frames, shown: int = 5) -> str:
    """Sorted frames as runs: ``120-180, 300 and 2 more stretches``."""
    runs = frame_ranges(frames)
    text = ", ".join(f"{a}-{b}" if b > a else f"{a}" for a, b in runs[:shown])
    return text + (f" and {len(runs) - shown} more stretches" if len(runs) > shown else "")


def frame_ranges(frames) -> list[tuple[int, int]]:
    """Sorted frame indices as ``(first, last)`` runs of consecutive frames, inclusive."""
    runs: list[tuple[int, int]] = []
    for frame in map(int, frames):
        if runs and frame == runs[-1][1] + 1:
            runs[-1] = (runs[-1][0], frame)
        else:
            runs.append((frame, frame))
    return runs
