"""Marker sets: which markers make which joint centre, and recognising a set from the labels.

A marker set names the four pelvis corners (each the mean of one or more markers) and, for
every joint, a construction (``motionscope.markers.centres``):

* ``Mean(markers)``: the mean of the markers (a head from its four markers, a wrist from the
  two wrist markers, a knee from its two epicondyle markers);
* ``BelowAcromion(marker)``: a shoulder centre below the acromion marker (Rab et al. 2002);
* ``Medial(lateral, above, share)``: a lateral marker (a knee, ankle or elbow marker) moved
  towards the joint's middle by ``share`` of the pelvis width (for marker set files: the
  built-in sets use the lateral markers themselves, whose bone lengths vary less over a take:
  benchmarks/RESULTS.md, "Markers");
* ``HARRINGTON``: a hip centre from the pelvis (Harrington et al. 2007), the default for hips;
* ``InThorax(up, front)``: a joint fixed in the thorax's frame, for a set without the joint's
  markers (``opensim-walk``'s head, above and before the neck).

Joints: ``back`` (thorax centre), ``neck`` (top of the thorax, where the collars start),
``head``, and ``left_``/``right_`` + ``shoulder``, ``elbow``, ``wrist``, ``hip``, ``knee``,
``ankle``; optionally ``hand_tip`` and ``toe``. Labels are matched without a subject prefix
(``Male:LFWT`` is ``LFWT``) and in any case.

A set is given by name (``BUILT_IN``) or as a TOML file (``read_marker_set``; the format is in
docs/markers.md), else recognised from the labels (``recognise``): the built-in set all of
whose required markers are present, the one using most markers if several are (the first in
``BUILT_IN``'s order on a tie).
"""

from __future__ import annotations

import os
import tomllib
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

from motionscope.errors import MotionFormatError, OptionError

SIDES = ("left", "right")
PELVIS_CORNERS = ("left_front", "right_front", "left_back", "right_back")
REQUIRED_JOINTS = ("back", "neck", "head") + tuple(
    f"{side}_{part}" for side in SIDES for part in ("shoulder", "elbow", "wrist", "hip", "knee", "ankle")
)
OPTIONAL_JOINTS = tuple(f"{side}_{part}" for side in SIDES for part in ("hand_tip", "toe"))
JOINTS = REQUIRED_JOINTS + OPTIONAL_JOINTS

KNEE_SHARE = 0.22
"""Knee marker to knee centre, as a share of the pelvis (inter-ASIS) width: half an adult's
femoral epicondylar width (about 95 mm) plus a marker's radius (7 mm), over a typical adult
inter-ASIS width of 250 mm."""
ANKLE_SHARE = 0.17
"""Ankle marker to ankle centre: half a bimalleolar width (about 70 mm) plus 7 mm, over 250 mm."""
ELBOW_SHARE = 0.16
"""Elbow marker to elbow centre: half a humeral epicondylar width (about 65 mm) plus 7 mm, over 250 mm."""


@dataclass(frozen=True)
class Mean:
    """The joint is the mean of these markers."""

    markers: tuple[str, ...]


@dataclass(frozen=True)
class BelowAcromion:
    """A shoulder centre below its acromion marker (Rab et al. 2002)."""

    marker: str


@dataclass(frozen=True)
class Medial:
    """A lateral marker moved towards the joint's middle by ``share`` of the pelvis width,
    square to the segment (``above``: a marker higher up the same side of the segment)."""

    lateral: str
    above: str
    share: float


@dataclass(frozen=True)
class Harrington:
    """A hip centre from the pelvis corners by Harrington et al.'s (2007) regression."""


HARRINGTON = Harrington()


@dataclass(frozen=True)
class InThorax:
    """The joint ``up`` and ``front`` shares of the back-to-neck length from the neck, in the
    thorax's frame (up: back to neck; front: square to it and to the line between the
    shoulders' first markers)."""

    up: float
    front: float


