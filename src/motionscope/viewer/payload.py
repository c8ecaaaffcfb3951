"""What the viewer draws, computed once in Python and packed compactly for the page.

Every array is little-endian, base64-encoded and tagged with its dtype and shape. Positions are
int16 steps of ``step_m`` about the take's centre (1 mm for a take within 32 m, coarser beyond:
at most half a step of error), unit vectors int16 steps of 1/32767, everything else float32.
A value missing (NaN: a body from markers in its frames left missing, ``missing_frames``) is
``MISSING_STEP`` in an int16 array and NaN in a float32 one; the page reads both as NaN.
A 10,000-frame, 38-joint take packs into about 3.5 MB of base64 (its positions 3 MB); deflated
(``packed_positions(..., deflated=True)``, the comparison page's), its positions take about
0.5 MB.
"""

from __future__ import annotations

import base64
import zlib
from pathlib import Path

import numpy as np

from motionscope.channels import by_blocks
from motionscope.errors import OptionError, frame_ranges
from motionscope.features.angles import pose_speed
from motionscope.features.directions import body_front, hand_direction
from motionscope.features.facing import face_front, facing_heading
from motionscope.features.symmetry import frontal_plane, plane_summary
from motionscope.io.jsontext import finite_or_none
from motionscope.keyframes import Keyframes
from motionscope.motion import Motion
from motionscope.stick import body_bones
from motionscope.viewer.decimate import page_frames

INT16_MAX = 32767
MISSING_STEP = -32768
"""The int16 step of a missing value: outside the steps of values, which are clipped to +-INT16_MAX."""
FINEST_STEP_M = 0.001
"""Positions are stored in steps of 1 mm unless the take spans more than 65 m."""

VERSION = 1
DEFLATE_DELTA = "deflate-delta"
"""The ``encoding`` of an int16 entry stored as each series' differences over the first axis,
deflated (``deflated_steps``)."""


def packed(values: np.ndarray, dtype: str, step: float | None = None, origin: np.ndarray | None = None) -> dict:
    """``values`` as ``{"dtype", "shape", "data"[, "step", "origin"]}``; int16 values are
    ``round((values - origin) / step)``, which the page turns back with ``origin + step * q``,
    and ``MISSING_STEP`` where a value is NaN."""
    values = np.asarray(values, dtype=np.float64)
    entry: dict = {"dtype": dtype, "shape": list(values.shape)}
    if dtype == "int16":
        if step is None:
            raise OptionError("packed: an int16 array needs its step")
        if origin is None:  # none: 0 for each of the last axis' values (a 1-D array: one 0 for all)
            origin = np.zeros(values.shape[-1] if values.ndim > 1 else 1)
        origin = np.asarray(origin, dtype=np.float64)
        data = np.empty(values.shape, dtype="<i2")
        # frames in blocks, so that the temporaries stay small whatever the take's length
        by_blocks(values, lambda block: (_steps(block, origin, step),), data)
        entry.update(step=float(step), origin=origin.tolist())
    elif dtype == "float32":
        data = values.astype("<f4")
    else:
        raise OptionError(f"dtype {dtype!r}: expected 'int16' or 'float32'")
    entry["data"] = base64.b64encode(np.ascontiguousarray(data).tobytes()).decode("ascii")
    return entry


def _steps(values: np.ndarray, origin: np.ndarray, step: float) -> np.ndarray:
    """``packed``'s int16 steps of ``values`` (as float64 holding whole numbers)."""
    steps = np.clip(np.rint((values - origin) / step), -INT16_MAX, INT16_MAX)
    return np.where(np.isnan(steps), MISSING_STEP, steps)


def deflated_steps(entry: dict) -> dict:
    """An int16 ``packed`` entry of shape ``(F, ...)`` re-encoded with ``encoding``
    ``DEFLATE_DELTA``: its ``(F, S)`` steps as ``S`` series over the first axis, each its first
    value then its differences (modulo 2**16, so any jump survives), all the low bytes then all
    the high bytes, deflated (zlib; the page inflates it with ``DecompressionStream("deflate")``).
    Smooth motion differs by a few steps a frame: a take's positions shrink about sixfold."""
    steps = np.frombuffer(base64.b64decode(entry["data"]), dtype="<i2").astype(np.int32)
    series = steps.reshape(entry["shape"][0], -1).T
    differences = np.diff(series, axis=1, prepend=0) & 0xFFFF
    planes = np.concatenate([(differences & 0xFF).ravel(), (differences >> 8).ravel()]).astype(np.uint8)
    data = base64.b64encode(zlib.compress(planes.tobytes(), 6)).decode("ascii")
    return {**entry, "encoding": DEFLATE_DELTA, "data": data}


def packed_positions(points: np.ndarray, deflated: bool = False) -> dict:
    """``(..., 3)`` metres as int16 steps about the centre of their bounding box (of the points
    present; ``deflated``: as ``deflated_steps``)."""
    flat = points.reshape(-1, 3)
    low, high = np.nanmin(flat, axis=0), np.nanmax(flat, axis=0)
    step = max(FINEST_STEP_M, float((high - low).max()) / (2 * INT16_MAX - 2))
    entry = packed(points, "int16", step, (low + high) / 2)
    return deflated_steps(entry) if deflated else entry


