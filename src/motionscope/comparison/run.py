"""``compare(reference, take)``: a learner's take against an instructor's.

Both takes are turned into body-frame features (``parts``), the take resampled to the
reference's frame rate, aligned in time by dynamic time warping (``align``); each part's
difference is measured along the path (``differences``) and the largest moments are said in
words (``findings``). Several references are judged together by their spread (``spread``).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Literal

import numpy as np

from motionscope.comparison.align import Alignment, align
from motionscope.comparison.differences import angles_deg, offsets
from motionscope.comparison.findings import Finding, part_peaks
from motionscope.comparison.gaps import complete_frames, kept_at, own_path, placed, placed_spread, rows
from motionscope.comparison.parts import GROUPS, PARENTS, BodyFeatures, body_features, reported_parts
from motionscope.comparison.ranges import range_deg, range_deviation
from motionscope.comparison.result import Comparison
from motionscope.comparison.spread import better_side, reference_spread
from motionscope.comparison.timing import at_keyframe, matched_keyframes, ranked, timing_findings, with_differences
from motionscope.comparison.velocity import front_velocity, tempo_free_velocities
from motionscope.errors import MotionFormatError, OptionError, frame_ranges, ranges_text
from motionscope.io import load
from motionscope.motion import Motion

MIN_DURATION_S = 1.0
"""Takes shorter than this are refused: too short to align."""
STILL_DEG = 2.0
"""A take none of whose parts turns further than this from its first frame does not move."""
SCORE_ZERO_DEG = 60.0
"""The RMS angular difference that scores 0."""
VELOCITY_WEIGHT = 0.7
"""The parts' and reaches' tempo-free velocities' weight in ``distance`` beside the poses
(``velocity``; the turning and the travel keep ``TURN_WEIGHT`` and ``TRAVEL_WEIGHT``): at 0.7, a
feature moving at its take's typical speed where the other's is still costs as much as a
direction 41 deg off (chord 0.7). Chosen by retrieval on half the benchmark's queries, with the
path's own weight ``PATH_VELOCITY_WEIGHT`` (``docs/compare.md``, Measured)."""
PATH_VELOCITY_WEIGHT = 0.3
"""The velocities' weight in the alignment's path, below ``VELOCITY_WEIGHT`` (theirs in
``distance``): at 1 a part held wrong, turning away and back where the other's does not, pulled
the path into a timing difference that was not there; at 0.3 it does not, and retrieval keeps
most of what the velocities gave (``docs/compare.md``, Measured)."""
TURN_WEIGHT = 3.0
"""The body front's velocity (the turning) weighs as much as this many parts' velocities: one
vector among some 30 would not tell a left turn from a right one. Chosen on bandai-2."""
TRAVEL_WEIGHT = 3.0
"""The waist's travel in the body frame weighs as much as this many parts' velocities: it tells
a walk forward from one diagonally to the left or backward. Chosen on the even queries (Measured)."""


MotionLike = Motion | str | os.PathLike[str]
"""A take: a ``Motion``, or a path ``load`` reads with its defaults."""


