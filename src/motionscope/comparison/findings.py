"""Findings in words: the moments where a part differs most, ranked by size.

An *episode* is a run of matched pairs where a part's angular difference exceeds
``FINDING_DEG``; its finding is the episode's peak: when (in the take's time), which part, by
how many degrees and in which direction. Within an episode the difference is measured with the
path's detour bridged (``differences.bridged``), and a part that differs only because the part
it hangs from does (``parts.PARENTS``: the arm turned at the shoulder turns the forearm too) is
left to its parent's finding. The direction is the body-frame axis along which the
take's bone end is displaced most from the reference's: higher/lower (z), forward/back (x), out
/in (y, away from or toward the midline, for a sided part), or left/right (trunk and head).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motionscope.comparison.differences import (
    BRIDGE_DETOUR_S,
    BRIDGE_S,
    bridged_times,
    carried_angles_deg,
    degrees_between,
    direction_at,
    swung,
)

FINDING_DEG = 5.0
"""A part differing by less than this (degrees) is not told to change."""

_PHRASES = {
    "higher": "higher", "lower": "lower", "forward": "further forward", "back": "further back",
    "out": "further out", "in": "further in", "left": "further to the left", "right": "further to the right",
}


@dataclass(frozen=True)
class Finding:
    """One difference worth saying: at ``time_s`` (take's time, seconds; ``frame`` the take's
    own frame there) ``part``'s ``quantity`` differs by ``value`` (``unit``) in ``direction``;
    ``keyframe`` is the index of the reference keyframe it belongs to (``comparison.timing``),
    ``context`` says where it is from it in words (``4th action state``). ``start_s`` to
    ``end_s`` (the take's own frames ``start_frame`` to ``end_frame``, inclusive) is its
    episode, which holds ``time_s``: for a part, the run of matched pairs around the peak where
    it differs by more than ``FINDING_DEG``; ``None`` for a finding made without one."""

    time_s: float
    frame: int
    part: str
    quantity: str
    value: float
    unit: str
    direction: str
    keyframe: int | None = None
    context: str = ""
    start_s: float | None = None
    end_s: float | None = None
    start_frame: int | None = None
    end_frame: int | None = None

    @property
    def sentence(self) -> str:
        """E.g. ``0:03.2 (4th action state): left forearm 25 deg lower than the instructor's``."""
        place = f" ({self.context})" if self.context else ""
        return (
            f"{clock(self.time_s)}{place}: {self.part} {self.value:.0f} {self.unit} "
            f"{_PHRASES[self.direction]} than the instructor's"
        )

    def as_dict(self) -> dict:
        return {
            "time_s": self.time_s, "frame": self.frame, "part": self.part, "quantity": self.quantity,
            "value": self.value, "unit": self.unit, "direction": self.direction, "keyframe": self.keyframe,
            "text": self.sentence, "start_s": self.start_s, "end_s": self.end_s, "start_frame": self.start_frame,
            "end_frame": self.end_frame,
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


def part_peaks(
    part: str, angle: np.ndarray, shift: np.ndarray, reference: np.ndarray, take: np.ndarray, ref_frames: np.ndarray,
    take_frames: np.ndarray, fps: float, parent: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
    spread: tuple[np.ndarray, np.ndarray] | None = None,
) -> tuple[np.ndarray, list[tuple[int, float, str, tuple[int, int]]]]:
    """``part``'s differences with its episodes bridged, ``(P,)`` degrees, and each episode's
    peak as ``(pair, degrees, direction word, (first, last))``, the last its episode: the pairs
    (inclusive) around the peak where the bridged difference exceeds ``FINDING_DEG``. An episode is bridged over its pairs and
    ``BRIDGE_S`` on either side (``stretches``): where the tolerance of the path took most off,
    at a fast bone's middle, the part may differ by less than ``FINDING_DEG`` on the path.

    ``angle`` ``(P,)`` the part's differences along the path (``differences.angles_deg``) and
    ``shift`` ``(P, 3)`` its displacements (``differences.offsets``), both judged against the
    references' spread if there are several (``spread.Spread.judged_direction``);
    ``reference`` ``(N, 3)`` and ``take`` ``(M, 3)`` its directions; ``ref_frames`` and
    ``take_frames`` ``(P,)`` the path, at ``fps``. ``parent``: the part it hangs from, as its
    ``(P,)`` differences and its two direction tracks; an episode whose peak differs by less
    than ``FINDING_DEG`` once the parent's turn is undone, while the parent differs by more,
    gives no peak (the parent's says it). ``spread``: with several references, the region's
    ``(N, 3)`` centres and ``(N,)`` radii (degrees) for this part; a bridged difference is judged
    against it as the path's are (the excess beyond the radius where that is less).
    """
    angle = angle.copy()
    margin, detour = int(round(BRIDGE_S * fps)), BRIDGE_DETOUR_S * fps
    peaks = []
    for start, stop in stretches(episodes(angle, FINDING_DEG), take_frames, margin):
        pairs = slice(start, stop)
        query = take[take_frames[pairs]]
        at = bridged_times(ref_frames, take_frames, start, stop, detour)
        if at is None:
            values, moved = angle[pairs], shift[pairs]
        else:
            matched = direction_at(reference, at)
            values, moved = degrees_between(matched, query), query - matched
            if spread is not None:
                centre = direction_at(spread[0], at)
                excess = np.maximum(degrees_between(centre, query) - np.interp(at, np.arange(len(spread[1])), spread[1]), 0.0)
                nearer = excess < values
                values, moved = np.where(nearer, excess, values), np.where(nearer[:, None], query - centre, moved)
            angle[pairs] = values
        top = int(np.argmax(values))
        if values[top] <= FINDING_DEG:
            continue
        if parent is not None and parent[0][start + top] > FINDING_DEG:
            _, parent_reference, parent_take = parent
            one = slice(start + top, start + top + 1)
            if at is None:
                carried = carried_angles_deg(reference, take, parent_reference, parent_take, ref_frames[one], take_frames[one])
            else:
                back = swung(query[top : top + 1], parent_take[take_frames[one]], direction_at(parent_reference, at[top : top + 1]))
                carried = degrees_between(matched[top : top + 1], back)
            if carried[0] < FINDING_DEG:
                continue  # it differs because its parent does: the parent's finding says so
        first, stop = next((a, b) for a, b in episodes(values, FINDING_DEG) if a <= top < b)
        peaks.append((start + top, float(values[top]), direction_word(part, moved[top]), (start + first, start + stop - 1)))
    return angle, peaks


def stretches(runs: list[tuple[int, int]], take_frames: np.ndarray, margin: int) -> list[tuple[int, int]]:
    """``[(start, stop), ...]`` the pairs of each run widened by ``margin`` take frames on both
    sides (``take_frames`` ``(P,)``, non-decreasing), those that overlap merged."""
    merged: list[tuple[int, int]] = []
    for start, stop in runs:
        low = int(np.searchsorted(take_frames, take_frames[start] - margin, side="left"))
        high = int(np.searchsorted(take_frames, take_frames[stop - 1] + margin, side="right"))
        if merged and low <= merged[-1][1]:
            merged[-1] = (merged[-1][0], max(high, merged[-1][1]))
        else:
            merged.append((low, high))
    return merged


def clock(time_s: float) -> str:
    """``time_s`` as the findings say a time: minutes and seconds to a tenth, ``0:03.2``, ``1:05.0``."""
    minutes, tenths = divmod(int(round(time_s * 10)), 600)
    return f"{minutes}:{tenths / 10:04.1f}"
