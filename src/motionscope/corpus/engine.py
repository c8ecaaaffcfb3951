"""The takes run on Dask: a ``LocalCluster`` of worker processes by default, or an existing
cluster at a scheduler's address.

Without a time limit the takes go out in chunks, two chunks per worker thread at a time, so a
worker never waits for the client. With a time limit they go out one by one, one per thread, so
each take starts when it is handed out and its limit is counted from then; a take over its limit
is reported as ``timeout`` and its worker restarted (the cluster's nanny starts a new one). The
takes of a chunk whose worker dies are handed out again one by one; a single take whose worker
dies is handed out once more, then reported as ``worker``.

On this machine's own cluster, without a time limit, the last takes begin in a head start
(``head.HeadStart``) while Dask is imported and the cluster starts.
"""

from __future__ import annotations

import contextlib
import importlib
import importlib.util
import logging
import time
import uuid
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

from motionscope.corpus.head import HeadStart, may_head_start
from motionscope.corpus.progress import progress_bar
from motionscope.corpus.take import Outcome
from motionscope.errors import OptionError
from motionscope.text import one_line

if TYPE_CHECKING:
    from distributed import Client, Future

INSTALL = 'the batch runs on Dask, which is not installed: pip install "motionscope[corpus]"'
CONNECT_TIMEOUT_S = 30.0
"""How long to wait for a scheduler to answer, and for its first worker to join."""
QUEUED = 2
"""Chunks handed out per worker thread when there is no time limit."""
CHUNKS_PER_THREAD = 4
MAX_CHUNK = 16
"""Without a time limit, the takes go out in chunks of up to ``MAX_CHUNK``, at least
``CHUNKS_PER_THREAD`` per worker thread: one Dask task per take costs about as much as
analysing a short take (tens of ms), and the chunks keep the workers evenly busy to the end."""
RETRIES = 1
"""How many more times a take whose worker died is handed out."""
LOCAL_WORKERS = {
    "distributed.worker.multiprocessing-method": "fork",
    "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
    "distributed.worker.profile.enabled": False,
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.admin.tick.interval": "1s",
}
"""How a ``LocalCluster``'s workers start: forked from this process once it has imported the
analysis, so that each worker starts in a tenth of a second with numpy and motionscope
already imported (spawned, each took about 2.5 s to start and import them: more than the
whole work of a hundred short takes); without Dask's ``MALLOC_TRIM_THRESHOLD_``, which its
nanny writes into this process's own ``os.environ`` before starting a worker (a forked worker
keeps the allocator this process started with, since glibc reads that variable only at a
process's start, so the setting would change nothing in the workers and only leave the
variable behind in the caller's environment); and without what only a dashboard reads
(there is none): the statistical profiler, which samples the running take's stack every
10 ms, a system monitor every 0.5 s and an event-loop check every 20 ms took 8-10 % of a
worker's CPU beside the take, 2 % without them."""


LOCAL_CLUSTER = {"threads_per_worker": 1, "processes": True, "dashboard_address": None, "silence_logs": logging.CRITICAL}
"""How a batch's ``LocalCluster`` is made, beside its ``n_workers``: one thread per worker
process, no dashboard, and Dask's own log quiet up to its critical messages: a take that fails
or a worker that dies is reported in the errors table, and what Dask logs of it (as when a
worker's heartbeat meets the scheduler closing at a batch's end, a traceback on stderr) tells a
user nothing more."""


@dataclass
class Running:
    """A chunk of takes handed out: their paths, when (``time.monotonic()``), and how many
    times before (a single take only)."""

    paths: tuple[str, ...]
    started: float
    retried: int


