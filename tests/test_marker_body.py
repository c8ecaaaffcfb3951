"""The body derived from markers (``motionscope.markers``): joint centres, directions, gaps,
marker sets, and every recording of the data folder."""

from __future__ import annotations

import json
import os
from dataclasses import replace

import numpy as np
import pytest

import motionscope
from motionscope import errors
from motionscope.assemble import assemble
from motionscope.comparison.run import compare
from motionscope.errors import MissingFramesError, MotionFormatError, OptionError
from motionscope.features import directions
from motionscope.features.table import feature_table
from motionscope.io.marker_table import LAYOUTS
from motionscope.io.markers import read_markers
from motionscope.keyframes import METHODS, extract_keyframes
from motionscope.markers.body import motion_from_markers
from motionscope.markers.centres import ACROMION_DROP, joint_centres
from motionscope.markers.gaps import MAX_GAP_S, fill_gaps
from motionscope.markers.recording import MarkerRecording
from motionscope.markers.sets import (
    ANKLE_SHARE,
    ELBOW_SHARE,
    HEAD_IN_THORAX,
    KNEE_SHARE,
    UnknownMarkerSet,
    base_label,
    recognise,
)
from motionscope.motion import Decided
from motionscope.raw import RawMotion
from motionscope.roles import REQUIRED_ROLES
from motionscope.summary import motion_info
from tests.command import motionscope as run_cli

CMU_BVH = "bvh/cmu/01_01.bvh"
FRAMES = 600
PLUG_IN_GAIT = LAYOUTS["plug-in-gait"]
"""UI-PRMD's layout (its README): the order of its 39 markers, mm, Z up, 100 Hz."""


