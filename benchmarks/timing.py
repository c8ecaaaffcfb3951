"""Timing shared by the benchmarks: every timed figure is run at least ``MIN_RUNS`` times and
reported as its median with its spread, ``median [min-max]``, beside the machine's load average."""

from __future__ import annotations

import argparse
import os
import statistics
import time
from collections.abc import Iterable
from dataclasses import dataclass

MIN_RUNS = 5
"""The fewest timed runs a figure of RESULTS.md is given from, so that its spread means something."""


@dataclass(frozen=True)
class Spread:
    """A figure over repeated runs (seconds, or any one unit): the median, the lowest and the highest."""

    median: float
    low: float
    high: float

    @classmethod
    def of(cls, values: Iterable[float]) -> Spread:
        values = list(values)
        return cls(statistics.median(values), min(values), max(values))

    def scaled(self, factor: float) -> Spread:
        """The same figure in another unit (``factor`` > 0: e.g. 1e3 for seconds to ms)."""
        return Spread(self.median * factor, self.low * factor, self.high * factor)

    def over(self, other: Spread) -> Spread:
        """This figure over ``other``: the ratio of the medians, and from this one's lowest over the
        other's highest to its highest over the other's lowest (runs not paired: the widest the ratio
        can be over the runs)."""
        return Spread(self.median / other.median, self.low / other.high, self.high / other.low)

    def __format__(self, spec: str) -> str:
        """``f"{spread:.3f}"`` gives ``0.344 [0.327-0.355]``: the median, then the spread."""
        return f"{self.median:{spec}} [{self.low:{spec}}-{self.high:{spec}}]"


def goal(figure: Spread, limit: float, at_most: bool = True) -> str:
    """Whether ``figure`` meets a goal of at most (or at least) ``limit``, as far as its spread says:
    ``met`` when the whole spread does, ``NOT met`` when the median does not, else met by the median only."""
    worst, best = (figure.high, figure.low) if at_most else (figure.low, figure.high)
    meets = (lambda value: value <= limit) if at_most else (lambda value: value >= limit)
    if meets(worst):
        return "met"
    if meets(figure.median):
        return f"met by the median, not over the whole spread (up to {worst:.4g})"
    return "NOT met" + (f" by the median (met at the spread's best end, {best:.4g})" if meets(best) else "")


def spread_time(function, runs: int, setup=lambda: None) -> Spread:
    """Seconds of ``function(setup())`` over ``runs`` runs after a warm-up; setup untimed."""
    function(setup())
    times = []
    for _ in range(runs):
        prepared = setup()
        start = time.perf_counter()
        function(prepared)
        times.append(time.perf_counter() - start)
    return Spread.of(times)


def run_count(text: str) -> int:
    """``--runs``'s type: a count of timed runs, at least ``MIN_RUNS``."""
    runs = int(text)
    if runs < MIN_RUNS:
        raise argparse.ArgumentTypeError(f"at least {MIN_RUNS}, so that the spread means something")
    return runs


def add_runs_option(parser: argparse.ArgumentParser, default: int = MIN_RUNS, what: str = "timed runs of each figure") -> None:
    """The benchmarks' ``--runs`` option (default and least ``MIN_RUNS``)."""
    parser.add_argument("--runs", type=run_count, default=default, help=f"{what} after a warm-up (at least {MIN_RUNS})")


def load_average() -> str:
    """The machine's load average over 1, 5 and 15 minutes, as RESULTS.md gives it."""
    return ", ".join(f"{load:.2f}" for load in os.getloadavg())


def load_note(start: str) -> str:
    """A sentence for RESULTS.md: the load average at the start (``load_average()`` then) and now."""
    return (f"Load average (1, 5, 15 min) at the start {start}, at the end {load_average()}, "
            f"on {os.cpu_count()} cores: other processes running lengthen every run and widen the spread.")
