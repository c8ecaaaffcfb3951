"""The canonical frame (right-handed, Z up, metres): deciding a source's up axis and length
unit from the body itself, and converting to it.

* Up axis: the direction from the ankles to the head in the mean pose, snapped to the nearest
  of the six axis directions.
* Units: the body's standing height read in each unit in turn, ``cm, m, mm, asf, in``; the
  first that gives 1.0 to 2.4 m wins, else the one nearest 1.7 m.
* Standing height is measured from segment lengths, so a take spent leaning (a sprint, a
  stooped walk, a bow) does not shrink it: head to the hips' midpoint (95th percentile over
  frames, the spine at its straightest) + thigh + shank + the ankle's height above the sole
  (medians) + the head above its joint. A head with no end site above it (Bandai's) is taken
  to sit at ``HEAD_JOINT_SHARE`` of the stature, the base of the skull (Drillis and Contini's
  proportions put the chin at 0.870 of stature and the eyes at 0.936).
"""

from __future__ import annotations

import warnings

import numpy as np

from motionscope.errors import MotionscopeWarning, OptionError, RoleError
from motionscope.motion import Decided
from motionscope.quantiles import median, quantile
from motionscope.roles import Roles
from motionscope.skeleton import Skeleton

UP_AXES = ("+X", "-X", "+Y", "-Y", "+Z", "-Z")

# Source -> canonical rotations (det +1) that take each up direction to +Z.
_TO_Z_UP = {
    "+X": np.array([[0.0, 1, 0], [0, 0, 1], [1, 0, 0]]),
    "-X": np.array([[0.0, 1, 0], [0, 0, -1], [-1, 0, 0]]),
    "+Y": np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]]),
    "-Y": np.array([[1.0, 0, 0], [0, 0, 1], [0, -1, 0]]),
    "+Z": np.eye(3),
    "-Z": np.array([[1.0, 0, 0], [0, -1, 0], [0, 0, -1]]),
}

METRES_PER_UNIT = {
    "cm": 0.01,
    "m": 1.0,
    "mm": 0.001,
    "asf": 0.0254 / 0.45,  # CMU's ASF length unit (0.45 of a value per inch), kept by CMU BVH
    "in": 0.0254,
}
PLAUSIBLE_HEIGHT_M = (1.0, 2.4)
TYPICAL_HEIGHT_M = 1.7
HEAD_JOINT_SHARE = 0.88
HEAD_TOP_MIN_SHARE = 0.025  # a head end site shorter than this share of the body is no crown


def parse_up_axis(text: str) -> str:
    """``"y"``, ``"+Y"``, ``"-z"`` ... -> one of ``UP_AXES``; ValueError otherwise."""
    axis = text.strip().upper()
    axis = axis if axis[:1] in "+-" else "+" + axis
    if axis not in UP_AXES:
        raise OptionError(f"up axis '{text}' is not one of {', '.join(UP_AXES)}")
    return axis


def parse_units(text: str | float) -> tuple[str, float]:
    """A unit name (``cm``, ``m``, ``mm``, ``in``, ``asf``) or metres per unit -> (name, m/unit)."""
    if isinstance(text, (int, float)):
        metres = float(text)
    elif text.strip().lower() in METRES_PER_UNIT:
        name = text.strip().lower()
        return name, METRES_PER_UNIT[name]
    else:
        try:
            metres = float(text)
        except ValueError:
            raise OptionError(
                f"units '{text}' is neither one of {', '.join(METRES_PER_UNIT)} nor metres per unit"
            ) from None
    if not 0 < metres < np.inf:
        raise OptionError(f"units must be a positive finite number of metres per unit, got {text}")
    return f"{metres:g} m", metres


def to_z_up(up_axis: str) -> np.ndarray:
    """The ``(3, 3)`` rotation from a source with ``up_axis`` up to the canonical Z-up frame."""
    return _TO_Z_UP[up_axis]


