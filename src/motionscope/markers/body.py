"""``motion_from_markers``: a ``MarkerRecording`` turned into an ordinary ``Motion``.

The marker set is chosen (given, or recognised from the labels: ``sets``), short gaps are
filled (``gaps``), joint centres are built (``centres``), a six-channel skeleton is derived
from them (``derived``), and the result goes through ``assemble`` like any file's skeleton, so
the up axis, roles, height and checks are those of a BVH. Joints missing where their markers
are (gaps too long to fill) are NaN there, and ``motion.source.markers`` says what the body was
made of: the marker set, per-marker coverage, the gaps filled and left, and how each joint
centre and hand direction was made.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import replace

import numpy as np

from motionscope.assemble import assemble
from motionscope.canonical import METRES_PER_UNIT, parse_units
from motionscope.markers.centres import joint_centres
from motionscope.markers.derived import derived_skeleton
from motionscope.markers.gaps import MAX_GAP_S, fill_gaps
from motionscope.markers.recording import MarkerRecording
from motionscope.markers.sets import (
    OPTIONAL_JOINTS,
    PELVIS_CORNERS,
    MarkerSet,
    base_label,
    marker_set,
    recognise,
    unknown_set,
)
from motionscope.motion import Decided, MarkerInfo, Motion
from motionscope.raw import RawMotion, check_fps
from motionscope.skeleton import Skeleton

TYPICAL_PELVIS_WIDTH_M = 0.25
"""An adult's inter-ASIS width, for reading a pelvis in a unit the file does not state."""


def motion_from_markers(
    recording: MarkerRecording,
    *,
    markers: str | os.PathLike[str] | None = None,
    up: str | None = None,
    units: str | float | None = None,
    roles: Mapping[str, str] | None = None,
    fps: float | None = None,
) -> Motion:
    """The body a marker recording shows, as a ``Motion`` (canonical frame, metres).

    Args:
        recording: the labelled trajectories a reader handed over.
        markers: a built-in marker set's name (``motionscope.markers.sets.BUILT_IN``) or a
            TOML file of one, instead of recognising the set from the labels.
        up, units, roles, fps: as ``motionscope.load``'s: override the source's up axis, its
            length unit, body roles (role -> joint of the derived skeleton) and frame rate.

    Raises:
        UnknownMarkerSet: the labels are no known set, or lack markers the given set needs
            (the message names the joints and markers, and how to map them).
        OptionError: an unknown marker set name, a bad marker set file, units or fps.
        MotionFormatError: no frame in which every joint centre can be built.
    """
    if fps is not None:
        check_fps(fps)
    chosen, decided = _chosen_set(recording, markers)
    rate = float(fps) if fps is not None else recording.fps.value
    column: dict[str, int] = {}
    for index, label in enumerate(recording.labels):
        column.setdefault(base_label(label).casefold(), index)
    never_seen = np.isnan(recording.positions).all(axis=(0, 2))  # (M,): a marker with no position in any frame
    never = {name for name, k in column.items() if never_seen[k]}
    chosen, dropped = chosen.without(never)
    groups = [[column[m.casefold()] for m in group] for group in chosen.rigid_groups()]
    filled = fill_gaps(recording.labels, recording.positions, rate, groups)
    rebuilt = [f"{recording.labels[k]}: {n} frames rebuilt from its rigid group" for k, n in enumerate(filled.rebuilt) if n]

    def trajectory(name: str) -> np.ndarray:
        return filled.positions[:, column[name.casefold()]]

    unit, metres_per_unit = _unit(recording, chosen, trajectory, units)
    centres, pelvis, notes = joint_centres(chosen, trajectory, metres_per_unit)
    notes += [_hand_note(chosen, side) for side in ("left", "right")]
    skeleton, values = derived_skeleton(centres, pelvis)
    raw = RawMotion(
        skeleton=skeleton,
        channel_values=values,
        fps=recording.fps,
        path=recording.path,
        format=f"{recording.format} markers",
        units=unit,
        metres_per_unit=metres_per_unit,
        up_axis=recording.up_axis,
        missing=missing_joints(skeleton, values),
        markers=MarkerInfo(
            labels=recording.labels,
            coverage=tuple(float(c) for c in filled.coverage),
            marker_set=decided,
            filled=filled.filled,
            missing=filled.missing,
            notes=(f"gaps of up to {MAX_GAP_S:g} s filled by linear interpolation", *rebuilt, *dropped, *notes, *recording.notes),
        ),
    )
    return assemble(raw, up=up, units=units, roles=roles, fps=fps)


