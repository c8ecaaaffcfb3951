"""The ``motionscope`` command: a thin face over the Python API.

Every command that reads a motion takes the options of ``motionscope.load``. Each command
parses its options, calls one function of the Python API and prints what it returned. A file
that cannot be read, or an option that cannot be used (any ``MotionscopeError``), ends the
command with a one-line message on stderr and exit status 2; a warning is one line too. Any
other exception is a fault of motionscope's: one line, exit status 1, and the traceback only
with ``MOTIONSCOPE_DEBUG=1``.
"""

from __future__ import annotations

import atexit
import contextlib
import copy
import dataclasses
import functools
import importlib
import inspect
import os
import sys
import typing
import warnings
from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType
from typing import Annotated, Any, Literal, cast

import typer

from motionscope.errors import MotionscopeError, OptionError, ranges_text
from motionscope.text import one_line, text_table

if typing.TYPE_CHECKING:
    from rich.console import Console
    from rich.table import Table

    from motionscope.comparison.result import Comparison
    from motionscope.motion import Motion


def api(module: str, name: str) -> Any:
    """The function ``module.name`` of the Python API, imported when first called, so that
    ``--help`` and the parsing of a command's options never import numpy."""

    def call(*args, **kwargs):
        return getattr(importlib.import_module(module), name)(*args, **kwargs)

    call.__name__ = call.__qualname__ = name
    return call


def rich_console() -> Console:
    """A rich ``Console`` for stdout (rich is imported here: ``--help`` does not need it)."""
    from rich.console import Console

    return Console()


def rich_table(**options: Any) -> Table:
    """A rich ``Table`` with ``options``."""
    from rich.table import Table

    return Table(**options)


load = api("motionscope.io", "load")
save = api("motionscope.io", "save")
default_asf = api("motionscope.io.asf_amc", "default_asf")
protected_inputs = api("motionscope.io.atomic", "protected_inputs")
json_text = api("motionscope.io.jsontext", "json_text")
save_format = api("motionscope.io.save", "save_format")
write_table = api("motionscope.io.table", "write_table")
motion_info = api("motionscope.summary", "motion_info")
format_suffix = api("motionscope.io.compressed", "format_suffix")

