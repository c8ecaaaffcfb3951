"""The viewer's controls in headless Chromium: mouse and touch gestures on the 3-D view, the
loop, the playback speed, the themes and the layout at desktop and tablet sizes."""

from __future__ import annotations

import re
from contextlib import contextmanager
from itertools import pairwise

import numpy as np
import pytest

import motionscope
from motionscope.demo import routine
from motionscope.features.directions import angular_speed, hand_direction
from motionscope.features.facing import facing_heading
from motionscope.viewer import write_viewer
from tests.conftest import ViewerPage


@pytest.fixture(scope="module")
def demo_page(tmp_path_factory):
    motion, _ = routine()
    return write_viewer(motion, tmp_path_factory.mktemp("viewer") / "demo.html")


def camera(viewer) -> dict:
    return viewer.evaluate("() => window.motionscope.camera")


def centre_of(viewer, selector: str) -> tuple[float, float]:
    box = viewer.page.locator(selector).bounding_box()
    return box["x"] + box["width"] / 2, box["y"] + box["height"] / 2


def test_mouse_orbits_zooms_and_pans_the_figure(page_for, demo_page):
    viewer = page_for(demo_page)
    mouse, (x, y) = viewer.page.mouse, centre_of(viewer, "#figure")
    before = camera(viewer)
    mouse.move(x, y)
    mouse.down()
    mouse.move(x + 80, y + 30, steps=5)
    mouse.up()
    orbited = camera(viewer)
    assert orbited["azimuth"] < before["azimuth"] and orbited["elevation"] > before["elevation"]
    mouse.wheel(0, -300)
    viewer.page.wait_for_function(f"() => window.motionscope.camera.distance < {orbited['distance']}")
    mouse.move(x, y)
    mouse.down(button="right")
    mouse.move(x + 60, y, steps=4)
    mouse.up(button="right")
    assert camera(viewer)["pan"] != orbited["pan"]
    viewer.page.dblclick("#figure")
    assert camera(viewer)["distance"] == pytest.approx(before["distance"]) and camera(viewer)["pan"] == [0, 0, 0]
    assert not viewer.problems


def touch(session, kind: str, points: list[tuple[float, float]]) -> None:
    session.send("Input.dispatchTouchEvent", {
        "type": kind,
        "touchPoints": [{"x": x, "y": y, "id": i} for i, (x, y) in enumerate(points)],
    })


@contextmanager
def on_a_tablet(browser, page, viewport: tuple[int, int]):
    """``(viewer, session)``: ``page`` open in a touch context, and a CDP session for touches."""
    context = browser.new_context(viewport={"width": viewport[0], "height": viewport[1]}, has_touch=True, is_mobile=True)
    try:
        viewer = ViewerPage(context.new_page())
        viewer.goto(page)
        yield viewer, context.new_cdp_session(viewer.page)
    finally:
        context.close()


def test_touch_orbits_with_one_finger_and_pinch_zooms_with_two(browser, demo_page):
    with on_a_tablet(browser, demo_page, (1024, 768)) as (viewer, session):
        x, y = centre_of(viewer, "#figure")
        before = camera(viewer)
        touch(session, "touchStart", [(x, y)])
        for step in range(1, 6):
            touch(session, "touchMove", [(x + 12 * step, y)])
        touch(session, "touchEnd", [])
        orbited = camera(viewer)
        assert orbited["azimuth"] < before["azimuth"] - 0.2
        touch(session, "touchStart", [(x - 20, y), (x + 20, y)])
        for step in range(1, 6):
            touch(session, "touchMove", [(x - 20 - 15 * step, y), (x + 20 + 15 * step, y)])
        touch(session, "touchEnd", [])
        pinched = camera(viewer)
        # Spreading two fingers from 40 to 190 px apart brings the camera that much closer.
        assert pinched["distance"] == pytest.approx(orbited["distance"] * 40 / 190, rel=0.05)
        assert pinched["azimuth"] == pytest.approx(orbited["azimuth"])
        assert not viewer.problems


