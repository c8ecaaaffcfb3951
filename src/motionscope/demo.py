"""A built-in demo: a short radio-calisthenics-like routine, generated, with its ground truth.

``routine()`` returns the routine as a ``Motion`` together with a ``DemoTruth``: the frames of
every hold (static state), every movement's peak (action state) and which repetitions are
deliberately lopsided. ``learner_routine()`` is the routine as a learner performs it, with three
known differences (``LEARNER``). ``write_demo(directory)`` builds the routine once and writes it
as ``demo.bvh`` with its figures and its viewer beside it, then the learner's take, its
comparison with the routine and the comparison page; it is the function behind ``motionscope
demo [-o DIR]``.

The body. A humanoid in BVH's conventions: Y up, centimetres, facing +Z (so its left is +X),
CMU-like joint names (``Hips`` root with ``Xposition Yposition Zposition Zrotation Xrotation
Yrotation``; ``Spine``, ``Spine1``, ``Neck``, ``Head``; ``LeftShoulder`` the clavicle,
``LeftArm``, ``LeftForeArm``, ``LeftHand``; ``LeftUpLeg``, ``LeftLeg``, ``LeftFoot``,
``LeftToeBase``; the right side likewise; every other joint ``Zrotation Xrotation
Yrotation``), end sites above the head, past each hand and past each toe. Its rest pose is a
T-pose 170 cm tall (hip joints at 92 cm, shoulders at 139 cm, head joint at 154 cm, crown at
170 cm; thigh 43, shank 41, upper arm 30, forearm 26, hand 18 cm), so ``assemble`` resolves
every body role and infers +Y up and centimetres from the body itself, as it would for a file.
The right side is the left mirrored in X, and every pose gives the right joints the mirrored
channels of the left (``Zrotation`` and ``Yrotation`` negated, ``Xrotation`` kept), so a
symmetric pose is exactly mirror-symmetric.

The routine, about 37 s. The body stands in place (the root never moves) and goes from one key
pose to the next, holding each (1 s at the start and the end, 0.6-0.8 s between movements):

* ``stretch`` x3: arms raised forward to overhead (1.6 s), held, lowered forward to rest,
  held. The second repetition is the deliberately lopsided one: the left arm stops 45 degrees
  short (135 instead of 180 degrees of elevation), so the hands differ in height by 21 cm at
  the peak of its raise and of its lowering, and by 16 cm in the hold between.
* ``side_swing`` x2: arms swung sideways to a T (1 s), in the frontal plane, held, and back.
* ``side_bend`` x2 (left, then right): arms raised overhead, the trunk bent 30 degrees to one
  side (15 at ``Spine``, 15 at ``Spine1``), back upright, arms lowered (1.2 s each). A bend is
  one-sided by design, so its movements carry ``side``; the bend to the right mirrors the bend
  to the left exactly.

Each movement is one minimum-jerk transition ``s = 10 t^3 - 15 t^4 + 6 t^5`` of the channels
from one held pose to the next. Every changing channel is a single Euler angle per joint, so
each moving point turns about a fixed axis with a speed proportional to ``ds/dt``: zero at both
ends and largest at mid-transition, which is the movement's action state. A transition takes an
even number of frame steps so that its middle is a frame, and durations are counted in frame
steps, so the timeline in seconds is the same at any frame rate (30 fps by default).

Frames are 0-based and ranges half-open (``start`` to ``stop - 1``): the holds and the movements
between them tile the motion. No noise is added, so the truth is exact; tests that need noise
add it to positions, where a capture system's noise would be.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from motionscope.assemble import assemble
from motionscope.comparison import Comparison, compare
from motionscope.comparison.align import dtw_module
from motionscope.errors import OptionError
from motionscope.figures import KINDS, plot, save_figure
from motionscope.io import save
from motionscope.keyframes import extract_keyframes
from motionscope.motion import Decided, Motion
from motionscope.raw import RawMotion
from motionscope.skeleton import POSITION_CHANNELS, Skeleton
from motionscope.viewer import write_viewer
from motionscope.viewer.comparison import write_comparison

DEFAULT_FPS = 30.0
JOINT_CHANNELS = ("Zrotation", "Xrotation", "Yrotation")
HIPS_STANDING_CM = (0.0, 98.0, 0.0)
END_HOLD_S = 1.0  # the first and the last hold

Angles = tuple[float, float, float]
"""A joint's (Zrotation, Xrotation, Yrotation), degrees, in its channel order."""

