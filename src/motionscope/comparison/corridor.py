"""Dynamic time warping inside a corridor: for each row, a contiguous run of allowed columns.

The least-cost path from ``(0, 0)`` to ``(N - 1, M - 1)`` with steps diagonal, down or right,
over cells ``(i, j)`` with ``lo[i] <= j <= hi[i]``; a cell costs the squared Euclidean distance
between row ``i`` of the first series and row ``j`` of the second, and a step down or right
costs ``step_cost`` more. The work and the memory grow with the corridor's cells, not with
``N x M``: one row at a time, with numpy. Along a row, the cumulative cost
``D[j] = min(A[j], D[j - 1] + step_cost + c[j])`` (``A`` the best of the diagonal and the
downward steps into the cell, ``c`` the cells' costs) is a min-plus recurrence with the closed
form ``D = S + minimum.accumulate(A - S)``, ``S`` the running sum of ``step_cost + c``, so a
row is a dozen array operations. Only the step taken into each cell (one byte) is kept, for
the way back; the cells' costs are computed for a block of rows at a time, by one matrix
product over the block's columns (``BLOCK_PRODUCT``), on one thread.
"""

from __future__ import annotations

import numpy as np
from threadpoolctl import threadpool_limits

DIAGONAL, DOWN, RIGHT = 0, 1, 2
"""The step into a cell: from ``(i - 1, j - 1)``, from ``(i - 1, j)``, from ``(i, j - 1)``."""
BLOCK_PRODUCT = 2**22
"""The cells' costs are computed for blocks of rows by one matrix product of at most about
this many multiplications, with BLAS held to one thread (``threadpool_limits``): a product of
a few rows is mostly call overhead (2 rows of 500 cells and 102 features: 0.9 GFLOP/s, 16 rows:
4), and threads on a busy machine wait for a core (16 rows: 45x slower than on one thread,
under a load of 7 on 2 cores). On two 10,000-frame takes the corridor search took 2.2-2.8 s
in blocks of 2^18 multiplications (OpenBLAS's threshold for threads) and 1.2-1.3 s in blocks
of 2^22 on one thread, in one run on that loaded machine."""


def corridor_path(first: np.ndarray, second: np.ndarray, lo: np.ndarray, hi: np.ndarray, step_cost: float) -> np.ndarray:
    """The least-cost warping path between ``first`` ``(N, D)`` and ``second`` ``(M, D)``
    within the corridor ``lo``, ``hi`` (``(N,)`` integers each, non-decreasing, inclusive
    column bounds with ``lo[0] == 0`` and ``hi[-1] == M - 1``, each row's run reaching the
    previous one's: ``lo[i] <= hi[i - 1] + 1``).

    Returns:
        ``(P, 2)`` the path's ``(i, j)`` pairs from ``(0, 0)`` to ``(N - 1, M - 1)``.
    """
    with threadpool_limits(limits=1, user_api="blas"):
        steps, starts = _steps(first, second, lo, hi, step_cost)
    return _way_back(steps, starts, lo, len(first) - 1, len(second) - 1)


def _steps(first: np.ndarray, second: np.ndarray, lo: np.ndarray, hi: np.ndarray, step_cost: float) -> tuple[np.ndarray, np.ndarray]:
    """The step taken into each cell of the corridor (``(cells,)`` int8, row after row) and
    where each row's cells start (``(N + 1,)``)."""
    n, m = len(first), len(second)
    starts = np.concatenate(([0], np.cumsum(hi - lo + 1)))
    steps = np.empty(int(starts[-1]), dtype=np.int8)
    first_squared = np.einsum("ij,ij->i", first, first) + step_cost
    second_squared = np.einsum("ij,ij->i", second, second)
    block_rows = max(1, BLOCK_PRODUCT // (first.shape[1] * 2 * int(np.max(hi - lo + 1))))
    # the previous row's totals at columns -1 .. M - 1 (index j + 1), inf outside its run
    above = np.full(m + 1, np.inf)
    above[0] = 0.0  # a virtual start diagonal to (0, 0)
    for block in range(0, n, block_rows):
        rows = slice(block, min(block + block_rows, n))
        lows, highs = lo[rows].tolist(), hi[rows].tolist()
        left, right = lows[0], highs[-1] + 1
        # each cell's cost plus a step's, for the block's rows and columns
        costs = first[rows] @ second[left:right].T
        costs *= -2.0
        costs += first_squared[rows, None]
        costs += second_squared[None, left:right]
        for row, low, high, cell in zip(costs, lows, highs, starts[rows].tolist()):
            stepped = row[low - left : high - left + 1]
            diagonal = above[low : high + 1] - step_cost
            down = above[low + 1 : high + 2]
            entered = np.minimum(diagonal, down)
            row_steps = steps[cell : cell + high - low + 1]
            np.less(down, diagonal, out=row_steps.view(np.bool_))
            entered += stepped  # the best total into each cell from the row above
            running = np.add.accumulate(stepped)
            best = np.minimum.accumulate(entered - running)
            from_left = best[:-1] + running[1:]  # the total into each cell from its left
            np.copyto(row_steps[1:], RIGHT, where=from_left < entered[1:])
            np.minimum(entered[1:], from_left, out=entered[1:])
            above[low + 1 : high + 2] = entered
            above[low] = np.inf
    return steps, starts


def _way_back(steps: np.ndarray, starts: np.ndarray, lo: np.ndarray, i: int, j: int) -> np.ndarray:
    """The path's pairs, followed back from ``(i, j)`` to ``(0, 0)`` by the steps taken."""
    rows, columns = np.empty(i + j + 1, dtype=np.intp), np.empty(i + j + 1, dtype=np.intp)
    moves, first_cell, low, row_of, column_of = (a.data for a in (steps, starts, np.ascontiguousarray(lo), rows, columns))
    k = 0
    row_of[0], column_of[0] = i, j
    while i or j:
        step = moves[first_cell[i] + j - low[i]]
        if step != DOWN:
            j -= 1
        if step != RIGHT:
            i -= 1
        k += 1
        row_of[k], column_of[k] = i, j
    return np.column_stack((rows[k::-1], columns[k::-1]))