app = typer.Typer(
    help="Motion-capture recordings turned into features, keyframes and pictures.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)


@app.callback()
def commands() -> None:
    """Motion-capture recordings turned into features, keyframes and pictures."""


MotionPath = Annotated[
    Path,
    typer.Argument(metavar="FILE", help="A motion file: .bvh, .amc (with its .asf), or markers: .c3d, .trc, .tsv, .txt/.csv; any as .gz."),
]
SkeletonOption = Annotated[
    Path | None, typer.Option("--skeleton", help="The .asf skeleton of an .amc (default: the one beside it).")
]
RolesOption = Annotated[
    Path | None, typer.Option("--roles", help="TOML/JSON file of role = joint name overrides.")
]
UpOption = Annotated[str | None, typer.Option("--up", help="The source's up axis (+Y, z, ...) instead of inferring it.")]
UnitsOption = Annotated[
    str | None, typer.Option("--units", help="The source's length unit (cm, m, mm, in, asf) or metres per unit.")
]
FpsOption = Annotated[float | None, typer.Option("--fps", help="Frames per second instead of the file's.")]
MarkersOption = Annotated[
    str | None,
    typer.Option("--markers", metavar="NAME|FILE.toml", help="For marker files: the marker set (e.g. plug-in-gait) or a TOML "
                 "file, instead of recognising it; for a headerless .txt/.csv table also its column order, e.g. "
                 "--markers plug-in-gait --fps 100 --units mm (docs/markers.md)."),
]


def user_errors(command):
    """Turn errors a user can act on into one line on stderr and exit status 2, warnings into
    one line each, and any other exception into one line and exit status 1."""

    @functools.wraps(command)
    def run(*args, **kwargs):
        with warnings.catch_warnings():
            warnings.simplefilter("default")
            warnings.showwarning = _one_line_warning
            try:
                return command(*args, **kwargs)
            except (typer.Exit, typer.Abort, typer.BadParameter):
                raise
            except (MotionscopeError, OSError) as error:
                from motionscope.io.asf_amc import SkeletonNeeded

                if isinstance(error, SkeletonNeeded):  # name the option, not the Python argument
                    error = error.on_command_line()
                typer.echo(f"motionscope: error: {one_line(str(error))}", err=True)
                raise typer.Exit(2) from None
            except Exception as error:  # a fault of ours: one line, not a traceback
                if os.environ.get("MOTIONSCOPE_DEBUG"):
                    raise
                typer.echo(
                    f"motionscope: internal error: {type(error).__name__}: {one_line(str(error))} "
                    "(please report it; MOTIONSCOPE_DEBUG=1 shows the traceback)",
                    err=True,
                )
                raise typer.Exit(1) from None

    return run


def without_blas_threads(command):
    """Run ``command`` (one that multiplies no large matrices) with numpy's OpenBLAS asked for
    no helper thread, if numpy is still to be imported; the user's own ``OPENBLAS_NUM_THREADS``
    wins. At import OpenBLAS starts a thread per core that spins for about 0.1 s of CPU waiting
    for work; with the other core busy, ``info`` took 0.06 s longer beside it (docs/corpus.md,
    "Start-up"), and ``export`` of a small take spent 0.29 s of CPU with it against 0.18 s
    without. Not for the analyses: the thread count changes the last bits of OpenBLAS's
    matrix-vector products, and so of ``simplify``'s keyframe search."""

    @functools.wraps(command)
    def run(*args, **kwargs):
        if "numpy" not in sys.modules:
            os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
        return command(*args, **kwargs)

    return run


def _one_line_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """A warning as one line on stderr: ``motionscope: warning: ...``."""
    typer.echo(f"motionscope: warning: {message}", err=True)


NO_LOAD_OPTIONS: Mapping[str, Any] = MappingProxyType({})
"""What a command's ``load_options`` default to; ``reads_motion`` always passes them."""

LOAD_OPTIONS = {"skeleton": SkeletonOption, "roles": RolesOption, "up": UpOption, "units": UnitsOption, "fps": FpsOption,
                "markers": MarkersOption}


def reads_motion(command):
    """Give a command the options of ``load`` (``--skeleton --roles --up --units --fps --markers``); it
    receives them gathered as ``load_options``, for ``load(path, **load_options)``."""
    return _reading(command, {"": "path"})


COMPARED = {"reference": "path", "take": "take"}
"""``compare``'s two motions: side -> the argument naming its file."""


def reads_motions(command):
    """``reads_motion`` for ``compare``: the plain options read both motions, and
    ``--reference-skeleton ... --reference-fps`` and ``--take-skeleton ... --take-fps`` one
    side only, over the plain ones. ``load_options`` is side -> that side's options."""
    return _reading(command, COMPARED)


def side_option(side: str, name: str) -> Any:
    """The annotation of ``--SIDE-NAME``: load option ``NAME`` for one side of ``compare``."""
    kind = typing.get_args(LOAD_OPTIONS[name])[0]
    return Annotated[kind, typer.Option(f"--{side}-{name}", help=f"As --{name}, for the {side} only.")]


def _reading(command, sides: Mapping[str, str]):
    """``command`` with the load options (and, for a named side, ``--SIDE-...`` ones) added; it
    receives ``load_options``: the options themselves for the one unnamed side ``""``, else
    side -> options. Every file read (``input_files``) is protected from the outputs."""
    hints = typing.get_type_hints(command, include_extras=True)
    signature = inspect.signature(command)
    shown = [parameter.replace(annotation=hints[name]) for name, parameter in signature.parameters.items()
             if name != "load_options"]
    kinds = dict(LOAD_OPTIONS) | {f"{side}_{name}": side_option(side, name) for side in sides if side for name in LOAD_OPTIONS}
    added = [inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=None, annotation=kind) for name, kind in kinds.items()]

    @functools.wraps(command)
    def run(*args, **kwargs):
        given = {name: kwargs.pop(name, None) for name in kinds}
        arguments = signature.bind_partial(*args, **kwargs).arguments
        options = {
            side: {name: given[f"{side}_{name}"] if side and given[f"{side}_{name}"] is not None else given[name]
                   for name in LOAD_OPTIONS}
            for side in sides
        }
        files = [file for side, argument in sides.items() for file in input_files(arguments[argument], options[side])]
        with protected_inputs(files):
            return command(*args, load_options=options[""] if "" in sides else options, **kwargs)

    run.__signature__ = inspect.Signature(shown + added, return_annotation=None)  # type: ignore[attr-defined]
    run.__annotations__ = {p.name: p.annotation for p in shown + added}
    return run


def input_files(path: Path, load_options: dict) -> list[Path]:
    """The files a command reads, which no output may replace: the motion, its skeleton (an
    AMC's ``.asf``, given or the one ``load`` finds), the roles file and a marker set file."""
    files = [Path(path)] + [Path(load_options[name]) for name in ("skeleton", "roles") if load_options.get(name)]
    if load_options.get("markers") and Path(load_options["markers"]).is_file():
        files.append(Path(load_options["markers"]))
    if format_suffix(path) == ".amc" and not load_options.get("skeleton"):
        with contextlib.suppress(MotionscopeError):  # no skeleton: load says so
            files.append(default_asf(path))
    return files


@app.command()
@user_errors
@without_blas_threads
@reads_motion
def info(
    path: MotionPath,
    as_json: Annotated[bool, typer.Option("--json", help="Print the facts as JSON.")] = False,
    load_options: Mapping[str, Any] = NO_LOAD_OPTIONS,
) -> None:
    """Facts about a motion: frames, fps, joints, body roles, up axis, units, height.

    The up axis, units and fps are given with how each was decided (read, inferred, given).
    For a body derived from markers, also the marker set recognised, each marker's coverage
    (per cent of frames present), the gaps left missing and the take's frames left missing
    (features are NaN there; docs/markers.md, "Missing frames in every command").
    """
    facts = motion_info(load(path, **load_options))
    if as_json:
        typer.echo(json_text(facts, indent=2))
        return
    print_info(facts)


