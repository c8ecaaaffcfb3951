"""Acclaim ASF/AMC, the source format of the CMU motion-capture database.

The ASF describes the skeleton as bones: each has a ``direction`` (unit vector, global rest
frame), a ``length``, an ``axis`` (the bone's joint frame ``C``, three angles about X, Y, Z
composed in the order its token names) and the ``dof`` its AMC lines carry. The AMC lists,
frame by frame, every moving bone with one value per dof.

Mapped onto the generic ``Skeleton``:

* one joint per bone, placed at the bone's start (its parent bone's end), so joint ``b``'s
  offset is its parent bone's ``direction * length``; the root joint is ``root`` (offset: the
  ASF root ``position``, replaced by the AMC's translation) and its children start at it;
* every leaf bone gets an end site ``<bone>_end`` at its own ``direction * length``;
* joint ``b`` rotates by ``C @ Mdof @ C.T`` with ``Mdof`` the dof rotations about fixed axes in
  the order of the bone's axis token (``XYZ``: ``Rz @ Ry @ Rx``); the root in the order of the
  rotation tokens of its ``order`` line, its ``C`` from ``orientation``. ``Skeleton.axes`` holds
  ``C`` and ``rotation_orders`` the intrinsic order, which is the reverse;
* channels follow the dof (root: ``order``) listing, spelled as in BVH (``rx`` -> ``Xrotation``,
  ``tx`` -> ``Xposition``), always in degrees.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from motionscope.errors import MotionFileNotFoundError, MotionFormatError, OptionError
from motionscope.io.compressed import read_text
from motionscope.motion import Decided
from motionscope.raw import RawMotion, implausible_fps, shown
from motionscope.skeleton import ROTATION_CHANNELS, Skeleton

CMU_FPS = 120.0
INCH_M = 0.0254
MAX_LENGTH = 1e6  # ASF units: a bone or root position farther than this is no body
_DOF_CHANNELS = {
    "tx": "Xposition", "ty": "Yposition", "tz": "Zposition",
    "rx": "Xrotation", "ry": "Yrotation", "rz": "Zrotation",
}  # fmt: skip


@dataclass(frozen=True, eq=False)
class AsfSkeleton:
    """An ASF file mapped onto the generic skeleton.

    Attributes:
        path: the ASF file.
        skeleton: root, bones (each at its start) and leaf end sites, parents first; offsets
            in ASF length units, Y up as CMU records.
        length: the ``:units length`` multiplier: ASF lengths are inches times it (CMU: 0.45).
        length_stated: whether the file states ``length`` (else 1 is assumed).
        angle: ``"deg"`` or ``"rad"``, the unit of the ASF's angles and of the AMC's values
            unless the AMC declares its own.
    """

    path: str
    skeleton: Skeleton
    length: float
    length_stated: bool
    angle: str

    @property
    def metres_per_unit(self) -> float:
        return INCH_M / self.length

    @property
    def units(self) -> Decided[str]:
        size = f"1 unit = {INCH_M} m / {self.length:g} = {self.metres_per_unit:.6g} m"
        if self.length_stated:
            return Decided("asf", "read", f"ASF :units length {self.length:g}: inches x length; {size}")
        return Decided("asf", "default", f"ASF states no :units length; taken as 1 (inches): {size}")


@dataclass
class _Bone:
    name: str
    line: int
    direction: np.ndarray | None = None
    length: float | None = None
    axis_angles: np.ndarray | None = None  # about X, Y, Z; composed in axis_order
    axis_order: str = "XYZ"
    dofs: tuple[str, ...] = ()

    def frame(self, degrees: bool) -> np.ndarray:
        """``C``, ``(3, 3)``: the axis angles as fixed-axis rotations in ``axis_order``, each
        turn applied after (left of) the ones before it (``XYZ``: ``Rz @ Ry @ Rx``)."""
        frame = np.eye(3)
        if self.axis_angles is None:
            return frame
        by_axis = dict(zip("XYZ", np.radians(self.axis_angles) if degrees else self.axis_angles))
        for axis in self.axis_order:
            frame = _turn_about(axis, float(by_axis[axis])) @ frame
        return frame


def _turn_about(axis: str, angle: float) -> np.ndarray:
    """``(3, 3)``: a turn of ``angle`` radians about the ``X``, ``Y`` or ``Z`` axis (a bone's
    axis is three of them, so numpy does it: scipy's ``Rotation`` would add 0.09 s of import
    to reading an ASF)."""
    a = "XYZ".index(axis)
    b, c = (a + 1) % 3, (a + 2) % 3
    cos, sin = math.cos(angle), math.sin(angle)
    turn = np.eye(3)
    turn[b, b], turn[c, b], turn[b, c], turn[c, c] = cos, sin, -sin, cos
    return turn


def _lines(path: Path, what: str) -> list[str]:
    return read_text(path, f"{what} ").splitlines()


def read_asf(path: str | os.PathLike[str]) -> AsfSkeleton:
    """Parse an ASF skeleton file (``mass``, ``limits`` and ``:documentation`` are ignored)."""
    path = Path(path)
    lines = _lines(path, "ASF skeleton")
    section = ""
    seen: set[str] = set()
    length, length_stated, angle = 1.0, False, "deg"
    root = _Bone("root", 0)
    root_position = np.zeros(3)
    bones: dict[str, _Bone] = {}
    bone: _Bone | None = None
    hierarchy: list[tuple[int, list[str]]] = []

    def numbers(tokens: list[str], count: int, line: int, limit: float = MAX_LENGTH) -> np.ndarray:
        """The ``count`` finite numbers, each at most ``limit`` in size, after the keyword
        ``tokens[0]``."""
        values = tokens[1 : count + 1]
        try:
            if len(values) == count:
                parsed = np.array([float(v) for v in values])
                if np.all(np.abs(parsed) <= limit):
                    return parsed
        except ValueError:
            pass
        found = shown(" ".join(tokens[1:])) or "nothing"
        raise MotionFormatError(
            path,
            f"'{shown(tokens[0])}': expected {count} finite number(s) of at most {limit:g}, found '{found}'",
            line=line,
        )

    for line, text in enumerate(lines, start=1):
        # '#' starts a comment; parentheses and commas are whitespace (Acclaim's rule)
        text = text.split("#", 1)[0].replace("(", " ").replace(")", " ").replace(",", " ")
        tokens = text.split()
        if not tokens:
            continue
        key = tokens[0].lower()
        if key.startswith(":"):
            section = key
            seen.add(key)
        elif section == ":units":
            if key == "length":
                length, length_stated = float(numbers(tokens, 1, line)[0]), True
                if not length > 0 or not math.isfinite(INCH_M / length):
                    raise MotionFormatError(path, "':units length': expected a positive finite number", line=line)
            elif key == "angle":
                angle = tokens[1].lower() if len(tokens) > 1 else ""
                if angle not in ("deg", "rad"):
                    raise MotionFormatError(path, "':units angle': expected 'deg' or 'rad'", line=line)
        elif section == ":root":
            if key == "order":
                root.dofs = tuple(t.lower() for t in tokens[1:])
                _check_dofs(path, root.dofs, line, translations=True)
            elif key == "axis":
                root.axis_order = _axis_order(path, tokens[1:2], line)
            elif key == "position":
                root_position = numbers(tokens, 3, line)
            elif key == "orientation":
                root.axis_angles = numbers(tokens, 3, line)
        elif section == ":bonedata":
            if key == "begin":
                bone = _Bone("", line)
            elif bone is None:
                raise MotionFormatError(path, f"expected 'begin' of a bone, found '{shown(tokens[0])}'", line=line)
            elif key == "end":
                if not bone.name or bone.direction is None or bone.length is None:
                    raise MotionFormatError(
                        path, "bone ends without a name, direction and length: expected all three", line=line
                    )
                if bone.name in bones or bone.name == "root":
                    raise MotionFormatError(path, f"bone '{shown(bone.name)}' is defined twice", line=line)
                bones[bone.name] = bone
                bone = None
            elif key == "name":
                bone.name = tokens[1] if len(tokens) > 1 else ""
            elif key == "direction":
                bone.direction = numbers(tokens, 3, line)
            elif key == "length":
                bone.length = float(numbers(tokens, 1, line)[0])
                if bone.length < 0:
                    message = f"'length' is {bone.length:g}: expected a length of 0 or more"
                    raise MotionFormatError(path, message, line=line)
            elif key == "axis":
                bone.axis_angles = numbers(tokens, 3, line)
                bone.axis_order = _axis_order(path, tokens[4:5], line)
            elif key == "dof":
                bone.dofs = tuple(t.lower() for t in tokens[1:])
                _check_dofs(path, bone.dofs, line, translations=False)
        elif section == ":hierarchy" and key not in ("begin", "end"):
            hierarchy.append((line, tokens))

    for required in (":root", ":bonedata", ":hierarchy"):
        if required not in seen:
            raise MotionFormatError(
                path,
                f"no {required} section: expected the sections :root, :bonedata and :hierarchy",
                line=max(len(lines), 1),
            )
    skeleton = _skeleton(path, root, root_position, bones, hierarchy, degrees=angle == "deg")
    return AsfSkeleton(str(path), skeleton, length, length_stated, angle)


def _axis_order(path: Path, token: list[str], line: int) -> str:
    order = token[0].upper() if token else ""
    if sorted(order) != ["X", "Y", "Z"]:
        raise MotionFormatError(path, f"expected an axis order such as XYZ, found '{shown(order)}'", line=line)
    return order


def _check_dofs(path: Path, dofs: tuple[str, ...], line: int, translations: bool) -> None:
    """Bones rotate (``rx ry rz``); only the root also translates (``tx ty tz``)."""
    allowed = ("tx", "ty", "tz", "rx", "ry", "rz") if translations else ("rx", "ry", "rz")
    for dof in dofs:
        if dof == "l":
            raise MotionFormatError(path, "dof 'l' (bone stretch) is not supported", line=line)
        if dof not in allowed:
            raise MotionFormatError(
                path,
                f"unsupported dof '{shown(dof)}': expected one of {', '.join(allowed)}"
                + ("" if translations else " (only the root translates)"),
                line=line,
            )


def _skeleton(
    path: Path,
    root: _Bone,
    root_position: np.ndarray,
    bones: dict[str, _Bone],
    hierarchy: list[tuple[int, list[str]]],
    degrees: bool,
) -> Skeleton:
    """Joints depth-first from the root, children in :hierarchy order, leaf end sites last."""
    children: dict[str, list[str]] = {}
    attached: set[str] = set()
    for line, (parent, *kids) in hierarchy:
        for name in (parent, *kids):
            if name != "root" and name not in bones:
                raise MotionFormatError(
                    path, f":hierarchy names bone '{shown(name)}': expected a bone from :bonedata", line=line
                )
        for kid in kids:
            if kid == "root" or kid in attached:
                raise MotionFormatError(path, f"bone '{shown(kid)}' has a second parent in :hierarchy", line=line)
            attached.add(kid)
        children.setdefault(parent, []).extend(kids)
    for bone in bones.values():
        if bone.name not in attached:
            raise MotionFormatError(
                path, f"bone '{shown(bone.name)}' is not attached: expected it in :hierarchy", line=bone.line
            )

    names, parents, offsets, channels, end_sites, orders, axes = [], [], [], [], [], [], []

    def add(name, parent, offset, dofs, order, frame, end_site=False) -> int:
        names.append(name)
        parents.append(parent)
        offsets.append(offset)
        channels.append(tuple(_DOF_CHANNELS[d] for d in dofs))
        end_sites.append(end_site)
        orders.append(order)
        axes.append(frame)
        return len(names) - 1

    pending: list[tuple[_Bone, int, np.ndarray]] = [(root, -1, root_position)]
    while pending:  # an explicit stack, so the depth of a skeleton is not limited by Python's
        bone, above, offset = pending.pop()
        if bone is root:  # fixed-axis rotations in the order the root's order line lists them
            fixed = "".join(d[1].upper() for d in bone.dofs if d[0] == "r")
        else:  # in the order of the bone's axis token, for the dofs it has
            fixed = "".join(a for a in bone.axis_order if f"r{a.lower()}" in bone.dofs)
        joint = add(bone.name, above, offset, bone.dofs, fixed[::-1], bone.frame(degrees))
        if bone is root or bone.direction is None or bone.length is None:  # bones have both ('end')
            end = np.zeros(3)
        else:
            end = bone.direction * bone.length
        kids = children.get(bone.name, [])
        if bone is not root and not kids:
            add(f"{bone.name}_end", joint, end, (), "", np.eye(3), end_site=True)
        pending.extend((bones[kid], joint, end) for kid in reversed(kids))
    placed = set(names)
    for bone in bones.values():
        if bone.name not in placed:
            raise MotionFormatError(
                path,
                f"bone '{shown(bone.name)}' is not connected to the root: expected a chain of "
                ":hierarchy lines from root to it (a loop?)",
                line=bone.line,
            )
    return Skeleton(
        names=tuple(names),
        parents=np.array(parents),
        offsets=np.array(offsets),
        channels=tuple(channels),
        end_sites=np.array(end_sites),
        rotation_orders=tuple(orders),
        axes=np.array(axes),
    )


class SkeletonNeeded(MotionFormatError):
    """An AMC motion needs its ASF skeleton passed: none was found beside it, or the ASF was
    given as the motion. The message spells the way to pass it for Python (``skeleton=``);
    ``on_command_line()`` gives the same error spelled for the CLI (``--skeleton``), and
    ``in_a_corpus()`` for a take of ``batch`` or ``match``, whose table serves both."""

    def __init__(
        self, path: str | os.PathLike[str], template: str, asf: str = "SKELETON.asf", *, cli: str | None = None, way: str | None = None
    ) -> None:
        self.given, self.template, self.asf, self.flag = path, template, asf, cli
        option = way or (f"{cli} {asf}" if cli else f"skeleton='{asf}'")
        super().__init__(path, template.format(option=option))

    def in_a_corpus(self) -> SkeletonNeeded:
        """The error as a corpus's errors table tells it, read from Python and from the command
        line alike: both spellings, and the skeleton put beside the AMC, as a corpus of
        several actors' takes has it."""
        way = f"--skeleton {self.asf} (skeleton='{self.asf}' in Python), or put it beside the AMC"
        return type(self)(self.given, self.template, self.asf, way=way)

    def on_command_line(self, flag: str | None = None) -> SkeletonNeeded:
        """The error naming the command line's option: ``flag`` (``--take-skeleton``), the one
        it already names, or ``--skeleton``."""
        return type(self)(self.given, self.template, self.asf, cli=flag or self.flag or "--skeleton")


