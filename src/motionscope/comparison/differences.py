"""Per-part differences along a warping path.

A part's angular difference at a matched pair ``(i, j)`` is the angle between the take's
direction at ``j`` and the nearest in angle of the reference's directions between frames
``i - 1`` and ``i + 1`` (on the arcs from frame ``i`` to each neighbour): two takes sampled at different instants of the
same movement then differ by nothing, not by up to half a frame of motion. A reach's position
difference is measured the same way, in arm lengths, and turned into centimetres with the
reference's arm length (so it reads on the reference's body size).

Where a part differs, ``bridged_times`` gives the reference's time with the path's detour
bridged (for ``findings``), and ``carried_angles_deg`` what is left of a part's difference once
the least rotation of the part it hangs from (``swung``) is undone.
"""

from __future__ import annotations

import numpy as np

SAME_COSINE = 1e-12
"""A direction nearer than frame ``i``'s by less than this in cosine (under 0.0001 deg) is not
taken, so that a take against itself differs by exactly 0."""
BRIDGE_S = 0.25
"""An episode is bridged from this many seconds (of the take) before it to as many after it."""
BRIDGE_DETOUR_S = 0.08
"""A path straying further than this (seconds of the reference) from the line across an
episode is a change of tempo, not a detour, and is not bridged: a pose difference turned into
a timing one bends the path by a frame or a few (up to 0.04 s measured), the end of a held pose
by 0.13 s and more."""


def nearest_on_path(track: np.ndarray, frames: np.ndarray, query: np.ndarray) -> np.ndarray:
    """``(P, 3)``: for each pair, the point nearest ``query[p]`` on the polyline
    ``track[frames[p] - 1] -> track[frames[p]] -> track[frames[p] + 1]`` (ends clipped).

    ``track`` ``(N, 3)``; ``frames`` ``(P,)`` indices into it; ``query`` ``(P, 3)``.
    """
    last = len(track) - 1
    centre = track[frames]
    best = centre
    best_distance = np.linalg.norm(query - centre, axis=1)
    for neighbour in (np.maximum(frames - 1, 0), np.minimum(frames + 1, last)):
        end = track[neighbour]
        chord = end - centre
        length2 = np.einsum("pk,pk->p", chord, chord)
        share = np.clip(np.einsum("pk,pk->p", query - centre, chord) / np.where(length2 > 0, length2, 1.0), 0.0, 1.0)
        point = centre + share[:, None] * chord
        distance = np.linalg.norm(query - point, axis=1)
        closer = distance < best_distance
        best = np.where(closer[:, None], point, best)
        best_distance = np.where(closer, distance, best_distance)
    return best


def nearest_direction_on_path(track: np.ndarray, frames: np.ndarray, query: np.ndarray) -> np.ndarray:
    """``(P, 3)``: for each pair, the direction nearest in angle to ``query[p]`` among those
    between ``track[frames[p]]`` and either neighbour (the arcs of the great circles through
    them), not normalized.

    ``track`` ``(N, 3)`` unit vectors; ``frames`` ``(P,)``; ``query`` ``(P, 3)`` unit vectors.
    The projection of ``query`` onto the plane of two directions lies on their arc when both
    its coordinates in them are non-negative; otherwise the nearer end is the nearest.
    """
    last = len(track) - 1
    centre = track[frames]
    best = centre
    best_cos = np.einsum("pk,pk->p", query, centre)
    for neighbour in (np.maximum(frames - 1, 0), np.minimum(frames + 1, last)):
        end = track[neighbour]
        gram = np.stack(
            [np.stack([np.ones(len(frames)), np.einsum("pk,pk->p", centre, end)], -1),
             np.stack([np.einsum("pk,pk->p", centre, end), np.ones(len(frames))], -1)], -2,
        )
        rhs = np.stack([np.einsum("pk,pk->p", query, centre), np.einsum("pk,pk->p", query, end)], -1)
        determinant = 1.0 - gram[:, 0, 1] ** 2
        solvable = determinant > 1e-12
        safe = np.where(solvable, determinant, 1.0)
        on_centre = (rhs[:, 0] - gram[:, 0, 1] * rhs[:, 1]) / safe
        on_end = (rhs[:, 1] - gram[:, 0, 1] * rhs[:, 0]) / safe
        inside = solvable & (on_centre >= 0) & (on_end >= 0)
        projected = on_centre[:, None] * centre + on_end[:, None] * end
        candidate = np.where(inside[:, None], projected, end)
        norm = np.linalg.norm(candidate, axis=1)
        cosine = np.einsum("pk,pk->p", query, candidate) / np.where(norm > 0, norm, 1.0)
        closer = cosine > best_cos + SAME_COSINE  # rounding alone does not move off frame i
        best = np.where(closer[:, None], candidate, best)
        best_cos = np.where(closer, cosine, best_cos)
    return best