def print_info(facts: dict) -> None:
    """A readable summary of ``motion_info`` facts, as plain text (``motionscope.text``)."""
    decided = facts["decided"]
    rows = [
        ("format", facts["format"]),
        ("frames", f"{facts['frames']}"),
        ("frame rate", f"{facts['fps']:.3f} fps ({decided['fps']['how']})"),
    ]
    missing = facts.get("markers", {}).get("missing_frames", [])
    if missing:
        count = sum(run["last"] - run["first"] + 1 for run in missing)
        rows.append(("frames missing", f"{_runs_text([(run['first'], run['last']) for run in missing])} ({count} of "
                     f"{facts['frames']}; markers lost too long to fill): features are NaN there, keyframes, symmetry "
                     "and compare skip them, BVH export refuses them"))
    rows += [
        ("duration", f"{facts['duration_s']:.3f} s"),
        ("joints", f"{len(facts['joints'])} (end sites included)"),
        ("up axis", f"{facts['up_axis']} ({_decision_text(decided['up_axis'])})"),
        ("units", f"{facts['units']} = {facts['metres_per_unit']:g} m ({_decision_text(decided['units'])})"),
        ("height", f"{facts['height_m']:.2f} m"),
    ]
    typer.echo(text_table(rows, title=facts["path"] or "motion"))
    typer.echo(text_table(list(facts["roles"].items()), title="body roles", header=("role", "joint")))
    if "markers" in facts:
        print_markers(facts["markers"])


def _decision_text(decided: dict) -> str:
    """``inferred: the note``, or only ``given`` when there is no note."""
    return f"{decided['how']}: {decided['note']}" if decided["note"] else decided["how"]


def print_markers(markers: dict) -> None:
    """The marker set, per-marker coverage and the gaps of a body derived from markers."""
    chosen = markers["marker_set"]
    typer.echo(f"marker set: {chosen['value']} ({chosen['how']}: {chosen['note']})")
    for note in markers["notes"]:
        typer.echo(f"  {note}")
    rows = [
        (label, f"{percent:.1f} %", ", ".join(f"{g['first']}-{g['last']}" for g in markers["missing"] if g["marker"] == label))
        for label, percent in markers["coverage_percent"].items()
    ]
    typer.echo(text_table(rows, title=f"markers ({markers['gaps_filled']} short gaps filled)",
                          header=("marker", "present", "missing frames (not filled)"), right=(1,)))


@app.command()
@user_errors
@without_blas_threads
@reads_motion
def export(
    path: MotionPath,
    output: Annotated[Path, typer.Option("-o", "--output", help="OUT.csv, OUT.parquet or OUT.bvh")],
    load_options: Mapping[str, Any] = NO_LOAD_OPTIONS,
) -> None:
    """Global joint positions (metres, Z up) per frame as CSV or Parquet, or the motion as BVH.

    A body derived from markers is written as BVH with its derived skeleton: the joint centres,
    six channels on every joint, a T pose at rest (docs/markers.md).
    """
    save_format(output)  # a wrong suffix is refused before the take is read
    typer.echo(f"wrote {save(load(path, **load_options), output)}")


@app.command()
@user_errors
@reads_motion
def features(
    path: MotionPath,
    output: Annotated[Path, typer.Option("-o", "--output", help="OUT.csv or OUT.parquet")],
    load_options: Mapping[str, Any] = NO_LOAD_OPTIONS,
) -> None:
    """Every feature per frame as a table (columns: docs/features.md).

    Hand directions, body front, yaw, back-to-hand vectors, symmetry measures, bone angles
    with velocities and accelerations, hand speeds.
    """
    from motionscope.features.table import feature_table

    motion = load(path, **load_options)
    write_table(output, *feature_table(motion))
    typer.echo(f"wrote {output}")


@app.command()
@user_errors
@reads_motion
def symmetry(
    path: MotionPath,
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")] = False,
    facing: Annotated[str, typer.Option("--facing", help="per_frame (the paper's) or global.")] = "per_frame",
    segments: Annotated[
        str | None,
        typer.Option("--segments", help="'keyframes' (between static states) or frame ranges A:B,C:D."),
    ] = None,
    method: Annotated[str, typer.Option("--method", help="keyframe method for --segments keyframes.")] = "robust",
    load_options: Mapping[str, Any] = NO_LOAD_OPTIONS,
) -> None:
    """How left/right symmetric the arms move, in the frontal plane (docs/symmetry.md).

    Frames where a hand or the back is missing (a body from markers) are left out and listed as skipped.
    """
    from motionscope.features.symmetry import symmetry_summary

    if facing not in ("per_frame", "global"):
        raise OptionError(f"--facing {facing}: expected per_frame or global")
    motion = load(path, **load_options)
    frame = cast(Literal["per_frame", "global"], facing)
    summary = symmetry_summary(motion, segments=_segments(motion, segments, method), facing=frame)
    if as_json:
        typer.echo(json_text(summary, indent=2))
        return
    table = rich_table(title=f"symmetry of {path.name}", title_justify="left", show_header=False, box=None)
    table.add_column(style="bold")
    table.add_column()
    table.add_row("mean |height difference|", f"{summary['mean_abs_height_diff_m'] * 100:.1f} cm")
    table.add_row("mean mirrored distance", f"{summary['mean_mirror_distance_m'] * 100:.1f} cm "
                  f"({summary['mean_mirror_distance_rel'] * 100:.0f} % of arm length)")
    table.add_row("symmetry index", f"{summary['symmetry_index']:.3f} (1 = mirror-symmetric)")
    table.add_row("timing lag", _lag_text(summary, long=True))
    rich_console().print(table)
    if summary["skipped"]:
        typer.echo(f"skipped, {MISSING_FRAMES}: frames {_runs_text(summary['skipped'])}")
    if summary["segments"]:
        parts = rich_table(title="per segment", title_justify="left")
        for column in ("frames", "mean |height diff| (cm)", "mirror distance (% arm)", "index", "lag (s)"):
            parts.add_column(column, justify="right")
        for part in summary["segments"]:
            parts.add_row(
                f"{part['start']}-{part['end']}", _measured(part["mean_abs_height_diff_m"] * 100, ".1f"),
                _measured(part["mean_mirror_distance_rel"] * 100, ".0f"), _measured(part["symmetry_index"], ".3f"), _lag_text(part),
            )
        rich_console().print(parts)