def packed_units(vectors: np.ndarray) -> dict:
    """``(..., 3)`` unit vectors as int16 steps of 1/32767."""
    return packed(vectors, "int16", 1.0 / INT16_MAX)


def figure_positions(motion: Motion, height_m: float) -> np.ndarray:
    """``(F, J, 3)`` metres: the take as the comparison page draws it, facing front
    (``face_front``, centred on the waist), its floor (its lowest joint over the take) at 0,
    scaled to ``height_m`` tall (across about the waist, up from the floor)."""
    positions = face_front(motion).positions.copy()
    positions[..., 2] -= np.nanmin(positions[..., 2])  # a body from markers: NaN where missing
    return positions * (height_m / motion.height_m)


def viewer_payload(
    motion: Motion,
    keyframes: Keyframes,
    name: str | None = None,
    directions: bool = True,
    deflated: bool = False,
    faced_height_m: float | None = None,
    max_frames: int | None = None,
) -> dict:
    """Everything the page needs, JSON-ready.

    Keys: ``version``; ``name`` (the file name), ``format``, ``frames``, ``fps``,
    ``duration_s``, ``height_m``; ``joints`` (names), ``roles`` (role -> joint index), ``bones``
    (parent, child pairs: ``motionscope.stick.body_bones``); ``positions`` (F, J, 3) m; ``heading_rad`` (F,), the per-frame facing
    heading that facing normalization removes; ``directions`` with ``right``, ``left`` and
    ``front`` (F, 3) unit vectors; ``frontal`` with ``right`` and ``left`` back-to-hand vectors
    (F, 3) m in the facing frame and ``arm_length_m``; ``pose_speed_deg_s`` (F,) (3 Hz smoothing,
    as the keyframe figure); ``keyframes`` (``method``, ``frames``, ``kinds``); ``symmetry``
    (``symmetry_summary`` of the whole take); ``missing_frames``: the page frames left missing (a body
    from markers, ``Motion.missing_frames``) as ``[first, last]`` runs, inclusive ([] for a
    complete take): every array is NaN there where a joint it uses is missing (int16 arrays:
    ``MISSING_STEP``). ``directions=False`` leaves ``directions`` out (the
    comparison page draws no arrows and no sphere); ``deflated=True`` stores the positions and
    the frontal vectors as ``deflated_steps`` (the comparison page, which inflates them first);
    ``faced_height_m``: ``positions`` are ``figure_positions`` at that height (``height_m``
    too), marked ``positions_faced`` (the comparison page, which draws them as they are).
    ``max_frames``: a take longer than that is shown at the page frames ``decimate.page_frames``
    chooses (every k-th frame, the keyframes kept): every per-frame array holds those frames
    only, and ``page`` holds their take frame numbers (``frames``, float32) and ``stride`` k;
    ``frames``, ``fps`` and ``keyframes`` stay the take's.
    """
    plane = frontal_plane(motion)
    source = motion.source
    faced = {} if faced_height_m is None else {"positions_faced": True}
    rows, step = page_frames(motion.n_frames, keyframes.frames, max(2, motion.n_frames) if max_frames is None else max_frames)
    page = {} if step == 1 else {"page": {"stride": step, "frames": packed(rows, "float32")}}

    def shown(values: np.ndarray) -> np.ndarray:
        return values if step == 1 else values[rows]

    positions = motion.positions if faced_height_m is None else figure_positions(motion, faced_height_m)
    return {
        "version": VERSION,
        "name": name if name is not None else (Path(source.path).name if source.path else "motion"),
        "format": source.format,
        "frames": motion.n_frames,
        "fps": motion.fps,
        "duration_s": motion.duration_s,
        "height_m": motion.height_m if faced_height_m is None else faced_height_m,
        "joints": list(motion.joint_names),
        "roles": {role: motion.roles.index(role) for role in motion.roles},
        "bones": body_bones(motion).tolist(),
        **page,
        "positions": packed_positions(shown(positions), deflated),
        **faced,
        "heading_rad": packed(shown(facing_heading(motion, "per_frame")), "float32"),
        **({"directions": {
            "right": packed_units(shown(hand_direction(motion, "right"))),
            "left": packed_units(shown(hand_direction(motion, "left"))),
            "front": packed_units(shown(body_front(motion))),
        }} if directions else {}),
        "frontal": {
            "right": packed_positions(shown(plane.right), deflated),
            "left": packed_positions(shown(plane.left), deflated),
            "arm_length_m": plane.arm_length_m,
        },
        "pose_speed_deg_s": packed(shown(pose_speed(motion)), "float32"),
        "keyframes": {
            "method": keyframes.method,
            "frames": keyframes.frames.tolist(),
            "kinds": list(keyframes.kinds),
        },
        "symmetry": finite_or_none({k: v for k, v in plane_summary(plane, motion.fps).items() if k != "segments"}),
        "missing_frames": [list(run) for run in frame_ranges(np.flatnonzero(motion.missing_frames[rows]))],
    }