FAKE_CLOCK = """(() => {
    // The page's clock, driven by the test: performance.now() and requestAnimationFrame only
    // move when window.fakeClock.advance(ms) is called.
    let now = 1000, queue = [], next = 0;
    performance.now = () => now;
    window.requestAnimationFrame = (callback) => { queue.push([++next, callback]); return next; };
    window.cancelAnimationFrame = (id) => { queue = queue.filter(([queued]) => queued !== id); };
    window.fakeClock = {
        advance(ms) { now += ms; const due = queue; queue = []; for (const [, callback] of due) callback(now); },
        get waiting() { return queue.length; },
    };
})();"""


@pytest.fixture
def clocked_page(browser, demo_page):
    """The demo's viewer with a clock the test moves (``FAKE_CLOCK``)."""
    context = browser.new_context(viewport={"width": 1280, "height": 720})
    context.add_init_script(FAKE_CLOCK)
    viewer = ViewerPage(context.new_page())
    viewer.goto(demo_page)
    yield viewer
    context.close()


def ticks(viewer, count: int, ms: float) -> list[int]:
    """The frame after each of ``count`` animation frames ``ms`` apart."""
    return viewer.evaluate("""([count, ms]) => {
        const frames = [];
        for (let i = 0; i < count; i++) { window.fakeClock.advance(ms); frames.push(window.motionscope.frame); }
        return frames;
    }""", [count, ms])


@pytest.mark.parametrize("speed", [0.25, 0.5, 1, 1.5, 2])
def test_playback_advances_the_frames_the_clock_and_speed_give(clocked_page, speed):
    viewer = clocked_page
    viewer.page.select_option("#speed", str(speed))
    fps = viewer.evaluate("() => window.motionscope.fps")
    viewer.evaluate("() => { window.motionscope.seek(10); window.motionscope.play(); }")
    seen = ticks(viewer, 60, 1000 / 60)  # one second of 60 Hz animation frames
    # frame = start + floor(elapsed s * fps * speed), whatever the tick rate: no drift, no skip.
    assert seen == [10 + int(np.floor((k + 1) / 60 * fps * speed + 1e-9)) for k in range(60)]
    late = ticks(viewer, 1, 500)  # a stalled tab: playback catches up, it does not slow down
    assert late == [10 + int(np.floor(1.5 * fps * speed + 1e-9))]
    viewer.evaluate("() => window.motionscope.pause()")
    assert ticks(viewer, 5, 100) == late * 5 and viewer.evaluate("() => window.fakeClock.waiting") == 0
    assert not viewer.problems


def test_playback_stops_at_the_last_frame(clocked_page):
    viewer = clocked_page
    last = viewer.evaluate("() => window.motionscope.frames") - 1
    viewer.evaluate(f"() => {{ window.motionscope.seek({last - 3}); window.motionscope.play(); }}")
    assert ticks(viewer, 4, 1000 / 30) == [last - 2, last - 1, last, last]
    assert viewer.evaluate("() => window.motionscope.playing") is False
    assert not viewer.problems


def test_a_loop_keeps_playback_inside_it_and_l_loops_the_segment(clocked_page):
    viewer = clocked_page
    statics = [k["frame"] for k in viewer.evaluate("() => window.motionscope.keyframes") if k["kind"] == "static"]
    viewer.evaluate(f"() => window.motionscope.seek({statics[1] + 3})")
    viewer.page.keyboard.press("l")
    assert viewer.evaluate("() => window.motionscope.loop") == [statics[1], statics[2]]
    viewer.page.keyboard.press("Escape")
    assert viewer.evaluate("() => window.motionscope.loop") is None
    start = statics[1]
    viewer.evaluate(f"() => {{ window.motionscope.loop = [{start}, {start + 8}]; window.motionscope.seek({start}); window.motionscope.play(); }}")
    fps = viewer.evaluate("() => window.motionscope.fps")
    seen = ticks(viewer, 30, 1000 / fps)  # a frame a tick: 30 frames through a 9-frame loop
    assert seen == [start + (k + 1) % 9 for k in range(30)]  # the overshoot kept: no stutter
    assert not viewer.problems


