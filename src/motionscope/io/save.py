"""``save(motion, path)``: a ``Motion`` to a file, the format chosen by the path's suffix."""

from __future__ import annotations

import os
from pathlib import Path

from motionscope.errors import OptionError
from motionscope.io.bvh import write_bvh
from motionscope.io.table import position_table, write_table
from motionscope.motion import Motion

SAVE_FORMATS = {
    ".bvh": "BVH: the skeleton and its channels, in the source's units and axes",
    ".csv": "CSV: frame, time_s and every joint's global position (metres, Z up)",
    ".parquet": "Parquet: the same table (needs pyarrow)",
}
"""The suffixes ``save`` writes, and what each holds."""


def save_format(path: str | os.PathLike[str]) -> str:
    """The suffix of ``path`` (lower case) if ``save`` writes it; ``OptionError`` naming the
    suffixes it writes otherwise."""
    suffix = Path(path).suffix.lower()
    if suffix not in SAVE_FORMATS:
        raise OptionError(f"{path}: cannot save as '{suffix}': expected a path ending in {', '.join(SAVE_FORMATS)}")
    return suffix


def save(motion: Motion, path: str | os.PathLike[str]) -> Path:
    """Write ``motion`` to ``path`` atomically and return the path.

    ``.bvh`` writes the motion itself (an ASF/AMC's channels converted to ZXY Euler channels), so
    loading it gives the same poses; ``.csv`` and ``.parquet`` write its global joint positions
    per frame (``io.table.position_table``), NaN where a body from markers is missing.

    Raises:
        OptionError: the suffix is none of ``SAVE_FORMATS``, or Parquet without pyarrow.
        MissingFramesError: ``.bvh`` of a motion with missing frames (BVH has no way to say so).
    """
    path = Path(path)
    if save_format(path) == ".bvh":
        motion.require_complete("writing BVH")
        write_bvh(path, motion.skeleton, motion.channel_values, motion.fps)
    else:
        write_table(path, *position_table(motion))
    return path
