"""The data model: a ``Motion`` (how a body moved), on a ``Skeleton`` (what the body is).

``Motion.positions`` and ``Motion.orientations`` are in the *canonical* frame: right-handed,
Z up, metres; the skeleton keeps the source's units and axes (``motionscope.skeleton``).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Hashable
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Generic, Literal, TypeVar

import numpy as np

from motionscope.channels import by_blocks, chain_orientations, chain_vectors, global_poses
from motionscope.errors import MissingFramesError
from motionscope.roles import ROLE_NAMES, Roles
from motionscope.skeleton import Skeleton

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


@dataclass(frozen=True)
class MarkerInfo:
    """What a body derived from labelled markers was made of (``motionscope.markers``).

    Attributes:
        labels: ``(M,)`` every marker of the file, as the file spells it.
        coverage: ``(M,)`` the share of frames (0 to 1) each marker is present in the file,
            before any gap is filled.
        marker_set: the marker set the joint centres were built with, and how it was decided
            (``inferred``: recognised from the labels; ``given``: ``markers=``).
        filled: ``(marker, first, last)`` short gaps filled by interpolation, frames inclusive.
        missing: ``(marker, first, last)`` gaps left missing (too long, or at an end of the take).
        notes: how each joint centre and direction was made, one sentence each.
    """

    labels: tuple[str, ...]
    coverage: tuple[float, ...]
    marker_set: Decided[str]
    filled: tuple[tuple[str, int, int], ...] = ()
    missing: tuple[tuple[str, int, int], ...] = ()
    notes: tuple[str, ...] = ()


@dataclass(frozen=True)
class SourceInfo:
    """Where a motion came from and how its frame, units and rate were decided.

    ``up_axis`` is the source's up direction (``"+Y"``, ``"-Z"``, ...); ``units`` names the
    source's length unit (``"cm"``, ``"m"``, ``"in"``, ``"asf"``, ...) and
    ``metres_per_unit`` is its size in metres; ``markers`` says what a body derived from
    markers was made of (None for a motion read with its skeleton).
    """

    path: str | None
    format: str
    up_axis: Decided[str]
    units: Decided[str]
    metres_per_unit: float
    fps: Decided[float]
    markers: MarkerInfo | None = None


@dataclass(frozen=True, eq=False, repr=False)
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
        joint = self._joint(role)
        if "orientations" in self.__dict__:
            return self.orientations[:, joint]
        cache = self.__dict__.setdefault("_chain_orientations", {})
        if joint not in cache:
            cache[joint] = chain_orientations(
                self.skeleton, self.channel_values, [joint], root_rotation=self.to_canonical
            )[:, 0]
        return cache[joint]

    def _joint(self, role: str) -> int:
        """The index of the joint playing ``role``, or else of the joint so named."""
        return self.roles.index(role) if role in ROLE_NAMES else self.skeleton.index(role)

    def oriented(self, role: str, vector: np.ndarray) -> np.ndarray:
        """``(F, 3)`` a ``(3,)`` vector fixed in the axes of the joint playing ``role`` (or so
        named), in the canonical frame of every frame: ``orientation(role) @ vector``, the same
        bits. Unless the joint's orientations are at hand, they are computed a block of frames
        at a time and neither held nor kept (``channels.chain_vectors``)."""
        joint = self._joint(role)
        if "orientations" in self.__dict__ or joint in self.__dict__.get("_chain_orientations", {}):
            return self.orientation(role) @ vector
        return chain_vectors(self.skeleton, self.channel_values, joint, vector, root_rotation=self.to_canonical)

    def derived(self, key: Hashable, compute: Callable[[], np.ndarray]) -> np.ndarray:
        """The quantity ``key`` of this take (a name and every argument it depends on, e.g.
        ``("body_front", "waist")``), ``compute()``d the first time it is asked for and kept with
        the motion, read-only, so that a view asking for it in several places computes it once.
        For small results of the take's data alone (an ``(F,)`` or ``(F, 3)`` array); a motion made
        from this one (``segment``, ``dataclasses.replace``) starts with none."""
        memo = self.__dict__.setdefault("_derived", {})
        if key not in memo:
            value = compute()
            value.flags.writeable = False  # shared by every caller: none may change it for the others
            memo[key] = value
        return memo[key]

    @cached_property
    def orientations(self) -> np.ndarray:
        _, orientations = global_poses(
            self.skeleton, self.channel_values, root_rotation=self.to_canonical
        )
        assert orientations is not None  # asked for
        return orientations

    @property
    def n_frames(self) -> int:
        """The number of frames, F."""
        return int(self.channel_values.shape[0])

    @property
    def frames(self) -> int:
        """The number of frames, F: the same as ``n_frames`` (kept for code written before it;
        motionscope's own code says ``n_frames``)."""
        return self.n_frames

    @cached_property
    def missing_frames(self) -> np.ndarray:
        """``(F,)`` bool, True in a frame where some joint is missing (NaN): only a motion
        derived from markers has any, where its markers were missing too long to fill."""
        missing = np.empty(self.n_frames, dtype=bool)
        by_blocks(self.positions, lambda block: (np.isnan(block).any(axis=(1, 2)),), missing)  # no (F, J, 3) mask
        return missing

    def require_complete(self, purpose: str) -> None:
        """Raise ``MissingFramesError`` naming the missing frames (as ranges) if there are any,
        for a ``purpose`` (``"keyframes"``, ``"compare"``) that cannot do without them."""
        missing = np.flatnonzero(self.missing_frames)
        if len(missing):
            raise MissingFramesError(self.source.path, purpose, missing, self.n_frames)

    @property
    def joint_names(self) -> tuple[str, ...]:
        return self.skeleton.names

    @property
    def duration_s(self) -> float:
        """Time from the first frame to the last, seconds."""
        return (self.n_frames - 1) / self.fps if self.n_frames else 0.0

    def __repr__(self) -> str:
        name = os.path.basename(self.source.path) if self.source.path else self.source.format
        return (
            f"<Motion {name}: {self.n_frames} frames at {self.fps:g} fps ({self.duration_s:.2f} s), "
            f"{self.skeleton.n_joints} joints, {self.height_m:.2f} m tall>"
        )

    @property
    def times(self) -> np.ndarray:
        """``(F,)`` time of every frame in seconds, the first at 0."""
        return np.arange(self.n_frames) / self.fps

    def position(self, role: str) -> np.ndarray:
        """``(F, 3)`` global positions (m) of the joint playing ``role``."""
        return self.positions[:, self.roles.index(role)]

    def segment(self, start: int, stop: int) -> Motion:
        """Frames ``start`` to ``stop - 1`` as a take of their own (same skeleton, roles, source
        and height; its first frame at time 0)."""
        return replace(self, channel_values=self.channel_values[start:stop], positions=self.positions[start:stop])
