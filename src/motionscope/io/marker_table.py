"""Plain marker tables: one frame per row, X Y Z per marker, and a layout for what the file
does not say.

A table is comma-, tab-, semicolon- or whitespace-separated text (gzip-compressed when its
name ends ``.gz``), with or without a header row. A header row names the markers: columns
``LFHD_X, LFHD_Y, LFHD_Z`` (or ``LFHD X``, ``LFHD.x``, ``X_LFHD``, ...), after optional
leading columns such as ``Frame`` and ``Time`` (a ``Time`` column in seconds gives the rate).
Without a header, a ``MarkerLayout`` names them: its marker order, and the units, up axis and
rate the file does not state. A blank cell, ``NaN``, or a point exactly (0, 0, 0) is a gap
(NaN): Vicon's exports, UI-PRMD's among them, write a marker not seen as 0 0 0.

Layouts: the built-in ``plug-in-gait`` (``LAYOUTS``: the 39 Vicon Plug-in Gait markers in
UI-PRMD's order, mm, Z up, 100 Hz), or a TOML file::

    markers = ["LFHD", "RFHD", ...]   # the order of the X Y Z triples
    units = "mm"                       # or metres per unit, e.g. 0.001
    up = "+Z"
    fps = 100

every key optional; other keys (a marker set's ``pelvis``, ``joints``, ...) are left to the
marker set. ``--units``, ``--up`` and ``--fps`` override a layout's.
"""

from __future__ import annotations

import os
import re
import tomllib
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from motionscope.canonical import parse_units, parse_up_axis
from motionscope.errors import MotionFileNotFoundError, MotionFormatError, OptionError
from motionscope.io.compressed import read_text
from motionscope.io.marker_file import with_gaps
from motionscope.io.text_table import numbered_lines, numeric_rows, split_cells
from motionscope.markers.recording import MarkerRecording
from motionscope.motion import Decided
from motionscope.raw import check_fps, implausible_fps, shown

PLUG_IN_GAIT = (
    "LFHD", "RFHD", "LBHD", "RBHD", "C7", "T10", "CLAV", "STRN", "RBAK",
    "LSHO", "LUPA", "LELB", "LFRM", "LWRA", "LWRB", "LFIN",
    "RSHO", "RUPA", "RELB", "RFRM", "RWRA", "RWRB", "RFIN",
    "LASI", "RASI", "LPSI", "RPSI",
    "LTHI", "LKNE", "LTIB", "LANK", "LHEE", "LTOE",
    "RTHI", "RKNE", "RTIB", "RANK", "RHEE", "RTOE",
)  # fmt: skip
"""The Vicon Plug-in Gait full-body markers in the order of UI-PRMD's Vicon position files."""

LAYOUT_KEYS = ("markers", "units", "up", "fps")
MARKER_SET_KEYS = ("name", "extends", "description", "pelvis", "joints")
_AXIS_LAST = re.compile(r"(?P<name>.+?)[\s_.:\-]*(?P<axis>[XYZ])", re.I)
_AXIS_FIRST = re.compile(r"(?P<axis>[XYZ])[\s_.:\-]*(?P<name>.+)", re.I)
DELIMITERS = (",", "\t", ";")


@dataclass(frozen=True)
class MarkerLayout:
    """What a marker table does not say: the marker order, units, up axis and rate.

    Attributes:
        names: the markers, in the order of the file's X Y Z triples, or None.
        units: a unit name (``"mm"``) or metres per unit, or None.
        up: the source's up axis (``"+Z"``, ``"y"``), or None.
        fps: frames per second, or None.
        source: where it came from, for notes and errors (``"layout plug-in-gait"``, a file).
    """

    names: tuple[str, ...] | None = None
    units: str | float | None = None
    up: str | None = None
    fps: float | None = None
    source: str = "none given"


LAYOUTS = {
    "plug-in-gait": MarkerLayout(PLUG_IN_GAIT, "mm", "+Z", 100.0, "layout plug-in-gait (UI-PRMD's Vicon export: mm, Z up, 100 Hz)"),
}
"""The built-in layouts, by name."""