def run_on_dask(
    jobs: Mapping[str, Callable[[], Outcome]],
    on_outcome: Callable[[Outcome], None],
    *,
    workers: int | None,
    scheduler: str | None,
    analysis: Iterable[str] = (),
    time_limit_s: float | None = None,
    progress: bool = False,
) -> None:
    """Run each take's job (``run_takes``) on the cluster of ``dask_client(workers, scheduler)``,
    with a progress bar on stderr if ``progress``. The modules named in ``analysis`` are imported
    first, so that a new ``LocalCluster``'s workers fork with them. On such a cluster, without a
    time limit, the last jobs begin in a head start (``head.HeadStart``) while Dask is imported
    and the cluster starts, where this process may fork one (``head.may_head_start``).

    Raises:
        OptionError: as ``dask_client``, before any job has begun.
    """
    check_cluster(workers, scheduler)
    if importlib.util.find_spec("distributed") is None:
        raise OptionError(INSTALL)
    for module in analysis:
        importlib.import_module(module)
    head = None
    if scheduler is None and time_limit_s is None and len(jobs) > 1 and may_head_start():
        with contextlib.suppress(OSError):  # no process to spare (EAGAIN, ENOMEM): the takes wait for the workers
            head = HeadStart(jobs)
    with head or contextlib.nullcontext(), progress_bar(len(jobs), progress) as advance:

        def ended(outcome: Outcome) -> None:
            on_outcome(outcome)
            advance(outcome.row is None)

        with dask_client(workers, scheduler) as client:
            if head is None:
                run_takes(client, jobs, time_limit_s, ended)
                return
            run_takes(client, {path: jobs[path] for path in head.take_over()}, None, ended, head)
            lost = head.finish(ended)
            if lost:
                run_takes(client, {path: jobs[path] for path in lost}, None, ended)


def distributed_module():
    """``dask.distributed``, or an ``OptionError`` saying how to install it."""
    try:
        import dask.distributed
    except ImportError:
        raise OptionError(INSTALL) from None
    return dask.distributed


@contextlib.contextmanager
def dask_client(workers: int | None, scheduler: str | None) -> Iterator[Client]:
    """A client of the cluster at ``scheduler`` (``tcp://HOST:8786``), else of a new
    ``LocalCluster`` of ``workers`` processes (default: one per core) with one thread each,
    forked from this process with what it has imported (``LOCAL_WORKERS``), closed on leaving.

    Raises:
        OptionError: Dask is not installed, the scheduler does not answer or has no worker,
            ``workers`` is below 1, or both are given.
    """
    distributed = distributed_module()
    import dask

    check_cluster(workers, scheduler)
    # A take whose worker dies is failed at once by the scheduler (KilledWorker) and retried
    # here, once: the scheduler's default would kill three more workers with it first.
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        if scheduler is None:
            with dask.config.set(LOCAL_WORKERS):
                cluster = distributed.LocalCluster(n_workers=workers, **LOCAL_CLUSTER)
                with cluster, distributed.Client(cluster) as client:
                    yield client
            return
        try:
            client = distributed.Client(scheduler, timeout=CONNECT_TIMEOUT_S)
        except (OSError, ValueError) as error:
            raise OptionError(f"--scheduler {scheduler}: cannot reach the scheduler ({one_line(str(error))})") from None
        with client:
            try:
                client.wait_for_workers(1, timeout=CONNECT_TIMEOUT_S)
            except (OSError, TimeoutError):
                raise OptionError(f"--scheduler {scheduler}: no worker joined within {CONNECT_TIMEOUT_S:g} s") from None
            yield client


def check_cluster(workers: int | None, scheduler: str | None) -> None:
    """Refuse ``--workers`` (``workers=``) that is not a whole number from 1, or given with ``--scheduler``.

    Raises:
        OptionError: saying which.
    """
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise OptionError(f"--workers {workers!r}: expected a whole number, 1 or more")
    if scheduler is not None and workers is not None:
        raise OptionError("--workers starts workers on this machine; with --scheduler the cluster has its own: give one of them")


