"""Rebuilding a missing marker from the others of its rigid group (the pelvis's four, the
head's four), as a lab's "rigid body fill" does.

A group's reference shape is one frame in which all its markers are present: the one whose
distances between markers are nearest their medians over such frames. In a frame where a
marker is missing but at least three others of its group are present, the rigid motion that
best takes their reference positions to their positions in that frame (least squares, Kabsch)
carries the missing marker's reference position into the frame.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np

MIN_PRESENT = 3
"""Markers of a group that must be present to place another: three fix a rigid motion."""


def rigid_fill(positions: np.ndarray, groups: list[list[int]]) -> np.ndarray:
    """``(F, M, 3)`` ``positions`` with markers rebuilt from their ``groups`` (lists of
    marker columns) wherever that is possible; NaN elsewhere, as given."""
    result = positions.copy()
    for group in groups:
        if len(group) <= MIN_PRESENT - 1:
            continue
        block = result[:, group]
        present = ~np.isnan(block).any(axis=2)
        complete = np.flatnonzero(present.all(axis=1))
        if not len(complete):
            continue
        reference = block[complete[_typical(block[complete])]]
        fillable = ~present.all(axis=1) & (present.sum(axis=1) >= MIN_PRESENT)
        for pattern in np.unique(present[fillable], axis=0):
            frames = np.flatnonzero(fillable & (present == pattern).all(axis=1))
            block[np.ix_(frames, ~pattern)] = _carried(reference[pattern], block[np.ix_(frames, pattern)], reference[~pattern])
        result[:, group] = block
    return result


def _typical(shapes: np.ndarray) -> int:
    """The index of the ``(N, k, 3)`` shape whose inter-marker distances are nearest the medians."""
    pairs = list(combinations(range(shapes.shape[1]), 2))
    distances = np.stack([np.linalg.norm(shapes[:, a] - shapes[:, b], axis=-1) for a, b in pairs], axis=1)
    return int(np.argmin(np.abs(distances - np.median(distances, axis=0)).sum(axis=1)))


def _carried(source: np.ndarray, targets: np.ndarray, points: np.ndarray) -> np.ndarray:
    """``(N, q, 3)`` ``points`` ``(q, 3)`` moved by the least-squares rigid motion taking
    ``source`` ``(p, 3)`` to each of ``targets`` ``(N, p, 3)`` (Kabsch, no reflection)."""
    source_centre = source.mean(axis=0)
    target_centres = targets.mean(axis=1, keepdims=True)
    covariance = np.einsum("pa,npb->nab", source - source_centre, targets - target_centres)
    u, _, vt = np.linalg.svd(covariance)
    sign = np.sign(np.linalg.det(vt.transpose(0, 2, 1) @ u.transpose(0, 2, 1)))
    fix = np.ones((len(targets), 3))
    fix[:, 2] = sign
    rotation = vt.transpose(0, 2, 1) @ (fix[:, :, None] * u.transpose(0, 2, 1))
    return np.einsum("nab,qb->nqa", rotation, points - source_centre) + target_centres