def marker_layout(
    markers: str | os.PathLike[str] | None = None,
    *,
    units: str | float | None = None,
    up: str | None = None,
    fps: float | None = None,
) -> MarkerLayout | None:
    """The layout that ``--markers`` (a built-in layout's name or a TOML file) and ``--units``,
    ``--up``, ``--fps`` give, the options over the layout's; None when nothing is given.
    Another name is a marker set's (for a table whose header names the markers): it gives no
    column order.

    Raises:
        OptionError: a bad TOML file.
    """
    if markers is None:
        base = MarkerLayout()
    elif str(markers).strip().lower() in LAYOUTS:
        base = LAYOUTS[str(markers).strip().lower()]
    elif Path(markers).suffix.lower() == ".toml" or Path(markers).is_file():
        base = read_layout(markers)
    else:
        base = MarkerLayout(source=f"marker set '{shown(str(markers))}', which is no layout")
    given = [name for name, value in (("units", units), ("up", up), ("fps", fps)) if value is not None]
    if markers is None and not given:
        return None
    if not given:
        return base
    source = f"{base.source}, {', '.join(given)} given" if markers is not None else f"{', '.join(given)} given"
    return replace(base, units=base.units if units is None else units, up=base.up if up is None else up,
                   fps=base.fps if fps is None else fps, source=source)


def read_layout(path: str | os.PathLike[str]) -> MarkerLayout:
    """A layout from a TOML file: ``markers`` (list of names), ``units``, ``up``, ``fps``.

    Raises:
        MotionFileNotFoundError: no such file.
        OptionError: not TOML, or a key of the wrong kind.
    """
    path = Path(path)
    if not path.is_file():
        raise MotionFileNotFoundError(path, "no such marker layout file")
    try:
        table = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as error:
        raise OptionError(f"marker layout file '{path}' is not valid TOML: {error}") from None
    unknown = set(table) - set(LAYOUT_KEYS) - set(MARKER_SET_KEYS)
    if unknown:
        raise OptionError(f"marker layout file '{path}': unknown key(s) {', '.join(sorted(unknown))}; "
                          f"a layout has {', '.join(LAYOUT_KEYS)}")
    names = table.get("markers")
    if names is not None and (not isinstance(names, list) or not names or not all(isinstance(n, str) and n.strip() for n in names)):
        raise OptionError(f"marker layout file '{path}': markers must be a list of marker names, e.g. markers = [\"LFHD\", \"RFHD\"]")
    kinds = {"units": (str, int, float), "up": (str,), "fps": (int, float)}
    for key, kind in kinds.items():
        if key in table and (not isinstance(table[key], kind) or isinstance(table[key], bool)):
            raise OptionError(f"marker layout file '{path}': {key} = {table[key]!r} is not a {'number' if key == 'fps' else 'name'}")
    return MarkerLayout(
        tuple(n.strip() for n in names) if names else None,
        table.get("units"),
        table.get("up"),
        float(table["fps"]) if "fps" in table else None,
        f"layout {path.name}",
    )


def names_a_marker_set(markers: str | os.PathLike[str]) -> bool:
    """Whether ``--markers`` also names a marker set: a built-in name, or a TOML file with
    marker-set keys (``pelvis``, ``joints``, ``extends``); a layout-only file names none, and
    the set is then recognised from the labels."""
    path = Path(markers)
    if path.suffix.lower() != ".toml" or not path.is_file():
        return True
    try:
        table = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError):
        return True  # the marker set's reader says what is wrong with it
    return bool(set(table) & {"extends", "pelvis", "joints"})


def read_marker_table(path: str | os.PathLike[str], layout: MarkerLayout | None = None) -> MarkerRecording:
    """Read a marker table (``.txt``, ``.csv``, ``.gz`` of either) with a layout for what it
    does not state.

    Returns:
        ``MarkerRecording`` with ``(F, M, 3)`` positions in the table's (or layout's) units and
        axes, NaN in blank cells.

    Raises:
        MotionFormatError: no rows; no header row and no layout to name the markers; a row
            whose cell count does not match (file, line, what was expected); no frame rate.
        OptionError: a layout's units, up axis or fps that cannot be used.
    """
    path = Path(path)
    layout = layout or MarkerLayout()
    rows = numbered_lines(read_text(path).splitlines())
    if not rows:
        raise MotionFormatError(path, "is empty: expected one row of X Y Z per marker for every frame", line=1)
    delimiter = next((d for d in DELIMITERS if d in rows[0][1]), None)
    first = [cell.strip() for cell in split_cells(rows[0][1], delimiter)]
    while len(first) > 1 and not first[-1]:  # a trailing delimiter
        first.pop()
    notes: list[str] = []
    if all(_is_number_or_blank(cell) for cell in first):
        names, leading, times = _named_by_layout(path, layout), 0, None
        what = f"3 x {len(names)} = {3 * len(names)} cells, X Y Z for each marker of the {layout.source}"
    else:
        names, leading, times = _named_by_header(path, first, layout, notes)
        rows = rows[1:]
        what = f"{leading} + 3 x {len(names)} cells, as the header row names them"
        if not rows:
            raise MotionFormatError(path, "has a header row and no frames", line=2)
    values = numeric_rows(path, rows, delimiter, leading + 3 * len(names), what)
    units, metres = _units(layout)
    return MarkerRecording(
        labels=names,
        positions=with_gaps(values[:, leading:].reshape(len(values), len(names), 3)),
        fps=_rate(path, layout, None if times is None else values[:, times]),
        path=str(path),
        format="marker table",
        units=units,
        metres_per_unit=metres,
        up_axis=None if layout.up is None else Decided(parse_up_axis(layout.up), "given", layout.source),
        notes=tuple(notes),
    )


