"""A view computes the pose speed, the body front and its heading once (``Motion.derived``), and its page is
what it was when each was computed wherever it was asked for: the robust keyframes' pose speed
is the payload's timeline, the heading's body front is the arrow's. Real takes: a Bandai BVH,
an HDM05 AMC, a UI-PRMD body from markers whose thorax is lost in frames 0-16 (keyframes per
stretch, the payload over the whole take) and a comparison of two UI-PRMD takes."""

from __future__ import annotations

import base64

import numpy as np
import pytest

import motionscope
from motionscope.comparison.run import compare
from motionscope.features import angles, directions, facing
from motionscope.features.angles import POSE_SMOOTHING, bone_angle_rates, pose_speed
from motionscope.features.directions import body_front
from motionscope.features.facing import facing_heading
from motionscope.io.jsontext import json_text
from motionscope.keyframes import extract_keyframes
from motionscope.motion import Motion
from motionscope.viewer import viewer_payload
from motionscope.viewer.comparison import comparison_payload
from motionscope.viewer.payload import packed, packed_units

PRMD = {"markers": "plug-in-gait", "fps": 100.0, "units": "mm"}
TAKES = [
    ("bvh/bandai-1/dataset-1_bow_active_001.bvh", {}),
    ("asf_amc/hdm05/HDM_bd_depositFloorR_001_120.amc", {}),
    ("ui-prmd/vicon/correct/m01_s05_e01_positions.txt.gz", PRMD),
]


def computed_every_time(monkeypatch) -> None:
    """The old way: nothing kept, every quantity computed where it is asked for."""
    monkeypatch.setattr(Motion, "derived", lambda self, key, compute: compute())


def view(path, options: dict, max_frames: int | None = None) -> tuple[str, str]:
    """``motionscope view``'s keyframes and payload of a freshly loaded take, as JSON text."""
    motion = motionscope.load(path, **options)
    keyframes = extract_keyframes(motion, "robust")
    return json_text(keyframes.as_dict()), json_text(viewer_payload(motion, keyframes, max_frames=max_frames))


@pytest.mark.parametrize(("name", "options"), TAKES)
@pytest.mark.parametrize("max_frames", [None, 40])
def test_the_page_and_keyframes_are_those_of_computing_everything_anew(data_dir, monkeypatch, name, options, max_frames):
    shared = view(data_dir / name, options, max_frames)
    computed_every_time(monkeypatch)
    assert view(data_dir / name, options, max_frames) == shared  # byte for byte


def test_the_comparison_page_is_that_of_computing_everything_anew(data_dir, monkeypatch):
    takes = [data_dir / f"ui-prmd/vicon/correct/m01_s01_e0{n}_positions.txt.gz" for n in (1, 2)]

    def page() -> str:
        return json_text(comparison_payload(compare(*(motionscope.load(take, **PRMD) for take in takes))))

    shared = page()
    computed_every_time(monkeypatch)
    assert page() == shared


def decoded(entry: dict) -> np.ndarray:
    return np.frombuffer(base64.b64decode(entry["data"]), dtype="<f4" if entry["dtype"] == "float32" else "<i2")


@pytest.mark.parametrize(("name", "options"), TAKES[:2])
def test_the_payload_holds_the_pose_speed_and_front_of_a_fresh_motion(data_dir, name, options):
    motion = motionscope.load(data_dir / name, **options)
    payload = viewer_payload(motion, extract_keyframes(motion, "robust"))
    fresh = motionscope.load(data_dir / name, **options)
    speed = bone_angle_rates(fresh, None, POSE_SMOOTHING).pose_speed_deg_s  # not through the memo
    front = directions._body_front(fresh, "waist")
    heading = np.unwrap(np.arctan2(front[:, 1], front[:, 0]))
    assert np.array_equal(pose_speed(motion), speed) and np.array_equal(body_front(motion), front)  # kept: float64, every bit
    assert np.array_equal(decoded(payload["pose_speed_deg_s"]), speed.astype("<f4"))
    assert payload["directions"]["front"] == packed_units(front)
    assert payload["heading_rad"] == packed(heading, "float32")
    assert np.ptp(speed) > 10 and np.ptp(heading) > 0  # the take moves: the comparisons say something


def test_a_view_computes_the_pose_speed_the_body_front_and_its_heading_once(data_dir, monkeypatch):
    calls = {"rates": 0, "front": 0, "heading": 0}
    rates, front, heading = angles.bone_angle_rates, directions._body_front, facing._facing_yaw

    def counted_rates(*args, **kwargs):
        calls["rates"] += 1
        return rates(*args, **kwargs)

    def counted_front(*args, **kwargs):
        calls["front"] += 1
        return front(*args, **kwargs)

    monkeypatch.setattr(angles, "bone_angle_rates", counted_rates)
    def counted_heading(*args, **kwargs):
        calls["heading"] += 1
        return heading(*args, **kwargs)

    monkeypatch.setattr(directions, "_body_front", counted_front)
    monkeypatch.setattr(facing, "_facing_yaw", counted_heading)
    view(data_dir / TAKES[0][0], {})
    # before: rates 2 (keyframes, timeline), front 3 (frontal plane, heading, arrow), heading 2 (frontal plane, payload)
    assert calls == {"rates": 1, "front": 1, "heading": 1}


def test_what_is_kept_is_read_only_and_not_shared_with_motions_made_from_it(data_dir):
    motion = motionscope.load(data_dir / TAKES[0][0])
    front, speed = body_front(motion), pose_speed(motion)
    assert body_front(motion) is front and pose_speed(motion) is speed
    assert not front.flags.writeable and not speed.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        front[0] = 0.0
    part = motion.segment(10, 60)
    assert body_front(part) is not front and np.array_equal(body_front(part), front[10:60])
    assert np.array_equal(facing_heading(part), np.unwrap(np.arctan2(front[10:60, 1], front[10:60, 0])))
    assert len(pose_speed(part)) == 50