def read_prmd(path: os.PathLike[str]) -> MarkerRecording:
    return read_markers(path, layout=PLUG_IN_GAIT)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``(F,)`` angles between ``(F, 3)`` vectors, degrees (arctan2: exact near zero)."""
    return np.degrees(np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.einsum("fa,fa->f", a, b)))


def _square(bone: np.ndarray, hint: np.ndarray) -> np.ndarray:
    """``(F, 3)`` unit vectors square to ``bone``, from ``hint``."""
    return _unit(np.cross(bone, hint))


def joints_of(motion: motionscope.Motion) -> dict[str, np.ndarray]:
    """Role -> ``(F, 3)`` position (m) of a CMU skeleton; the back (thorax centre) is its
    ``Spine`` joint, as its ``back`` role (``Spine1``) lies on the neck."""
    return {role: motion.position(role) for role in motion.roles} | {"back": motion.positions[:, motion.skeleton.index("Spine")]}


def plug_in_gait_from(motion: motionscope.Motion) -> MarkerRecording:
    """Plug-in Gait markers placed around a skeleton's joints (``joints_of``) so that every
    construction of the set gives that joint back exactly: pairs and quadruples centred on
    their joint, lateral markers square to their bone at the set's medial distance, acromions
    above the shoulders by Rab's share, the pelvis placed so Harrington's regression gives
    its hips."""
    p = {role: position * 1000 for role, position in joints_of(motion).items()}  # mm, Z up
    mm = 1.0
    left_hip, right_hip = p["left_hip"], p["right_hip"]
    left = _unit(left_hip - right_hip)
    up = p["back"] - p["waist"]
    up = _unit(up - np.einsum("fa,fa->f", up, left)[:, None] * left)
    front = np.cross(left, up)
    frame = np.stack([left, up, front], axis=-1)
    pw = (np.linalg.norm(left_hip - right_hip, axis=-1)[0] / 2 / mm - 7.3) / 0.33
    pd = 0.8 * pw
    asis = (left_hip + right_hip) / 2 - frame @ np.array([0.0, -0.30 * pw - 10.9, -0.24 * pd - 9.9])
    markers = {
        "LASI": asis + left * pw / 2, "RASI": asis - left * pw / 2,
        "LPSI": asis + left * pw / 2 - front * pd, "RPSI": asis - left * pw / 2 - front * pd,
    }
    head, neck, back = p["head"], p["neck"], p["back"]
    markers |= {
        "LFHD": head + 80 * left + 90 * front, "RFHD": head - 80 * left + 90 * front,
        "LBHD": head + 80 * left - 90 * front, "RBHD": head - 80 * left - 90 * front,
        "C7": neck - 60 * front, "CLAV": neck + 60 * front,
        "T10": 2 * back - neck - 90 * front, "STRN": 2 * back - neck + 90 * front,
    }
    thorax_up = _unit(neck - back)
    span = np.linalg.norm(p["left_shoulder"] - p["right_shoulder"], axis=-1, keepdims=True)
    for side, s in (("left", "L"), ("right", "R")):
        markers[f"{s}SHO"] = p[f"{side}_shoulder"] + ACROMION_DROP * span * thorax_up
        for joint, proximal, lateral, above, share in (
            ("elbow", "shoulder", "ELB", "UPA", ELBOW_SHARE), ("knee", "hip", "KNE", "THI", KNEE_SHARE),
            ("ankle", "knee", "ANK", "TIB", ANKLE_SHARE),
        ):
            bone = p[f"{side}_{proximal}"] - p[f"{side}_{joint}"]
            outside = p[f"{side}_{joint}"] + share * pw * _square(bone, front)
            markers[f"{s}{lateral}"] = outside
            markers[f"{s}{above}"] = outside + 0.5 * bone
        across = 25 * _square(p[f"{side}_hand_tip"] - p[f"{side}_wrist"], up)
        markers |= {f"{s}WRA": p[f"{side}_wrist"] + across, f"{s}WRB": p[f"{side}_wrist"] - across,
                    f"{s}FIN": p[f"{side}_hand_tip"], f"{s}TOE": p[f"{side}_toe"]}
    labels = tuple(markers)
    return MarkerRecording(
        labels=tuple(f"Subject:{label}" for label in labels),
        positions=np.stack([markers[label] for label in labels], axis=1),
        fps=Decided(motion.fps, "read"), path="synthetic.c3d", format="c3d",
        units=Decided("mm", "read"), metres_per_unit=0.001, up_axis=Decided("+Z", "read"),
    )


@pytest.fixture(scope="module")
def cmu(data_dir) -> motionscope.Motion:
    return motionscope.load(data_dir / CMU_BVH).segment(0, FRAMES)


JOINTS = [r for r in REQUIRED_ROLES if r != "waist"] + [f"{s}_{p}" for s in ("left", "right") for p in ("hand_tip", "toe")]


MEDIAL = 'extends = "plug-in-gait"\n[joints]\n' + "".join(
    f'{side}_{joint} = {{ lateral = "{s}{lateral}", above = "{s}{above}" }}\n'
    for side, s in (("left", "L"), ("right", "R"))
    for joint, lateral, above in (("elbow", "ELB", "UPA"), ("knee", "KNE", "THI"), ("ankle", "ANK", "TIB"))
)
"""Plug-in Gait with the elbow, knee and ankle markers moved medially (``Medial``)."""


@pytest.fixture(scope="module")
def medial_set(tmp_path_factory):
    path = tmp_path_factory.mktemp("sets") / "medial.toml"
    path.write_text(MEDIAL)
    return path


def test_markers_placed_on_a_known_skeleton_give_back_its_joint_centres_and_directions(cmu, medial_set):
    """Exact placement: every joint centre within 1e-6 m (measured: 1e-15 m), hand
    directions and the body front within 1e-6 degrees of the skeleton's own."""
    motion = motion_from_markers(plug_in_gait_from(cmu), markers=medial_set)
    assert motion.source.markers.marker_set == Decided("medial", "given", "from medial.toml")
    truth = joints_of(cmu)
    for role in JOINTS:
        error = np.linalg.norm(motion.position(role) - truth[role], axis=-1).max()
        assert error < 1e-6, (role, error)
    for side in ("left", "right"):
        truth = _unit(cmu.position(f"{side}_hand_tip") - cmu.position(f"{side}_wrist"))
        assert _angle_deg(directions.hand_direction(motion, side), truth).max() < 1e-6
    assert _angle_deg(directions.body_front(motion), directions.body_front(cmu, "hips")).max() < 1e-6