def compare(
    reference: MotionLike | Sequence[MotionLike],
    take: Motion | str | os.PathLike[str],
    *,
    mirror: bool | Literal["auto"] = False,
    parts: Literal["arms", "legs", "all"] | Sequence[str] = "all",
    max_findings: int = 5,
) -> Comparison:
    """Compare ``take`` (the learner's) with ``reference`` (the instructor's).

    Args:
        reference, take: ``Motion``s, or paths ``load`` reads with its defaults. ``reference``
            may be a sequence of them, several correct takes of the movement: the first (the
            primary) gives the timeline and the body size, the others their spread (``spread``).
        mirror: swap the reference's left and right (a learner facing the instructor). ``"auto"``:
            swap them if the take matches the primary better so (a one-sided exercise done on
            the other side), and take each extra reference on the side that matches the primary
            better (``spread.better_side``); ``mirror`` in the result says what was chosen.
        parts: which parts are reported and scored: ``"arms"``, ``"legs"``, ``"all"``, or a
            sequence of part names (``parts.PARTS``: ``["right thigh", "right shank"]``, the
            parts an instructor judges the exercise on); alignment always uses every part both
            takes have.
        max_findings: at most this many findings, the largest.

    Raises:
        MotionFormatError: a take shorter than ``MIN_DURATION_S`` (its complete frames, for a
            body from markers with frames left missing, which are skipped: ``gaps``) or one that
            does not move.
        OptionError: an unknown ``parts`` (group or part name) or ``mirror``; an empty sequence of references; dtaidistance missing.
    """
    named = reported_parts(parts)
    if not isinstance(mirror, bool) and mirror != "auto":
        raise OptionError(f"mirror '{mirror}': expected True, False or 'auto'")
    references = [reference] if isinstance(reference, Motion | str | os.PathLike) else list(reference)
    if not references:
        raise OptionError("compare needs at least one reference")
    reference_motion, *other_motions, take_motion = (m if isinstance(m, Motion) else load(m) for m in (*references, take))
    whos = ["reference", *(f"reference {k}" for k in range(2, len(other_motions) + 2)), "take"]
    motions = [reference_motion, *other_motions, take_motion]
    checked = [_checked(motion, who) for motion, who in zip(motions, whos)]
    fps = checked[0][0].fps
    placed_features, kept = [], []  # every take's features on its own frames at the reference's rate; its complete rows
    for motion, (features, own_kept) in zip(motions, checked):
        features = features.resampled(fps)
        placed_features.append(features)
        kept.append(kept_at(own_kept, motion.n_frames, float(motion.fps), fps, features.n_frames))
    sides = mirror == "auto"
    mirror = _mirrored_better(rows(placed_features[0], kept[0]), rows(placed_features[-1], kept[-1])) if sides else bool(mirror)
    if mirror:
        placed_features[:-1] = [features.mirrored() for features in placed_features[:-1]]
    ref, *others, learner = placed_features
    shared = [name for name in ref.directions if all(name in f.directions for f in placed_features[1:])]
    left_out = _left_out(ref, learner, others)
    skipped = {who: frame_ranges(np.flatnonzero(m.missing_frames)) for who, m in zip(whos, motions) if m.missing_frames.any()}
    # aligned over the complete rows alone (gaps); the path with the velocities weighted less
    # (PATH_VELOCITY_WEIGHT), distance with them in full
    compact_ref, *compact_others, compact_take = (rows(f, k) for f, k in zip(placed_features, kept))
    on_rows = align(_stacked(compact_ref, shared, PATH_VELOCITY_WEIGHT), _stacked(compact_take, shared, PATH_VELOCITY_WEIGHT), fps)
    spread = placed_spread(
        reference_spread(compact_ref, compact_others, shared, lambda features: _stacked(features, shared, PATH_VELOCITY_WEIGHT), sides),
        kept[0], ref.n_frames,
    ) if others else None
    path, compared = own_path(on_rows, kept[0], kept[-1], (ref.n_frames, learner.n_frames))
    compared_rows = Alignment(on_rows.reference[compared], on_rows.take[compared], on_rows.cost)
    ref_frames, take_frames = path.reference, path.take

    reported = [name for name in shared if name in named]
    take_fps = float(take_motion.fps)
    keyframes = matched_keyframes(reference_motion, path, take_fps)
    measures: dict[str, dict] = {}
    found: list[Finding] = []
    all_angles: dict[str, np.ndarray] = {}
    all_reaches: dict[str, np.ndarray] = {}
    for name in reported:
        angle = angles_deg(ref.directions[name], learner.directions[name], ref_frames, take_frames)
        shift = offsets(ref.directions[name], learner.directions[name], ref_frames, take_frames)
        if spread is not None:
            angle, shift = spread.judged_direction(name, angle, shift, learner.directions[name], ref_frames, take_frames)
        parent = PARENTS.get(name)
        angle, peaks = part_peaks(
            name, angle, shift, ref.directions[name], learner.directions[name], ref_frames, take_frames, ref.fps,
            None if parent is None or parent not in all_angles
            else (all_angles[parent], ref.directions[parent], learner.directions[parent]),
            None if spread is None else (spread.centres[name], spread.radii[name]),
        )
        all_angles[name] = angle
        peak = int(np.argmax(angle))
        measures[name] = {
            "mean_deg": float(angle.mean()),
            "max_deg": float(angle[peak]),
            **_when(take_frames[peak], ref.fps, take_fps, "max"),
        }
        if spread is not None:
            measures[name]["spread_deg"] = spread.mean_radius(name, ref_frames)
            measures[name]["deviation"] = spread.deviation(name, learner.directions[name], ref_frames, take_frames)
            measures[name]["moved_deg"] = spread.moved_deg[name]
            measures[name]["range_deg"] = range_deg(learner.directions[name][np.unique(take_frames)])
            measures[name]["reference_range_deg"] = float(spread.ranges_deg[name].mean())
            measures[name]["range_deviation"] = range_deviation(measures[name]["range_deg"], spread.ranges_deg[name])
        for top, value, word, (first, last) in peaks:
            when, start, end = (_when(take_frames[pair], ref.fps, take_fps) for pair in (top, first, last))
            found.append(Finding(
                when["time_s"], when["frame"], name, "direction", value, "deg", word, start_s=start["time_s"],
                end_s=end["time_s"], start_frame=start["frame"], end_frame=end["frame"],
            ))
            found[-1] = at_keyframe(found[-1], int(ref_frames[top]), keyframes, ref.fps)
    for name, reach in ref.reaches.items():
        side_parts = [p for p in reported if p.startswith(name.split()[0]) and p in GROUPS["arms"]]
        if not side_parts:
            continue
        centimetres = np.linalg.norm(offsets(reach, learner.reaches[name], ref_frames, take_frames), axis=1)
        if spread is not None:
            centimetres = spread.judged_reach(name, centimetres, learner.reaches[name], ref_frames, take_frames)
        centimetres *= ref.arm_length_m * 100.0
        all_reaches[name] = centimetres
        peak = int(np.argmax(centimetres))
        measures[name] = {
            "mean_cm": float(centimetres.mean()),
            "max_cm": float(centimetres[peak]),
            **_when(take_frames[peak], ref.fps, take_fps, "max"),
        }
        if spread is not None:
            measures[name]["spread_cm"] = spread.mean_radius(name, ref_frames) * ref.arm_length_m * 100.0
            measures[name]["deviation"] = spread.deviation(name, learner.reaches[name], ref_frames, take_frames)
    keyframes = with_differences(keyframes, all_angles)
    rms_deg = float(np.sqrt(np.mean(np.concatenate(list(all_angles.values())) ** 2)))
    judged = [m for m in measures.values() if m.get("deviation") is not None and m.get("moved_deg", 0.0) > 0.0]
    moved = sum(m["moved_deg"] for m in judged)
    deviation = sum(m["deviation"] * m["moved_deg"] for m in judged) / moved if judged else None
    ranged = [m["range_deviation"] for m in measures.values() if m.get("range_deviation") is not None]
    in_range = float(np.mean(ranged)) if ranged else None
    return Comparison(
        score=float(100.0 * max(0.0, 1.0 - rms_deg / SCORE_ZERO_DEG)),
        distance=aligned_distance(compact_ref, compact_take, shared, compared_rows),
        alignment=path,
        tempo_ratio=_tempo(ref_frames, take_frames),
        parts=measures,
        findings=ranked([*found, *timing_findings(keyframes, path, reference_motion, take_fps)], max_findings),
        keyframes=keyframes,
        left_out=left_out,
        skipped=skipped,
        reference_fps=ref.fps,
        take_fps=take_fps,
        mirror=mirror,
        references=1 + len(others),
        deviation=deviation,
        range_deviation=in_range,
        combined_deviation=None if deviation is None or in_range is None else deviation + in_range,
        differences_deg=all_angles,
        differences_cm=all_reaches,
        reference_motion=reference_motion,
        take_motion=take_motion,
    )


