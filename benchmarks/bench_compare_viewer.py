"""Comparison page benchmark: ``compare --html`` (``motionscope.view.write_comparison``) of two
generated 10,000-frame takes, and of the demo pair.

The takes are the seeded CMU-style BVH of ``bench_load.py`` (10,000 frames at 120 fps, 31
joints), seeds 2024 (the reference) and 2025 (the take), as in ``bench_compare.py``. Measured:

* the page's size (goal: at most 8 MB, 8,000,000 bytes) and its payload;
* the time to write it from the comparison (both takes' keyframes and payloads, the alignment's
  lookups, the HTML; median and spread of ``--runs`` after a warm-up), beside ``compare`` itself;
* in headless Chromium (as ``bench_viewer.py``: Debian's Chromium, 1280x720, ``--disable-gpu``),
  the time from navigation start to ``window.motionscope.ready`` (goal: within 1 s), fresh
  context per load;
* the draw time per frame (``motionscope.seek(i)``, which redraws both figures, the frontal
  plane, the timeline and the heat strip before it returns) over ``--draws`` frames spread over
  the take in each page load, side by side and overlaid (goal: median at most 4 ms).

    python benchmarks/bench_compare_viewer.py [--write-results]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

from bench_load import machine, write_cmu_bvh
from bench_viewer import DRAW_COLUMNS, browser_measures, draw_cell, draw_summary, payload_bytes
from results import write_section
from timing import Spread, add_runs_option, goal, load_average, load_note, spread_time

import motionscope
from motionscope.view import write_comparison

SIZE_GOAL_BYTES = 8_000_000
READY_GOAL_MS = 1000.0
DRAW_GOAL_MS = 4.0
VIEWS = {"side by side": ("overlay", False), "overlay": ("overlay", True)}


def measure(reference, take, folder: Path, name: str, runs: int, draws: int) -> dict:
    comparison = motionscope.compare(reference, take)
    html = folder / f"{name}.html"
    write_s = spread_time(lambda _: write_comparison(comparison, html), runs)
    compare_s = spread_time(lambda _: motionscope.compare(reference, take), runs)
    page = html.read_text(encoding="utf-8")
    measured = browser_measures(html, runs, draws, views=VIEWS)
    ready = Spread.of(measured["interactive_ms"])
    drawn = {view: draw_summary(runs) for view, runs in measured["draw_ms"].items()}
    return {"name": name, "frames": (reference.n_frames, take.n_frames), "size": html.stat().st_size,
            "payload": payload_bytes(page), "write_s": write_s, "compare_s": compare_s, "ready_ms": ready,
            "draws": drawn, "errors": measured["errors"],
            "requests": measured["requests"], "chromium": measured["chromium"]}


def met(ok: bool) -> str:
    return "met" if ok else "NOT met"


def rows(result: dict) -> list[str]:
    size, ready = result["size"], result["ready_ms"]
    out = [
        f"| {result['name']}: page size | {size / 1e6:.2f} MB (payload {result['payload'] / 1e6:.2f} MB) "
        f"| <= 8 MB: {met(size <= SIZE_GOAL_BYTES)} |",
        f"| {result['name']}: write the page from the comparison, s (compare itself) | {result['write_s']:.2f} "
        f"({result['compare_s']:.2f}) | |",
        f"| {result['name']}: navigation start to `motionscope.ready`, ms | {ready:.0f} "
        f"| <= 1 s: {goal(ready, READY_GOAL_MS)} |",
    ]
    for view, summary in result["draws"].items():
        out.append(f"| {result['name']}: draw one frame (`seek`), {view}, {DRAW_COLUMNS} | "
                   f"{draw_cell(summary)} | median <= 4 ms: {goal(summary[0], DRAW_GOAL_MS)} |")
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=10_000)
    add_runs_option(parser, what="timed runs in Python and page loads in the browser")
    parser.add_argument("--draws", type=int, default=300, help="frames timed with seek(), spread over the take")
    parser.add_argument("--write-results", action="store_true", help="write the section of benchmarks/RESULTS.md")
    args = parser.parse_args()
    from motionscope.demo import learner_routine, routine

    results = []
    start_load = load_average()
    with tempfile.TemporaryDirectory(prefix="bench_compare_viewer_") as folder:
        folder = Path(folder)
        takes = []
        for seed in (2024, 2025):
            bvh = folder / f"take_{seed}.bvh"
            write_cmu_bvh(bvh, args.frames, seed=seed)
            takes.append(motionscope.load(bvh))
        print("the generated pair ...", file=sys.stderr, flush=True)
        results.append(measure(*takes, folder, f"two {args.frames:,}-frame takes", args.runs, args.draws))
        print("the demo pair ...", file=sys.stderr, flush=True)
        results.append(measure(routine()[0], learner_routine()[0], folder, "the demo pair", args.runs, args.draws))
    info = machine()
    note = load_note(start_load)
    lines = [
        "# Comparison page benchmark",
        "",
        f"`python benchmarks/bench_compare_viewer.py {' '.join(sys.argv[1:])}`, {info['date']}: the comparison page "
        "(`compare --html`, `motionscope.view.write_comparison`) of two generated CMU-style BVH takes "
        f"(`bench_load.py`'s generator, seeds 2024 and 2025, {args.frames:,} frames at 120 fps each, 38 joints with the end sites), "
        "and of the demo routine against the demo's learner take (`motionscope demo`). Python times are medians of "
        f"{args.runs} runs after a warm-up; in the browser, headless Chromium at 1280x720 with `--disable-gpu`, "
        f"{args.runs} page loads in fresh contexts after a warm-up one, in each `seek(i)` for {args.draws} frames spread over the "
        "learner's take, side by side and overlaid: each redraws both figures (or the overlay), the frontal plane with both "
        "traces, the timeline and the heat strip before it returns. In square brackets the spread over the runs (min-max). "
        + note,
        "",
        "| measure | value | goal |",
        "|---|---:|---|",
        *[row for result in results for row in rows(result)],
        "",
        f"- Browser errors while measuring: {sum(len(r['errors']) for r in results)}; requests to the network: "
        f"{sum(len(r['requests']) for r in results)}.",
        f"- Chromium {results[0]['chromium']} (Debian); Python {info['python']}, numpy {info['numpy']}; "
        f"{info['cpu']}, {info['cores']} cores; {info['os']}.",
        "",
    ]
    text = "\n".join(lines)
    print(text)
    if args.write_results:
        write_section(text)


if __name__ == "__main__":
    main()