def test_the_built_in_set_takes_the_lateral_markers_as_the_elbows_knees_and_ankles(cmu):
    recording = plug_in_gait_from(cmu)
    motion = motion_from_markers(recording)
    assert motion.source.markers.marker_set.value == "plug-in-gait"
    for role, marker in (("left_knee", "LKNE"), ("right_ankle", "RANK"), ("left_elbow", "LELB")):
        np.testing.assert_allclose(motion.position(role), recording.positions[:, recording.labels.index(f"Subject:{marker}")] / 1000)


def test_forward_kinematics_of_the_derived_skeleton_is_the_joint_centres_and_survives_bvh(cmu, tmp_path):
    motion = motion_from_markers(plug_in_gait_from(cmu))
    assert all(len(c) == 6 for c, end in zip(motion.skeleton.channels, motion.skeleton.end_sites) if not end)
    written = motionscope.save(motion, tmp_path / "centres.bvh")
    again = motionscope.load(written)
    assert np.abs(again.positions - motion.positions).max() < 1e-9
    assert again.roles.as_dict() == motion.roles.as_dict()
    assert abs(again.height_m - motion.height_m) < 1e-9


def test_noisy_markers_move_the_joint_centres_by_about_the_noise(cmu, medial_set):
    """1 mm of marker noise (seeded): measured over all joints and frames, 95th percentile
    4.7 mm, largest 12.4 mm; per joint the means 1.4-2.9 mm (95th percentile), the medial
    offsets (elbows, knees, ankles) 5.9-7.2 mm: a lateral line 1 mm off turns the offset."""
    clean = plug_in_gait_from(cmu)
    noise = np.random.default_rng(7).normal(0.0, 1.0, clean.positions.shape)
    motion = motion_from_markers(replace(clean, positions=clean.positions + noise), markers=medial_set)
    truth = joints_of(cmu)
    errors = np.concatenate([np.linalg.norm(motion.position(r) - truth[r], axis=-1) for r in JOINTS])
    assert np.percentile(errors, 95) < 0.006
    assert errors.max() < 0.015


RECORDINGS = [
    ("c3d/numediart/85_02.c3d", read_markers, "plug-in-gait-cmu"),
    ("c3d/numediart/135_02.c3d", read_markers, "plug-in-gait-cmu"),
    ("c3d/numediart/HDM_bd_05-01_01_120.c3d", read_markers, "plug-in-gait-cmu"),
    ("c3d/numediart/HDM_mm_01-02_03_120.c3d", read_markers, "plug-in-gait-cmu"),
    ("c3d/ezc3d/Qualisys.c3d", read_markers, "qualisys-isb"),
    ("tsv/qualisys/man_heaven_six.tsv", read_markers, "jyvaskyla"),
    ("ui-prmd/vicon/correct/m01_s01_e01_positions.txt.gz", read_prmd, "plug-in-gait"),
    ("ui-prmd/vicon/incorrect/m07_s03_e01_positions_inc.txt.gz", read_prmd, "plug-in-gait"),
    ("ui-prmd/vicon/correct/m10_s05_e03_positions.txt.gz", read_prmd, "plug-in-gait"),
    ("ui-prmd/vicon/correct/m02_s05_e01_positions.txt.gz", read_prmd, "plug-in-gait"),  # STRN never present
    ("trc/opensim/subject01_walk1.trc", read_markers, "opensim-gait"),
    ("trc/opensim/subject02_running.trc", read_markers, "opensim-gait"),  # L.Bicep at 0 0 0 throughout
    ("trc/opensim/subject01_static.trc", read_markers, "opensim-gait-static"),
    ("trc/opensim/motion_capture_walk.trc", read_markers, "opensim-walk"),
]
OPENSIM = [r[0] for r in RECORDINGS if r[0].startswith("trc/opensim/")]


@pytest.mark.parametrize(("name", "read", "marker_set"), RECORDINGS, ids=[r[0].split("/")[-1] for r in RECORDINGS])
def test_every_marker_recording_gives_a_body_with_roles_height_and_only_reported_gaps(data_dir, name, read, marker_set):
    recording = read(data_dir / name)
    motion = motion_from_markers(recording)
    assert motion.source.markers.marker_set == Decided(marker_set, "inferred", motion.source.markers.marker_set.note)
    assert set(REQUIRED_ROLES) <= set(motion.roles)
    assert 1.4 <= motion.height_m <= 2.1
    assert motion.source.up_axis.value == ("+Y" if name.endswith(".trc") else "+Z")  # TRC: OpenSim's Y up
    assert np.nanmedian(motion.position("head")[:, 2] - motion.position("left_ankle")[:, 2]) > motion.height_m / 2  # Z up
    reported = np.zeros(motion.n_frames, dtype=bool)
    for _, first, last in motion.source.markers.missing:
        reported[first : last + 1] = True
    assert not (motion.missing_frames & ~reported).any()
    assert not motion.missing_frames.all()


