"""Copies of a take on another clock, whose timing against the original is known: held at its
start (``delayed``), or replayed faster and slower in spans (``retimed``). For the comparison's
timing tests and benchmark."""

from __future__ import annotations

import dataclasses

import numpy as np

from motionscope.motion import Motion


def delayed(motion: Motion, seconds: float) -> Motion:
    """``motion`` with its first frame held for ``seconds`` before it starts."""
    held = int(round(seconds * motion.fps))
    return dataclasses.replace(
        motion,
        positions=np.concatenate([np.repeat(motion.positions[:1], held, axis=0), motion.positions]),
        channel_values=np.concatenate([np.repeat(motion.channel_values[:1], held, axis=0), motion.channel_values]),
    )


def retimed(motion: Motion, take_knots: list[float], reference_knots: list[float]) -> Motion:
    """``motion`` replayed on a new clock: at the take's time ``take_knots[k]`` it is where it was
    at ``reference_knots[k]`` (piecewise linear between the knots, at its own speed after the
    last); positions and channels interpolated linearly, at the same frame rate."""
    times = np.arange(motion.n_frames) / motion.fps
    end = take_knots[-1] + times[-1] - reference_knots[-1]
    new_times = np.interp(np.arange(int(end * motion.fps) + 1) / motion.fps, [*take_knots, end], [*reference_knots, times[-1]])

    def at(values: np.ndarray) -> np.ndarray:
        flat = values.reshape(len(values), -1)
        return np.column_stack([np.interp(new_times, times, flat[:, k]) for k in range(flat.shape[1])]).reshape(
            (len(new_times), *values.shape[1:]))

    return dataclasses.replace(motion, positions=at(motion.positions), channel_values=at(motion.channel_values))
