"""Viewer benchmark: the interactive HTML page of a 10,000-frame, 31-joint take.

Generates the same CMU-style BVH as ``bench_load.py`` (10,000 frames at 120 fps, seed 2024) and
measures, for ``motionscope.viewer.write_viewer``:

* the page's size (goal: at most 6 MB, 6,000,000 bytes) and how much of it is the payload;
* the time to write it (keyframes, payload, HTML; medians of ``--runs`` after a warm-up), also
  as a ratio to ``motionscope.load`` of the same file;
* in headless Chromium (Debian's ``/usr/bin/chromium`` through Playwright, 1280x720, light
  theme, ``--disable-gpu`` as the tests run it), the time until the page is interactive: from
  navigation start (``performance.timeOrigin``) to ``window.motionscope.ready``, each run in a
  fresh browser context, read in the page by ``performance.now()`` as soon as ``ready`` is
  true (Playwright polls every millisecond);
* the draw time per frame: in the page, ``motionscope.seek(i)`` (which sets the frame and
  redraws every panel synchronously) timed with ``performance.now()`` over ``--draws`` frames
  spread evenly over the take, in the plain and the facing view; medians (goal: at most 4 ms),
  95th percentiles and maxima.

Then, against pybvh (``against_pybvh``): the first ``--clip-frames`` frames (300) of the same take
made into a page by ``write_viewer`` and by pybvh's ``bvhplot.render(bvh, "out.html")``
(matplotlib's jshtml player, frames pre-rendered as PNGs, at ``--pybvh-resolution``, 640x360),
both in this run: file to page, size, requests, time to ready and to show a frame, both pages
opened offline; as ratios pybvh / motionscope, and for the whole take only labelled estimates.

    python benchmarks/bench_viewer.py [--write-results]
"""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import re
import statistics
import sys
import tempfile
import time
from pathlib import Path

from bench_load import FPS, machine, write_cmu_bvh
from results import write_section
from timing import Spread, add_runs_option, goal, load_average, load_note, spread_time

import motionscope
from motionscope.keyframes import extract_keyframes
from motionscope.viewer import write_viewer
from motionscope.viewer.headless import launch

VIEWPORT = {"width": 1280, "height": 720}
SIZE_GOAL_BYTES = 6_000_000
DRAW_GOAL_MS = 4.0

READY = "() => (window.motionscope && window.motionscope.ready) ? performance.now() : false"
NAVIGATION = """() => {
    const [entry] = performance.getEntriesByType("navigation");
    return entry ? {dom_content_loaded_ms: entry.domContentLoadedEventEnd, load_ms: entry.loadEventEnd} : {};
}"""
DRAWS = """([count, view, on]) => {
    const ms = window.motionscope;
    ms.pause();
    ms[view] = on;
    const frames = ms.frames, times = [];
    ms.seek(0);
    for (let k = 0; k < count; k++) {
        const frame = Math.round((k * (frames - 1)) / Math.max(count - 1, 1));
        const start = performance.now();
        ms.seek(frame);
        times.push(performance.now() - start);
        if (ms.frame !== frame) throw new Error(`seek(${frame}) left the frame at ${ms.frame}`);
    }
    ms[view] = false;
    return times;
}"""
FIGURE_PX = "() => { const c = document.querySelector('#figure, #take-figure'); return [c.clientWidth, c.clientHeight]; }"

