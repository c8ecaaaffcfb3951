"""What every marker reader shares: the unit and rate a file states, as decided facts, and the
gap rule: a point written (0, 0, 0) or with a coordinate missing is a gap, all three NaN."""

from __future__ import annotations

import contextlib
import os

import numpy as np

from motionscope.canonical import METRES_PER_UNIT
from motionscope.errors import MotionFormatError
from motionscope.motion import Decided
from motionscope.raw import implausible_fps, shown


def stated_units(text: str, where: str) -> tuple[Decided[str] | None, float | None, tuple[str, ...]]:
    """A unit the file states (``"mm"``, ``"cm"``, ``"m"``, ...) as ``(units, metres per unit,
    notes)``; a unit motionscope does not know is left to inference, and said in a note.

    ``where`` names the statement (``"POINT:UNITS"``, ``"the Units header"``).
    """
    name = text.strip().lower()
    if name in METRES_PER_UNIT:
        return Decided(name, "read", f"{where} {name}"), METRES_PER_UNIT[name], ()
    if not name:
        return None, None, ()
    known = ", ".join(METRES_PER_UNIT)
    return None, None, (f"{where} '{shown(text.strip())}' is not a length unit known here ({known}): inferred from the body's size",)


def stated_rate(path: str | os.PathLike[str], fps: float, where: str, *, line: int | None = None) -> Decided[float]:
    """The frame rate a file states, refused when it cannot be a capture rate."""
    if implausible_fps(fps):
        raise MotionFormatError(path, f"{where} {implausible_fps(fps)}", line=line)
    return Decided(float(fps), "read", f"{where} {fps:g}")


def with_gaps(positions: np.ndarray) -> np.ndarray:
    """``(F, M, 3)`` positions with every gap made a whole NaN point: a point exactly (0, 0, 0),
    which is how C3D, Qualisys and Vicon's exports (UI-PRMD's tables among them) write a marker
    not seen (no marker seen lies exactly at the lab's origin), and a point with any coordinate
    NaN (a blank cell, a ``NaN``): a point is seen whole or not at all."""
    positions = positions.copy()
    positions[(positions == 0).all(axis=-1) | np.isnan(positions).any(axis=-1)] = np.nan
    return positions


def header_number(path: str | os.PathLike[str], key: str, text: str | None, *, line: int | None = None) -> float:
    """The number a header states for ``key`` (``text``, None when the key is missing)."""
    if text is not None:
        with contextlib.suppress(ValueError):
            return float(text)
    found = "is missing" if text is None else f"is '{shown(text)}'"
    raise MotionFormatError(path, f"{key} {found}: expected a number", line=line)


def header_count(path: str | os.PathLike[str], key: str, text: str | None, *, line: int | None = None) -> int:
    """The whole number (of frames, of markers) a header states for ``key``."""
    value = header_number(path, key, text, line=line)
    if not value.is_integer() or value < 0:
        raise MotionFormatError(path, f"{key} is '{shown(str(text))}': expected a whole number", line=line)
    return int(value)
