"""Timing: the reference's keyframes matched in the take, the learner's lag at each, and the
spans where the learner falls behind or gets ahead (docs/compare.md, "Timing").

The reference's keyframes (``motionscope.keyframes``, method ``robust``: its static and action
states) are the landmarks of its movement. Each is matched along the warping path to a take
frame, the middle of the take frames paired with it, and its **lag** is the take's time of that
frame minus the reference's time of the keyframe (seconds; both clocks start at each take's
first frame, as when both are recorded from the start of the same music): positive when the
learner is late. A take delayed by 0.5 s is 0.5 s late at every keyframe; one played 1.25x
slower is ``0.25 t`` late at a keyframe at reference time ``t``.

A **timing finding** is a span in which the lag moves one way by more than ``LATE_S``. The
lags at the landmarks, in order (the common start, 0 there by definition; each keyframe; the
reference's end, at the first take frame paired with its last frame), are cut into the legs of
a zigzag: a leg goes on while the lag does not turn back by more than ``LATE_S``, so a slow
drift (a take slower throughout) is one finding, not many small ones; a leg is cut where the
lag holds steady for ``PLATEAU_S`` when both sides are findings. A leg's ends are pulled in to
the points where its lag last stands at its start (within ``STEADY_S``) and first reaches its
end; its value is the change of lag between them. Pose and timing findings rank together, each over its own
threshold (``ranked``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from motionscope.comparison.align import Alignment
from motionscope.comparison.findings import FINDING_DEG, Finding, clock
from motionscope.keyframes import extract_keyframes
from motionscope.motion import Motion

LATE_S = 0.15
"""A lag that changes by more than this (seconds) over a span is a timing finding."""
STEADY_S = 0.05
"""A lag changing by at most this (s, about 1.5 frames at 30 fps) from a leg's end is not part
of the change: the leg's span is pulled in past it."""
PLATEAU_S = 1.0
"""A lag steady (within ``STEADY_S``) for this long (s, reference time) within a leg cuts it in
two, when both sides are timing findings: a learner who is 0.5 s late, keeps that for a while
and then falls 0.5 s further behind gets two findings, one 1 s drift does not."""
NEAR_S = 0.2
"""A pose finding within this (s, reference time) of its nearest keyframe is said to be at it;
farther, how long before or after it."""
VERTICAL_SHARE = 0.1
"""A segment is "on the way up" ("down") when a hand or the waist rises (falls) by at least this
share of the reference's height over it, and ``VERTICAL_NET`` of its vertical range."""
VERTICAL_NET = 0.67
"""The share of its vertical range over a segment that a rise or fall must be, so that a hand that
goes up and comes back down within it is not "on the way up"."""
VERTICAL_ROLES = ("left_wrist", "right_wrist", "waist")


@dataclass(frozen=True)
class KeyframeMatch:
    """A reference keyframe and the take frame matched with it.

    Attributes:
        index: its place among the reference's keyframes (0-based).
        kind: ``static`` or ``action``.
        label: e.g. ``4th action state`` (counted among its kind).
        reference_frame, reference_time_s: the reference's frame and time of it.
        take_frame, take_time_s: the take's own frame and time matched with it.
        lag_s: ``take_time_s - reference_time_s`` (positive: the learner is late).
        parts: reported part -> its angular difference at the matched pair, degrees.
        pair: the matched pair's index along the alignment (not in the JSON).
    """

    index: int
    kind: str
    label: str
    reference_frame: int
    reference_time_s: float
    take_frame: int
    take_time_s: float
    lag_s: float
    parts: dict[str, float]
    pair: int

    def as_dict(self) -> dict:
        fields = dataclasses.asdict(self)
        del fields["pair"]
        return fields


