"""Several references of one movement: a learner's difference judged against their spread.

Every extra reference is aligned to the primary (the first) by the same dynamic time warping
as the learner (``align``), so that at each primary frame ``i`` each reference has a direction
per part: the mean of its frames matched to ``i``, renormalized. The references' *region* at
``i`` is the smallest cone about their mean direction that holds all of them: its centre the
normalized mean of the references' directions (the primary's included), its radius (the
*spread*) the largest angle from the centre to any of them. Every reference is a correct
performance, so the region holds each one (a maximum, not a quantile: with the few takes an
instructor records, a quantile would leave one of them out). Centred between the references,
not on the primary, the region does not excuse a learner who turns the other way from them.

A learner's difference at a matched pair is the angle to the nearest correct direction: to the
region (``max(0, angle to the centre - spread)``) or to the primary along its arcs
(``differences``), whichever is less. A learner inside the references' variation differs by
0; one outside it by the excess. With only the primary, the region is its direction and the
difference the single reference's. A reach is judged the same way, with distances in arm
lengths instead of angles (a ball about the references' mean reach).

The *deviation* asks how far the learner lies from the references against how far they lie
from one another, rather than whether any one reference came as far: each reference's own
deviation at ``i`` is its angle to the mean direction of the *others* (leave one out), and a
part's deviation is the RMS angle of the learner to the centre over the primary's matched frames divided
by the RMS of the references' own deviations there (``own``). About 1 for a learner as far from
the references as each of them is from the rest; 3 for one three times as far. A reach the same,
in arm lengths. The take's deviation weighs each part by how far the references move it
(``moved_deg``, the centre's mean angle from its first frame): an exercise is judged on the parts
it works, not on a hand held still, whose few degrees of sway would make its ratio noisy.
Each reference's range of each part (``ranges``), over its own frames, goes with the spread:
the learner's range is judged against them.

A one-sided exercise (a hurdle step, a lunge) may be recorded on either side. With ``sides``,
each extra reference is aligned to the primary both as recorded and mirrored
(``BodyFeatures.mirrored``), and joins the spread the way it matches better (the lower cost per
matched pair): a right-leg step among left-leg ones would otherwise widen every leg's spread.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from motionscope.comparison.align import align
from motionscope.comparison.parts import REACHES, BodyFeatures
from motionscope.comparison.ranges import range_deg


@dataclass(frozen=True, eq=False)
class Spread:
    """The references' region at each of the primary's ``N`` frames.

    Attributes:
        centres: part or reach name -> ``(N, 3)`` the region's centre (a unit direction for a
            part; arm lengths for a reach).
        radii: part or reach name -> ``(N,)`` the spread: degrees for a part, arm lengths for a reach.
        own: part or reach name -> ``(N,)`` the mean over the references of the square of each
            one's own deviation (to the mean of the others): deg^2, or arm lengths^2 for a reach.
        moved_deg: part name -> the mean angle, over the primary's frames, of the centre from
            its direction at the first frame: how far the references move the part (degrees).
        ranges_deg: part name -> ``(R,)`` each reference's range of the part over its own
            complete frames (``ranges.range_deg``; the primary first), degrees.
    """

    centres: dict[str, np.ndarray]
    radii: dict[str, np.ndarray]
    own: dict[str, np.ndarray]
    moved_deg: dict[str, float]
    ranges_deg: dict[str, np.ndarray]

    def judged_direction(
        self, name: str, angle: np.ndarray, shift: np.ndarray, take: np.ndarray, ref_frames: np.ndarray, take_frames: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """A part's ``(P,)`` degrees and ``(P, 3)`` displacements judged against the region.

        ``angle`` and ``shift`` are the differences from the primary (``differences``);
        ``take`` ``(M, 3)`` the learner's unit directions. Where the region is nearer, the
        angle is the excess beyond the spread and the displacement the learner's from the centre.
        """
        query = take[take_frames]
        centre = self.centres[name][ref_frames]
        excess = np.maximum(_angle_deg(centre, query) - self.radii[name][ref_frames], 0.0)
        nearer = excess < angle
        return np.where(nearer, excess, angle), np.where(nearer[:, None], query - centre, shift)

    def judged_reach(
        self, name: str, distance: np.ndarray, take: np.ndarray, ref_frames: np.ndarray, take_frames: np.ndarray
    ) -> np.ndarray:
        """A reach's ``(P,)`` distances (arm lengths) from the primary, judged against the
        region: the less of that and the excess beyond the spread. ``take`` ``(M, 3)``."""
        to_centre = np.linalg.norm(take[take_frames] - self.centres[name][ref_frames], axis=1)
        return np.minimum(distance, np.maximum(to_centre - self.radii[name][ref_frames], 0.0))

    def deviation(self, name: str, take: np.ndarray, ref_frames: np.ndarray, take_frames: np.ndarray) -> float | None:
        """The learner's RMS distance to the centre over the primary's matched frames divided by
        the RMS of the references' own deviations there; None where the references do not
        differ at all (copies of one take), which leaves nothing to judge against.

        At each primary frame the learner counts once, with the mean of its frames matched to
        it (renormalized for a part): held or repeated frames of the learner do not weigh more
        than the reference's moment they match. ``take`` ``(M, 3)``: unit directions for a
        part, arm lengths for a reach; ``ref_frames``, ``take_frames`` ``(P,)`` the path.
        """
        frames = np.unique(ref_frames)
        learner = matched_means(take, ref_frames, take_frames, len(self.centres[name]))[frames]
        centre = self.centres[name][frames]
        if name in REACHES:
            far = np.sum((learner - centre) ** 2, axis=1)
        else:
            length = np.linalg.norm(learner, axis=1, keepdims=True)
            far = _angle_deg(centre, learner / np.where(length > 0, length, 1.0)) ** 2
        own = float(np.mean(self.own[name][frames]))
        return float(np.sqrt(np.mean(far) / own)) if own > 0 else None

    def mean_radius(self, name: str, ref_frames: np.ndarray) -> float:
        """The spread of ``name`` averaged over the matched pairs (degrees or arm lengths)."""
        return float(self.radii[name][ref_frames].mean())


def reference_spread(
    primary: BodyFeatures, others: list[BodyFeatures], names: list[str], stacked: Callable[[BodyFeatures], np.ndarray],
    sides: bool = False,
) -> Spread:
    """The region of ``primary`` and ``others`` (all at the primary's frame rate) for the parts
    ``names`` and both reaches; each of ``others`` aligned to the primary over ``stacked(features)``
    ``(F, D)``, the features the learner is aligned over; with ``sides``, as recorded or mirrored,
    whichever matches better (``better_side``)."""
    if sides:
        others = [better_side(primary, other, stacked)[0] for other in others]
    paths = [align(stacked(primary), stacked(other), primary.fps) for other in others]

    def on_primary(values: np.ndarray, path) -> np.ndarray:
        return matched_means(values, path.reference, path.take, primary.n_frames)

    centres, radii, own, moved_deg, ranges_deg = {}, {}, {}, {}, {}
    for name in names:
        directions = np.stack([primary.directions[name]] + [on_primary(o.directions[name], p) for o, p in zip(others, paths)])
        norms = np.linalg.norm(directions, axis=2, keepdims=True)
        directions /= np.where(norms > 0, norms, 1.0)
        mean = directions.mean(axis=0)
        length = np.linalg.norm(mean, axis=1, keepdims=True)
        centre = np.where(length > 1e-9, mean / np.where(length > 0, length, 1.0), directions[0])
        centres[name], radii[name] = centre, _angle_deg(centre[None], directions).max(axis=0)
        own[name] = np.mean(_angle_deg(directions, _without_each(directions, unit=True)) ** 2, axis=0)
        moved_deg[name] = float(np.mean(_angle_deg(centre, centre[:1])))
        ranges_deg[name] = np.array([range_deg(features.directions[name]) for features in (primary, *others)])
    for name, reach in primary.reaches.items():
        points = np.stack([reach] + [on_primary(o.reaches[name], p) for o, p in zip(others, paths)])
        centre = points.mean(axis=0)
        centres[name], radii[name] = centre, np.linalg.norm(points - centre[None], axis=2).max(axis=0)
        own[name] = np.mean(np.sum((points - _without_each(points, unit=False)) ** 2, axis=2), axis=0)
    return Spread(centres, radii, own, moved_deg, ranges_deg)


def matched_means(values: np.ndarray, ref_frames: np.ndarray, take_frames: np.ndarray, n_frames: int) -> np.ndarray:
    """``(n_frames, 3)`` at each primary frame, the mean of ``values`` ``(M, 3)`` (a take's) over
    the take frames a path ``ref_frames``, ``take_frames`` ``(P,)`` matches to it (NaN where none)."""
    total = np.zeros((n_frames, 3))
    np.add.at(total, ref_frames, values[take_frames])
    counts = np.bincount(ref_frames, minlength=n_frames)[:, None]
    return np.divide(total, counts, out=np.full((n_frames, 3), np.nan), where=counts > 0)


def better_side(
    primary: BodyFeatures, other: BodyFeatures, stacked: Callable[[BodyFeatures], np.ndarray]
) -> tuple[BodyFeatures, bool]:
    """``other`` as recorded or mirrored, whichever the alignment to ``primary`` over
    ``stacked(features)`` matches at the lower cost per matched pair, and whether mirrored."""
    costs = []
    for candidate in (other, other.mirrored()):
        path = align(stacked(primary), stacked(candidate), primary.fps)
        costs.append(path.cost / len(path.reference))
    mirrored = costs[1] < costs[0]
    return (other.mirrored() if mirrored else other), mirrored


def _without_each(values: np.ndarray, unit: bool) -> np.ndarray:
    """``(R, N, 3)``: for each of the ``R`` takes' ``values`` ``(R, N, 3)``, the mean of the
    others (a unit direction if ``unit``; the take's own where the others' mean vanishes)."""
    others = (values.sum(axis=0, keepdims=True) - values) / (len(values) - 1)
    if not unit:
        return others
    length = np.linalg.norm(others, axis=2, keepdims=True)
    return np.where(length > 1e-9, others / np.where(length > 0, length, 1.0), values)


def _angle_deg(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """Degrees between unit vectors along the last axis (``(..., 3)``, broadcast), as
    ``atan2(|a x b|, a . b)``: exact near 0, where ``arccos`` is not."""
    sine = np.linalg.norm(np.cross(first, second), axis=-1)
    return np.degrees(np.arctan2(sine, np.sum(first * second, axis=-1)))
