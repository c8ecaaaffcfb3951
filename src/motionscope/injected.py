"""Copies of real takes with a known error put in: one bone turned, the whole take played
slower or faster, still time before it, or replayed faster and slower in spans (``retimed``)
(issue 10's measure 1 and the timing measures, ``docs/compare.md``).

``with_bone_turned`` turns the joint that plays a role so that its bone (to the next role)
swings toward a body-frame direction (``TOWARD``) by up to a given angle, in a sin^2 bump over
a span of time: the change is written into the joint's own rotation channels (in the BVH layout,
``io.bvh.bvh_layout``, so that ASF joints with fewer degrees of freedom take it too) and the take
is assembled anew, so every bone below the joint turns with it and no other moves.
``bone_displacement`` is the truth a comparison's direction is checked against, from the
positions alone; ``known_error`` keeps a copy with its truth, ``warped`` plays it slower or
faster after still time, and ``judged`` says whether a comparison's top finding is right.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from motionscope.assemble import assemble
from motionscope.comparison.findings import direction_word
from motionscope.comparison.parts import PARTS
from motionscope.comparison.result import Comparison
from motionscope.errors import OptionError
from motionscope.features.facing import facing_heading
from motionscope.io.bvh import bvh_layout
from motionscope.motion import Decided, Motion
from motionscope.raw import RawMotion
from motionscope.transform import turned_about_vertical

TOWARD = {
    "lower": (0.0, 0.0, -1.0), "higher": (0.0, 0.0, 1.0), "forward": (1.0, 0.0, 0.0), "back": (-1.0, 0.0, 0.0),
    "out": (0.0, 1.0, 0.0), "in": (0.0, -1.0, 0.0),
}
"""Direction word (as the findings say it) -> body-frame unit vector (x front, y left, z up); ``out`` and ``in`` are
for a left-side bone and mirrored (y negated) for a right-side one."""
PARALLEL_SINE = 1e-6
"""A bone within this (sine of the angle) of the direction it is to swing toward cannot be
turned toward it: the turn's axis is not defined."""


def toward_in_world(motion: Motion, toward: str, side: str) -> np.ndarray:
    """``(F, 3)`` the body-frame direction ``toward`` (a ``TOWARD`` word; ``side`` ``left`` or
    ``right`` for ``out``/``in``) in the canonical frame of each of ``motion``'s frames."""
    if toward not in TOWARD:
        raise OptionError(f"toward '{toward}': expected {', '.join(TOWARD)}")
    body = np.array(TOWARD[toward]) * (-1.0 if side == "right" and toward in ("out", "in") else 1.0)
    return turned_about_vertical(np.tile(body, (motion.n_frames, 1, 1)), facing_heading(motion))[:, 0]


def bump(times: np.ndarray, middle_s: float, span_s: float) -> np.ndarray:
    """``(F,)`` 0 to 1 and back over ``span_s`` seconds centred on ``middle_s``: sin^2 of the
    phase, 0 outside the span, 1 at its middle."""
    phase = np.clip((times - middle_s) / span_s + 0.5, 0.0, 1.0)
    return np.sin(np.pi * phase) ** 2


def with_bone_turned(
    motion: Motion, role: str, child_role: str, degrees: float, middle_s: float, span_s: float = 0.7,
    toward: str = "lower",
) -> Motion:
    """``motion`` with the joint playing ``role`` turned so that its bone (to ``child_role``)
    swings toward ``toward`` (a ``TOWARD`` word, for the bone's side) by ``degrees`` times
    ``bump(times, middle_s, span_s)``, about the axis across the bone and that direction.

    The result has the BVH layout (three rotation channels per joint) and the same up axis,
    units and roles as ``motion``. Raises ``OptionError`` for an unknown ``toward`` or a bone
    pointing along it while it is to turn.
    """
    skeleton, values = bvh_layout(motion.skeleton, motion.channel_values)
    values = values.copy()
    joint = motion.roles.index(role)
    bone = motion.position(child_role) - motion.position(role)
    bone /= np.linalg.norm(bone, axis=1, keepdims=True)
    side = role.split("_")[0]
    axis = np.cross(bone, toward_in_world(motion, toward, side))  # turning about it by +angle: toward
    length = np.linalg.norm(axis, axis=1, keepdims=True)
    angle = np.radians(degrees) * bump(motion.times, middle_s, span_s)
    if np.any((length[:, 0] < PARALLEL_SINE) & (angle > 0)):
        raise OptionError(f"the bone {role} -> {child_role} points {toward} while it is to turn {toward}")
    axis /= np.where(length > 0, length, 1.0)
    local_axis = np.einsum("fji,fj->fi", motion.orientation(role), axis)  # in the joint's own axes
    order = skeleton.rotation_orders[joint].upper()
    columns = np.array([skeleton.channel_column(joint, f"{a}rotation") for a in order], dtype=np.intp)
    local = Rotation.from_euler(order, values[:, columns], degrees=True)
    values[:, columns] = (local * Rotation.from_rotvec(local_axis * angle[:, None])).as_euler(order, degrees=True)
    source = motion.source
    raw = RawMotion(skeleton, values, Decided(motion.fps, "given"), source.path, source.format, source.units,
                    source.metres_per_unit)
    return assemble(raw, up=source.up_axis.value, units=source.metres_per_unit, roles=dict(motion.roles))