def angles_deg(reference: np.ndarray, take: np.ndarray, ref_frames: np.ndarray, take_frames: np.ndarray) -> np.ndarray:
    """``(P,)`` degrees between the take's unit directions and the reference's nearest ones."""
    query = take[take_frames]
    nearest = nearest_direction_on_path(reference, ref_frames, query)
    return degrees_between(nearest, query)


def swung(vectors: np.ndarray, start: np.ndarray, end: np.ndarray) -> np.ndarray:
    """``(P, 3)`` ``vectors`` turned by the least rotation that takes the unit ``start`` to the
    unit ``end`` (about ``start x end``; Rodrigues' formula), all ``(P, 3)``; unturned where
    ``start`` and ``end`` are parallel."""
    axis = np.cross(start, end)  # sin(angle) times the unit axis
    sine2 = np.einsum("pk,pk->p", axis, axis)
    cosine = np.einsum("pk,pk->p", start, end)
    share = np.where(sine2 > 1e-24, (1.0 - cosine) / np.where(sine2 > 1e-24, sine2, 1.0), 0.0)
    turned = (
        vectors * cosine[:, None] + np.cross(axis, vectors) + axis * (share * np.einsum("pk,pk->p", axis, vectors))[:, None]
    )
    return np.where((sine2 > 1e-24)[:, None], turned, vectors)


def carried_angles_deg(
    reference: np.ndarray, take: np.ndarray, reference_parent: np.ndarray, take_parent: np.ndarray,
    ref_frames: np.ndarray, take_frames: np.ndarray,
) -> np.ndarray:
    """``(P,)`` degrees a part differs by once its parent part's difference is undone: the
    take's direction turned back by the least rotation from the take's parent direction to the
    reference's, against the reference's nearest (as ``angles_deg``). A forearm that differs only
    because the upper arm above it does (the arm turned at the shoulder) differs by 0 here.

    All tracks ``(N, 3)`` / ``(M, 3)`` unit directions; ``ref_frames``, ``take_frames`` ``(P,)``.
    """
    back = swung(take[take_frames], take_parent[take_frames], reference_parent[ref_frames])
    return angles_deg(reference, back, ref_frames, np.arange(len(ref_frames)))


def reference_times(ref_frames: np.ndarray, take_frames: np.ndarray) -> np.ndarray:
    """``(M,)`` for each take frame, the mean reference frame the path matches it with
    (fractional; NaN for a take frame the path leaves out, a missing one: ``gaps``)."""
    weights = take_frames.astype(np.intp)
    counts = np.bincount(weights)
    sums = np.bincount(weights, weights=ref_frames.astype(float))
    return np.divide(sums, counts, out=np.full(len(counts), np.nan), where=counts > 0)


def bridged_times(ref_frames: np.ndarray, take_frames: np.ndarray, start: int, stop: int, max_detour: float) -> np.ndarray | None:
    """``(L,)`` the reference's (fractional) frame for each pair ``start:stop`` of the path with
    its detour bridged: the straight line between the times the path gives the first and the
    last of these pairs' take frames.

    Where a part differs, the warping path bends to match the take's wrong pose with a reference
    frame that passes near it, and the nearest-on-path tolerance takes off up to a frame of
    motion: both shrink a pose difference and turn its direction. Across the stretch the tempo
    is taken as the path's at its ends. None where the path strays more than ``max_detour``
    reference frames from that line (the tempo changes there: a held pose ends, say) or the
    stretch has one take frame. ``ref_frames``, ``take_frames`` ``(P,)`` the path.
    """
    times = reference_times(ref_frames, take_frames)
    first, last = int(take_frames[start]), int(take_frames[stop - 1])
    if last <= first:
        return None
    slope = (times[last] - times[first]) / (last - first)
    if np.max(np.abs(times[first] + np.arange(last - first + 1) * slope - times[first : last + 1])) > max_detour:
        return None
    return times[first] + (take_frames[start:stop] - first) * slope


def direction_at(track: np.ndarray, at: np.ndarray) -> np.ndarray:
    """``(L, 3)`` the unit directions of ``track`` ``(N, 3)`` at fractional frames ``at``
    ``(L,)``: interpolated linearly between frames and renormalized."""
    below = np.clip(np.floor(at).astype(np.intp), 0, len(track) - 1)
    above = np.minimum(below + 1, len(track) - 1)
    share = (at - below)[:, None]
    between = (1.0 - share) * track[below] + share * track[above]
    return between / np.linalg.norm(between, axis=1, keepdims=True)


def degrees_between(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """``(P,)`` degrees between vectors ``(P, 3)`` of any length (``atan2(|a x b|, a . b)``:
    exact near 0, where ``arccos`` is not)."""
    sine = np.linalg.norm(np.cross(first, second), axis=1)
    return np.degrees(np.arctan2(sine, np.einsum("pk,pk->p", first, second)))


def offsets(reference: np.ndarray, take: np.ndarray, ref_frames: np.ndarray, take_frames: np.ndarray) -> np.ndarray:
    """``(P, 3)`` the take's vectors minus the reference's nearest ones (same units as the inputs)."""
    query = take[take_frames]
    return query - nearest_on_path(reference, ref_frames, query)
