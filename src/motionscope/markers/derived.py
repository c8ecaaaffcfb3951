"""The skeleton derived from joint centres, with six channels on every joint, so that forward
kinematics gives back the joint centres exactly and the orientations are those of the body's
segments.

Joints, parents first (``BONES``): ``Hips`` (the pelvis centre, the root), ``Spine`` (the
thorax centre), ``Neck`` (the top of the thorax), ``Head``; per side ``Collar`` (at the top of
the thorax), ``Shoulder``, ``Elbow``, ``Wrist``, ``HandTip``; ``Hip``, ``Knee``, ``Ankle``,
``Toe``. Joints the marker set does not build (a hand tip, a toe) are left out; every leaf
gets an end site (``<joint>_end``), as BVH wants one: of zero length, but for the head's, the
crown, ``HEAD_CROWN_SHARE`` of the neck-to-head length above the head centre (so the standing
height reaches the top of the head).

Orientations (each joint's frame, columns = its local axes, in the source's axes):

* ``Hips``: the pelvis frame from the four pelvis corners (X left, Y up, Z front).
* A joint with a *main child* (the next joint along its limb or the spine) is turned from its
  parent's frame by the smallest rotation taking the child's rest direction (``BONES``: ``+Y``
  up the spine and neck, ``+X``/``-X`` out along the left/right arm, ``-Y`` down the legs, ``+Z``
  forward along the foot: a T pose) to the child's actual direction. So every main child sits
  on its rest direction in its parent's frame at every frame, with the frame's twist about the
  bone the least that does it (no second landmark is needed by any feature; the pelvis is the
  one segment whose twist matters, for the body front, and it has its own frame).
* A joint without one (the head, a hand tip or a toe; a wrist without a hand marker) keeps its
  parent's frame, so a hand without a hand marker points along the forearm.

Channels: ``Xposition Yposition Zposition Zrotation Xrotation Yrotation`` on every joint: the
joint's centre in its parent's frame (source units) and its rotation from its parent's frame
(degrees, intrinsic Z then X then Y, BVH's convention). Rest offsets are each joint's median
translation over the take (for a main child: its rest direction times its median bone length),
so the rest pose is a T pose with the take's bone lengths, as other BVH tools expect.
"""

from __future__ import annotations

import numpy as np

from motionscope.skeleton import POSITION_CHANNELS, Skeleton

CHANNELS = POSITION_CHANNELS + ("Zrotation", "Xrotation", "Yrotation")
UP, DOWN, FORWARD = (0.0, 1.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, 1.0)
HEAD_CROWN_SHARE = 0.47
"""The crown above the head markers' centre, as a share of the length from the top of the
thorax (C7 and the clavicle notch) to that centre: Drillis and Contini's proportions put the
eyes, about the head markers' height, at 0.936 of stature and C7 at about 0.80, so the crown
is 0.064 / 0.136 of that length above them."""

BONES: tuple[tuple[str, str | None, str, tuple[float, float, float] | None], ...] = (
    ("Hips", None, "waist", None),
    ("Spine", "Hips", "back", None),
    ("Neck", "Spine", "neck", UP),
    ("Head", "Neck", "head", UP),
    *(
        bone
        for side, out in (("left", 1.0), ("right", -1.0))
        for name in [side.capitalize()]
        for bone in (
            (f"{name}Collar", "Spine", "neck", None),
            (f"{name}Shoulder", f"{name}Collar", f"{side}_shoulder", (out, 0.0, 0.0)),
            (f"{name}Elbow", f"{name}Shoulder", f"{side}_elbow", (out, 0.0, 0.0)),
            (f"{name}Wrist", f"{name}Elbow", f"{side}_wrist", (out, 0.0, 0.0)),
            (f"{name}HandTip", f"{name}Wrist", f"{side}_hand_tip", (out, 0.0, 0.0)),
        )
    ),
    *(
        bone
        for side in ("left", "right")
        for name in [side.capitalize()]
        for bone in (
            (f"{name}Hip", "Hips", f"{side}_hip", None),
            (f"{name}Knee", f"{name}Hip", f"{side}_knee", DOWN),
            (f"{name}Ankle", f"{name}Knee", f"{side}_ankle", DOWN),
            (f"{name}Toe", f"{name}Ankle", f"{side}_toe", FORWARD),
        )
    ),
)
"""(joint, parent, joint centre, rest direction from the parent if it is the parent's main child)."""