@pytest.mark.parametrize("name", OPENSIM, ids=[n.split("/")[-1] for n in OPENSIM])
def test_the_opensim_takes_keep_their_bone_lengths(data_dir, name):
    """Each limb bone's length over the take (std / mean, per side): measured at most 5.3 %
    (subject02_running's shank, whose knee is the midpoint of two soft-tissue cluster markers);
    the static trial's, under 0.5 %. A body from mislabelled or wrongly combined markers
    (a knee from the other leg, an ankle from the toes) changes its lengths far more."""
    motion = motionscope.load(data_dir / name)
    limit = 0.5 if "static" in name else 6.0
    for upper, lower in (("hip", "knee"), ("knee", "ankle"), ("ankle", "toe"), ("shoulder", "elbow"), ("elbow", "wrist")):
        for side in ("left", "right"):
            length = np.linalg.norm(motion.position(f"{side}_{upper}") - motion.position(f"{side}_{lower}"), axis=-1)
            assert 100 * length.std() / length.mean() < limit, (side, upper, lower)


@pytest.mark.parametrize("name", [n for n in OPENSIM if "subject" in n], ids=lambda n: n.split("/")[-1])
def test_a_head_placed_in_the_thorax_lies_near_the_head_markers_of_the_takes_that_have_them(data_dir, name):
    """opensim-walk has no head marker: its head is ``HEAD_IN_THORAX`` from the neck. On the
    gait takes, which have head markers, it lies 48-66 mm (median) from their head; a head on
    the thorax's line lay 15-20 cm off."""
    recording = read_markers(data_dir / name)
    chosen = recognise(recording.labels)
    column = {base_label(label).casefold(): k for k, label in enumerate(recording.labels)}

    def trajectory(marker: str) -> np.ndarray:
        return recording.positions[:, column[marker.casefold()]]

    measured, _, _ = joint_centres(chosen, trajectory, 0.001)
    placed, _, _ = joint_centres(replace(chosen, joints=dict(chosen.joints) | {"head": HEAD_IN_THORAX}), trajectory, 0.001)
    assert np.median(np.linalg.norm(placed["head"] - measured["head"], axis=-1)) < 70  # mm
    walk = motionscope.load(data_dir / "trc/opensim/motion_capture_walk.trc").source.markers.notes
    placed_note = "head: no marker of it, placed in the thorax's frame from the neck, 0.6 up and 0.6 to the front"
    assert placed_note + " of the back-to-neck length" in walk


def test_the_shoulder_study_without_legs_is_refused_saying_what_it_lacks(data_dir):
    """Vicon.c3d (ezc3d's sample) holds one arm, the thorax, the pelvis and a box: no marker
    set finds a body in it, and the error says how little of the nearest set it has."""
    with pytest.raises(UnknownMarkerSet) as raised:
        motionscope.load(data_dir / "c3d/ezc3d/Vicon.c3d")
    assert "the 51 marker labels (boite: 8, Daphnee: 43) are no marker set" in str(raised.value)
    assert "nearest: 'plug-in-gait', which finds 1 of its 24 required markers (T10)" in str(raised.value)
    assert {"pelvis", "left_knee", "right_knee", "left_ankle", "right_ankle", "head"} <= set(raised.value.missing)


def test_a_pelvis_marker_lost_at_the_start_is_rebuilt_from_the_other_three(data_dir):
    """UI-PRMD writes a lost marker as (0, 0, 0): m07_s03_e01_inc's RASI for frames 0-21,
    rebuilt from LASI, LPSI and RPSI (the pelvis is rigid)."""
    motion = motion_from_markers(read_prmd(data_dir / RECORDINGS[7][0]))
    info = motion.source.markers
    assert ("RASI", 0, 21) in info.filled and not info.missing and not motion.missing_frames.any()
    assert "RASI: 22 frames rebuilt from its rigid group" in info.notes
    facts = motion_info(motion)["markers"]
    assert facts["coverage_percent"]["RASI"] == pytest.approx(100 * (295 - 22) / 295)