@dataclass(frozen=True)
class TimingFinding(Finding):
    """A span (take's time ``time_s`` to ``end_time_s``; its own frames ``frame`` to
    ``end_frame``) in which the learner's lag changes by ``value`` seconds (``direction``
    ``late``: it grows; ``early``: it shrinks), reaching ``lag_s`` at its end, at keyframe
    ``keyframe`` (``None``: the reference's end); ``segment`` says which part of the movement
    it is, in words. Its episode (``start_s`` to ``end_s``) is that span."""

    end_time_s: float = 0.0
    lag_s: float = 0.0
    segment: str = ""

    @property
    def sentence(self) -> str:
        """E.g. ``0:05.0-0:06.1: 0.3 s late on the way down``; when the learner was not on time
        at the span's start, the change and the lag reached: ``0.3 s later ..., 0.8 s late in all``."""
        span = f"{clock(self.time_s)}-{clock(self.end_time_s)}"
        before = self.lag_s - (self.value if self.direction == "late" else -self.value)
        if abs(before) < LATE_S:
            return f"{span}: {self.value:.1f} s {self.direction} {self.segment}"
        change = "later" if self.direction == "late" else "earlier"
        reached = "back on time" if abs(self.lag_s) < LATE_S else f"{abs(self.lag_s):.1f} s {'late' if self.lag_s > 0 else 'early'} in all"
        return f"{span}: {self.value:.1f} s {change} {self.segment}, {reached}"

    def as_dict(self) -> dict:
        return {**super().as_dict(), "end_time_s": self.end_time_s, "lag_s": self.lag_s}


def ordinal(number: int) -> str:
    """``1st``, ``2nd``, ``3rd``, ``4th``, ..., ``11th``, ``12th``, ``13th``, ``21st``."""
    suffix = "th" if 10 <= number % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(number % 10, "th")
    return f"{number}{suffix}"


