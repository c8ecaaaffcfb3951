"""Timing shared by the benchmarks."""

from __future__ import annotations

import statistics
import time


def median_time(function, runs: int, setup=lambda: None) -> float:
    """Median seconds of ``function(setup())`` over ``runs`` after a warm-up; setup untimed."""
    function(setup())
    times = []
    for _ in range(runs):
        prepared = setup()
        start = time.perf_counter()
        function(prepared)
        times.append(time.perf_counter() - start)
    return statistics.median(times)
