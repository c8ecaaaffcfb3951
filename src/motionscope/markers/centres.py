"""Joint centres from markers, all frames at once, in the recording's units and axes.

* **Pelvis**: the centre is the mean of its four corners (each the mean of its markers); its
  frame has X to the body's left (the left corners' midpoint minus the right's), Z to the
  front (front corners minus back, square to X) and Y up (``Z x X``).
* **Hip centres**: Harrington et al.'s (2007) regression from pelvis width ``PW`` (ASIS to
  ASIS) and depth ``PD`` (mid-ASIS to mid-PSIS), in mm, from the mid-ASIS point in the pelvis
  frame: ``-0.24 PD - 9.9`` forward, ``-0.30 PW - 10.9`` up and ``0.33 PW + 7.3`` to the side
  (Harrington ME, Zavatsky AB, Lawson SEM, Yuan Z, Theologis TN, "Prediction of the hip joint
  centre in adults, children, and patients with cerebral palsy based on magnetic resonance
  imaging", J Biomech 40(3):595-602, 2007). ``PW`` and ``PD`` are the take's medians, so the
  hips are fixed in the pelvis frame.
* **Shoulder centres**: 17% of the acromion-to-acromion distance (the first markers of the two
  shoulders) below the acromion marker,
  along the thorax's up (``neck - back``) (Rab G, Petuskey K, Bagley A, "A method for
  determination of upper extremity kinematics", Gait Posture 15(2):113-119, 2002).
* **Medial offsets** (a marker set file's choice for a single lateral marker at the knee,
  ankle or elbow; the built-in sets use the marker itself): the marker moved by
  a share of ``PW`` towards the proximal joint centre, square to the segment's lateral line
  (``above`` -> the marker), which lies along the segment on its outside.
* **In the thorax**: a joint fixed in the thorax's frame (up: back to neck; left: the right
  to the left shoulder's first marker, square to up; front: left x up), from the neck, in
  shares of the back-to-neck length (a head without head markers).
* **Means**: every other joint is the mean of its markers (a wrist of its two wrist markers).

A joint is missing (NaN) in a frame where any marker it is built from is.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

from motionscope.markers.sets import (
    PELVIS_CORNERS,
    SIDES,
    BelowAcromion,
    Harrington,
    InThorax,
    MarkerSet,
    Mean,
    Medial,
)

ACROMION_DROP = 0.17
"""Shoulder centre below the acromion marker, as a share of the acromion-to-acromion distance (Rab et al. 2002)."""


def unit(vectors: np.ndarray) -> np.ndarray:
    """``(..., 3)`` vectors scaled to length 1 (NaN stays NaN; zero stays zero)."""
    norms = np.linalg.norm(vectors, axis=-1, keepdims=True)
    return vectors / np.where(norms > 0, norms, 1.0)


def pelvis_frame(corners: Mapping[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The pelvis centre ``(F, 3)`` and frame ``(F, 3, 3)`` (columns: left, up, front) from
    its four corners ``(F, 3)`` each."""
    left_front, right_front, left_back, right_back = (corners[c] for c in PELVIS_CORNERS)
    centre = (left_front + right_front + left_back + right_back) / 4
    left = unit(left_front + left_back - right_front - right_back)
    forward = left_front + right_front - left_back - right_back
    front = unit(forward - np.einsum("fa,fa->f", forward, left)[:, None] * left)
    up = np.cross(front, left)
    return centre, np.stack([left, up, front], axis=-1)


def harrington_hips(
    corners: Mapping[str, np.ndarray], frame: np.ndarray, metres_per_unit: float
) -> tuple[dict[str, np.ndarray], float, float]:
    """Hip centres (side -> ``(F, 3)``), and the pelvis width and depth (medians, source
    units) they were made from, by Harrington et al.'s regression (module docstring)."""
    mm = 0.001 / metres_per_unit  # source units per mm
    asis = (corners["left_front"] + corners["right_front"]) / 2
    psis = (corners["left_back"] + corners["right_back"]) / 2
    width = float(np.nanmedian(np.linalg.norm(corners["left_front"] - corners["right_front"], axis=-1)))
    depth = float(np.nanmedian(np.linalg.norm(asis - psis, axis=-1)))
    pw, pd = width / mm, depth / mm
    hips = {}
    for side, sign in (("left", 1.0), ("right", -1.0)):
        local = np.array([sign * (0.33 * pw + 7.3), -0.30 * pw - 10.9, -0.24 * pd - 9.9]) * mm  # left, up, front
        hips[side] = asis + frame @ local
    return hips, width, depth


