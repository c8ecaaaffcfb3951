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
            larger is stronger; documented by each method).
        parameters: every parameter the method used, thresholds included, JSON-ready.
    """

    method: str
    fps: float
    n_frames: int
    frames: np.ndarray
    kinds: tuple[str, ...]
    scores: np.ndarray
    parameters: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        frames = np.asarray(self.frames, dtype=np.intp)
        order = np.argsort(frames, kind="stable")
        frames = frames[order]
        if len(frames) != len(self.kinds) or len(frames) != len(self.scores):
            raise ValueError("frames, kinds and scores differ in length")
        if len(np.unique(frames)) != len(frames) or (len(frames) and (frames[0] < 0 or frames[-1] >= self.n_frames)):
            raise ValueError(f"keyframes must be unique frames within 0..{self.n_frames - 1}")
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
        """JSON-ready: ``method``, ``fps``, ``frames`` (the take's), ``static``, ``action``,
        ``keyframes`` (all, sorted), ``kinds``, ``scores``, ``segments``, ``parameters``."""
        return {
            "method": self.method,
            "fps": self.fps,
            "frames": self.n_frames,
            "static": self.static.tolist(),
            "action": self.action.tolist(),
            "keyframes": self.frames.tolist(),
            "kinds": list(self.kinds),
            "scores": self.scores.tolist(),
            "segments": [{"start": a, "end": b} for a, b in self.segments()],
            "parameters": self.parameters,
        }

    def write(self, path: str | os.PathLike[str]) -> None:
        """``.json`` (``as_dict``) or ``.csv`` (``frame,time_s,kind,score``), atomically."""
        suffix = os.fspath(path).lower().rsplit(".", 1)[-1]
        if suffix not in ("json", "csv"):
            raise OptionError(f"{path}: expected keyframes ending in .json or .csv")
        with atomic_output(path) as out:
            if suffix == "json":
                out.write(json_text(self.as_dict(), indent=2))
                return
            out.write("frame,time_s,kind,score\n")
            for frame, time, kind, score in zip(self.frames, self.times, self.kinds, self.scores):
                out.write(f"{frame},{time:.6f},{csv_text(kind)},{score:.9g}\n")