class SkeletonNotFoundError(SkeletonNeeded, MotionFileNotFoundError):
    """No ASF skeleton beside an AMC motion, and none was given."""


def default_asf(amc_path: str | os.PathLike[str]) -> Path:
    """The ASF beside an AMC, as users name them: the longest ASF whose name (without
    ``.asf``) starts the AMC's (``02_01.amc`` -> ``02.asf``, ``HDM_dg_06-03_03_120.amc`` ->
    ``HDM_dg.asf``), else the only ASF in the folder."""
    amc_path = Path(amc_path)
    folder = amc_path.parent
    found = sorted(p for p in folder.iterdir() if p.suffix.lower() == ".asf" and p.is_file())
    named = [p for p in found if amc_path.stem.startswith(p.stem)]
    if named:
        return max(named, key=lambda p: len(p.stem))
    if len(found) == 1:
        return found[0]
    if found:
        reason = f"none of the .asf files beside it ({shown(', '.join(p.name for p in found))}) fits"
    else:
        reason = "there is no .asf beside it"
    raise SkeletonNotFoundError(
        amc_path,
        _literal(
            f"no skeleton found: expected an .asf whose name starts '{shown(amc_path.stem)}', or the "
            f"only .asf in the folder; {reason}. Pass the skeleton with "
        )
        + "{option}",
    )


