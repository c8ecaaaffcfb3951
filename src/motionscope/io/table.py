"""Global joint positions as a table: one row per frame, ``frame``, ``time_s``, then
``<joint>_x``, ``<joint>_y``, ``<joint>_z`` in metres (canonical frame) for every joint."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from motionscope.errors import OptionError
from motionscope.io.atomic import atomic_output
from motionscope.motion import Motion


def position_columns(motion: Motion) -> tuple[list[str], np.ndarray]:
    """Column names and the ``(F, 2 + 3J)`` float64 table of frame, time and positions."""
    names = ["frame", "time_s"] + [f"{joint}_{axis}" for joint in motion.joint_names for axis in "xyz"]
    frames = np.arange(motion.frames, dtype=np.float64)
    table = np.column_stack([frames, motion.times, motion.positions.reshape(motion.frames, -1)])
    return names, table


def write_positions_csv(motion: Motion, path: str | os.PathLike[str]) -> None:
    """CSV with a header row; positions to 0.1 micrometre, times to the microsecond."""
    names, table = position_columns(motion)
    header = ",".join(f'"{n}"' if ("," in n or '"' in n) else n for n in names)
    formats = ["%d", "%.6f"] + ["%.7f"] * (len(names) - 2)
    with atomic_output(path) as out:
        np.savetxt(out, table, fmt=formats, delimiter=",", header=header, comments="")


def write_positions_parquet(motion: Motion, path: str | os.PathLike[str]) -> None:
    """Parquet (needs pyarrow: ``pip install 'motionscope[parquet]'``)."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise OptionError("Parquet export needs pyarrow: pip install 'motionscope[parquet]'") from None
    names, table = position_columns(motion)
    arrays = [pa.array(np.arange(motion.frames, dtype=np.int64))] + [pa.array(table[:, i]) for i in range(1, len(names))]
    with atomic_output(Path(path), "wb") as out:
        pq.write_table(pa.Table.from_arrays(arrays, names=names), out)