def alignment_features(reference: Motion, take: Motion, mirror: bool = False) -> tuple[BodyFeatures, BodyFeatures, list[str]]:
    """Both takes' features as ``compare`` aligns them (each checked by ``_checked``, and
    needing every frame; the reference mirrored if asked, the take resampled to the
    reference's rate), and the parts both have."""
    for motion, who in ((reference, "reference"), (take, "take")):
        motion.require_complete(f"searching the {who}")
    ref, learner = (_checked(motion, who)[0] for motion, who in ((reference, "reference"), (take, "take")))
    ref = ref.mirrored() if mirror else ref
    learner = learner.resampled(ref.fps)
    return ref, learner, [name for name in ref.directions if name in learner.directions]


def aligned_distance(ref: BodyFeatures, learner: BodyFeatures, shared: list[str], path: Alignment) -> float:
    """``distance``: the square root of the total squared difference of the stacked features
    (``_stacked`` with the parts' velocities weighted ``VELOCITY_WEIGHT``, the turning and the
    travel ``TURN_WEIGHT`` and ``TRAVEL_WEIGHT`` as they are) over ``path``'s pairs, divided by
    the takes' mean length in frames and by the number of stacked vectors."""
    stacked, take_stacked = (_stacked(features, shared, VELOCITY_WEIGHT, body=1.0) for features in (ref, learner))
    cost = float(np.sum((stacked[path.reference] - take_stacked[path.take]) ** 2))
    vectors = stacked.shape[1] // 3
    return float(np.sqrt(cost / (0.5 * (ref.n_frames + learner.n_frames) * vectors)))