def bone_displacement(original: Motion, changed: Motion, role: str, child_role: str, frame: int) -> np.ndarray:
    """``(3,)`` the unit bone ``role -> child_role`` of ``changed`` minus that of ``original`` at
    ``frame``, each in its own body frame (x front, y left, z up), from the positions."""

    def body_bone(motion: Motion) -> np.ndarray:
        bone = motion.position(child_role)[frame] - motion.position(role)[frame]
        heading = facing_heading(motion)[frame : frame + 1]
        return turned_about_vertical(bone[None, None, :], -heading)[0, 0] / np.linalg.norm(bone)

    return body_bone(changed) - body_bone(original)


def played_slower(motion: Motion, factor: float) -> Motion:
    """The same frames at ``fps / factor``: the take time-warped, ``factor`` times as long
    (1.25: 1.25x slower; 0.8: 1.25x faster)."""
    fps = motion.fps / factor
    source = dataclasses.replace(motion.source, fps=Decided(fps, "given", f"played {factor:g}x as long"))
    return dataclasses.replace(motion, fps=fps, source=source)


def delayed(motion: Motion, seconds: float) -> Motion:
    """The take with its first frame held ``seconds`` longer (rounded to whole frames) before it."""
    held = int(round(seconds * motion.fps))
    return dataclasses.replace(
        motion,
        positions=np.concatenate([np.repeat(motion.positions[:1], held, axis=0), motion.positions]),
        channel_values=np.concatenate([np.repeat(motion.channel_values[:1], held, axis=0), motion.channel_values]),
    )


def retimed(motion: Motion, take_knots: list[float], reference_knots: list[float]) -> Motion:
    """``motion`` replayed on a new clock: at the take's time ``take_knots[k]`` it is where it was
    at ``reference_knots[k]`` (piecewise linear between the knots, at its own speed after the
    last); positions and channels interpolated linearly, at the same frame rate."""
    times = np.arange(motion.n_frames) / motion.fps
    end = take_knots[-1] + times[-1] - reference_knots[-1]
    new_times = np.interp(np.arange(int(end * motion.fps) + 1) / motion.fps, [*take_knots, end], [*reference_knots, times[-1]])

    def at(values: np.ndarray) -> np.ndarray:
        flat = values.reshape(len(values), -1)
        return np.column_stack([np.interp(new_times, times, flat[:, k]) for k in range(flat.shape[1])]).reshape(
            (len(new_times), *values.shape[1:]))

    return dataclasses.replace(motion, positions=at(motion.positions), channel_values=at(motion.channel_values))


@dataclass(frozen=True, eq=False)
class KnownError:
    """A copy of a take with one bone turned, and the truth a comparison with the original
    should find.

    Attributes:
        motion: the changed copy.
        part: the turned bone's part (``comparison.parts.PARTS``).
        degrees: how far it is turned at the middle of the change.
        middle_s: the middle of the change, in the copy's time (seconds).
        span_s: the change's length in the copy's time (seconds).
        toward: the direction it was turned toward (a ``TOWARD`` word).
        direction: the direction word of the displacement the positions show at the middle
            (``comparison.findings.direction_word`` of ``displacement``).
        displacement: ``(3,)`` that displacement (``bone_displacement``, unit bones).
    """

    motion: Motion
    part: str
    degrees: float
    middle_s: float
    span_s: float
    toward: str
    direction: str
    displacement: np.ndarray


def known_error(motion: Motion, part: str, degrees: float, middle_s: float, span_s: float, toward: str) -> KnownError:
    """``motion`` with ``part``'s bone turned toward ``toward`` by up to ``degrees`` over
    ``span_s`` seconds centred on ``middle_s`` (``with_bone_turned``), and its truth."""
    role, child_role = PARTS[part]
    changed = with_bone_turned(motion, role, child_role, degrees, middle_s, span_s, toward)
    frame = int(round(middle_s * motion.fps))
    moved = bone_displacement(motion, changed, role, child_role, frame)
    return KnownError(changed, part, degrees, middle_s, span_s, toward, direction_word(part, moved), moved)


def warped(error: KnownError, factor: float, delay_s: float) -> KnownError:
    """The copy played ``factor`` times as long (``played_slower``) after ``delay_s`` seconds
    of its first frame held (``delayed``, whole frames), its truth's times moved with it."""
    slower = played_slower(error.motion, factor)
    held = delayed(slower, delay_s)
    shift_s = (held.n_frames - slower.n_frames) / slower.fps
    return dataclasses.replace(
        error, motion=held, middle_s=shift_s + error.middle_s * factor, span_s=error.span_s * factor
    )


TIME_S = 0.2
"""Issue 10's goal: the top finding within this many seconds of the middle of the change."""
SIZE_SHARE, SIZE_DEG = 0.2, 3.0
"""Issue 10's goal: the top finding's size within this share of the change's, or this many degrees."""


def judged(error: KnownError, result: Comparison) -> dict[str, bool]:
    """Whether the top pose finding of ``result`` (the original compared with ``error.motion``)
    names the part, is at the right time, has the right size and direction (issue 10's goals);
    all false without one. A warped or delayed copy's timing findings are judged apart
    (``benchmarks/bench_compare_timing.py``)."""
    if not result.pose_findings:
        return dict.fromkeys(("part", "time", "size", "direction"), False)
    top = result.pose_findings[0]
    return {
        "part": top.part == error.part,
        "time": abs(top.time_s - error.middle_s) <= TIME_S,
        "size": abs(top.value - error.degrees) <= max(SIZE_SHARE * error.degrees, SIZE_DEG),
        "direction": top.direction == error.direction,
    }
