"""The body derived from markers (``motionscope.markers``, docs/markers.md), on real recordings.

1. **Segment lengths.** For every C3D file of ``c3d/numediart`` (CMU and HDM05, Plug-in Gait
   with waist markers) and a sample of the UI-PRMD takes (every ``--every``-th file of
   ``correct/`` and ``incorrect/``), the spread of each bone's length over the take
   (std / mean, in per cent, over the frames where both ends are present) for the derived
   joint centres and for a plain marker-to-marker stick figure (the markers nearest each
   joint: ASI/FWT at the hip, KNE, ANK, TOE; SHO, ELB, WRA, FIN). A rigid bone keeps its
   length, so a smaller spread is a better joint-centre model.
2. **Speed.** Deriving the body of the longest numediart take from its recording in memory
   (gap filling, joint centres, the derived skeleton, ``assemble``), against loading the BVH
   that ``save`` writes of it (the same frames and joints). Reading the C3D itself is the
   readers' part.

Data: ``$MOTIONSCOPE_DATA`` or ``../shared/data`` beside the repository, read in place.

    python benchmarks/bench_markers.py [--every N] [--write-results]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from results import REPO, commit, markdown_table, write_section

sys.path.insert(0, str(REPO))
# The coordinator replaces these by motionscope.io's readers at merge.
from tests.marker_recordings import c3d_recording, ui_prmd_recording  # noqa: E402

import motionscope  # noqa: E402
from motionscope.markers.body import motion_from_markers  # noqa: E402
from motionscope.markers.recording import MarkerRecording  # noqa: E402
from motionscope.markers.sets import base_label  # noqa: E402

DATA = Path(os.environ.get("MOTIONSCOPE_DATA", REPO.parent / "shared" / "data"))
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


def spreads(recording: MarkerRecording, motion: motionscope.Motion) -> dict[str, tuple[float, float]]:
    """Bone -> (derived, stick figure) spread, both sides pooled (their mean)."""
    column = {base_label(label): k for k, label in enumerate(recording.labels)}
    hip = "ASI" if "LASI" in column else "FWT"
    marker = lambda name: recording.positions[:, column[name]]  # noqa: E731
    result = {}
    for bone, ((a, b), (m, n)) in BONES.items():
        derived = [spread_percent(motion.position(f"{side}_{a}"), motion.position(f"{side}_{b}")) for side in ("left", "right")]
        stick = [spread_percent(marker(m.format(s=s, h=hip)), marker(n.format(s=s, h=hip))) for s in "LR"]
        result[bone] = (float(np.mean(derived)), float(np.mean(stick)))
    return result


def segment_lengths(every: int) -> tuple[list[str], dict[str, dict[str, tuple[float, float]]]]:
    takes: dict[str, dict[str, tuple[float, float]]] = {}
    for path in sorted((DATA / "c3d/numediart").glob("*.c3d")):
        recording = c3d_recording(path)
        takes[path.name] = spreads(recording, motion_from_markers(recording))
    prmd = sorted((DATA / "ui-prmd/vicon").glob("*/*.txt.gz"))[::every]
    pooled: dict[str, list[tuple[float, float]]] = {bone: [] for bone in BONES}
    for path in prmd:
        recording = ui_prmd_recording(path)
        for bone, pair in spreads(recording, motion_from_markers(recording)).items():
            pooled[bone].append(pair)
    takes[f"UI-PRMD, {len(prmd)} takes (mean)"] = {bone: tuple(np.mean(pairs, axis=0)) for bone, pairs in pooled.items()}
    return [p.name for p in prmd], takes


def speed(runs: int) -> dict[str, float]:
    path = max((DATA / "c3d/numediart").glob("*.c3d"), key=lambda p: c3d_recording(p).n_frames)
    recording = c3d_recording(path)
    derive = []
    for _ in range(runs):
        start = time.perf_counter()
        motion = motion_from_markers(recording)
        derive.append(time.perf_counter() - start)
    with tempfile.TemporaryDirectory() as folder:
        bvh = motionscope.save(motion, Path(folder) / "centres.bvh")
        load = []
        for _ in range(runs):
            start = time.perf_counter()
            motionscope.load(bvh)
            load.append(time.perf_counter() - start)
    return {"file": path.name, "frames": recording.n_frames, "markers": len(recording.labels),
            "joints": motion.skeleton.n_joints, "derive_s": min(derive), "load_bvh_s": min(load)}


def report(takes: dict, timing: dict, every: int) -> str:
    header = ["take"] + [f"{bone} derived / stick" for bone in BONES]
    rows = [[name] + [f"{d:.1f} / {s:.1f}" for d, s in spreads_.values()] for name, spreads_ in takes.items()]
    mean = {bone: np.mean([t[bone] for t in takes.values()], axis=0) for bone in BONES}
    rows.append(["mean of the rows"] + [f"**{d:.1f}** / {s:.1f}" for d, s in mean.values()])
    lines = [
        "# Markers",
        "",
        f"`python benchmarks/bench_markers.py --every {every} --write-results` (commit {commit()}). "
        "The body derived from markers (docs/markers.md).",
        "",
        "## Segment lengths",
        "",
        "Spread of each bone's length over the take (std / mean, %, left and right averaged), for the "
        "derived joint centres against a plain marker-to-marker stick figure (ASI or FWT, KNE, ANK, TOE; "
        f"SHO, ELB, WRA, FIN). UI-PRMD: every {every}th take of correct/ and incorrect/.",
        "",
        *markdown_table(header, rows),
        "",
        "## Speed",
        "",
        f"Deriving the body of {timing['file']} ({timing['frames']} frames, {timing['markers']} markers, "
        f"{timing['joints']} joints) from its recording in memory: {timing['derive_s']:.3f} s; loading the BVH "
        f"`save` writes of it (same frames and joints): {timing['load_bvh_s']:.3f} s (best of 3).",
    ]
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--every", type=int, default=10, help="every N-th UI-PRMD take (default 10)")
    parser.add_argument("--write-results", action="store_true", help="write the Markers section of RESULTS.md")
    args = parser.parse_args()
    _, takes = segment_lengths(args.every)
    text = report(takes, speed(3), args.every)
    print(text)
    if args.write_results:
        write_section(text)


if __name__ == "__main__":
    main()
