"""Keyframes near the optimum: bottom-up merging, then each key moved to its best place.

The keys are judged by ``evaluate.reconstruction_error``: the frames between two keys are
rebuilt from those two alone, so a key set's error is a sum over its stretches, and two steps
that only look at neighbouring stretches come close to the best key set:

1. **Bottom-up merging** (Keogh et al., "An online algorithm for segmenting time series",
   ICDM 2001): start with every frame a key and remove, again and again, the key whose removal
   adds the least error, until ``count`` are left. In rounds: each round removes the keys
   whose cost is lower than both neighbours' (so no two removed keys are neighbours and each
   cost stays right), the cheapest first and at most ``ROUND_SHARE`` of the keys, which removes
   the same keys as one at a time from a priority queue as good as always and costs a few
   array operations per round instead of a Python step per frame.
2. **Moving** (as in the refinement of dynamic-programming segmentations): each key, between
   its two neighbours, goes to the frame that makes the two stretches' error least; the keys
   of odd and of even rank take turns (so neighbours never move at once), and passes repeat
   until no key moves; a key whose neighbours stayed is already at its best and is not tried
   again. Every move lowers the total, so it stops.

Merging needs the error of many stretches at once, so it uses a fast estimate on the joint
positions (``LerpErrors``); moving then uses the estimate, and, for ``exact=True``, the error
itself (``segments.SegmentErrors``), whose rebuild is the costly part.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

StretchErrors = Callable[[np.ndarray, np.ndarray], np.ndarray]
"""``errors(starts, ends)``: ``(S,)`` the error of the frames strictly between keys ``starts``
and ``ends`` (``(S,)`` each, ``start < end``); 0 for neighbouring frames."""

ROUND_SHARE = 0.1
"""The largest share of the keys one merging round removes."""


class LerpErrors:
    """An estimate of the reconstruction error of a stretch from joint positions alone.

    The frames between keys a and b are put on the straight line between the keys' positions,
    joint by joint (the rebuild turns joints on arcs instead, but over a few frames the two
    are close). With prefix sums over the take, each joint's squared distances summed over the
    ``m`` frames, ``S_j``, cost ``O(J)`` per stretch, whatever its length. The estimate is
    ``sum_j sqrt(m S_j) / J``: by the Cauchy-Schwarz inequality at least the summed mean joint
    distance, and equal to it where a joint's distance is the same on every frame, so it is
    in the error's units (cm for positions in cm) and weighs a stretch by its distances, not
    by their squares.
    """

    def __init__(self, positions: np.ndarray) -> None:
        """``(F, J, 3)`` joint positions (cm)."""
        self.positions = positions - positions.reshape(-1, 3).mean(axis=0)  # fewer digits lost below
        squares = np.einsum("fjk,fjk->fj", self.positions, self.positions)
        ramp = np.arange(float(len(positions)))[:, None, None]
        self.squares = squares
        self.sum_squares = _prefix(squares)
        self.sum_positions = _prefix(self.positions)
        self.sum_timed = _prefix(ramp * self.positions)

    def __call__(self, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
        """``(S,)`` the estimate for each stretch (see the class docstring)."""
        a, b = np.asarray(starts), np.asarray(ends)
        span = (b - a).astype(np.float64)[:, None]  # n = b - a; inner frames m = n - 1, at t = i / n
        inner = span - 1
        start = self.positions[a]
        chord = self.positions[b] - start
        inside = self.sum_positions[b] - self.sum_positions[a + 1]  # sum of x_i
        timed = (self.sum_timed[b] - self.sum_timed[a + 1] - a[:, None, None] * inside) / span[..., None]  # sum t x_i
        sum_t, sum_t2 = inner / 2, inner * (2 * span - 1) / (6 * span)
        # sum |x_i - x_a - t_i c|^2, expanded
        squared = (
            self.sum_squares[b] - self.sum_squares[a + 1]
            - 2 * _dot(start, inside) - 2 * _dot(chord, timed) + inner * self.squares[a]
            + 2 * sum_t * _dot(start, chord) + sum_t2 * _dot(chord, chord)
        )
        return np.sqrt(inner * np.maximum(squared, 0.0)).mean(axis=1)


def _prefix(values: np.ndarray) -> np.ndarray:
    """``(F + 1, ...)`` sums of ``values``' first ``i`` frames."""
    return np.concatenate((np.zeros((1, *values.shape[1:])), np.cumsum(values, axis=0)))


