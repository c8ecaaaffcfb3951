"""The skeleton: a joint hierarchy, its rest offsets and the layout of its local channels.

Arrays are in the *source* units and axes, exactly as the file states them, so a motion can be
written back. Joints are stored parents first (``parents[j] < j``); end sites are joints
without channels, flagged in ``Skeleton.end_sites``. This module imports nothing of
motionscope's but its errors: everything else builds on it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from motionscope.errors import MotionFormatError, RoleError

ROTATION_CHANNELS = ("Xrotation", "Yrotation", "Zrotation")
POSITION_CHANNELS = ("Xposition", "Yposition", "Zposition")
CHANNEL_NAMES = POSITION_CHANNELS + ROTATION_CHANNELS


@dataclass(frozen=True, eq=False, repr=False)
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
            in which the rotation channels are listed (BVH's rule) when left empty.
        axes: ``(J, 3, 3)`` constant joint frames ``C`` (ASF's ``axis``), so that a joint's
            local rotation is ``C @ R @ C.T``; ``None`` means identity for every joint.
    """

    names: tuple[str, ...]
    parents: np.ndarray
    offsets: np.ndarray
    channels: tuple[tuple[str, ...], ...]
    end_sites: np.ndarray
    rotation_orders: tuple[str, ...] = ()
    axes: np.ndarray | None = None
    channel_starts: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        parents = np.asarray(self.parents, dtype=np.intp)
        offsets = np.asarray(self.offsets, dtype=np.float64).reshape(-1, 3)
        end_sites = np.asarray(self.end_sites, dtype=bool)
        n = len(self.names)
        if not (len(parents) == len(offsets) == len(self.channels) == len(end_sites) == n):
            raise MotionFormatError(None, "names, parents, offsets, channels and end_sites differ in length")
        if n == 0:
            raise MotionFormatError(None, "a skeleton needs at least one joint")
        if parents[0] != -1 or np.any(parents[1:] < 0) or np.any(parents >= np.arange(n)):
            raise MotionFormatError(None, "joints must be ordered parents first, with one root at index 0")
        if not self.rotation_orders:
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

    def __repr__(self) -> str:
        ends = int(self.end_sites.sum())
        channels = f"{self.n_channels} channels, root {self.names[0]!r}"
        return f"<Skeleton: {self.n_joints} joints ({ends} end sites), {channels}>"

    @property
    def n_joints(self) -> int:
        return len(self.names)

    @property
    def n_channels(self) -> int:
        return sum(len(c) for c in self.channels)

    def index(self, name: str) -> int:
        """The index of the joint called ``name``; ``RoleError`` (a ``LookupError``) if there is none."""
        try:
            return self.names.index(name)
        except ValueError:
            raise RoleError(name, f"no joint named {name!r}; the joints are: {', '.join(self.names)}") from None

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
