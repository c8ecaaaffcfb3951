"""The result of keyframe extraction: frames, their kinds, and the segments between pauses."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from motionscope.errors import OptionError
from motionscope.io.atomic import atomic_output
from motionscope.io.jsontext import json_text
from motionscope.io.table import csv_text

Kind = Literal["static", "action", "shape"]
"""``static``: a pause dividing movements (Hirao & Saitoh, sec. 3); ``action``: the posture of largest
motion between two static states; ``shape``: added by curve simplification to follow the
motion's curves (method ``simplify``: joint positions by default, or bone angles)."""

ACTION_SCORE_UNITS = {"paper": "deg/s^2", "robust": "deg"}
"""The unit of an action state's score, by the method that found it: the paper's bone-angle
acceleration, our distance in bone angles from the nearer static posture."""


@dataclass(frozen=True, eq=False)
class Keyframes:
    """Keyframes of one take.

    Attributes:
        method: ``"paper"``, ``"robust"`` or ``"simplify"``.
        fps: the take's frame rate.
        n_frames: the take's length in frames.
        frames: ``(K,)`` int, sorted, unique, 0-based.
        kinds: ``K`` kinds, one per frame (see ``Kind``).
        scores: ``(K,)`` float, how strongly each frame is what its kind says (method-specific,
            larger is stronger; documented by each method; units in ``score_units``).
        parameters: every parameter the method used, thresholds included, JSON-ready.
        notes: why the result is as it is where that is not plain from it, in words (why a
            take has no static or no action state); empty when there is nothing to say.
    """

    method: str
    fps: float
    n_frames: int
    frames: np.ndarray
    kinds: tuple[str, ...]
    scores: np.ndarray
    parameters: dict[str, Any] = field(default_factory=dict)
    notes: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        frames = np.asarray(self.frames, dtype=np.intp)
        order = np.argsort(frames, kind="stable")
        frames = frames[order]
        if len(frames) != len(self.kinds) or len(frames) != len(self.scores):
            raise OptionError("frames, kinds and scores differ in length")
        if len(np.unique(frames)) != len(frames) or (len(frames) and (frames[0] < 0 or frames[-1] >= self.n_frames)):
            raise OptionError(f"keyframes must be unique frames within 0..{self.n_frames - 1}")
        object.__setattr__(self, "frames", frames)
        object.__setattr__(self, "kinds", tuple(self.kinds[i] for i in order))
        object.__setattr__(self, "scores", np.asarray(self.scores, dtype=np.float64)[order])

    def of_kind(self, kind: Kind) -> np.ndarray:
        """``(n,)`` the frames of one kind, sorted."""
        return self.frames[[k == kind for k in self.kinds]] if len(self.frames) else self.frames

    @property
    def static(self) -> np.ndarray:
        return self.of_kind("static")

    @property
    def action(self) -> np.ndarray:
        return self.of_kind("action")

    @property
    def score_units(self) -> tuple[str, ...]:
        """``K`` units, one per score: ``s`` for a static state (its pause's length);
        ``deg/s^2`` (paper) or ``deg`` (robust) for an action state; for a ``shape`` frame,
        ``relative`` (its distance from the chord over the take's range, layered ``simplify``)
        or ``cm`` (refined ``simplify``: the growth of the take's mean reconstruction error
        without it); ``""`` where the method is not one of ours."""
        candidates = self.parameters.get("candidates") or {}
        finder = candidates.get("method", "") if self.method == "simplify" else self.method
        shape = ("cm" if self.parameters.get("refine") else "relative") if self.method == "simplify" else ""
        units = {"static": "s", "action": ACTION_SCORE_UNITS.get(finder, ""), "shape": shape}
        if finder not in ACTION_SCORE_UNITS:
            units["static"] = ""
        return tuple(units.get(kind, "") for kind in self.kinds)

    @property
    def times(self) -> np.ndarray:
        """``(K,)`` seconds of each keyframe."""
        return self.frames / self.fps

    def segments(self) -> list[tuple[int, int]]:
        """The intervals between consecutive static states, ``(start, end)`` with ``end``
        exclusive (so ``end`` is the next static frame and segments tile the take between the
        first and last static state); the whole take if there are fewer than two."""
        static = self.static
        if len(static) < 2:
            return [(0, self.n_frames)]
        return [(int(a), int(b)) for a, b in zip(static[:-1], static[1:])]

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready: ``method``, ``fps``, ``n_frames`` (the take's number of frames),
        ``static``, ``action``, ``keyframes`` (all, sorted), ``kinds``, ``scores``,
        ``score_units``, ``segments``, ``parameters``, ``notes``."""
        return {
            "method": self.method,
            "fps": self.fps,
            "n_frames": self.n_frames,
            "static": self.static.tolist(),
            "action": self.action.tolist(),
            "keyframes": self.frames.tolist(),
            "kinds": list(self.kinds),
            "scores": self.scores.tolist(),
            "score_units": list(self.score_units),
            "segments": [{"start": a, "end": b} for a, b in self.segments()],
            "parameters": self.parameters,
            "notes": list(self.notes),
        }

    def write(self, path: str | os.PathLike[str]) -> None:
        """``.json`` (``as_dict``) or ``.csv`` (``frame,time_s,kind,score,score_unit``), atomically."""
        suffix = os.fspath(path).lower().rsplit(".", 1)[-1]
        if suffix not in ("json", "csv"):
            raise OptionError(f"{path}: expected keyframes ending in .json or .csv")
        with atomic_output(path) as out:
            if suffix == "json":
                out.write(json_text(self.as_dict(), indent=2))
                return
            out.write("frame,time_s,kind,score,score_unit\n")
            rows = zip(self.frames, self.times, self.kinds, self.scores, self.score_units)
            for frame, time, kind, score, unit in rows:
                out.write(f"{frame},{time:.6f},{csv_text(kind)},{score:.9g},{csv_text(unit)}\n")
