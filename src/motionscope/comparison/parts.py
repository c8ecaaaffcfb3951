"""Body parts compared, and their directions in the body frame.

Each part is a bone between two body roles (``motionscope.roles``), so skeletons with
different joint sets (CMU, Bandai, HDM05) compare through the roles, not joint names. The body
frame is the facing-normalized one (Hirao & Saitoh, sec. 2.2): x the body's front, y its left,
z up. A part's feature is its unit bone vector there, ``(F, 3)``; the two *reaches* are the
back-to-hand vectors divided by the arm length (``motionscope.features.symmetry.arm_length``),
so that people of different sizes compare.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from motionscope.errors import OptionError
from motionscope.features.facing import facing_heading
from motionscope.features.symmetry import arm_length
from motionscope.motion import Motion
from motionscope.transform import turned_about_vertical

PARTS: dict[str, tuple[str, str]] = {
    "trunk": ("waist", "back"),
    "head": ("neck", "head"),
    "left upper arm": ("left_shoulder", "left_elbow"),
    "left forearm": ("left_elbow", "left_wrist"),
    "left hand": ("left_wrist", "left_hand_tip"),
    "right upper arm": ("right_shoulder", "right_elbow"),
    "right forearm": ("right_elbow", "right_wrist"),
    "right hand": ("right_wrist", "right_hand_tip"),
    "left thigh": ("left_hip", "left_knee"),
    "left shank": ("left_knee", "left_ankle"),
    "left foot": ("left_ankle", "left_toe"),
    "right thigh": ("right_hip", "right_knee"),
    "right shank": ("right_knee", "right_ankle"),
    "right foot": ("right_ankle", "right_toe"),
}
"""Part name -> (proximal role, distal role): the bone whose direction is compared. The hands
and feet need the optional roles ``hand_tip`` and ``toe``; a take without them leaves them out."""

ARM_PARTS = ("upper arm", "forearm", "hand")
LEG_PARTS = ("thigh", "shank", "foot")

PARENTS: dict[str, str] = {
    "left forearm": "left upper arm", "right forearm": "right upper arm",
    "left shank": "left thigh", "right shank": "right thigh",
    "left hand": "left forearm", "right hand": "right forearm",
    "left foot": "left shank", "right foot": "right shank",
}
"""Part -> the part it hangs from (its proximal role is the other's distal one): turning the
parent at its joint turns this part too."""

REACHES: dict[str, tuple[str, str]] = {
    "left hand reach": ("back", "left_wrist"),
    "right hand reach": ("back", "right_wrist"),
}
"""Reach name -> (from role, to role): a back-to-hand vector, in arm lengths."""

GROUPS: dict[str, tuple[str, ...]] = {
    "arms": tuple(p for p in PARTS if p.split(maxsplit=1)[-1] in ARM_PARTS),
    "legs": tuple(p for p in PARTS if p.split(maxsplit=1)[-1] in LEG_PARTS),
    "all": tuple(PARTS),
}
"""``--parts`` choices: which parts are reported (alignment always uses all of them)."""


def reported_parts(parts: str | Sequence[str], option: str = "parts", groups_only: bool = False) -> tuple[str, ...]:
    """The part names ``parts`` names: a group of ``GROUPS`` (``"arms"``, ``"legs"``,
    ``"all"``), or a sequence of names of ``PARTS`` (``["right thigh", "right shank"]``: the
    parts an instructor says the exercise is judged on), in ``PARTS``' order. The one check of
    a parts choice, for the Python API (``option="parts"``) and ``compare --parts``
    (``option="--parts"``).

    Raises:
        OptionError: an unknown group or part name, no part, or part names where
            ``groups_only`` (``compare --repetitions``, which searches with a group); the
            message starts with ``option`` and what it was given, then lists the choices.
    """
    if isinstance(parts, str) and parts in GROUPS:
        return GROUPS[parts]
    names = () if isinstance(parts, str) else tuple(parts)
    unknown = [name for name in names if name not in PARTS]
    if names and not unknown and not groups_only:
        return tuple(name for name in PARTS if name in names)
    *others, last = GROUPS
    expected = f"expected {', '.join(others)} or {last}"
    if not groups_only:
        expected += f", or part names ({', '.join(PARTS)})" + (f"; not a part: {', '.join(map(repr, unknown))}" if unknown else "")
        expected += f"; one part goes in a sequence: [{parts!r}]" if isinstance(parts, str) and parts in PARTS else ""
    given = parts if isinstance(parts, str) else ",".join(names) or "none"
    raise OptionError(f"{option} {given}: {expected}")


SIDE_OF = {name: name.split()[0] for name in (*PARTS, *REACHES) if name.split()[0] in ("left", "right")}


@dataclass(frozen=True, eq=False)
class BodyFeatures:
    """One take's features in the body frame.

    Attributes:
        directions: part name -> ``(F, 3)`` unit bone vector (x front, y left, z up).
        reaches: reach name -> ``(F, 3)`` back-to-hand vector in arm lengths.
        arm_length_m: the arm length the reaches are divided by, metres.
        heading: ``(F,)`` the heading the facing normalization removed, radians, unwrapped
            (counter-clockwise seen from above: growing while the body turns left).
        travel: ``(F, 3)`` the waist's velocity in the body frame, arm lengths per second.
        fps: frames per second of the rows.
        missing: parts left out because a role they need is not resolved.
    """

    directions: dict[str, np.ndarray]
    reaches: dict[str, np.ndarray]
    arm_length_m: float
    heading: np.ndarray
    travel: np.ndarray
    fps: float
    missing: tuple[str, ...]

    @property
    def n_frames(self) -> int:
        return len(next(iter(self.directions.values())))

    def mirrored(self) -> BodyFeatures:
        """Left and right swapped: a left part becomes the right one with y negated, and a turn
        to the left one to the right. The reaches keep their order (left, right), which the
        stacked features of the alignment rely on (``run._stacked``)."""
        flip = np.array([1.0, -1.0, 1.0])

        def swapped(name: str) -> str:
            side = SIDE_OF.get(name)
            return name if side is None else name.replace(side, "right" if side == "left" else "left", 1)

        reaches = {swapped(n): v * flip for n, v in self.reaches.items()}
        return BodyFeatures(
            directions={swapped(n): v * flip for n, v in self.directions.items()},
            reaches={n: reaches[n] for n in REACHES if n in reaches},
            arm_length_m=self.arm_length_m,
            heading=-self.heading,
            travel=self.travel * flip,
            fps=self.fps,
            missing=tuple(swapped(n) for n in self.missing),
        )

    def resampled(self, fps: float) -> BodyFeatures:
        """The rows at ``fps`` over the same duration (linear in time; directions renormalized)."""
        if fps == self.fps:
            return self
        times = np.arange(self.n_frames) / self.fps
        new_times = np.arange(int(np.floor(times[-1] * fps + 1e-9)) + 1) / fps

        def at(values: np.ndarray) -> np.ndarray:
            return np.column_stack([np.interp(new_times, times, values[:, k]) for k in range(3)])

        directions = {n: at(v) for n, v in self.directions.items()}
        directions = {n: v / np.linalg.norm(v, axis=1, keepdims=True) for n, v in directions.items()}
        heading = np.interp(new_times, times, self.heading)
        reaches = {n: at(v) for n, v in self.reaches.items()}
        return BodyFeatures(directions, reaches, self.arm_length_m, heading, at(self.travel), fps, self.missing)


def body_features(motion: Motion) -> BodyFeatures:
    """The directions of every part whose roles ``motion`` has, and both reaches (if it has arms)."""
    heading = facing_heading(motion)

    def in_body(vectors: np.ndarray) -> np.ndarray:
        return turned_about_vertical(vectors[:, None, :], -heading)[:, 0]

    directions, missing = {}, []
    for name, (proximal, distal) in PARTS.items():
        if proximal not in motion.roles or distal not in motion.roles:
            missing.append(name)
            continue
        bone = in_body(motion.position(distal) - motion.position(proximal))
        length = np.linalg.norm(bone, axis=1, keepdims=True)
        directions[name] = bone / np.where(length > 0, length, 1.0)
    arm = arm_length(motion)
    reaches = {
        name: in_body(motion.position(to) - motion.position(start)) / arm for name, (start, to) in REACHES.items()
    }
    travel = in_body(np.gradient(motion.position("waist"), axis=0) * motion.fps) / arm if motion.n_frames > 1 else np.zeros((1, 3))
    return BodyFeatures(directions, reaches, arm, heading, travel, float(motion.fps), tuple(missing))
