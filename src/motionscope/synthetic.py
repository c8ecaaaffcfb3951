"""Synthetic takes whose keyframes are known by construction, to test keyframe methods.

The demo's body (``motionscope.demo.skeleton``) stands still but for its shoulders; one
shoulder's channels (Zrotation, Xrotation, Yrotation, degrees, from the T rest pose) are
scripted phase by phase: holds, moves and circling, and the other arm hangs or mirrors it.
The true static states are the holds' middles, the true action states the moves' middles
(their peak speed); a circling arm keeps every bone angle to the trunk constant while it moves,
the case that fools bone-angle rules.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy.spatial.transform import Rotation

from motionscope.assemble import assemble
from motionscope.demo import HIPS_STANDING_CM, JOINT_CHANNELS, skeleton
from motionscope.motion import Decided, Motion
from motionscope.raw import RawMotion
from motionscope.skeleton import POSITION_CHANNELS

ARMS_DOWN = np.array([-85.0, 0.0, 0.0])
"""The left shoulder's channels with the arm at the side (the demo's rest pose)."""
ARMS_OUT = np.array([0.0, 0.0, 0.0])
"""The left arm out to the side: a T."""
CONE_DEG = 60.0
"""The circling arm's angle from the vertical trunk."""
CIRCLE_TURNS, CIRCLE_S = 2, 3.0

Channels = Callable[[np.ndarray], np.ndarray]
"""Maps ``(n,)`` t in [0, 1) to ``(n, 3)`` shoulder channels, degrees."""


@dataclass(frozen=True)
class Phase:
    """``seconds`` of one shoulder's motion along ``channels``; ``kind`` is ``hold``, ``move``
    (its peak is its middle) or ``circle``."""

    kind: Literal["hold", "move", "circle"]
    seconds: float
    channels: Channels


def held(pose: np.ndarray, seconds: float) -> Phase:
    return Phase("hold", seconds, lambda t: np.tile(pose, (len(t), 1)))


def minimum_jerk(t: np.ndarray) -> np.ndarray:
    """The smooth 0-to-1 profile of a reaching movement; fastest at t = 1/2."""
    return t**3 * (10 - 15 * t + 6 * t**2)


def moved(start: np.ndarray, end: np.ndarray, seconds: float, profile=minimum_jerk) -> Phase:
    """From ``start`` to ``end`` channels along ``profile`` (``lambda t: t``: constant speed)."""
    return Phase("move", seconds, lambda t: start + profile(t)[:, None] * (end - start))


def cone_channels(turns: np.ndarray) -> np.ndarray:
    """``(n, 3)`` channels of the left arm ``CONE_DEG`` from the vertical trunk (lowered from
    the T by ``90 - CONE_DEG``), turned ``(n,)`` ``turns`` about the vertical."""
    about_vertical = np.column_stack((360.0 * turns, np.full(len(turns), CONE_DEG - 90.0)))
    return Rotation.from_euler("YZ", about_vertical, degrees=True).as_euler("ZXY", degrees=True)


CONE_START = cone_channels(np.zeros(1))[0]


def circled(turns: float, seconds: float) -> Phase:
    """Round the cone ``turns`` times at constant speed."""
    return Phase("circle", seconds, lambda t: cone_channels(turns * t))


def mirrored(channels: np.ndarray) -> np.ndarray:
    """The right shoulder's channels for the mirror image of the left's (as in ``demo.py``)."""
    return channels * np.array([-1.0, 1.0, -1.0])


@dataclass(frozen=True)
class Synthetic:
    """A generated take and its truth: ``static`` and ``action`` frames, ``spans`` (kind,
    start, stop) of every phase, ``circling`` the (start, stop) frames of the cone, if any."""

    name: str
    motion: Motion
    static: np.ndarray
    action: np.ndarray
    spans: tuple[tuple[str, int, int], ...] = ()
    circling: tuple[int, int] | None = None


def standing_body(fps: float, left_arm: np.ndarray, right_arm: np.ndarray) -> Motion:
    """The demo's body standing, its shoulders turned by ``(F, 3)`` channels each (the right's
    as written: use ``mirrored`` for the mirror image of a left-arm script)."""
    body = skeleton()
    values = np.zeros((len(left_arm), body.n_channels))
    for axis, value in zip(POSITION_CHANNELS, HIPS_STANDING_CM):
        values[:, body.channel_column(0, axis)] = value
    for joint, channels in (("LeftArm", left_arm), ("RightArm", right_arm)):
        for column, name in enumerate(JOINT_CHANNELS):
            values[:, body.channel_column(body.index(joint), name)] = channels[:, column]
    return assemble(RawMotion(body, values, Decided(float(fps), "given", "synthetic"), None, "synthetic"))


def middle(kind: str, start: int, stop: int) -> int:
    """A hold's middle frame (as the demo's ``Hold.frame``); a move's frame at t = 1/2."""
    return (start + stop - (kind == "hold")) // 2


def scripted(name: str, fps: float, phases: list[Phase], arm: Literal["left", "right", "both"] = "both") -> Synthetic:
    """The take of one shoulder's ``phases`` on the ``left`` or ``right`` arm (the other arm
    hanging) or on ``both`` (the right mirroring the left)."""
    rows, spans, start = [], [], 0
    for phase in phases:
        n = round(phase.seconds * fps)
        rows.append(phase.channels(np.arange(n) / n))
        spans.append((phase.kind, start, start + n))
        start += n
    script = np.concatenate(rows)
    hanging = np.tile(ARMS_DOWN, (len(script), 1))
    left, right = {"both": (script, script), "left": (script, hanging), "right": (hanging, script)}[arm]
    truth = {
        kind: np.array([middle(k, a, b) for k, a, b in spans if k == kind], dtype=int) for kind in ("hold", "move")
    }
    circling = next(((a, b) for k, a, b in spans if k == "circle"), None)
    motion = standing_body(fps, left, mirrored(right))
    return Synthetic(name, motion, truth["hold"], truth["move"], tuple(spans), circling)


def cone_take(fps: float, arm: Literal["left", "right"]) -> Synthetic:
    """One arm raised into the cone, circling ``CIRCLE_TURNS`` times in ``CIRCLE_S``, lowered;
    holds between."""
    return scripted(f"cone, {arm} arm", fps, [
        held(ARMS_DOWN, 1.0), moved(ARMS_DOWN, CONE_START, 1.0), held(CONE_START, 0.6),
        circled(CIRCLE_TURNS, CIRCLE_S), held(CONE_START, 0.6), moved(CONE_START, ARMS_DOWN, 1.0),
        held(ARMS_DOWN, 1.0),
    ], arm)


def constant_speed_take(fps: float) -> Synthetic:
    """Both arms from the sides to a T at constant angular speed (85 deg in 2 s), held before
    and after: the action state is the move's middle, where no speed peak marks it."""
    return scripted("constant speed", fps, [
        held(ARMS_DOWN, 1.0), moved(ARMS_DOWN, ARMS_OUT, 2.0, profile=lambda t: t), held(ARMS_OUT, 1.0),
    ])
