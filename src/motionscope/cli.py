"""The ``motionscope`` command: a thin face over the Python API.

Every command that reads a motion takes the options of ``motionscope.load``. A file that cannot
be read, or an option that cannot be used, ends the command with a one-line message on stderr
and exit status 2.
"""

from __future__ import annotations

import functools
import json
from pathlib import Path
from typing import Annotated, Optional

import typer
from rich.console import Console
from rich.table import Table

from motionscope.errors import MotionFormatError, OptionError, RoleError
from motionscope.io.bvh import write_bvh
from motionscope.io.load import load
from motionscope.io.table import write_positions_csv, write_positions_parquet
from motionscope.motion import Motion
from motionscope.summary import motion_info

app = typer.Typer(
    help="Motion-capture recordings turned into features, keyframes and pictures.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)

MotionPath = Annotated[Path, typer.Argument(help="A motion file: .bvh, or .amc (with its .asf).")]
SkeletonOption = Annotated[
    Optional[Path], typer.Option("--skeleton", help="The .asf skeleton of an .amc (default: the one beside it).")
]
RolesOption = Annotated[
    Optional[Path], typer.Option("--roles", help="TOML/JSON file of role = joint name overrides.")
]
UpOption = Annotated[Optional[str], typer.Option("--up", help="The source's up axis (+Y, z, ...) instead of inferring it.")]
UnitsOption = Annotated[
    Optional[str], typer.Option("--units", help="The source's length unit (cm, m, mm, in, asf) or metres per unit.")
]
FpsOption = Annotated[Optional[float], typer.Option("--fps", help="Frames per second instead of the file's.")]


def user_errors(command):
    """Turn errors a user can act on into one line on stderr and exit status 2."""

    @functools.wraps(command)
    def run(*args, **kwargs):
        try:
            return command(*args, **kwargs)
        except (MotionFormatError, RoleError, OptionError, OSError) as error:
            typer.echo(f"motionscope: error: {error}", err=True)
            raise typer.Exit(2) from None

    return run


def _load(path: Path, skeleton, roles, up, units, fps) -> Motion:
    return load(path, skeleton=skeleton, roles=roles, up=up, units=units, fps=fps)


@app.command()
@user_errors
def info(
    path: MotionPath,
    as_json: Annotated[bool, typer.Option("--json", help="Print the facts as JSON.")] = False,
    skeleton: SkeletonOption = None,
    roles: RolesOption = None,
    up: UpOption = None,
    units: UnitsOption = None,
    fps: FpsOption = None,
) -> None:
    """Format, frames, fps, duration, joints, body roles, source up axis and units (and how
    they were decided), standing height."""
    facts = motion_info(_load(path, skeleton, roles, up, units, fps))
    if as_json:
        typer.echo(json.dumps(facts, indent=2))
        return
    print_info(facts, Console())


def print_info(facts: dict, console: Console) -> None:
    """A readable summary of ``motion_info`` facts."""
    decided = facts["decided"]
    table = Table(show_header=False, box=None, title=facts["path"] or "motion", title_justify="left")
    table.add_column(style="bold")
    table.add_column()
    table.add_row("format", facts["format"])
    table.add_row("frames", f"{facts['frames']}")
    table.add_row("frame rate", f"{facts['fps']:.3f} fps ({decided['fps']['how']})")
    table.add_row("duration", f"{facts['duration_s']:.3f} s")
    table.add_row("joints", f"{len(facts['joints'])} (end sites included)")
    table.add_row("up axis", f"{facts['up_axis']} ({decided['up_axis']['how']}: {decided['up_axis']['note']})")
    table.add_row("units", f"{facts['units']} = {facts['metres_per_unit']:g} m ({decided['units']['how']}: {decided['units']['note']})")
    table.add_row("height", f"{facts['height_m']:.2f} m")
    console.print(table)
    roles = Table(title="body roles", title_justify="left")
    roles.add_column("role")
    roles.add_column("joint")
    for role, joint in facts["roles"].items():
        roles.add_row(role, joint)
    console.print(roles)


@app.command()
@user_errors
def export(
    path: MotionPath,
    output: Annotated[Path, typer.Option("-o", "--output", help="OUT.csv, OUT.parquet or OUT.bvh")],
    skeleton: SkeletonOption = None,
    roles: RolesOption = None,
    up: UpOption = None,
    units: UnitsOption = None,
    fps: FpsOption = None,
) -> None:
    """Global joint positions (metres, Z up) per frame as CSV or Parquet, or the motion as BVH."""
    writers = {".csv": write_positions_csv, ".parquet": write_positions_parquet, ".bvh": _write_motion_bvh}
    writer = writers.get(output.suffix.lower())
    if writer is None:
        raise OptionError(f"{output}: expected an output ending in {', '.join(writers)}")
    writer(_load(path, skeleton, roles, up, units, fps), output)
    typer.echo(f"wrote {output}")


def _write_motion_bvh(motion: Motion, output: Path) -> None:
    write_bvh(output, motion.skeleton, motion.channel_values, motion.fps)


@app.command()
@user_errors
def demo(
    output: Annotated[Path, typer.Option("-o", "--output", help="Folder to write the demo into.")] = Path("motionscope-demo"),
) -> None:
    """Write the built-in demo routine (a radio-calisthenics-like take) and show its facts."""
    from motionscope.demo import write_demo

    bvh = write_demo(output)
    typer.echo(f"wrote {bvh}")
    print_info(motion_info(load(bvh)), Console())


def main() -> None:
    app()
