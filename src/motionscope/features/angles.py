"""Bone angles (Hirao & Saitoh, sec. 3, eq. 1) and their velocity and acceleration.

A bone vector ``B_k = distal - proximal`` runs down a limb segment; the centre vector
``B_c = waist - back`` runs down the trunk. The bone angle is the angle between them,

    theta_k = arccos(B_k . B_c / (|B_k| |B_c|)),

computed as ``arctan2(|B_k x B_c|, B_k . B_c)``, which is exact near 0 and 180 degrees where
arccos loses half its digits. It is 0 for a limb pointing down the trunk (an arm hanging along
the body), 90 for one at right angles to it (arms out in a T) and 180 for one pointing up
along it (arms overhead). It does not change with the body's position, heading or size.

A bone (or the centre vector) of zero length in some frame, its two joints at one place (a
capture glitch), has no angle there: ``bone_angles`` gives NaN in those frames and warns
(``MotionscopeWarning``, naming the bone and the frames), and ``bone_angle_rates`` fills them by
linear interpolation in time between the nearest measured frames before smoothing, so one bad
frame does not stop the take (``BoneAngles.raw_deg`` keeps the NaN, as the mark). A bone of zero
length in every frame is a wrong choice of joints and is refused.

A limb that swings over the trunk's axis folds back at 0 or 180 degrees: there the angle
has a corner and its velocity changes sign for real (smoothing rounds the corner).

Rates. Raw bone angles carry the capture's noise, and differences amplify it: 2 mm (s.d.) of
jitter on every joint makes about half a degree of angle noise, which central differences turn
into 18 deg/s (rms) at 30 fps and 73 deg/s at 120 fps. So the angles are smoothed first, by:

* ``butterworth`` (default): a zero-phase low-pass Butterworth filter of ``order`` at
  ``cutoff_hz``, run forwards and backwards (``filters.zero_phase``, as ``scipy.signal``'s
  ``butter`` and ``filtfilt``: it delays nothing and its order doubles), then central differences (``numpy.gradient``). Each
  end is padded with its odd reflection, long enough for the filter's start-up to die down.
* ``savgol``: a Savitzky-Golay filter, a least-squares polynomial of ``polyorder`` over a
  window of ``window_s`` seconds (the nearest odd number of frames); its 0th, 1st and 2nd
  derivatives are the smoothed angle, the velocity and the acceleration
  (``filters.savitzky_golay``, as ``scipy.signal.savgol_filter`` with ``deriv`` and
  ``delta = 1 / fps``).
* ``none``: central differences of the raw angles.

Why Butterworth at 6 Hz, order 4. The keyframe step looks for static states where a velocity
changes sign, so jitter must not make sign changes inside a pause. Measured on the demo routine
with 2 mm Gaussian jitter on every coordinate, over the frames of its holds (true velocity 0),
per arm bone (``tests/test_angles.py`` checks these):

    =====================  =======================  ==========================
    smoothing              sign changes / s          velocity rms, deg/s
                           30 fps     120 fps        30 fps     120 fps
    =====================  =======================  ==========================
    none                   13.8       59.6           17.9       73.4
    savgol 0.25 s, cubic   11.8       17.5           13.1        5.0
    butterworth 6 Hz       8.3        8.9             9.0        5.3
    butterworth 3 Hz       4.3        4.7             3.9        2.3
    =====================  =======================  ==========================

Noise left inside a low-pass band crosses zero about 1.5 x ``cutoff_hz`` times a second
(Rice's formula for the derivative of band-limited noise), whatever the frame rate, so the
Butterworth filter's sign changes are set by its cutoff alone, while a cubic Savitzky-Golay
filter's leaky stop band lets more through as the frame rate rises. No filter removes sign
changes from a pause altogether (that takes a dead band on the velocity, which is the keyframe
step's job); a lower cutoff trades them for the motion itself. On real recordings (CMU 01_01 at
120 fps; Bandai punch, kick and dance at 30 fps) the bones' peak velocities keep a median
92-97 % of the raw differences' at 6 Hz, 82-89 % at 4 Hz and 69-79 % at 3 Hz (Savitzky-Golay
0.25 s: 89-102 %). 6 Hz is also the cutoff most used for human movement (Winter). On the
demo's side swings (peak 159 deg/s) the default's velocity is within 1.1 deg/s of the analytic
one without jitter, 9.5 deg/s rms with it (Savitzky-Golay: 0.5 and 13.5).

Short takes. A Savitzky-Golay window never exceeds the take: it shrinks to the largest odd
number of frames the take has, and where that is no more than ``polyorder`` (3 frames for a
cubic) the rates come from central differences of the raw angles. A Butterworth filter pads no
more than the take has; a take of no more than ``3 (order + 1)`` frames (15, scipy's own
padding) is too short to filter, and a cutoff at or above the Nyquist frequency (``fps / 2``)
removes nothing, so in both cases the raw angles are differenced. ``BoneAngles.smoothing``
records what was applied. A single frame has zero rates.
"""

