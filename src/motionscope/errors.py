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
