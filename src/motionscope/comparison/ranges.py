"""Range of motion: how far a part turns over a take, judged against the references' ranges.

A part's *range* is the largest angle of its direction, over the frames compared, from its
direction at the first of them: how far the part travels from where it starts (a squat's
thighs some 90 deg, a hand held still a few). Time-free, it needs no alignment: a learner who
stops short of the references' depth, or overshoots it, or moves a part they hold still (a
trunk that sways through a leg raise), differs in range whatever the path says.

With several references, a part's *range deviation* asks how far the learner's range lies from
the references' mean range against how far each reference's lies from the mean of the others'
(leave one out, as ``spread``'s deviation): ``|learner - mean| / RMS(own)``, about 1 for a
learner as far from them as each of them is from the rest. The take's range deviation is the
plain mean over the reported parts: a part the references hold still counts as much as one
they work, because moving it is the error an exercise often shows.
"""

from __future__ import annotations

import numpy as np


def range_deg(directions: np.ndarray) -> float:
    """The largest angle (degrees) of ``directions`` ``(F, 3)`` (unit vectors, the frames
    compared in order) from the first of them."""
    first = directions[:1]
    sine = np.linalg.norm(np.cross(first, directions), axis=1)
    return float(np.degrees(np.arctan2(sine, directions @ first[0])).max())


def range_deviation(learner_deg: float, references_deg: np.ndarray) -> float | None:
    """``|learner_deg - mean(references_deg)|`` divided by the RMS of each reference's range
    minus the mean of the others' (``references_deg`` ``(R,)``, R >= 2); None where the
    references' ranges are all equal (nothing to judge against)."""
    references = np.asarray(references_deg, dtype=float)
    others = (references.sum() - references) / (len(references) - 1)
    own = float(np.sqrt(np.mean((references - others) ** 2)))
    return abs(learner_deg - float(references.mean())) / own if own > 0 else None