def _dot(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``(S, J)`` joint by joint dot products of ``(S, J, 3)`` arrays."""
    return np.einsum("sjk,sjk->sj", u, v)


def removal_costs(errors: StretchErrors, keys: np.ndarray) -> np.ndarray:
    """``(K - 2,)`` how much the error grows if each inner key of ``(K,)`` sorted ``keys`` goes."""
    before, key, after = keys[:-2], keys[1:-1], keys[2:]
    return errors(before, after) - errors(before, key) - errors(key, after)


def merge_keys(errors: StretchErrors, n_frames: int, count: int) -> np.ndarray:
    """``(count,)`` sorted keys, the first and last frame among them, by bottom-up merging
    (step 1 of the module docstring) from every frame of a take of ``n_frames``."""
    keys = np.arange(n_frames)
    stretch = np.zeros(max(n_frames - 1, 0))  # the error between each two consecutive keys
    while len(keys) > count:
        merged = errors(keys[:-2], keys[2:])  # each inner key's two stretches as one
        cost = merged - stretch[:-1] - stretch[1:]
        left, right = np.append(np.inf, cost[:-1]), np.append(cost[1:], np.inf)
        cheapest = np.flatnonzero((cost < left) & (cost <= right))  # a tie goes to the left one
        removed = min(len(keys) - count, max(1, int(ROUND_SHARE * len(keys))))
        if len(cheapest) > removed:
            cheapest = cheapest[np.argpartition(cost[cheapest], removed - 1)[:removed]]
        stretch[cheapest] = merged[cheapest]
        stretch = np.delete(stretch, cheapest + 1)
        keys = np.delete(keys, cheapest + 1)
    return keys


def move_keys(errors: StretchErrors, keys: np.ndarray) -> tuple[np.ndarray, int]:
    """Each inner key of ``(K,)`` sorted ``keys`` moved to its best frame between its
    neighbours, passes repeated until none moves (step 2 of the module docstring); a key is
    tried again only once a neighbour has moved. Returns the keys and the number of passes
    that moved some."""
    keys = keys.copy()
    unsettled = np.ones(len(keys), dtype=bool)
    unsettled[[0, -1]] = False  # the first and the last frame stay
    passes = 0
    while unsettled.any():
        moved_in_pass = False
        for first in (1, 2):
            rank = np.arange(first, len(keys) - 1, 2)
            rank = rank[unsettled[rank]]
            if not len(rank):
                continue
            unsettled[rank] = False
            before, after = keys[rank - 1], keys[rank + 1]
            room = after - before - 1  # the frames each key may take, at least its own
            owner = np.repeat(np.arange(len(rank)), room)
            offset = np.concatenate(([0], np.cumsum(room)[:-1]))
            place = before[owner] + 1 + np.arange(room.sum()) - offset[owner]
            total = errors(before[owner], place) + errors(place, after[owner])
            best = np.lexsort((total, owner))[offset]  # each key's least total (the first of ties)
            now = errors(before, keys[rank]) + errors(keys[rank], after)
            moved = rank[total[best] < now * (1 - 1e-12)]
            keys[moved] = place[best][total[best] < now * (1 - 1e-12)]
            unsettled[moved - 1] = unsettled[moved + 1] = True
            unsettled[[0, -1]] = False
            moved_in_pass |= bool(len(moved))
        passes += moved_in_pass
    return keys, passes
