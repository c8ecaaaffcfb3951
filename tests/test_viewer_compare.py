"""The comparison page (``compare --html``, ``motionscope.view.write_comparison``) in headless
Chromium (the ``browser`` and ``page_for`` fixtures of ``conftest.py``): a Bandai take against a
copy of it with the left forearm 30 deg lower around 4 s and replayed slower then faster, so the
alignment and the findings are known; and two HDM05 actors' kicks, a real pair.

What a test relies on is the page's contract: ``window.motionscope`` (``ready``, ``frame`` and
``referenceFrame``, ``frames``, ``referenceFrames``, ``takeFrameAt``, ``referenceFrameAt``,
``playing``, ``speed``, ``inStep``, ``overlay``, ``loop``, ``seek``, ``seekReference``, ``play``,
``pause``, ``findings``, ``showFinding``, ``score``), the canvases ``#reference-figure``,
``#take-figure``, ``#heat``, ``#timeline-canvas``, the buttons ``#findings button.finding``,
the table ``#parts`` and the texts ``#take-name``, ``#reference-name``.
"""

from __future__ import annotations

import base64
import json
import re
import shutil
import zlib
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest

import motionscope
from motionscope.features.facing import face_front
from motionscope.features.symmetry import frontal_plane
from motionscope.injected import retimed
from motionscope.view import write_comparison
from motionscope.viewer import page
from motionscope.viewer.payload import packed_positions
from tests.command import motionscope as run_cli
from tests.command import one_line_error
from tests.test_compare import RAISE, with_bone_lowered
from tests.test_compare_figure import KICKS
from tests.test_viewer import CANVAS_STATS, HOSTILE_FILE, HOSTILE_JOINT, assert_clean, assert_drawn, payload_of, unpacked
from tests.test_viewer import test_the_page_declares_a_content_security_policy_without_network_sources as check_policy
from tests.test_viewer import test_the_page_fetches_nothing_from_the_network as check_fetches_nothing

KEYFRAME_SLACK = 3
"""Frames between the learner's frame shown with an instructor's keyframe (the middle of those
matched with it) and the one compare reports (``KeyframeMatch.take_frame``, one of them) where
the path is vertical there: at 30 fps, 0.1 s."""
FIGURES = ("#reference-figure", "#take-figure", "#heat", "#timeline-canvas")


def paired(comparison) -> tuple[dict[int, set[int]], dict[int, set[int]]]:
    """From the alignment computed in Python: reference frame -> the take's own frames matched
    with it, and take frame -> the reference frames matched with it."""
    path = comparison.alignment
    own = np.rint(path.take / comparison.reference_fps * comparison.take_fps).astype(int)
    takes_of, references_of = defaultdict(set), defaultdict(set)
    for r, t in zip(path.reference.tolist(), own.tolist()):
        takes_of[r].add(t)
        references_of[t].add(r)
    return takes_of, references_of


@pytest.fixture(scope="module")
def lowered(data_dir: Path):
    """The comparison of the Bandai take with its changed copy: the forearm lowered, the first
    3 s taking 2 s of the reference's movement (late), the next 3 s taking 4 s (catching up)."""
    original, changed = with_bone_lowered(data_dir / RAISE, "left_elbow", "left_wrist", 30.0, 4.0)
    take = retimed(changed, [0.0, 3.0, 6.0], [0.0, 2.0, 6.0])
    return motionscope.compare(original, take)


@pytest.fixture(scope="module")
def lowered_html(lowered, tmp_path_factory) -> Path:
    return write_comparison(lowered, tmp_path_factory.mktemp("compare") / "lowered.html")


@pytest.fixture
def lowered_page(page_for, lowered_html):
    return page_for(lowered_html, viewport=(1280, 800))


def shown(viewer) -> tuple[int, int]:
    return tuple(viewer.evaluate("() => [motionscope.referenceFrame, motionscope.frame]"))