MISSING_FRAMES = "frames left missing (markers lost too long to fill; motionscope info lists the gaps)"
"""What a command that leaves out a take's missing frames says they are."""


def _runs_text(runs) -> str:
    """``(first, last)`` runs of frames, inclusive, as ``0-16, 300-359``."""
    return ranges_text([frame for first, last in runs for frame in range(first, last + 1)])


def _measured(value: float, spec: str) -> str:
    """``value`` formatted by ``spec``, or ``missing`` where it is NaN (a segment whose frames are all missing)."""
    return "missing" if value != value else format(value, spec)


def _lag_text(measures: dict, long: bool = False) -> str:
    """``+0.033 s``, or ``undetermined (reason)`` when the summary's ``lag_s`` is None."""
    if measures["lag_s"] is None:
        return f"undetermined ({measures['lag_note']})"
    if not long:
        return f"{measures['lag_s']:+.3f}"
    return (f"{measures['lag_s']:+.3f} s (positive: left lags right; "
            f"correlation {measures['lag_correlation']:.2f})")


def _segments(motion: Motion, text: str | None, method: str) -> list[tuple[int, int]] | None:
    """``--segments``: None, ``keyframes`` (the intervals between static states) or ``A:B,C:D``."""
    if text is None:
        return None
    if text == "keyframes":
        from motionscope.keyframes import extract_keyframes

        return extract_keyframes(motion, method).segments()
    ranges = [parse_frames(part, "--segments") or (None, None) for part in text.split(",")]
    return [(start or 0, motion.n_frames if stop is None else stop) for start, stop in ranges]


@app.command()
@user_errors
@reads_motion
def keyframes(
    path: MotionPath,
    method: Annotated[str, typer.Option("--method", help="paper, robust (ours) or simplify (Xiao et al.)")] = "robust",
    rate: Annotated[float | None, typer.Option("--rate", help="simplify: share of frames to keep (default 0.1)")] = None,
    count: Annotated[int | None, typer.Option("--count", help="simplify: number of keyframes to keep")] = None,
    refine: Annotated[
        bool, typer.Option("--refine", help="simplify: keys nearer the least reconstruction error (slower)")
    ] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print the keyframes as JSON.")] = False,
    output: Annotated[Path | None, typer.Option("-o", "--output", help="Write OUT.json or OUT.csv")] = None,
    load_options: Mapping[str, Any] = NO_LOAD_OPTIONS,
) -> None:
    """Keyframes: pauses (static), largest motion between them (action), and more.

    Method simplify (Xiao et al.) also keeps the frames that follow the motion's curves.
    """
    from motionscope.keyframes import extract_keyframes

    found = extract_keyframes(load(path, **load_options), method, rate=rate, count=count, refine=refine)
    if output is not None:
        found.write(output)
        typer.echo(f"wrote {output}", err=as_json)
    if as_json:
        typer.echo(json_text(found.as_dict(), indent=2))
        return
    if output is None and len(found.frames):
        table = rich_table(title=f"{found.method} keyframes of {path.name}", title_justify="left")
        for column in ("frame", "time (s)", "kind", "score", "unit"):
            table.add_column(column, justify="right")
        for frame, time, kind, score, unit in zip(
            found.frames, found.times, found.kinds, found.scores, found.score_units
        ):
            table.add_row(str(frame), f"{time:.3f}", kind, f"{score:.3g}", unit)
        rich_console().print(table)
    segments = (
        f"{_counted(len(found.segments()), 'segment')} between static states"
        if len(found.static) >= 2
        else "one segment, the whole take (fewer than 2 static states)"
    )
    typer.echo(
        f"{_counted(len(found.frames), 'keyframe')} ({len(found.static)} static, {len(found.action)} action) "
        f"in {_counted(found.n_frames, 'frame')}; {segments}"
    )
    for note in found.notes:
        typer.echo(f"note: {note}")


def _counted(number: int, noun: str) -> str:
    """``1 segment``, ``2 segments``."""
    return f"{number} {noun}{'' if number == 1 else 's'}"


@app.command()
@user_errors
@reads_motion
def view(
    path: MotionPath,
    output: Annotated[Path | None, typer.Option("-o", "--output", help="The HTML file (default: PATH with .html).")] = None,
    method: Annotated[str, typer.Option("--method", help="Keyframes to mark: paper, robust or simplify.")] = "robust",
    open_page: Annotated[bool, typer.Option("--open", help="Open it in the default browser.")] = False,
    max_frames: Annotated[int | None, typer.Option(
        "--max-frames", min=2,
        help="A take longer than this (default 50,000 frames) is shown at 1 frame in k (k = frames / this, "
        "rounded up) and every keyframe.")] = None,
    load_options: Mapping[str, Any] = NO_LOAD_OPTIONS,
) -> None:
    """The interactive viewer: one HTML file that works offline in any browser."""
    from motionscope.keyframes import extract_keyframes
    from motionscope.viewer import write_viewer

    motion = load(path, **load_options)
    page = write_viewer(motion, output or path.with_suffix(".html"), extract_keyframes(motion, method), max_frames=max_frames)
    typer.echo(f"wrote {page}")
    show(page, open_page)