def _literal(text: str) -> str:
    """``text`` safe inside a ``str.format`` template (file names may hold braces)."""
    return text.replace("{", "{{").replace("}", "}}")


def read_asf_amc(
    amc_path: str | os.PathLike[str],
    skeleton: str | os.PathLike[str] | AsfSkeleton | None = None,
    fps: float | None = None,
) -> RawMotion:
    """Read an AMC motion with its ASF skeleton.

    Args:
        amc_path: the ``.amc`` file.
        skeleton: the ``.asf`` (or an already read ``AsfSkeleton``); default: ``default_asf``.
        fps: frames per second; AMC stores none, so CMU's 120 is the default.

    Returns:
        ``RawMotion`` with ``(F, C)`` channel values: root translation in ASF units, rotations
        in degrees, columns in the skeleton's channel layout.
    """
    amc_path = Path(amc_path)
    if not amc_path.is_file():
        raise MotionFileNotFoundError(amc_path, "no such AMC file")
    if not isinstance(skeleton, AsfSkeleton):
        skeleton = read_asf(default_asf(amc_path) if skeleton is None else skeleton)
    if fps is None:
        rate = Decided(CMU_FPS, "default", "AMC stores no frame rate; CMU captures at 120 fps")
    elif implausible_fps(fps):
        raise OptionError(f"fps {implausible_fps(fps)}")
    else:
        rate = Decided(float(fps), "given")
    return RawMotion(
        skeleton=skeleton.skeleton,
        channel_values=_read_amc(amc_path, skeleton),
        fps=rate,
        path=str(amc_path),
        format="asf/amc",
        units=skeleton.units,
        metres_per_unit=skeleton.metres_per_unit,
    )