Construction = Mean | BelowAcromion | Medial | Harrington | InThorax

HEAD_IN_THORAX = InThorax(up=0.6, front=0.6)
"""A head centre from the neck (mid-acromion), as shares of the thorax's back-to-neck length
(back: midway from the sacrum to the sternum), for a set without head markers: on OpenSim's
gait takes, which have them (the temples' and top of head's mean), the head lies 0.46, 0.77 and
0.53 of it above the neck and 0.47, 0.54 and 0.75 before it (medians of subject01_static,
subject01_walk1, subject02_running; 1-26 mm from them within a take): their means, rounded,
place those takes' heads 48-66 mm (medians; 95th percentiles 69-95 mm) from their markers'."""


@dataclass(frozen=True)
class MarkerSet:
    """A marker set: its name, the markers of the pelvis corners, and each joint's construction."""

    name: str
    pelvis: Mapping[str, tuple[str, ...]]
    joints: Mapping[str, Construction]
    description: str = ""

    def markers_of(self, joint: str) -> tuple[str, ...]:
        """The markers joint ``joint`` is built from (not those of the joints it builds on)."""
        construction = self.joints[joint]
        if isinstance(construction, Mean):
            return construction.markers
        if isinstance(construction, BelowAcromion):
            return (construction.marker,)
        if isinstance(construction, Medial):
            return (construction.lateral, construction.above)
        return ()

    def required_markers(self) -> tuple[str, ...]:
        pelvis = [m for corner in PELVIS_CORNERS for m in self.pelvis[corner]]
        return tuple(dict.fromkeys(pelvis + [m for joint in REQUIRED_JOINTS for m in self.markers_of(joint)]))

    def all_markers(self) -> tuple[str, ...]:
        extra = [m for joint in OPTIONAL_JOINTS if joint in self.joints for m in self.markers_of(joint)]
        return tuple(dict.fromkeys(list(self.required_markers()) + extra))

    def rigid_groups(self) -> list[tuple[str, ...]]:
        """Markers that move together, to rebuild one from the others (``rigid``): the
        pelvis's and the head's (if it is a mean of three or more). Not the thorax's: the
        spine bends (rebuilt T10 was 6 cm off on a CMU walk, against 3 mm for a head marker)."""
        pelvis = tuple(dict.fromkeys(m for corner in PELVIS_CORNERS for m in self.pelvis[corner]))
        head = self.joints["head"]
        return [pelvis] + ([head.markers] if isinstance(head, Mean) and len(head.markers) >= 3 else [])

    def without(self, absent: set[str]) -> tuple[MarkerSet, list[str]]:
        """The set with markers never present in a take (``absent``, case-folded) left out of
        the means that have others, and a note for each mean so changed."""
        joints, notes = dict(self.joints), []
        for joint, construction in self.joints.items():
            if isinstance(construction, Mean):
                kept = tuple(m for m in construction.markers if m.casefold() not in absent)
                if kept and len(kept) < len(construction.markers):
                    joints[joint] = Mean(kept)
                    lost = ", ".join(m for m in construction.markers if m not in kept)
                    notes.append(f"{joint}: {lost} never present in the take, the mean of {', '.join(kept)}")
        return replace(self, joints=joints), notes

    def unmet(self, present: Iterable[str]) -> dict[str, tuple[str, ...]]:
        """Joint (or ``pelvis``) -> the markers it needs that are not in ``present``."""
        have = {name.casefold() for name in present}
        lacking = {}
        pelvis = [m for corner in PELVIS_CORNERS for m in self.pelvis[corner] if m.casefold() not in have]
        if pelvis:
            lacking["pelvis"] = tuple(pelvis)
        for joint in REQUIRED_JOINTS:
            absent = tuple(m for m in self.markers_of(joint) if m.casefold() not in have)
            if absent:
                lacking[joint] = absent
        return lacking


