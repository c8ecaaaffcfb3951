"""Keyframes of a take with missing frames (a body from markers lost too long to fill): found
in each stretch of complete frames on its own and put together, none in the missing frames.

A stretch shorter than ``MIN_STRETCH_S`` has no keyframes of its own (too short to tell a pause
from a movement); the result's notes say which frames were missing and which stretches were used.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from motionscope.errors import frame_ranges, ranges_text
from motionscope.keyframes.result import Keyframes
from motionscope.motion import Motion

MIN_STRETCH_S = 1.0
"""The shortest stretch of complete frames that gets keyframes of its own, seconds."""


def complete_stretches(motion: Motion) -> list[tuple[int, int]]:
    """``(start, stop)`` (stop exclusive) of every run of frames with no joint missing."""
    return [(a, b + 1) for a, b in frame_ranges(np.flatnonzero(~motion.missing_frames))]


def over_stretches(motion: Motion, extract: Callable[[Motion, int | None], Keyframes], count: int | None) -> Keyframes:
    """Keyframes of ``motion`` from ``extract(stretch, count)`` run on each complete stretch of
    at least ``MIN_STRETCH_S``; a ``count`` is shared among them by length (at least 2 each)."""
    stretches = [(a, b) for a, b in complete_stretches(motion) if (b - a) / motion.fps >= MIN_STRETCH_S and b - a >= 2]
    if not stretches:
        motion.require_complete(f"keyframes (no stretch of {MIN_STRETCH_S:g} s without them)")
    total = sum(b - a for a, b in stretches)
    found = [(a, extract(motion.segment(a, b), None if count is None else max(2, round(count * (b - a) / total))))
             for a, b in stretches]
    used = ", ".join(f"{a}-{b - 1}" for a, b in stretches)
    note = (f"frames {ranges_text(np.flatnonzero(motion.missing_frames))} missing (markers lost too long to fill): "
            f"keyframes found in frames {used} on their own")
    first = found[0][1]
    return Keyframes(
        method=first.method,
        fps=motion.fps,
        n_frames=motion.n_frames,
        frames=np.concatenate([k.frames + a for a, k in found]),
        kinds=tuple(kind for _, k in found for kind in k.kinds),
        scores=np.concatenate([k.scores for _, k in found]),
        parameters=first.parameters | {"stretches": [[a, b] for a, b in stretches]},
        notes=(note, *dict.fromkeys(n for _, k in found for n in k.notes)),
    )
