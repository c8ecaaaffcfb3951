"""A batch's head start (``motionscope.corpus.head``): the last takes begun in a forked process
while Dask starts, each take run exactly once between it and the cluster, with the same
outcome as run here; a take that ends its process handed back; nothing left running."""

from __future__ import annotations

import functools
import os
import sys
import threading
import time
from pathlib import Path

import pytest

import motionscope
from motionscope.corpus.head import HeadStart, may_head_start
from motionscope.corpus.take import Outcome, analyse_take

if os.environ.get("CI", "").lower() != "true":  # on CI the test extra installs Dask: missing, these fail
    pytest.importorskip("dask.distributed", reason="batch runs on Dask: pip install \"motionscope[corpus]\"")

WAIT_S = 120.0
"""How long a test waits for the head start to have done what it waits for: far more than it needs."""


@pytest.fixture(scope="module")
def takes(data_dir: Path) -> list[str]:
    """Eight real takes: six Bandai-2 takes and two HDM05 clips."""
    bvh = sorted((data_dir / "bvh" / "bandai-2").glob("*.bvh"))[:6]
    amc = sorted((data_dir / "asf_amc" / "hdm05").glob("HDM_bk_*.amc"))[:2]
    return [str(path) for path in (*bvh, *amc)]


def jobs_of(takes: list[str]) -> dict:
    return {path: functools.partial(analyse_take, path, "robust", {}) for path in takes}


def wait_for(condition) -> None:
    deadline = time.monotonic() + WAIT_S
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"not done within {WAIT_S:g} s")
        time.sleep(0.01)


def marked_then_ended(marker: Path, status: int) -> Outcome:
    """A job that writes ``marker`` and then ends its process at once."""
    marker.write_text("begun")
    os._exit(status)


def slept(marker: Path) -> Outcome:
    """A job that writes its process's id into ``marker``, then sleeps for far longer than a test."""
    marker.write_text(str(os.getpid()))
    time.sleep(3600)
    return Outcome(str(marker))


def test_the_head_start_begins_the_last_takes_and_the_cluster_is_left_the_rest_each_once(takes):
    delivered: list[Outcome] = []
    with HeadStart(jobs_of(takes)) as head:
        wait_for(lambda: head.deliver(delivered.append) or len(delivered) >= 2)
        rest = head.take_over()
        lost = head.finish(delivered.append)
    assert lost == []
    assert rest == takes[: len(rest)] and len(rest) <= len(takes) - 2
    assert sorted(outcome.path for outcome in delivered) == sorted(takes[len(rest):])
    for outcome in delivered:  # the same as analysed in this process
        assert outcome == analyse_take(outcome.path, "robust", {})


def test_a_take_that_ends_the_head_starts_process_is_handed_back_with_those_not_begun(takes, tmp_path):
    marker = tmp_path / "begun"
    jobs = jobs_of(takes[:3])
    jobs["ends its process"] = functools.partial(marked_then_ended, marker, 3)
    delivered: list[Outcome] = []
    with HeadStart(jobs) as head:
        wait_for(marker.exists)  # begun: the last job first
        rest = head.take_over()
        lost = head.finish(delivered.append)
    assert delivered == [] and lost == ["ends its process"] and rest == takes[:3]


def test_a_head_start_never_taken_over_runs_every_job(takes):
    delivered: list[Outcome] = []
    with HeadStart(jobs_of(takes[:3])) as head:
        lost = head.finish(delivered.append)
    assert lost == [] and [outcome.path for outcome in delivered] == takes[:3][::-1]  # the last first


def marked_outcome(marker: Path, size: int) -> Outcome:
    """A job that writes ``marker`` when it begins, and gives an outcome of about ``size`` bytes."""
    marker.write_text("begun")
    return Outcome(str(marker), kind="unreadable", error="x" * size)


