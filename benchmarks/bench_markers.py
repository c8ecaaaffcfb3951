"""The body derived from markers (``motionscope.markers``, docs/markers.md), on real recordings.

1. **Segment lengths.** For every C3D file of ``c3d/numediart`` (CMU and HDM05, Plug-in Gait
   with waist markers) and a sample of the UI-PRMD takes (every ``--every``-th file of
   ``correct/`` and ``incorrect/``), the spread of each bone's length over the take
   (std / mean, in per cent, over the frames where both ends are present) for the derived
   joint centres (the built-in sets: the lateral markers at the elbow, knee and ankle), for
   the same with those markers moved medially (``Medial``, a marker set file ``extends``-ing
   the built-in one), and for a plain marker-to-marker stick figure (the markers nearest each
   joint: ASI/FWT at the hip, KNE, ANK, TOE; SHO, ELB, WRA, FIN). A rigid bone keeps its
   length, so a smaller spread is a better joint-centre model. The same for OpenSim's TRC
   takes in ``trc/opensim`` (their sets, ``opensim-gait``, ``opensim-gait-static``,
   ``opensim-walk``, recognised from the labels; ``OPENSIM_STICKS`` names their stick figures'
   markers), derived against stick figure (no medial variant: those sets place the knee and
   ankle from marker pairs or clusters, or have one lateral marker without a marker above it).
2. **Speed.** ``motionscope.load`` of the longest numediart C3D (reading it with ezc3d, gap
   filling, joint centres, the derived skeleton, ``assemble``), against ``motionscope.load`` of
   the BVH that ``save`` writes of it (the same frames and joints), taking turns, each over
   ``--runs`` runs (median and spread; the ratio run by run); and deriving the body from the
   recording in memory alone.

Data: ``$MOTIONSCOPE_DATA`` or ``../shared/data`` beside the repository, read in place.

    python benchmarks/bench_markers.py [--every N] [--runs 5] [--only speed] [--write-results]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from results import REPO, commit, markdown_table, write_section, write_subsections
from timing import Spread, add_runs_option, goal, load_average, load_note, spread_time

import motionscope
from motionscope.io.marker_table import LAYOUTS
from motionscope.io.markers import read_markers
from motionscope.markers.body import motion_from_markers
from motionscope.markers.recording import MarkerRecording
from motionscope.markers.sets import base_label

DATA = Path(os.environ.get("MOTIONSCOPE_DATA", REPO.parent / "shared" / "data"))
PLUG_IN_GAIT = LAYOUTS["plug-in-gait"]
"""UI-PRMD's layout (its README): the order of its 39 markers, mm, Z up, 100 Hz."""
BONES = {  # bone: (joint roles of the derived body, markers of the stick figure; {s} = L or R, {h} = the hip marker)
    "thigh": (("hip", "knee"), ("{s}{h}", "{s}KNE")),
    "shank": (("knee", "ankle"), ("{s}KNE", "{s}ANK")),
    "foot": (("ankle", "toe"), ("{s}ANK", "{s}TOE")),
    "upper arm": (("shoulder", "elbow"), ("{s}SHO", "{s}ELB")),
    "forearm": (("elbow", "wrist"), ("{s}ELB", "{s}WRA")),
    "hand": (("wrist", "hand_tip"), ("{s}WRA", "{s}FIN")),
}


def spread_percent(a: np.ndarray, b: np.ndarray) -> float:
    """std / mean of ``|a - b|`` over the frames where both are present, per cent."""
    length = np.linalg.norm(a - b, axis=-1)
    length = length[np.isfinite(length)]
    return float(100 * length.std() / length.mean())


OPENSIM_STICKS = {  # marker set: the stick figure's marker at hip, knee, ankle, toe, shoulder, elbow, wrist ({s}: R. or L.)
    "opensim-gait-static": ("{s}ASIS", "{s}Knee.Lat", "{s}Ankle.Lat", "{s}Toe.Lat", "{s}Acromium", "{s}Elbow", "{s}Wrist.Lat"),
    "opensim-gait": ("{s}ASIS", "{s}Thigh.Rear", "{s}Heel", "{s}Toe.Lat", "{s}Acromium", "{s}Elbow", "{s}Wrist.Lat"),
    "opensim-walk": ("{s}ASIS", "{s}Knee", "{s}Ankle", "{s}Toe", "{s}Shoulder", "{s}Elbow", "{s}Wrist"),
}
"""The markers nearest each joint in OpenSim's sets (the walking takes have no knee or ankle
marker: the thigh's rear cluster marker, 16 mm from the lateral epicondyle in the static trial,
and the heel)."""
OPENSIM_BONES = ("thigh", "shank", "foot", "upper arm", "forearm")
"""The bones of ``BONES`` OpenSim's sets have (none has a hand marker)."""