def test_the_file_fetches_nothing_and_has_the_viewers_policy(lowered_html):
    check_fetches_nothing(lowered_html)
    check_policy(lowered_html)
    policy = re.compile(r"<meta http-equiv=\"Content-Security-Policy\"[^>]*>")
    shell = (page.ASSETS / page.SHELL).read_text(encoding="utf-8")
    viewer = page.viewer_html({"name": "a take"})  # the single-take viewer's page around any payload
    assert policy.findall(lowered_html.read_text(encoding="utf-8")) == policy.findall(viewer) == policy.findall(shell) != []


def test_the_keyframe_keys_take_both_to_the_instructors_next_keyframe(lowered, lowered_page):
    takes_of, _ = paired(lowered)
    lowered_page.evaluate("() => motionscope.seekReference(0)")
    for match in lowered.keyframes[:4]:
        lowered_page.page.keyboard.press("]")
        reference, take = shown(lowered_page)
        assert reference == match.reference_frame and take in takes_of[reference], (match.label, reference, take)
    lowered_page.page.keyboard.press("[")
    assert shown(lowered_page)[0] == lowered.keyframes[2].reference_frame
    assert_clean(lowered_page)


def test_the_page_loads_cleanly_and_draws_side_by_side_and_overlaid(lowered_page):
    for selector in FIGURES:
        assert_drawn(lowered_page, selector)
    side_by_side = lowered_page.evaluate(CANVAS_STATS, "#take-figure")
    lowered_page.evaluate("() => { motionscope.overlay = true; }")
    assert lowered_page.page.locator("#reference-side").is_hidden()
    assert_drawn(lowered_page, "#take-figure")
    overlaid = lowered_page.evaluate(CANVAS_STATS, "#take-figure")
    # the overlay adds the faint instructor beneath the learner: more pixels off the background
    assert overlaid["nonBackground"] > side_by_side["nonBackground"], (side_by_side, overlaid)
    lowered_page.evaluate("() => { motionscope.overlay = false; }")
    assert lowered_page.page.locator("#reference-side").is_visible()
    assert_drawn(lowered_page, "#reference-figure")
    assert_clean(lowered_page)


def test_seeking_one_take_moves_the_other_to_its_aligned_frame(lowered, lowered_page):
    takes_of, references_of = paired(lowered)
    frames = lowered.take_motion.n_frames
    for frame in np.linspace(0, frames - 1, 17).round().astype(int).tolist():
        lowered_page.evaluate("(f) => motionscope.seek(f)", frame)
        reference, take = shown(lowered_page)
        assert take == frame
        assert reference in references_of[frame], (frame, reference, sorted(references_of[frame]))
    for frame in np.linspace(0, lowered.reference_motion.n_frames - 1, 17).round().astype(int).tolist():
        lowered_page.evaluate("(f) => motionscope.seekReference(f)", frame)
        reference, take = shown(lowered_page)
        assert reference == frame
        assert take in takes_of[frame], (frame, take, sorted(takes_of[frame]))
    assert_clean(lowered_page)