def show(page: Path, open_page: bool, err: bool = False) -> None:
    """Open ``page`` in the default browser if asked, else say how to (on stderr if ``err``)."""
    if open_page:
        import webbrowser

        if webbrowser.open(page.resolve().as_uri()):
            return
        typer.echo("no browser to open here; ", nl=False, err=err)
    typer.echo(f"open {page.resolve().as_uri()} in a browser to see it", err=err)


def parse_frames(text: str | None, option: str = "--frames") -> tuple[int | None, int | None] | None:
    """``"A:B"`` -> (A, B): frames A to B-1, 0-based; either side may be left empty."""
    if text is None:
        return None
    start, colon, stop = text.partition(":")
    if colon:
        try:
            return (int(start) if start.strip() else None, int(stop) if stop.strip() else None)
        except ValueError:
            pass
    raise OptionError(f"{option} {text}: expected START:STOP, e.g. 120:480")


@app.command()
@user_errors
@reads_motion
def plot(
    path: MotionPath,
    kind: Annotated[str, typer.Option("--kind", help="directions, facing, frontal, angles or keyframes")],
    output: Annotated[Path, typer.Option("-o", "--output", help="OUT.png, OUT.svg or OUT.pdf")],
    frames: Annotated[str | None, typer.Option("--frames", help="START:STOP frame window")] = None,
    method: Annotated[str, typer.Option("--method", help="keyframe method of --kind keyframes")] = "robust",
    load_options: Mapping[str, Any] = NO_LOAD_OPTIONS,
) -> None:
    """Draw a figure of the motion (the paper's Figs. 1-5, and bone angles)."""
    from motionscope.figures import plot as draw
    from motionscope.figures import save_figure
    from motionscope.keyframes import extract_keyframes

    window = parse_frames(frames)
    motion = load(path, **load_options)
    found = extract_keyframes(motion, method) if kind == "keyframes" else None
    save_figure(draw(motion, kind, window, keyframes=found), output)
    typer.echo(f"wrote {output}")


@app.command()
@user_errors
@reads_motions
def compare(
    path: Annotated[Path, typer.Argument(metavar="REFERENCE", help="The instructor's take: .bvh, or .amc.")],
    take: Annotated[Path, typer.Argument(metavar="TAKE", help="The learner's take: .bvh, or .amc.")],
    as_json: Annotated[bool, typer.Option("--json", help="Print the comparison as JSON.")] = False,
    output: Annotated[
        Path | None, typer.Option("-o", "--output", help="Write OUT.json (as --json) or OUT.csv (one row per matched pair).")
    ] = None,
    plot_path: Annotated[Path | None, typer.Option("--plot", help="Draw the comparison to OUT.png, .svg or .pdf.")] = None,
    html_path: Annotated[
        Path | None, typer.Option("--html", help="Write the comparison page OUT.html: both figures in step, the findings to click.")
    ] = None,
    open_page: Annotated[bool, typer.Option("--open", help="Open the --html page in the default browser.")] = False,
    mirror: Annotated[bool, typer.Option("--mirror", help="Swap the reference's left and right.")] = False,
    mirror_auto: Annotated[
        bool, typer.Option("--mirror-auto", help="Swap the reference's left and right if the take matches it better so (a one-sided "
                           "exercise done on the other side); each --reference on the side that matches the first.")
    ] = False,
    parts: Annotated[
        str, typer.Option("--parts", help="arms, legs or all; or part names separated by commas ('right thigh,right shank'; "
                          "docs/compare.md lists them): the parts an instructor judges the exercise on")
    ] = "all",
    more_references: Annotated[
        list[Path] | None,
        typer.Option("--reference", metavar="MORE", help="Another correct take of the movement, read with the same options "
                     "(repeatable): a difference inside the references' spread is no finding."),
    ] = None,
    repetitions: Annotated[
        bool, typer.Option("--repetitions", help="List every occurrence of the reference in the take: start, end, score.")
    ] = False,
    load_options: Mapping[str, Any] = NO_LOAD_OPTIONS,
) -> None:
    """Compare a learner's take with an instructor's: findings, per-part table, score (docs/compare.md).

    With --reference, the learner is aligned to REFERENCE and told only what lies beyond the references' own variation.

    --skeleton --roles --up --units --fps --markers read both takes; --reference-... and --take-... one only, over the plain ones.

    E.g. an instructor's BVH in cm with Y up and a learner's AMC: --reference-units cm --reference-up y --take-skeleton learner.asf
    """
    from motionscope.comparison.parts import GROUPS, reported_parts
    from motionscope.comparison.run import compare as run

    if repetitions and plot_path is not None:
        raise OptionError("--plot draws one comparison, not --repetitions: compare one repetition's frames to draw it")
    if repetitions and html_path is not None:
        raise OptionError("--html shows one comparison, not --repetitions: compare one repetition's frames to see it")
    if open_page and html_path is None:
        raise OptionError("--open opens the --html page: give --html OUT.html")
    if html_path is not None and html_path.suffix.lower() not in (".html", ".htm"):
        raise OptionError(f"--html {html_path}: expected a page ending in .html")
    if plot_path is not None:  # matplotlib is imported only when a figure is asked for
        from motionscope.figures import FORMATS, compare_figure, save_figure

        if plot_path.suffix.lower().lstrip(".") not in FORMATS:
            raise OptionError(f"--plot {plot_path}: expected a figure file ending in {', '.join('.' + f for f in FORMATS)}")
    named = parts if parts in GROUPS else [name.strip() for name in parts.split(",")]  # a group, or part names
    reported_parts(named, "--parts", groups_only=repetitions)
    if mirror_auto and (mirror or repetitions):
        raise OptionError(f"--mirror-auto chooses the side itself: not with {'--mirror' if mirror else '--repetitions'}")
    if output is not None and output.suffix.lower() not in (".json", ".csv"):
        raise OptionError(f"-o {output}: expected a .json or .csv file")
    if repetitions:
        if more_references:
            raise OptionError("--repetitions searches for one reference: not with --reference")
        print_repetitions(_load_side("reference", path, load_options["reference"]), _load_side("take", take, load_options["take"]),
                          mirror, parts, as_json, output)
        return
    extra = more_references or []
    with protected_inputs([file for given in extra for file in input_files(given, dict(load_options["reference"]))]):
        references = [_load_side("reference", file, load_options["reference"]) for file in (path, *extra)]
        take_motion = _load_side("take", take, load_options["take"])
        result = run(references, take_motion, mirror="auto" if mirror_auto else mirror, parts=named)
        if output is not None:
            result.write(output)
            typer.echo(f"wrote {output}", err=as_json)
        if plot_path is not None:
            save_figure(compare_figure(result), plot_path)
            typer.echo(f"wrote {plot_path}", err=as_json)
        if html_path is not None:
            from motionscope.view import write_comparison

            write_comparison(result, html_path)
            typer.echo(f"wrote {html_path}", err=as_json)
    if as_json:
        typer.echo(json_text(result.as_dict(), indent=2))
    else:
        print_comparison(result, references[0], take_motion, rich_console())
    if html_path is not None:
        show(html_path, open_page, err=as_json)


