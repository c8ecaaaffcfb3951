"""Figures of a motion (Hirao & Saitoh, sec. 2), drawn with matplotlib and no GUI.

``plot(motion, kind, window)`` returns a ``matplotlib.figure.Figure`` for one of ``KINDS``;
``compare_figure(comparison)`` draws a ``motionscope.compare`` result (docs/compare.md);
``save_figure(fig, path)`` writes it as PNG, SVG or PDF, atomically.
"""

from motionscope.figures.compare import compare_figure
from motionscope.figures.draw import FORMATS, KINDS, frame_window, plot, save_figure

__all__ = ["FORMATS", "KINDS", "compare_figure", "frame_window", "plot", "save_figure"]