# pybvh's page: matplotlib's jshtml player, a global ``anim<id>`` made in a setTimeout after
# the page's script, showing base64 PNG frames in ``<img id="_anim_img<id>">``.
PYBVH_READY = """(id) => {
    const player = window["anim" + id], img = document.getElementById("_anim_img" + id);
    return (player && img && img.complete && img.naturalWidth > 0) ? performance.now() : false;
}"""
PYBVH_STEPS = """async (id) => {
    const player = window["anim" + id], img = document.getElementById("_anim_img" + id);
    player.pause_animation();
    const swap = [], decoded = [];
    for (let frame = 0; frame < player.frames.length; frame++) {
        const start = performance.now();
        player.set_frame(frame);
        swap.push(performance.now() - start);
        await img.decode();
        decoded.push(performance.now() - start);
        if (player.current_frame !== frame) throw new Error(`set_frame(${frame}) left ${player.current_frame}`);
    }
    return {swap, decoded, size: [img.naturalWidth, img.naturalHeight]};
}"""
PYBVH_ICONS = "() => [...document.querySelectorAll('.anim-buttons i')].map(i => i.getBoundingClientRect().width)"


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))]


def draw_summary(runs: list[list[float]]) -> tuple[Spread, float, float]:
    """Draw times (ms) of several page loads, each a list: the spread of the loads' medians, and
    the 95th percentile and the maximum of all the draws together."""
    pooled = [ms for run in runs for ms in run]
    return Spread.of(statistics.median(run) for run in runs), percentile(pooled, 0.95), max(pooled)


DRAW_COLUMNS = "ms: median [min-max of the page loads' medians] / p95 / max"
"""The heading of a draw-time cell written by ``draw_cell``."""


def draw_cell(summary: tuple[Spread, float, float]) -> str:
    median, p95, top = summary
    return f"{median:.2f} / {p95:.2f} / {top:.2f}"


def payload_bytes(page: str) -> int:
    match = re.search(r'<script type="application/json" id="motionscope-data">(.*?)</script>', page, re.S)
    return len(match.group(1).encode()) if match else 0


def external(url: str) -> bool:
    """A request that leaves the machine (the page itself is a file, its images data: URLs)."""
    return not url.startswith(("file:", "data:"))


VIEWS = {"plain": ("facing", False), "facing": ("facing", True)}
"""The views whose draws are timed: name -> (the ``window.motionscope`` switch, its value)."""