def infer_up_axis(positions: np.ndarray, roles: Roles) -> Decided[str]:
    """The source's up axis from ``(F, J, 3)`` source-frame positions: ankles to head."""
    try:
        head = positions[:, roles.index("head")]
        ankles = positions[:, [roles.index("left_ankle"), roles.index("right_ankle")]].mean(axis=1)
    except RoleError as missing:
        return Decided("+Y", "default", f"BVH's usual Y up: no {missing.role} role to infer from")
    direction = (head - ankles).mean(axis=0)
    axis = int(np.argmax(np.abs(direction)))
    sign = "+" if direction[axis] > 0 else "-"
    share = abs(direction[axis]) / (np.linalg.norm(direction) or 1.0)
    name = f"{sign}{'XYZ'[axis]}"
    return Decided(name, "inferred", f"head above ankles along {name} in the mean pose ({share:.0%} of that vector)")


def standing_height(positions: np.ndarray, skeleton: Skeleton, roles: Roles, up_axis: str) -> float:
    """Standing height in source units, from ``(F, J, 3)`` source-frame positions.

    Without head, hip, knee and ankle roles: the body's extent along the up axis (95th
    percentile over frames).
    """
    up = positions @ to_z_up(up_axis)[2]
    try:
        head = roles.index("head")
        legs = [[roles.index(f"{side}_{part}") for part in ("hip", "knee", "ankle")] for side in ("left", "right")]
    except RoleError:
        return quantile(up.max(axis=1) - up.min(axis=1), 0.95)

    def distance(a, b) -> np.ndarray:
        return np.linalg.norm(a - b, axis=-1)

    hips = positions[:, [legs[0][0], legs[1][0]]].mean(axis=1)
    trunk = quantile(distance(positions[:, head], hips), 0.95)
    leg = np.mean([
        median(distance(positions[:, hip], positions[:, knee]))
        + median(distance(positions[:, knee], positions[:, ankle]))
        for hip, knee, ankle in legs
    ])
    sole = np.mean([
        median(up[:, ankle] - up[:, _descendants(skeleton, ankle)].min(axis=1)) for _, _, ankle in legs
    ])
    height = trunk + leg + sole
    above = _descendants(skeleton, head)[1:]
    crown = quantile(distance(positions[:, above], positions[:, [head]]).max(axis=1), 0.95) if above else 0.0
    if crown < HEAD_TOP_MIN_SHARE * height:
        return float(height / HEAD_JOINT_SHARE)
    return float(height + crown)


def _descendants(skeleton: Skeleton, joint: int) -> list[int]:
    """``joint`` and all its descendants, ``joint`` first."""
    return [joint] + [j for j in range(skeleton.n_joints) if joint in skeleton.ancestors(j)]


class UnitsWarning(MotionscopeWarning):
    """A length unit the user gave makes the body an implausible human height."""


def warn_if_implausible(height: float, name: str, metres_per_unit: float) -> None:
    """Warn (``UnitsWarning``) when ``height`` source units in the given unit fall outside
    ``PLAUSIBLE_HEIGHT_M``, saying which unit the body itself suggests and the height it gives."""
    low, high = PLAUSIBLE_HEIGHT_M
    metres = height * metres_per_unit
    if low <= metres <= high:
        return
    inferred = infer_units(height).value
    warnings.warn(
        UnitsWarning(
            f"units '{name}' make the body {metres:.3g} m tall, outside the plausible {low:.1f}-{high:.1f} m; "
            f"inferred from the body instead: '{inferred}', which gives "
            f"{height * METRES_PER_UNIT[inferred]:.2f} m"
        ),
        stacklevel=4,
    )


def infer_units(height: float) -> Decided[str]:
    """The length unit that makes a body ``height`` source units tall a plausible human."""
    low, high = PLAUSIBLE_HEIGHT_M
    for name, metres in METRES_PER_UNIT.items():
        if low <= height * metres <= high:
            return Decided(name, "inferred", f"standing height {height:.4g} {name} = {height * metres:.2f} m")
    name = min(METRES_PER_UNIT, key=lambda u: abs(np.log(max(height, 1e-12) * METRES_PER_UNIT[u] / TYPICAL_HEIGHT_M)))
    return Decided(
        name, "inferred",
        f"no unit gives a human height ({height:.4g} source units); nearest to {TYPICAL_HEIGHT_M} m: {name}",
    )