from __future__ import annotations

import difflib
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from motionscope.channels import BLOCK_FRAMES
from motionscope.errors import MotionscopeWarning, OptionError, RoleError
from motionscope.filters import butterworth_lowpass, savitzky_golay, zero_phase
from motionscope.motion import Motion
from motionscope.roles import ROLE_NAMES

DEFAULT_BONES: dict[str, tuple[str, str]] = {
    f"{side}_{bone}": (f"{side}_{proximal}", f"{side}_{distal}")
    for side in ("left", "right")
    for bone, proximal, distal in (
        ("upper_arm", "shoulder", "elbow"),
        ("forearm", "elbow", "wrist"),
        ("thigh", "hip", "knee"),
        ("shank", "knee", "ankle"),
    )
}
"""Xiao et al.'s major limb bones: name -> (proximal role, distal role)."""

CENTRE: tuple[str, str] = ("back", "waist")
"""The centre vector's (from, to) roles: ``B_c = waist - back`` points down the trunk."""


ZERO_LENGTH_M = 1e-9
"""A bone shorter than this (metres) in a frame has no direction there."""


@dataclass(frozen=True)
class Smoothing:
    """How bone angles are smoothed before their rates are taken (see the module docstring).

    Attributes:
        method: ``"butterworth"``, ``"savgol"`` or ``"none"``.
        window_s: Savitzky-Golay window, seconds (the nearest odd number of frames; as
            applied, a whole number of frames over ``fps``).
        polyorder: Savitzky-Golay polynomial order, at least 2.
        cutoff_hz: Butterworth cutoff frequency, Hz.
        order: Butterworth order (doubled by running it forwards and backwards).
    """

    method: Literal["butterworth", "savgol", "none"] = "butterworth"
    window_s: float = 0.25
    polyorder: int = 3
    cutoff_hz: float = 6.0
    order: int = 4

    def __post_init__(self) -> None:
        if self.method not in ("butterworth", "savgol", "none"):
            raise OptionError(f"smoothing method must be butterworth, savgol or none, got {self.method!r}")
        if not (self.window_s > 0 and self.cutoff_hz > 0):
            raise OptionError(f"window_s and cutoff_hz must be positive, got {self.window_s} and {self.cutoff_hz}")
        if self.polyorder < 2 or self.order < 1:
            raise OptionError(
                f"polyorder must be >= 2 (the acceleration is the fit's 2nd derivative) and order >= 1, "
                f"got {self.polyorder} and {self.order}"
            )


@dataclass(frozen=True)
class BoneAngles:
    """Bone angles over a take and their rates, all ``(F, K)`` for the K bones in ``names``.

    Attributes:
        names: the bones, in column order.
        angles_deg: smoothed angles, degrees.
        velocity_deg_s: their first time derivative, deg/s.
        acceleration_deg_s2: their second time derivative, deg/s^2.
        raw_deg: the angles before smoothing, degrees; NaN in a frame where the bone (or the
            centre vector) has zero length (``angles_deg`` is filled there).
        smoothing: the smoothing applied (the window as shrunk to the take, or ``none``).
        fps: frames per second.
    """

    names: tuple[str, ...]
    angles_deg: np.ndarray
    velocity_deg_s: np.ndarray
    acceleration_deg_s2: np.ndarray
    raw_deg: np.ndarray
    smoothing: Smoothing
    fps: float

    @property
    def pose_speed_deg_s(self) -> np.ndarray:
        """``(F,)`` deg/s: the norm of every bone's angular velocity, how fast the posture changes."""
        return np.linalg.norm(self.velocity_deg_s, axis=1)


