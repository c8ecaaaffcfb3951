"""``match``: the takes of a corpus nearest to a query by ``compare``'s distance, and the
distance of every pair of a corpus, on the same Dask engine as ``batch``.

One task per take: it compares the take with each of the references it is given
(``motionscope.compare(reference, take).distance``): the query, or for every pair the takes
before it in path order. Each worker keeps the motions it has read (at most ``CACHED``), so a
take is read once per worker, not once per pair.
"""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from motionscope.corpus.engine import run_on_dask
from motionscope.corpus.inputs import Named, find_inputs
from motionscope.corpus.tables import check_not_takes, check_output, companions, errors_schema, table_of, write_in_turn
from motionscope.corpus.take import Outcome, unreadable
from motionscope.errors import MotionscopeError, OptionError
from motionscope.io.load import check_load_options

if TYPE_CHECKING:
    import pyarrow as pa

    from motionscope.motion import Motion

CACHED = 256
"""Motions a worker keeps between tasks."""


@dataclass(frozen=True)
class Match:
    """One take of the corpus against the query: its ``rank`` (1: nearest), ``path`` and ``distance``."""

    rank: int
    path: str
    distance: float


@dataclass(frozen=True)
class Matches:
    """``match``'s answer: the ``query``, its ``nearest`` takes, nearest first, and the
    ``errors`` (``path``, ``kind``, ``error``) of the takes that could not be compared."""

    query: str
    nearest: tuple[Match, ...]
    errors: tuple[dict[str, str | None], ...]

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready: ``query``, ``matches`` (``rank``, ``path``, ``distance``), ``errors``."""
        return {"query": self.query, "matches": [vars(match) for match in self.nearest], "errors": list(self.errors)}


COMPARISON = ("motionscope.comparison.run", "motionscope.io", "dtaidistance.dtw")
"""The modules ``distances_to`` imports when it first runs (``engine.run_on_dask``'s ``analysis``)."""


@functools.lru_cache(maxsize=CACHED)
def _motion(path: str, load_options: tuple[tuple[str, Any], ...]) -> Motion:
    from motionscope.io import load

    return load(path, **dict(load_options))


def distances_to(take: str, references: tuple[str, ...], load_options: tuple[tuple[str, Any], ...]) -> Outcome:
    """``compare(reference, take).distance`` for each of ``references``, as the ``Outcome``'s
    row (reference -> ``(distance, None)``, or ``(None, error)`` where that pair cannot be
    compared); the take itself unreadable is the ``Outcome``'s error."""
    from motionscope.comparison.run import compare

    try:
        motion = _motion(take, load_options)
    except (MotionscopeError, OSError) as error:
        return Outcome(take, kind="unreadable", error=unreadable(take, error))
    row: dict[str, Any] = {}
    for reference in references:
        try:
            row[reference] = (compare(_motion(reference, load_options), motion).distance, None)
        except (MotionscopeError, OSError) as error:
            row[reference] = (None, unreadable(reference, error))
    return Outcome(take, row)


def match(
    query: str | os.PathLike[str],
    corpus: Named,
    k: int = 5,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = False,
    **load_options: Any,
) -> Matches:
    """The ``k`` takes of ``corpus`` (files, folders, globs, as ``batch`` reads them; the query
    itself left out) nearest to ``query`` by ``compare(query, take).distance``.

    Raises:
        OptionError: ``k`` below 1, nothing to compare with, and as ``batch``.
        MotionscopeError: the query cannot be read.
    """
    if isinstance(k, bool) or not isinstance(k, int) or k < 1:
        raise OptionError(f"-k {k!r}: expected a whole number, 1 or more")
    check_load_options(**load_options)
    query_path = str(Path(os.path.abspath(query)))
    options = tuple(sorted((name, value) for name, value in load_options.items() if value is not None))
    _motion(query_path, options)  # an unreadable query is told before any work
    found = find_inputs(corpus)
    takes = [str(path) for path in found.takes if str(path) != query_path]
    if not takes:
        raise OptionError("the corpus holds no take but the query")
    outcomes = _run(takes, lambda take: (query_path,), options, workers, scheduler, progress)
    errors = [_error(o) for o in outcomes if o.row is None]
    distances = []
    for outcome in outcomes:
        if outcome.row is not None:
            distance, error = outcome.row[query_path]
            if error is None:
                distances.append((distance, outcome.path))
            else:
                errors.append({"path": outcome.path, "kind": "unreadable", "error": error})
    errors += found.errors()
    nearest = tuple(Match(rank, path, distance) for rank, (distance, path) in enumerate(sorted(distances)[:k], start=1))
    return Matches(query_path, nearest, tuple(sorted(errors, key=lambda error: str(error["path"]))))


@dataclass(frozen=True)
class Distances:
    """``match --all``'s answer: two pyarrow tables, and the files written (none without an output).

    Attributes:
        pairs: every pair of takes, ``reference`` before ``take`` in path order: ``reference``,
            ``take``, ``distance`` (null where the pair cannot be compared) and ``error`` (null
            where it could), sorted.
        errors: one row per input that could not be compared at all, as ``batch``'s errors
            table: ``path``, ``kind``, ``error`` (a take that cannot be read, an unsupported
            file or one that is not a file named, a link to nothing), sorted by path.
        written: the pairs' file, then the errors' file beside it.
    """

    pairs: pa.Table
    errors: pa.Table
    written: tuple[Path, ...] = ()

    def to_pandas(self) -> tuple[Any, Any]:
        """The two tables as pandas DataFrames (pandas must be installed)."""
        return self.pairs.to_pandas(), self.errors.to_pandas()


def match_all(
    corpus: Named,
    output: str | os.PathLike[str] | None = None,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = False,
    **load_options: Any,
) -> Distances:
    """``compare(a, b).distance`` for every pair of takes of ``corpus``, ``a`` before ``b`` in
    path order, written if ``output`` (``NAME.parquet``) is given: the pairs there and the
    errors beside it (``NAME.errors.parquet``), each atomically, the errors first."""
    import pyarrow as pa

    check_load_options(**load_options)
    target = None if output is None else Path(output)
    if target is not None:
        check_output(target, companions(target)[1:])
    found = find_inputs(corpus)
    if target is not None:
        check_not_takes([target, companions(target)[1]], found.takes)
    takes = [str(path) for path in found.takes]
    before = {take: tuple(takes[:n]) for n, take in enumerate(takes)}
    options = tuple(sorted((name, value) for name, value in load_options.items() if value is not None))
    outcomes = _run(takes, before.__getitem__, options, workers, scheduler, progress)
    failed = {o.path: o.error for o in outcomes if o.row is None}
    rows = []
    for outcome in outcomes:
        for reference in before[outcome.path]:
            if outcome.row is None or reference in failed:
                rows.append((reference, outcome.path, None, failed.get(outcome.path) or failed[reference]))
            else:
                rows.append((reference, outcome.path, *outcome.row[reference]))
    rows.sort(key=lambda row: (row[0], row[1]))
    schema = pa.schema([("reference", pa.string()), ("take", pa.string()), ("distance", pa.float64()), ("error", pa.string())])
    pairs = pa.Table.from_pylist([dict(zip(schema.names, row)) for row in rows], schema=schema)
    errors = table_of([_error(o) for o in outcomes if o.row is None] + found.errors(), errors_schema())
    if target is None:
        return Distances(pairs, errors)
    _, errors_path = companions(target)
    write_in_turn([(errors_path, errors), (target, pairs)])
    return Distances(pairs, errors, (target, errors_path))


def _run(takes, references_of, options, workers, scheduler, progress) -> list[Outcome]:
    """Every take's ``distances_to`` its references, on Dask, sorted by path. The takes with
    the most references go out first, so that the last ones out are short and no worker is
    left with a long one at the end (``match --all``: take ``n`` has ``n`` references)."""
    outcomes: list[Outcome] = []
    most_first = sorted(takes, key=lambda take: len(references_of(take)), reverse=True)
    jobs = {take: functools.partial(distances_to, take, references_of(take), options) for take in most_first}
    run_on_dask(jobs, outcomes.append, workers=workers, scheduler=scheduler, analysis=COMPARISON, progress=progress)
    return sorted(outcomes, key=lambda outcome: outcome.path)


def _error(outcome: Outcome) -> dict[str, str | None]:
    return {"path": outcome.path, "kind": outcome.kind, "error": outcome.error}