class UnknownMarkerSet(MotionFormatError):
    """The labels are no marker set motionscope knows, or lack markers the given set needs.

    ``missing`` maps each joint (or ``pelvis``) that could not be built to the markers it needs.
    """

    def __init__(self, path: str | None, message: str, missing: Mapping[str, tuple[str, ...]]) -> None:
        self.missing = dict(missing)
        super().__init__(path, message)


def base_label(label: str) -> str:
    """A label without its subject prefix: ``Male:LFWT`` -> ``LFWT``."""
    return label.rsplit(":", 1)[-1].strip()


def _plug_in_gait(name: str, corners: tuple[str, str, str, str], description: str) -> MarkerSet:
    joints: dict[str, Construction] = {
        "back": Mean(("C7", "T10", "CLAV", "STRN")),
        "neck": Mean(("C7", "CLAV")),
        "head": Mean(("LFHD", "RFHD", "LBHD", "RBHD")),
    }
    for side, s in (("left", "L"), ("right", "R")):
        joints |= {
            f"{side}_shoulder": BelowAcromion(f"{s}SHO"),
            f"{side}_elbow": Mean((f"{s}ELB",)),
            f"{side}_wrist": Mean((f"{s}WRA", f"{s}WRB")),
            f"{side}_hand_tip": Mean((f"{s}FIN",)),
            f"{side}_hip": HARRINGTON,
            f"{side}_knee": Mean((f"{s}KNE",)),
            f"{side}_ankle": Mean((f"{s}ANK",)),
            f"{side}_toe": Mean((f"{s}TOE",)),
        }
    return MarkerSet(name, dict(zip(PELVIS_CORNERS, ((c,) for c in corners))), joints, description)


def _qualisys_isb() -> MarkerSet:
    joints: dict[str, Construction] = {
        "back": Mean(("CV7", "TV8", "SNJ", "SXS")),
        "neck": Mean(("CV7", "SNJ")),
        "head": Mean(("L_HDF", "R_HDF", "L_HDB", "R_HDB")),
    }
    for side, s in (("left", "L_"), ("right", "R_")):
        joints |= {
            f"{side}_shoulder": BelowAcromion(f"{s}SAJ"),
            f"{side}_elbow": Mean((f"{s}HLE", f"{s}HME")),
            f"{side}_wrist": Mean((f"{s}RSP", f"{s}UHE")),
            f"{side}_hand_tip": Mean((f"{s}HM2", f"{s}HM5")),
            f"{side}_hip": HARRINGTON,
            f"{side}_knee": Mean((f"{s}FLE", f"{s}FME")),
            f"{side}_ankle": Mean((f"{s}FAL", f"{s}TAM")),
            f"{side}_toe": Mean((f"{s}FM1", f"{s}FM5")),
        }
    corners = (f"{s}_{b}" for b in ("IAS", "IPS") for s in "LR")
    return MarkerSet(
        "qualisys-isb", dict(zip(PELVIS_CORNERS, ((c,) for c in corners))), joints,
        "Qualisys's anatomical (ISB-named) full-body set: L_IAS, L_HLE, L_FME, ...",
    )


def _jyvaskyla() -> MarkerSet:
    joints: dict[str, Construction] = {
        "back": Mean(("Breastbone", "Back")),
        "neck": Mean(("Shoulder-L", "Shoulder-R")),
        "head": Mean(("Head-FL", "Head-FR", "Head-B")),
    }
    for side, s in (("left", "L"), ("right", "R")):
        joints |= {
            f"{side}_shoulder": BelowAcromion(f"Shoulder-{s}"),
            f"{side}_elbow": Mean((f"Elbow-{s}",)),
            f"{side}_wrist": Mean((f"Radius-{s}", f"Ulna-{s}")),
            f"{side}_hip": HARRINGTON,
            f"{side}_knee": Mean((f"Knee-{s}",)),
            f"{side}_ankle": Mean((f"Ankle-{s}",)),
            f"{side}_toe": Mean((f"Toe-{s}",)),
        }
    corners = ("Hip-FL", "Hip-FR", "Hip-BL", "Hip-BR")
    return MarkerSet(
        "jyvaskyla", dict(zip(PELVIS_CORNERS, ((c,) for c in corners))), joints,
        "the 27-marker Qualisys set of the University of Jyväskylä's dance recordings: Head-FL, Hip-BR, Radius-L, ...",
    )