def _named_by_layout(path: Path, layout: MarkerLayout) -> tuple[str, ...]:
    if layout.names is None:
        raise MotionFormatError(
            path,
            f"has no header row naming the markers, and no layout names them ({layout.source}; built in: "
            f"{', '.join(LAYOUTS)}): give the marker order, e.g. "
            "--markers plug-in-gait --fps 100 --units mm (load(..., markers='plug-in-gait')), or a TOML file "
            "with markers = [...] (docs/markers.md, 'Reading marker files')",
            line=1,
        )
    return layout.names


def _named_by_header(path: Path, header: list[str], layout: MarkerLayout, notes: list[str]) -> tuple[tuple[str, ...], int, int | None]:
    """(marker names, leading columns, the Time column or None) from a header row."""
    leading = next((i for i in range(len(header)) if _triple(header[i:i + 3])), None)
    if leading is None or (len(header) - leading) % 3:
        raise MotionFormatError(path, "the header row does not name X Y Z columns per marker "
                                "(e.g. LFHD_X, LFHD_Y, LFHD_Z)", line=1)
    names = []
    for start in range(leading, len(header), 3):
        name = _triple(header[start:start + 3])
        if name is None:
            raise MotionFormatError(path, f"header columns {start + 1} to {start + 3} "
                                    f"('{shown(', '.join(header[start:start + 3]))}') are not one marker's X, Y, Z", line=1)
        names.append(name)
    if all(name.isdigit() for name in names) and layout.names is not None:
        if len(layout.names) != len(names):
            raise MotionFormatError(path, f"the header row numbers {len(names)} markers, the {layout.source} "
                                    f"names {len(layout.names)}", line=1)
        names = list(layout.names)
    elif layout.names is not None and tuple(names) != layout.names:
        notes.append(f"the header row names the markers: the {layout.source}'s order is not used")
    times = next((i for i in range(leading) if header[i].lower().startswith("time")), None)
    return tuple(names), leading, times


def _triple(cells: list[str]) -> str | None:
    """The marker name of three header cells that are its X, Y and Z, else None."""
    if len(cells) != 3:
        return None
    for pattern in (_AXIS_LAST, _AXIS_FIRST):
        parts = [(found["axis"].upper(), found["name"]) for found in map(pattern.fullmatch, cells) if found]
        if [axis for axis, _ in parts] == ["X", "Y", "Z"] and len({name for _, name in parts}) == 1:
            return parts[0][1]
    return None


def _is_number_or_blank(cell: str) -> bool:
    if not cell:
        return True
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _rate(path: Path, layout: MarkerLayout, times: np.ndarray | None) -> Decided[float]:
    if layout.fps is not None:
        check_fps(layout.fps)
        return Decided(float(layout.fps), "given", layout.source)
    if times is not None and len(times) > 1:
        step = float(np.nanmedian(np.diff(times)))
        if step > 0 and not implausible_fps(1 / step):
            return Decided(1 / step, "read", f"the Time column: {step:g} s per frame")
    raise MotionFormatError(path, "states no frame rate, nor does a layout: give --fps (fps=...) or fps in the layout")


def _units(layout: MarkerLayout) -> tuple[Decided[str] | None, float | None]:
    if layout.units is None:
        return None, None
    name, metres = parse_units(layout.units)
    return Decided(name, "given", layout.source), metres
