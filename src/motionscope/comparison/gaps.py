"""Frames left missing (a body from markers whose markers were lost too long to fill): ``compare`` skips them.

A take's features are computed on its complete frames put end to end, then placed back at the
take's own frames (``placed``), where a missing frame holds the complete frame before it (the
first complete one, before any): those rows are never matched, they only keep the arrays on
the take's own frames. The alignment runs over the complete rows alone (``rows``) and its path
is mapped back to the takes' own frames (``own_path``), so no pair holds a missing frame and
every frame and time ``compare`` reports (findings, keyframes, alignment) is the take's own.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from motionscope.comparison.align import Alignment
from motionscope.comparison.parts import BodyFeatures
from motionscope.comparison.spread import Spread
from motionscope.errors import frame_ranges
from motionscope.motion import Motion


def complete_frames(motion: Motion) -> tuple[Motion, np.ndarray]:
    """The motion's complete frames put end to end, and their ``(K,)`` own frame indices."""
    kept = np.flatnonzero(~motion.missing_frames)
    if len(kept) == motion.n_frames:
        return motion, kept
    return replace(motion, channel_values=motion.channel_values[kept], positions=motion.positions[kept]), kept


def held(values: np.ndarray, kept: np.ndarray, n_frames: int) -> np.ndarray:
    """``(n_frames, ...)``: ``values`` ``(K, ...)`` of the frames ``kept`` (sorted) at them; every
    other frame holds the kept frame before it (the first, before any)."""
    return values[np.clip(np.searchsorted(kept, np.arange(n_frames), side="right") - 1, 0, len(kept) - 1)]


def placed(features: BodyFeatures, kept: np.ndarray, n_frames: int) -> BodyFeatures:
    """``features`` of the complete frames ``kept`` on all ``n_frames`` of the take (``held``)."""
    if len(kept) == n_frames:
        return features
    return replace(
        features,
        directions={name: held(v, kept, n_frames) for name, v in features.directions.items()},
        reaches={name: held(v, kept, n_frames) for name, v in features.reaches.items()},
        heading=held(features.heading, kept, n_frames),
        travel=held(features.travel, kept, n_frames),
    )


def rows(features: BodyFeatures, kept: np.ndarray) -> BodyFeatures:
    """The rows ``kept`` of ``features`` alone."""
    if len(kept) == features.n_frames:
        return features
    return replace(
        features,
        directions={name: v[kept] for name, v in features.directions.items()},
        reaches={name: v[kept] for name, v in features.reaches.items()},
        heading=features.heading[kept],
        travel=features.travel[kept],
    )


def kept_at(kept: np.ndarray, n_frames: int, own_fps: float, fps: float, n_rows: int) -> np.ndarray:
    """``(K',)`` the rows of ``n_rows`` at ``fps`` whose nearest own frame (of ``n_frames`` at
    ``own_fps``) is one of the complete frames ``kept``."""
    complete = np.zeros(n_frames, dtype=bool)
    complete[kept] = True
    own = np.clip(np.rint(np.arange(n_rows) / fps * own_fps).astype(int), 0, n_frames - 1)
    return np.flatnonzero(complete[own])


def own_path(
    path: Alignment, reference_kept: np.ndarray, take_kept: np.ndarray, n_rows: tuple[int, int]
) -> tuple[Alignment, np.ndarray]:
    """A path over the complete rows alone mapped to the rows' own frames (both at the
    reference's rate; ``n_rows`` the two takes' rows), without the pairs beside one take's
    missing frames (``beside_gaps``) unless that leaves none, and the ``(P,)`` mask of
    ``path``'s pairs it keeps."""
    reference, take = reference_kept[path.reference], take_kept[path.take]
    kept = ~(beside_gaps(reference, reference_kept, n_rows[0]) | beside_gaps(take, take_kept, n_rows[1]))
    if not kept.any():  # gaps as long as what is left: every pair is compared, none holds a missing frame
        kept[:] = True
    return Alignment(reference[kept], take[kept], path.cost), kept


def beside_gaps(frames: np.ndarray, kept: np.ndarray, n_rows: int) -> np.ndarray:
    """``(P,)`` True at the pairs whose frame of this take (``frames``, along a path; ``kept``
    its complete rows of ``n_rows``) lies within a run of missing rows or as many rows beside it.

    The path over the complete rows has nothing to pair the other take's frames of that time
    with, so it pairs them with this take's frames near the gap (on a walk with 60 frames
    missing, 46 of them with the frame two before it): those pairs are not compared.
    """
    complete = np.zeros(n_rows, dtype=bool)
    complete[kept] = True
    near = np.zeros(n_rows, dtype=bool)
    for first, last in frame_ranges(np.flatnonzero(~complete)):
        length = last - first + 1
        near[max(0, first - length) : last + length + 1] = True
    return near[frames]


def placed_spread(spread: Spread, kept: np.ndarray, n_frames: int) -> Spread:
    """A spread over the primary's complete rows ``kept`` on all its ``n_frames`` (``held``)."""
    if len(kept) == n_frames:
        return spread
    centres, radii, own = ({n: held(v, kept, n_frames) for n, v in values.items()} for values in (spread.centres, spread.radii, spread.own))
    return Spread(centres, radii, own, spread.moved_deg, spread.ranges_deg)