# (name, parent, rest offset from the parent in cm); the right side is the left mirrored.
_LEFT_LEG = (
    ("LeftUpLeg", "Hips", (9.0, -6.0, 0.0)),
    ("LeftLeg", "LeftUpLeg", (0.0, -43.0, 0.0)),
    ("LeftFoot", "LeftLeg", (0.0, -41.0, 0.0)),
    ("LeftToeBase", "LeftFoot", (0.0, -7.0, 13.0)),
    ("LeftToeBase_end", "LeftToeBase", (0.0, -1.0, 7.0)),
)
_TRUNK = (
    ("Spine", "Hips", (0.0, 6.0, 0.0)),
    ("Spine1", "Spine", (0.0, 20.0, 0.0)),
    ("Neck", "Spine1", (0.0, 20.0, 0.0)),
    ("Head", "Neck", (0.0, 10.0, 0.0)),
    ("Head_end", "Head", (0.0, 16.0, 0.0)),
)
_LEFT_ARM = (
    ("LeftShoulder", "Spine1", (3.0, 15.0, 0.0)),
    ("LeftArm", "LeftShoulder", (15.0, 0.0, 0.0)),
    ("LeftForeArm", "LeftArm", (30.0, 0.0, 0.0)),
    ("LeftHand", "LeftForeArm", (26.0, 0.0, 0.0)),
    ("LeftHand_end", "LeftHand", (18.0, 0.0, 0.0)),
)


@dataclass(frozen=True)
class Hold:
    """A held pose (static state): frames ``start`` to ``stop - 1``, 0-based."""

    pose: str
    start: int
    stop: int

    @property
    def frame(self) -> int:
        """The hold's representative frame, its middle."""
        return (self.start + self.stop - 1) // 2


@dataclass(frozen=True)
class Movement:
    """One transition between two holds: frames ``start`` to ``stop - 1``, 0-based.

    ``start`` is the first frame after the previous hold, ``stop`` the first frame of the next
    one, so holds and movements tile the motion. ``peak`` is the frame of largest motion (the
    action state). ``repetition`` counts the exercise's repetitions from 0; ``side`` is
    ``"left"`` or ``"right"`` for a one-sided movement (a side bend), None for one meant to be
    mirror-symmetric; ``asymmetric`` marks the deliberately lopsided ones.
    """

    name: str
    exercise: str
    repetition: int
    start: int
    stop: int
    peak: int
    side: str | None
    asymmetric: bool


@dataclass(frozen=True)
class DemoTruth:
    """The demo routine's ground truth: ``holds[k]`` precedes ``movements[k]``, which leads to
    ``holds[k + 1]``."""

    holds: tuple[Hold, ...]
    movements: tuple[Movement, ...]

    @property
    def static_frames(self) -> tuple[int, ...]:
        """One frame per hold (its middle)."""
        return tuple(hold.frame for hold in self.holds)

    @property
    def action_frames(self) -> tuple[int, ...]:
        """One frame per movement (its peak)."""
        return tuple(movement.peak for movement in self.movements)

    @property
    def asymmetric_repetitions(self) -> tuple[tuple[str, int], ...]:
        """(exercise, repetition) of every repetition with a lopsided movement."""
        return tuple(dict.fromkeys(
            (m.exercise, m.repetition) for m in self.movements if m.asymmetric
        ))


@dataclass(frozen=True)
class _Step:
    """One movement of the script: into ``pose`` in ``move_s`` seconds, then held ``hold_s``."""

    exercise: str
    repetition: int
    name: str
    pose: str
    move_s: float
    hold_s: float
    side: str | None = None
    asymmetric: bool = False


def _mirrored(angles: Angles) -> Angles:
    """The channels of the other side's joint for the mirror image of ``angles``."""
    z, x, y = angles
    return (-z, x, -y)


