"""Left/right symmetry of the arms (Hirao & Saitoh, sec. 2.2), from back-to-hand vectors.

The motion is first facing-normalized (``face_front``: the body faces +X, +Y is its left, Z
up, centred horizontally on the waist). Then, per frame ``i``:

* ``v_R(i) = hand_R - back`` and ``v_L(i) = hand_L - back`` (the ``{side}_wrist`` and
  ``back`` roles), metres; their frontal-plane components are ``(y, z)``.
* Height difference ``z_R - z_L``: positive when the right hand is higher.
* Mirrored distance ``|(y_R, z_R) - (-y_L, z_L)|``: how far the right hand is from where the
  mirror image of the left would put it; 0 for a mirror-symmetric pose.
* Both also relative to the arm length: the mean over both arms of shoulder->elbow plus
  elbow->wrist, each the median over frames.

Over a range of frames:

* Symmetry index ``1 - sum |a - m(b)| / sum (|a| + |b|)``, with ``a = (y_R, z_R)``,
  ``m(b) = (-y_L, z_L)`` and the sums over the frames: in [0, 1] by the triangle inequality,
  1 for a mirror image, 0 when the hands are opposite (``a = -m(b)`` in every frame). Its
  denominator is the hands' distance from the back, never near zero over a real segment,
  whereas Robinson's ``(x_R - x_L) / ((x_R + x_L) / 2)`` explodes wherever a signed quantity
  such as a hand's height crosses zero.
* Timing lag: the shift of the left hand's mirrored frontal trajectory that best matches the
  right's (largest correlation of the mean-removed ``(y, z)`` trajectories over the frames
  they share, up to ``max_lag_s`` and half the frames); positive when the left lags the right.
  Its correlation (1: the same path, that much later) says whether the lag means anything.
  The lag is *undetermined* (``None``, with the reason) when a hand does not move, when the
  best shift lies on the search bound (the true one may lie beyond it), or when the
  correlation there is below ``MIN_LAG_CORRELATION``.
* Means are plain means over the frames, rests included: hanging arms are symmetric too, so a
  take with long rests reads as more symmetric than its movements alone. Pass the movements as
  segments to summarise them alone.
* Frames where a hand or the back is missing (a body from markers, ``Motion.missing_frames``)
  have NaN per-frame measures and are left out of every summary: the means, the index's sums
  and the lag's correlations are over the frames present (``FrontalPlane.present``), and the
  summary's ``skipped`` names the frames left out. A window without a frame present has no
  measures (NaN, ``null`` in JSON) and an undetermined lag.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal, NamedTuple

import numpy as np

from motionscope.channels import BLOCK_FRAMES
from motionscope.errors import OptionError, frame_ranges
from motionscope.features.facing import facing_heading
from motionscope.motion import Motion
from motionscope.transform import turned_about_vertical

MAX_LAG_S = 1.0
"""The longest lag looked for, seconds."""
STILL_M = 1e-6
"""A hand whose frontal trajectory stays closer than this to its mean (RMS, metres) is still:
it has no timing, and the lag is undetermined."""
MIN_LAG_CORRELATION = 0.9
"""Below this correlation the two hands do not make the same movement and the lag is undetermined."""


@dataclass(frozen=True, eq=False)
class FrontalPlane:
    """Back-to-hand vectors of one take in the facing-normalized frame.

    Attributes:
        right, left: ``(F, 3)`` metres, ``v_R = hand_R - back`` and ``v_L = hand_L - back``
            (x forward, y the body's left, z up).
        arm_length_m: the mean over both arms of shoulder->elbow + elbow->wrist, each arm's
            the median over frames, metres.

    The per-frame measures are properties computed from these.
    """

    right: np.ndarray
    left: np.ndarray
    arm_length_m: float

    @property
    def present(self) -> np.ndarray:
        """``(F,)`` bool: both back-to-hand vectors are there (False where a body from markers
        misses a hand or the back)."""
        return np.isfinite(self.right).all(axis=1) & np.isfinite(self.left).all(axis=1)

    @property
    def right_yz(self) -> np.ndarray:
        """``(F, 2)`` metres, the right hand's frontal-plane components ``(y_R, z_R)``."""
        return self.right[:, 1:]

    @property
    def left_yz(self) -> np.ndarray:
        """``(F, 2)`` metres, the left hand's frontal-plane components ``(y_L, z_L)``."""
        return self.left[:, 1:]

    @property
    def mirrored_left_yz(self) -> np.ndarray:
        """``(F, 2)`` metres, ``(-y_L, z_L)``: where the left hand's mirror image is."""
        return self.left_yz * [-1.0, 1.0]

    @property
    def height_difference_m(self) -> np.ndarray:
        """``(F,)`` metres, ``z_R - z_L``: positive when the right hand is higher."""
        return self.right[:, 2] - self.left[:, 2]

    @property
    def mirror_distance_m(self) -> np.ndarray:
        """``(F,)`` metres, ``|(y_R, z_R) - (-y_L, z_L)|``; 0 for a mirror-symmetric pose."""
        return np.linalg.norm(self.right_yz - self.mirrored_left_yz, axis=1)

    @property
    def height_difference_rel(self) -> np.ndarray:
        """``(F,)`` the height difference in arm lengths."""
        return self.height_difference_m / self.arm_length_m

    @property
    def mirror_distance_rel(self) -> np.ndarray:
        """``(F,)`` the mirrored distance in arm lengths."""
        return self.mirror_distance_m / self.arm_length_m


def arm_length(motion: Motion) -> float:
    """Metres: the mean over both arms of shoulder->elbow + elbow->wrist, each arm's the median
    over frames (rigid in a skeleton; the median guards against noise in marker data), over the
    frames where the arm is present (a body from markers may miss some)."""

    def bone(a: str, b: str) -> np.ndarray:
        return np.linalg.norm(motion.position(b) - motion.position(a), axis=1)

    arms = [
        np.nanmedian(bone(f"{side}_shoulder", f"{side}_elbow") + bone(f"{side}_elbow", f"{side}_wrist"))
        for side in ("right", "left")
    ]
    return float(np.mean(arms))


def frontal_plane(
    motion: Motion, facing: Literal["per_frame", "global"] = "per_frame", smooth_s: float | None = None
) -> FrontalPlane:
    """The take's back-to-hand vectors as ``face_front(motion, facing, smooth_s)`` has them
    (turned by the removed heading; being differences, they need no centring)."""
    heading = facing_heading(motion, facing, smooth_s)
    back, right_hand, left_hand = (motion.roles.index(role) for role in ("back", "right_wrist", "left_wrist"))
    right, left = np.empty((motion.n_frames, 3)), np.empty((motion.n_frames, 3))
    for start in range(0, motion.n_frames, BLOCK_FRAMES):  # a block at a time: no take-long (F, 2, 3) temporaries
        block = slice(start, start + BLOCK_FRAMES)
        points = motion.positions[block]
        hands = np.stack([points[:, right_hand] - points[:, back], points[:, left_hand] - points[:, back]], axis=1)
        right[block], left[block] = np.moveaxis(turned_about_vertical(hands, -heading[block]), 1, 0)
    return FrontalPlane(right=right, left=left, arm_length_m=arm_length(motion))


def symmetry_index(plane: FrontalPlane, window: slice = slice(None)) -> float:
    """In [0, 1], 1 = mirror-symmetric: ``1 - sum |a - m(b)| / sum (|a| + |b|)`` over
    ``window``'s frames present (``a = (y_R, z_R)``, ``m(b) = (-y_L, z_L)``); 1 if both hands
    sit on the back; NaN if no frame is present."""
    present = plane.present[window]
    if not present.any():
        return float("nan")
    reach = np.linalg.norm(plane.right_yz[window][present], axis=1) + np.linalg.norm(plane.left_yz[window][present], axis=1)
    total = reach.sum()
    return float(1.0 - plane.mirror_distance_m[window][present].sum() / total) if total > 0 else 1.0


class Lag(NamedTuple):
    """The left hand's timing lag behind the right over a window of frames.

    Attributes:
        seconds: positive when the left lags the right; ``None`` when undetermined.
        correlation: in [-1, 1], the match at the best shift (1: the left repeats the right's
            trajectory exactly, that much later); ``None`` when a hand is still.
        reason: why the lag is undetermined, in words; ``None`` when it is determined.
    """

    seconds: float | None
    correlation: float | None
    reason: str | None


def timing_lag(plane: FrontalPlane, fps: float, max_lag_s: float = MAX_LAG_S, window: slice = slice(None)) -> Lag:
    """The lag of the left hand behind the right over ``window``.

    With ``r = (y_R, z_R)`` and the mirrored ``l = (-y_L, z_L)``, both less their means over
    ``window``: the shift ``k`` in whole frames whose correlation ``sum_n r(n) . l(n + k)``,
    divided by the norms of ``r`` and ``l`` over the frames the two overlap, is largest, for
    ``|k|`` up to ``max_lag_s`` and half the frames. Only frames present (``plane.present``)
    count: the means are theirs, and a pair of frames counts, in the products and the norms,
    where both are present. Undetermined (``seconds`` None, with the ``reason``) if no frame is
    present, if either hand is still (``STILL_M``; a single frame is), if the best ``k`` is on
    that bound, or if its correlation is below ``MIN_LAG_CORRELATION``.
    """
    present = plane.present[window]
    if not present.any():
        return Lag(None, None, "no frame has both hands")
    right, left = plane.right_yz[window], plane.mirrored_left_yz[window]
    right = np.where(present[:, None], right - right[present].mean(axis=0), 0.0)
    left = np.where(present[:, None], left - left[present].mean(axis=0), 0.0)
    n = len(right)
    if min(np.linalg.norm(right), np.linalg.norm(left)) < np.sqrt(present.sum()) * STILL_M:
        return Lag(None, None, "a hand does not move")
    lags = np.arange(-(n - 1), n)
    products = _correlation(left[:, 0], right[:, 0]) + _correlation(left[:, 1], right[:, 1])
    # Each trajectory's energy over the frames whose partner at lag k is present (missing frames
    # are zero in both): sum_n r(n)^2 m(n + k) and sum_n l(n + k)^2 m(n).
    mask = present.astype(np.float64)
    energy_r = _correlation(mask, np.sum(right**2, axis=1))
    energy_l = _correlation(np.sum(left**2, axis=1), mask)
    overlap = np.clip(energy_r, 0.0, None) * np.clip(energy_l, 0.0, None)  # an FFT's rounding may go below 0
    scores = np.divide(products, np.sqrt(overlap), out=np.zeros_like(products), where=overlap > 0)
    by_time = int(np.floor(max_lag_s * fps + 1e-9))
    bound = min(by_time, n // 2)
    scores[np.abs(lags) > bound] = -np.inf
    best = int(np.argmax(scores))
    seconds, correlation = float(lags[best] / fps), float(scores[best])
    if bound > 0 and abs(lags[best]) == bound:
        limit = f"the {max_lag_s:g} s search bound" if bound == by_time else "the search bound of half the frames"
        return Lag(None, correlation, f"best shift {seconds:+.2f} s is at {limit}")
    if correlation < MIN_LAG_CORRELATION:
        return Lag(None, correlation, f"weak fit (correlation {correlation:.2f} < {MIN_LAG_CORRELATION})")
    return Lag(seconds, correlation, None)


def _correlation(a: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``(2n - 1,)``: ``sum_t a(t + k) v(t)`` of two ``(n,)`` curves for each lag ``k`` from
    ``-(n - 1)`` to ``n - 1``, through the FFT (``O(n log n)``, to rounding)."""
    n = len(a)
    size = 1 << max(2 * n - 2, 1).bit_length()  # a power of two, at least 2n - 1: no wrap-around
    circular = np.fft.irfft(np.fft.rfft(a, size) * np.conj(np.fft.rfft(v, size)), size)
    return np.concatenate([circular[size - (n - 1) :], circular[:n]])


def _measures(plane: FrontalPlane, fps: float, window: slice) -> dict[str, float | str | None]:
    """The summary numbers over ``window``."""
    lag = timing_lag(plane, fps, MAX_LAG_S, window)
    present = plane.present[window]
    height = plane.height_difference_m[window][present]
    distance = plane.mirror_distance_m[window][present]
    height_mean, height_abs, distance_mean = (float(values.mean()) if present.any() else float("nan")
                                              for values in (height, np.abs(height), distance))
    return {
        "mean_height_diff_m": height_mean,
        "mean_abs_height_diff_m": height_abs,
        "mean_abs_height_diff_rel": height_abs / plane.arm_length_m,
        "mean_mirror_distance_m": distance_mean,
        "mean_mirror_distance_rel": distance_mean / plane.arm_length_m,
        "symmetry_index": symmetry_index(plane, window),
        "lag_s": lag.seconds,
        "lag_correlation": lag.correlation,
        "lag_note": lag.reason,
    }


def symmetry_summary(
    motion: Motion,
    segments: Sequence[tuple[int, int]] | None = None,
    facing: Literal["per_frame", "global"] = "per_frame",
    smooth_s: float | None = None,
) -> dict:
    """The take's symmetry numbers, and the same per segment, JSON-ready.

    ``segments`` are ``(start, end)`` frames, 0-based, ``end`` exclusive (frames ``start`` to
    ``end - 1``, as the demo's holds and movements). The result has ``mean_height_diff_m``
    (signed, positive: right higher), ``mean_abs_height_diff_m`` and ``_rel``,
    ``mean_mirror_distance_m`` and ``_rel``, ``symmetry_index``, ``lag_s`` (positive: left
    lags; None when undetermined), ``lag_correlation`` and ``lag_note`` (why the lag is
    undetermined, else None), ``arm_length_m``, ``facing``, ``skipped``: the frames left out,
    a hand or the back missing there, as ``[first, last]`` runs (inclusive; [] for a complete
    take), and ``segments``: one dict per segment with the same measures plus ``start`` and
    ``end`` ([] when none are given).
    """
    return plane_summary(frontal_plane(motion, facing, smooth_s), motion.fps, segments, facing)


def plane_summary(
    plane: FrontalPlane,
    fps: float,
    segments: Sequence[tuple[int, int]] | None = None,
    facing: Literal["per_frame", "global"] = "per_frame",
) -> dict:
    """``symmetry_summary`` of a take whose ``frontal_plane`` (with ``facing``) is at hand: the
    same dict, without computing the plane again."""
    n_frames = len(plane.right)
    parts = []
    for start, end in segments or ():
        if not 0 <= start < end <= n_frames:
            raise OptionError(
                f"segment ({start}, {end}): expected 0 <= start < end <= {n_frames} (end exclusive)"
            )
        parts.append({"start": int(start), "end": int(end), **_measures(plane, fps, slice(start, end))})
    return {
        **_measures(plane, fps, slice(None)),
        "arm_length_m": plane.arm_length_m,
        "facing": facing,
        "skipped": [list(run) for run in frame_ranges(np.flatnonzero(~plane.present))],
        "segments": parts,
    }
