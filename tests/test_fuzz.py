"""Fuzzing the readers: a mutated BVH or ASF/AMC either loads as a motion whose every position
is finite, or fails with one line of the project's error family (``MotionscopeError``; a
reader's is a ``MotionFormatError``), never another exception, a warning or a traceback.

The mutations are those that found the readers' faults: truncations, flipped and inserted
bytes, deleted and repeated lines, wrong counts, non-finite and absurd numbers, keywords in
another case, other encodings and line endings, huge tokens and deep hierarchies. The run is
deterministic with a fixed budget (``MOTIONSCOPE_FUZZ_EXAMPLES`` examples per test, 300 by
default); before a release, run it longer, e.g. ``MOTIONSCOPE_FUZZ_EXAMPLES=20000``.
"""

from __future__ import annotations

import json
import os
import tempfile
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

import motionscope
from motionscope.cli import app
from motionscope.demo import skeleton as demo_skeleton
from motionscope.errors import MotionscopeError
from motionscope.io.bvh import write_bvh

EXAMPLES = int(os.environ.get("MOTIONSCOPE_FUZZ_EXAMPLES", "300"))
FUZZ = settings(
    max_examples=EXAMPLES,
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
MAX_MESSAGE = 400  # characters after the path: an error quotes at most ~40 of a token


# ---------------------------------------------------------------- the valid files mutated


def small_bvh() -> bytes:
    """The demo's humanoid (cm, Y up), three frames of small turns, as ``write_bvh`` writes it."""
    body = demo_skeleton()
    rng = np.random.default_rng(9)
    values = rng.uniform(-20, 20, size=(3, body.n_channels))
    values[:, 1] += 90  # the hips at standing height
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "small.bvh"
        write_bvh(path, body, values.round(3), fps=30.0)
        return path.read_bytes()


def small_asf_amc() -> tuple[bytes, bytes]:
    """A CMU-like skeleton (legs, spine, head, arms; ``:units length 0.45``) and two frames."""
    bones = [  # name, parent, direction, length (ASF units), dof
        ("lfemur", "root", "0 -1 0", 8.0, "rx ry rz"), ("ltibia", "lfemur", "0 -1 0", 7.6, "rx"),
        ("lfoot", "ltibia", "0 0 1", 2.0, "rx rz"),
        ("rfemur", "root", "0 -1 0", 8.0, "rx ry rz"), ("rtibia", "rfemur", "0 -1 0", 7.6, "rx"),
        ("rfoot", "rtibia", "0 0 1", 2.0, "rx rz"),
        ("lowerback", "root", "0 1 0", 4.5, "rx ry rz"), ("thorax", "lowerback", "0 1 0", 4.5, "rx ry rz"),
        ("head", "thorax", "0 1 0", 3.5, "rx ry rz"),
        ("lhumerus", "thorax", "1 0 0", 5.0, "rx ry rz"), ("lradius", "lhumerus", "1 0 0", 4.5, "rx"),
        ("rhumerus", "thorax", "-1 0 0", 5.0, "rx ry rz"), ("rradius", "rhumerus", "-1 0 0", 4.5, "rx"),
    ]  # fmt: skip
    asf = [":version 1.10", ":name small", ":units", "  mass 1.0", "  length 0.45", "  angle deg",
           ":documentation", "  a small test skeleton", ":root", "  order TX TY TZ RX RY RZ", "  axis XYZ",
           "  position 0 0 0", "  orientation 0 0 0", ":bonedata"]  # fmt: skip
    for number, (name, _, direction, length, dof) in enumerate(bones, start=1):
        asf += ["  begin", f"    id {number}", f"    name {name}", f"    direction {direction}",
                f"    length {length}", "    axis 0 0 0 XYZ", f"    dof {dof}", "  end"]  # fmt: skip
    children: dict[str, list[str]] = {}
    for name, parent, *_ in bones:
        children.setdefault(parent, []).append(name)
    asf += [":hierarchy", "  begin"] + [f"    {p} {' '.join(k)}" for p, k in children.items()] + ["  end"]
    amc = [":FULLY-SPECIFIED", ":DEGREES"]
    for frame in (1, 2):
        amc += [str(frame), f"root 0.{frame} 15.6 0 {frame} 0 0"]
        amc += [f"{name} " + " ".join(f"{frame * 1.5:g}" for _ in dof.split()) for name, _, _, _, dof in bones]
    return ("\n".join(asf) + "\n").encode(), ("\n".join(amc) + "\n").encode()


BVH = small_bvh()
ASF, AMC = small_asf_amc()


def test_the_unmutated_files_load_as_plausible_bodies(tmp_path):
    """What is mutated is valid: each loads as a standing person (so a mutation is what fails)."""
    (tmp_path / "small.bvh").write_bytes(BVH)
    (tmp_path / "small.asf").write_bytes(ASF)
    (tmp_path / "small_01.amc").write_bytes(AMC)
    bvh = motionscope.load(tmp_path / "small.bvh")
    assert bvh.source.units.value == "cm" and 1.6 < bvh.height_m < 1.8 and bvh.frames == 3
    amc = motionscope.load(tmp_path / "small_01.amc")
    assert amc.source.up_axis.value == "+Y" and 1.5 < amc.height_m < 1.7 and amc.frames == 2


# ---------------------------------------------------------------- mutations

ODD_NUMBERS = [b"nan", b"-nan", b"inf", b"-inf", b"1e308", b"-1e308", b"1e-320", b"1e999", b"0", b"-0",
               b"99999999999999999999", b"1_0", b"0x10", b"", b"\xff", b"\xef\xbb\xbf1"]  # fmt: skip
KEYWORDS = [b"HIERARCHY", b"ROOT", b"JOINT", b"End Site", b"OFFSET", b"CHANNELS", b"MOTION", b"Frames:",
            b"Frame Time:", b":units", b":root", b":bonedata", b":hierarchy", b"begin", b"end", b"length",
            b"direction", b"dof", b"axis", b"name", b":DEGREES", b"{", b"}"]  # fmt: skip


@st.composite
def mutated(draw, text: bytes) -> bytes:
    """``text`` after one to three mutations."""
    for _ in range(draw(st.integers(1, 3))):
        text = draw(st.sampled_from(MUTATIONS))(draw, text)
    return text


def _at(draw, text: bytes) -> int:
    return draw(st.integers(0, max(len(text) - 1, 0)))


def _truncate(draw, text: bytes) -> bytes:
    return text[: _at(draw, text)]


def _flip_byte(draw, text: bytes) -> bytes:
    at = _at(draw, text)
    return text[:at] + bytes([draw(st.integers(0, 255))]) + text[at + 1 :]


def _insert_bytes(draw, text: bytes) -> bytes:
    at = _at(draw, text)
    return text[:at] + draw(st.binary(min_size=1, max_size=8)) + text[at:]


def _lines(draw, text: bytes) -> bytes:
    lines = text.split(b"\n")
    at = draw(st.integers(0, len(lines) - 1))
    how = draw(st.sampled_from(["delete", "repeat", "swap"]))
    if how == "delete":
        del lines[at]
    elif how == "repeat":
        lines.insert(at, lines[at])
    elif at + 1 < len(lines):
        lines[at], lines[at + 1] = lines[at + 1], lines[at]
    return b"\n".join(lines)


def _number(draw, text: bytes) -> bytes:
    """A numeric token (a count, an offset, a value, a frame time) replaced by an odd one."""
    tokens = text.split(b" ")
    numeric = [i for i, t in enumerate(tokens) if t.strip()[:1].isdigit() or t.strip()[:1] == b"-"]
    if not numeric:
        return text
    at = draw(st.sampled_from(numeric))
    ending = tokens[at][len(tokens[at].rstrip()) :]
    odd = draw(st.one_of(st.sampled_from(ODD_NUMBERS), st.integers(-10, 10**6).map(lambda n: str(n).encode())))
    tokens[at] = odd + ending
    return b" ".join(tokens)


def _keyword_case(draw, text: bytes) -> bytes:
    keyword = draw(st.sampled_from(KEYWORDS))
    spelled = draw(st.sampled_from([keyword.lower(), keyword.upper(), keyword.swapcase(), b"", b"x" + keyword]))
    return text.replace(keyword, spelled, draw(st.integers(1, 3)))


def _encoding(draw, text: bytes) -> bytes:
    how = draw(st.sampled_from(["bom", "crlf", "cr", "utf16", "latin1-name", "tabs", "nul"]))
    if how == "bom":
        return b"\xef\xbb\xbf" + text
    if how == "crlf":
        return text.replace(b"\n", b"\r\n")
    if how == "cr":
        return text.replace(b"\n", b"\r")
    if how == "utf16":
        return text.decode("latin-1").encode("utf-16")
    if how == "latin1-name":
        return text.replace(b"Hips", b"H\xfcfte").replace(b"lfemur", b"lf\xe9mur")
    if how == "tabs":
        return text.replace(b" ", b"\t")
    return text.replace(b" ", b"\x00", 1)


def _huge_token(draw, text: bytes) -> bytes:
    at = _at(draw, text)
    return text[:at] + draw(st.sampled_from([b"x", b"9", b"{", b"Zrotation "])) * 100_000 + text[at:]


def _angle_unit(draw, text: bytes) -> bytes:
    """Angles read as radians (AMC ``:RADIANS``, ASF ``angle rad``), so values are converted."""
    return text.replace(b":DEGREES", b":RADIANS").replace(b"angle deg", b"angle rad")


MUTATIONS = [_angle_unit, _truncate, _flip_byte, _insert_bytes, _lines, _number, _number, _keyword_case, _encoding, _huge_token]


# ---------------------------------------------------------------- the promise


def loads_or_fails_clearly(path: Path, **options) -> None:
    """``load`` returns finite positions, or raises one MotionscopeError line; no warning."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a numpy or scipy warning becomes a failure here
        try:
            motion = motionscope.load(path, **options)
        except MotionscopeError as error:
            message = str(error)
            if "\n" in message or len(message) > len(str(getattr(error, "path", ""))) + MAX_MESSAGE:
                pytest.fail(f"not one short line ({len(message)} characters): {message[:300]}")
            return
    if not np.isfinite(motion.positions).all():
        pytest.fail(f"loaded with non-finite positions: {path}")
    if not (np.isfinite(motion.height_m) and np.isfinite(motion.duration_s) and motion.fps > 0):
        pytest.fail(f"loaded with height {motion.height_m}, duration {motion.duration_s}, fps {motion.fps}")


@FUZZ
@given(text=mutated(BVH))
def test_mutated_bvh_loads_or_fails_with_a_format_error(text):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "fuzzed.bvh"
        path.write_bytes(text)
        loads_or_fails_clearly(path)


@FUZZ
@given(asf=st.one_of(st.just(ASF), mutated(ASF)), amc=st.one_of(st.just(AMC), mutated(AMC)))
def test_mutated_asf_amc_loads_or_fails_with_a_format_error(asf, amc):
    with tempfile.TemporaryDirectory() as folder:
        (Path(folder) / "small.asf").write_bytes(asf)
        (Path(folder) / "small_01.amc").write_bytes(amc)
        loads_or_fails_clearly(Path(folder) / "small_01.amc")


def deep_bvh(depth: int) -> bytes:
    lines = ["HIERARCHY", "ROOT J0", "{", "OFFSET 0 0 0", "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"]
    for joint in range(1, depth + 1):
        lines += [f"JOINT J{joint}", "{", "OFFSET 0 0.1 0", "CHANNELS 3 Zrotation Xrotation Yrotation"]
    lines += ["}"] * (depth + 1) + ["MOTION", "Frames: 1", "Frame Time: 0.01", " ".join(["0"] * (6 + 3 * depth))]
    return ("\n".join(lines) + "\n").encode()


@settings(FUZZ, max_examples=max(EXAMPLES // 30, 5))
@given(depth=st.integers(1, 3000), text=st.data())
def test_deep_mutated_hierarchies_load_or_fail_with_a_format_error(depth, text):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "deep.bvh"
        path.write_bytes(text.draw(st.one_of(st.just(deep_bvh(depth)), mutated(deep_bvh(depth)))))
        loads_or_fails_clearly(path)


# ---------------------------------------------------------------- the command line


def _no_bare_constants(name: str):
    raise ValueError(f"{name} is not JSON")


@settings(FUZZ, max_examples=max(EXAMPLES // 6, 10))
@given(text=mutated(BVH))
def test_the_command_line_prints_valid_json_or_one_error_line(text):
    """``info --json`` on a mutated file: valid JSON (no bare NaN) and exit 0, or one stderr
    line ``motionscope: error: ...`` and exit 2, never a traceback."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "fuzzed.bvh"
        path.write_bytes(text)
        result = CliRunner().invoke(app, ["info", str(path), "--json"])
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    if result.exit_code == 0:
        json.loads(result.stdout, parse_constant=_no_bare_constants)
    else:
        assert result.exit_code == 2 and result.stdout == ""
        lines = result.stderr.splitlines()
        assert len(lines) == 1 and lines[0].startswith("motionscope: error: "), result.stderr[:500]


@pytest.mark.parametrize(
    "edit",
    [lambda t: t.replace(b"CHANNELS 3", b"CHANNELS inf", 1),
     lambda t: t.replace(b"Frame Time: 0.03333333333333333", b"Frame Time: 1e-320", 1),
     lambda t: t.replace(b"OFFSET 0.0", b"OFFSET nan", 1), lambda t: t.replace(b"Frames: 3", b"Frames: 3\xff", 1)],
    ids=["channels-inf", "frame-time-denormal", "offset-nan", "frames-not-utf8"],
)
def test_a_bad_file_through_the_installed_command_is_one_line(tmp_path, edit):
    """The real process, as a user runs it: exit 2, one line on stderr, no 'Traceback'."""
    from tests.command import motionscope as command
    from tests.command import one_line_error

    path = tmp_path / "bad.bvh"
    path.write_bytes(edit(BVH))
    assert one_line_error(command("info", path)).startswith(f"motionscope: error: {path} line ")
