"""The interactive viewer (``motionscope.viewer.write_viewer``): the page's file, then the page itself
in headless Chromium (the ``browser`` and ``page_for`` fixtures of ``conftest.py``).

What a test may rely on is the page's contract: ``window.motionscope`` (``ready``, ``frame``,
``frames``, ``fps``, ``playing``, ``speed``, ``facing``, ``loop``, ``keyframes``, ``jointNames``,
``seek``, ``play``, ``pause``, ``step``, ``nextKeyframe``, ``previousKeyframe``, ``pose``), the
canvases ``#figure``, ``#sphere``, ``#frontal`` and ``#timeline-canvas``, the keyframe markers
``#markers button.marker`` and thumbnails ``#strip button.thumb``, the controls ``#facing``,
``#play``, ``#speed``, the texts ``#file-name`` and ``#joint-list li``, and the keys.
"""

from __future__ import annotations

import base64
import json
import re
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import motionscope
from motionscope.cli import app
from motionscope.demo import routine
from motionscope.features.facing import face_front
from motionscope.io.bvh import write_bvh
from motionscope.keyframes import extract_keyframes
from motionscope.viewer import page, write_viewer

POSE_TOLERANCE_M = 0.002  # positions travel as int16 millimetres
HOSTILE_JOINT = "<img src=x onerror=alert(1)>"
HOSTILE_FILE = "<b>bold<b> take.bvh"  # a file name cannot hold "/", so no "</b>"
KINDS = {"static", "action", "shape"}

# (selector) -> {width, height, pixels, colours, nonBackground}: the canvas copied onto a 2-D
# canvas (so a WebGL one is read too), its distinct RGBA values counted, the most common one
# taken as the background.
CANVAS_STATS = """(selector) => {
    const canvas = document.querySelector(selector);
    if (!(canvas instanceof HTMLCanvasElement)) return null;
    const width = canvas.width, height = canvas.height;
    if (!width || !height) return {width, height, pixels: 0, colours: 0, nonBackground: 0};
    const copy = document.createElement("canvas");
    copy.width = width;
    copy.height = height;
    const context = copy.getContext("2d");
    context.drawImage(canvas, 0, 0);
    const data = context.getImageData(0, 0, width, height).data;
    const counts = new Map();
    for (let i = 0; i < data.length; i += 4) {
        const key = ((data[i] << 24) | (data[i + 1] << 16) | (data[i + 2] << 8) | data[i + 3]) >>> 0;
        counts.set(key, (counts.get(key) || 0) + 1);
    }
    let background = 0;
    for (const count of counts.values()) background = Math.max(background, count);
    return {width, height, pixels: width * height, colours: counts.size, nonBackground: width * height - background};
}"""

NEXT_PAINT = "() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(() => done(true))))"
CANVASES = ("#figure", "#sphere", "#frontal", "#timeline-canvas")


def assert_drawn(viewer, selector: str) -> None:
    """The canvas has a size and shows more than its background."""
    stats = viewer.evaluate(CANVAS_STATS, selector)
    assert stats is not None, f"no <canvas> {selector}"
    assert stats["pixels"] > 0, f"{selector} has no size: {stats}"
    assert stats["colours"] >= 3 and stats["nonBackground"] >= max(200, 0.002 * stats["pixels"]), (
        f"{selector} looks blank: {stats}"
    )


def assert_clean(viewer, what: str = "the page") -> None:
    assert not viewer.problems, f"{what}: {viewer.problems}"


def page_state(viewer) -> dict:
    return viewer.evaluate(
        "() => ({frame: motionscope.frame, playing: motionscope.playing, facing: motionscope.facing,"
        " loop: motionscope.loop, speed: motionscope.speed})"
    )


def page_pose(viewer, frame: int, faced: bool) -> np.ndarray:
    return np.array(viewer.evaluate("([frame, faced]) => motionscope.pose(frame, faced)", [frame, faced]), dtype=float)


def assert_poses_match(viewer, motion, frames, faced_motion=None) -> None:
    """``pose(f, false)`` is ``motion.positions[f]`` and ``pose(f, true)`` the facing-normalized
    ``face_front(motion).positions[f]``, every joint within 2 mm."""
    faced_motion = faced_motion if faced_motion is not None else face_front(motion)
    for frame in frames:
        for faced, expected in ((False, motion.positions[frame]), (True, faced_motion.positions[frame])):
            got = page_pose(viewer, int(frame), faced)
            assert got.shape == expected.shape, f"pose({frame}, {faced}) shape {got.shape}, expected {expected.shape}"
            error = np.linalg.norm(got - expected, axis=1)
            worst = int(error.argmax())
            assert error.max() <= POSE_TOLERANCE_M, (
                f"pose({frame}, {str(faced).lower()}): joint {motion.joint_names[worst]} is "
                f"{error.max() * 1000:.1f} mm from {'face_front(motion)' if faced else 'motion'}.positions "
                f"(page {got[worst].round(4).tolist()}, expected {expected[worst].round(4).tolist()})"
            )


