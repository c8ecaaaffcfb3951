"""Screenshot of the viewer for the docs: the demo routine's page, headless Chromium at 1280x720
in the light theme, at the action keyframe of the first raise, saved as ``docs/viewer.png``;
with ``--comparison``, the comparison page of the demo's learner against the routine, its
first finding clicked, saved as ``docs/compare-viewer.png`` (at 1280x960).

    python scripts/screenshot_viewer.py [-o docs/viewer.png] [--width 1280] [--height 720] [--dark] [--comparison]

Needs Playwright (the ``test`` extra) and Chromium at ``/usr/bin/chromium`` (Debian's package).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import motionscope
from motionscope.demo import learner_routine, routine
from motionscope.io.atomic import atomic_output
from motionscope.view import write_comparison, write_viewer
from motionscope.viewer.headless import launch

REPO = Path(__file__).resolve().parents[1]
def first_raise_frame(truth, keyframes: list[dict]) -> int:
    """The action keyframe inside the demo's first movement (the first stretch's raise); if none
    is there, the movement's peak."""
    movement = truth.movements[0]
    inside = [k["frame"] for k in keyframes if k["kind"] == "action" and movement.start <= k["frame"] < movement.stop]
    return inside[0] if inside else movement.peak


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("-o", "--output", type=Path, default=None, help="default: docs/viewer.png or docs/compare-viewer.png")
    parser.add_argument("--width", type=int, default=1280)
    parser.add_argument("--height", type=int, default=None, help="default: 720, or 960 with --comparison")
    parser.add_argument("--comparison", action="store_true", help="the demo's learner against the routine: the comparison page")
    parser.add_argument("--dark", action="store_true", help="the dark theme instead of the light one")
    parser.add_argument("--full-page", action="store_true", help="the whole page, not only the viewport")
    args = parser.parse_args()
    args.output = args.output or REPO / "docs" / ("compare-viewer.png" if args.comparison else "viewer.png")
    args.height = args.height or (960 if args.comparison else 720)

    from playwright.sync_api import sync_playwright

    motion, truth = routine()
    problems: list[str] = []
    with tempfile.TemporaryDirectory(prefix="motionscope_viewer_") as folder:
        if args.comparison:
            comparison = motionscope.compare(motion, learner_routine()[0])
            page_path = write_comparison(comparison, Path(folder) / "compare.html", names=("demo.bvh", "learner.bvh"))
        else:
            page_path = write_viewer(motion, Path(folder) / "demo.html", name="demo.bvh")
        with sync_playwright() as playwright:
            browser = launch(playwright)
            context = browser.new_context(
                viewport={"width": args.width, "height": args.height},
                color_scheme="dark" if args.dark else "light",
            )
            page = context.new_page()
            page.on("pageerror", lambda error: problems.append(f"page error: {error}"))
            page.on("console", lambda message: message.type == "error" and problems.append(f"console: {message.text}"))
            page.goto(page_path.as_uri())
            page.wait_for_function("() => Boolean(window.motionscope && window.motionscope.ready)", timeout=30_000)
            if args.comparison:
                page.evaluate("() => motionscope.showFinding(0)")
                frame = page.evaluate("() => motionscope.frame")
            else:
                frame = first_raise_frame(truth, page.evaluate("() => motionscope.keyframes"))
                page.evaluate("(frame) => motionscope.seek(frame)", frame)
            page.evaluate("() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done)))")
            picture = page.screenshot(full_page=args.full_page)
            with atomic_output(args.output, "wb") as handle:  # the old picture stays whole on a crash
                handle.write(picture)
            browser.close()
    print(f"{args.output}: frame {frame} of {motion.frames}")
    if problems:
        print("\n".join(problems), file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
