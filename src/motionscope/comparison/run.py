"""``compare(reference, take)``: a learner's take against an instructor's.

Both takes are turned into body-frame features (``parts``), the take resampled to the
reference's frame rate, aligned in time by dynamic time warping (``align``); each part's
difference is measured along the path (``differences``) and the largest moments are said in
words (``findings``).
"""

from __future__ import annotations

import os
from typing import Literal

import numpy as np

from motionscope.comparison.align import align
from motionscope.comparison.differences import angles_deg, offsets
from motionscope.comparison.findings import Finding, part_peaks
from motionscope.comparison.parts import GROUPS, PARENTS, BodyFeatures, body_features
from motionscope.comparison.result import Comparison
from motionscope.errors import MotionFormatError, OptionError
from motionscope.io import load
from motionscope.motion import Motion

MIN_DURATION_S = 1.0
"""Takes shorter than this are refused: too short to align."""
STILL_DEG = 2.0
"""A take none of whose parts turns further than this from its first frame does not move."""
SCORE_ZERO_DEG = 60.0
"""The RMS angular difference that scores 0."""


def compare(
    reference: Motion | str | os.PathLike[str],
    take: Motion | str | os.PathLike[str],
    *,
    mirror: bool = False,
    parts: Literal["arms", "legs", "all"] = "all",
    max_findings: int = 5,
) -> Comparison:
    """Compare ``take`` (the learner's) with ``reference`` (the instructor's).

    Args:
        reference, take: ``Motion``s, or paths ``load`` reads with its defaults.
        mirror: swap the reference's left and right (a learner facing the instructor).
        parts: which parts are reported and scored; alignment always uses every part both takes have.
        max_findings: at most this many findings, the largest.

    Raises:
        MotionFormatError: a take shorter than ``MIN_DURATION_S`` or one that does not move.
        OptionError: an unknown ``parts``; dtaidistance missing.
    """
    if parts not in GROUPS:
        raise OptionError(f"parts '{parts}': expected {', '.join(GROUPS)}")
    reference_motion, take_motion = (m if isinstance(m, Motion) else load(m) for m in (reference, take))
    ref, learner = (_checked(motion, who) for motion, who in ((reference_motion, "reference"), (take_motion, "take")))
    ref = ref.mirrored() if mirror else ref
    learner = learner.resampled(ref.fps)
    shared = [name for name in ref.directions if name in learner.directions]
    left_out = {name: "a role it needs is missing" for name in (*ref.missing, *learner.missing) if name not in shared}
    path = align(_stacked(ref, shared), _stacked(learner, shared), ref.fps)
    ref_frames, take_frames = path.reference, path.take

    reported = [name for name in shared if name in GROUPS[parts]]
    measures: dict[str, dict] = {}
    found: list[Finding] = []
    all_angles: dict[str, np.ndarray] = {}
    take_fps = float(take_motion.fps)
    for name in reported:
        parent = PARENTS.get(name)
        angle, peaks = part_peaks(
            name, angles_deg(ref.directions[name], learner.directions[name], ref_frames, take_frames),
            ref.directions[name], learner.directions[name], ref_frames, take_frames, ref.fps,
            None if parent is None or parent not in all_angles
            else (all_angles[parent], ref.directions[parent], learner.directions[parent]),
        )
        all_angles[name] = angle
        peak = int(np.argmax(angle))
        measures[name] = {
            "mean_deg": float(angle.mean()),
            "max_deg": float(angle[peak]),
            **_when(take_frames[peak], ref.fps, take_fps, "max"),
        }
        for top, value, word in peaks:
            when = _when(take_frames[top], ref.fps, take_fps)
            found.append(Finding(when["time_s"], when["frame"], name, "direction", value, "deg", word))
    for name, reach in ref.reaches.items():
        side_parts = [p for p in reported if p.startswith(name.split()[0]) and "arm" in p]
        if not side_parts:
            continue
        centimetres = np.linalg.norm(offsets(reach, learner.reaches[name], ref_frames, take_frames), axis=1)
        centimetres *= ref.arm_length_m * 100.0
        peak = int(np.argmax(centimetres))
        measures[name] = {
            "mean_cm": float(centimetres.mean()),
            "max_cm": float(centimetres[peak]),
            **_when(take_frames[peak], ref.fps, take_fps, "max"),
        }
    rms_deg = float(np.sqrt(np.mean(np.concatenate(list(all_angles.values())) ** 2)))
    vectors = len(shared) + len(ref.reaches)
    return Comparison(
        score=float(100.0 * max(0.0, 1.0 - rms_deg / SCORE_ZERO_DEG)),
        distance=float(np.sqrt(path.cost / (len(ref_frames) * vectors))),
        alignment=path,
        tempo_ratio=_tempo(ref_frames, take_frames),
        parts=measures,
        findings=sorted(found, key=lambda f: -f.value)[:max_findings],
        left_out=left_out,
        reference_fps=ref.fps,
        take_fps=take_fps,
        mirror=mirror,
        differences_deg=all_angles,
        reference_motion=reference_motion,
        take_motion=take_motion,
    )


def _checked(motion: Motion, who: str) -> BodyFeatures:
    """The take's features; refuses a take too short to align or one that does not move."""
    if motion.duration_s < MIN_DURATION_S:
        raise MotionFormatError(
            motion.source.path,
            f"the {who} lasts {motion.duration_s:.2f} s ({motion.n_frames} frames); "
            f"comparing needs at least {MIN_DURATION_S:g} s",
        )
    features = body_features(motion)
    turned = max(
        float(np.degrees(np.arccos(np.clip(vectors @ vectors[0], -1.0, 1.0))).max())
        for vectors in features.directions.values()
    )
    if turned < STILL_DEG:
        raise MotionFormatError(
            motion.source.path,
            f"the {who} does not move (no body part turns more than {turned:.1f} deg); "
            "comparing needs a movement",
        )
    return features


def _stacked(features: BodyFeatures, names: list[str]) -> np.ndarray:
    """``(F, 3 * (len(names) + reaches))`` the features side by side, for the alignment."""
    return np.hstack([features.directions[n] for n in names] + list(features.reaches.values()))


def _when(frame_at_reference_rate: int, reference_fps: float, take_fps: float, prefix: str = "") -> dict:
    """A take frame at the reference's rate as the take's time and own frame."""
    time_s = float(frame_at_reference_rate / reference_fps)
    keys = (f"{prefix}_time_s", f"{prefix}_frame") if prefix else ("time_s", "frame")
    return {keys[0]: time_s, keys[1]: int(round(time_s * take_fps))}


def _tempo(ref_frames: np.ndarray, take_frames: np.ndarray) -> float:
    """Take frames per reference frame along the path: its least-squares slope."""
    if np.ptp(ref_frames) == 0:
        return float("nan")
    return float(np.polyfit(ref_frames.astype(float), take_frames.astype(float), 1)[0])
