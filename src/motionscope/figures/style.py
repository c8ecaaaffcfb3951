"""What the figures share: the paper's colours, a colour-blind-safe palette, frame labels."""

from __future__ import annotations

import numpy as np
from matplotlib.lines import Line2D

from motionscope.motion import Motion

RIGHT = "#d62728"  # the paper's red: the right hand
LEFT = "#2ca02c"  # the paper's green: the left hand
FRONT = "#1f77b4"  # the paper's blue: the body front
BONES = "0.25"
OKABE_ITO = ("#E69F00", "#56B4E9", "#009E73", "#0072B2", "#D55E00", "#CC79A7", "#000000")
"""Okabe & Ito's palette, distinguishable with every common colour-vision deficiency (its
yellow left out: too faint for lines on white)."""

MAX_DOTS = 300
"""Most dots drawn per trajectory: a longer window gets a dot every ``ceil(n / MAX_DOTS)``-th
frame (still evenly spaced in time, so their spacing still shows speed); lines pass through
every frame."""


def spread(window: range, count: int) -> np.ndarray:
    """Up to ``count`` frames evenly spread over ``window``, its first and last included."""
    return np.unique(np.linspace(window.start, window.stop - 1, count).round().astype(int))


def dot_step(frames: int) -> int:
    """The ``markevery`` that keeps a trajectory of ``frames`` points to ``MAX_DOTS`` dots."""
    return max(1, -(-frames // MAX_DOTS))


def frame_label(motion: Motion, frame: int) -> str:
    """``frame 120 (1.00 s)``."""
    return f"frame {frame} ({frame / motion.fps:.2f} s)"


def span_label(motion: Motion, window: range) -> str:
    """``frames 0 to 119 (0.00 to 0.99 s)``, with the last frame included; one frame as ``frame_label``."""
    if len(window) == 1:
        return frame_label(motion, window.start)
    last = window.stop - 1
    return f"frames {window.start} to {last} ({window.start / motion.fps:.2f} to {last / motion.fps:.2f} s)"


def single_point(window: range) -> dict:
    """Line options that keep a one-frame time series visible: a dot."""
    return {"marker": "o"} if len(window) == 1 else {}


def mark_ends(ax, trace: np.ndarray, colour: str, gid: str) -> None:
    """A trajectory's first point hollow and its last filled (``trace`` is ``(N, 2 or 3)``),
    their ids ``gid.start`` and ``gid.end``."""
    ax.plot(*trace[0], "o", color=colour, markerfacecolor="white", markersize=7, gid=f"{gid}.start")
    ax.plot(*trace[-1], "o", color=colour, markersize=7, gid=f"{gid}.end")


def end_handles(motion: Motion, window: range) -> list[Line2D]:
    """Legend entries for the markers of ``mark_ends``."""
    return [
        Line2D([], [], linestyle="", marker="o", color="0.4", markerfacecolor=fill, label=label)
        for fill, label in (("white", f"start, {frame_label(motion, window.start)}"),
                            ("0.4", f"end, {frame_label(motion, window.stop - 1)}"))
    ]
