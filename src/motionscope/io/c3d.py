"""C3D: labelled 3D points (and analog channels) of a capture, read with ezc3d.

ezc3d (``pip install "motionscope[c3d]"``) reads the file; motionscope checks first that the
header's promise fits the file (ezc3d quietly reads fewer frames from a truncated one) and
then takes: the labels (``POINT:LABELS``, then ``LABELS2``, ``LABELS3``, ... past 255
points, as the file spells them: subject prefixes such as ``Male:`` and unnamed points such as
``*0`` kept), the rate (``POINT:RATE``), the unit (``POINT:UNITS``: mm, cm, m) and the gaps: a
point with a negative residual or exactly (0, 0, 0) is missing (NaN). Analog channels are not
read, and said in the notes. No up axis is taken from the file: ``POINT:X_SCREEN`` and
``Y_SCREEN`` describe a screen view and writers disagree on them (the Qualisys sample says
``Y_SCREEN -Z`` while its markers stand on +Z), so the body's own up direction decides.
"""

from __future__ import annotations

import math
import os
import struct
from pathlib import Path
from typing import Any

import numpy as np

from motionscope.errors import MotionFormatError, MotionscopeError
from motionscope.io.compressed import plain_file
from motionscope.io.marker_file import stated_rate, stated_units, with_gaps
from motionscope.markers.recording import MarkerRecording

BLOCK = 512
MAX_DIMENSIONS = 7  # the C3D format's limit for a parameter's dimensions
MAGIC = 0x50
PROCESSORS = {84: "<", 85: "<", 86: ">"}  # Intel, DEC (little-endian words), MIPS/SGI (big-endian)
_HEADER_WORDS = struct.Struct("HHHHH4sH")  # points, analog samples/frame, first, last, max gap, scale, data start


class C3dSupportMissing(MotionscopeError, ImportError):
    """ezc3d, which reads C3D, is not installed."""


def read_c3d(path: str | os.PathLike[str]) -> MarkerRecording:
    """Read a ``.c3d`` (or ``.c3d.gz``) file's labelled points.

    Returns:
        ``MarkerRecording`` with ``(F, M, 3)`` positions in the file's units and axes, NaN in gaps.

    Raises:
        C3dSupportMissing: ezc3d is not installed.
        MotionFormatError: not a C3D file, or one that holds fewer frames than its header
            promises, or one ezc3d cannot read.
    """
    try:
        import ezc3d
    except ImportError:
        raise C3dSupportMissing('reading C3D needs ezc3d: pip install "motionscope[c3d]"') from None
    path = Path(path)
    with plain_file(path) as plain:
        _check(path, plain)
        try:
            c3d = ezc3d.c3d(str(plain))
        except (RuntimeError, OSError, ValueError, IndexError, MemoryError) as error:  # ezc3d's own refusals
            raise MotionFormatError(path, f"not a readable C3D file: {error}") from None
    return _recording(path, c3d)


def _check(path: Path, plain: Path) -> None:
    """Refuse, before ezc3d opens it, a file that is no C3D, whose point data is shorter than
    its header promises, or whose parameter section does not hold together."""
    size = plain.stat().st_size
    with plain.open("rb") as file:
        header = file.read(BLOCK)
        if len(header) < 24 or header[1] != MAGIC or header[0] == 0:
            raise MotionFormatError(path, f"not a C3D file: expected a 512-byte header whose second byte is {MAGIC}")
        file.seek((header[0] - 1) * BLOCK)
        section = file.read(4)
        if len(section) < 4 or section[3] not in PROCESSORS:
            raise MotionFormatError(path, f"not a C3D file: no parameter section at byte {(header[0] - 1) * BLOCK:,} "
                                    f"(block {header[0]})")
        section += file.read(max(section[2], 1) * BLOCK - 4)
    order = PROCESSORS[section[3]]
    points, analog, first, last, _, scale, start = struct.Struct(order + _HEADER_WORDS.format).unpack_from(header, 2)
    if points == 0:
        raise MotionFormatError(path, "has no 3D points (analog data only): expected labelled markers")
    per_frame = (4 * points + analog) * (4 if _negative(scale, section[3]) else 2)
    promised, data = last - first + 1, max(size - (start - 1) * BLOCK, 0)
    if promised > data // per_frame:
        raise MotionFormatError(
            path,
            f"truncated: the header promises {promised} frames ({first} to {last}) of {points} points, "
            f"the file holds {data // per_frame} ({data:,} bytes of data from byte {(start - 1) * BLOCK:,}, "
            f"{per_frame:,} per frame)",
        )
    used = _records(path, section, order).get(("POINT", "USED"))
    if used is None or used[0] != 2 or len(used[1]) < 2 or struct.unpack_from(order + "H", used[1])[0] != points:
        raise MotionFormatError(path, f"corrupt parameters: POINT:USED is not the header's {points} points")