def _arms(left: Angles, right: Angles | None = None) -> dict[str, Angles]:
    """Both shoulders' channels, the right mirroring the left unless given."""
    return {"LeftArm": left, "RightArm": _mirrored(left) if right is None else right}


LEARNER_LOWER_DEG = 30.0
"""How far below the horizontal the demo's learner holds the left arm at the first side swing."""

# Arm channels from the T rest pose: Zrotation -85 lowers the left arm to the side of the body,
# then Yrotation turns it forward and up about a fixed axis (-90 in front, -180 overhead).
_ARMS_DOWN = (-85.0, 0.0, 0.0)
_ARMS_OVERHEAD = (-85.0, 0.0, -180.0)
_BENT_LEFT = (-15.0, 0.0, 0.0)  # at each of Spine and Spine1: the trunk tilts toward +X

_KEY_POSES: dict[str, dict[str, Angles]] = {
    "rest": _arms(_ARMS_DOWN),
    "overhead": _arms(_ARMS_OVERHEAD),
    "overhead_left_short": _arms((-85.0, 0.0, -135.0), _mirrored(_ARMS_OVERHEAD)),
    "arms_sideways": _arms((0.0, 0.0, 0.0)),
    "arms_sideways_left_low": _arms((-LEARNER_LOWER_DEG, 0.0, 0.0), _mirrored((0.0, 0.0, 0.0))),
    "bent_left": {**_arms(_ARMS_OVERHEAD), "Spine": _BENT_LEFT, "Spine1": _BENT_LEFT},
    "bent_right": {
        **_arms(_ARMS_OVERHEAD), "Spine": _mirrored(_BENT_LEFT), "Spine1": _mirrored(_BENT_LEFT)
    },
}
"""Key poses: joint -> channels; joints not listed keep their rest (T-pose) rotation."""


def _script(learner: bool = False) -> tuple[_Step, ...]:
    """The routine movement by movement, each followed by its hold; it begins with a hold at
    rest. ``learner``: as the demo's learner performs it (``LEARNER``)."""
    steps = []
    for rep in range(3):
        lopsided = rep == 1
        top = "overhead_left_short" if lopsided else "overhead"
        steps += [
            _Step("stretch", rep, "raise_arms", top, 1.6, 0.8, asymmetric=lopsided),
            _Step("stretch", rep, "lower_arms", "rest", 1.6, 0.8, asymmetric=lopsided),
        ]
    for rep in range(2):
        steps += [
            _Step("side_swing", rep, "swing_out", "arms_sideways", 1.0, 0.6),
            _Step("side_swing", rep, "swing_in", "rest", 1.0, 0.6),
        ]
    for rep, side in enumerate(("left", "right")):
        steps += [
            _Step("side_bend", rep, "raise_arms", "overhead", 1.2, 0.6),
            _Step("side_bend", rep, f"bend_{side}", f"bent_{side}", 1.2, 0.6, side=side),
            _Step("side_bend", rep, "straighten", "overhead", 1.2, 0.6, side=side),
            _Step("side_bend", rep, "lower_arms", "rest", 1.2, 0.6),
        ]
    steps[-1] = replace(steps[-1], hold_s=END_HOLD_S)
    if learner:
        low, late, short = LEARNER["lower_arm"], LEARNER["late"], LEARNER["short_hold"]
        steps[low] = replace(steps[low], pose="arms_sideways_left_low")
        steps[late - 1] = replace(steps[late - 1], hold_s=steps[late - 1].hold_s + LEARNER_LATE_S)
        steps[short] = replace(steps[short], hold_s=LEARNER_SHORT_HOLD_S)
    return tuple(steps)


LEARNER_LATE_S = 0.5
LEARNER_SHORT_HOLD_S = 0.2
LEARNER = {"lower_arm": 6, "late": 4, "short_hold": 11}
"""The demo's learner (``learner_routine``) performs the routine with three differences, each
at a movement of ``_script()`` (0-based): ``lower_arm``, the first side swing out, with the left
arm ``LEARNER_LOWER_DEG`` below the horizontal (the right as the instructor's); ``late``, the
third stretch's raise, started ``LEARNER_LATE_S`` late (the hold before it that much longer);
``short_hold``, the bend to the left, held ``LEARNER_SHORT_HOLD_S`` instead of 0.6 s."""