def _opensim_gait(static: bool) -> MarkerSet:
    """OpenSim's gait models' set (gait2354, gait2392: subject01_walk1.trc); ``static``: with
    the static trial's epicondyle and malleolus pairs. The walking takes have no knee or ankle
    marker: their knee is the midpoint of the thigh's rear and the shank's upper cluster
    marker (both lateral, either side of the knee: 16 and 32 mm from the static trial's lateral
    epicondyle markers), their ankle the midpoint of the heel and the midfoot's top (34 mm from
    the malleoli's midpoint, 25 mm below it)."""
    joints: dict[str, Construction] = {
        "back": Mean(("Sternum", "V.Sacral")),
        "neck": Mean(("R.Acromium", "L.Acromium")),
        "head": Mean(("R.Temple", "L.Temple", "Top.Head")),
    }
    for side, s in (("left", "L."), ("right", "R.")):
        joints |= {
            f"{side}_shoulder": BelowAcromion(f"{s}Acromium"),
            f"{side}_elbow": Mean((f"{s}Elbow",)),
            f"{side}_wrist": Mean((f"{s}Wrist.Med", f"{s}Wrist.Lat")),
            f"{side}_hip": HARRINGTON,
            f"{side}_knee": Mean((f"{s}Knee.Lat", f"{s}Knee.Med") if static else (f"{s}Thigh.Rear", f"{s}Shank.Upper")),
            f"{side}_ankle": Mean((f"{s}Ankle.Lat", f"{s}Ankle.Med") if static else (f"{s}Heel", f"{s}Midfoot.Sup")),
            f"{side}_toe": Mean((f"{s}Toe.Med", f"{s}Toe.Lat")),
        }
    pelvis = {"left_front": ("L.ASIS",), "right_front": ("R.ASIS",), "left_back": ("V.Sacral",), "right_back": ("V.Sacral",)}
    if static:
        return MarkerSet("opensim-gait-static", pelvis, joints,
                         "OpenSim's gait models' static trial: R.ASIS V.Sacral R.Knee.Lat R.Knee.Med R.Ankle.Lat ...")
    return MarkerSet("opensim-gait", pelvis, joints,
                     "OpenSim's gait models' set (gait2354): R.ASIS V.Sacral R.Thigh.Rear R.Shank.Upper R.Heel R.Acromium ...")


def _opensim_walk() -> MarkerSet:
    """OpenSim's example walk (motion_capture_walk.trc): one wrist marker a side, no head marker."""
    joints: dict[str, Construction] = {
        "back": Mean(("R.Clavicle", "L.Clavicle", "R.PSIS", "L.PSIS")),
        "neck": Mean(("R.Shoulder", "L.Shoulder")),
        "head": HEAD_IN_THORAX,
    }
    for side, s in (("left", "L."), ("right", "R.")):
        joints |= {
            f"{side}_shoulder": BelowAcromion(f"{s}Shoulder"),
            f"{side}_elbow": Mean((f"{s}Elbow",)),
            f"{side}_wrist": Mean((f"{s}Wrist",)),
            f"{side}_hip": HARRINGTON,
            f"{side}_knee": Mean((f"{s}Knee",)),
            f"{side}_ankle": Mean((f"{s}Ankle",)),
            f"{side}_toe": Mean((f"{s}Toe",)),
        }
    corners = ("L.ASIS", "R.ASIS", "L.PSIS", "R.PSIS")
    return MarkerSet(
        "opensim-walk", dict(zip(PELVIS_CORNERS, ((c,) for c in corners))), joints,
        "OpenSim's example walk (motion_capture_walk.trc): R.Shoulder R.Clavicle R.Wrist R.ASIS R.PSIS R.Knee R.Ankle ...",
    )


