"""``batch``: a corpus of takes analysed on Dask into three tables, resumable."""

from __future__ import annotations

import functools
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from motionscope.corpus.engine import check_cluster, run_on_dask
from motionscope.corpus.identity import identify, options_key, stat_of
from motionscope.corpus.inputs import Named, find_inputs
from motionscope.corpus.tables import (
    check_not_takes,
    check_output,
    companions,
    errors_schema,
    load_writer,
    read_previous,
    segments_schema,
    table_of,
    takes_schema,
    write_tables,
)
from motionscope.corpus.take import ANALYSIS, Outcome, analyse_take
from motionscope.errors import OptionError
from motionscope.io.load import check_load_options

if TYPE_CHECKING:
    import pyarrow as pa

METHODS = ("paper", "robust", "simplify")


@dataclass(frozen=True)
class Corpus:
    """What ``batch`` gave: three pyarrow tables, rows sorted by path (columns: docs/corpus.md).

    Attributes:
        takes: one row per take analysed.
        segments: one row per segment between a take's static states.
        errors: one row per file that failed: ``path``, ``kind``, ``error``.
        reused: how many takes' rows came from the former output unchanged.
        passed_over: how many files in the folders were of other types.
        written: the files written (none without an output).
    """

    takes: pa.Table
    segments: pa.Table
    errors: pa.Table
    reused: int = 0
    passed_over: int = 0
    written: tuple[Path, ...] = field(default=())

    def to_pandas(self) -> tuple[Any, Any, Any]:
        """The three tables as pandas DataFrames (pandas must be installed)."""
        return self.takes.to_pandas(), self.segments.to_pandas(), self.errors.to_pandas()


def batch(
    inputs: Named,
    output: str | os.PathLike[str] | None = None,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    method: str = "robust",
    time_limit_s: float | None = None,
    progress: bool = False,
    **load_options: Any,
) -> Corpus:
    """Analyse every take of ``inputs`` (files, folders walked recursively, globs) on Dask.

    Args:
        inputs: what to read; see ``motionscope.corpus.inputs.find_inputs``.
        output: ``NAME.parquet``: the tables are written there and beside it
            (``NAME.segments.parquet``, ``NAME.errors.parquet``), and a former batch's rows
            there are reused for takes whose file (size, modification time, content hash) and
            options are unchanged. None: nothing written, nothing reused.
        workers: processes of the ``LocalCluster`` started for the batch (default: one per core);
            while it starts, its last takes begin in a head start (``motionscope.corpus.head``).
        scheduler: the address of an existing Dask scheduler (``tcp://HOST:8786``) instead.
        method: the keyframe method (``paper``, ``robust``, ``simplify``).
        time_limit_s: a take analysed for longer is reported as ``timeout`` (None: no limit).
        progress: draw a progress bar on stderr.
        load_options: passed to ``motionscope.load`` for every take (``skeleton``, ``roles``, ``up``, ``units``, ``fps``).

    Raises:
        OptionError: nothing to read (an empty folder, a glob matching nothing), an output that
            cannot be written, a bad option, Dask missing or its scheduler unreachable.
        MotionFileNotFoundError: an input that does not exist.
        MotionscopeError: a load option that no take could be read with, told once before any
            take is read (``motionscope.io.load.check_load_options``): a missing skeleton or
            roles file, an unknown role, an up axis, unit or frame rate that is none.
    """
    if method not in METHODS:
        raise OptionError(f"--method {method}: expected one of {', '.join(METHODS)}")
    if time_limit_s is not None and (isinstance(time_limit_s, bool) or not isinstance(time_limit_s, (int, float))
                                     or not 0 < time_limit_s < math.inf):
        raise OptionError(f"--time-limit {time_limit_s!r}: expected seconds above 0 (no limit: leave it out)")
    check_cluster(workers, scheduler)  # here too for a rerun that reuses every take and starts no cluster
    check_load_options(**load_options)
    target = None if output is None else Path(output)
    if target is not None:
        check_output(target, companions(target))
    found = find_inputs(inputs)
    if target is not None:
        check_not_takes([target, *companions(target)], found.takes)
    key = options_key(method, load_options)
    reused, reused_segments = _reusable(target, found.takes, key, load_options) if target is not None else ({}, [])
    todo = [str(path) for path in found.takes if str(path) not in reused]
    rows, segments = list(reused.values()), list(reused_segments)
    errors: list[dict[str, Any]] = []
    errors += found.errors()

    if todo:

        def collect(outcome: Outcome) -> None:
            load_writer()
            if outcome.row is None:
                errors.append({"path": outcome.path, "kind": outcome.kind, "error": outcome.error})
            else:
                rows.append(outcome.row)
                segments.extend(outcome.segments)

        jobs = {path: functools.partial(analyse_take, path, method, dict(load_options)) for path in todo}
        run_on_dask(jobs, collect, workers=workers, scheduler=scheduler, analysis=ANALYSIS, time_limit_s=time_limit_s, progress=progress)
    corpus = Corpus(table_of(rows, takes_schema()), table_of(segments, segments_schema()), table_of(errors, errors_schema()),
                    reused=len(reused), passed_over=found.passed_over)
    if target is None:
        return corpus
    written = write_tables(target, corpus.takes, corpus.segments, corpus.errors)
    return Corpus(corpus.takes, corpus.segments, corpus.errors, corpus.reused, corpus.passed_over, tuple(written))


def _reusable(
    output: Path, takes: Sequence[Path], key: str, load_options: Mapping[str, Any]
) -> tuple[dict[str, dict[str, Any]], list[dict[str, Any]]]:
    """The former rows (path -> row) and segments of the takes whose file and options are
    unchanged: size and modification time first, then the content hash."""
    if not output.exists():
        return {}, []
    former_rows, former_segments = read_previous(output)
    former = {row["path"]: row for row in former_rows if row["options"] == key}
    reused = {}
    for path in takes:
        row = former.get(str(path))
        if row is None or stat_of(path) != (row["size_bytes"], row["mtime_ns"]):
            continue
        if identify(path, load_options).sha256 == row["sha256"]:
            reused[str(path)] = row
    return reused, [segment for segment in former_segments if segment["path"] in reused]