def _load_side(side: str, path: Path, options: Mapping[str, Any]) -> Motion:
    """``load`` one of compare's takes; an AMC without its skeleton is told ``--SIDE-skeleton``."""
    from motionscope.io.asf_amc import SkeletonNeeded

    try:
        return load(path, **options)
    except SkeletonNeeded as error:
        raise error.on_command_line(f"--{side}-skeleton") from None


TEMPO_RANGE = 2.0
"""The alignment is made for a take up to this many times faster or slower than the reference
(``comparison.align``); takes whose lengths differ more get a note."""


def print_comparison(result: Comparison, reference: Motion, take: Motion, console: Console) -> None:
    """``take`` compared with ``reference`` for a learner: the findings, the per-part table, then the score."""
    from motionscope.comparison.findings import FINDING_DEG, clock
    from motionscope.comparison.timing import timing_line

    mirrored = ", mirrored" if result.mirror else ""
    more = f" and {_counted(result.references - 1, 'more reference')}" if result.references > 1 else ""
    typer.echo(f"{_name(take)} ({take.duration_s:.1f} s) against the instructor's {_name(reference)} "
               f"({reference.duration_s:.1f} s{mirrored}){more}, at the take's times:")
    for finding in result.findings:
        typer.echo(f"  {finding.sentence}")
    if not result.findings:
        typer.echo(f"  no part differs from the instructor's by more than {FINDING_DEG:g} deg, and the timing holds")
    several = result.references > 1
    beyond = ", beyond the references' spread" if several else ""
    table = rich_table(title=f"per part, over the whole take{beyond}", title_justify="left")
    table.add_column("part")
    for column in ("mean", "largest", "at", *(("spread", "deviation") if several else ())):
        table.add_column(column, justify="right")
    for name, measures in result.parts.items():
        unit = "deg" if "max_deg" in measures else "cm"
        largest = f"{measures['max_' + unit]:.1f}"
        deviation = "-" if measures.get("deviation") is None else f"{measures['deviation']:.2f}"
        spread = (f"{measures['spread_' + unit]:.1f} {unit}", deviation) if several else ()
        table.add_row(name, f"{measures['mean_' + unit]:.1f} {unit}", f"{largest} {unit}",
                      "-" if largest == "0.0" else clock(measures["max_time_s"]), *spread)  # no moment for no difference
    console.print(table)
    if result.left_out:
        typer.echo("left out (motionscope info lists a take's roles; --roles names them): "
                   + "; ".join(f"{name}, {why}" for name, why in result.left_out.items()))
    if result.skipped:
        typer.echo(f"skipped, {MISSING_FRAMES}: " + "; ".join(f"{who} frames {_runs_text(runs)}" for who, runs in result.skipped.items()))
    lengths = take.duration_s / reference.duration_s
    if not 1 / TEMPO_RANGE <= lengths <= TEMPO_RANGE:
        typer.echo(f"note: the take is {lengths:.2f}x as long as the instructor's (the alignment allows "
                   f"{1 / TEMPO_RANGE:g}x-{TEMPO_RANGE:g}x): it may hold only part of the movement, or more")
    typer.echo(timing_line(result.keyframes))
    pace = "slower" if result.tempo_ratio > 1.005 else "faster" if result.tempo_ratio < 0.995 else "as fast"
    typer.echo(f"tempo: {pace}, {result.tempo_ratio:.2f} s of the take for each second of the instructor's")
    typer.echo(f"score {result.score:.1f} / 100 (100: the instructor's poses throughout; distance {result.distance:.3f})")
    if result.deviation is not None:
        typer.echo(f"deviation {result.deviation:.2f} (about 1: as far from the references as they are from one another; "
                   "each part weighed by how far they move it)")
    if result.combined_deviation is not None:
        typer.echo(f"range deviation {result.range_deviation:.2f} (the same for how far each part turns from its start, "
                   f"every part alike); combined {result.combined_deviation:.2f} (about 2: within the references)")


