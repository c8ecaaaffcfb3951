"""TRC (OpenSim, Motion Analysis): labelled marker trajectories as tab-separated text.

The layout read::

    PathFileType  4  (X/Y/Z)  walk.trc
    DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  ...
    60.00     60.00       151        41          mm     60.00         ...
    Frame#  Time  R.ASIS        L.ASIS        ...
                  X1  Y1  Z1    X2  Y2  Z2    ...
    1       0.0   617.2 1055.3 170.8 ...

Line 3's values match line 2's keys (whitespace between them, however many tabs); the rate is
``DataRate`` (else ``CameraRate``), the unit ``Units``; the marker names are line 4's cells
after ``Frame#`` and ``Time``. Each row is a frame: frame number, time, then X Y Z per marker;
a blank cell (or ``NaN``, or a point exactly (0, 0, 0), as some exporters write a marker
not seen) is a gap (NaN). The Frame# and Time columns are not used: frames are taken in
order at the rate. TRC states no up axis: OpenSim's convention, Y up, is the default
(``how="default"``), for the body to confirm or overrule.
"""

from __future__ import annotations

import os
from pathlib import Path

from motionscope.errors import MotionFormatError
from motionscope.io.compressed import read_text
from motionscope.io.marker_file import header_count, header_number, stated_rate, stated_units, with_gaps
from motionscope.io.text_table import numbered_lines, numeric_rows
from motionscope.markers.recording import MarkerRecording
from motionscope.motion import Decided

HEADER_LINES = 5
TRC_UP = Decided("+Y", "default", "TRC states no up axis: OpenSim's convention, Y up")


def read_trc(path: str | os.PathLike[str]) -> MarkerRecording:
    """Read a ``.trc`` (or ``.trc.gz``) file's labelled markers.

    Returns:
        ``MarkerRecording`` with ``(F, M, 3)`` positions in the file's units and axes, NaN in gaps.

    Raises:
        MotionFormatError: a header line missing or unreadable, marker names that do not
            match ``NumMarkers``, a row with the wrong number of cells, fewer rows than
            ``NumFrames`` promises (file, line, what was expected).
    """
    path = Path(path)
    lines = read_text(path).splitlines()
    if len(lines) < HEADER_LINES:
        raise MotionFormatError(path, f"expected {HEADER_LINES} header lines (PathFileType, keys, values, names, X1 Y1 Z1 ...), "
                                f"got {len(lines)}", line=len(lines) or None)
    header = _header(path, lines[1], lines[2])
    count = header_count(path, "NumMarkers", header.get("NumMarkers"), line=3)
    promised = header_count(path, "NumFrames", header.get("NumFrames"), line=3)
    rate_key = "DataRate" if "DataRate" in header else "CameraRate"
    rate = stated_rate(path, header_number(path, rate_key, header.get(rate_key), line=3), rate_key, line=3)
    names = [cell.strip() for cell in lines[3].split("\t")[2:] if cell.strip()]
    if len(names) != count:
        raise MotionFormatError(path, f"names {len(names)} markers after Frame# and Time: expected NumMarkers {count}", line=4)
    rows = numbered_lines(lines, HEADER_LINES)
    values = numeric_rows(path, rows, "\t", 2 + 3 * count, f"2 + 3 x {count} tab-separated cells (Frame#, Time, X1 Y1 Z1 ...)")
    notes: tuple[str, ...] = ()
    if len(values) < promised:
        raise MotionFormatError(path, f"truncated: NumFrames promises {promised} frames, the file holds {len(values)}",
                                line=rows[-1][0] if rows else len(lines))
    if len(values) > promised:
        notes = (f"NumFrames says {promised}, the file holds {len(values)} frames: all read",)
    units, metres, unit_notes = stated_units(header.get("Units", ""), "Units")
    return MarkerRecording(
        labels=tuple(names),
        positions=with_gaps(values[:, 2:].reshape(len(values), count, 3)),
        fps=rate,
        path=str(path),
        format="trc",
        units=units,
        metres_per_unit=metres,
        up_axis=TRC_UP,
        notes=notes + unit_notes,
    )


def _header(path: Path, keys_line: str, values_line: str) -> dict[str, str]:
    keys, values = keys_line.split(), values_line.split()
    if "NumMarkers" not in keys or len(values) != len(keys):
        raise MotionFormatError(path, f"expected the keys DataRate CameraRate NumFrames NumMarkers Units ... on line 2 "
                                f"and as many values on line 3, got {len(keys)} keys and {len(values)} values", line=3)
    return dict(zip(keys, values))

