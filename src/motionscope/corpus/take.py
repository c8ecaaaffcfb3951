"""One take's analysis, as a worker runs it: its row of the takes table and its segments.

A take that cannot be analysed gives an ``Outcome`` with its one-line error instead of
raising, so that one bad file never stops a batch.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from motionscope.corpus.identity import identify, options_key
from motionscope.errors import MotionscopeError
from motionscope.text import one_line

SYMMETRY_COLUMNS = ("symmetry_index", "mean_abs_height_diff_m", "mean_mirror_distance_m", "mean_mirror_distance_rel", "lag_s")
"""The symmetry summary's numbers a take's row and each segment's row keep
(``motionscope.features.symmetry.symmetry_summary``)."""


@dataclass(frozen=True)
class Outcome:
    """What analysing one take gave.

    Attributes:
        path: the take's file, as a string.
        row: its result: its row of the takes table (column -> value), or for ``match``
            take -> distance; None when it failed.
        segments: its rows of the segments table.
        kind: when it failed, why in one word (``unreadable``, ``internal``; the engine adds
            ``timeout`` and ``worker``); else None.
        error: when it failed, the one-line message.
    """

    path: str
    row: dict[str, Any] | None = None
    segments: list[dict[str, Any]] = field(default_factory=list)
    kind: str | None = None
    error: str | None = None


ANALYSIS = (
    "motionscope.features.symmetry",
    "motionscope.io",
    "motionscope.keyframes.paper",
    "motionscope.keyframes.robust",
    "motionscope.keyframes.simplify",
)
"""The modules ``analyse_take`` imports when it first runs, whatever its method (``engine.run_on_dask``'s ``analysis``)."""


def analyse_take(path: str, method: str, load_options: Mapping[str, Any]) -> Outcome:
    """Read the take at ``path`` with ``load_options``, find its keyframes by ``method`` and
    summarise its symmetry, whole and per segment between static states. Never raises for a
    bad take: a ``MotionscopeError`` or ``OSError`` is ``unreadable``, anything else
    ``internal`` (a fault of motionscope's), each with its one-line message."""
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            row, segments = _analysed(Path(path), method, load_options)
        row["warnings"] = list(dict.fromkeys(str(w.message) for w in caught))
        return Outcome(path, row, segments)
    except (MotionscopeError, OSError) as error:
        return Outcome(path, kind="unreadable", error=unreadable(path, error))
    except Exception as error:  # a fault of ours: reported with the take, the batch goes on
        return Outcome(path, kind="internal", error=one_line(f"{type(error).__name__}: {error}"))


def unreadable(path: str, error: MotionscopeError | OSError) -> str:
    """Why the take at ``path`` cannot be read, on one line, as a corpus's errors table says it:
    an AMC with no skeleton told how to give one there (``SkeletonNeeded.in_a_corpus``), an
    ``OSError`` met outside ``load`` (hashing a file gone, a broken link) as ``PATH: what``."""
    from motionscope.io.asf_amc import SkeletonNeeded

    if isinstance(error, SkeletonNeeded):
        return one_line(str(error.in_a_corpus()))
    if isinstance(error, MotionscopeError):
        return one_line(str(error))
    return one_line(f"{error.filename or path}: {(error.strerror or str(error)).lower()}")


def _analysed(path: Path, method: str, load_options: Mapping[str, Any]) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    from motionscope.features.symmetry import symmetry_summary
    from motionscope.io import load
    from motionscope.keyframes import extract_keyframes

    identity = identify(path, load_options)
    motion = load(path, **load_options)
    keys = extract_keyframes(motion, method)
    summary = symmetry_summary(motion, segments=keys.segments())
    row = {
        "path": str(path),
        "format": motion.source.format,
        "frames": motion.n_frames,
        "fps": motion.fps,
        "duration_s": motion.duration_s,
        "height_m": motion.height_m,
        "joints": len(motion.joint_names),
        "roles": sorted(motion.roles.as_dict()),
        **{name: summary[name] for name in SYMMETRY_COLUMNS},
        "lag_note": summary["lag_note"],
        "method": method,
        "keyframes": len(keys.frames),
        "static": len(keys.static),
        "action": len(keys.action),
        "keyframe_frames": [int(f) for f in keys.frames],
        "keyframe_times_s": [float(t) for t in keys.times],
        "keyframe_kinds": list(keys.kinds),
        "segments": len(summary["segments"]),
        "size_bytes": identity.size_bytes,
        "mtime_ns": identity.mtime_ns,
        "sha256": identity.sha256,
        "options": options_key(method, load_options),
    }
    segments = [
        {
            "path": str(path),
            "segment": number,
            "start_frame": part["start"],
            "end_frame": part["end"],
            "start_s": part["start"] / motion.fps,
            "end_s": part["end"] / motion.fps,
            **{name: part[name] for name in SYMMETRY_COLUMNS},
        }
        for number, part in enumerate(summary["segments"])
    ]
    return row, segments
