"""``Comparison``: what comparing a take with a reference found, and its JSON form."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from motionscope.comparison.align import Alignment
from motionscope.comparison.findings import Finding
from motionscope.comparison.timing import KeyframeMatch
from motionscope.errors import OptionError
from motionscope.io.atomic import atomic_output
from motionscope.io.jsontext import json_text
from motionscope.io.table import write_table
from motionscope.motion import Motion

PAIR_COLUMNS = ("reference_frame", "reference_time_s", "take_frame", "take_time_s")
"""The first columns of ``Comparison.pair_table``: each matched pair's frames and times."""


@dataclass(frozen=True, eq=False)
class Comparison:
    """A take compared with a reference (docs/compare.md).

    Attributes:
        score: 0-100, ``100 * (1 - RMS angular difference / 60 deg)`` over the reported parts
            and the aligned frames, clipped at 0; 100 for identical takes.
        distance: the alignment's normalised cost, the RMS feature difference per matched pair
            and feature vector (0 for identical takes, 2 for opposite directions).
        alignment: the warping path (frames at the reference's rate).
        tempo_ratio: take seconds per reference second along the path (1.25: the take is slower).
        parts: part name -> its measures (degrees, centimetres, seconds, frames).
        findings: the differences worth saying, largest first.
        left_out: parts not compared, each with why.
        skipped: take (``reference``, ``reference 2``, ..., ``take``) -> its frames left missing
            (a body from markers), ``(first, last)`` runs of its own frames, inclusive: not
            compared (``comparison.gaps``); only the takes that have any.
        reference_fps, take_fps: the two takes' frame rates.
        mirror: whether the reference's left and right were swapped.
        references: how many reference takes were compared against (several: judged by their spread).
        deviation: with several references, how far the learner lies from them against how far
            they lie from one another: the mean of the reported parts' ``deviation``
            (``comparison.spread``; about 1 inside their variation, larger outside it), each
            weighted by its ``moved_deg``, how far the references move it; None with one
            reference, or where the references are copies of one take.
        range_deviation: with several references, how far the learner's range of motion lies
            from theirs against how far theirs lie from one another: the plain mean of the
            reported parts' ``range_deviation`` (``comparison.ranges``; about 1 inside their
            variation); None with one reference.
        combined_deviation: ``deviation + range_deviation`` (about 2 inside the references'
            variation): the poses along the movement and how far each part travels; None
            where either is None. The measure ranked in UI-PRMD (docs/markers.md).
        differences_deg: reported part -> ``(P,)`` its angular difference at each matched pair
            of ``alignment``, degrees (what the figure's heat strip shows; not in the JSON).
        differences_cm: reported reach -> ``(P,)`` its position difference at each matched
            pair, centimetres on the reference's arm length (not in the JSON).
        reference_motion, take_motion: the two takes compared, as given (for the figure).
        keyframes: the reference's keyframes, each with the take frame matched with it, the
            learner's lag there and each reported part's difference (``comparison.timing``).
    """

    score: float
    distance: float
    alignment: Alignment
    tempo_ratio: float
    parts: dict[str, dict]
    findings: list[Finding]
    left_out: dict[str, str] = field(default_factory=dict)
    skipped: dict[str, list[tuple[int, int]]] = field(default_factory=dict)
    reference_fps: float = 0.0
    take_fps: float = 0.0
    mirror: bool = False
    references: int = 1
    deviation: float | None = None
    range_deviation: float | None = None
    combined_deviation: float | None = None
    differences_deg: dict[str, np.ndarray] = field(default_factory=dict)
    differences_cm: dict[str, np.ndarray] = field(default_factory=dict)
    reference_motion: Motion | None = None
    take_motion: Motion | None = None
    keyframes: list[KeyframeMatch] = field(default_factory=list)

    @property
    def pose_findings(self) -> list[Finding]:
        """The findings about a part's pose (``quantity`` ``direction``), largest first; the
        others are timing findings (early / late)."""
        return [finding for finding in self.findings if finding.quantity == "direction"]

    def as_dict(self) -> dict:
        """The JSON keys of docs/compare.md."""
        return {
            "score": self.score,
            "distance": self.distance,
            "alignment": {"fps": self.reference_fps, "corners": self.alignment.compact()},
            "timing": {"tempo_ratio": self.tempo_ratio, "lag_s": [match.lag_s for match in self.keyframes]},
            "parts": self.parts,
            "keyframes": [match.as_dict() for match in self.keyframes],
            "findings": [finding.as_dict() for finding in self.findings],
            "left_out": self.left_out,
            "skipped": {who: [list(run) for run in runs] for who, runs in self.skipped.items()},
            "reference_fps": self.reference_fps,
            "take_fps": self.take_fps,
            "mirror": self.mirror,
            "references": self.references,
            "deviation": self.deviation,
            "range_deviation": self.range_deviation,
            "combined_deviation": self.combined_deviation,
        }

    def pair_table(self) -> tuple[list[str], np.ndarray]:
        """Column names and the ``(P, 4 + parts + reaches)`` float64 table of the matched pairs
        (``-o OUT.csv``): ``PAIR_COLUMNS`` (the take's frame its own, at its own rate; both times
        in seconds from each take's start), then ``<part>_deg`` for each reported part and
        ``<reach>_cm`` for each reported reach (spaces as ``_``: ``left_forearm_deg``)."""
        path = self.alignment
        take_time_s = path.take / self.reference_fps
        names = [
            *PAIR_COLUMNS,
            *(f"{name.replace(' ', '_')}_deg" for name in self.differences_deg),
            *(f"{name.replace(' ', '_')}_cm" for name in self.differences_cm),
        ]
        columns = [path.reference, path.reference / self.reference_fps, np.rint(take_time_s * self.take_fps), take_time_s]
        return names, np.column_stack([*columns, *self.differences_deg.values(), *self.differences_cm.values()])

    def write(self, path: str | os.PathLike[str]) -> None:
        """Write ``.json`` (``as_dict()``, strict JSON) or ``.csv`` (``pair_table()``), atomically.

        Raises:
            OptionError: another suffix.
        """
        suffix = Path(path).suffix.lower()
        if suffix == ".csv":
            write_table(path, *self.pair_table(), integers=("reference_frame", "take_frame"))
        elif suffix == ".json":
            with atomic_output(path) as out:
                out.write(json_text(self.as_dict(), indent=2) + "\n")
        else:
            raise OptionError(f"{path}: expected a comparison ending in .json or .csv")
