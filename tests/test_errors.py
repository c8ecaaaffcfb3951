"""One error family: every error motionscope raises on purpose is a ``MotionscopeError``, and a
bad frame in a real take is marked and filled, not a traceback."""

from __future__ import annotations

import ast
import warnings
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import motionscope
from motionscope import MotionscopeError, MotionscopeWarning, OptionError
from motionscope.cli import app
from motionscope.features.angles import Smoothing, bone_angle_rates, bone_angles
from motionscope.features.directions import body_front
from motionscope.io.bvh import write_bvh

SRC = Path(motionscope.__file__).parent
KICK = "bvh/bandai-1/dataset-1_kick_normal_001.bvh"


def test_every_error_kind_is_a_motionscope_error_and_keeps_its_builtin_base():
    assert issubclass(motionscope.MotionFormatError, MotionscopeError) and issubclass(motionscope.MotionFormatError, ValueError)
    assert issubclass(motionscope.MotionFileNotFoundError, MotionscopeError)
    assert issubclass(motionscope.MotionFileNotFoundError, FileNotFoundError)
    assert issubclass(motionscope.RoleError, MotionscopeError) and issubclass(motionscope.RoleError, LookupError)
    assert issubclass(OptionError, MotionscopeError) and issubclass(OptionError, ValueError)


def test_no_bare_builtin_error_is_raised_in_the_package():
    """A ``raise ValueError/KeyError/RuntimeError(...)`` in src is an error of ours a user can
    reach without our base class."""
    bare = []
    for path in SRC.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Raise) and node.exc is not None:
                called = node.exc.func if isinstance(node.exc, ast.Call) else node.exc
                if isinstance(called, ast.Name) and called.id in ("ValueError", "KeyError", "RuntimeError", "TypeError"):
                    bare.append(f"{path.relative_to(SRC)}:{node.lineno}")
    assert bare == []


def test_directions_and_facing_refuse_a_bad_method_alike(demo_motion):
    from motionscope.features.facing import facing_heading

    with pytest.raises(OptionError, match="body front method 'shoulders'"):
        body_front(demo_motion, "shoulders")
    with pytest.raises(OptionError, match="facing mode 'sideways'"):
        facing_heading(demo_motion, "sideways")


def test_an_unknown_joint_name_is_a_role_error(demo_motion):
    with pytest.raises(motionscope.RoleError, match="no joint named 'LeftHnd'"):
        demo_motion.skeleton.index("LeftHnd")


@pytest.fixture(scope="module")
def demo_motion():
    from motionscope.demo import routine

    return routine(fps=30)[0]


# --- fuzz finding 6: a bone of zero length in one frame --------------------------------


@pytest.fixture(scope="module")
def kick_with_a_bad_frame(data_dir, tmp_path_factory):
    """The Bandai kick with the left hand put on its parent's place in frame 5 (its position
    channels zeroed: Bandai joints all have them), written as a BVH."""
    motion = motionscope.load(data_dir / KICK)
    wrist = motion.roles.index("left_wrist")
    values = motion.channel_values.copy()
    for axis in "XYZ":
        values[5, motion.skeleton.channel_column(wrist, f"{axis}position")] = 0.0
    path = tmp_path_factory.mktemp("bad-frame") / "kick.bvh"
    write_bvh(path, motion.skeleton, values, motion.fps)
    return motion, path


def test_a_zero_length_bone_in_one_frame_is_marked_filled_and_said(kick_with_a_bad_frame):
    original, path = kick_with_a_bad_frame
    altered = motionscope.load(path)
    assert np.linalg.norm(altered.position("left_wrist")[5] - altered.position("left_elbow")[5]) < 1e-9
    with pytest.warns(MotionscopeWarning, match=r"left_forearm has zero length .* in frame 5;"):
        rates = bone_angle_rates(altered, smoothing=Smoothing("none"))
    k = rates.names.index("left_forearm")
    assert np.isnan(rates.raw_deg[5, k]) and np.isfinite(np.delete(rates.raw_deg, 5, axis=0)).all()
    assert rates.angles_deg[5, k] == pytest.approx((rates.raw_deg[4, k] + rates.raw_deg[6, k]) / 2)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the unaltered take measures without a warning
        _, unaltered = bone_angles(original)
    others = np.ones(unaltered.shape, dtype=bool)
    others[5, k] = False
    np.testing.assert_allclose(rates.raw_deg[others], unaltered[others], atol=1e-9)


@pytest.mark.parametrize(
    "command",
    [["features", "-o", "{out}.csv"], ["keyframes"], ["keyframes", "--method", "simplify"], ["view", "-o", "{out}.html"]],
    ids=["features", "keyframes", "simplify", "view"],
)
def test_the_cli_goes_on_past_a_bad_frame_and_says_so_in_one_line(kick_with_a_bad_frame, tmp_path, command):
    _, path = kick_with_a_bad_frame
    options = [a.format(out=tmp_path / "out") for a in command[1:]]
    result = CliRunner().invoke(app, [command[0], str(path), *options])
    assert result.exit_code == 0, result.output
    warned = [line for line in result.stderr.splitlines() if "warning" in line]
    expected = (
        f"motionscope: warning: {path}: left_forearm has zero length (its two joints coincide) "
        "in frame 5; its angle there is interpolated from the frames around"
    )
    assert warned == [expected]


# --- the CLI: our errors once, anything else one line -------------------------------------


def test_an_unexpected_fault_is_one_line_and_exit_1(monkeypatch, tmp_path, data_dir):
    from motionscope import cli

    def broken(*args, **kwargs):
        raise np.linalg.LinAlgError("Singular matrix")

    monkeypatch.setattr(cli, "motion_info", broken)
    monkeypatch.delenv("MOTIONSCOPE_DEBUG", raising=False)
    result = CliRunner().invoke(app, ["info", str(data_dir / KICK)])
    assert result.exit_code == 1
    assert result.stderr.strip().splitlines() == [
        "motionscope: internal error: LinAlgError: Singular matrix (please report it; MOTIONSCOPE_DEBUG=1 shows the traceback)"
    ]
