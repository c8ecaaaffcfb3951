"""``load(path)``: any supported motion file to a ``Motion``, dispatching on its type."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

from motionscope.assemble import assemble
from motionscope.canonical import parse_units, parse_up_axis
from motionscope.errors import MotionFileNotFoundError, MotionFormatError
from motionscope.io.compressed import format_suffix
from motionscope.io.formats import FORMATS, MARKER_FORMATS, not_a_file
from motionscope.motion import Motion
from motionscope.raw import check_fps, shown
from motionscope.roles import check_role_names


def load(
    path: str | os.PathLike[str],
    *,
    skeleton: str | os.PathLike[str] | None = None,
    roles: Mapping[str, str] | str | os.PathLike[str] | None = None,
    up: str | None = None,
    units: str | float | None = None,
    fps: float | None = None,
    markers: str | os.PathLike[str] | None = None,
) -> Motion:
    """Read a motion file into the canonical frame (Z up, metres).

    Args:
        path: a ``.bvh`` or ``.amc`` file, or a marker file: ``.c3d``, ``.trc``, ``.tsv``
            (Qualisys), ``.txt``/``.csv`` (a plain table); any of them gzip-compressed (``.gz``).
        skeleton: the ``.asf`` for an AMC (default: the longest ``.asf`` beside it whose name
            starts the AMC's, else the only one there).
        roles: role -> joint name overrides, or a TOML/JSON file of them.
        up: the source's up axis (``"+Y"``, ``"z"``, ...) instead of inferring it.
        units: the source's length unit (``"cm"``, ``"m"``, ``"mm"``, ``"in"``, ``"asf"``) or
            metres per unit, instead of inferring it.
        fps: frames per second instead of the file's (AMC stores none: 120 by default);
            0.01 to 10,000.
        markers: for a marker file, a marker set's name or TOML file instead of recognising the
            set from the labels; for a plain table it is also the layout (``"plug-in-gait"``,
            or a TOML file with ``markers = [...]``) that names the columns (docs/markers.md).

    Raises:
        MotionFileNotFoundError: the file (or its skeleton) does not exist.
        MotionFormatError: the file is not what its type promises (file, line, expectation);
            ``SkeletonNeeded`` where an AMC's skeleton must be passed.
        RoleError: a role override names an unknown role or joint.
    """
    path = Path(path)
    if path.is_dir():
        raise MotionFormatError(path, f"is a folder: expected a motion file in it ({_known()})")
    if (what := not_a_file(path)) is not None:
        raise MotionFormatError(path, f"is not a file but {what}: expected a motion file ({_known()})")
    if not path.is_file():
        raise MotionFileNotFoundError(path, "no such file")
    suffix = format_suffix(path)
    if suffix in MARKER_FORMATS:
        from motionscope.io.marker_table import marker_layout, names_a_marker_set
        from motionscope.io.markers import is_marker_table, read_markers

        layout = marker_layout(markers, units=units, up=up, fps=fps) if is_marker_table(path) else None
        recording = read_markers(path, layout=layout)
        from motionscope.markers.body import motion_from_markers

        body_set = markers if markers is not None and names_a_marker_set(markers) else None
        return motion_from_markers(recording, markers=body_set, up=up, units=units, roles=_roles(roles), fps=fps)
    if suffix == ".bvh":
        from motionscope.io.bvh import read_bvh

        raw = read_bvh(path)
    elif suffix == ".amc":
        from motionscope.io.asf_amc import read_asf_amc

        raw = read_asf_amc(path, skeleton=skeleton)
    elif suffix == ".asf":
        from motionscope.io.asf_amc import SkeletonNeeded

        raise SkeletonNeeded(
            path,
            "an ASF is a skeleton, not a motion: expected the .amc motion as the file, with {option}",
            str(path),
        )
    else:
        raise MotionFormatError(path, f"unknown file type '{shown(suffix)}': expected one of {_known()}")
    return assemble(raw, up=up, units=units, roles=_roles(roles), fps=fps)


def check_load_options(
    *,
    skeleton: str | os.PathLike[str] | None = None,
    roles: Mapping[str, str] | str | os.PathLike[str] | None = None,
    up: str | None = None,
    units: str | float | None = None,
    fps: float | None = None,
    markers: str | os.PathLike[str] | None = None,
) -> None:
    """Refuse the options of ``load`` that no take could be read with, before any is: a
    skeleton or roles file missing or malformed, a role that is none, an up axis, unit or frame
    rate that cannot be one. ``batch`` and ``match`` call it once, so that a mistyped option is
    one error at the start, not the same failure for every take of a corpus. ``markers`` is
    left to each take: it is a marker set for a marker file and a layout for a plain table.

    Raises:
        MotionFileNotFoundError, MotionFormatError, RoleError, OptionError: as ``load`` would.
    """
    if skeleton is not None:
        from motionscope.io.asf_amc import read_asf

        read_asf(skeleton)
    if roles is not None:
        check_role_names(_roles(roles) or {})
    if up is not None:
        parse_up_axis(up)
    if units is not None:
        parse_units(units)
    if fps is not None:
        check_fps(fps)


def _roles(roles: Mapping[str, str] | str | os.PathLike[str] | None) -> Mapping[str, str] | None:
    """Role overrides as given, or read from their file."""
    return read_roles_file(roles) if roles is not None and not isinstance(roles, Mapping) else roles


def _known() -> str:
    return ", ".join(f"{suffix} ({name})" for suffix, name in FORMATS.items())


def read_roles_file(path: str | os.PathLike[str]) -> dict[str, str]:
    """Role overrides from a TOML or JSON file: ``left_wrist = "LeftHand"``, flat or under
    a ``[roles]`` table."""
    path = Path(path)
    if not path.is_file():
        raise MotionFileNotFoundError(path, "no such roles file")
    import json  # here, not at the top: a load without a roles file needs neither (7 ms of imports)
    import tomllib

    text = path.read_text(encoding="utf-8")
    try:
        table = json.loads(text) if path.suffix.lower() == ".json" else tomllib.loads(text)
    except (json.JSONDecodeError, tomllib.TOMLDecodeError) as error:
        raise MotionFormatError(path, f"not a valid roles file: {error}") from None
    table = table.get("roles", table)
    if not isinstance(table, dict) or not all(isinstance(v, str) for v in table.values()):
        raise MotionFormatError(path, "expected role = \"joint name\" pairs, e.g. left_wrist = \"LeftHand\"")
    return dict(table)