def test_themes_follow_the_system(browser, demo_page):
    looks = {}
    for scheme in ("light", "dark"):
        context = browser.new_context(viewport={"width": 1280, "height": 720}, color_scheme=scheme)
        try:
            viewer = ViewerPage(context.new_page())
            viewer.goto(demo_page)
            looks[scheme] = viewer.evaluate("""() => {
                const luminance = (css) => {
                    const [r, g, b] = css.match(/\\d+/g).map(Number);
                    return 0.2126 * r + 0.7152 * g + 0.0722 * b;
                };
                return {
                    page: luminance(getComputedStyle(document.body).backgroundColor),
                    text: luminance(getComputedStyle(document.body).color),
                };
            }""")
            assert not viewer.problems
        finally:
            context.close()
    assert looks["light"]["page"] > looks["light"]["text"] + 100
    assert looks["dark"]["text"] > looks["dark"]["page"] + 100


@pytest.mark.parametrize("viewport", [(1280, 720), (1024, 768), (768, 1024)])
def test_every_panel_is_visible_and_nothing_spills_sideways(page_for, demo_page, viewport):
    viewer = page_for(demo_page, viewport=viewport)
    layout = viewer.evaluate("""() => ({
        scrollWidth: document.documentElement.scrollWidth,
        boxes: Object.fromEntries(["#figure", "#sphere", "#frontal", "#timeline-canvas", "#strip", "#controls"]
            .map((s) => { const r = document.querySelector(s).getBoundingClientRect(); return [s, [r.width, r.height]]; })),
        smallestFont: Math.min(...[...document.querySelectorAll("body *")]
            .filter((e) => e.childNodes.length && [...e.childNodes].some((n) => n.nodeType === 3 && n.textContent.trim()))
            .map((e) => parseFloat(getComputedStyle(e).fontSize))),
    })""")
    assert layout["scrollWidth"] <= viewport[0], layout
    for selector, (width, height) in layout["boxes"].items():
        assert width >= 200 and height >= 28, (selector, width, height)
    assert layout["boxes"]["#figure"][1] >= 220, layout
    assert layout["smallestFont"] >= 10, layout
    if viewport == (1280, 720):  # the panels and the timeline fit the first screen
        timeline_bottom = viewer.evaluate("() => document.querySelector('#timeline').getBoundingClientRect().bottom")
        assert timeline_bottom <= 720


def test_keyframe_markers_share_the_timeline_without_overlapping(page_for, data_dir, tmp_path):
    page = write_viewer(motionscope.load(data_dir / "asf_amc/cmu/01_01.amc"), tmp_path / "01_01.html")
    for viewport in ((1280, 720), (768, 1024)):
        viewer = page_for(page, viewport=viewport)
        boxes = viewer.evaluate("""() => [...document.querySelectorAll("#markers .marker")]
            .map((b) => { const r = b.getBoundingClientRect(); return [r.left, r.right, Number(b.dataset.frame)]; })""")
        assert len(boxes) == len(viewer.evaluate("() => window.motionscope.keyframes"))
        overlaps = [(a[2], b[2]) for a, b in pairwise(boxes) if b[0] < a[1] - 0.5]
        crowded = sum(b[1] - b[0] < 14 for b in boxes)
        # Markers narrow where keyframes crowd (to 6 px at the least), and only there.
        assert not overlaps or all(b[1] - b[0] <= 6.5 for b in boxes if b[2] in {f for pair in overlaps for f in pair}), overlaps
        assert crowded < len(boxes), "every marker shrank, not only the crowded ones"


def readout_numbers(viewer, selector: str) -> list[float]:
    text = viewer.page.locator(selector).inner_text()
    return [float(n.replace("−", "-")) for n in re.findall(r"[−+-]?\d+(?:\.\d+)?", text)]


