"""Marker recordings built straight from the files, for the body's tests and benchmarks.

Stand-in for the readers (``motionscope.io``'s C3D, TSV and marker-table readers, on another
branch): the coordinator replaces these by ``motionscope.io`` readers at merge. Gaps are NaN
(C3D: a negative residual or an all-zero point).
"""

from __future__ import annotations

import gzip
from pathlib import Path

import numpy as np

from motionscope.markers.recording import MarkerRecording
from motionscope.motion import Decided

UI_PRMD_ORDER = tuple(
    "LFHD RFHD LBHD RBHD C7 T10 CLAV STRN RBAK LSHO LUPA LELB LFRM LWRA LWRB LFIN "
    "RSHO RUPA RELB RFRM RWRA RWRB RFIN LASI RASI LPSI RPSI "
    "LTHI LKNE LTIB LANK LHEE LTOE RTHI RKNE RTIB RANK RHEE RTOE".split()
)


def c3d_recording(path: Path) -> MarkerRecording:
    import ezc3d

    c3d = ezc3d.c3d(str(path))
    point = c3d["parameters"]["POINT"]
    positions = np.array(c3d["data"]["points"][:3].transpose(2, 1, 0), dtype=np.float64)  # (F, M, 3)
    residuals = c3d["data"]["meta_points"]["residuals"][0].T
    positions[(residuals < 0) | (positions == 0).all(axis=2)] = np.nan
    unit = point["UNITS"]["value"][0].strip().lower() if point.get("UNITS", {}).get("value") else None
    scale = {"mm": 0.001, "cm": 0.01, "m": 1.0}.get(unit or "")
    return MarkerRecording(
        labels=tuple(point["LABELS"]["value"]),
        positions=positions,
        fps=Decided(float(point["RATE"]["value"][0]), "read"),
        path=str(path),
        format="c3d",
        units=Decided(unit, "read") if scale else None,
        metres_per_unit=scale,
    )


def ui_prmd_recording(path: Path) -> MarkerRecording:
    with gzip.open(path, "rt") as text:
        values = np.loadtxt(text, delimiter=",", ndmin=2)
    positions = values.reshape(len(values), len(UI_PRMD_ORDER), 3)
    positions[(positions == 0).all(axis=2)] = np.nan  # a marker Vicon lost is written as (0, 0, 0)
    return MarkerRecording(
        labels=UI_PRMD_ORDER,
        positions=positions,
        fps=Decided(100.0, "given"),
        path=str(path),
        format="marker table",
        units=Decided("mm", "given"),
        metres_per_unit=0.001,
        up_axis=Decided("+Z", "given"),
    )


def qualisys_tsv_recording(path: Path) -> MarkerRecording:
    header: dict[str, list[str]] = {}
    with open(path, encoding="utf-8") as text:
        for line in text:
            cells = line.rstrip("\n").split("\t")
            if cells[0] and not cells[0][0].isdigit() and cells[0][0] != "-":
                header[cells[0]] = cells[1:]
                continue
            break
    values = np.genfromtxt(path, delimiter="\t", skip_header=len(header), dtype=np.float64)
    labels = tuple(header["MARKER_NAMES"])
    positions = values[:, : 3 * len(labels)].reshape(len(values), len(labels), 3)
    positions[(positions == 0).all(axis=2)] = np.nan
    return MarkerRecording(
        labels=labels,
        positions=positions,
        fps=Decided(float(header["FREQUENCY"][0]), "read"),
        path=str(path),
        format="qualisys tsv",
        units=Decided("mm", "read"),
        metres_per_unit=0.001,
    )