def _checked(motion: Motion, who: str) -> tuple[BodyFeatures, np.ndarray]:
    """The take's features on its own frames and its ``(K,)`` complete frames (missing frames,
    of a body from markers with gaps too long to fill, hold the complete frame before them:
    ``gaps``); refuses a take whose complete frames last less than ``MIN_DURATION_S``, or one
    that does not move."""
    complete, kept = complete_frames(motion)
    if complete.duration_s < MIN_DURATION_S:
        missing = np.flatnonzero(motion.missing_frames)
        left = f" of complete frames (frames {ranges_text(missing)} missing, of {motion.n_frames})" if len(missing) else ""
        raise MotionFormatError(
            motion.source.path,
            f"the {who} lasts {complete.duration_s:.2f} s ({complete.n_frames} frames){left}; "
            f"comparing needs at least {MIN_DURATION_S:g} s",
        )
    features = body_features(complete)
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
    return placed(features, kept, motion.n_frames), kept


def _mirrored_better(reference: BodyFeatures, take: BodyFeatures) -> bool:
    """Whether ``reference`` mirrored matches ``take`` better than as recorded (``better_side``,
    over the parts both have either way round); both on their complete rows at one rate."""
    mirrored = reference.mirrored()
    names = [name for name in reference.directions if name in take.directions and name in mirrored.directions]
    return better_side(take, reference, lambda features: _stacked(features, names, PATH_VELOCITY_WEIGHT))[1]


def _left_out(reference: BodyFeatures, take: BodyFeatures, others: list[BodyFeatures]) -> dict[str, str]:
    """Part -> why it is not compared: which takes lack a role it needs."""
    takes = [("reference", reference), *((f"reference {k}", o) for k, o in enumerate(others, start=2)), ("take", take)]
    lacking = {}
    for name in dict.fromkeys(n for _, features in takes for n in features.missing):
        who = [w for w, features in takes if name in features.missing]
        if len(who) == len(takes):
            lacking[name] = f"{'neither' if len(takes) == 2 else 'no'} take has the roles it needs"
        else:
            lacking[name] = f"the {' and the '.join(who)} {'lacks' if len(who) == 1 else 'lack'} a role it needs"
    return lacking


def _stacked(features: BodyFeatures, names: list[str], movement: float = 1.0, body: float | None = None) -> np.ndarray:
    """``(F, 6 * (len(names) + reaches) + 6)``: the parts' directions and the reaches side by
    side, then their tempo-free velocities times ``movement`` (``PATH_VELOCITY_WEIGHT`` for the
    alignment, ``VELOCITY_WEIGHT`` for ``distance``), the body front's (times ``TURN_WEIGHT``)
    and the waist's travel (times ``TRAVEL_WEIGHT``), both times ``body`` (``movement`` unless
    given; ``distance`` gives 1). With ``movement`` 0, the poses alone: ``(F, 3 * (len(names) +
    reaches))``."""
    poses = np.hstack([features.directions[n] for n in names] + list(features.reaches.values()))
    if not movement:
        return poses
    turning = TURN_WEIGHT * front_velocity(features.heading, features.fps)
    velocities = tempo_free_velocities(poses, features.fps, turning, TRAVEL_WEIGHT * features.travel)
    weights = np.full(velocities.shape[1], movement)
    weights[poses.shape[1]:] = movement if body is None else body
    return np.hstack([poses, velocities * weights])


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
