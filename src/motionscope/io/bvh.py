"""BVH: read the hierarchy and the MOTION block, and write them back.

The hierarchy is small and parsed token by token; the MOTION block is parsed in one vectorised
pass by numpy's C parser, never a Python loop per frame.
"""

from __future__ import annotations

import io
import os
import re
import warnings
from pathlib import Path
from typing import NoReturn

import numpy as np
from scipy.spatial.transform import Rotation

from motionscope.errors import MotionFileNotFoundError, MotionFormatError
from motionscope.io.atomic import atomic_output
from motionscope.io.raw import RawMotion
from motionscope.kinematics import local_rotations, local_translations
from motionscope.motion import Decided
from motionscope.skeleton import CHANNEL_NAMES, POSITION_CHANNELS, Skeleton

_HEADER_LINE = re.compile(rb"^[ \t]*(Frames|Frame[ \t]+Time)[ \t]*:[ \t]*(\S*)[ \t]*\r?$", re.I | re.M)
_MOTION_LINE = re.compile(rb"^[ \t]*MOTION[ \t]*\r?$", re.M)
_LONE_CR = re.compile(rb"\r(?!\n)")
_WHITESPACE = np.zeros(256, dtype=bool)
_WHITESPACE[[9, 10, 11, 12, 13, 32]] = True


def read_bvh(path: str | os.PathLike[str]) -> RawMotion:
    """Read a BVH file as its skeleton and ``(F, C)`` channel values (source units, degrees)."""
    path = Path(path)
    if not path.is_file():
        raise MotionFileNotFoundError(path, "no such file")
    data = path.read_bytes()
    motion = _MOTION_LINE.search(data)
    if motion is None:
        lines = data.count(b"\n") + (not data.endswith(b"\n"))
        raise MotionFormatError(path, "no MOTION block: expected a line 'MOTION' after the hierarchy", line=lines)
    hierarchy = data[: motion.start()].decode("utf-8", errors="replace")
    skeleton = _parse_hierarchy(path, hierarchy)
    motion_line = data.count(b"\n", 0, motion.start()) + 1
    frames, frame_time, body_start = _parse_motion_header(path, data, motion.end(), motion_line)
    body_line = data.count(b"\n", 0, body_start) + 1
    values = _parse_frames(path, data[body_start:], body_line, frames, skeleton.n_channels)
    return RawMotion(
        skeleton=skeleton,
        channel_values=values,
        fps=Decided(1.0 / frame_time, "read", f"Frame Time {frame_time:g} s"),
        path=str(path),
        format="bvh",
    )


def _tokens(text: str) -> list[tuple[str, int]]:
    """Whitespace-separated tokens with their 1-based line numbers; braces stand alone."""
    tokens = []
    for number, line in enumerate(text.splitlines(), start=1):
        for token in line.replace("{", " { ").replace("}", " } ").split():
            tokens.append((token, number))
    return tokens


def _parse_hierarchy(path: Path, text: str) -> Skeleton:
    tokens = _tokens(text)
    last_line = max(len(text.splitlines()), 1)
    position = 0

    def take(expected: str | None = None) -> tuple[str, int]:
        nonlocal position
        if position >= len(tokens):
            if expected is None or expected == "}":
                raise MotionFormatError(path, "unbalanced braces: the hierarchy ends with a '{' left open", line=last_line)
            raise MotionFormatError(path, f"the hierarchy ends early: expected '{expected}'", line=last_line)
        token, line = tokens[position]
        position += 1
        if expected is not None and token.upper() != expected.upper():
            raise MotionFormatError(path, f"expected '{expected}', found '{token}'", line=line)
        return token, line

    def peek() -> str:
        return tokens[position][0] if position < len(tokens) else ""

    names: list[str] = []
    parents: list[int] = []
    offsets: list[list[float]] = []
    channels: list[tuple[str, ...]] = []
    end_sites: list[bool] = []
    seen: dict[str, int] = {}

    def number(token: str, line: int, what: str) -> float:
        try:
            return float(token)
        except ValueError:
            raise MotionFormatError(path, f"expected a number for {what}, found '{token}'", line=line) from None

    def joint(parent: int, end_site: bool) -> None:
        if end_site:
            name, line = f"{names[parent]}_end", tokens[position - 1][1]
            while name in seen:
                name += "_"
        else:
            name, line = take()
            if name in ("{", "}"):
                raise MotionFormatError(path, "expected a joint name", line=line)
            while position < len(tokens) and tokens[position][1] == line and peek() != "{":
                name += " " + take()[0]  # a name with spaces runs to the end of its line
            if name in seen:
                raise MotionFormatError(
                    path, f"duplicate joint name '{name}' (first at line {seen[name]})", line=line
                )
        seen[name] = line
        index = len(names)
        names.append(name)
        parents.append(parent)
        end_sites.append(end_site)
        take("{")
        _, line = take("OFFSET")
        offsets.append([number(take()[0], line, "OFFSET") for _ in range(3)])
        joint_channels: tuple[str, ...] = ()
        if peek().upper() == "CHANNELS":
            _, line = take()
            count_token, _ = take()
            count = int(number(count_token, line, "the channel count"))
            joint_channels = tuple(take()[0] for _ in range(count))
            for channel in joint_channels:
                if channel not in CHANNEL_NAMES:
                    raise MotionFormatError(
                        path,
                        f"unknown channel '{channel}' of joint '{name}': expected one of "
                        + ", ".join(CHANNEL_NAMES),
                        line=line,
                    )
        channels.append(joint_channels)
        while True:
            token, line = take()
            upper = token.upper()
            if upper == "}":
                return
            if upper == "JOINT":
                joint(index, end_site=False)
            elif upper == "END":
                take("Site")
                joint(index, end_site=True)
            else:
                raise MotionFormatError(
                    path, f"expected JOINT, End Site or '}}' in joint '{name}', found '{token}'", line=line
                )

    take("HIERARCHY")
    take("ROOT")
    joint(-1, end_site=False)
    if position < len(tokens):
        token, line = tokens[position]
        if token.upper() == "ROOT":
            raise MotionFormatError(path, "a second ROOT: only one skeleton per file is supported", line=line)
        raise MotionFormatError(path, f"unbalanced braces: '{token}' after the root joint closed", line=line)
    return Skeleton(
        names=tuple(names),
        parents=np.array(parents),
        offsets=np.array(offsets),
        channels=tuple(channels),
        end_sites=np.array(end_sites),
    )


