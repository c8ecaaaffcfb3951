"""Per-part differences along a warping path.

A part's angular difference at a matched pair ``(i, j)`` is the angle between the take's
direction at ``j`` and the nearest in angle of the reference's directions between frames
``i - 1`` and ``i + 1`` (on the arcs from frame ``i`` to each neighbour): two takes sampled at different instants of the
same movement then differ by nothing, not by up to half a frame of motion. A reach's position
difference is measured the same way, in arm lengths, and turned into centimetres with the
reference's arm length (so it reads on the reference's body size).
"""

from __future__ import annotations

import numpy as np

SAME_COSINE = 1e-12
"""A direction nearer than frame ``i``'s by less than this in cosine (under 0.0001 deg) is not
taken, so that a take against itself differs by exactly 0."""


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
    """``(P,)`` degrees between the take's unit directions and the reference's nearest ones
    (``atan2(|a x b|, a . b)``: exact near 0, where ``arccos`` is not)."""
    query = take[take_frames]
    nearest = nearest_direction_on_path(reference, ref_frames, query)
    sine = np.linalg.norm(np.cross(nearest, query), axis=1)
    return np.degrees(np.arctan2(sine, np.einsum("pk,pk->p", nearest, query)))


def offsets(reference: np.ndarray, take: np.ndarray, ref_frames: np.ndarray, take_frames: np.ndarray) -> np.ndarray:
    """``(P, 3)`` the take's vectors minus the reference's nearest ones (same units as the inputs)."""
    query = take[take_frames]
    return query - nearest_on_path(reference, ref_frames, query)
