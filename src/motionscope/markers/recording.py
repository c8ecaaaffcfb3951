"""What a marker reader hands over: labelled trajectories exactly as the file states them."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motionscope.motion import Decided


@dataclass(frozen=True, eq=False)
class MarkerRecording:
    """Labelled marker trajectories, before any marker set, gap filling or frame change.

    Attributes:
        labels: ``(M,)`` marker names as the file spells them (subject prefixes such as
            ``Male:`` kept; unnamed markers as the file names them, e.g. ``*0``).
        positions: ``(F, M, 3)`` float64 in the file's units and axes; NaN where the file
            marks the marker missing (a gap: residual < 0, an all-zero point, a blank cell).
        fps: the frame rate and how it was decided (read, given, or a format's default).
        path: the file it came from.
        format: ``"c3d"``, ``"trc"``, ``"qualisys tsv"``, ``"marker table"``, ...
        units: the length unit when the file (or the user's layout) states it, else None
            (inferred later from the body's size).
        metres_per_unit: the size of that unit in metres, with ``units``.
        up_axis: the source's up direction (``"+Z"``, ``"+Y"``, ...) when the file or layout
            states it, else None (inferred later).
        notes: what was read but not used, one sentence each, for ``info`` (e.g.
            ``"12 analog channels ignored"``).
    """

    labels: tuple[str, ...]
    positions: np.ndarray
    fps: Decided[float]
    path: str | None
    format: str
    units: Decided[str] | None = None
    metres_per_unit: float | None = None
    up_axis: Decided[str] | None = None
    notes: tuple[str, ...] = ()

    @property
    def n_frames(self) -> int:
        """The number of frames, F."""
        return int(self.positions.shape[0])

    @property
    def missing(self) -> np.ndarray:
        """``(F, M)`` bool, True where a marker is missing in a frame."""
        return np.isnan(self.positions).any(axis=2)
