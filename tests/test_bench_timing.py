"""The benchmarks' shared timing (``benchmarks/timing.py``): how RESULTS.md states a figure's
spread over its runs and judges a goal on it."""

import argparse

import pytest
from benchmarks.timing import MIN_RUNS, Spread, add_runs_option, goal, spread_time


def test_a_spread_is_the_median_and_the_extremes_written_median_min_max():
    spread = Spread.of([0.3, 0.1, 0.2, 0.5, 0.4])
    assert (spread.median, spread.low, spread.high) == (0.3, 0.1, 0.5)
    assert f"{spread:.3f}" == "0.300 [0.100-0.500]"
    assert f"{spread.scaled(1e3):.0f}" == "300 [100-500]"


def test_a_ratio_of_runs_not_paired_spans_the_widest_it_can_be():
    ours, theirs = Spread(1.0, 0.8, 1.25), Spread(3.0, 2.0, 4.0)
    ratio = theirs.over(ours)
    assert (ratio.median, ratio.low, ratio.high) == (3.0, 2.0 / 1.25, 4.0 / 0.8)


def test_a_goal_is_met_only_when_its_whole_spread_meets_it():
    assert goal(Spread(0.9, 0.8, 0.95), 1.0) == "met"
    assert goal(Spread(0.9, 0.8, 1.1), 1.0).startswith("met by the median, not over the whole spread")
    assert goal(Spread(1.1, 0.9, 1.2), 1.0).startswith("NOT met by the median (met at the spread's best end")
    assert goal(Spread(1.1, 1.05, 1.2), 1.0) == "NOT met"
    assert goal(Spread(2.0, 1.8, 2.2), 1.7, at_most=False) == "met"
    assert goal(Spread(1.6, 1.5, 1.8), 1.7, at_most=False).startswith("NOT met by the median (met at the spread's best end")


def test_spread_time_runs_the_function_once_to_warm_up_then_runs_times_on_fresh_setups():
    calls, setups = [], iter(range(100))
    spread = spread_time(calls.append, 5, lambda: next(setups))
    assert calls == [0, 1, 2, 3, 4, 5]
    assert 0 <= spread.low <= spread.median <= spread.high


def test_runs_under_the_least_are_refused():
    parser = argparse.ArgumentParser()
    add_runs_option(parser)
    assert parser.parse_args([]).runs == MIN_RUNS
    with pytest.raises(SystemExit):
        parser.parse_args(["--runs", str(MIN_RUNS - 1)])