def _right_side(left: tuple) -> tuple:
    """The right limb's (name, parent, offset) rows: the left's, mirrored in X."""
    return tuple(
        (name.replace("Left", "Right"), parent.replace("Left", "Right"), (-x, y, z))
        for name, parent, (x, y, z) in left
    )


def skeleton() -> Skeleton:
    """The demo's humanoid: BVH conventions (Y up, cm, facing +Z), T rest pose, 170 cm.

    Joints are in depth-first order with end sites named ``<parent>_end``, as ``read_bvh``
    returns them, so a written demo reads back joint for joint.
    """
    bones = (
        (("Hips", None, (0.0, 0.0, 0.0)),) + _LEFT_LEG + _right_side(_LEFT_LEG)
        + _TRUNK + _LEFT_ARM + _right_side(_LEFT_ARM)
    )
    names = tuple(name for name, _, _ in bones)
    end_sites = np.array([name.endswith("_end") for name in names])
    channels = tuple(
        () if end else JOINT_CHANNELS if parent else POSITION_CHANNELS + JOINT_CHANNELS
        for (_, parent, _), end in zip(bones, end_sites)
    )
    return Skeleton(
        names=names,
        parents=np.array([names.index(parent) if parent else -1 for _, parent, _ in bones]),
        offsets=np.array([offset for _, _, offset in bones]),
        channels=channels,
        end_sites=end_sites,
    )


def _pose_row(body: Skeleton, pose: dict[str, Angles]) -> np.ndarray:
    """``(C,)`` one frame's channels: the hips standing, ``pose``'s joints turned, degrees."""
    row = np.zeros(body.n_channels)
    for axis, value in zip(POSITION_CHANNELS, HIPS_STANDING_CM):
        row[body.channel_column(0, axis)] = value
    for joint, angles in pose.items():
        for channel, value in zip(JOINT_CHANNELS, angles):
            row[body.channel_column(body.index(joint), channel)] = value
    return row


def _timeline(fps: float, learner: bool = False) -> DemoTruth:
    """The frames of every hold and movement at ``fps`` (``learner``: of the learner's routine)."""

    def steps(seconds: float, even: bool = False) -> int:
        """Frame steps (frame count - 1) lasting about ``seconds``."""
        if even:
            return max(2, 2 * round(seconds * fps / 2))
        return max(1, round(seconds * fps))

    holds = [Hold("rest", 0, steps(END_HOLD_S) + 1)]
    movements = []
    for step in _script(learner):
        moving = steps(step.move_s, even=True)  # from the last frame of a hold to the next's first
        start = holds[-1].stop
        stop = start - 1 + moving
        movements.append(Movement(
            step.name, step.exercise, step.repetition, start, stop,
            peak=start - 1 + moving // 2, side=step.side, asymmetric=step.asymmetric,
        ))
        holds.append(Hold(step.pose, stop, stop + steps(step.hold_s) + 1))
    return DemoTruth(tuple(holds), tuple(movements))


def _channel_values(body: Skeleton, truth: DemoTruth) -> np.ndarray:
    """``(F, C)`` channels over the routine: each hold's pose, minimum-jerk between them."""
    key_poses = np.stack([_pose_row(body, _KEY_POSES[hold.pose]) for hold in truth.holds])
    # Progress through the key poses: k during hold k, rising linearly to k + 1 across the
    # movement after it; its whole part picks the poses, its fraction is the time t.
    knots = np.array([(hold.start, hold.stop - 1) for hold in truth.holds]).ravel()
    pose_numbers = np.repeat(np.arange(len(truth.holds)), 2)
    progress = np.interp(np.arange(truth.holds[-1].stop), knots, pose_numbers)
    before = np.minimum(progress.astype(np.intp), len(truth.holds) - 2)
    t = progress - before
    s = t**3 * (10 - 15 * t + 6 * t**2)
    return key_poses[before] + s[:, None] * (key_poses[before + 1] - key_poses[before])


