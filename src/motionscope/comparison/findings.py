"""Findings in words: the moments where a part differs most, ranked by size.

An *episode* is a run of matched pairs where a part's angular difference exceeds
``FINDING_DEG``; its finding is the episode's peak: when (in the take's time), which part, by
how many degrees and in which direction. The direction is the body-frame axis along which the
take's bone end is displaced most from the reference's: higher/lower (z), forward/back (x), out
/in (y, away from or toward the midline, for a sided part), or left/right (trunk and head).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FINDING_DEG = 5.0
"""A part differing by less than this (degrees) is not told to change."""

_PHRASES = {
    "higher": "higher", "lower": "lower", "forward": "further forward", "back": "further back",
    "out": "further out", "in": "further in", "left": "further to the left", "right": "further to the right",
}


@dataclass(frozen=True)
class Finding:
    """One difference worth saying: at ``time_s`` (take's time, seconds; ``frame`` the take's
    own frame there) ``part``'s ``quantity`` differs by ``value`` (``unit``) in ``direction``."""

    time_s: float
    frame: int
    part: str
    quantity: str
    value: float
    unit: str
    direction: str

    @property
    def sentence(self) -> str:
        """E.g. ``0:03.2: left forearm 25 deg lower than the instructor's``."""
        return (
            f"{clock(self.time_s)}: {self.part} {self.value:.0f} {self.unit} "
            f"{_PHRASES[self.direction]} than the instructor's"
        )

    def as_dict(self) -> dict:
        return {
            "time_s": self.time_s, "frame": self.frame, "part": self.part, "quantity": self.quantity,
            "value": self.value, "unit": self.unit, "direction": self.direction, "text": self.sentence,
        }


def direction_word(part: str, offset: np.ndarray) -> str:
    """The body-frame direction of ``offset`` ``(3,)`` (take minus reference, x front, y left,
    z up) along its largest component, in words for ``part``."""
    axis = int(np.argmax(np.abs(offset)))
    positive = offset[axis] > 0
    if axis == 2:
        return "higher" if positive else "lower"
    if axis == 0:
        return "forward" if positive else "back"
    side = part.split()[0]
    if side == "left":
        return "out" if positive else "in"
    if side == "right":
        return "in" if positive else "out"
    return "left" if positive else "right"


def episodes(values: np.ndarray, threshold: float) -> list[tuple[int, int]]:
    """``[(start, stop), ...]`` the runs of ``values`` above ``threshold`` (stop exclusive)."""
    above = np.concatenate(([False], values > threshold, [False]))
    edges = np.flatnonzero(np.diff(above.astype(np.int8)))
    return list(zip(edges[::2].tolist(), edges[1::2].tolist()))


def clock(time_s: float) -> str:
    """``time_s`` as the findings say a time: minutes and seconds to a tenth, ``0:03.2``, ``1:05.0``."""
    minutes, tenths = divmod(int(round(time_s * 10)), 600)
    return f"{minutes}:{tenths / 10:04.1f}"