def _parse_motion_header(path: Path, data: bytes, start: int, motion_line: int) -> tuple[int, float, int]:
    """``Frames:`` and ``Frame Time:`` after MOTION; returns them and where the rows begin."""
    found: dict[str, tuple[bytes, int]] = {}
    position = start
    for key in ("frames", "frame time"):
        match = _HEADER_LINE.search(data, position)
        blank = match is not None and not data[position : match.start()].strip()
        line = data.count(b"\n", 0, match.start() if match else position) + 1
        if match is None or not blank or b" ".join(match.group(1).split()).decode().lower() != key:
            spelled = "Frames: N" if key == "frames" else "Frame Time: SECONDS"
            raise MotionFormatError(path, f"expected '{spelled}' after MOTION (line {motion_line})", line=line)
        found[key] = (match.group(2), line)
        position = match.end()
    frames_text, frames_line = found["frames"]
    time_text, time_line = found["frame time"]
    try:
        frames = int(frames_text)
    except ValueError:
        raise MotionFormatError(path, f"expected a whole number of frames, found '{frames_text.decode()}'", line=frames_line) from None
    if frames <= 0:
        raise MotionFormatError(path, f"the file has {frames} frames: expected at least one", line=frames_line)
    try:
        frame_time = float(time_text)
    except ValueError:
        raise MotionFormatError(path, f"expected a frame time in seconds, found '{time_text.decode()}'", line=time_line) from None
    if not frame_time > 0:
        raise MotionFormatError(path, f"Frame Time must be positive seconds, found {time_text.decode()}", line=time_line)
    return frames, frame_time, position


def _parse_frames(path: Path, body: bytes, first_line: int, frames: int, n_channels: int) -> np.ndarray:
    """The ``(frames, n_channels)`` rows, read in one vectorised pass (``_read_rows``).

    Only when that fails is the block searched for the first bad row, to say which.
    """
    if _LONE_CR.search(body):  # old Mac line ends: rows ended by CR alone
        body = _LONE_CR.sub(b"\n", body)
    values = _read_rows(body, frames, n_channels)
    if values is None:
        _raise_bad_rows(path, body, first_line, frames, n_channels)
    return values