def _records(path: Path, section: bytes, order: str) -> dict[tuple[str, str], tuple[int, bytes]]:
    """(group, parameter) -> (type, data bytes) for every parameter of the section, walked
    record by record as ezc3d will; a record that does not hold together is refused, since
    ezc3d trusts them and a corrupt one can hang or crash it.

    A record: name length and group id (int8 each; a negative id is a group), the name, the
    offset to the next record (int16, 0 for the last), then for a parameter its type (-1 char,
    1 byte, 2 int16, 4 float), dimensions (at most 7) and data; then a description (length,
    text). Every writer makes the records contiguous: each ends where the next begins.
    """
    groups: dict[int, str] = {}
    found: dict[tuple[str, str], tuple[int, bytes]] = {}
    at = 4
    while at + 2 <= len(section):
        length, number = struct.unpack_from("bb", section, at)
        if length == 0:
            break
        name_end = at + 2 + abs(length)
        if name_end + 3 > len(section):
            raise _corrupt(path, at)
        name = section[at + 2:name_end].decode("ascii", errors="replace").upper()
        step = struct.unpack_from(order + "h", section, name_end)[0]
        following = name_end + step if step else len(section)
        if step < 0 or following > len(section):
            raise _corrupt(path, at)
        described = name_end + 2
        if number > 0:
            if described + 2 > following:
                raise _corrupt(path, at)
            kind, dims = struct.unpack_from("bB", section, described)
            shape = section[described + 2:described + 2 + dims]
            data = described + 2 + dims
            size = abs(kind) * math.prod(shape)
            if kind not in (-1, 1, 2, 4) or dims > MAX_DIMENSIONS or len(shape) != dims:
                raise _corrupt(path, at)
            found[(groups.get(number, ""), name)] = (kind, section[data:data + size])
            described = data + size
        if described + 1 > following:
            raise _corrupt(path, at)
        end = described + 1 + section[described]
        if end > following or (step and end != following):  # writers make records contiguous; ezc3d relies on it
            raise _corrupt(path, at)
        if number < 0:
            groups[-number] = name
        if step == 0:
            break
        at = following
    return found


def _corrupt(path: Path, at: int) -> MotionFormatError:
    return MotionFormatError(path, f"corrupt parameters: the record at byte {at} of the parameter section does not fit in it")


def _negative(scale: bytes, processor: int) -> bool:
    """Whether POINT:SCALE (header words 7-8) is negative, i.e. the points are floats."""
    if processor == 86:  # big-endian IEEE: the sign is the first byte's top bit
        return bool(scale[0] & 0x80)
    return bool(scale[1 if processor == 85 else 3] & 0x80)  # DEC: sign in the first 16-bit word


def _recording(path: Path, c3d: Any) -> MarkerRecording:
    point = c3d["parameters"]["POINT"]
    data = c3d["data"]["points"]  # (4, M, F)
    residuals = c3d["data"]["meta_points"]["residuals"]  # (1, M, F)
    positions = np.asarray(data[:3], dtype=np.float64).transpose(2, 1, 0)
    positions[np.asarray(residuals[0]).T < 0] = np.nan
    positions = with_gaps(positions)
    infinite = np.argwhere(np.isinf(positions))
    if len(infinite):
        frame, marker, _ = infinite[0]
        raise MotionFormatError(path, f"point {marker + 1} is not finite: expected coordinates or a gap", frame=int(frame))
    labels, notes = _labels(point, positions.shape[1])
    rate = float(_first(point, "RATE", c3d["header"]["points"]["frame_rate"]))
    units, metres, unit_notes = stated_units(str(_first(point, "UNITS", "")), "POINT:UNITS")
    return MarkerRecording(
        labels=labels,
        positions=positions,
        fps=stated_rate(path, rate, "POINT:RATE"),
        path=str(path),
        format="c3d",
        units=units,
        metres_per_unit=metres,
        up_axis=None,
        notes=notes + unit_notes + _analog_note(c3d) + _screen_note(point),
    )


def _first(group: dict, name: str, default: Any) -> Any:
    """The first value of parameter ``name`` of a group, or ``default`` when it has none."""
    values = group.get(name, {}).get("value", [])
    return values[0] if len(values) else default


def _labels(point: dict, count: int) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The ``count`` point labels: LABELS, LABELS2, LABELS3, ... in turn; a point without one
    is named ``#N`` (1-based), and said so."""
    labels: list[str] = list(point.get("LABELS", {}).get("value", []))
    more = 2
    while f"LABELS{more}" in point:
        labels += list(point[f"LABELS{more}"]["value"])
        more += 1
    labels = [label.strip() for label in labels[:count]]
    unnamed = [i for i in range(count) if i >= len(labels) or not labels[i]]
    labels += [""] * (count - len(labels))
    for i in unnamed:
        labels[i] = f"#{i + 1}"
    notes = (f"{len(unnamed)} of {count} points have no label: named #N by their place",) if unnamed else ()
    return tuple(labels), notes


def _analog_note(c3d: Any) -> tuple[str, ...]:
    channels = int(c3d["header"]["analogs"]["size"])
    if channels == 0:
        return ()
    rate = float(_first(c3d["parameters"].get("ANALOG", {}), "RATE", c3d["header"]["analogs"]["frame_rate"]))
    return (f"{channels} analog channel{'s' if channels != 1 else ''} at {rate:g} Hz ignored",)


def _screen_note(point: dict) -> tuple[str, ...]:
    if "X_SCREEN" not in point and "Y_SCREEN" not in point:
        return ()
    x, y = (str(_first(point, name, "?")).strip() for name in ("X_SCREEN", "Y_SCREEN"))
    return (f"POINT:X_SCREEN {x}, Y_SCREEN {y}: a screen view, not taken as the up axis (inferred from the body)",)
