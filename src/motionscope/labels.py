"""Frame labels that public datasets ship beside their takes, one label per frame.

CMU's exercise trials (``asf_amc/cmu_exercise`` in the shared data) label every 12 frames of
an AMC with the exercise being done (``truelabels/<trial>.txt``, whitespace-separated); the
label of a frame is that of its 12-frame step, the last step's for frames past the labels.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

CMU_LABEL_STEP = 12
"""Frames per label in CMU's exercise ``truelabels`` files."""


def step_labels(path: str | os.PathLike[str], n_frames: int, step: int = CMU_LABEL_STEP) -> np.ndarray:
    """``(n_frames,)`` str, each frame's label from a file of one label per ``step`` frames."""
    steps = Path(path).read_text(encoding="utf-8").split()
    return np.array(steps)[np.minimum(np.arange(n_frames) // step, len(steps) - 1)]


def labelled_spans(labels: np.ndarray) -> list[tuple[int, int, str]]:
    """``[(start, stop, label), ...]``: the runs of one label in ``labels`` ``(F,)``, frames
    ``start`` to ``stop - 1``, in order."""
    edges = np.flatnonzero(labels[1:] != labels[:-1]) + 1
    return [(int(start), int(stop), str(labels[start])) for start, stop in zip(np.r_[0, edges], np.r_[edges, len(labels)])]