def matched_keyframes(reference: Motion, path: Alignment, take_fps: float) -> list[KeyframeMatch]:
    """The reference's static and action states (``robust``), each with the take frame matched
    with it along ``path`` (frames at the reference's rate): the middle of those paired with it;
    ``parts`` empty (``with_differences`` fills it). A keyframe the path leaves out (beside the
    take's missing frames: ``gaps``) is left out."""
    fps = float(reference.fps)
    found = extract_keyframes(reference, "robust")
    counts: dict[str, int] = {}
    matches: list[KeyframeMatch] = []
    for frame, kind in zip(found.frames.tolist(), found.kinds):
        first, stop = np.searchsorted(path.reference, [frame, frame + 1])
        if first == stop:  # a frame the path leaves out, beside the take's missing frames (gaps)
            continue
        counts[kind] = counts.get(kind, 0) + 1
        index = len(matches)
        pair = int((first + stop - 1) // 2)
        take_time_s = float(path.take[pair] / fps)
        matches.append(KeyframeMatch(
            index=index, kind=kind, label=f"{ordinal(counts[kind])} {kind} state",
            reference_frame=int(frame), reference_time_s=frame / fps,
            take_frame=int(round(take_time_s * take_fps)), take_time_s=take_time_s,
            lag_s=take_time_s - frame / fps,
            parts={}, pair=pair,
        ))
    return matches


def with_differences(matches: list[KeyframeMatch], differences_deg: dict[str, np.ndarray]) -> list[KeyframeMatch]:
    """``matches`` with each part's difference at its pair; ``differences_deg``: part -> ``(P,)``
    degrees at each pair of the alignment."""
    return [
        dataclasses.replace(match, parts={name: float(values[match.pair]) for name, values in differences_deg.items()})
        for match in matches
    ]


def at_keyframe(finding: Finding, reference_frame: int, matches: list[KeyframeMatch], fps: float) -> Finding:
    """``finding`` (at the pair matched with reference frame ``reference_frame``) with the
    nearest reference keyframe: ``4th action state``, or ``0.8 s after the 1st static state``
    when farther than ``NEAR_S`` from every keyframe (reference time)."""
    if not matches:
        return finding
    times = np.array([match.reference_time_s for match in matches])
    offset = reference_frame / fps - times
    nearest = matches[int(np.argmin(np.abs(offset)))]
    gap = float(offset[nearest.index])
    place = nearest.label if abs(gap) <= NEAR_S else f"{abs(gap):.1f} s {'after' if gap > 0 else 'before'} the {nearest.label}"
    return dataclasses.replace(finding, keyframe=nearest.index, context=place)


def timing_findings(matches: list[KeyframeMatch], path: Alignment, reference: Motion, take_fps: float) -> list[TimingFinding]:
    """The spans in which the lag changes by more than ``LATE_S`` (module docstring), over the
    landmarks: the common start (lag 0), each keyframe in turn, and the reference's end (its
    last frame, at the first take frame paired with it: when the learner got there)."""
    fps = float(reference.fps)
    end_take_s = float(path.take[np.searchsorted(path.reference, path.reference[-1])] / fps)
    end_s = float(path.reference[-1] / fps)
    marks = [_Landmark(0, 0.0, 0.0, "start", None), *(_Landmark(m.reference_frame, m.reference_time_s, m.take_time_s, m.label, m.index)
                                                     for m in matches)]
    if not matches or matches[-1].reference_frame < path.reference[-1]:
        marks.append(_Landmark(int(path.reference[-1]), end_s, end_take_s, "end", None))
    lags = np.array([mark.take_time_s - mark.reference_time_s for mark in marks])
    times = np.array([mark.reference_time_s for mark in marks])
    found = []
    for start, end in (piece for leg in _legs(lags, LATE_S) for piece in _split_at_plateaus(lags, times, *leg)):
        start, end = _steady_ends(lags, start, end)
        change = float(lags[end] - lags[start])
        if abs(change) <= LATE_S:
            continue
        first, last = marks[start], marks[end]
        found.append(TimingFinding(
            time_s=first.take_time_s, frame=int(round(first.take_time_s * take_fps)), part="whole body", quantity="timing",
            value=abs(change), unit="s", direction="late" if change > 0 else "early", keyframe=last.index,
            end_time_s=last.take_time_s, end_frame=int(round(last.take_time_s * take_fps)), lag_s=float(lags[end]),
            start_s=first.take_time_s, end_s=last.take_time_s, start_frame=int(round(first.take_time_s * take_fps)),
            segment=_segment_words(reference, first, last, consecutive=end == start + 1),
        ))
    return found


@dataclass(frozen=True)
class _Landmark:
    """A moment of the reference whose lag is known: a keyframe (``index``), or its start or end."""

    reference_frame: int
    reference_time_s: float
    take_time_s: float
    label: str
    index: int | None


def timing_line(matches: list[KeyframeMatch]) -> str:
    """The lags in one line for the command's output: ``lag at the reference's 15 keyframes:
    -0.1 to 0.5 s (positive: later than the instructor)`` (one keyframe: its lag)."""
    if not matches:
        return "the reference has no keyframes: its timing is judged at its start and end only"
    lags = [match.lag_s for match in matches]
    spread = f"{lags[0]:.1f} s" if len(lags) == 1 else f"{min(lags):.1f} to {max(lags):.1f} s"
    return f"lag at the reference's {len(lags)} keyframe{'s' if len(lags) > 1 else ''}: {spread} (positive: later than the instructor)"


def ranked(findings: list[Finding], limit: int) -> list[Finding]:
    """The ``limit`` largest findings, pose and timing together, each measured in its own
    threshold (``FINDING_DEG``, ``LATE_S``): a 0.3 s lag ranks with a 10 deg difference."""
    def size(finding: Finding) -> float:
        return finding.value / (LATE_S if finding.quantity == "timing" else FINDING_DEG)

    return sorted(findings, key=lambda finding: -size(finding))[:limit]


def _legs(values: np.ndarray, turn: float) -> list[tuple[int, int]]:
    """The legs of the zigzag over ``values``: ``[(start, end), ...]`` indices of its turning
    points, each leg moving one way without turning back by more than ``turn``, the first one
    from the lowest or highest value before the values first move by more than ``turn``, the
    last one ending at its extreme. Values that never move by more than ``turn``: no legs."""
    legs: list[tuple[int, int]] = []
    pivot, extreme, direction = 0, 0, 0
    high = low = 0  # before the first leg: the extremes so far
    for k in range(1, len(values)):
        if direction == 0:
            high = k if values[k] > values[high] else high
            low = k if values[k] < values[low] else low
            if values[k] - values[low] > turn:
                pivot, extreme, direction = low, k, 1
            elif values[high] - values[k] > turn:
                pivot, extreme, direction = high, k, -1
        elif direction * (values[k] - values[extreme]) >= 0:
            extreme = k
        elif direction * (values[extreme] - values[k]) > turn:
            legs.append((pivot, extreme))
            pivot, extreme, direction = extreme, k, -direction
    if direction:
        legs.append((pivot, extreme))
    return legs


def _split_at_plateaus(values: np.ndarray, times: np.ndarray, start: int, end: int) -> list[tuple[int, int]]:
    """The leg ``(start, end)`` cut at its plateaus, where ``values`` stay within ``STEADY_S``
    for ``PLATEAU_S`` of ``times`` or longer, as long as both sides change by more than
    ``LATE_S`` (longest plateau first): a learner late, then on the beat for a while, then later
    again, hears of both spans."""
    plateaus = []
    for first in range(start, end):
        last, low, high = first, values[first], values[first]
        while last < end and max(high, values[last + 1]) - min(low, values[last + 1]) <= STEADY_S:
            last += 1
            low, high = min(low, values[last]), max(high, values[last])
        if times[last] - times[first] >= PLATEAU_S:
            plateaus.append((first, last))
    for first, last in sorted(plateaus, key=lambda plateau: times[plateau[0]] - times[plateau[1]]):
        if min(abs(values[first] - values[start]), abs(values[end] - values[last])) > LATE_S:
            return _split_at_plateaus(values, times, start, first) + _split_at_plateaus(values, times, last, end)
    return [(start, end)]


def _steady_ends(values: np.ndarray, start: int, end: int) -> tuple[int, int]:
    """``(start, end)`` pulled in: the first point within ``STEADY_S`` of ``values[end]``, and
    the last point before it still within ``STEADY_S`` of ``values[start]`` (a lag that wobbles
    by a frame before it changes does not stretch the span back to the wobble)."""
    sign = 1.0 if values[end] >= values[start] else -1.0
    inner = np.arange(start, end + 1)
    right = inner[sign * (values[end] - values[inner]) <= STEADY_S]
    last = int(right[0]) if len(right) else end
    before = inner[:max(last - start, 1)]
    first = int(before[sign * (values[before] - values[start]) <= STEADY_S][-1])
    return first, max(last, first + 1)


def _segment_words(reference: Motion, first: _Landmark, last: _Landmark, consecutive: bool) -> str:
    """Which part of the reference's movement runs from landmark ``first`` to ``last``. Between
    consecutive ones: ``on the way up`` / ``on the way down`` when a hand or the waist rises or
    falls over it by ``VERTICAL_SHARE`` of the reference's height (``VERTICAL_NET`` of its range
    there); otherwise which landmarks: ``before the 1st static state``, ``after the 4th action
    state``, ``from the start to the 3rd action state``, ``from the 2nd action state to the 4th
    static state``, ``over the whole take``."""
    best = 0.0
    for role in VERTICAL_ROLES if consecutive else ():
        if role not in reference.roles:
            continue
        height = reference.position(role)[first.reference_frame:last.reference_frame + 1, 2]
        net = float(height[-1] - height[0])
        if net == 0.0:  # held still (np.ptp would be 0): no way up or down
            continue
        if min(abs(net) / reference.height_m / VERTICAL_SHARE, abs(net) / np.ptp(height) / VERTICAL_NET) >= 1 and abs(net) > abs(best):
            best = net
    if best:
        return "on the way up" if best > 0 else "on the way down"
    if first.index is None and last.index is None:
        return "over the whole take"
    if consecutive and first.index is None:
        return f"before the {last.label}"
    if consecutive and last.index is None:
        return f"after the {first.label}"
    return f"from the {first.label} to the {last.label}"