def browser_measures(html: Path, runs: int, draws: int, offline: bool = False, views: dict = VIEWS) -> dict:
    """``runs`` page loads (after a warm-up one) to ``motionscope.ready``, and in each loaded page
    ``draws`` ``seek`` draws in each of ``views`` (after a warm-up of the page's JIT and canvases);
    ``offline``: contexts with the network cut off (Playwright's ``offline``), so that a request
    out fails at once."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        browser = launch(playwright)
        version = browser.version
        interactive, navigation, errors, requests = [], [], [], set()
        timed: dict[str, list[list[float]]] = {name: [] for name in views}
        for run in range(runs + 1):  # the first is a warm-up (the browser's own start-up)
            context = browser.new_context(viewport=VIEWPORT, color_scheme="light", offline=offline)
            page = context.new_page()
            page.on("pageerror", lambda error: errors.append(str(error)))
            page.on("console", lambda message: message.type == "error" and errors.append(message.text))
            page.on("request", lambda request: external(request.url) and requests.add(request.url))
            page.goto(html.as_uri(), wait_until="commit")
            ready_ms = page.wait_for_function(READY, polling=1, timeout=120_000).json_value()
            if run:
                interactive.append(ready_ms)
                navigation.append(page.evaluate(NAVIGATION))
                page.evaluate(DRAWS, [min(draws, 60), *next(iter(views.values()))])  # warm-up: the JIT, the canvases' first use
                for name, view in views.items():
                    timed[name].append(page.evaluate(DRAWS, [draws, *view]))
            if run < runs:
                context.close()
        frames = page.evaluate("() => motionscope.frames")
        figure_px = page.evaluate(FIGURE_PX)
        context.close()
        browser.close()
    return {
        "chromium": version,
        "interactive_ms": interactive,
        "navigation": navigation,
        "draw_ms": timed,
        "frames": frames,
        "errors": errors,
        "requests": sorted(requests),
        "figure_px": figure_px,
    }


def pybvh_page_measures(html: Path, runs: int) -> dict:
    """pybvh's page in headless Chromium as ours is measured, in contexts with the network cut
    off: ``runs`` loads (after a warm-up) until its player exists and shows its first frame, the
    requests it makes, whether its buttons' icons are drawn and its Next button steps; in each
    load every frame stepped with the player's own ``set_frame``, timed until ``img.decode()``
    resolves, twice: first showing (the PNG decoded) and again (the decoded image cached)."""
    from playwright.sync_api import sync_playwright

    player_id = re.search(r'id="_anim_img([0-9a-f]+)"', html.read_text(encoding="utf-8")).group(1)
    with sync_playwright() as playwright:
        browser = launch(playwright)
        ready, navigation, errors, console_errors, requests, failed = [], [], [], [], set(), set()
        first, again = [], []
        for run in range(runs + 1):
            context = browser.new_context(viewport=VIEWPORT, color_scheme="light", offline=True)
            page = context.new_page()
            page.on("pageerror", lambda error: errors.append(str(error)))
            page.on("console", lambda message: message.type == "error" and console_errors.append(message.text))
            page.on("request", lambda request: external(request.url) and requests.add(request.url))
            page.on("requestfailed", lambda request: failed.add(f"{request.url}: {request.failure}"))
            page.goto(html.as_uri(), wait_until="commit")
            ready_ms = page.wait_for_function(PYBVH_READY, arg=player_id, polling=1, timeout=120_000).json_value()
            page.wait_for_load_state("load")
            if run:
                ready.append(ready_ms)
                navigation.append(page.evaluate(NAVIGATION))
                first.append(page.evaluate(PYBVH_STEPS, player_id))
                again.append(page.evaluate(PYBVH_STEPS, player_id))
            if run < runs:
                context.close()
        icons = page.evaluate(PYBVH_ICONS)
        page.click('button[title="Next frame"]')  # blank offline, but does it still work?
        button_steps = page.evaluate("(id) => window['anim' + id].current_frame", player_id) == 1
        context.close()
        browser.close()
    return {
        "ready_ms": ready,
        "navigation": navigation,
        "icon_widths": icons,
        "button_steps": button_steps,
        "first_ms": [steps["decoded"] for steps in first],
        "again_ms": [steps["decoded"] for steps in again],
        "swap_ms": [ms for steps in first for ms in steps["swap"]],
        "frame_px": first[0]["size"],
        "errors": errors,
        "console_errors": console_errors,
        "requests": sorted(requests),
        "failed": sorted(failed),
    }


def against_pybvh(args, folder: Path, full: dict) -> list[str]:
    """The section's pybvh comparison: both libraries' page of the same short clip, measured in
    this run; ``full`` holds motionscope's measures of the whole take, for the labelled estimates."""
    import matplotlib

    matplotlib.use("Agg")  # pybvh draws with pyplot; no window, as when rendering on a server
    import pybvh
    from pybvh import bvhplot

    clip = folder / "clip.bvh"
    write_cmu_bvh(clip, args.clip_frames)  # the same seed: the whole take's first frames
    ours, theirs = folder / "clip_motionscope.html", folder / "clip_pybvh.html"
    resolution = tuple(int(n) for n in args.pybvh_resolution.split("x"))

    def file_to_page(load, write, runs):
        """Spreads over ``runs`` (after a warm-up) of load, write(loaded) and both, timed in turn."""
        times = []
        for _ in range(runs + 1):
            start = time.perf_counter()
            loaded = load()
            middle = time.perf_counter()
            write(loaded)
            times.append((middle - start, time.perf_counter() - middle))
        return [Spread.of(t) for t in zip(*times[1:])] + [Spread.of(a + b for a, b in times[1:])]

    print(f"timing both libraries on the {args.clip_frames}-frame clip ...", file=sys.stderr, flush=True)
    ms_load, ms_write, ms_total = file_to_page(
        lambda: motionscope.load(clip), lambda motion: write_viewer(motion, ours), args.runs)
    py_load, py_write, py_total = file_to_page(
        lambda: pybvh.read_bvh_file(clip), lambda bvh: bvhplot.render(bvh, theirs, resolution=resolution), args.runs)

    page = theirs.read_text(encoding="utf-8")
    declared = int(re.search(r"var frames = new Array\((\d+)\)", page).group(1))
    embedded = re.findall(r'frames\[\d+\] = "data:image/png;base64,(.*?)"\n', page, re.S)
    if declared != args.clip_frames or len(embedded) != args.clip_frames:
        raise RuntimeError(f"pybvh's page has {len(embedded)} of {args.clip_frames} frames (embed_limit?)")
    interval_ms = float(re.search(r"new Animation\(frames, img_id, slider_id, ([\d.]+),", page).group(1))
    counted = [len(frame.replace("\\\n", "\n")) for frame in embedded]  # as matplotlib counts them
    limit_bytes = matplotlib.rcParams["animation.embed_limit"] * 1024 * 1024
    ms_size, py_size = ours.stat().st_size, theirs.stat().st_size

    print("timing both pages in Chromium, offline ...", file=sys.stderr, flush=True)
    mine = browser_measures(ours, args.runs, args.clip_frames, offline=True)
    other = pybvh_page_measures(theirs, args.runs)
    assert mine["frames"] == args.clip_frames, mine["frames"]

    med = statistics.median
    ms_ready, py_ready = Spread.of(mine["interactive_ms"]), Spread.of(other["ready_ms"])
    ms_loaded = Spread.of(n["load_ms"] for n in mine["navigation"])
    py_loaded = Spread.of(n["load_ms"] for n in other["navigation"])
    ms_draw = draw_summary(mine["draw_ms"]["plain"])
    py_first, py_again = draw_summary(other["first_ms"]), draw_summary(other["again_ms"])
    ratio = lambda a, b: f"{a.over(b):.1f}x" if b.low > 0 else "n/a"  # noqa: E731
    blank = sum(width == 0 for width in other["icon_widths"])
    per_frame_s = py_write.median / args.clip_frames
    per_frame_bytes = sum(len(f) for f in embedded) / len(embedded)
    kept = int(limit_bytes // statistics.mean(counted))
    network = lambda m: "none" if not m["requests"] else f"{len(m['requests'])}: {', '.join(m['requests'])}"  # noqa: E731
    w, h = resolution
    fw, fh = mine["figure_px"]
    return [
        "",
        "## Against pybvh",
        "",
        f"The first {args.clip_frames} frames ({args.clip_frames / FPS:g} s) of the same take "
        "(written by the same generator and seed, so the same frames), made into a page by each library "
        "in this run: motionscope `write_viewer(motion, out)` (robust keyframes extracted, as by "
        f"default) and pybvh {importlib.metadata.version('pybvh')} "
        f"`bvhplot.render(bvh, \"out.html\", resolution=({w}, {h}))`, its one HTML output: matplotlib's "
        f"jshtml player (matplotlib {matplotlib.__version__}, Agg), every frame drawn in Python and embedded as a "
        "base64 PNG. Its other arguments are the defaults (style \"paper\", camera \"front\", world "
        f"centring, the file's frame rate); {w}x{h} instead of its default 1920x1080 is a 16:9 frame "
        f"a little larger than motionscope's figure panel at this viewport ({fw}x{fh} CSS px; our "
        "page draws three more panels, the timeline and keyframe thumbnails). Python times are medians of "
        f"{args.runs} runs after a warm-up, each run timing the load and then the write; both pages "
        f"are opened {args.runs} times (after a warm-up) in Chromium as above, each in a fresh "
        "context with the network cut off (Playwright's `offline`), so that they are measured "
        "offline, and every frame is shown in each of them. In square brackets the spread over the runs (min-max). "
        "Ratios are pybvh's figure over motionscope's (above 1: motionscope is smaller or faster): the ratio of "
        "the medians, in brackets from pybvh's best run over our worst to its worst over our best.",
        "",
        "| measure | motionscope | pybvh | pybvh / motionscope |",
        "|---|---:|---:|---:|",
        f"| BVH file to page (load + write), s | {ms_total:.3f} | {py_total:.3f} | {ratio(py_total, ms_total)} |",
        f"| of which load (`motionscope.load`; `read_bvh_file`), s | {ms_load:.3f} | {py_load:.3f} | {ratio(py_load, ms_load)} |",
        f"| of which write (`write_viewer`; `render`), s | {ms_write:.3f} | {py_write:.3f} | {ratio(py_write, ms_write)} |",
        f"| page size, MB | {ms_size / 1e6:.2f} ({ms_size:,} bytes) | {py_size / 1e6:.2f} ({py_size:,} bytes) "
        f"| {py_size / ms_size:.1f}x |",
        f"| requests to the network when opened | {network(mine)} | {network(other)} | |",
        f"| navigation start to ready, ms | {ms_ready:.0f} | {py_ready:.0f} | {ratio(py_ready, ms_ready)} |",
        f"| navigation start to the load event, ms | {ms_loaded:.0f} | {py_loaded:.0f} | {ratio(py_loaded, ms_loaded)} |",
        f"| one frame in the browser, first showing, {DRAW_COLUMNS} | {draw_cell(ms_draw)} "
        f"| {draw_cell(py_first)} | {ratio(py_first[0], ms_draw[0])} |",
        f"| the same frame shown again, {DRAW_COLUMNS} | {draw_cell(ms_draw)} (redrawn) "
        f"| {draw_cell(py_again)} | {ratio(py_again[0], ms_draw[0])} |",
        "",
        "- Ready: ours is `window.motionscope.ready`; pybvh's, its player object (`anim<id>`, made "
        "in a `setTimeout` after the page's script) existing and its first frame's image decoded.",
        f"- Offline: ours asked for {', '.join(mine['requests']) or 'nothing outside its file'}; pybvh's page asks for "
        f"{', '.join(other['requests']) or 'nothing'} (matplotlib's jshtml template links Font Awesome 4.4.0 "
        f"for its button icons). With the network cut off it fails ({'; '.join(other['failed']) or 'no failure'}) "
        f"and the page otherwise works (its frames show and step), but {blank} of its "
        f"{len(other['icon_widths'])} buttons are blank (their icons 0 px wide); a click on the blank "
        f"Next frame button {'still steps' if other['button_steps'] else 'does NOT step'}. Online it "
        "is a third-party request at every opening, and the player's script comes after the "
        "stylesheet, which Chromium loads before it runs the script: the page is ready no sooner than "
        "the CDN answers (not measured: this run is offline). JavaScript errors: ours "
        f"{len(mine['errors'])}, pybvh's {len(other['errors'])}; console errors over pybvh's "
        f"{args.runs + 1} loads: {len(other['console_errors'])}"
        + (f" ({'; '.join(sorted(set(other['console_errors'])))})" if other["console_errors"] else "") + ".",
        f"- Per frame the two pages do different work. Ours draws the frame from its data: `seek(i)` "
        "(plain view), timed as above, redraws every panel, every time. pybvh's frames were drawn "
        f"by matplotlib in Python while writing ({per_frame_s * 1e3:.0f} ms a frame at {w}x{h}: the "
        "write time over the frames); in the page, `set_frame(i)` only swaps the image's `src` "
        f"(median {med(other['swap_ms']):.2f} ms), and the row is that until `img.decode()` resolves, over "
        f"all {args.clip_frames} frames in order: the first showing decodes the PNG ({other['frame_px'][0]}x"
        f"{other['frame_px'][1]}), a second pass finds it decoded. So the ratios compare showing a frame, "
        "not drawing one; at 0.1 ms (Chromium's timer resolution) the medians are coarse. Neither "
        "includes painting to the screen. pybvh's frames are fixed: one camera, no other view.",
        f"- Playback rate: matplotlib keeps the frame interval in whole milliseconds, so pybvh's page "
        f"steps every {interval_ms:g} ms, {1000 / interval_ms:g} fps for this {FPS:g} fps take.",
        f"- **Estimates, not measured**, for the whole {args.frames:,}-frame take, from the clip's "
        f"per-frame figures (assuming pybvh's cost and its PNGs' size per frame stay as on the clip): "
        f"pybvh's write about {per_frame_s * args.frames:.0f} s ({per_frame_s * 1e3:.0f} ms x {args.frames:,}) "
        f"against motionscope's {full['write_s'].median:.3f} s measured above (about "
        f"{per_frame_s * args.frames / full['write_s'].median:,.0f}x), and its page about "
        f"{per_frame_bytes * args.frames / 1e6:.0f} MB ({per_frame_bytes / 1e3:.1f} kB a frame) against "
        f"{full['size'] / 1e6:.2f} MB (about {per_frame_bytes * args.frames / full['size']:.0f}x). But with "
        f"matplotlib's default `animation.embed_limit` ({matplotlib.rcParams['animation.embed_limit']:g} MB) "
        f"its page would keep only about the first {kept:,} frames ({kept / FPS:.0f} s) "
        "and drop the rest, with a logged warning, unless the limit is raised.",
        f"- pybvh {importlib.metadata.version('pybvh')}, matplotlib {matplotlib.__version__}.",
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=10_000)
    add_runs_option(parser, what="timed runs in Python and page loads in the browser")
    parser.add_argument("--draws", type=int, default=600, help="frames timed with seek(), spread over the take")
    parser.add_argument("--clip-frames", type=int, default=300, help="the clip both libraries make a page of")
    parser.add_argument("--pybvh-resolution", default="640x360", help="pybvh's frame size, WIDTHxHEIGHT")
    parser.add_argument("--write-results", action="store_true", help="write the section of benchmarks/RESULTS.md")
    args = parser.parse_args()
    start_load = load_average()
    with tempfile.TemporaryDirectory(prefix="bench_viewer_") as folder:
        folder = Path(folder)
        bvh = folder / "bench.bvh"
        write_cmu_bvh(bvh, args.frames)
        html = folder / "bench.html"
        print("timing load and write_viewer ...", file=sys.stderr, flush=True)
        fresh = lambda: motionscope.load(bvh)  # noqa: E731  (loaded untimed, nothing cached yet)
        load_s = spread_time(lambda _: motionscope.load(bvh), args.runs)
        write_s = spread_time(lambda motion: write_viewer(motion, html), args.runs, fresh)
        keyframes_s = spread_time(lambda motion: extract_keyframes(motion, "robust"), args.runs, fresh)
        motion = motionscope.load(bvh)
        keys = extract_keyframes(motion, "robust")
        write_given_keys_s = spread_time(lambda motion: write_viewer(motion, html, keyframes=keys), args.runs, fresh)
        page = html.read_text(encoding="utf-8")
        size, payload = html.stat().st_size, payload_bytes(page)
        joints = len(motion.joint_names)
        print("timing the page in Chromium ...", file=sys.stderr, flush=True)
        measured = browser_measures(html, args.runs, args.draws)
        comparison = against_pybvh(args, folder, {"write_s": write_s, "size": size})
        note = load_note(start_load)

    assert measured["frames"] == motion.frames, measured["frames"]
    info = machine()
    interactive = Spread.of(measured["interactive_ms"])
    dcl = statistics.median(n["dom_content_loaded_ms"] for n in measured["navigation"])
    draws = {view: draw_summary(runs) for view, runs in measured["draw_ms"].items()}
    lines = [
        "# Viewer benchmark",
        "",
        f"`python benchmarks/bench_viewer.py {' '.join(sys.argv[1:])}`, {info['date']}: the viewer page "
        f"(`motionscope.viewer.write_viewer`) of a generated {args.frames:,}-frame, 31-joint CMU-style BVH "
        f"(as in `bench_load.py`; {joints} joints with the end sites, {motion.fps:g} fps, "
        f"{len(keys.frames)} robust keyframes). Times in Python are medians of {args.runs} runs after "
        "a warm-up; in the browser, headless Chromium at 1280x720 with `--disable-gpu` (software "
        f"canvas), {args.runs} page loads each in a fresh context after a warm-up one, the draws timed in each. "
        "In square brackets the spread over the runs (min-max). " + note,
        "",
        "| measure | value | goal |",
        "|---|---:|---|",
        f"| page size | {size / 1e6:.2f} MB ({size:,} bytes; payload {payload / 1e6:.2f} MB) "
        f"| <= 6 MB: {'met' if size <= SIZE_GOAL_BYTES else 'NOT met'} |",
        f"| write the page (keyframes, payload, HTML), s | {write_s:.3f} ({write_s.over(load_s):.1f}x load) | |",
        f"| of which robust keyframes, s | {keyframes_s:.3f} ({keyframes_s.over(load_s):.1f}x load) | |",
        f"| write the page with the keyframes given, s | {write_given_keys_s:.3f} ({write_given_keys_s.over(load_s):.1f}x load) | |",
        f"| motionscope.load of the same file, s | {load_s:.3f} (1.0x) | |",
        f"| navigation start to `motionscope.ready`, ms | {interactive:.0f} (DOMContentLoaded {dcl:.0f}) | |",
        *[
            f"| draw one frame (`seek`), {view} view, {DRAW_COLUMNS} | "
            f"{draw_cell(summary)} | median <= 4 ms: {goal(summary[0], DRAW_GOAL_MS)} |"
            for view, summary in draws.items()
        ],
        "",
        f"- **Goals: page at most 6 MB: {'met' if size <= SIZE_GOAL_BYTES else 'NOT met'}; "
        "median draw at most 4 ms: " + "; ".join(f"{view} view {goal(summary[0], DRAW_GOAL_MS)}" for view, summary in draws.items())
        + ".**",
        "- Write: `write_viewer(motion, out)` on a motion just loaded (untimed, so nothing is "
        "cached: the orientations it needs are computed in the time), so it counts the robust "
        "keyframes it extracts by default, the payload's features and the HTML; the next row is "
        "the keyframes alone, the one after the page with the keyframes given. `motionscope view` "
        "costs about load + write.",
        f"- Draw: in each page load, `seek(i)` for {args.draws} frames spread evenly over the take (so every draw is of "
        "another pose), timed in the page with `performance.now()` (Chromium coarsens it to 0.1 ms "
        "without cross-origin isolation); it redraws every panel (figure, direction sphere, "
        "frontal plane, timeline cursor) before it returns.",
        f"- Browser errors while measuring: {len(measured['errors'])}"
        + (f" ({'; '.join(measured['errors'][:3])})" if measured["errors"] else "")
        + f"; requests to the network: {len(measured['requests'])}.",
        f"- motionscope {importlib.metadata.version('motionscope')}; Chromium {measured['chromium']} "
        f"(Debian), Playwright {importlib.metadata.version('playwright')}; Python {info['python']}, "
        f"numpy {info['numpy']}, scipy {info['scipy']}, pyarrow {info['pyarrow']}.",
        f"- {info['cpu']} ({info['simd']}), {info['cores']} cores, {info['ram_gib']:.1f} GiB RAM; {info['os']}.",
        *comparison,
        "",
    ]
    text = "\n".join(lines)
    print(text)
    print(json.dumps({"interactive_ms": measured["interactive_ms"]}), file=sys.stderr)
    if args.write_results:
        write_section(text)


if __name__ == "__main__":
    main()
