"""The corpus's three tables (takes, segments, errors) as pyarrow tables and Parquet files.

``-o corpus.parquet`` writes ``corpus.parquet`` (one row per take), beside it
``corpus.segments.parquet`` (one row per segment between static states) and
``corpus.errors.parquet`` (one row per file that failed); rows sorted by path (and segment),
so the files are the same whatever the number of workers. Columns: docs/corpus.md.
"""

from __future__ import annotations

import os
import uuid
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from motionscope.errors import OptionError
from motionscope.io.atomic import atomic_output, refuse_inputs

if TYPE_CHECKING:
    import pyarrow as pa


def takes_schema() -> pa.Schema:
    import pyarrow as pa

    return pa.schema([
        ("path", pa.string()), ("format", pa.string()), ("frames", pa.int64()), ("fps", pa.float64()),
        ("duration_s", pa.float64()), ("height_m", pa.float64()), ("joints", pa.int64()), ("roles", pa.list_(pa.string())),
        ("symmetry_index", pa.float64()), ("mean_abs_height_diff_m", pa.float64()), ("mean_mirror_distance_m", pa.float64()),
        ("mean_mirror_distance_rel", pa.float64()), ("lag_s", pa.float64()), ("lag_note", pa.string()),
        ("method", pa.string()), ("keyframes", pa.int64()), ("static", pa.int64()), ("action", pa.int64()),
        ("keyframe_frames", pa.list_(pa.int64())), ("keyframe_times_s", pa.list_(pa.float64())),
        ("keyframe_kinds", pa.list_(pa.string())), ("segments", pa.int64()), ("warnings", pa.list_(pa.string())),
        ("size_bytes", pa.int64()), ("mtime_ns", pa.int64()), ("sha256", pa.string()), ("options", pa.string()),
    ])  # fmt: skip


def segments_schema() -> pa.Schema:
    import pyarrow as pa

    return pa.schema([
        ("path", pa.string()), ("segment", pa.int64()), ("start_frame", pa.int64()), ("end_frame", pa.int64()),
        ("start_s", pa.float64()), ("end_s", pa.float64()), ("symmetry_index", pa.float64()),
        ("mean_abs_height_diff_m", pa.float64()), ("mean_mirror_distance_m", pa.float64()),
        ("mean_mirror_distance_rel", pa.float64()), ("lag_s", pa.float64()),
    ])  # fmt: skip


def errors_schema() -> pa.Schema:
    import pyarrow as pa

    return pa.schema([("path", pa.string()), ("kind", pa.string()), ("error", pa.string())])


def table_of(rows: Iterable[Mapping[str, Any]], schema: pa.Schema) -> pa.Table:
    """``rows`` as a table of ``schema``, sorted by path (then segment)."""
    import pyarrow as pa

    ordered = sorted(rows, key=lambda row: (row["path"], row.get("segment", 0)))
    return pa.Table.from_pylist(ordered, schema=schema)


def companions(output: Path) -> tuple[Path, Path]:
    """The segments and errors files beside ``output``: ``NAME.segments.parquet``, ``NAME.errors.parquet``."""
    stem = output.name[: -len(".parquet")]
    return output.with_name(f"{stem}.segments.parquet"), output.with_name(f"{stem}.errors.parquet")


def check_output(output: Path, beside: Sequence[Path] = ()) -> None:
    """Refuse, before any take is read, an output that is not ``.parquet`` or cannot be
    written, with the files to be written ``beside`` it.

    Raises:
        OptionError: the suffix is not ``.parquet``, its folder is missing or not writable, or
            it or a file beside it is a folder.
    """
    if not output.name.lower().endswith(".parquet"):
        raise OptionError(f"-o {output}: expected a .parquet file")
    folder = output.parent if str(output.parent) else Path(".")
    if not folder.is_dir():
        raise OptionError(f"-o {output}: no folder {folder} to write it in")
    if output.is_dir():
        raise OptionError(f"-o {output}: is a folder")
    for path in beside:
        if path.is_dir():
            raise OptionError(f"-o {output}: {path.name}, to be written beside it, is a folder")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OptionError(f"-o {output}: the folder {folder} is not writable")


def check_not_takes(outputs: Sequence[Path], takes: Sequence[Path]) -> None:
    """Refuse, before any take is read, an output file that is one of the takes (a link to
    one, say): the writes go through links, so it would be overwritten.

    Raises:
        OptionError: naming the output and the take.
    """
    for output in outputs:
        refuse_inputs(output, takes)


def load_writer() -> None:
    """Import pyarrow and its Parquet writer (about 0.045 s), if not yet: ``batch`` calls it
    as each take's outcome comes in, so that the import is done while the workers run and not
    after the last take."""
    import pyarrow.parquet  # noqa: F401


BATCH_KEY = b"motionscope.batch"
"""The Parquet metadata key that ties a batch's takes and segments files together: the same
random id in both, new at each write, so that a rerun reuses the two only as one batch wrote them."""


def write_tables(output: Path, takes: pa.Table, segments: pa.Table, errors: pa.Table) -> list[Path]:
    """Write the three tables, each atomically: the segments and errors first, the takes last
    (a rerun reuses what the takes file holds, with the segments of the same write: a write
    that failed after the segments leaves the former takes beside newer segments, which a
    rerun then does not reuse). Returns the paths written."""
    batch = {BATCH_KEY: uuid.uuid4().hex.encode()}
    segments_path, errors_path = companions(output)
    write_in_turn([(segments_path, segments.replace_schema_metadata(batch)), (errors_path, errors),
                   (output, takes.replace_schema_metadata(batch))])
    return [output, segments_path, errors_path]


def write_in_turn(files: Sequence[tuple[Path, pa.Table]]) -> None:
    """Write each ``(path, table)`` as Parquet, atomically, in the order given."""
    import pyarrow.parquet as pq

    for path, table in files:
        with atomic_output(path, "wb") as stream:
            pq.write_table(table, stream)


def read_previous(output: Path) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """The takes and segments rows a former batch wrote to ``output`` ([] where there are
    none, they are unreadable or of another layout, or not of the same write (``BATCH_KEY``):
    the takes are then analysed anew)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    segments_path, _ = companions(output)
    try:
        takes = pq.read_table(output)
        segments = pq.read_table(segments_path)
    except (OSError, pa.ArrowException):
        return [], []
    if not (takes.schema.equals(takes_schema()) and segments.schema.equals(segments_schema())):
        return [], []
    written_by = (takes.schema.metadata or {}).get(BATCH_KEY)
    if written_by is None or written_by != (segments.schema.metadata or {}).get(BATCH_KEY):
        return [], []
    return takes.to_pylist(), segments.to_pylist()