def _name(motion: Motion) -> str:
    """A take as the output names it: its file's name."""
    return Path(motion.source.path).name if motion.source.path else "the motion"


def print_repetitions(
    reference: Motion, take: Motion, mirror: bool, parts: str, as_json: bool, output: Path | None
) -> None:
    """``compare --repetitions``: every occurrence of the reference in the take, as a table or JSON."""
    from motionscope.comparison.repetitions import repetitions as find
    from motionscope.comparison.repetitions import repetitions_dict, write_repetitions

    found = find(reference, take, mirror=mirror, parts=cast(Literal["arms", "legs", "all"], parts))
    if output is not None:
        write_repetitions(found, output)
        typer.echo(f"wrote {output}", err=as_json)
    if as_json:
        typer.echo(json_text(repetitions_dict(found), indent=2))
        return
    if not found:
        typer.echo(f"no repetition of {_name(reference)} found in {_name(take)}")
        return
    table = rich_table(title=f"{len(found)} repetitions of {_name(reference)} in {_name(take)}", title_justify="left")
    for column in ("n", "start (s)", "end (s)", "duration (s)", "score"):
        table.add_column(column, justify="right")
    for n, repetition in enumerate(found, 1):
        table.add_row(str(n), f"{repetition.start_s:.2f}", f"{repetition.end_s:.2f}", f"{repetition.duration_s:.2f}",
                      f"{repetition.score:.1f}")
    rich_console().print(table)


@app.command()
@user_errors
def demo(
    output: Annotated[Path, typer.Option("-o", "--output", help="Folder to write the demo into.")] = Path("motionscope-demo"),
    open_page: Annotated[bool, typer.Option("--open", help="Open the viewer in the default browser.")] = False,
) -> None:
    """Write the built-in demo routine (a radio-calisthenics-like take), its figures and viewer, and a
    learner's take of it compared with it: the comparison as JSON and its page (learner-compare.html)."""
    from motionscope.demo import write_demo

    written = write_demo(output)
    for written_path in written.paths:
        typer.echo(f"wrote {written_path}")
    print_info(motion_info(written.motion))
    if written.comparison is not None:
        typer.echo(f"the learner's take ({written.comparison_page}) against the demo routine:")
        for finding in written.comparison.findings:
            typer.echo(f"  {finding.sentence}")
        typer.echo(f"  score {written.comparison.score:.1f} / 100")
    else:
        typer.echo(f"note: {written.comparison_note}")
    show(written.viewer, open_page)


@app.command()
@user_errors
def batch(
    inputs: Annotated[list[str], typer.Argument(metavar="INPUTS...", help="Motion files, folders (read recursively) and globs.")],
    output: Annotated[Path, typer.Option("-o", "--output", help="NAME.parquet; NAME.segments.parquet and NAME.errors.parquet beside it.")],
    workers: Annotated[int | None, typer.Option("--workers", help="Worker processes started here (default: one per core).")] = None,
    scheduler: Annotated[
        str | None, typer.Option("--scheduler", help="An existing Dask scheduler to run on, e.g. tcp://HOST:8786.")
    ] = None,
    method: Annotated[str, typer.Option("--method", help="Keyframe method: paper, robust or simplify.")] = "robust",
    time_limit: Annotated[
        float | None, typer.Option("--time-limit", help="Seconds a take may take; longer is reported as a timeout.")
    ] = None,
    quiet: Annotated[bool, typer.Option("--quiet", help="No progress bar, only the summary line.")] = False,
    skeleton: SkeletonOption = None,
    roles: RolesOption = None,
    up: UpOption = None,
    units: UnitsOption = None,
    fps: FpsOption = None,
) -> None:
    """Analyse a whole corpus on Dask into Parquet tables: one row per take, per segment, per failure (docs/corpus.md).

    A rerun with the same output reuses the takes whose file and options are unchanged.
    """
    from motionscope.corpus import batch as run

    corpus = run(inputs, output, workers=workers, scheduler=scheduler, method=method, time_limit_s=time_limit,
                 progress=not quiet, skeleton=skeleton, roles=roles, up=up, units=units, fps=fps)
    _tell_failures(corpus.errors.to_pylist())
    takes, segments, errors = corpus.written
    passed = f"; {_counted(corpus.passed_over, 'other file')} in the folders passed over" if corpus.passed_over else ""
    typer.echo(f"wrote {takes} ({_counted(corpus.takes.num_rows, 'take')}, {corpus.reused} reused unchanged), "
               f"{segments} ({_counted(corpus.segments.num_rows, 'segment')}), "
               f"{errors} ({_counted(corpus.errors.num_rows, 'failure')}){passed}")


SHOWN_ERRORS = 5
"""How many failures ``batch`` and ``match`` print; all are in the errors table."""


def _tell_failures(errors: list[dict[str, Any]]) -> None:
    """The first ``SHOWN_ERRORS`` failures (``path``, ``kind``, ``error``) on stderr, a line
    each (a newline in a file's name too), and how many more."""
    for error in errors[:SHOWN_ERRORS]:
        typer.echo(f"motionscope: failed: {one_line(str(error['path']))}: {error['kind']}: {error['error']}", err=True)
    if len(errors) > SHOWN_ERRORS:
        typer.echo(f"motionscope: ... and {len(errors) - SHOWN_ERRORS} more failures", err=True)


