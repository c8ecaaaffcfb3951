"""The stick figure (the paper's "simple object"): every joint joined to its parent by a line."""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from mpl_toolkits.mplot3d import Axes3D
from mpl_toolkits.mplot3d.art3d import Line3DCollection

from motionscope.motion import Motion
from motionscope.figures.style import BONES, BOX_ZOOM

MIN_BONE_M = 1e-4
"""Bones shorter than this (metres) in every frame, such as zero-length end sites, are left out."""


def body_bones(motion: Motion) -> np.ndarray:
    """``(B, 2)`` joint indices, parent then child, of the bones a stick figure draws: those below
    the waist role in the hierarchy (not a floor-level root such as Bandai's ``joint_Root``
    joined to the hips) that are longer than ``MIN_BONE_M`` in some frame (zero-length end sites
    are left out)."""
    skeleton = motion.skeleton
    waist = motion.roles.index("waist")
    children = np.array([j for j in range(skeleton.n_joints) if waist in skeleton.ancestors(j)], dtype=np.intp)
    parents = skeleton.parents[children].astype(np.intp)
    lengths = np.linalg.norm(motion.positions[:, children] - motion.positions[:, parents], axis=-1)
    keep = lengths.max(axis=0, initial=0.0) > MIN_BONE_M
    return np.column_stack((parents[keep], children[keep]))


def bones(motion: Motion, frames: np.ndarray) -> np.ndarray:
    """``(N, B, 2, 3)`` metres: each of ``body_bones``' parent and child position at ``frames``."""
    return motion.positions[frames][:, body_bones(motion)]


def draw_3d(ax: Axes3D, segments: np.ndarray) -> None:
    """One pose's bones ``(B, 2, 3)`` in 3-D."""
    ax.add_collection3d(Line3DCollection(segments, colors=BONES, linewidths=2, capstyle="round"))


def draw_top(ax: Axes, segments: np.ndarray, colour, label: str) -> None:
    """One pose's bones ``(B, 2, 3)`` seen from above (X-Y)."""
    ax.add_collection(LineCollection(segments[..., :2], colors=colour, linewidths=1.5, label=label))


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
