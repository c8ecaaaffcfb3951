"""Qualisys TSV: the 3D export of Qualisys Track Manager, tab-separated text.

The layout read: header lines ``KEY<TAB>value...`` (``NO_OF_FRAMES``, ``NO_OF_MARKERS``,
``FREQUENCY``, ``MARKER_NAMES`` and the names, ``TRAJECTORY_TYPES``, ``NO_OF_ANALOG``, ...),
then, in newer exports, a column header line (``Frame  Time  Head-FL X  Head-FL Y ...``),
then one row per frame: the leading columns that header names (frame, time), then X Y Z per
marker in ``MARKER_NAMES`` order. A gap is a blank cell or the point (0, 0, 0) (NaN). The
rate is ``FREQUENCY``; the file states no unit, and QTM exports millimetres (the unit's
``how`` is ``"default"``); no up axis either (QTM's global frame is the lab's choice), so the
body's own up direction decides.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from motionscope.errors import MotionFormatError
from motionscope.io.compressed import read_text
from motionscope.io.marker_file import header_count, header_number, stated_rate, with_gaps
from motionscope.io.text_table import numbered_lines, numeric_rows
from motionscope.markers.recording import MarkerRecording
from motionscope.motion import Decided

_KEY = re.compile(r"[A-Z][A-Z0-9_]*")
TSV_UNITS = Decided("mm", "default", "Qualisys TSV states no unit: QTM exports millimetres")
COLUMN_HEADER = "frame"


def read_qualisys_tsv(path: str | os.PathLike[str]) -> MarkerRecording:
    """Read a Qualisys ``.tsv`` (or ``.tsv.gz``) 3D export's labelled markers.

    Returns:
        ``MarkerRecording`` with ``(F, M, 3)`` positions in mm, in the file's axes, NaN in gaps.

    Raises:
        MotionFormatError: a header key missing or unreadable, names that do not match
            ``NO_OF_MARKERS``, a row with the wrong number of cells, fewer rows than
            ``NO_OF_FRAMES`` promises (file, line, what was expected).
    """
    path = Path(path)
    lines = read_text(path).splitlines()
    header: dict[str, list[str]] = {}
    body = 0
    while body < len(lines) and _KEY.fullmatch(lines[body].split("\t", 1)[0].strip()):
        key, *cells = lines[body].split("\t")
        header[key.strip()] = [cell.strip() for cell in cells if cell.strip()]
        body += 1
    count = header_count(path, "header key NO_OF_MARKERS", _stated(header, "NO_OF_MARKERS"))
    promised = header_count(path, "header key NO_OF_FRAMES", _stated(header, "NO_OF_FRAMES"))
    rate = stated_rate(path, header_number(path, "header key FREQUENCY", _stated(header, "FREQUENCY")), "FREQUENCY")
    names = header.get("MARKER_NAMES", [])
    if len(names) != count:
        raise MotionFormatError(path, f"MARKER_NAMES names {len(names)} markers: expected NO_OF_MARKERS {count}")
    leading = 0
    if body < len(lines) and lines[body].strip().lower().startswith(COLUMN_HEADER):
        leading = len([cell for cell in lines[body].split("\t") if cell.strip()]) - 3 * count
        if leading < 0:
            raise MotionFormatError(path, f"the column header has fewer than 3 x {count} marker columns", line=body + 1)
        body += 1
    rows = numbered_lines(lines, body)
    what = f"{leading} + 3 x {count} tab-separated cells" if leading else f"3 x {count} tab-separated cells (X Y Z per marker)"
    values = numeric_rows(path, rows, "\t", leading + 3 * count, what)
    if len(values) < promised:
        raise MotionFormatError(path, f"truncated: NO_OF_FRAMES promises {promised} frames, the file holds {len(values)}",
                                line=rows[-1][0] if rows else len(lines))
    notes = [f"NO_OF_FRAMES says {promised}, the file holds {len(values)} frames: all read"] if len(values) > promised else []
    analog = _stated(header, "NO_OF_ANALOG") or "0"
    if analog != "0":
        notes.append(f"{analog} analog channels ignored")
    return MarkerRecording(
        labels=tuple(names),
        positions=with_gaps(values[:, leading:].reshape(len(values), count, 3)),
        fps=rate,
        path=str(path),
        format="qualisys tsv",
        units=TSV_UNITS,
        metres_per_unit=0.001,
        up_axis=None,
        notes=tuple(notes),
    )



def _stated(header: dict[str, list[str]], key: str) -> str | None:
    """The first value of a header key, None when the key is missing or empty."""
    values = header.get(key)
    return values[0] if values else None