def _joint(motion: Motion, name: str) -> int:
    """The index of the joint playing role ``name``, or else of the joint called ``name``."""
    if name in ROLE_NAMES:
        return motion.roles.index(name)
    if name in motion.joint_names:
        return motion.joint_names.index(name)
    close = difflib.get_close_matches(name, ROLE_NAMES + motion.joint_names, n=3)
    hint = f" (did you mean {', '.join(close)}?)" if close else ""
    raise RoleError(name, f"'{name}' is neither a body role nor a joint of {motion.source.path or 'this motion'}{hint}")



def _block_angles(positions: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The angles (degrees) of ``(B, J, 3)`` ``positions``' bones ``starts[k] -> ends[k]``
    (``k >= 1``) to the centre vector ``starts[0] -> ends[0]``, ``(B, K)``, and whether each of
    those ``K + 1`` vectors is of zero length, ``(B, K + 1)``."""
    vectors = positions[:, ends] - positions[:, starts]
    short = np.linalg.norm(vectors, axis=-1) < ZERO_LENGTH_M
    centre, limbs = np.ascontiguousarray(vectors[:, 0]), np.ascontiguousarray(vectors[:, 1:])
    cross = np.linalg.norm(np.cross(limbs, centre[:, None]), axis=-1)
    dot = np.einsum("fkc,fc->fk", limbs, centre)
    return np.degrees(np.arctan2(cross, dot)), short


def bone_angles(
    motion: Motion, bones: Mapping[str, tuple[str, str]] | None = None
) -> tuple[tuple[str, ...], np.ndarray]:
    """Eq. 1: every bone's angle to the centre vector, unsmoothed.

    Args:
        motion: the take.
        bones: bone name -> (proximal, distal), each a role name or else a joint name;
            default ``DEFAULT_BONES``.

    Returns:
        The bone names and a ``(F, K)`` array of angles in degrees, in [0, 180]; NaN where the
        bone or the centre vector has zero length in a frame (with a ``MotionscopeWarning``
        naming them and the frames).

    Raises:
        RoleError: a role the bones or the centre vector need is not resolved, or a name is
            neither a role nor a joint.
        OptionError: ``bones`` is empty, or a bone or the centre vector has zero length in
            every frame.
    """
    bones = DEFAULT_BONES if bones is None else bones
    names = tuple(bones)
    if not names:
        raise OptionError("no bones to measure: give at least one (name -> (proximal, distal))")
    pairs = [CENTRE, *(bones[name] for name in names)]
    starts, ends = (np.array([_joint(motion, pair[i]) for pair in pairs], dtype=np.intp) for i in (0, 1))
    n_frames = motion.n_frames
    angles, shorts = np.empty((n_frames, len(names))), np.empty((n_frames, len(pairs)), dtype=bool)
    for start in range(0, n_frames, BLOCK_FRAMES):
        block = slice(start, start + BLOCK_FRAMES)
        angles[block], shorts[block] = _block_angles(motion.positions[block], starts, ends)
    unmeasured = {}
    for name, short in zip(("centre vector", *names), shorts.T):
        if short.all():
            raise OptionError(
                f"{name} has zero length in every frame of {motion.source.path or 'this motion'}: "
                "its two joints coincide; measure a bone between two joints apart"
            )
        if short.any():
            unmeasured[name] = short
    for name, short in unmeasured.items():
        angles[short, slice(None) if name == "centre vector" else names.index(name)] = np.nan
        warnings.warn(
            f"{motion.source.path or 'this motion'}: {name} has zero length (its two joints coincide) "
            f"in {_frame_list(np.flatnonzero(short))}; its angle there is interpolated from the frames around",
            MotionscopeWarning,
            stacklevel=2,
        )
    return names, angles


def _frame_list(frames: np.ndarray, shown: int = 5) -> str:
    """``frame 5`` / ``frames 5, 6, 9`` / ``frames 5, 6, 9, 12, 13 and 40 more``."""
    listed = ", ".join(str(int(f)) for f in frames[:shown])
    more = f" and {len(frames) - shown} more" if len(frames) > shown else ""
    return f"frame{'s' if len(frames) > 1 else ''} {listed}{more}"


def fill_gaps(angles: np.ndarray) -> np.ndarray:
    """``(F, K)`` (or ``(F,)``) angles with every NaN replaced by linear interpolation in time
    between the nearest measured frames of its column (the first or last measured value at the
    ends)."""
    filled = np.array(angles, dtype=np.float64)
    frames = np.arange(len(filled))
    for column in (filled[:, None] if filled.ndim == 1 else filled).T:
        missing = np.isnan(column)
        if missing.any() and not missing.all():
            column[missing] = np.interp(frames[missing], frames[~missing], column[~missing])
    return filled


def _applicable(smoothing: Smoothing, n_frames: int, fps: float) -> Smoothing:
    """``smoothing`` as a take of ``n_frames`` frames allows it (see "Short takes" above)."""
    if smoothing.method == "savgol":
        window = min(_window_frames(smoothing.window_s, fps), n_frames if n_frames % 2 else n_frames - 1)
        return replace(smoothing, window_s=window / fps) if window > smoothing.polyorder else Smoothing("none")
    if smoothing.method == "butterworth" and (
        smoothing.cutoff_hz >= fps / 2 or n_frames <= 3 * (smoothing.order + 1)
    ):
        return Smoothing("none")
    return smoothing


def _window_frames(window_s: float, fps: float) -> int:
    """The odd number of frames nearest to ``window_s`` seconds (ties go up)."""
    return 2 * int(np.floor(window_s * fps / 2)) + 1


def _padding(smoothing: Smoothing, fps: float, n_frames: int) -> int:
    """Frames to pad each end with before ``zero_phase``: enough for the filter's slowest pole
    to die down to 1e-6 (``ln(1e6) / (2 pi f_c sin(pi / 2n))`` s: 6 / ``cutoff_hz`` at order
    4), but no more than the take has."""
    decay_s = np.log(1e6) / (2 * np.pi * smoothing.cutoff_hz * np.sin(np.pi / (2 * smoothing.order)))
    return min(int(np.ceil(decay_s * fps)), n_frames - 1)


def _differences(angles: np.ndarray, fps: float) -> tuple[np.ndarray, np.ndarray]:
    """Central-difference velocity and acceleration of ``(F, K)`` (or ``(F,)``) angles; zeros for one frame."""
    if len(angles) < 2:
        return np.zeros_like(angles), np.zeros_like(angles)
    velocity = np.gradient(angles, 1 / fps, axis=0)
    return velocity, np.gradient(velocity, 1 / fps, axis=0)


def bone_angle_rates(
    motion: Motion,
    bones: Mapping[str, tuple[str, str]] | None = None,
    smoothing: Smoothing = Smoothing(),
) -> BoneAngles:
    """Bone angles smoothed, with their velocity (deg/s) and acceleration (deg/s^2).

    ``bones`` as for ``bone_angles``; ``smoothing`` as described in the module docstring,
    shrunk to what the take allows (the result's ``smoothing`` says what was applied). Where
    a joint is missing (a body from markers), a bone's angle, velocity and acceleration are NaN:
    the gap is bridged for the filter, never reported.
    """
    names, raw = bone_angles(motion, bones)
    smoothed, velocity, acceleration = np.empty_like(raw), np.empty_like(raw), np.empty_like(raw)
    applied = smoothed_rates(raw, motion, smoothing, (smoothed, velocity, acceleration))
    return BoneAngles(names, smoothed, velocity, acceleration, raw, applied, motion.fps)


def smoothed_rates(
    raw: np.ndarray, motion: Motion, smoothing: Smoothing, out: tuple[np.ndarray, np.ndarray, np.ndarray]
) -> Smoothing:
    """``bone_angle_rates``'s smoothed angles, velocity and acceleration of ``(F, K)`` ``raw``
    bone angles (``bone_angles(motion)``'s) written into the three ``(F, K)`` arrays of
    ``out`` (views will do, such as a table's columns); returns the smoothing applied."""
    smoothed, velocity, acceleration = out
    lost = np.isnan(raw) & motion.missing_frames[:, None]
    fps = motion.fps
    smoothing = _applicable(smoothing, len(raw), fps)
    if smoothing.method == "savgol":
        measured = fill_gaps(raw)
        window = _window_frames(smoothing.window_s, fps)
        for values, deriv in zip(out, (0, 1, 2)):
            values[...] = savitzky_golay(measured, window, smoothing.polyorder, deriv=deriv, delta=1 / fps)
    else:
        # A few bones at a time: each column is filtered and differenced along the frames on
        # its own (as zero_phase and gradient over axis 0 do), so the temporaries are at most
        # (F, GROUP_VALUES // F), never (F, K) for a long take, and a short take's columns are
        # filtered in one call.
        if smoothing.method == "butterworth":
            b, a = butterworth_lowpass(smoothing.order, smoothing.cutoff_hz, fps)
            padding = _padding(smoothing, fps, len(raw))
        group = max(1, GROUP_VALUES // max(1, len(raw)))
        for first in range(0, raw.shape[1], group):
            bones = slice(first, first + group)
            columns = fill_gaps(raw[:, bones])
            if smoothing.method == "butterworth":
                columns = zero_phase(b, a, columns, padding)
            smoothed[:, bones] = columns
            velocity[:, bones], acceleration[:, bones] = _differences(columns, fps)
    for values in out:
        values[lost] = np.nan
    return smoothing


GROUP_VALUES = 2**16
"""Bone angles smoothed together at most (frames x bones): a take of up to 65,536 frames has
``GROUP_VALUES // F`` columns filtered in one call, a longer one a column at a time."""

POSE_SMOOTHING = Smoothing("butterworth", cutoff_hz=3.0)
"""The smoothing of the bone angles before the pose speed is taken: lower than the rates'
default, so that the pauses the keyframes look for are not broken by jitter."""


def pose_rates(
    motion: Motion, bones: Mapping[str, tuple[str, str]] | None = None, smoothing: Smoothing = POSE_SMOOTHING
) -> BoneAngles:
    """``bone_angle_rates`` smoothed as the pose speed is (``POSE_SMOOTHING`` by default); its
    ``pose_speed_deg_s`` is the curve keyframes, figures and the viewer use, and is kept with
    the motion for ``pose_speed`` to give again (``Motion.derived``)."""
    rates = bone_angle_rates(motion, bones, smoothing)
    motion.derived(_pose_speed_key(bones, smoothing), lambda: rates.pose_speed_deg_s)
    return rates


def pose_speed(
    motion: Motion, bones: Mapping[str, tuple[str, str]] | None = None, smoothing: Smoothing = POSE_SMOOTHING
) -> np.ndarray:
    """``(F,)`` deg/s: how fast the whole posture changes, the norm of every bone's angular
    velocity under ``POSE_SMOOTHING`` (method ``robust``'s keyframes follow it; the keyframe
    figure and the viewer's timeline draw it). Computed once per motion, bones and smoothing,
    by ``pose_rates`` (which the keyframes call first in a view) or here, and kept with the
    motion (``Motion.derived``), so read-only."""
    return motion.derived(_pose_speed_key(bones, smoothing), lambda: bone_angle_rates(motion, bones, smoothing).pose_speed_deg_s)


def _pose_speed_key(bones: Mapping[str, tuple[str, str]] | None, smoothing: Smoothing) -> tuple:
    """What ``pose_speed`` depends on besides the motion, hashable."""
    return ("pose_speed", None if bones is None else tuple((name, tuple(pair)) for name, pair in bones.items()), smoothing)