@app.command()
@user_errors
def match(
    inputs: Annotated[list[str], typer.Argument(metavar="QUERY CORPUS...", help="The query take, then the corpus: files, folders, globs.")],
    k: Annotated[int | None, typer.Option("-k", help="How many of the nearest takes to list (default: 5).")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the matches as JSON.")] = False,
    every_pair: Annotated[
        bool, typer.Option("--all", help="No query: the distance of every pair of the corpus, written to -o OUT.parquet.")
    ] = False,
    output: Annotated[
        Path | None, typer.Option("-o", "--output", help="With --all: the pairs, OUT.parquet, and the failures, OUT.errors.parquet.")
    ] = None,
    workers: Annotated[int | None, typer.Option("--workers", help="Worker processes started here (default: one per core).")] = None,
    scheduler: Annotated[
        str | None, typer.Option("--scheduler", help="An existing Dask scheduler to run on, e.g. tcp://HOST:8786.")
    ] = None,
    quiet: Annotated[bool, typer.Option("--quiet", help="No progress bar.")] = False,
    skeleton: SkeletonOption = None,
    roles: RolesOption = None,
    up: UpOption = None,
    units: UnitsOption = None,
    fps: FpsOption = None,
) -> None:
    """The takes of a corpus nearest to a query by compare's distance, ranked; or with --all every pair's distance (docs/corpus.md)."""
    from motionscope.corpus.match import match as nearest
    from motionscope.corpus.match import match_all

    options = {"skeleton": skeleton, "roles": roles, "up": up, "units": units, "fps": fps}
    if every_pair:
        if output is None:
            raise OptionError("--all writes every pair's distance: give -o OUT.parquet")
        if as_json or k is not None:
            given = "--json" if as_json else "-k"
            raise OptionError(f"{given} is for the nearest takes to a query; --all writes every pair to -o OUT.parquet")
        distances = match_all(inputs, output, workers=workers, scheduler=scheduler, progress=not quiet, **options)
        _tell_failures(distances.errors.to_pylist())
        pairs, errors = distances.written
        typer.echo(f"wrote {pairs} ({_counted(distances.pairs.num_rows, 'pair')}), "
                   f"{errors} ({_counted(distances.errors.num_rows, 'failure')})")
        return
    if output is not None:
        raise OptionError("-o writes the --all table: without --all the matches are printed (--json for JSON)")
    if len(inputs) < 2:
        raise OptionError("match QUERY CORPUS...: give the query take, then the corpus")
    found = nearest(inputs[0], inputs[1:], 5 if k is None else k,
                    workers=workers, scheduler=scheduler, progress=not quiet and not as_json, **options)
    _tell_failures(list(found.errors))
    if as_json:
        typer.echo(json_text(found.as_dict(), indent=2))
        return
    table = rich_table(title=f"nearest to {Path(found.query).name} by compare's distance", title_justify="left")
    for column, justify in (("rank", "right"), ("take", "left"), ("distance", "right")):
        table.add_column(column, justify=cast(Literal["left", "right"], justify))
    for each in found.nearest:
        table.add_row(str(each.rank), each.path, f"{each.distance:.4f}")
    rich_console().print(table)


def named_app(args: list[str]) -> typer.Typer:
    """The app with only the command that ``args[0]`` names, or the whole app when it names none.

    typer builds every registered command's options before it parses a word (about 2 ms per
    command, 20 ms of ``info``'s start-up); a command's own parsing, help and errors are the
    same with the others left out. The group's callback keeps one command a group, so that its
    name is still read as the command's. ``--help``, no command or an unknown one (whose error
    suggests the names) get the whole app.
    """
    for command in app.registered_commands:
        callback = command.callback
        if args[:1] == [command.name or typer.main.get_command_name(callback.__name__ if callback else "")]:
            named = copy.copy(app)
            named.registered_commands = [command]
            return named
    return app


@dataclasses.dataclass
class Ending:
    """How the process ends once its command has: as soon as the exit handlers have run.

    Registered as the first exit handler, ``now`` runs last: after every later-registered
    handler (Dask's, multiprocessing's, logging's) and after Python has joined its threads.
    It then flushes stdout and stderr and ends the process with the command's status, leaving
    out the interpreter's teardown, the freeing of every module and object one by one: 0.02 s
    of ``info``, 0.13 s of a batch with Dask loaded (docs/corpus.md), for nothing a command
    leaves behind, since every file it writes is closed (and moved into place) before it
    returns. A command that did not end by ``SystemExit`` (a crash) ends as Python ends.

    Attributes:
        status: the command's exit status; None until it ends by ``SystemExit``.
    """

    status: int | None = None

    def ended(self, code: object) -> None:
        """The command ended with ``SystemExit(code)``: None is 0, a message (printed) is 1."""
        self.status = code if isinstance(code, int) else 0 if code is None else 1

    def now(self) -> None:
        """End the process with ``status``, unless the command did not end by ``SystemExit``."""
        if self.status is None:
            return
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        except (OSError, ValueError):  # a closed pipe or stream: Python's own end reports it
            return
        os._exit(self.status)


def main() -> None:
    """The ``motionscope`` command: the command ``sys.argv`` names, then the process's end (``Ending``)."""
    ending = Ending()
    atexit.register(ending.now)
    try:
        named_app(sys.argv[1:2])()
    except SystemExit as end:
        ending.ended(end.code)
        raise