def test_the_turning_speed_is_python_s_angular_speed(page_for, data_dir, tmp_path):
    motion = motionscope.load(data_dir / "bvh/cmu/01_01.bvh")
    right, left = (angular_speed(hand_direction(motion, side), motion.fps) for side in ("right", "left"))
    viewer = page_for(write_viewer(motion, tmp_path / "take.html"))
    for frame in np.linspace(1, motion.frames - 1, 25).astype(int):
        viewer.evaluate(f"() => window.motionscope.seek({frame})")
        shown = readout_numbers(viewer, "#sphere-readout")
        # Shown to the degree per second; directions travel as int16 steps of 1/32767.
        assert shown == pytest.approx([right[frame], left[frame]], abs=1.0), frame
    assert "relative to the room" in viewer.page.locator("#sphere-readout").inner_text()


def test_the_figure_stays_inside_its_view_at_every_keyframe(page_for, demo_page):
    viewer = page_for(demo_page)
    for key in viewer.evaluate("() => window.motionscope.keyframes"):
        viewer.evaluate(f"() => window.motionscope.seek({key['frame']})")
        # The figure's top rows and side columns hold nothing: no bone, arrow or head is cut off.
        edges = viewer.evaluate("""() => {
            const canvas = document.querySelector("#figure"), ctx = canvas.getContext("2d");
            const band = Math.round(4 * devicePixelRatio);
            const opaque = (x, y, w, h) => ctx.getImageData(x, y, w, h).data.filter((_, i) => i % 4 === 3 && _ > 0).length;
            return [opaque(0, 0, canvas.width, band), opaque(0, 0, band, canvas.height / 2),
                    opaque(canvas.width - band, 0, band, canvas.height / 2)];
        }""")
        assert edges == [0, 0, 0], (key, edges)


def test_face_front_keeps_the_side_the_body_is_seen_from(page_for, data_dir, tmp_path):
    motion = motionscope.load(data_dir / "bvh/cmu/01_01.bvh")
    heading = facing_heading(motion, "per_frame")
    viewer = page_for(write_viewer(motion, tmp_path / "take.html"))
    frame = 1000
    viewer.evaluate(f"() => window.motionscope.seek({frame})")
    before = camera(viewer)["azimuth"]
    viewer.page.keyboard.press("f")
    after = camera(viewer)["azimuth"]
    # Facing front turns the body by -heading; the camera turns with it.
    assert after == pytest.approx(before - heading[frame], abs=1e-4)
    viewer.page.keyboard.press("f")
    assert camera(viewer)["azimuth"] == pytest.approx(before, abs=1e-4)


def test_the_current_keyframe_is_the_last_one_passed(page_for, demo_page):
    viewer = page_for(demo_page)
    keys = [k["frame"] for k in viewer.evaluate("() => window.motionscope.keyframes")]
    current = "() => [document.querySelector('#markers [aria-current]')?.dataset.frame, document.querySelector('#strip [aria-current]')?.dataset.frame]"
    viewer.evaluate(f"() => window.motionscope.seek({keys[3] + 2})")
    assert viewer.evaluate(current) == [str(keys[3])] * 2
    viewer.evaluate(f"() => window.motionscope.seek({keys[0] - 1})")
    assert viewer.evaluate(current) == [None, None]


def test_l_at_the_last_frame_loops_the_last_segment(page_for, tmp_path):
    from motionscope.keyframes import Keyframes

    motion, _ = routine()
    last = motion.frames - 1
    keys = Keyframes("robust", motion.fps, motion.frames, [10, 50, last], ("static",) * 3, [1.0] * 3)
    viewer = page_for(write_viewer(motion, tmp_path / "take.html", keyframes=keys))
    viewer.page.keyboard.press("End")
    viewer.page.keyboard.press("l")
    assert viewer.evaluate("() => window.motionscope.loop") == [50, last]  # a static keyframe ends the take
    viewer.page.keyboard.press("l")
    viewer.evaluate("() => window.motionscope.seek(5)")
    viewer.page.keyboard.press("l")
    assert viewer.evaluate("() => window.motionscope.loop") == [0, 10]  # the take's start bounds the first