def opensim_spreads(recording: MarkerRecording) -> tuple[str, dict[str, tuple[float, float]]]:
    """The marker set recognised and bone -> (derived, stick figure) spread of an OpenSim take,
    both sides pooled (their mean)."""
    motion = motion_from_markers(recording)
    marker_set = motion.source.markers.marker_set.value
    column = {label: k for k, label in enumerate(recording.labels)}
    hip, knee, ankle, toe, shoulder, elbow, wrist = OPENSIM_STICKS[marker_set]
    sticks = dict(zip(OPENSIM_BONES, ((hip, knee), (knee, ankle), (ankle, toe), (shoulder, elbow), (elbow, wrist))))
    result = {}
    for bone in OPENSIM_BONES:
        (a, b), (m, n) = BONES[bone][0], sticks[bone]
        derived = np.mean([spread_percent(motion.position(f"{side}_{a}"), motion.position(f"{side}_{b}")) for side in ("left", "right")])
        stick = np.mean([spread_percent(*(recording.positions[:, column[name.format(s=s)]] for name in (m, n))) for s in ("L.", "R.")])
        result[bone] = (float(derived), float(stick))
    return marker_set, result


def opensim_lengths() -> dict[str, tuple[str, int, dict[str, tuple[float, float]]]]:
    """Take -> (its marker set, frames, ``opensim_spreads``) for every TRC file of ``trc/opensim``."""
    takes = {}
    for path in sorted((DATA / "trc/opensim").glob("*.trc")):
        recording = read_markers(path)
        marker_set, spreads_ = opensim_spreads(recording)
        takes[path.name] = (marker_set, recording.n_frames, spreads_)
    return takes


def medial_set(folder: Path, base: str, shank: str) -> Path:
    """A marker set file: ``base`` with the elbow, knee and ankle markers moved medially."""
    path = folder / f"{base}-medial.toml"
    path.write_text(f'extends = "{base}"\n[joints]\n' + "".join(
        f'{side}_{joint} = {{ lateral = "{s}{lateral}", above = "{s}{above}" }}\n'
        for side, s in (("left", "L"), ("right", "R"))
        for joint, lateral, above in (("elbow", "ELB", "UPA"), ("knee", "KNE", "THI"), ("ankle", "ANK", shank))
    ))
    return path


def spreads(recording: MarkerRecording, folder: Path) -> dict[str, tuple[float, float, float]]:
    """Bone -> (derived, derived with medial offsets, stick figure) spread, both sides
    pooled (their mean)."""
    column = {base_label(label): k for k, label in enumerate(recording.labels)}
    base, hip, shank = ("plug-in-gait", "ASI", "TIB") if "LASI" in column else ("plug-in-gait-cmu", "FWT", "SHN")
    motions = [motion_from_markers(recording), motion_from_markers(recording, markers=medial_set(folder, base, shank))]
    marker = lambda name: recording.positions[:, column[name]]  # noqa: E731
    result = {}
    for bone, ((a, b), (m, n)) in BONES.items():
        derived = [
            np.mean([spread_percent(motion.position(f"{side}_{a}"), motion.position(f"{side}_{b}")) for side in ("left", "right")])
            for motion in motions
        ]
        stick = [spread_percent(marker(m.format(s=s, h=hip)), marker(n.format(s=s, h=hip))) for s in "LR"]
        result[bone] = (float(derived[0]), float(derived[1]), float(np.mean(stick)))
    return result


def segment_lengths(every: int) -> tuple[list[str], dict[str, dict[str, tuple[float, float, float]]]]:
    takes: dict[str, dict[str, tuple[float, float, float]]] = {}
    with tempfile.TemporaryDirectory() as folder:
        for path in sorted((DATA / "c3d/numediart").glob("*.c3d")):
            takes[path.name] = spreads(read_markers(path), Path(folder))
        prmd = sorted((DATA / "ui-prmd/vicon").glob("*/*.txt.gz"))[::every]
        pooled: dict[str, list[tuple[float, float, float]]] = {bone: [] for bone in BONES}
        for path in prmd:
            for bone, spread in spreads(read_markers(path, layout=PLUG_IN_GAIT), Path(folder)).items():
                pooled[bone].append(spread)
    takes[f"UI-PRMD, {len(prmd)} takes (mean)"] = {bone: tuple(np.mean(values, axis=0)) for bone, values in pooled.items()}
    return [p.name for p in prmd], takes


def speed(runs: int) -> dict:
    """Seconds of loading the C3D (reading and deriving the body), of loading its BVH, the two
    taking turns, and of deriving the body from the recording in memory, each over ``runs``
    after a warm-up."""
    start_load = load_average()
    path = max((DATA / "c3d/numediart").glob("*.c3d"), key=lambda p: read_markers(p).n_frames)
    recording = read_markers(path)
    derive = spread_time(lambda _: motion_from_markers(recording), runs)
    motion = motion_from_markers(recording)
    with tempfile.TemporaryDirectory() as folder:
        bvh = motionscope.save(motion, Path(folder) / "centres.bvh")
        pairs = []
        for _ in range(runs + 1):  # the first pair a warm-up
            started = time.perf_counter()
            motionscope.load(path)
            middle = time.perf_counter()
            motionscope.load(bvh)
            pairs.append((middle - started, time.perf_counter() - middle))
    c3d, load, ratio = (Spread.of(column) for column in zip(*((a, b, a / b) for a, b in pairs[1:]), strict=True))
    return {"file": path.name, "frames": recording.n_frames, "markers": len(recording.labels), "runs": runs,
            "joints": motion.skeleton.n_joints, "derive_s": derive, "load_c3d_s": c3d, "load_bvh_s": load, "ratio": ratio,
            "loads": load_note(start_load)}