def test_two_pelvis_markers_lost_at_the_start_leave_the_body_missing_there_and_say_so(data_dir):
    """m10_s03_e01 lacks LASI and RASI in frames 0-9: two of four cannot place the pelvis."""
    motion = motion_from_markers(read_prmd(data_dir / "ui-prmd/vicon/correct/m10_s03_e01_positions.txt.gz"))
    assert motion.source.markers.missing == (("LASI", 0, 9), ("RASI", 0, 9))
    assert np.flatnonzero(motion.missing_frames).tolist() == list(range(10))
    assert np.isnan(motion.position("waist")[:10]).all() and np.isfinite(motion.positions[10:]).all()
    assert {"marker": "LASI", "first": 0, "last": 9} in motion_info(motion)["markers"]["missing"]


@pytest.mark.parametrize(("group", "markers", "median_mm"), [
    ("pelvis", ("LFWT", "RFWT", "LBWT", "RBWT"), 16), ("head", ("LFHD", "RFHD", "LBHD", "RBHD"), 4),
])
def test_a_marker_rebuilt_from_its_rigid_group_lies_near_where_it_was(walk, group, markers, median_mm):
    """300 frames (2.5 s) of a CMU walk removed and rebuilt; measured median error: pelvis
    7-15 mm (the waist markers ride on soft tissue), head 2-3 mm."""
    columns = [walk.labels.index(f"Male:{m}") for m in markers]
    for column in columns:
        holed = walk.positions.copy()
        holed[100:400, column] = np.nan
        rebuilt = fill_gaps(walk.labels, holed, walk.fps.value, [columns]).positions
        error = np.linalg.norm(rebuilt[100:400, column] - walk.positions[100:400, column], axis=-1)
        assert np.median(error) < median_mm, (group, walk.labels[column])  # the file is in mm


@pytest.fixture(scope="module")
def walk(data_dir) -> MarkerRecording:
    return read_markers(data_dir / "c3d/numediart/85_02.c3d")


def _with_gap(recording: MarkerRecording, marker: str, first: int, last: int) -> MarkerRecording:
    positions = recording.positions.copy()
    positions[first : last + 1, recording.labels.index(marker)] = np.nan
    return replace(recording, positions=positions)


def test_a_short_gap_is_filled_and_a_long_one_left_missing_and_reported(walk):
    whole = motion_from_markers(walk)
    short = int(MAX_GAP_S * walk.fps.value)  # 12 frames at 120 fps: the longest filled
    holed = _with_gap(_with_gap(walk, "Male:LKNE", 100, 100 + short - 1), "Male:LWRA", 300, 359)
    motion = motion_from_markers(holed)
    info = motion.source.markers
    assert info.filled == (("Male:LKNE", 100, 100 + short - 1),)
    assert info.missing == (("Male:LWRA", 300, 359),)
    knee = np.linalg.norm(motion.position("left_knee") - whole.position("left_knee"), axis=-1)
    assert np.isfinite(knee).all() and knee.max() < 0.02  # interpolated over 0.1 s of a walk: 5.6 mm (2-42 mm elsewhere)
    assert np.flatnonzero(motion.missing_frames).tolist() == list(range(300, 360))
    left, right = directions.hand_direction(motion, "left"), directions.hand_direction(motion, "right")
    assert np.isnan(left[300:360]).all() and np.isfinite(np.delete(left, range(300, 360), axis=0)).all()
    assert np.isfinite(right).all()
    assert np.isfinite(motion.position("left_elbow")).all()
    names, table = feature_table(motion)  # NaN in the missing frames (and a speed's next frame), nowhere else
    left = [k for k, name in enumerate(names) if "left_forearm" in name or name.startswith(("hand_dir_left", "back_to_hand_left"))]
    assert np.isnan(table[300:360][:, left]).all()
    assert np.isfinite(np.delete(table, range(300, 361), axis=0)).all()
    assert np.isfinite(table[:, [k for k, name in enumerate(names) if "right" in name]]).all()
    for method in METHODS:  # keyframes are found around the missing frames, as in the stretches on their own
        found = extract_keyframes(motion, method)
        alone = [extract_keyframes(motion.segment(a, b), method).frames + a for a, b in ((0, 300), (360, 810))]
        assert np.array_equal(found.frames, np.concatenate(alone)) and not ((found.frames >= 300) & (found.frames < 360)).any()
        assert found.notes[0] == ("frames 300-359 missing (markers lost too long to fill): "
                                  "keyframes found in frames 0-299, 360-809 on their own")
    assert len(extract_keyframes(motion, "simplify", count=20).frames) == 20  # shared by length: 8 + 12
    with pytest.raises(MissingFramesError, match=r"writing BVH"):
        motionscope.save(motion, "never-written.bvh")