def test_pose_refuses_a_frame_that_is_not_one(page_for, demo_page):
    viewer = page_for(demo_page)
    for bad in ("2.5", "-1", "100000"):
        message = viewer.evaluate(f"() => {{ try {{ window.motionscope.pose({bad}); return null; }} catch (e) {{ return e.message; }} }}")
        assert message and "expected a whole frame number" in message, bad
    assert not viewer.problems


def test_a_swipe_over_the_plots_scrolls_the_page_on_a_tablet(browser, demo_page):
    with on_a_tablet(browser, demo_page, (768, 1024)) as (viewer, session):
        x, y = centre_of(viewer, "#frontal")
        touch(session, "touchStart", [(x, y)])
        for step in range(1, 8):
            touch(session, "touchMove", [(x, y - 30 * step)])
        touch(session, "touchEnd", [])
        viewer.page.wait_for_function("() => window.scrollY > 50")


def test_keyboard_users_keep_the_controls_own_keys(page_for, demo_page):
    viewer = page_for(demo_page)
    viewer.page.focus("#facing")
    viewer.page.keyboard.press(" ")
    assert viewer.evaluate("() => [window.motionscope.facing, window.motionscope.playing]") == [True, False]
    tab_stops = viewer.evaluate("() => document.querySelectorAll('#strip .thumb[tabindex=\"0\"], #markers .marker[tabindex=\"0\"]').length")
    assert tab_stops == 1  # the strip is one tab stop; arrows move within it
    viewer.page.focus("#strip .thumb[tabindex='0']")
    viewer.page.keyboard.press("ArrowRight")
    focused = viewer.evaluate("() => document.activeElement.dataset.frame")
    second = viewer.evaluate("() => document.querySelectorAll('#strip .thumb')[1].dataset.frame")
    assert focused == second and viewer.evaluate("() => window.motionscope.frame") == 0


@pytest.mark.parametrize("name", ["take {{script}}.bvh", "x{{style}}{{payload}}.bvh", "{{title}}"])
def test_a_name_holding_the_template_s_markers_stays_a_name(tmp_path, name):
    import html as markup
    import json

    motion, _ = routine()
    page = write_viewer(motion, tmp_path / "take.html", name=name).read_text()
    title = re.search(r"<title>(.*?)</title>", page, re.S).group(1)
    assert markup.unescape(title) == f"{name} · motionscope"
    data = re.search(r'id="motionscope-data">(.*?)</script>', page, re.S).group(1)
    assert json.loads(data)["name"] == name
    assert page.count("<style>") == 1 and page.count('id="motionscope-data"') == 1


TEXT_RECORDER = """(() => {
    // Every text drawn on a canvas, with where its box lies in the canvas's own pixels.
    window.drawnTexts = [];
    const fillText = CanvasRenderingContext2D.prototype.fillText;
    CanvasRenderingContext2D.prototype.fillText = function (text, x, y, ...rest) {
        const width = this.measureText(text).width, align = this.textAlign;
        const left = align === "right" || align === "end" ? x - width : align === "center" ? x - width / 2 : x;
        const t = this.getTransform();
        window.drawnTexts.push({ canvas: this.canvas.id, text: String(text), left: t.a * left + t.e,
            right: t.a * (left + width) + t.e, canvasWidth: this.canvas.width });
        return fillText.call(this, text, x, y, ...rest);
    };
})();"""