BUILT_IN: dict[str, MarkerSet] = {
    s.name: s
    for s in (
        _plug_in_gait("plug-in-gait", ("LASI", "RASI", "LPSI", "RPSI"),
                      "Vicon Plug-in Gait full body (LFHD ... LASI RASI LPSI RPSI ... LTOE), UI-PRMD's order"),
        _plug_in_gait("plug-in-gait-cmu", ("LFWT", "RFWT", "LBWT", "RBWT"),
                      "Plug-in Gait as CMU and HDM05 place it: waist LFWT RFWT LBWT RBWT"),
        _qualisys_isb(),
        _jyvaskyla(),
        _opensim_gait(static=True),
        _opensim_gait(static=False),
        _opensim_walk(),
    )
}
"""The marker sets motionscope knows, by name."""


def recognise(labels: Sequence[str], path: str | None = None) -> MarkerSet:
    """The built-in set all of whose required markers are among ``labels`` (prefixes
    stripped), the one using most of them if several are; ``UnknownMarkerSet`` if none is."""
    present = {base_label(label).casefold() for label in labels}
    complete = [s for s in BUILT_IN.values() if not s.unmet(present)]
    if complete:
        return max(complete, key=lambda s: sum(m.casefold() in present for m in s.all_markers()))
    nearest = max(BUILT_IN.values(), key=lambda s: _share_present(s, present))
    raise unknown_set(path, nearest, labels, recognised=False)


def _share_present(markers: MarkerSet, present: set[str]) -> float:
    """The share of ``markers``' required markers among ``present`` (case-folded labels)."""
    required = markers.required_markers()
    return sum(m.casefold() in present for m in required) / len(required)


FOUND_LISTED = 6
"""An unknown set's error lists the nearest set's markers found if they are at most this many."""


def unknown_set(path: str | None, nearest: MarkerSet, labels: Sequence[str], recognised: bool) -> UnknownMarkerSet:
    """The error for ``labels`` (as the file spells them) that lack markers of ``nearest``
    (the given set, or the nearest built-in): what the labels are, how many of the set's
    required markers they have, and which joints lack which markers."""
    present = {base_label(label).casefold() for label in labels}
    unmet = nearest.unmet(present)
    lacking = "; ".join(f"{joint} (needs {', '.join(markers)})" for joint, markers in unmet.items())
    found = [m for m in nearest.required_markers() if m.casefold() in present]
    what = f"lack markers of the marker set '{nearest.name}'" if recognised else (
        f"are no marker set motionscope knows ({', '.join(BUILT_IN)}); nearest: '{nearest.name}', "
        f"which finds {len(found)} of its {len(nearest.required_markers())} required markers"
        + (f" ({', '.join(found)})" if 0 < len(found) <= FOUND_LISTED else "")
    )
    subjects = Counter(label.rsplit(":", 1)[0].strip() for label in labels if ":" in label)
    of = f" ({', '.join(f'{subject}: {n}' for subject, n in subjects.items())})" if subjects else ""
    return UnknownMarkerSet(
        path,
        f"the {len(labels)} marker labels{of} {what}: could not find {lacking}. Map them with --markers FILE.toml "
        "(markers=FILE.toml): a [pelvis] table of left_front, right_front, left_back, right_back and a "
        '[joints] table such as left_knee = ["LKNEE_LAT", "LKNEE_MED"] (docs/markers.md, "Marker sets")',
        unmet,
    )


def marker_set(spec: str | os.PathLike[str]) -> MarkerSet:
    """A built-in set by name, or a TOML file's (``read_marker_set``)."""
    if isinstance(spec, str) and spec.strip().lower() in BUILT_IN:
        return BUILT_IN[spec.strip().lower()]
    path = Path(spec)
    if path.suffix.lower() == ".toml" or path.is_file():
        return read_marker_set(path)
    raise OptionError(f"marker set '{spec}' is neither one of {', '.join(BUILT_IN)} nor a .toml file")


