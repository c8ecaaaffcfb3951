"""What the paper's and the robust keyframe methods share: pauses from a per-frame mask,
their static states, the movements between them, scales relative to the take, and the
``Keyframes`` they make.

A **pause** is a run of frames that a method calls still, with gaps of a few non-still frames
closed (noise flickers across any threshold). By default each pause gives one static state at
its centre (a hold counts once, at the frame the demo's truth names, ``Hold.frame``), scored by
the pause's length in seconds; with ``pair_s``, a pause lasting that long gives two, its first
and last frames. A **movement** runs from one pause's last static state to the next pause's
first; its **action state** is the frame between them that a method's score ranks highest.
Before the first pause and after the last there is no bounded movement, so no action state.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass

import numpy as np

from motionscope import quantiles
from motionscope.features.angles import DEFAULT_BONES, Smoothing
from motionscope.keyframes.result import Keyframes
from motionscope.motion import Motion


def take_scale(values: np.ndarray, quantile: float) -> float:
    """The take's typical large value: the ``quantile`` (0..1) of ``(F,)`` ``values``; 0 for
    no frames. Thresholds are fractions of it, so they follow the take's units, frame rate and
    performer (a high quantile rather than the maximum, so one glitch does not set it)."""
    return quantiles.quantile(values, quantile) if len(values) else 0.0


def frames_in(seconds: float, fps: float) -> int:
    """The whole number of frames nearest to ``seconds`` at ``fps`` (at least 0)."""
    return max(0, round(seconds * fps))


def pauses(still: np.ndarray, max_gap: int) -> np.ndarray:
    """``(P, 2)`` ``(start, stop)`` of the runs of True in ``(F,)`` ``still`` (``stop``
    exclusive), after closing gaps of at most ``max_gap`` False frames between two runs."""
    edges = np.diff(np.concatenate(([0], still.astype(np.int8), [0])))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    if len(starts) < 2:
        return np.column_stack((starts, stops))
    kept = starts[1:] - stops[:-1] > max_gap  # a gap that stays open
    first, last = np.concatenate(([True], kept)), np.concatenate((kept, [True]))
    return np.column_stack((starts[first], stops[last]))


def covering(runs: np.ndarray, n_frames: int) -> np.ndarray:
    """``(n_frames,)`` True on the frames of the ``(P, 2)`` runs ``(start, stop)``."""
    edges = np.zeros(n_frames + 1, dtype=np.intp)
    np.add.at(edges, runs[:, 0], 1)
    np.add.at(edges, runs[:, 1], -1)
    return np.cumsum(edges[:-1]) > 0


@dataclass(frozen=True)
class PauseStates:
    """The static states of a take's pauses, ``(P,)`` each, pause by pause in time order.

    Attributes:
        first: the static state that begins the pause: its first frame if it lasts at least
            ``pair_s``, else its centre.
        last: the one that ends it: its last frame if it lasts at least ``pair_s``, else its
            centre (the same frame as ``first``).
        seconds: the pause's length, s.
    """

    first: np.ndarray
    last: np.ndarray
    seconds: np.ndarray

    @property
    def frames(self) -> np.ndarray:
        """``(S,)`` every static frame, sorted (a short pause's one frame once)."""
        return np.unique(np.concatenate((self.first, self.last)))

    @property
    def scores(self) -> np.ndarray:
        """``(S,)`` each static frame's score: the length of its pause, s."""
        both = np.concatenate((self.first, self.last))
        return np.concatenate((self.seconds, self.seconds))[np.unique(both, return_index=True)[1]]


def pause_states(
    runs: np.ndarray, stillness: np.ndarray, fps: float, pair_s: float | None
) -> PauseStates:
    """The static states of ``(P, 2)`` pauses ``(start, stop)`` at ``fps``.

    A pause lasting at least ``pair_s`` seconds (a hold) gives two, its first and its last
    frame (the postures at the end of one movement and the start of the next); a shorter one
    (or every one, for ``pair_s=None``) one, its centre: the mean of its frames weighted by
    ``(F,)`` ``stillness`` (>= 0, how far below the method's threshold a frame is), rounded,
    so that the slow tails of the movements either side, just under the threshold, do not pull
    it towards the slower movement; the middle frame (as ``Hold.frame``) where the weights are
    all 0.
    """
    start, stop = runs[:, 0], runs[:, 1]
    seconds = (stop - start) / fps
    weight = np.concatenate(([0.0], np.cumsum(stillness)))
    moment = np.concatenate(([0.0], np.cumsum(stillness * np.arange(len(stillness)))))
    total = weight[stop] - weight[start]
    centre = (start + stop - 1) // 2
    weighted = total > 0
    centre[weighted] = np.rint((moment[stop] - moment[start])[weighted] / total[weighted])
    paired = np.zeros(len(runs), dtype=bool) if pair_s is None else seconds >= pair_s
    return PauseStates(np.where(paired, start, centre), np.where(paired, stop - 1, centre), seconds)


def movement_peaks(
    pauses: PauseStates, score: Callable[[int, int], np.ndarray]
) -> tuple[np.ndarray, np.ndarray]:
    """The action state of each movement, the interval from one pause's last static state
    ``a`` to the next pause's first ``b``.

    ``score(a, b)`` returns the ``(b - a - 1,)`` scores of the frames strictly between; the
    best of them is the movement's action state. An interval with no frame between its ends
    has none. Returns the action frames and their scores.
    """
    frames, scores = [], []
    for a, b in zip(pauses.last[:-1], pauses.first[1:]):
        if b - a > 1:
            inside = score(int(a), int(b))
            best = int(np.argmax(inside))
            frames.append(a + 1 + best)
            scores.append(float(inside[best]))
    return np.array(frames, dtype=np.intp), np.array(scores)


def bone_parameters(bones: Mapping[str, tuple[str, str]] | None) -> dict[str, list[str]]:
    """The bone set as recorded in ``Keyframes.parameters``: name -> [proximal, distal]."""
    return {name: list(pair) for name, pair in (DEFAULT_BONES if bones is None else bones).items()}


def smoothing_parameters(smoothing: Smoothing) -> dict[str, object]:
    """A smoothing as recorded in ``Keyframes.parameters`` (the one applied to the take)."""
    return asdict(smoothing)


def state_notes(static: PauseStates, no_pause: str) -> tuple[str, ...]:
    """Why a take has no static state (``no_pause``, the method's reason) or no action state
    (an action state lies between two pauses), for ``Keyframes.notes``."""
    between = "an action state lies between two pauses"
    if not len(static.first):
        return (f"no static state: {no_pause}; so no action state either ({between})",)
    if len(static.first) == 1:
        return (f"one pause only, so no action state ({between})",)
    return ()


def keyframes(
    method: str,
    motion: Motion,
    static: PauseStates,
    action: tuple[np.ndarray, np.ndarray],
    parameters: dict[str, object],
    no_pause: str,
) -> Keyframes:
    """The ``Keyframes`` of ``motion`` from its pauses' static states and the ``(frames,
    scores)`` of its action states (which lie strictly between static ones, so none coincide);
    ``no_pause`` says why there would be no pause (``state_notes``)."""
    frames = static.frames
    return Keyframes(
        method=method,
        fps=motion.fps,
        n_frames=motion.n_frames,
        frames=np.concatenate((frames, action[0])).astype(np.intp),
        kinds=("static",) * len(frames) + ("action",) * len(action[0]),
        scores=np.concatenate((static.scores, action[1])),
        parameters=parameters,
        notes=state_notes(static, no_pause),
    )
