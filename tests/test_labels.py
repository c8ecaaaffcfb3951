"""Datasets' frame labels: CMU's exercise labels, one per 12 frames, spread over the frames."""

from __future__ import annotations

import numpy as np

import motionscope
from motionscope.labels import CMU_LABEL_STEP, labelled_spans, step_labels


def test_cmu_exercise_labels_give_every_frame_its_steps_label_and_spans_cover_the_take(data_dir):
    folder = data_dir / "asf_amc/cmu_exercise"
    path = folder / "truelabels/14_14.txt"
    motion = motionscope.load(folder / "amc/14_14.amc", skeleton=data_dir / "asf_amc/cmu/02.asf")
    steps = path.read_text().split()
    labels = step_labels(path, motion.n_frames)
    assert labels.shape == (motion.n_frames,)
    for frame in (0, CMU_LABEL_STEP - 1, CMU_LABEL_STEP, motion.n_frames // 2, motion.n_frames - 1):
        assert labels[frame] == steps[min(frame // CMU_LABEL_STEP, len(steps) - 1)]
    spans = labelled_spans(labels)
    assert spans[0][0] == 0 and spans[-1][1] == motion.n_frames
    assert all(a[1] == b[0] and a[2] != b[2] for a, b in zip(spans, spans[1:]))
    assert all((labels[start:stop] == label).all() for start, stop, label in spans)
    assert len(spans) == 1 + int(np.sum(labels[1:] != labels[:-1])) > 1