@pytest.mark.parametrize("viewport", [(1280, 720), (768, 1024)])
@pytest.mark.parametrize("take", ["demo", "hdm05"])
def test_every_label_drawn_on_a_panel_lies_inside_it(browser, demo_page, data_dir, tmp_path, viewport, take):
    if take == "hdm05":
        folder = data_dir / "asf_amc/hdm05"
        motion = motionscope.load(folder / "HDM_bd_depositFloorR_001_120.amc", skeleton=folder / "HDM_bd.asf")
        path = write_viewer(motion, tmp_path / "hdm05.html")
    else:
        path = demo_page
    context = browser.new_context(viewport={"width": viewport[0], "height": viewport[1]})
    try:
        context.add_init_script(TEXT_RECORDER)
        viewer = ViewerPage(context.new_page())
        viewer.goto(path)
        frames = viewer.evaluate("() => window.motionscope.frames")
        texts = []
        for frame in (0, frames // 3, frames // 2, frames - 1):  # hands level, apart, either higher
            texts += viewer.evaluate(f"() => {{ window.drawnTexts = []; window.motionscope.seek({frame}); return window.drawnTexts; }}")
        assert any(t["text"] == "Δz" for t in texts)
        outside = [t for t in texts if t["canvas"] and (t["left"] < 0 or t["right"] > t["canvasWidth"] + 0.5)]
        assert not outside, outside[:5]
        assert not viewer.problems
    finally:
        context.close()


FIGURE_LUMINANCE = """() => {
    // The figure canvas composited over its panel's colour: (width, height, luminance 0..255 per pixel).
    const canvas = document.getElementById("figure"), { width, height } = canvas;
    const data = canvas.getContext("2d").getImageData(0, 0, width, height).data;
    const css = getComputedStyle(document.documentElement);
    const rgb = (name) => {
        const probe = document.createElement("div");
        probe.style.color = css.getPropertyValue(name); document.body.append(probe);
        const value = getComputedStyle(probe).color.match(/[\\d.]+/g).map(Number); probe.remove();
        return value;
    };
    const panel = rgb("--panel"), bone = rgb("--bone");
    const lum = ([r, g, b]) => 0.2126 * r + 0.7152 * g + 0.0722 * b;
    const out = new Array(width * height);
    for (let i = 0; i < width * height; i++) {
        const a = data[4 * i + 3] / 255;
        out[i] = lum([0, 1, 2].map((c) => a * data[4 * i + c] + (1 - a) * panel[c]));
    }
    return { width, height, pixels: out, panel: lum(panel), bone: lum(bone) };
}"""


@pytest.mark.parametrize("scheme", ["light", "dark"])
def test_the_floor_shadow_is_faint_and_soft_not_a_second_figure(browser, data_dir, tmp_path, scheme):
    folder = data_dir / "asf_amc/hdm05"  # where the crisp shadow read as a second figure
    motion = motionscope.load(folder / "HDM_bd_depositFloorR_001_120.amc", skeleton=folder / "HDM_bd.asf")
    path = write_viewer(motion, tmp_path / "hdm05.html")
    images = {}
    for shadow in (True, False):
        context = browser.new_context(viewport={"width": 1280, "height": 720}, color_scheme=scheme)
        try:
            if not shadow:  # the same page with the shadow's colour made transparent
                context.add_init_script("""new MutationObserver((_, observer) => {
                    if (!document.documentElement) return;
                    document.documentElement.style.setProperty("--shadow", "transparent");
                    observer.disconnect();
                }).observe(document, { childList: true });""")
            viewer = ViewerPage(context.new_page())
            viewer.goto(path)
            viewer.evaluate("() => window.motionscope.seek(200)")
            images[shadow] = viewer.evaluate(FIGURE_LUMINANCE)
            assert not viewer.problems
        finally:
            context.close()
    shape = (images[True]["height"], images[True]["width"])
    lit, dark = (np.asarray(images[s]["pixels"]).reshape(shape) for s in (False, True))
    darkening = lit - dark  # what the shadow adds
    contrast = abs(images[True]["panel"] - images[True]["bone"])  # the bones against the panel
    assert darkening.max() > 0.02 * contrast, "no shadow drawn"
    assert darkening.max() < 0.25 * contrast, darkening.max() / contrast  # faint beside the bones
    # Soft: no hard edge, no line to read as a bone, between neighbouring pixels where nothing
    # else (a bone, an arrow, the grid) is drawn.
    bare = np.abs(lit - images[True]["panel"]) < 1
    pairs = bare[:, 1:] & bare[:, :-1]
    steps = np.abs(np.diff(darkening, axis=1))[pairs].max()
    assert steps < 0.05 * contrast, steps / contrast