def read_marker_set(path: str | os.PathLike[str]) -> MarkerSet:
    """A marker set from a TOML file: optional ``name`` and ``extends`` (a built-in set whose
    pelvis and joints it starts from), a ``[pelvis]`` table (corner -> marker or list of
    markers) and a ``[joints]`` table (joint -> marker, list of markers, ``"harrington"``,
    ``{acromion = M}`` or ``{lateral = M, above = M, share = S}``)."""
    path = Path(path)
    if not path.is_file():
        raise OptionError(f"marker set file '{path}' does not exist")
    try:
        table = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as error:
        raise OptionError(f"marker set file '{path}' is not valid TOML: {error}") from None
    unknown = set(table) - {"name", "extends", "description", "pelvis", "joints"}
    if unknown:
        raise OptionError(f"marker set file '{path}': unknown key(s) {', '.join(sorted(unknown))}")
    base = None
    if "extends" in table:
        base = BUILT_IN.get(str(table["extends"]).lower())
        if base is None:
            raise OptionError(f"marker set file '{path}': extends '{table['extends']}', not one of {', '.join(BUILT_IN)}")
    pelvis = dict(base.pelvis) if base else {}
    for corner, markers in dict(table.get("pelvis", {})).items():
        if corner not in PELVIS_CORNERS:
            raise OptionError(f"marker set file '{path}': [pelvis] {corner} is not one of {', '.join(PELVIS_CORNERS)}")
        pelvis[corner] = _marker_list(path, f"pelvis {corner}", markers)
    joints: dict[str, Construction] = dict(base.joints) if base else {side + "_hip": HARRINGTON for side in SIDES}
    for joint, value in dict(table.get("joints", {})).items():
        if joint not in JOINTS:
            raise OptionError(f"marker set file '{path}': [joints] {joint} is not one of {', '.join(JOINTS)}")
        joints[joint] = _construction(path, joint, value)
    lacking = [c for c in PELVIS_CORNERS if c not in pelvis] + [j for j in REQUIRED_JOINTS if j not in joints]
    if lacking:
        raise OptionError(f"marker set file '{path}' does not say how to build: {', '.join(lacking)}")
    name = str(table.get("name", path.stem))
    return MarkerSet(name, pelvis, joints, str(table.get("description", f"from {path.name}")))


def _marker_list(path: Path, what: str, value: object) -> tuple[str, ...]:
    markers = (value,) if isinstance(value, str) else value
    if not isinstance(markers, (list, tuple)) or not markers or not all(isinstance(m, str) for m in markers):
        raise OptionError(f"marker set file '{path}': {what} must be a marker name or a list of them")
    return tuple(markers)


def _construction(path: Path, joint: str, value: object) -> Construction:
    if value == "harrington":
        if not joint.endswith("_hip"):
            raise OptionError(f"marker set file '{path}': {joint} = 'harrington' is for hips only")
        return HARRINGTON
    if isinstance(value, dict):
        if set(value) == {"acromion"}:
            return BelowAcromion(_marker_list(path, joint, value["acromion"])[0])
        if {"lateral", "above"} <= set(value) <= {"lateral", "above", "share"}:
            share = value.get("share", {"knee": KNEE_SHARE, "ankle": ANKLE_SHARE}.get(joint.split("_")[-1], ELBOW_SHARE))
            if not isinstance(share, (int, float)) or not 0 <= share <= 1:
                raise OptionError(f"marker set file '{path}': {joint} share must be a number from 0 to 1")
            return Medial(str(value["lateral"]), str(value["above"]), float(share))
        raise OptionError(
            f"marker set file '{path}': {joint} must be markers, 'harrington', {{acromion = M}} or "
            "{lateral = M, above = M, share = S}"
        )
    return Mean(_marker_list(path, joint, value))