def speed_report(timing: dict) -> list[str]:
    return [
        "## Speed",
        "",
        f"`python benchmarks/bench_markers.py {' '.join(sys.argv[1:])}` (commit {commit()}). "
        f"`motionscope.load` of {timing['file']} ({timing['frames']} frames, {timing['markers']} markers, {timing['joints']} "
        f"joints; reading the C3D and deriving the body): {timing['load_c3d_s']:.3f} s; `motionscope.load` of the BVH `save` "
        f"writes of it (same frames and joints): {timing['load_bvh_s']:.3f} s; the C3D's over the BVH's, run by run: "
        f"{timing['ratio']:.2f}x (goal below 1: {goal(timing['ratio'], 1.0)}). Deriving the body from the recording in "
        f"memory alone: {timing['derive_s']:.3f} s. Medians of {timing['runs']} runs after a warm-up (the two loads taking "
        f"turns), in square brackets the spread over the runs (min-max). {timing['loads']}",
        "",
    ]


def opensim_report(takes: dict) -> list[str]:
    """The OpenSim subsection's lines: per take, each bone's derived / stick figure spread."""
    rows = [[name, marker_set, str(frames)] + [f"{d:.1f} / {s:.1f}" for d, s in spreads_.values()]
            for name, (marker_set, frames, spreads_) in takes.items()]
    mean = {bone: np.mean([spreads_[bone] for _, _, spreads_ in takes.values()], axis=0) for bone in OPENSIM_BONES}
    rows.append(["mean of the rows", "", ""] + [f"**{d:.1f}** / {s:.1f}" for d, s in mean.values()])
    return [
        "## Segment lengths: OpenSim's TRC takes",
        "",
        "Every `.trc` of `trc/opensim`, its marker set recognised from the labels; each cell *derived* / *stick figure* "
        "(std / mean of the bone's length over the take, %, left and right averaged). The stick figure joins the markers "
        "nearest each joint: ASIS; Knee.Lat (static trial), Thigh.Rear (the walking and running takes, which have no knee "
        "marker) or Knee; Ankle.Lat, Heel (no ankle marker) or Ankle; Toe.Lat or Toe; Acromium or Shoulder; Elbow; "
        "Wrist.Lat or Wrist. No set has a hand marker, so no hand bone; no medial variant (the knee and ankle come from "
        "marker pairs or clusters, or from one lateral marker with none above it).",
        "",
        *markdown_table(["take", "marker set", "frames", *OPENSIM_BONES], rows),
        "",
    ]


def report(takes: dict, opensim: dict, timing: dict, every: int) -> str:
    header = ["take"] + list(BONES)
    rows = [[name] + [f"{d:.1f} / {m:.1f} / {s:.1f}" for d, m, s in spreads_.values()] for name, spreads_ in takes.items()]
    mean = {bone: np.mean([t[bone] for t in takes.values()], axis=0) for bone in BONES}
    rows.append(["mean of the rows"] + [f"**{d:.1f}** / {m:.1f} / {s:.1f}" for d, m, s in mean.values()])
    lines = [
        "# Markers",
        "",
        f"`python benchmarks/bench_markers.py --every {every} --write-results` (commit {commit()}). "
        "The body derived from markers (docs/markers.md).",
        "",
        "## Segment lengths",
        "",
        "Spread of each bone's length over the take (std / mean, %, left and right averaged), each cell "
        "*derived* / *derived with medial offsets* / *stick figure*: the derived joint centres (built-in sets: "
        "Harrington hips, Rab shoulders, wrist pairs' midpoints, the lateral markers at elbow, knee and ankle), "
        "the same with the elbow, knee and ankle markers moved medially (`Medial`), and a plain marker-to-marker "
        f"stick figure (ASI or FWT, KNE, ANK, TOE; SHO, ELB, WRA, FIN). UI-PRMD: every {every}th take of "
        "correct/ and incorrect/.",
        "",
        *markdown_table(header, rows),
        "",
        *opensim_report(opensim),
        *speed_report(timing),
    ]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--every", type=int, default=10, help="every N-th UI-PRMD take (default 10)")
    parser.add_argument("--write-results", action="store_true", help="write the Markers section of RESULTS.md")
    parser.add_argument("--only", choices=["speed"], help="measure and write only the speed part, keeping the others")
    add_runs_option(parser, what="timed runs of deriving and of loading in the speed part")
    args = parser.parse_args()
    timing = speed(args.runs)
    if args.only == "speed":
        text = "\n".join(["# Markers", "", *speed_report(timing)])
        print(text)
        if args.write_results:
            write_subsections(text, keep_head=True)
        return
    _, takes = segment_lengths(args.every)
    text = report(takes, opensim_lengths(), timing, args.every)
    print(text)
    if args.write_results:
        write_section(text)


if __name__ == "__main__":
    main()