def _read_amc(path: Path, asf: AsfSkeleton) -> np.ndarray:
    """``(F, C)`` channel values; one line per bone per frame, in any bone order."""
    lines = _lines(path, "AMC motion")
    skel = asf.skeleton
    slots = {skel.names[j]: (j, len(c)) for j, c in enumerate(skel.channels) if not skel.end_sites[j]}
    moving = [j for j, c in enumerate(skel.channels) if c]
    angle = asf.angle
    tokens_out: list[str] = []
    frame: list[list[str] | None] | None = None
    frame_line = frame_number = frames = 0

    def close_frame(bone_values: list[list[str] | None]) -> None:
        missing = [skel.names[j] for j in moving if bone_values[j] is None]
        if missing:
            raise MotionFormatError(
                path,
                f"frame {frame_number} has no line for bone(s) {shown(', '.join(missing))}: "
                "expected one line per bone with dof in every frame",
                line=frame_line,
                frame=frames - 1,
            )
        for j in moving:
            tokens_out.extend(bone_values[j] or ())

    for line, text in enumerate(lines, start=1):
        tokens = text.split()
        if not tokens or tokens[0].startswith("#"):
            continue
        head = tokens[0]
        if frame is None and head.startswith(":"):
            angle = {":DEGREES": "deg", ":RADIANS": "rad"}.get(head.upper(), angle)
            continue
        if len(tokens) == 1 and head.isascii() and head.isdigit():
            if len(head) > 18:  # int() would refuse past 4,300 digits
                raise MotionFormatError(path, f"frame number {shown(head)}: expected at most 18 digits", line=line)
            if frame is not None:
                close_frame(frame)
                if int(head) != frame_number + 1:
                    raise MotionFormatError(
                        path,
                        f"frame number {shown(head)} follows {frame_number}: expected {frame_number + 1}",
                        line=line,
                    )
            frame, frame_line, frame_number = [None] * skel.n_joints, line, int(head)
            frames += 1
            continue
        if frame is None:
            raise MotionFormatError(path, f"expected a frame number, found '{shown(head)}'", line=line)
        slot = slots.get(head)
        if slot is None:
            raise MotionFormatError(
                path,
                f"bone '{shown(head)}' is not in the skeleton {asf.path}: "
                "expected a bone of the ASF (wrong skeleton for this motion?)",
                line=line,
            )
        joint, count = slot
        if len(tokens) - 1 != count:
            dofs = " ".join(skel.channels[joint]) or "none"
            raise MotionFormatError(
                path,
                f"bone '{shown(head)}' has {len(tokens) - 1} values: expected {count} ({dofs})",
                line=line,
            )
        if frame[joint] is not None:
            raise MotionFormatError(path, f"bone '{shown(head)}' appears twice in frame {frame_number}", line=line)
        frame[joint] = tokens[1:]
    if frame is None:
        raise MotionFormatError(path, "no frames: expected a frame number after the header", line=max(len(lines), 1))
    close_frame(frame)
    try:
        values = np.array(tokens_out, dtype=np.float64).reshape(frames, skel.n_channels)
    except ValueError:
        raise _non_numeric(path, lines) from None
    if angle == "rad":
        layout = [c for chans in skel.channels for c in chans]
        rotations = [i for i, c in enumerate(layout) if c in ROTATION_CHANNELS]
        with np.errstate(over="ignore"):  # a value past 1.7e306 rad becomes inf, named by assemble
            values[:, rotations] = np.degrees(values[:, rotations])
    return values


def _non_numeric(path: Path, lines: list[str]) -> MotionFormatError:
    """The error for the first value that is not a number (only on the error path)."""
    for line, text in enumerate(lines, start=1):
        name, *values = text.split() or ["#"]
        if name[0] in "#:":
            continue
        for position, token in enumerate(values, start=1):
            try:
                float(token)
            except ValueError:
                return MotionFormatError(
                    path, f"value {position} of bone '{shown(name)}' is '{shown(token)}': expected a number", line=line
                )
    return MotionFormatError(path, "the frame values could not be read as numbers", line=max(len(lines), 1))
