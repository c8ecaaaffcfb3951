"""A head start: the last takes of a batch begun in a process forked from this one while Dask is
imported and its cluster starts, about half a second in which the machine's other cores would
otherwise wait, until the cluster takes over every take not yet begun.

The head start takes its jobs from the end of the list, one at a time, and ends once the cluster
has taken over (it finishes the take it is on). ``match`` hands out its longest jobs first, so
its head start begins the shortest. A take whose analysis ends the head start's process is
handed to the cluster with the takes not begun, where a worker's death is handled
(``engine.run_takes``).
"""

from __future__ import annotations

import contextlib
import multiprocessing
import sys
import threading
from collections.abc import Callable, Mapping, Sequence
from multiprocessing.connection import Connection
from typing import Any

from motionscope.corpus.take import Outcome

PIPE_BYTES = 1 << 20
"""The size asked for the pipe the outcomes come back through (Linux's largest by default):
room for those of some 600 short takes, so that the head start never waits for this process,
busy importing Dask, to read them (the default 64 KiB held about 40 Bandai takes')."""


def may_head_start() -> bool:
    """Whether this process can fork a head start: where ``fork`` exists, and only while no
    other thread runs (a thread holding a lock when the process forks would leave that lock
    held for ever in the child; in a notebook, for one, a head start is left out)."""
    return "fork" in multiprocessing.get_all_start_methods() and threading.active_count() == 1


class HeadStart:
    """The jobs (path -> a call giving its ``Outcome``) begun, last first, in a forked process
    from the moment this is made; a context manager that stops that process on leaving."""

    def __init__(self, jobs: Mapping[str, Callable[[], Outcome]]) -> None:
        context = multiprocessing.get_context("fork")
        self._paths = list(jobs)
        self._begun = context.Value("q", 0)
        """How many jobs, from the end, the head start has begun; set to all by ``take_over``."""
        self._taken_over: int | None = None
        self._delivered: set[int] = set()
        self._outcomes, sender = context.Pipe(duplex=False)
        _enlarge(sender)
        self._process = context.Process(target=_begin_each, args=(list(jobs.values()), self._begun, sender), daemon=True)
        self._process.start()
        sender.close()

    def __enter__(self) -> HeadStart:
        return self

    def __exit__(self, *exc_info: Any) -> None:
        if self._process.is_alive():
            self._process.kill()
        self._process.join()
        self._outcomes.close()

    def take_over(self) -> list[str]:
        """The paths of the jobs the head start has not begun and now never will, in order."""
        with self._begun.get_lock():
            self._taken_over = self._begun.value
            self._begun.value = len(self._paths)
        return self._paths[: len(self._paths) - self._taken_over]

    def deliver(self, on_outcome: Callable[[Outcome], None]) -> None:
        """Call ``on_outcome`` with each ``Outcome`` the head start has sent so far."""
        while not self._outcomes.closed and self._outcomes.poll():
            self._receive(on_outcome)

    def finish(self, on_outcome: Callable[[Outcome], None]) -> list[str]:
        """Wait for the head start's end (after the take it is on, once taken over; else after
        every job), calling ``on_outcome`` with each ``Outcome`` still to come; the paths of the
        jobs it began and gave no outcome for (its process died), in order."""
        while not self._outcomes.closed:
            self._receive(on_outcome)
        self._process.join()
        begun = self._begun.value if self._taken_over is None else self._taken_over
        first = len(self._paths) - begun
        return [path for index, path in enumerate(self._paths) if index >= first and index not in self._delivered]

    def _receive(self, on_outcome: Callable[[Outcome], None]) -> None:
        try:
            index, outcome = self._outcomes.recv()
        except EOFError:
            self._outcomes.close()
            return
        self._delivered.add(index)
        on_outcome(outcome)


def _enlarge(pipe: Connection) -> None:
    """Ask for ``PIPE_BYTES`` of room in ``pipe`` where the system lets a pipe grow (Linux)."""
    import fcntl

    with contextlib.suppress(AttributeError, OSError):  # elsewhere, or above the system's limit
        fcntl.fcntl(pipe.fileno(), fcntl.F_SETPIPE_SZ, PIPE_BYTES)


def _begin_each(calls: Sequence[Callable[[], Outcome]], begun: Any, outcomes: Connection) -> None:
    """What the head start's process runs: the calls from the last, each ``Outcome`` sent back
    with the call's index as it ends, until none is left to begin."""
    try:
        while True:
            with begun.get_lock():
                if begun.value >= len(calls):
                    return
                begun.value += 1
                index = len(calls) - begun.value
            outcomes.send((index, calls[index]()))
    except BaseException:  # the cluster runs again what did not come back, and reports its errors
        sys.exit(1)