def assert_joint_list(page, joint_names) -> None:
    """``#joint-list`` has an item per joint, in order, each starting with the joint's name as
    text (an item may go on, e.g. with the joint's body roles)."""
    items = [text.strip() for text in page.locator("#joint-list li").all_text_contents()]
    assert len(items) == len(joint_names), f"{len(items)} items in #joint-list for {len(joint_names)} joints"
    wrong = [(item, name) for item, name in zip(items, joint_names) if not item.startswith(name)]
    assert not wrong, f"#joint-list items not starting with their joint's name: {wrong[:5]}"


def other_keyframe(keyframes: list[dict], current: int) -> int:
    """A keyframe's frame that is not ``current``: preferably an action one, near the middle."""
    choices = [k["frame"] for k in keyframes if k["frame"] != current]
    actions = [k["frame"] for k in keyframes if k["frame"] != current and k["kind"] == "action"]
    pool = actions or choices
    assert pool, f"no keyframe other than frame {current}: {keyframes}"
    return pool[len(pool) // 2]


# ---------------------------------------------------------------- the demo take and its page


@pytest.fixture(scope="module")
def demo():
    motion, truth = routine()
    return motion, truth


@pytest.fixture(scope="module")
def demo_html(demo, tmp_path_factory) -> Path:
    motion, _ = demo
    return write_viewer(motion, tmp_path_factory.mktemp("viewer") / "demo.html", name="demo.bvh")


@pytest.fixture
def demo_page(page_for, demo_html):
    return page_for(demo_html)


# ---------------------------------------------------------------- the file, without a browser

NAMESPACES = ("http://www.w3.org/2000/svg", "http://www.w3.org/1999/xhtml", "http://www.w3.org/1999/xlink")
FETCHING = [
    (r"""\b(?:src|href|action|poster|srcset|formaction|data|background|manifest)\s*=\s*["']?\s*(?:https?:)?//""", "an attribute pointing to the network"),
    (r"""url\(\s*["']?\s*(?:https?:)?//""", "a CSS url() to the network"),
    (r"@import", "a CSS @import"),
    (r"\bfetch\s*\(", "fetch()"),
    (r"\bXMLHttpRequest\b", "XMLHttpRequest"),
    (r"\bWebSocket\b", "WebSocket"),
    (r"\bEventSource\b", "EventSource"),
    (r"\bsendBeacon\b", "navigator.sendBeacon"),
    (r"\bimportScripts\b|\bimport\s*\(", "a dynamic import"),
]


def payload_of(page: str) -> dict:
    match = re.search(r'<script type="application/json" id="motionscope-data">(.*?)</script>', page, re.S)
    assert match, 'no <script type="application/json" id="motionscope-data"> in the page'
    return json.loads(match.group(1))


def unpacked(entry: dict) -> np.ndarray:
    raw = base64.b64decode(entry["data"])
    if entry["dtype"] == "int16":
        steps = np.frombuffer(raw, dtype="<i2").reshape(entry["shape"])
        return np.asarray(entry["origin"]) + entry["step"] * steps.astype(np.float64)
    assert entry["dtype"] == "float32", entry["dtype"]
    return np.frombuffer(raw, dtype="<f4").reshape(entry["shape"]).astype(np.float64)


def test_the_page_fetches_nothing_from_the_network(demo_html):
    page = demo_html.read_text(encoding="utf-8")
    urls = [url for url in re.findall(r"https?://[^\s\"'<>)]*", page) if not url.startswith(NAMESPACES)]
    for pattern, what in FETCHING:
        found = [page[max(m.start() - 60, 0) : m.end() + 60] for m in re.finditer(pattern, page)]
        assert not found, f"the page has {what}: {found[:3]}"
    assert not urls, f"the page names network URLs: {sorted(set(urls))[:10]}"


def test_the_page_declares_a_content_security_policy_without_network_sources(demo_html):
    page = demo_html.read_text(encoding="utf-8")
    match = re.search(r"""<meta\s+http-equiv=["']Content-Security-Policy["']\s+content=["']([^"']*)["']""", page, re.I)
    assert match, "no <meta http-equiv=\"Content-Security-Policy\" content=...> in the page"
    directives = {
        parts[0].lower(): parts[1:]
        for parts in (directive.split() for directive in match.group(1).split(";"))
        if parts
    }
    assert "default-src" in directives, f"the policy has no default-src: {directives}"
    local = re.compile(r"^(?:'none'|'self'|'unsafe-inline'|'unsafe-eval'|'nonce-[^']+'|'sha(?:256|384|512)-[^']+'|data:|blob:)$")
    remote = {name: [s for s in sources if not local.match(s)] for name, sources in directives.items()}
    assert not any(remote.values()), f"the policy allows sources beyond the file itself: {remote}"


def test_the_payload_round_trips(demo, demo_html):
    motion, _ = demo
    payload = payload_of(demo_html.read_text(encoding="utf-8"))
    assert payload["frames"] == motion.frames and payload["joints"] == list(motion.joint_names)
    assert payload["fps"] == pytest.approx(motion.fps)
    entry = payload["positions"]
    assert entry["dtype"] == "int16" and entry["shape"] == list(motion.positions.shape)
    positions = unpacked(entry)
    assert np.abs(positions - motion.positions).max() <= entry["step"] / 2 + 1e-9
    keys = extract_keyframes(motion, "robust")
    assert payload["keyframes"]["frames"] == keys.frames.tolist()
    assert payload["keyframes"]["kinds"] == list(keys.kinds)


def test_a_hostile_name_stays_data_in_the_file(demo, tmp_path):
    motion, _ = demo
    name = "</script><script>alert(1)</script><!--"
    page = write_viewer(motion, tmp_path / "hostile.html", name=name).read_text(encoding="utf-8")
    assert "<script>alert(1)" not in page and "<!--" not in page.split("<body", 1)[-1]
    assert payload_of(page)["name"] == name


# ---------------------------------------------------------------- the page in Chromium


def test_the_demo_page_loads_cleanly_and_draws_every_panel(demo, demo_page):
    motion, _ = demo
    viewer = demo_page
    facts = viewer.evaluate(
        "() => ({ready: motionscope.ready, frame: motionscope.frame, frames: motionscope.frames, fps: motionscope.fps,"
        " joints: motionscope.jointNames, keyframes: motionscope.keyframes, playing: motionscope.playing})"
    )
    assert facts["ready"] is True
    assert facts["frames"] == motion.frames and facts["fps"] == pytest.approx(motion.fps)
    assert facts["joints"] == list(motion.joint_names)
    assert 0 <= facts["frame"] < motion.frames and facts["playing"] is False
    keys = extract_keyframes(motion, "robust")
    assert [(k["frame"], k["kind"]) for k in facts["keyframes"]] == list(zip(keys.frames.tolist(), keys.kinds))
    viewer.page.wait_for_timeout(300)  # anything that would fail late (a late request, a timer)
    for selector in CANVASES:
        assert_drawn(viewer, selector)
    assert_clean(viewer, "the demo viewer")


def test_the_header_and_joint_list_show_the_take(demo, demo_page):
    motion, _ = demo
    page = demo_page.page
    assert page.locator("#file-name").inner_text().strip() == "demo.bvh"
    assert_joint_list(page, motion.joint_names)


def test_play_advances_the_frame_and_pause_stops_it(demo_page):
    # How many frames a tick advances is test_viewer_controls' (against a fake clock); here,
    # that the real clock drives playback at all, and that pause stops it.
    viewer = demo_page
    viewer.evaluate("() => { motionscope.seek(0); motionscope.speed = 1; motionscope.play(); }")
    assert viewer.evaluate("() => motionscope.playing") is True
    viewer.page.wait_for_function("() => motionscope.frame > 0")
    viewer.evaluate("() => motionscope.pause()")
    assert viewer.evaluate("() => motionscope.playing") is False
    paused_at = viewer.evaluate("() => motionscope.frame")
    viewer.page.wait_for_timeout(300)
    assert viewer.evaluate("() => motionscope.frame") == paused_at, "the frame moved while paused"
    assert_clean(viewer)


def test_seek_step_and_keyframe_jumps(demo_page):
    viewer = demo_page
    frames, keyframes = viewer.evaluate("() => [motionscope.frames, motionscope.keyframes]")
    key_frames = sorted({k["frame"] for k in keyframes})
    assert {k["kind"] for k in keyframes} <= KINDS
    middle = frames // 2
    assert viewer.evaluate("(n) => { motionscope.seek(n); return motionscope.frame; }", middle) == middle
    assert viewer.evaluate("() => { motionscope.step(1); return motionscope.frame; }") == middle + 1
    assert viewer.evaluate("() => { motionscope.step(-2); return motionscope.frame; }") == middle - 1
    at = middle - 1
    following = min(k for k in key_frames if k > at)
    assert viewer.evaluate("() => { motionscope.nextKeyframe(); return motionscope.frame; }") == following
    preceding = max(k for k in key_frames if k < following)
    assert viewer.evaluate("() => { motionscope.previousKeyframe(); return motionscope.frame; }") == preceding
    assert_clean(viewer)


def test_seek_redraws_the_panels_synchronously(demo, demo_page):
    motion, truth = demo
    viewer = demo_page
    keyframes = viewer.evaluate("() => motionscope.keyframes")
    rest = 0
    raised = other_keyframe(keyframes, rest)
    changed = viewer.evaluate(
        """([selectors, a, b]) => {
            const shot = () => selectors.map((s) => document.querySelector(s).toDataURL());
            motionscope.seek(a);
            const before = shot();
            motionscope.seek(b);
            const after = shot();
            return Object.fromEntries(selectors.map((s, i) => [s, before[i] !== after[i]]));
        }""",
        [list(CANVASES[:3]), rest, raised],
    )
    assert all(changed.values()), f"seek({raised}) after seek({rest}) left a panel as it was (false): {changed}"
    assert_clean(viewer)


def test_clicking_a_keyframe_marker_seeks_to_it(demo, demo_page):
    motion, _ = demo
    viewer = demo_page
    page = viewer.page
    keyframes = viewer.evaluate("() => motionscope.keyframes")
    markers = page.locator("#markers button.marker[data-frame][data-kind]")
    found = [(int(m.get_attribute("data-frame")), m.get_attribute("data-kind")) for m in markers.all()]
    assert sorted(found) == sorted((k["frame"], k["kind"]) for k in keyframes), "one marker per keyframe, with its kind"
    # over the timeline, left to right in frame order
    track = page.locator("#timeline-canvas").bounding_box()
    centres = []
    for marker in markers.all():
        box = marker.bounding_box()
        assert box is not None, f"marker {marker.get_attribute('data-frame')} is not displayed"
        centre = box["x"] + box["width"] / 2
        assert track["x"] - 2 <= centre <= track["x"] + track["width"] + 2, (
            f"marker {marker.get_attribute('data-frame')} at x={centre:.0f}, the timeline spans "
            f"{track['x']:.0f}..{track['x'] + track['width']:.0f}"
        )
        centres.append((int(marker.get_attribute("data-frame")), centre))
    xs = [x for _, x in sorted(centres)]
    assert xs == sorted(xs), "markers are not in frame order along the timeline"

    current = viewer.evaluate("() => motionscope.frame")
    target = other_keyframe(keyframes, current)
    page.locator(f'#markers button.marker[data-frame="{target}"]').first.click()
    assert viewer.evaluate("() => motionscope.frame") == target
    assert_clean(viewer)


def test_clicking_a_thumbnail_seeks_to_its_keyframe(demo_page):
    viewer = demo_page
    page = viewer.page
    key_frames = {k["frame"] for k in viewer.evaluate("() => motionscope.keyframes")}
    thumbs = page.locator("#strip button.thumb[data-frame]")
    frames = [int(t.get_attribute("data-frame")) for t in thumbs.all()]
    assert frames, "no thumbnails in #strip"
    assert set(frames) <= key_frames, f"thumbnails of frames that are not keyframes: {sorted(set(frames) - key_frames)}"
    current = viewer.evaluate("() => motionscope.frame")
    candidates = [f for f in frames if f != current]
    target = candidates[len(candidates) // 2]
    page.locator(f'#strip button.thumb[data-frame="{target}"]').first.click()
    assert viewer.evaluate("() => motionscope.frame") == target
    assert_clean(viewer)


def test_the_facing_toggle_redraws_the_figure(demo_page):
    viewer = demo_page
    page = viewer.page
    keyframes = viewer.evaluate("() => motionscope.keyframes")
    viewer.evaluate("(n) => motionscope.seek(n)", other_keyframe(keyframes, 0))
    assert viewer.evaluate("() => motionscope.facing") is False
    before = viewer.evaluate("() => document.querySelector('#figure').toDataURL()")
    page.locator("#facing").check()
    viewer.evaluate(NEXT_PAINT)
    assert viewer.evaluate("() => motionscope.facing") is True
    after = viewer.evaluate("() => document.querySelector('#figure').toDataURL()")
    assert after != before, "checking #facing left #figure's pixels as they were"
    page.locator("#facing").uncheck()
    viewer.evaluate(NEXT_PAINT)
    assert viewer.evaluate("() => motionscope.facing") is False
    assert viewer.evaluate("() => document.querySelector('#figure').toDataURL()") == before, (
        "unchecking #facing did not bring the figure back"
    )
    assert_clean(viewer)


def test_pose_matches_the_motion_and_an_independent_facing_normalization(demo, demo_page):
    motion, _ = demo
    keys = extract_keyframes(motion, "robust").frames.tolist()
    frames = sorted({0, motion.frames - 1, motion.frames // 3, *keys[:: max(1, len(keys) // 6)]})
    assert_poses_match(demo_page, motion, frames)
    assert_clean(demo_page)


def test_speed_and_loop_can_be_set(demo_page):
    viewer = demo_page
    page = viewer.page
    for value in (0.25, 0.5, 2):
        assert viewer.evaluate("(v) => { motionscope.speed = v; return motionscope.speed; }", value) == value
    options = page.locator("#speed option").all()
    assert options, "#speed has no options"
    for option in options:
        value = option.get_attribute("value") or option.inner_text()
        page.locator("#speed").select_option(value)
        number = float(re.sub(r"[^0-9.]", "", value))
        assert 0.25 <= number <= 2 and viewer.evaluate("() => motionscope.speed") == pytest.approx(number), (
            f"#speed {value!r} gave speed {viewer.evaluate('() => motionscope.speed')}"
        )
    keyframes = viewer.evaluate("() => motionscope.keyframes")
    start = other_keyframe(keyframes, 0)
    end = start + 12
    seen = viewer.evaluate(
        """async ([start, end]) => {
            motionscope.loop = [start, end];
            motionscope.speed = 2;
            motionscope.seek(start);
            motionscope.play();
            const seen = [];
            const timer = setInterval(() => seen.push(motionscope.frame), 20);
            await new Promise((done) => setTimeout(done, 1200));
            clearInterval(timer);
            motionscope.pause();
            return {seen, loop: motionscope.loop};
        }""",
        [start, end],
    )
    assert seen["loop"] == [start, end]
    frames = seen["seen"]
    assert frames and all(start <= f <= end for f in frames), f"playback left the loop [{start}, {end}]: {frames}"
    assert any(b < a for a, b in zip(frames, frames[1:])), f"playback never wrapped round the loop: {frames}"
    viewer.evaluate("() => { motionscope.loop = null; }")
    assert viewer.evaluate("() => motionscope.loop") is None
    assert_clean(viewer)


def test_keys_drive_the_player(demo_page):
    viewer = demo_page
    page = viewer.page
    keyframes = sorted({k["frame"] for k in viewer.evaluate("() => motionscope.keyframes")})
    keyboard = page.keyboard
    viewer.evaluate("() => motionscope.seek(0)")

    keyboard.press("]")
    first = min(k for k in keyframes if k > 0)
    assert viewer.evaluate("() => motionscope.frame") == first, "']' did not go to the next keyframe"
    keyboard.press("PageDown")
    second = min(k for k in keyframes if k > first)
    assert viewer.evaluate("() => motionscope.frame") == second, "PageDown did not go to the next keyframe"
    keyboard.press("ArrowRight")
    assert viewer.evaluate("() => motionscope.frame") == second + 1, "ArrowRight did not step one frame"
    keyboard.press("ArrowLeft")
    assert viewer.evaluate("() => motionscope.frame") == second, "ArrowLeft did not step back one frame"
    keyboard.press("[")
    assert viewer.evaluate("() => motionscope.frame") == first, "'[' did not go to the previous keyframe"
    keyboard.press("PageDown")
    keyboard.press("PageUp")
    assert viewer.evaluate("() => motionscope.frame") == first, "PageUp did not go to the previous keyframe"

    keyboard.press("f")
    assert viewer.evaluate("() => motionscope.facing") is True, "'f' did not turn the facing view on"
    assert page.locator("#facing").is_checked(), "'f' turned facing on but #facing is not checked"
    keyboard.press("f")
    assert viewer.evaluate("() => motionscope.facing") is False, "'f' did not turn the facing view off"

    viewer.evaluate("(n) => motionscope.seek(n)", (first + second) // 2)
    at = viewer.evaluate("() => motionscope.frame")
    keyboard.press("l")
    loop = viewer.evaluate("() => motionscope.loop")
    assert loop is not None and loop[0] <= at <= loop[1] and loop[0] < loop[1], (
        f"'l' at frame {at} gave loop {loop}"
    )

    keyboard.press(" ")
    assert viewer.evaluate("() => motionscope.playing") is True, "Space did not start playing"
    keyboard.press(" ")
    assert viewer.evaluate("() => motionscope.playing") is False, "Space did not pause"
    assert_clean(viewer)


def test_space_toggles_play_once_after_a_control_was_clicked(demo_page):
    """A focused button or checkbox must not also take the Space (two toggles would cancel)."""
    viewer = demo_page
    page = viewer.page
    page.locator("#play").click()
    assert viewer.evaluate("() => motionscope.playing") is True, "#play did not start playing"
    page.keyboard.press(" ")
    assert viewer.evaluate("() => motionscope.playing") is False, "Space after clicking #play did not pause"
    page.locator("#facing").click()
    facing = viewer.evaluate("() => motionscope.facing")
    page.keyboard.press(" ")
    assert viewer.evaluate("() => motionscope.playing") is True, "Space after clicking #facing did not play"
    assert viewer.evaluate("() => motionscope.facing") == facing, "Space toggled the focused #facing checkbox"
    viewer.evaluate("() => motionscope.pause()")
    assert_clean(viewer)


def test_the_policy_blocks_the_network_in_the_browser(page_for, demo_html):
    viewer = page_for(demo_html)
    blocked = viewer.evaluate(
        """async () => {
            const violations = [];
            document.addEventListener("securitypolicyviolation", (event) => violations.push(event.violatedDirective));
            const image = new Image();
            image.src = "http://127.0.0.1:9/probe.png";
            let fetched;
            try { await fetch("http://127.0.0.1:9/probe.json"); fetched = "fetched"; } catch (error) { fetched = "refused"; }
            await new Promise((done) => setTimeout(done, 200));
            return {violations, fetched};
        }"""
    )
    assert blocked["fetched"] == "refused"
    assert len(blocked["violations"]) >= 2, f"the policy did not refuse an image and a fetch: {blocked}"
    # Chromium reports the image's request before the policy refuses it: it must go no further
    refused = lambda url: "csp" in viewer.failures.get(url, "").lower()  # noqa: E731  ("csp", net::ERR_BLOCKED_BY_CSP)
    reached = {url: viewer.failures.get(url) for url in viewer.requests if not refused(url)}
    assert not reached, f"requests not refused by the policy: {reached}"


# ---------------------------------------------------------------- hostile names


@pytest.fixture(scope="module")
def hostile_bvh(demo, tmp_path_factory) -> Path:
    """The demo as BVH with its ``Spine`` (no body role: the back is where the arms branch)
    renamed to an HTML image with an onerror handler, in a file whose name holds ``<b>``."""
    motion, _ = demo
    folder = tmp_path_factory.mktemp("hostile")
    plain = folder / "plain.bvh"
    write_bvh(plain, motion.skeleton, motion.channel_values, motion.fps)
    text = plain.read_text()
    assert text.count("JOINT Spine\n") == 1
    path = folder / HOSTILE_FILE
    path.write_text(text.replace("JOINT Spine\n", f"JOINT {HOSTILE_JOINT}\n"))
    return path


def test_hostile_joint_and_file_names_show_as_text(page_for, hostile_bvh, tmp_path):
    motion = motionscope.load(hostile_bvh)
    assert HOSTILE_JOINT in motion.joint_names
    html = write_viewer(motion, tmp_path / "<b>bold<b> take.html")
    viewer = page_for(html)
    page = viewer.page
    viewer.page.wait_for_timeout(300)  # an injected <img src=x> would fail to load and fire onerror
    assert page.locator("#file-name").inner_text().strip() == hostile_bvh.name
    assert page.locator("#file-name b").count() == 0, "the file name's <b> became an element"
    assert_joint_list(page, motion.joint_names)
    assert page.locator("img").count() == 0, "a joint name became an <img> element"
    assert viewer.evaluate("() => motionscope.jointNames").count(HOSTILE_JOINT) == 1
    assert hostile_bvh.name in page.title()
    assert_clean(viewer, "the hostile page")


def test_a_hostile_name_argument_shows_as_text(demo, page_for, tmp_path):
    motion, _ = demo
    name = '</script><script>alert(2)</script><img src=x onerror="alert(3)">'
    viewer = page_for(write_viewer(motion, tmp_path / "named.html", name=name))
    viewer.page.wait_for_timeout(300)
    assert viewer.page.locator("#file-name").inner_text().strip() == name
    assert viewer.page.locator("img").count() == 0
    assert_clean(viewer, "the page named with markup")


# ---------------------------------------------------------------- the command line


def test_the_view_command_writes_the_page_beside_the_take(tmp_path, page_for):
    motion, _ = routine()
    bvh = tmp_path / "take.bvh"
    write_bvh(bvh, motion.skeleton, motion.channel_values, motion.fps)
    result = CliRunner().invoke(app, ["view", str(bvh)])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "take.html").is_file()
    out = tmp_path / "elsewhere" / "page.html"
    out.parent.mkdir()
    result = CliRunner().invoke(app, ["view", str(bvh), "-o", str(out)])
    assert result.exit_code == 0, result.output
    viewer = page_for(out)
    assert viewer.page.locator("#file-name").inner_text().strip() == "take.bvh"
    assert viewer.evaluate("() => motionscope.frames") == motion.frames
    assert_clean(viewer)


# ---------------------------------------------------------------- real recordings


@pytest.fixture(scope="module")
def corpus_page(browser):
    """One page for every recording: each is opened in turn with ``goto``."""
    from tests.conftest import ViewerPage

    context = browser.new_context(viewport={"width": 1280, "height": 720})
    yield ViewerPage(context.new_page())
    context.close()


def bandai_sample(bvh_folder: Path, per_dataset: int = 4) -> list[Path]:
    """``per_dataset`` takes of each Bandai dataset, of styles spread over the sorted styles,
    each of another content (file names are ``dataset-N_<content>_<style>_<take>.bvh``)."""
    picks = []
    for dataset in sorted(bvh_folder.glob("bandai-*")):
        by_style: dict[str, list[Path]] = defaultdict(list)
        for path in sorted(dataset.glob("*.bvh")):
            by_style[path.stem.split("_")[-2]].append(path)
        styles = sorted(by_style)
        chosen = [styles[round(i * (len(styles) - 1) / (per_dataset - 1))] for i in range(per_dataset)]
        for i, style in enumerate(chosen):
            takes = by_style[style]
            picks.append(takes[(i * len(takes)) // per_dataset])
    return picks


def assert_opens_cleanly(viewer, path: Path, folder: Path) -> str | None:
    """Open ``path``'s viewer; None when it shows the motion cleanly, else what went wrong."""
    try:
        motion = motionscope.load(path)
        html = write_viewer(motion, folder / f"{path.stem}.html")
        viewer.goto(html)
        facts = viewer.evaluate("() => ({frames: motionscope.frames, joints: motionscope.jointNames})")
        assert facts["frames"] == motion.frames, f"frames {facts['frames']}, the motion has {motion.frames}"
        assert facts["joints"] == list(motion.joint_names), "joint names differ"
        assert_drawn(viewer, "#figure")
        assert_poses_match(viewer, motion, [0, motion.frames // 2, motion.frames - 1])
        assert_clean(viewer)
    except AssertionError as error:
        return f"{path.name}: {error}"
    return None


def test_the_cmu_takes_open_cleanly(data_dir, corpus_page, tmp_path):
    paths = sorted((data_dir / "bvh" / "cmu").glob("*.bvh"))
    assert paths, f"no BVH in {data_dir / 'bvh' / 'cmu'}"
    failures = [failure for path in paths if (failure := assert_opens_cleanly(corpus_page, path, tmp_path))]
    assert not failures, "\n".join(failures)


def test_a_sample_of_bandai_takes_opens_cleanly(data_dir, corpus_page, tmp_path):
    paths = bandai_sample(data_dir / "bvh")
    assert len(paths) == 8, f"expected 4 takes from each of bandai-1 and bandai-2: {paths}"
    failures = [failure for path in paths if (failure := assert_opens_cleanly(corpus_page, path, tmp_path))]
    assert not failures, "\n".join(failures)


def test_an_undetermined_lag_shows_as_undetermined_with_its_reason(data_dir, page_for, tmp_path):
    take = data_dir / "bvh/bandai-2/dataset-2_wave-right-hand_elderly_001.bvh"
    viewer = page_for(write_viewer(motionscope.load(take), tmp_path / "wave.html"))
    facts = viewer.evaluate("""() => Object.fromEntries([...document.querySelectorAll("#symmetry div")]
        .map((item) => [item.querySelector("dt").textContent, item.querySelector("dd").textContent]))""")
    assert facts["lag"] == "undetermined (best shift +1.00 s is at the 1 s search bound)"
    assert_clean(viewer)


# The scripts' declarations ------------------------------------------------------------------

JS_NAME = r"[A-Za-z_$][\w$]*"


def js_code(text: str) -> str:
    """A script without its comments, and with its string, template and regular-expression
    literals emptied (a template's ``${...}`` code kept): what is left names variables."""
    out, i, open_substitutions = [], 0, []  # brace depth inside each open ${...}

    def template_text(i: int) -> int:
        out.append('""')
        while text[i] != "`":
            if text.startswith("${", i):
                open_substitutions.append(0)
                return i + 2
            i += 2 if text[i] == "\\" else 1
        return i + 1

    while i < len(text):
        c = text[i]
        if open_substitutions and c == "}" and open_substitutions[-1] == 0:
            open_substitutions.pop()
            i = template_text(i + 1)
        elif text.startswith("//", i):
            i = text.find("\n", i) % (len(text) + 1)
        elif text.startswith("/*", i):
            i = text.index("*/", i) + 2
        elif c in "\"'":
            j = i + 1
            while text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append('""')
            i = j + 1
        elif c == "`":
            i = template_text(i + 1)
        elif c == "/" and ("".join(out).rstrip()[-1:] or "(") in "(,=:[!&|?{};":
            j, in_class = i + 1, False
            while in_class or text[j] != "/":
                in_class = (in_class or text[j] == "[") and text[j] != "]"
                j += 2 if text[j] == "\\" else 1
            out.append('""')
            i = j + 1
            while i < len(text) and text[i].isalpha():
                i += 1
        else:
            if open_substitutions and c in "{}":
                open_substitutions[-1] += 1 if c == "{" else -1
            out.append(c)
            i += 1
    return "".join(out)


def js_top_level(text: str) -> list[str]:
    return re.findall(rf"^(?:const|let|var|function|class)\s+({JS_NAME})", text, re.MULTILINE)


def js_bound(code: str) -> set[str]:
    """Every name a script binds somewhere: declarations, destructuring, parameters, methods."""
    names = set(re.findall(rf"\b(?:const|let|var|function|class)\s+({JS_NAME})", code))
    for group in re.findall(r"\b(?:const|let|var)\s*[\[{]([^\]}=]*)[\]}]", code):
        names |= set(re.findall(JS_NAME, group))
    methods = rf"(?:\bfunction\s*{JS_NAME}?\s*|^\s*(?:static\s+)?({JS_NAME})\s*)\(([^()]*(?:\([^()]*\)[^()]*)*)\)\s*\{{"
    for method, params in re.findall(methods, code, re.MULTILINE):
        names |= {method} | set(re.findall(JS_NAME, re.sub(r"=[^,]*", "", params)))
    for params in re.findall(r"\(([^()]*)\)\s*=>", code):
        names |= set(re.findall(JS_NAME, re.sub(r"=[^,]*", "", params)))
    return names | set(re.findall(rf"({JS_NAME})\s*=>", code))


def js_read(code: str) -> set[str]:
    """Names read as variables: not a property after a lone ``.``, not an object's key."""
    names = set()
    for match in re.finditer(rf"(?<![\w$]){JS_NAME}", code):
        before = code[:match.start()]
        if before.endswith(".") and not before.endswith("..."):
            continue
        if re.match(r"\s*:", code[match.end():]) and re.search(r"[{,]\s*$", before):
            continue
        names.add(match[0])
    return names


@pytest.mark.parametrize("kind", sorted(page.PAGES))
def test_each_script_declares_what_it_provides_and_uses(kind):
    headers = {header.name: header for header in page.scripts(kind)}
    texts = {name: (page.ASSETS / name).read_text(encoding="utf-8") for name in headers}
    entries = {entry for _, entry in page.PAGES.values()}
    assert set(headers) == {entry.name for entry in page.ASSETS.iterdir() if entry.name.endswith(".js")} - entries | {page.PAGES[kind][1]}
    provided_by = {name: script for script, header in headers.items() for name in header.provides}
    for name, header in headers.items():
        assert list(header.provides) == js_top_level(texts[name]), f"{name}: provides"
        code = js_code(texts[name])
        others = set(provided_by) - set(header.provides)
        assert sorted(header.uses) == sorted((js_read(code) - js_bound(code)) & others), f"{name}: uses"
    seen: set[str] = set()
    for header in page.scripts(kind):  # every used name provided by a script earlier on the page
        assert set(header.uses) <= seen, (header.name, set(header.uses) - seen)
        seen |= set(header.provides)
    assert page.scripts(kind)[-1].name == page.PAGES[kind][1]


def test_the_script_order_comes_from_the_declarations():
    header = page.ScriptHeader
    order = page.script_order([header("c.js", ("C",), ("A", "B")), header("b.js", ("B",), ("A",)),
                               header("a.js", ("A",), ())])
    assert [h.name for h in order] == ["a.js", "b.js", "c.js"]
    with pytest.raises(page.ViewerAssetsError, match="c.js uses D, which no script provides"):
        page.script_order([header("c.js", ("C",), ("D",))])
    with pytest.raises(page.ViewerAssetsError, match="a.js and b.js both provide 'A'"):
        page.script_order([header("a.js", ("A",), ()), header("b.js", ("A",), ())])
    with pytest.raises(page.ViewerAssetsError, match="a.js, b.js use each other's names in a cycle"):
        page.script_order([header("a.js", ("A",), ("B",)), header("b.js", ("B",), ("A",))])
    assert page.script_header("x.js", "// x\n// provides: A, B,\n//   C\n// uses:\n") == header("x.js", ("A", "B", "C"), ())
    with pytest.raises(page.ViewerAssetsError, match="x.js: expected one '// provides: ...' and one '// uses: ...' line"):
        page.script_header("x.js", "// provides: A\n")


def test_the_declarations_reader_finds_what_a_script_reads():
    code = js_code("""const a = `${b(`${c}`)} text ${d ? "e" : 'f'}`; // g
        function h(i, { j } = {}) { return i + j + k.l + m; } /* n */ const re = /o[/]p/g; q(...r);
        const s = { t: u, [v]: 1 }; w => x;""")
    one_letter = {chr(c) for c in range(ord("a"), ord("z") + 1)}
    assert (js_read(code) - js_bound(code)) & one_letter == {"b", "c", "d", "k", "m", "q", "r", "u", "v", "x"}