def missing_joints(skeleton: Skeleton, values: np.ndarray) -> np.ndarray:
    """``(F, J)`` True where a joint has a NaN channel (a joint whose main child is missing
    has no rotation, though its own centre is there) or an ancestor has one: the joints whose
    forward-kinematics position is NaN, and those without a rotation, found without running
    forward kinematics (``skeleton``'s parents come before their children)."""
    nan = np.isnan(values)
    missing = np.stack([nan[:, s : s + len(c)].any(axis=1) for s, c in zip(skeleton.channel_starts, skeleton.channels, strict=True)],
                       axis=1)
    for joint, parent in enumerate(skeleton.parents):
        if parent >= 0:
            missing[:, joint] |= missing[:, parent]
    return missing


def _chosen_set(recording: MarkerRecording, markers: str | os.PathLike[str] | None) -> tuple[MarkerSet, Decided[str]]:
    """The marker set to build with, without the optional joints whose markers are absent."""
    present = {base_label(label).casefold() for label in recording.labels}
    if markers is None:
        chosen = recognise(recording.labels, recording.path)
        decided = Decided(chosen.name, "inferred", f"recognised from the labels: {chosen.description}")
    else:
        chosen = marker_set(markers)
        if chosen.unmet(present):
            raise unknown_set(recording.path, chosen, recording.labels, recognised=True)
        decided = Decided(chosen.name, "given", chosen.description)
    absent = [j for j in OPTIONAL_JOINTS if j in chosen.joints and any(m.casefold() not in present for m in chosen.markers_of(j))]
    return replace(chosen, joints={j: c for j, c in chosen.joints.items() if j not in absent}), decided


def _unit(recording: MarkerRecording, chosen: MarkerSet, trajectory, units: str | float | None) -> tuple[Decided[str], float]:
    """The recording's length unit: given, as the file states it, or the one that makes the
    pelvis (ASIS to ASIS) nearest an adult's ``TYPICAL_PELVIS_WIDTH_M``."""
    if units is not None:
        name, metres = parse_units(units)
        return Decided(name, "given"), metres
    if recording.units is not None and recording.metres_per_unit is not None:
        return recording.units, recording.metres_per_unit
    left, right = (np.mean([trajectory(m) for m in chosen.pelvis[c]], axis=0) for c in PELVIS_CORNERS[:2])
    width = float(np.nanmedian(np.linalg.norm(left - right, axis=-1)))
    name = min(
        (u for u in METRES_PER_UNIT if u != "asf"),
        key=lambda u: abs(np.log(max(width, 1e-12) * METRES_PER_UNIT[u] / TYPICAL_PELVIS_WIDTH_M)),
    )
    note = f"pelvis width {width:.4g} {name} = {width * METRES_PER_UNIT[name]:.3f} m, nearest an adult's {TYPICAL_PELVIS_WIDTH_M} m"
    return Decided(name, "inferred", note), METRES_PER_UNIT[name]


def _hand_note(chosen: MarkerSet, side: str) -> str:
    """Which markers give the ``side`` hand's direction."""
    wrist = ", ".join(chosen.markers_of(f"{side}_wrist"))
    if f"{side}_hand_tip" in chosen.joints:
        return f"{side} hand direction: from the wrist ({wrist}) to the hand ({', '.join(chosen.markers_of(f'{side}_hand_tip'))})"
    elbow = ", ".join(chosen.markers_of(f"{side}_elbow")) or "elbow centre"
    return f"{side} hand direction: the forearm's, from the elbow ({elbow}) to the wrist ({wrist}): no hand marker"