def test_compare_skips_frames_left_missing_and_says_so(walk):
    whole = motion_from_markers(walk)
    holed = motion_from_markers(_with_gap(walk, "Male:LWRA", 300, 359))  # 0.5 s in the middle of the walk
    for reference, take, who in ((whole, holed, "take"), (holed, whole, "reference"), ([whole, holed], whole, "reference 2")):
        result = compare(reference, take)
        assert result.score >= 98 and not result.findings, (who, result.score, result.findings)
        assert result.skipped == {who: [(300, 359)]}
        assert result.as_dict()["skipped"] == {who: [[300, 359]]}
        if who != "reference 2":  # the primary reference (complete) gives the timeline there
            side = result.alignment.take if who == "take" else result.alignment.reference
            assert not np.isin(side, np.arange(300, 360)).any()  # no pair holds a missing frame
            assert side.max() == 809  # the take's own frames after the gap, not shifted by it
            assert [match.take_frame for match in result.keyframes] == [match.reference_frame for match in result.keyframes]
    short = motion_from_markers(_with_gap(walk, "Male:LWRA", 0, 690))  # 119 frames left: 0.98 s
    assert short.missing_frames.sum() > 0
    with pytest.raises(MotionFormatError, match=r"the take lasts 0\.\d\d s .* of complete frames \(frames 0-"):
        compare(whole, short)


def test_the_compare_command_says_what_it_skipped_in_a_real_take_with_frames_left_missing(data_dir):
    folder = data_dir / "ui-prmd/vicon/correct"
    take = folder / "m01_s05_e01_positions.txt.gz"  # UI-PRMD: its first frames have a marker lost (docs/markers.md, Gaps)
    reading = ("--markers", "plug-in-gait", "--fps", "100", "--units", "mm")
    runs = [list(run) for run in errors.frame_ranges(np.flatnonzero(motionscope.load(take, markers="plug-in-gait", fps=100,
                                                                                      units="mm").missing_frames))]
    assert runs and runs[0][0] == 0
    text = run_cli("compare", folder / "m01_s01_e01_positions.txt.gz", take, *reading)
    assert text.returncode == 0, text.stderr
    assert ("skipped, frames left missing (markers lost too long to fill; motionscope info lists the gaps): "
            f"take frames {runs[0][0]}-") in text.stdout
    result = json.loads(run_cli("compare", folder / "m01_s01_e01_positions.txt.gz", take, *reading, "--json").stdout)
    assert result["skipped"] == {"take": runs}
    assert all(not any(a <= f["frame"] <= b for a, b in runs) for f in result["findings"] if f["quantity"] == "direction")


def test_a_gap_one_frame_longer_than_allowed_is_left_missing(walk):
    too_long = int(MAX_GAP_S * walk.fps.value) + 1
    motion = motion_from_markers(_with_gap(walk, "Male:LKNE", 100, 100 + too_long - 1))
    assert motion.source.markers.missing == (("Male:LKNE", 100, 100 + too_long - 1),)
    assert motion.missing_frames.sum() == too_long