def routine(fps: float = DEFAULT_FPS, learner: bool = False) -> tuple[Motion, DemoTruth]:
    """The demo routine at ``fps`` frames per second and its ground truth (0-based frames);
    ``learner``: as the demo's learner performs it (``LEARNER``: an arm lower, a raise late, a
    hold shortened), the instructor's being the routine itself."""
    if not fps > 0:
        raise OptionError(f"fps must be positive, got {fps}")
    body = skeleton()
    truth = _timeline(fps, learner)
    raw = RawMotion(
        skeleton=body,
        channel_values=_channel_values(body, truth),
        fps=Decided(float(fps), "given", "demo routine"),
        path=None,
        format="demo",
    )
    return assemble(raw), truth


def learner_routine(fps: float = DEFAULT_FPS) -> tuple[Motion, DemoTruth]:
    """The demo's learner's take: ``routine(fps, learner=True)``."""
    return routine(fps, learner=True)


@dataclass(frozen=True)
class DemoFiles:
    """What ``write_demo`` wrote: the routine as BVH, its figures (kind -> path) and its viewer,
    with the routine itself (``motion``, its ``source.path`` the BVH) and its ground truth; the
    learner's take as BVH (``learner_bvh``), its comparison with the routine as JSON
    (``comparison_json``) and as a page (``comparison_page``), and the ``comparison`` itself
    (these four None when the comparison cannot be made: ``comparison_note`` says why)."""

    bvh: Path
    figures: dict[str, Path]
    viewer: Path
    motion: Motion = field(repr=False)
    truth: DemoTruth = field(repr=False)
    learner_bvh: Path | None = None
    comparison_json: Path | None = None
    comparison_page: Path | None = None
    comparison: Comparison | None = field(default=None, repr=False)
    comparison_note: str = ""

    @property
    def paths(self) -> list[Path]:
        """Every file written, in the order written."""
        learner = [path for path in (self.learner_bvh, self.comparison_json, self.comparison_page) if path is not None]
        return [self.bvh, *self.figures.values(), self.viewer, *learner]


def write_demo(directory: str | os.PathLike[str] = "motionscope-demo", fps: float = DEFAULT_FPS) -> DemoFiles:
    """Build the demo routine once and write it into ``directory`` (created if missing):
    ``demo.bvh``, ``demo-<kind>.png`` for every figure kind (the directions and facing figures
    over the first raise and lowering) and the viewer ``demo.html``; then the learner's take
    (``learner_routine``) as ``learner.bvh``, its comparison with the routine as
    ``learner-compare.json`` and its comparison page ``learner-compare.html``; each atomically.
    Where dtaidistance (a dependency) cannot be imported, the learner's files are left out, and
    ``comparison_note`` says so."""
    motion, truth = routine(fps)
    directory = Path(directory)
    bvh = save(motion, directory / "demo.bvh")
    motion = replace(motion, source=replace(motion.source, path=str(bvh)))
    found = extract_keyframes(motion, "robust")
    first_stretch = (truth.movements[0].start, truth.movements[1].stop)  # one raise and lowering
    windows = {"directions": first_stretch, "facing": first_stretch}
    figures = {
        kind: save_figure(plot(motion, kind, windows.get(kind), keyframes=found), directory / f"demo-{kind}.png")
        for kind in KINDS
    }
    viewer = write_viewer(motion, directory / "demo.html", found, name=bvh.name)
    try:
        dtw_module()
    except OptionError as error:
        return DemoFiles(bvh, figures, viewer, motion, truth, comparison_note=f"no learner's comparison: {error}")
    learner, _ = learner_routine(fps)
    learner_bvh = save(learner, directory / "learner.bvh")
    learner = replace(learner, source=replace(learner.source, path=str(learner_bvh)))
    comparison = compare(motion, learner)
    comparison_json = directory / "learner-compare.json"
    comparison.write(comparison_json)
    page = write_comparison(comparison, directory / "learner-compare.html")
    return DemoFiles(bvh, figures, viewer, motion, truth, learner_bvh, comparison_json, page, comparison)
