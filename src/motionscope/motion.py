"""The data model: a ``Skeleton`` (what the body is) and a ``Motion`` (how it moved).

Conventions, the same for every reader:

* ``Skeleton`` arrays are in the *source* units and axes, exactly as the file states them,
  so a motion can be written back.
* ``Motion.positions`` and ``Motion.orientations`` are in the *canonical* frame:
  right-handed, Z up, metres.
* Joints are stored parents first (``parents[j] < j``); end sites are joints without channels,
  flagged in ``Skeleton.end_sites``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Generic, Literal, TypeVar

import numpy as np

if TYPE_CHECKING:
    from motionscope.roles import Roles

ROTATION_CHANNELS = ("Xrotation", "Yrotation", "Zrotation")
POSITION_CHANNELS = ("Xposition", "Yposition", "Zposition")
CHANNEL_NAMES = POSITION_CHANNELS + ROTATION_CHANNELS

Provenance = Literal["read", "inferred", "given", "default"]
"""How a fact about a recording was decided: read from the file, inferred from the body,
given by the user, or a documented default when nothing else could decide it."""

T = TypeVar("T")


@dataclass(frozen=True)
class Decided(Generic[T]):
    """A value together with how it was decided and, optionally, why."""

    value: T
    how: Provenance
    note: str = ""


@dataclass(frozen=True, eq=False)
class Skeleton:
    """A joint hierarchy with its rest offsets and the layout of its local channels.

    Attributes:
        names: joint names, end sites included, parents before children.
        parents: ``(J,)`` int, the parent's index, ``-1`` for the root.
        offsets: ``(J, 3)`` float64, each joint's rest translation from its parent, source
            units and axes.
        channels: per joint, the names of its channels in the order their values appear in a
            frame (BVH spelling: ``Xposition`` ... ``Zrotation``); empty for end sites.
        end_sites: ``(J,)`` bool, True where the joint is an end site (no channels, no name in
            the file).
        rotation_orders: per joint, the axes of its rotation channels in the order they are
            composed, ``R = R_a @ R_b @ R_c`` for ``"abc"`` (intrinsic). Defaults to the order
            in which the rotation channels are listed, which is BVH's rule.
        axes: ``(J, 3, 3)`` constant joint frames ``C`` (ASF's ``axis``), so that a joint's
            local rotation is ``C @ R @ C.T``; ``None`` means identity for every joint.
    """

    names: tuple[str, ...]
    parents: np.ndarray
    offsets: np.ndarray
    channels: tuple[tuple[str, ...], ...]
    end_sites: np.ndarray
    rotation_orders: tuple[str, ...] | None = None
    axes: np.ndarray | None = None
    channel_starts: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        parents = np.asarray(self.parents, dtype=np.intp)
        offsets = np.asarray(self.offsets, dtype=np.float64).reshape(-1, 3)
        end_sites = np.asarray(self.end_sites, dtype=bool)
        n = len(self.names)
        if not (len(parents) == len(offsets) == len(self.channels) == len(end_sites) == n):
            raise ValueError("names, parents, offsets, channels and end_sites differ in length")
        if n == 0:
            raise ValueError("a skeleton needs at least one joint")
        if parents[0] != -1 or np.any(parents[1:] < 0) or np.any(parents >= np.arange(n)):
            raise ValueError("joints must be ordered parents first, with one root at index 0")
        if self.rotation_orders is None:
            orders = tuple(
                "".join(c[0] for c in chans if c in ROTATION_CHANNELS) for chans in self.channels
            )
            object.__setattr__(self, "rotation_orders", orders)
        if self.axes is not None:
            object.__setattr__(self, "axes", np.asarray(self.axes, dtype=np.float64))
        counts = np.array([len(c) for c in self.channels], dtype=np.intp)
        starts = np.concatenate(([0], np.cumsum(counts)[:-1])).astype(np.intp)
        object.__setattr__(self, "parents", parents)
        object.__setattr__(self, "offsets", offsets)
        object.__setattr__(self, "end_sites", end_sites)
        object.__setattr__(self, "channel_starts", starts)

    @property
    def n_joints(self) -> int:
        return len(self.names)

    @property
    def n_channels(self) -> int:
        return sum(len(c) for c in self.channels)

    def index(self, name: str) -> int:
        """The index of the joint called ``name``; ``KeyError`` if there is none."""
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(f"no joint named {name!r}") from None

    def children(self, joint: int) -> list[int]:
        return [int(j) for j in np.flatnonzero(self.parents == joint)]

    def ancestors(self, joint: int) -> list[int]:
        """The joint's ancestors, nearest first."""
        chain = []
        j = int(self.parents[joint])
        while j >= 0:
            chain.append(j)
            j = int(self.parents[j])
        return chain

    def channel_column(self, joint: int, channel: str) -> int | None:
        """The column of ``channel`` of ``joint`` in a frame row, or None if it has none."""
        chans = self.channels[joint]
        if channel not in chans:
            return None
        return int(self.channel_starts[joint]) + chans.index(channel)


@dataclass(frozen=True)
class SourceInfo:
    """Where a motion came from and how its frame, units and rate were decided.

    ``up_axis`` is the source's up direction (``"+Y"``, ``"-Z"``, ...); ``units`` names the
    source's length unit (``"cm"``, ``"m"``, ``"in"``, ``"asf"``, ...) and
    ``metres_per_unit`` is its size in metres.
    """

    path: str | None
    format: str
    up_axis: Decided[str]
    units: Decided[str]
    metres_per_unit: float
    fps: Decided[float]


@dataclass(frozen=True, eq=False)
class Motion:
    """A recording: a skeleton, its local channels per frame, and global poses.

    Attributes:
        skeleton: the joint hierarchy (source units and axes).
        channel_values: ``(F, C)`` float64, every frame's local channels in the skeleton's
            layout: translations in source units, rotations in degrees.
        fps: frames per second.
        positions: ``(F, J, 3)`` float64, every joint's (and end site's) global position,
            metres, canonical frame (right-handed, Z up).
        orientations: ``(F, J, 3, 3)`` float64, every joint's global orientation in the
            canonical frame (columns are the joint's local axes), computed when first asked.
        roles: body roles resolved to joint names.
        source: provenance of the file, its up axis, units and frame rate.
        height_m: standing height in metres, as measured from the motion.
        to_canonical: ``(3, 3)`` rotation from the source's axes to the canonical frame.
    """

    skeleton: Skeleton
    channel_values: np.ndarray
    fps: float
    positions: np.ndarray
    roles: Roles
    source: SourceInfo
    height_m: float
    to_canonical: np.ndarray

    def orientation(self, role: str) -> np.ndarray:
        """``(F, 3, 3)`` global orientation of the joint playing ``role`` (or so named),
        canonical frame; computes only its chain unless all orientations are at hand."""
        from motionscope.roles import ROLE_NAMES

        joint = self.roles.index(role) if role in ROLE_NAMES else self.skeleton.index(role)
        if "orientations" in self.__dict__:
            return self.orientations[:, joint]
        cache = self.__dict__.setdefault("_chain_orientations", {})
        if joint not in cache:
            from motionscope.kinematics import chain_orientations

            cache[joint] = chain_orientations(
                self.skeleton, self.channel_values, [joint], root_rotation=self.to_canonical
            )[:, 0]
        return cache[joint]

    @cached_property
    def orientations(self) -> np.ndarray:
        from motionscope.kinematics import forward_kinematics

        _, orientations = forward_kinematics(
            self.skeleton, self.channel_values, root_rotation=self.to_canonical
        )
        return orientations

    @property
    def frames(self) -> int:
        return int(self.channel_values.shape[0])

    @property
    def joint_names(self) -> tuple[str, ...]:
        return self.skeleton.names

    @property
    def duration_s(self) -> float:
        """Time from the first frame to the last, seconds."""
        return (self.frames - 1) / self.fps if self.frames else 0.0

    @property
    def times(self) -> np.ndarray:
        """``(F,)`` time of every frame in seconds, the first at 0."""
        return np.arange(self.frames) / self.fps

    def position(self, role: str) -> np.ndarray:
        """``(F, 3)`` global positions (m) of the joint playing ``role``."""
        return self.positions[:, self.roles.index(role)]