def test_nan_is_refused_where_the_reader_does_not_say_markers_are_missing(tmp_path, walk):
    path = tmp_path / "nan.bvh"
    path.write_text("HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
                    "End Site\n{\nOFFSET 0 1 0\n}\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n0 0 0\nnan 0 0\n")
    with pytest.raises(MotionFormatError, match=r"nan.bvh frame 1: Zrotation of joint 'A' is nan: expected a finite number"):
        motionscope.load(path)
    motion = motion_from_markers(_with_gap(walk, "Male:LWRA", 300, 359))
    raw = RawMotion(motion.skeleton, motion.channel_values.copy(), motion.source.fps, "walk.c3d", "c3d markers",
                    missing=np.zeros((motion.n_frames, motion.skeleton.n_joints), dtype=bool))
    with pytest.raises(MotionFormatError, match=r"walk.c3d frame 300: Zrotation of joint 'LeftElbow' is nan"):
        assemble(raw)
    raw.channel_values[5, 0] = np.inf  # a missing joint's channel may be NaN, never infinite
    with pytest.raises(MotionFormatError, match=r"walk.c3d frame 5: Xposition of joint 'Hips' is inf"):
        assemble(replace(raw, missing=np.ones_like(raw.missing)))


def test_unknown_labels_name_the_joints_and_markers_they_lack_and_a_toml_maps_them(walk, tmp_path):
    renamed = tuple(label.replace("LKNE", "KNEE_L").replace("RKNE", "KNEE_R") for label in walk.labels)
    recording = replace(walk, labels=renamed)
    with pytest.raises(UnknownMarkerSet) as raised:
        motion_from_markers(recording)
    assert raised.value.missing == {"left_knee": ("LKNE",), "right_knee": ("RKNE",)}
    assert "nearest: 'plug-in-gait-cmu', which finds 22 of its 24 required markers:" in str(raised.value)
    assert "the 41 marker labels (Male: 41)" in str(raised.value) and "--markers FILE.toml" in str(raised.value)
    mapping = tmp_path / "lab.toml"
    mapping.write_text('name = "our lab"\nextends = "plug-in-gait-cmu"\n[joints]\n'
                       'left_knee = "KNEE_L"\nright_knee = ["KNEE_R"]\n')
    mapped = motion_from_markers(recording, markers=mapping)
    assert mapped.source.markers.marker_set.value == "our lab" and mapped.source.markers.marker_set.how == "given"
    assert np.abs(mapped.positions - motion_from_markers(walk).positions).max() < 1e-12


def test_a_given_marker_set_the_labels_do_not_fit_says_what_is_missing(walk):
    lacking = r"lack markers of the marker set 'plug-in-gait': could not find pelvis \(needs LASI, RASI, LPSI, RPSI\)"
    with pytest.raises(UnknownMarkerSet, match=lacking):
        motion_from_markers(walk, markers="plug-in-gait")
    with pytest.raises(OptionError, match="marker set 'vicon-gait' is neither one of plug-in-gait"):
        motion_from_markers(walk, markers="vicon-gait")


def test_a_body_from_markers_compares_with_itself_at_100_and_has_its_features(data_dir):
    motion = motion_from_markers(read_prmd(data_dir / "ui-prmd/vicon/correct/m07_s01_e01_positions.txt.gz"))
    assert compare(motion, motion).score == pytest.approx(100.0)
    raised = directions.hand_direction(motion, "right")[:, 2]  # m07 raises the right arm sideways
    assert raised.min() < -0.9 and raised.max() > 0.8
    assert np.abs(directions.hand_direction(motion, "left")[:, 2] + 0.92).max() < 0.05  # the left hangs
    front = directions.body_front(motion)
    assert _angle_deg(front, np.broadcast_to(front.mean(axis=0), front.shape)).max() < 10  # standing in place


def test_info_shows_the_marker_set_coverage_and_how_the_hands_were_made(data_dir, capsys):
    motion = motion_from_markers(read_markers(data_dir / "tsv/qualisys/man_heaven_six.tsv"))
    facts = motion_info(motion)
    assert facts["format"] == "qualisys tsv markers"
    assert facts["markers"]["marker_set"]["value"] == "jyvaskyla"
    assert set(facts["markers"]["coverage_percent"]) == set(motion.source.markers.labels)
    assert any("forearm" in note and "no hand marker" in note for note in facts["markers"]["notes"])
    from motionscope.cli import print_info

    print_info(facts)
    text = capsys.readouterr().out
    assert "marker set: jyvaskyla (inferred" in text and "Head-FL" in text and "%" in text
