"""Drawing the stick figure (the paper's "simple object") with matplotlib; which bones it has
and where they are is ``motionscope.stick``'s (``bones`` is re-exported here for the figures)."""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from mpl_toolkits.mplot3d import Axes3D
from mpl_toolkits.mplot3d.art3d import Line3DCollection

from motionscope.figures.style import BONES, BOX_ZOOM
from motionscope.stick import MIN_BONE_M, bones

__all__ = ["MIN_BONE_M", "bones", "draw_3d", "draw_top", "equal_box"]


def draw_3d(ax: Axes3D, segments: np.ndarray) -> None:
    """One pose's bones ``(B, 2, 3)`` in 3-D."""
    ax.add_collection3d(Line3DCollection(segments, colors=BONES, linewidths=2, capstyle="round"))


def draw_top(ax: Axes, segments: np.ndarray, colour, label: str) -> None:
    """One pose's bones ``(B, 2, 3)`` seen from above (X-Y)."""
    ax.add_collection(LineCollection(list(segments[..., :2]), colors=colour, linewidths=1.5, label=label))


def equal_box(ax: Axes3D, points: np.ndarray, size: float) -> None:
    """Metre axes of equal scale: a cube of side ``size`` around ``points`` ``(N, 3)``."""
    centre = (points.min(axis=0) + points.max(axis=0)) / 2
    for axis, middle in zip("xyz", centre):
        getattr(ax, f"set_{axis}lim")(middle - size / 2, middle + size / 2)
        getattr(ax, f"set_{axis}label")(f"{axis.upper()} (m)", fontsize=8, labelpad=-4)
    ax.zaxis.set_rotate_label(False)
    ax.zaxis.label.set_rotation(90)
    ax.set_box_aspect((1, 1, 1), zoom=BOX_ZOOM)
    ax.locator_params(nbins=4)
    ax.tick_params(labelsize=6, pad=-2)