def below_acromion(acromion: np.ndarray, other: np.ndarray, thorax_up: np.ndarray) -> np.ndarray:
    """``(F, 3)`` shoulder centre ``ACROMION_DROP`` of the acromion distance below ``acromion``."""
    span = np.linalg.norm(acromion - other, axis=-1, keepdims=True)
    return acromion - ACROMION_DROP * span * unit(thorax_up)


def medial(lateral: np.ndarray, above: np.ndarray, proximal: np.ndarray, distance: float) -> np.ndarray:
    """``(F, 3)`` the ``lateral`` marker moved ``distance`` towards ``proximal`` (the joint
    centre above), square to the lateral line from ``above`` to ``lateral``."""
    along = unit(lateral - above)
    inward = proximal - lateral
    inward = inward - np.einsum("fa,fa->f", inward, along)[:, None] * along
    return lateral + distance * unit(inward)


def in_thorax(neck: np.ndarray, back: np.ndarray, left: np.ndarray, right: np.ndarray, offset: InThorax) -> np.ndarray:
    """``(F, 3)`` the point ``offset`` gives from ``neck`` in the thorax's frame, from the
    thorax centre ``back`` and the ``left`` and ``right`` shoulders' markers (``(F, 3)`` each)."""
    thorax = neck - back
    up = unit(thorax)
    across = left - right
    across = unit(across - np.einsum("fa,fa->f", across, up)[:, None] * up)
    length = np.linalg.norm(thorax, axis=-1, keepdims=True)
    return neck + length * (offset.up * up + offset.front * np.cross(across, up))


PROXIMAL = {"elbow": "shoulder", "knee": "hip", "ankle": "knee"}
"""The joint a medial offset moves towards."""
ORDER = ("back", "neck", "head") + tuple(
    f"{side}_{part}" for part in ("shoulder", "elbow", "wrist", "hand_tip", "hip", "knee", "ankle", "toe") for side in SIDES
)
"""Joints in an order in which each construction finds what it builds on."""


def joint_centres(
    markers: MarkerSet, trajectory: Callable[[str], np.ndarray], metres_per_unit: float
) -> tuple[dict[str, np.ndarray], np.ndarray, list[str]]:
    """Every joint of ``markers`` that it builds (``(F, 3)`` each, key ``waist`` for the pelvis
    centre), the pelvis frame ``(F, 3, 3)``, and notes on how the centres were made.

    ``trajectory(name)`` gives a marker's ``(F, 3)`` positions (NaN where missing).
    """
    corners = {c: np.mean([trajectory(m) for m in markers.pelvis[c]], axis=0) for c in PELVIS_CORNERS}
    centre, frame = pelvis_frame(corners)
    hips, width, depth = harrington_hips(corners, frame, metres_per_unit)
    mm = 0.001 / metres_per_unit
    notes = [f"pelvis width {width / mm:.0f} mm, depth {depth / mm:.0f} mm (medians over the take)"]
    joints: dict[str, np.ndarray] = {"waist": centre}
    for joint in ORDER:
        construction = markers.joints.get(joint)
        if isinstance(construction, Mean):
            joints[joint] = np.mean([trajectory(m) for m in construction.markers], axis=0)
        elif isinstance(construction, Harrington):
            joints[joint] = hips[joint.split("_")[0]]
        elif isinstance(construction, BelowAcromion):
            other = markers.markers_of(("right" if joint.startswith("left") else "left") + "_shoulder")[0]
            joints[joint] = below_acromion(trajectory(construction.marker), trajectory(other),
                                           joints["neck"] - joints["back"])
        elif isinstance(construction, Medial):
            side, part = joint.split("_", 1)
            joints[joint] = medial(trajectory(construction.lateral), trajectory(construction.above),
                                   joints[f"{side}_{PROXIMAL[part]}"], construction.share * width)
        elif isinstance(construction, InThorax):
            left, right = (trajectory(markers.markers_of(f"{side}_shoulder")[0]) for side in SIDES)
            joints[joint] = in_thorax(joints["neck"], joints["back"], left, right, construction)
            notes.append(f"{joint}: no marker of it, placed in the thorax's frame from the neck, {construction.up:g} up and "
                         f"{construction.front:g} to the front of the back-to-neck length")
    if any(isinstance(markers.joints.get(f"{s}_hip"), Harrington) for s in SIDES):
        notes.append("hip centres: Harrington et al. (2007) regression from the pelvis width and depth")
    return joints, frame, notes
