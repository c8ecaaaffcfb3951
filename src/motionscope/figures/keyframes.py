"""The paper's Figs. 4 and 5: keyframes on the motion's timeline, and their poses.

Top, the pose speed (the norm of the bone-angle velocities, as method ``robust`` smooths them)
with the static states (pauses) and action states (largest motion between two pauses) marked;
middle, each bone's angular velocity; bottom, a strip of the keyframe poses as stick figures
seen from the front of the facing-normalized body (Y across, + = the body's left; Z up), in
time order, at most ``STRIP_POSES`` of them spread over the window.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from motionscope.features.angles import pose_rates
from motionscope.features.facing import face_front
from motionscope.keyframes import Keyframes
from motionscope.motion import Motion
from motionscope.figures.angles import line_styles
from motionscope.stick import bones
from motionscope.figures.style import BONES, OKABE_ITO, spread

STRIP_POSES = 12
KIND_STYLE = {  # kind -> (colour, marker): Okabe-Ito blue and vermilion, grey for "shape"
    "static": (OKABE_ITO[3], "v"),
    "action": (OKABE_ITO[4], "^"),
    "shape": ("0.5", "."),
}


def draw(fig: Figure, motion: Motion, window: range, keyframes: Keyframes) -> None:
    rates = pose_rates(motion)
    speed = rates.pose_speed_deg_s
    shown = slice(window.start, window.stop)
    times = motion.times[shown]
    inside = (keyframes.frames >= window.start) & (keyframes.frames < window.stop)
    frames, kinds = keyframes.frames[inside], np.array(keyframes.kinds)[inside]

    speed_ax, bones_ax, strip_ax = fig.subplots(3, 1, height_ratios=(1.1, 0.9, 1.5))
    speed_ax.sharex(bones_ax)
    speed_ax.plot(times, speed[shown], color="0.2", linewidth=1.2, label="pose speed")
    for kind, (colour, marker) in KIND_STYLE.items():
        at = frames[kinds == kind]
        if len(at):
            speed_ax.plot(at / motion.fps, speed[at], marker, color=colour, markersize=8,
                          linestyle="", label=f"{kind} ({len(at)})", gid=f"keyframes.{kind}")
            for ax in (speed_ax, bones_ax):
                ax.vlines(at / motion.fps, 0, 1, transform=ax.get_xaxis_transform(), color=colour,
                          linewidth=0.6, alpha=0.5)
    speed_ax.set(title=f"pose speed and {keyframes.method} keyframes", ylabel="pose speed (deg/s)")
    speed_ax.legend(loc="upper right", fontsize=8)

    for k, (name, style) in enumerate(zip(rates.names, line_styles(rates.names))):
        bones_ax.plot(times, rates.velocity_deg_s[shown, k], label=name.replace("_", " "), **(style | {"linewidth": 1}))
    bones_ax.axhline(0, color="0.5", linewidth=0.8)
    bones_ax.set(title="bone-angle velocities", xlabel="time (s)", ylabel="velocity (deg/s)")
    bones_ax.legend(loc="upper right", fontsize=7, ncols=4)
    for ax in (speed_ax, bones_ax):
        ax.grid(alpha=0.3)
    _draw_strip(strip_ax, motion, frames, kinds)


def _draw_strip(ax, motion: Motion, frames: np.ndarray, kinds: np.ndarray) -> None:
    """Keyframe poses side by side, front view, a body-width apart, labelled below."""
    if len(frames) > STRIP_POSES:
        keep = spread(range(len(frames)), STRIP_POSES)
        frames, kinds = frames[keep], kinds[keep]
    ax.set(title="keyframe poses seen from the front, in time order (frame, time)", ylabel="height (m)",
           xlabel="across the body (m), poses side by side")
    ax.set_aspect("equal")
    if not len(frames):
        ax.text(0.5, 0.5, "no keyframes in this window", transform=ax.transAxes, ha="center")
        return
    segments = bones(face_front(motion), frames)  # (N, B, 2, 3)
    step = 1.2 * max(np.ptp(segments[..., 1]), 0.5)
    for slot, (frame, kind, pose) in enumerate(zip(frames, kinds, segments)):
        seen = np.stack([-pose[..., 1] + slot * step, pose[..., 2]], axis=-1)  # viewer's right = body's right
        ax.add_collection(_lines(seen))
        colour, marker = KIND_STYLE[kind]
        ax.plot(slot * step, -0.12, marker, color=colour, markersize=8)
        ax.annotate(f"{frame}\n{frame / motion.fps:.2f} s", (slot * step, -0.22), ha="center", va="top", fontsize=7)
    ax.set_xlim(-step / 2, (len(frames) - 0.5) * step)
    ax.set_ylim(-0.5, np.max(segments[..., 2]) + 0.1)
    ax.set_xticks([])


def _lines(points: np.ndarray):
    from matplotlib.collections import LineCollection

    return LineCollection(points, colors=BONES, linewidths=1.6, capstyle="round")