def _read_rows(body: bytes, frames: int, n_channels: int) -> np.ndarray | None:
    """The rows as a ``(frames, n_channels)`` float64 view of a channel-major ``(C, F)`` array
    (the layout forward kinematics works in), or None if any row does not hold exactly
    ``n_channels`` numbers or the rows are not ``frames``.

    numpy's C parser reads the whole block in one pass (any whitespace between values, LF, CR
    LF or CR line ends, blank lines skipped): no Python loop per frame, no threads (a native
    thread pool alive at interpreter exit can abort the process after its output), and memory
    a small multiple of the file's size however many columns it has.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "input contained no data": the caller says what is wrong
        try:
            values = np.loadtxt(io.BytesIO(body), dtype=np.float64, comments=None, ndmin=2)
        except ValueError:
            return None  # a row of another length, or a value that is not a number
    if values.shape != (frames, n_channels):
        return None
    return np.asfortranarray(values)


def _raise_bad_rows(path: Path, body: bytes, first_line: int, frames: int, n_channels: int) -> NoReturn:
    """Name the first row that is missing, extra, of the wrong length or not numeric."""
    raw = np.frombuffer(body, dtype=np.uint8)
    space = _WHITESPACE[raw]
    token_start = ~space
    token_start[1:] &= space[:-1]
    newlines = np.flatnonzero(raw == 10)
    line_of_token = np.searchsorted(newlines, np.flatnonzero(token_start))
    per_line = np.bincount(line_of_token, minlength=len(newlines) + 1)
    rows = np.flatnonzero(per_line)
    if len(rows) < frames:
        raise MotionFormatError(
            path,
            f"truncated: 'Frames: {frames}' but only {len(rows)} rows of values",
            line=first_line + (int(rows[-1]) + 1 if len(rows) else 0),
        )
    if len(rows) > frames:
        raise MotionFormatError(
            path, f"more rows than 'Frames: {frames}' promises", line=first_line + int(rows[frames])
        )
    wrong = np.flatnonzero(per_line[rows] != n_channels)
    if len(wrong):
        row = int(rows[wrong[0]])
        raise MotionFormatError(
            path,
            f"expected {n_channels} values (one per channel), got {int(per_line[row])}",
            line=first_line + row,
        )
    _raise_non_numeric(path, body.decode("ascii", errors="replace"), first_line)


def _raise_non_numeric(path: Path, text: str, first_line: int) -> NoReturn:
    """Find the first value that is not a number (only on the error path)."""
    for offset, line in enumerate(text.splitlines()):
        for column, token in enumerate(line.split(), start=1):
            try:
                float(token)
            except ValueError:
                raise MotionFormatError(
                    path, f"value {column} is '{token}': expected a number", line=first_line + offset
                ) from None
    raise MotionFormatError(path, "the MOTION block could not be read as numbers", line=first_line)


def bvh_layout(skeleton: Skeleton, channel_values: np.ndarray) -> tuple[Skeleton, np.ndarray]:
    """The same motion in a layout BVH can express.

    A skeleton whose rotations are plain Euler channels in listed order is returned as is.
    Otherwise (ASF axes, partial degrees of freedom) every joint gets ``Zrotation Xrotation
    Yrotation`` channels, the root also ``Xposition Yposition Zposition``, with values
    computed from the local transforms.
    """
    listed = tuple(
        "".join(c[0] for c in chans if c.endswith("rotation")) for chans in skeleton.channels
    )
    if skeleton.axes is None and listed == skeleton.rotation_orders:
        return skeleton, channel_values
    rotations = local_rotations(skeleton, channel_values)
    translations = local_translations(skeleton, channel_values)
    frames = channel_values.shape[0]
    columns: list[np.ndarray] = []
    channels: list[tuple[str, ...]] = []
    for joint in range(skeleton.n_joints):
        if skeleton.end_sites[joint]:
            channels.append(())
            continue
        moved = joint == 0 or any(c in POSITION_CHANNELS for c in skeleton.channels[joint])
        joint_channels: tuple[str, ...] = ("Zrotation", "Xrotation", "Yrotation")
        if moved:
            joint_channels = POSITION_CHANNELS + joint_channels
            columns.append(translations[:, joint])
        euler = Rotation.from_matrix(rotations[:, joint]).as_euler("ZXY", degrees=True)
        columns.append(euler.reshape(frames, 3))
        channels.append(joint_channels)
    layout = Skeleton(
        names=skeleton.names,
        parents=skeleton.parents,
        offsets=skeleton.offsets,
        channels=tuple(channels),
        end_sites=skeleton.end_sites,
    )
    return layout, np.concatenate(columns, axis=1)


def write_bvh(
    path: str | os.PathLike[str], skeleton: Skeleton, channel_values: np.ndarray, fps: float
) -> None:
    """Write a motion as BVH, in its source units and axes, atomically.

    Values are written with Python's shortest round-trip repr, so reading the file back gives
    the same numbers exactly.
    """
    skeleton, channel_values = bvh_layout(skeleton, np.asarray(channel_values, dtype=np.float64))
    with atomic_output(path) as out:
        out.write("HIERARCHY\n")
        _write_joint(out, skeleton, 0, 0)
        out.write(f"MOTION\nFrames: {channel_values.shape[0]}\nFrame Time: {1.0 / fps!r}\n")
        for row in channel_values.tolist():
            out.write(" ".join(map(repr, row)))
            out.write("\n")


def _write_joint(out, skeleton: Skeleton, joint: int, depth: int) -> None:
    pad = "\t" * depth
    if skeleton.end_sites[joint]:
        out.write(f"{pad}End Site\n")
    else:
        keyword = "ROOT" if joint == 0 else "JOINT"
        out.write(f"{pad}{keyword} {skeleton.names[joint]}\n")
    out.write(f"{pad}{{\n")
    offset = " ".join(repr(float(v)) for v in skeleton.offsets[joint])
    out.write(f"{pad}\tOFFSET {offset}\n")
    if not skeleton.end_sites[joint]:
        chans = skeleton.channels[joint]
        out.write(f"{pad}\tCHANNELS {len(chans)} {' '.join(chans)}\n")
    for child in skeleton.children(joint):
        _write_joint(out, skeleton, child, depth + 1)
    out.write(f"{pad}}}\n")