def test_a_click_on_a_finding_seeks_both_to_it_and_loops_its_span(lowered, lowered_page):
    _, references_of = paired(lowered)
    buttons = lowered_page.page.locator("#findings button.finding")
    assert buttons.count() == len(lowered.findings)
    assert buttons.all_inner_texts() == [finding.sentence for finding in lowered.findings]  # compare's order and words
    for index, finding in enumerate(lowered.findings):
        lowered_page.evaluate("() => motionscope.seek(0)")
        buttons.nth(index).click()
        reference, take = shown(lowered_page)
        assert take == finding.frame
        assert reference in references_of[take]
        # it loops exactly its episode, which holds its moment (a timing finding's: its own span)
        assert lowered_page.evaluate("() => motionscope.loop") == [finding.start_frame, finding.end_frame], finding
        assert finding.start_frame <= finding.frame <= finding.end_frame, finding
        if finding.quantity == "timing":
            assert (finding.start_s, finding.end_s) == (finding.time_s, finding.end_time_s), finding
    assert {finding.quantity for finding in lowered.findings} == {"direction", "timing"}
    first_pose = next(k for k, finding in enumerate(lowered.findings) if finding.quantity == "direction")
    top = lowered.findings[first_pose]  # the 1 s lag may rank above it
    assert top.part == "left forearm"
    # the pose finding's loop covers the lowered forearm's bump: 0.7 s centred on 4 s of the reference
    buttons.nth(first_pose).click()
    loop = lowered_page.evaluate("() => motionscope.loop")
    assert (loop[1] - loop[0]) / lowered.take_fps > 0.3
    # in the learner's own time too (its clock then leads and loops the span itself)
    lowered_page.evaluate("() => { motionscope.inStep = false; }")
    assert lowered_page.evaluate("() => motionscope.loop") == [top.start_frame, top.end_frame]
    buttons.nth(len(lowered.findings) - 1).click()
    last = lowered.findings[-1]
    assert lowered_page.evaluate("() => motionscope.loop") == [last.start_frame, last.end_frame]
    assert_clean(lowered_page)


def played(viewer, in_step: bool) -> list[tuple[int, int]]:
    """Play the whole take at 2x and return every (reference, take) frame pair drawn."""
    return [tuple(pair) for pair in viewer.page.evaluate(
        """(inStep) => new Promise((done) => {
            motionscope.pause(); motionscope.loop = null; motionscope.inStep = inStep;
            motionscope.seek(0); motionscope.speed = 2;
            const seen = [];
            const sample = () => {
                seen.push([motionscope.referenceFrame, motionscope.frame]);
                if (motionscope.playing) requestAnimationFrame(sample); else done(seen);
            };
            motionscope.play();
            requestAnimationFrame(sample);
        })""", in_step)]


def test_play_in_step_keeps_the_keyframes_together(lowered, lowered_page):
    takes_of, _ = paired(lowered)
    seen = played(lowered_page, True)
    assert len(seen) > 30
    off = [(r, t) for r, t in seen if t not in takes_of[r]]
    assert not off, f"frames drawn off the alignment: {off[:5]}"
    references = [r for r, _ in seen]
    assert references == sorted(references) and references[-1] == lowered.reference_motion.n_frames - 1
    # Both reach each of the reference's keyframes together: with the instructor at a keyframe
    # the learner stands at a frame matched with it, as is the frame compare reports for it.
    for match in lowered.keyframes:
        shown_with = lowered_page.evaluate("(f) => motionscope.takeFrameAt(f)", match.reference_frame)
        assert {shown_with, match.take_frame} <= takes_of[match.reference_frame], (match.label, shown_with, match.take_frame)
        assert abs(shown_with - match.take_frame) <= KEYFRAME_SLACK, (match.label, shown_with, match.take_frame)
    assert_clean(lowered_page)


def test_play_in_the_learners_own_time_runs_its_clock(lowered, lowered_page):
    _, references_of = paired(lowered)
    seen = played(lowered_page, False)
    takes = [t for _, t in seen]
    assert takes == sorted(takes) and takes[-1] == lowered.take_motion.n_frames - 1
    assert all(r in references_of[t] for r, t in seen)
    assert lowered_page.evaluate("() => motionscope.inStep") is False
    assert_clean(lowered_page)