@pytest.mark.skipif(sys.platform != "linux", reason="only Linux lets a pipe grow (F_SETPIPE_SZ)")
def test_the_head_start_never_waits_for_its_outcomes_to_be_read(tmp_path):
    """Outcomes of 320 KiB in all, five times what a pipe holds by default (64 KiB): unread (as
    while this process imports Dask) they all fit, so the first job, begun last, begins."""
    markers = [tmp_path / f"job-{index}" for index in range(40)]
    jobs = {str(marker): functools.partial(marked_outcome, marker, 8192) for marker in markers}
    delivered: list[Outcome] = []
    with HeadStart(jobs) as head:
        wait_for(markers[0].exists)
        assert head.finish(delivered.append) == []
    assert [outcome.path for outcome in delivered] == list(jobs)[::-1]


def test_leaving_before_the_cluster_takes_over_stops_the_head_start(tmp_path):
    marker = tmp_path / "pid"
    with HeadStart({"sleeps": functools.partial(slept, marker)}):
        wait_for(lambda: marker.exists() and marker.read_text() != "")
    with pytest.raises(ProcessLookupError):  # ended and reaped
        os.kill(int(marker.read_text()), 0)


def test_a_batch_ending_the_head_starts_process_reports_only_that_take(takes, tmp_path):
    """The killer is the last job, so the head start begins it first; on the cluster it kills
    a worker twice and is reported; every real take has its row, as analysed here."""
    from motionscope.corpus.engine import run_on_dask

    jobs = jobs_of(takes)
    jobs["ends its process"] = functools.partial(marked_then_ended, tmp_path / "begun", 3)
    outcomes: list[Outcome] = []
    run_on_dask(jobs, outcomes.append, workers=1, scheduler=None)
    failed = [(o.path, o.kind, o.error) for o in outcomes if o.row is None]
    assert failed == [("ends its process", "worker", "its worker died 2 times while analysing it")]
    assert sorted(o.path for o in outcomes if o.row is not None) == sorted(takes)
    by_path = {o.path: o for o in outcomes}
    assert all(by_path[path] == analyse_take(path, "robust", {}) for path in takes)


def test_a_bad_option_is_told_before_any_take_begins(takes, tmp_path):
    from motionscope.corpus.engine import run_on_dask
    from motionscope.errors import OptionError

    marker = tmp_path / "begun"
    jobs = {"a": functools.partial(marked_then_ended, marker, 0), "b": functools.partial(marked_then_ended, marker, 0)}
    with pytest.raises(OptionError, match="--workers 0"):
        run_on_dask(jobs, lambda outcome: None, workers=0, scheduler=None)
    assert not marker.exists()


def test_there_is_no_head_start_while_another_thread_runs():
    release = threading.Event()
    other = threading.Thread(target=release.wait)
    other.start()
    try:
        assert not may_head_start()
    finally:
        release.set()
        other.join()


def test_a_head_start_changes_no_table(takes, monkeypatch):
    import motionscope.corpus.engine as engine

    monkeypatch.setattr(engine, "may_head_start", lambda: False)
    without = motionscope.batch(takes, workers=1)
    begun = []

    class Counted(HeadStart):
        def take_over(self) -> list[str]:
            wait_for(lambda: self._begun.value >= 1)  # however slow the machine, it has begun one
            rest = super().take_over()
            begun.append(len(takes) - len(rest))
            return rest

    monkeypatch.setattr(engine, "may_head_start", lambda: True)
    monkeypatch.setattr(engine, "HeadStart", Counted)
    with_head = motionscope.batch(takes, workers=1)
    assert len(begun) == 1 and begun[0] >= 1
    assert with_head.takes.equals(without.takes) and with_head.segments.equals(without.segments)


def test_a_head_start_that_cannot_fork_leaves_the_takes_to_the_workers(takes, monkeypatch):
    import motionscope.corpus.engine as engine

    class Unforked(HeadStart):
        def __init__(self, jobs) -> None:
            raise BlockingIOError(11, "Resource temporarily unavailable")  # as fork fails with no process to spare

    monkeypatch.setattr(engine, "may_head_start", lambda: True)
    monkeypatch.setattr(engine, "HeadStart", Unforked)
    corpus = motionscope.batch(takes[:3], workers=1)
    assert corpus.errors.num_rows == 0 and corpus.takes.column("path").to_pylist() == sorted(takes[:3])