def run_takes(
    client: Client,
    jobs: Mapping[str, Callable[[], Outcome]],
    time_limit_s: float | None,
    on_outcome: Callable[[Outcome], None],
    head: HeadStart | None = None,
) -> None:
    """Run each take's job (path -> a call that must pickle: a ``functools.partial`` of a
    module's function) on ``client``'s cluster, in the order given, calling ``on_outcome`` with
    each take's ``Outcome`` as it ends (in no set order), and with each that ``head`` (taken
    over) has sent meanwhile."""
    distributed = distributed_module()
    slots = _threads(client)
    size = 1 if time_limit_s is not None else max(1, min(MAX_CHUNK, len(jobs) // (slots * CHUNKS_PER_THREAD)))
    paths = list(jobs)
    waiting = [tuple(paths[start:start + size]) for start in range(0, len(paths), size)][::-1]
    running: dict[Future, Running] = {}

    def hand_out(chunk: tuple[str, ...], retried: int) -> None:
        future = client.submit(run_chunk, [jobs[path] for path in chunk], key=f"motionscope-takes-{uuid.uuid4().hex}")
        running[future] = Running(chunk, time.monotonic(), retried)

    # Without a time limit each thread has one chunk running and one waiting, so that no worker
    # waits for the round trip to the client; with one, a single take is handed out only when
    # a thread is free, so that it starts when it is handed out.
    per_thread = 1 if time_limit_s is not None else QUEUED
    # takes whose worker died run one at a time with nothing beside them, so that a death is
    # their own: a worker's death fails every task it holds, the queued ones too
    suspects: list[tuple[tuple[str, ...], int]] = []
    while waiting or running or suspects:
        if suspects:
            if not running:
                hand_out(*suspects.pop())
        else:
            while waiting and len(running) < slots * per_thread:
                hand_out(waiting.pop(), 0)
        timeout = None
        if time_limit_s is not None:
            timeout = max(0.0, min(job.started for job in running.values()) + time_limit_s - time.monotonic())
        try:
            done = distributed.wait(list(running), timeout=timeout, return_when="FIRST_COMPLETED").done
        except TimeoutError:
            done = set()
        if head is not None:
            head.deliver(on_outcome)
        for future in done:
            job = running.pop(future)
            outcomes = _outcomes(future, job)
            if outcomes is not None:
                for outcome in outcomes:
                    on_outcome(outcome)
                continue
            # its worker died: a chunk's takes again one by one (which of them killed it is not
            # known), a single take once more, each alone; on the workers there are now
            retried = job.retried + 1 if len(job.paths) == 1 else 0
            suspects.extend(((path,), retried) for path in reversed(job.paths))
            slots = _threads(client)
        if time_limit_s is not None and _stop_overdue(client, running, time_limit_s, on_outcome):
            slots = _threads(client)


def run_chunk(calls: list[Callable[[], Outcome]]) -> list[Outcome]:
    """What a worker runs: the takes of one chunk in turn."""
    return [call() for call in calls]


def _threads(client: Client) -> int:
    """How many threads the cluster's workers have (at least 1: a restarting worker comes back)."""
    return max(1, sum(client.nthreads().values()))


def _outcomes(future: Future, job: Running) -> list[Outcome] | None:
    """The chunk's ``Outcome``s; None if its worker died and its takes may be handed out again."""
    if future.status == "finished":
        return future.result()
    from distributed import KilledWorker

    error = future.exception() if future.status == "error" else None
    if error is None or isinstance(error, KilledWorker):
        if len(job.paths) > 1 or job.retried < RETRIES:
            return None
        return [Outcome(job.paths[0], kind="worker", error=f"its worker died {job.retried + 1} times while analysing it")]
    why = one_line(f"the worker could not run it: {type(error).__name__}: {error}")
    return [Outcome(path, kind="worker", error=why) for path in job.paths]


def _stop_overdue(client: Client, running: dict[Future, Running], time_limit_s: float, on_outcome: Callable[[Outcome], None]) -> bool:
    """Report the takes running longer than ``time_limit_s`` as ``timeout``, and restart the
    workers they hold; whether there were any."""
    now = time.monotonic()
    overdue = [future for future, job in running.items() if now - job.started >= time_limit_s]
    if not overdue:
        return False
    keys = {future.key for future in overdue}
    held = [worker for worker, processing in client.processing().items() if keys & set(processing)]
    for future in overdue:
        job = running.pop(future)
        future.cancel()
        on_outcome(Outcome(job.paths[0], kind="timeout", error=f"took longer than the time limit of {time_limit_s:g} s"))
    if held:
        client.restart_workers(held, raise_for_error=False)
    return True
