"""Body roles: which joint is the waist, the back, each wrist, ... resolved by names *and* by
the hierarchy, and overridable by the user.

Names find the ends of the limbs (the wrist is the first joint of an arm named hand or wrist,
the ankle the first of a leg named foot or ankle); the hierarchy finds the rest: the elbow is
the nearest ancestor of the wrist at another place, the shoulder the next one, the waist is
where both legs branch off and the back where both arms do. So a ``LeftShoulder`` that is the
clavicle (CMU) and one that is the shoulder itself (``LeftCollar`` then ``LeftShoulder``) both
come out right.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterator, Mapping

import numpy as np

from motionscope.errors import RoleError
from motionscope.skeleton import Skeleton

SIDES = ("left", "right")
LIMB_ROLES = ("shoulder", "elbow", "wrist", "hip", "knee", "ankle")
OPTIONAL_LIMB_ROLES = ("clavicle", "hand_tip", "toe")
TRUNK_ROLES = ("waist", "back", "neck", "head")
REQUIRED_ROLES = TRUNK_ROLES + tuple(f"{s}_{r}" for s in SIDES for r in LIMB_ROLES)
OPTIONAL_ROLES = tuple(f"{s}_{r}" for s in SIDES for r in OPTIONAL_LIMB_ROLES)
ROLE_NAMES = REQUIRED_ROLES + OPTIONAL_ROLES

# CMU ASF bones carry their side as a bare prefix letter: "lhumerus", "rfemur".
_ASF_BONES = ("humerus", "radius", "wrist", "hand", "fingers", "thumb", "clavicle",
              "femur", "tibia", "foot", "toes", "hipjoint")
_DIGITS = {"thumb", "index", "middle", "ring", "pinky", "finger", "fingers", "end", "top", "tip", "site"}
_KEYWORDS = {
    "wrist": {"hand", "wrist"},
    "ankle": {"foot", "ankle"},
    "head": {"head"},
    "neck": {"neck"},
    "toe": {"toe", "toes", "toebase"},
    "shoulder": {"shoulder", "arm", "humerus", "upperarm"},
    "elbow": {"elbow", "forearm", "lowerarm", "radius"},
    "hip": {"hip", "upleg", "upperleg", "thigh", "femur"},
    "knee": {"knee", "leg", "lowerleg", "shin", "tibia"},
    "clavicle": {"collar", "clavicle", "shoulder"},
    "hand_tip": {"hand", "finger", "end", "tip"},
    "waist": {"hips", "pelvis", "root", "waist"},
    "back": {"chest", "spine", "thorax", "back"},
}


def name_tokens(name: str) -> tuple[str | None, list[str]]:
    """A joint name's side (``"left"``, ``"right"`` or None) and its lower-case word tokens.

    ``mixamorig:LeftForeArm`` -> ("left", ["fore", "arm"]), ``UpperArm_L`` -> ("left",
    ["upper", "arm"]), ``lhumerus`` -> ("left", ["humerus"]).
    """
    base = name.rsplit(":", 1)[-1]
    words = [w.lower() for w in re.findall(r"[A-Z]+(?![a-z])|[A-Z]?[a-z]+|\d+", base)]
    side = None
    for marker, which in (("left", "left"), ("right", "right")):
        if marker in words:
            side = which
            words.remove(marker)
    if side is None and len(words) > 1 and words[0] in ("l", "r"):
        side, words = ("left" if words[0] == "l" else "right"), words[1:]
    elif side is None and len(words) > 1 and words[-1] in ("l", "r"):
        side, words = ("left" if words[-1] == "l" else "right"), words[:-1]
    elif side is None and len(words) == 1 and words[0][1:] in _ASF_BONES and words[0][0] in "lr":
        side, words = ("left" if words[0][0] == "l" else "right"), [words[0][1:]]
    joined = "".join(words)
    return side, words + ([joined] if len(words) > 1 else [])


class Roles(Mapping[str, str]):
    """Role name -> joint name, with how each was decided (``"inferred"`` or ``"given"``).

    Looking up a role that is not resolved raises ``RoleError`` naming the role, the joints it
    could be and how to set it.
    """

    def __init__(
        self,
        skeleton: Skeleton,
        assigned: Mapping[str, int],
        given: set[str],
        source: str | None = None,
    ) -> None:
        self._names = skeleton.names
        self._assigned = dict(assigned)
        self._given = set(given)
        self._skeleton = skeleton
        self._source = source or "this motion"

    def __getitem__(self, role: str) -> str:
        return self._names[self.index(role)]

    def __iter__(self) -> Iterator[str]:
        return (r for r in ROLE_NAMES if r in self._assigned)

    def __len__(self) -> int:
        return len(self._assigned)

    def __contains__(self, role: object) -> bool:
        return role in self._assigned

    def index(self, role: str) -> int:
        """The joint index playing ``role``."""
        if role in self._assigned:
            return self._assigned[role]
        if role not in ROLE_NAMES:
            raise RoleError(role, f"unknown role '{role}'; the roles are: {', '.join(ROLE_NAMES)}")
        could_be = ", ".join(candidates(self._skeleton, role)) or "none of its joints"
        raise RoleError(
            role,
            f"role '{role}' is not resolved in {self._source}; it could be: {could_be}. "
            f"Name it with roles={{'{role}': JOINT}} or --roles FILE.",
        )

    def how(self, role: str) -> str:
        """``"given"`` if the user named it, else ``"inferred"``."""
        self.index(role)
        return "given" if role in self._given else "inferred"

    def as_dict(self) -> dict[str, str]:
        return {role: self[role] for role in self}


def candidates(skeleton: Skeleton, role: str) -> list[str]:
    """Joints whose names fit ``role`` (side first if the role has one)."""
    side, _, part = role.partition("_") if role.split("_")[0] in SIDES else (None, "", role)
    keywords = _KEYWORDS.get(part, set())
    fits = []
    for index, name in enumerate(skeleton.names):
        if skeleton.end_sites[index]:
            continue
        joint_side, words = name_tokens(name)
        if keywords & set(words) and (side is None or joint_side in (side, None)):
            fits.append(name)
    return fits


def _rest_positions(skeleton: Skeleton) -> np.ndarray:
    positions = np.zeros((skeleton.n_joints, 3))
    for joint in range(1, skeleton.n_joints):
        positions[joint] = positions[skeleton.parents[joint]] + skeleton.offsets[joint]
    return positions


def _lowest_common_ancestor(skeleton: Skeleton, a: int, b: int) -> int:
    above_a = [a] + skeleton.ancestors(a)
    above_b = set([b] + skeleton.ancestors(b))
    return next(j for j in above_a if j in above_b)


def check_role_names(overrides: Mapping[str, str]) -> None:
    """Refuse an override (role -> joint name) whose role is none of ``ROLE_NAMES``, whatever
    the skeleton.

    Raises:
        RoleError: naming the role, the closest role names and every role.
    """
    for role in overrides:
        if role not in ROLE_NAMES:
            close = difflib.get_close_matches(role, ROLE_NAMES, n=3)
            hint = f" (did you mean {', '.join(close)}?)" if close else ""
            raise RoleError(role, f"unknown role '{role}'{hint}; the roles are: {', '.join(ROLE_NAMES)}")


def resolve_roles(
    skeleton: Skeleton, overrides: Mapping[str, str] | None = None, source: str | None = None
) -> Roles:
    """Resolve every role that the skeleton allows; ``overrides`` (role -> joint name) win."""
    overrides = dict(overrides or {})
    check_role_names(overrides)
    assigned: dict[str, int] = {}
    for role, joint_name in overrides.items():
        if joint_name not in skeleton.names:
            close = difflib.get_close_matches(joint_name, skeleton.names, n=3)
            hint = f"; similar: {', '.join(close)}" if close else ""
            lacking = source or "the skeleton"
            raise RoleError(role, f"role '{role}' names joint '{joint_name}', which {lacking} lacks{hint}")
        assigned[role] = skeleton.names.index(joint_name)

    rest = _rest_positions(skeleton)
    scale = float(np.ptp(rest, axis=0).max()) or 1.0
    tokens = [name_tokens(n) for n in skeleton.names]

    def distinct_ancestor(joint: int) -> int | None:
        """The nearest ancestor at another place than ``joint`` in the rest pose."""
        for ancestor in skeleton.ancestors(joint):
            if np.linalg.norm(rest[joint] - rest[ancestor]) > 1e-6 * scale:
                return ancestor
        return None

    def first_named(part: str, side: str | None, within: int | None = None) -> int | None:
        """The most proximal non-end-site joint named like ``part`` on ``side``."""
        named = [
            joint for joint, (joint_side, words) in enumerate(tokens)
            if not skeleton.end_sites[joint] and joint_side == side
            and _KEYWORDS[part] & set(words) and not _DIGITS & set(words)
            and (within is None or within in skeleton.ancestors(joint))
        ]
        return min(named, key=lambda j: len(skeleton.ancestors(j)), default=None)

    def put(role: str, joint: int | None) -> None:
        if role not in assigned and joint is not None:
            assigned[role] = joint

    for side in SIDES:
        put(f"{side}_wrist", first_named("wrist", side))
        put(f"{side}_ankle", first_named("ankle", side))
        for distal, proximal in (("wrist", "elbow"), ("elbow", "shoulder"), ("ankle", "knee"), ("knee", "hip")):
            if f"{side}_{distal}" in assigned:
                put(f"{side}_{proximal}", distinct_ancestor(assigned[f"{side}_{distal}"]))
    if "left_hip" in assigned and "right_hip" in assigned:
        put("waist", _lowest_common_ancestor(skeleton, assigned["left_hip"], assigned["right_hip"]))
    if "left_shoulder" in assigned and "right_shoulder" in assigned:
        put("back", _lowest_common_ancestor(skeleton, assigned["left_shoulder"], assigned["right_shoulder"]))
    if "back" in assigned:
        put("head", first_named("head", None, within=assigned["back"]))
    if "back" in assigned and "head" in assigned:
        path = [assigned["head"]] + skeleton.ancestors(assigned["head"])
        between = path[: path.index(assigned["back"])][::-1] if assigned["back"] in path else []
        necks = [j for j in between if "neck" in tokens[j][1]]
        put("neck", necks[0] if necks else (between[0] if between else None))
    for side in SIDES:
        shoulder = assigned.get(f"{side}_shoulder")
        back = assigned.get("back")
        if shoulder is not None and back is not None:
            clavicle = distinct_ancestor(shoulder)
            if clavicle is not None and back in skeleton.ancestors(clavicle):
                put(f"{side}_clavicle", clavicle)
        if f"{side}_ankle" in assigned:
            put(f"{side}_toe", first_named("toe", side, within=assigned[f"{side}_ankle"]))
        if f"{side}_wrist" in assigned:
            put(f"{side}_hand_tip", _farthest_leaf(skeleton, rest, assigned[f"{side}_wrist"], scale))
    return Roles(skeleton, assigned, set(overrides), source)


def _farthest_leaf(skeleton: Skeleton, rest: np.ndarray, joint: int, scale: float) -> int | None:
    """The descendant leaf farthest from ``joint`` in the rest pose, if any is apart from it."""
    leaves = [
        j for j in range(skeleton.n_joints)
        if joint in skeleton.ancestors(j) and not skeleton.children(j)
    ]
    if not leaves:
        return None
    far = max(leaves, key=lambda j: np.linalg.norm(rest[j] - rest[joint]))
    return far if np.linalg.norm(rest[far] - rest[joint]) > 1e-6 * scale else None
