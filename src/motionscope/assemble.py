"""From what a file states to a ``Motion``: forward kinematics, roles, up axis, units."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from motionscope.canonical import (
    METRES_PER_UNIT,
    infer_units,
    infer_up_axis,
    parse_units,
    parse_up_axis,
    standing_height,
    to_z_up,
    warn_if_implausible,
)
from motionscope.channels import BLOCK_FRAMES, global_poses
from motionscope.errors import MotionFormatError
from motionscope.motion import Decided, Motion, SourceInfo
from motionscope.raw import RawMotion, check_fps, implausible_fps, shown
from motionscope.roles import resolve_roles

MAX_POSITION_M = 1e5  # 100 km from the origin: no capture volume is larger


def assemble(
    raw: RawMotion,
    *,
    up: str | None = None,
    units: str | float | None = None,
    roles: Mapping[str, str] | None = None,
    fps: float | None = None,
) -> Motion:
    """Build a ``Motion`` in the canonical frame from a reader's ``RawMotion``.

    ``up`` (``"+Y"``, ``"z"``, ...), ``units`` (``"cm"``, ``"m"``, ... or metres per unit),
    ``roles`` (role -> joint name) and ``fps`` override what the file states or what would be
    inferred; the motion's ``source`` records which way each was decided.
    """
    skeleton = raw.skeleton
    if fps is not None:
        check_fps(fps)
        rate = Decided(float(fps), "given")
    else:
        rate = raw.fps
        if implausible_fps(rate.value):
            raise MotionFormatError(raw.path, f"the frame rate is {implausible_fps(rate.value)}")
    missing = np.zeros((raw.channel_values.shape[0], skeleton.n_joints), dtype=bool) if raw.missing is None else raw.missing
    _check_finite(raw, missing)
    with np.errstate(over="ignore", invalid="ignore"):  # an overflow is named below, by joint and frame
        source_positions, _ = global_poses(skeleton, raw.channel_values, with_orientations=False)
    # within MAX_POSITION_M in any unit inference may choose, so inference itself cannot overflow
    _check_positions(raw, source_positions, missing, 1.0, MAX_POSITION_M / min(METRES_PER_UNIT.values()), "source units")
    resolved = resolve_roles(skeleton, roles, source=raw.path)
    measured = _complete_frames(raw, source_positions, missing)

    if up is not None:
        up_axis = Decided(parse_up_axis(up), "given")
    elif raw.up_axis is not None:
        up_axis = raw.up_axis
    else:
        up_axis = infer_up_axis(measured, resolved)
    height = standing_height(measured, skeleton, resolved, up_axis.value)
    if units is not None:
        name, metres_per_unit = parse_units(units)
        unit = Decided(name, "given")
        warn_if_implausible(height, name, metres_per_unit)
    elif raw.units is not None and raw.metres_per_unit is not None:
        unit, metres_per_unit = raw.units, raw.metres_per_unit
    else:
        unit = infer_units(height)
        metres_per_unit = parse_units(unit.value)[1]
    _check_positions(raw, source_positions, missing, metres_per_unit, MAX_POSITION_M, "m")
    rotation = to_z_up(up_axis.value)
    positions = _turn_in_place(source_positions, rotation, metres_per_unit)
    return Motion(
        skeleton=skeleton,
        channel_values=raw.channel_values,
        fps=rate.value,
        positions=positions,
        roles=resolved,
        source=SourceInfo(
            path=raw.path,
            format=raw.format,
            up_axis=up_axis,
            units=unit,
            metres_per_unit=metres_per_unit,
            fps=rate,
            markers=raw.markers,
        ),
        height_m=height * metres_per_unit,
        to_canonical=rotation,
    )


def _check_finite(raw: RawMotion, missing: np.ndarray) -> None:
    """A NaN or infinite channel would poison every inference silently: name the first one
    that is not of a joint the reader says is ``missing`` (``(F, J)`` bool) in that frame."""
    bad = ~np.isfinite(raw.channel_values)
    if missing.any():
        counts = np.diff(np.append(raw.skeleton.channel_starts, raw.skeleton.n_channels))
        bad &= ~np.isnan(raw.channel_values) | ~np.repeat(missing, counts, axis=1)
    if bad.any():
        frame, column = (int(i[0]) for i in np.nonzero(bad))
        joint = int(np.searchsorted(raw.skeleton.channel_starts, column, side="right")) - 1
        channel = raw.skeleton.channels[joint][column - raw.skeleton.channel_starts[joint]]
        raise MotionFormatError(
            raw.path,
            f"{channel} of joint '{shown(raw.skeleton.names[joint])}' is {raw.channel_values[frame, column]}: "
            "expected a finite number",
            frame=frame,
        )


def _check_positions(
    raw: RawMotion, positions: np.ndarray, missing: np.ndarray, scale: float, limit: float, unit: str
) -> None:
    """Refuse a joint position (``positions * scale``, in ``unit``) that is not finite or lies
    more than ``limit`` from the origin on an axis, naming the first such frame and joint; a
    NaN where the joint is ``missing`` (``(F, J)`` bool) is allowed. Checked a block of
    frames at a time, so its temporaries stay small."""
    for start in range(0, positions.shape[0], BLOCK_FRAMES):
        block = slice(start, start + BLOCK_FRAMES)
        with np.errstate(over="ignore", invalid="ignore"):
            far = ~(np.abs(positions[block]) * scale <= limit)
        if missing.any():
            far &= ~(np.isnan(positions[block]) & missing[block, :, None])
        if far.any():
            frame, joint, _ = (int(i[0]) for i in np.nonzero(far))
            frame += start
            value = "(" + ", ".join(f"{v:.4g}" for v in positions[frame, joint] * scale) + ")"
            raise MotionFormatError(
                raw.path,
                f"joint '{shown(raw.skeleton.names[joint])}' is at {value} {unit}: "
                f"expected a finite position within {limit:g} {unit} of the origin",
                frame=frame,
            )


def _complete_frames(raw: RawMotion, positions: np.ndarray, missing: np.ndarray) -> np.ndarray:
    """``(F', J, 3)`` the frames of ``positions`` in which no joint is missing, which the up
    axis and the height are measured on; every frame when nothing is."""
    if not missing.any():
        return positions
    complete = ~missing.any(axis=1)
    if not complete.any():
        raise MotionFormatError(raw.path, "no frame has every joint: too many markers are missing to measure the body")
    return positions[complete]


def _turn_in_place(positions: np.ndarray, rotation: np.ndarray, scale: float) -> np.ndarray:
    """``(F, J, 3)`` positions turned by a signed axis permutation and scaled, in place (a block
    of frames at a time, through a block-sized copy), and returned."""
    sources = [int(np.flatnonzero(row)[0]) for row in rotation]
    factors = [row[source] * scale for row, source in zip(rotation, sources)]
    for start in range(0, positions.shape[0], BLOCK_FRAMES):
        block = positions[start : start + BLOCK_FRAMES]
        before = block.copy()
        for axis, (source, factor) in enumerate(zip(sources, factors)):
            np.multiply(before[..., source], factor, out=block[..., axis])
    return positions