def swing(rest: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """``(F, 3, 3)`` the smallest rotations taking unit ``rest`` ``(3,)`` to unit
    ``directions`` ``(F, 3)`` (Rodrigues); half a turn about an axis square to ``rest`` where
    they are opposite."""
    axis = np.cross(rest, directions)
    cosine = directions @ rest
    cross = np.zeros((len(directions), 3, 3))
    cross[:, 0, 1], cross[:, 0, 2], cross[:, 1, 2] = -axis[:, 2], axis[:, 1], -axis[:, 0]
    cross -= cross.transpose(0, 2, 1)
    opposite = cosine < -1 + 1e-9
    scale = 1.0 / np.where(opposite, 1.0, 1.0 + cosine)
    rotation = np.eye(3) + cross + (cross @ cross) * scale[:, None, None]
    if opposite.any():
        square = np.cross(rest, [1.0, 0, 0] if abs(rest[0]) < 0.9 else [0, 1.0, 0])
        square /= np.linalg.norm(square)
        rotation[opposite] = 2 * np.outer(square, square) - np.eye(3)
    return rotation


def derived_skeleton(centres: dict[str, np.ndarray], pelvis: np.ndarray) -> tuple[Skeleton, np.ndarray]:
    """The skeleton (``BONES`` for which ``centres`` has a joint, end sites added) and its
    ``(F, C)`` channel values from joint centres (key -> ``(F, 3)``, source units) and the
    pelvis frame ``(F, 3, 3)``; NaN where a joint, its parent or its main child is missing."""
    bones = [bone for bone in BONES if bone[2] in centres]
    names = [bone[0] for bone in bones]
    parent_of = [-1 if parent is None else names.index(parent) for _, parent, _, _ in bones]
    main_child = {parent_of[j]: j for j, bone in enumerate(bones) if bone[3] is not None}
    n_frames = len(pelvis)
    frames = np.empty((len(bones), n_frames, 3, 3))
    local = np.empty_like(frames)
    translations = np.empty((len(bones), n_frames, 3))
    frames[0], local[0], translations[0] = pelvis, pelvis, centres["waist"]
    for joint in range(1, len(bones)):
        parent = frames[parent_of[joint]]
        translations[joint] = np.einsum("fba,fb->fa", parent, centres[bones[joint][2]] - centres[bones[parent_of[joint]][2]])
        if joint in main_child:
            child = main_child[joint]
            bone = centres[bones[child][2]] - centres[bones[joint][2]]
            length = np.linalg.norm(bone, axis=-1, keepdims=True)
            direction = np.einsum("fba,fb->fa", parent, bone / np.where(length > 0, length, 1.0))
            local[joint] = swing(np.asarray(bones[child][3]), direction)
        else:
            local[joint] = np.eye(3)
        frames[joint] = parent @ local[joint]
    offsets = _rest_offsets(bones, translations)
    values = np.concatenate([np.concatenate([translations[j], _euler(local[j])], axis=1) for j in range(len(bones))], axis=1)
    leaves = [j for j in range(len(bones)) if j not in parent_of]
    skeleton = Skeleton(
        names=tuple(names) + tuple(f"{names[j]}_end" for j in leaves),
        parents=np.array(parent_of + leaves),
        offsets=np.concatenate([offsets, [_end_offset(names[j], translations[j]) for j in leaves]]),
        channels=tuple([CHANNELS] * len(bones) + [()] * len(leaves)),
        end_sites=np.array([False] * len(bones) + [True] * len(leaves)),
    )
    return _depth_first(skeleton, values)


def _depth_first(skeleton: Skeleton, values: np.ndarray) -> tuple[Skeleton, np.ndarray]:
    """The same skeleton and ``(F, C)`` values with the joints in depth-first order (BVH's, so
    a written file lists them in the same order)."""
    order: list[int] = []
    pending = [0]
    while pending:
        joint = pending.pop()
        order.append(joint)
        pending.extend(reversed(skeleton.children(joint)))
    new_index = {old: new for new, old in enumerate(order)}
    columns = np.concatenate([
        np.arange(start, start + len(skeleton.channels[j])) for j in order
        for start in [int(skeleton.channel_starts[j])]
    ])
    reordered = Skeleton(
        names=tuple(skeleton.names[j] for j in order),
        parents=np.array([-1 if skeleton.parents[j] < 0 else new_index[int(skeleton.parents[j])] for j in order]),
        offsets=skeleton.offsets[order],
        channels=tuple(skeleton.channels[j] for j in order),
        end_sites=skeleton.end_sites[order],
    )
    return reordered, values[:, columns]


def _rest_offsets(bones, translations: np.ndarray) -> np.ndarray:
    """``(J, 3)`` each joint's median translation from its parent; a main child's along its
    rest direction, its median length; the root's zero."""
    offsets = np.zeros((len(bones), 3))
    for joint in range(1, len(bones)):
        rest = bones[joint][3]
        if rest is None:
            offsets[joint] = np.nanmedian(translations[joint], axis=0)
        else:
            offsets[joint] = np.asarray(rest) * np.nanmedian(np.linalg.norm(translations[joint], axis=-1))
    return offsets


def _end_offset(joint: str, translations: np.ndarray) -> np.ndarray:
    """``(3,)`` the end site's offset from leaf ``joint`` (its translations ``(F, 3)`` from its
    parent): the crown for the head, zero for the others."""
    if joint != "Head":
        return np.zeros(3)
    return np.asarray(UP) * HEAD_CROWN_SHARE * np.nanmedian(np.linalg.norm(translations, axis=-1))


def _euler(rotations: np.ndarray) -> np.ndarray:
    """``(F, 3)`` ZXY Euler angles (degrees) of ``(F, 3, 3)`` rotations ``R = Rz(a) Rx(b)
    Ry(c)``, NaN where they are: ``b = atan2(R21, hypot(R01, R11))``, ``a = atan2(-R01, R11)``,
    ``c = atan2(-R20, R22)``; at gimbal lock (``cos b = 0``) ``c = 0`` and
    ``a = atan2(R10, R00)``, which compose the same rotation."""
    r = rotations
    cos_b = np.hypot(r[:, 0, 1], r[:, 1, 1])
    locked = cos_b < 1e-12
    a = np.where(locked, np.arctan2(r[:, 1, 0], r[:, 0, 0]), np.arctan2(-r[:, 0, 1], r[:, 1, 1]))
    b = np.arctan2(r[:, 2, 1], cos_b)
    c = np.where(locked, 0.0, np.arctan2(-r[:, 2, 0], r[:, 2, 2]))
    return np.degrees(np.stack([a, b, c], axis=1))