def test_the_payload_carries_the_alignment_and_the_differences_at_each_take_frame(lowered, lowered_html):
    payload = payload_of(lowered_html.read_text())
    takes_of, references_of = paired(lowered)
    take_at_reference = unpacked(payload["alignment"]["take_at_reference"]).astype(int)
    reference_at_take = unpacked(payload["alignment"]["reference_at_take"]).astype(int)
    assert all(t in takes_of[r] for r, t in enumerate(take_at_reference.tolist()))
    assert all(r in references_of[t] for t, r in enumerate(reference_at_take.tolist()))
    path = lowered.alignment
    for name, values in lowered.differences_deg.items():  # at each take frame, one of the pairs holding it
        shown = unpacked(payload["differences_deg"][name])
        assert len(shown) == lowered.take_motion.n_frames
        for frame in range(0, len(shown), 7):
            held = values[(path.take == frame) & np.isin(path.reference, sorted(references_of[frame]))]
            assert np.min(np.abs(held - shown[frame])) <= 0.006, (name, frame)
    assert payload["score"] == lowered.score
    assert [f["text"] for f in payload["findings"]] == [f.sentence for f in lowered.findings]
    assert all(payload["part_bones"][name] for name in ("left forearm", "right upper arm", "left thigh"))
    assert "directions" not in payload["take"]  # the page draws no arrows


def inflated_steps(entry: dict) -> np.ndarray:
    """The int16 steps of a ``deflate-delta`` entry, read back as docs/compare-viewer.md says they
    travel: each series' first value and differences modulo 2**16, low bytes then high, deflated."""
    planes = np.frombuffer(zlib.decompress(base64.b64decode(entry["data"])), dtype=np.uint8)
    low, high = planes[: planes.size // 2].astype(np.uint16), planes[planes.size // 2 :].astype(np.uint16)
    differences = (low | (high << 8)).reshape(-1, entry["shape"][0])
    steps = np.cumsum(differences, axis=1, dtype=np.uint16).view(np.int16)  # the sum wraps as the differences did
    return steps.T.reshape(entry["shape"])


def test_the_takes_travel_faced_at_one_height_and_deflated_without_loss(lowered, lowered_html):
    payload = payload_of(lowered_html.read_text())
    height_m = lowered.reference_motion.height_m
    for side, motion in (("reference", lowered.reference_motion), ("take", lowered.take_motion)):
        entry = payload[side]["positions"]
        assert entry["encoding"] == "deflate-delta" and payload[side]["positions_faced"] is True
        faced = face_front(motion).positions  # facing front, centred on the waist
        expected = (faced - [0.0, 0.0, faced[..., 2].min()]) * (height_m / motion.height_m)  # on the floor, one height
        got = np.asarray(entry["origin"]) + entry["step"] * inflated_steps(entry)
        assert np.abs(got - expected).max() <= entry["step"] / 2 + 1e-9, side
        assert payload[side]["height_m"] == height_m
        frontal = payload[side]["frontal"]["right"]
        assert frontal["encoding"] == "deflate-delta"
        decoded = np.asarray(frontal["origin"]) + frontal["step"] * inflated_steps(frontal)
        assert np.abs(decoded - frontal_plane(motion).right).max() <= frontal["step"] / 2 + 1e-9, side
    # smaller than the steps themselves (2 bytes each, 4/3 in base64) by far
    assert len(payload["take"]["positions"]["data"]) < 0.5 * lowered.take_motion.positions.size * 2 * 4 / 3
    # a jump across the whole int16 range survives the differences' wrap
    jump = np.zeros((4, 1, 3))
    jump[1], jump[2] = 40.0, -40.0
    entry = packed_positions(jump, deflated=True)
    assert np.abs(entry["origin"] + entry["step"] * inflated_steps(entry) - jump).max() <= entry["step"] / 2 + 1e-9
    assert np.ptp(inflated_steps(entry).astype(int)) > 2 * 32767 - 4  # a difference no int16 holds


def test_the_lowered_forearm_is_coloured_on_the_learner(lowered, lowered_page):
    top = lowered.pose_findings[0]
    lowered_page.evaluate("(f) => motionscope.seek(f)", top.frame)
    colours = lowered_page.evaluate("""() => {
        const c = document.getElementById('take-figure'), d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        let warm = 0;
        for (let i = 0; i < d.length; i += 4) if (d[i] > 150 && d[i + 2] < 90 && d[i] - d[i + 1] > 60) warm++;
        return warm;
    }""")
    assert colours > 30, "no part drawn in the difference colours at the forearm's finding"
    lowered_page.evaluate("() => motionscope.seek(0)")  # the start: nothing differs by 5 deg
    assert lowered_page.evaluate("""() => {
        const c = document.getElementById('take-figure'), d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        let warm = 0;
        for (let i = 0; i < d.length; i += 4) if (d[i] > 150 && d[i + 2] < 90 && d[i] - d[i + 1] > 60) warm++;
        return warm;
    }""") < colours / 3


def test_hostile_names_stay_text(lowered, page_for, tmp_path):
    html = write_comparison(lowered, tmp_path / "<b>bold<b> page.html", names=(HOSTILE_JOINT, HOSTILE_FILE))
    viewer = page_for(html)
    viewer.page.wait_for_timeout(300)  # an injected <img src=x> would fail to load and fire onerror
    assert viewer.page.locator("#reference-name").inner_text() == HOSTILE_JOINT
    assert viewer.page.locator("#take-name").inner_text() == HOSTILE_FILE
    assert viewer.page.locator("img").count() == 0 and viewer.page.locator("h1 b").count() == 0
    assert_clean(viewer, "the hostile comparison page")


def test_the_compare_command_writes_the_page(data_dir, tmp_path, page_for):
    reference = tmp_path / HOSTILE_FILE
    shutil.copy(data_dir / RAISE, reference)
    out = tmp_path / "page.html"
    result = run_cli("compare", str(reference), str(data_dir / RAISE), "--html", str(out))
    assert result.returncode == 0, result.stderr
    assert f"wrote {out}" in result.stdout
    viewer = page_for(out)
    assert viewer.page.locator("#reference-name").inner_text() == HOSTILE_FILE
    assert viewer.evaluate("() => motionscope.score") == pytest.approx(100.0)
    assert viewer.page.locator("#findings button.finding").count() == 0
    assert_clean(viewer)
    as_json = run_cli("compare", str(reference), str(data_dir / RAISE), "--json", "--html", str(tmp_path / "json.html"))
    assert as_json.returncode == 0 and json.loads(as_json.stdout)["score"] == pytest.approx(100.0)  # the page's lines on stderr
    assert f"wrote {tmp_path / 'json.html'}" in as_json.stderr and (tmp_path / "json.html").is_file()
    for args, message in (
        (["--open"], "--open opens the --html page"),
        (["--html", str(tmp_path / "page.txt")], "expected a page ending in .html"),
        (["--html", str(out), "--repetitions"], "--html shows one comparison"),
    ):
        failed = run_cli("compare", str(reference), str(data_dir / RAISE), *args)
        assert message in one_line_error(failed)


def test_two_actors_kicks_compare_cleanly(data_dir, page_for, tmp_path):
    reference, take = (motionscope.load(data_dir / name) for name in KICKS)
    comparison = motionscope.compare(reference, take)
    viewer = page_for(write_comparison(comparison, tmp_path / "kicks.html"))
    for selector in FIGURES:
        assert_drawn(viewer, selector)
    takes_of, _ = paired(comparison)
    for frame in (0, reference.n_frames // 3, reference.n_frames - 1):
        viewer.evaluate("(f) => motionscope.seekReference(f)", frame)
        assert shown(viewer)[1] in takes_of[frame]
    assert viewer.page.locator("#parts tbody tr").count() == len(comparison.parts)
    assert_clean(viewer)


def test_the_contract_names_are_reachable_from_the_package():
    from motionscope.viewer import comparison, write_viewer

    assert motionscope.view.write_comparison is comparison.write_comparison
    assert motionscope.view.write_viewer is write_viewer
    with pytest.raises(AttributeError):
        motionscope.no_such_module  # noqa: B018
