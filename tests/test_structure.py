"""The house as drawn: one-way imports, kinematics on plain arrays, one save(), the viewer
without matplotlib, one pose-speed curve."""

from __future__ import annotations

import ast
import base64
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import motionscope
from motionscope.kinematics import forward_kinematics

SRC = Path(motionscope.__file__).parent
BANDAI = "bvh/bandai-2/dataset-2_raise-up-left-hand_normal_001.bvh"


def module_name(path: Path) -> str:
    parts = ("motionscope", *path.relative_to(SRC).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports_of_ours() -> dict[str, set[str]]:
    """Module -> the modules of ours it imports at its top level or in a function (a submodule
    when ``from package import submodule`` names one)."""
    modules = {module_name(path): path for path in SRC.rglob("*.py")}
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        edges = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("motionscope"):
                for alias in node.names:
                    sub = f"{node.module}.{alias.name}"
                    edges.add(sub if sub in modules else node.module)
            elif isinstance(node, ast.Import):
                edges.update(a.name for a in node.names if a.name.startswith("motionscope"))
        graph[name] = edges - {name}
    return graph


def test_the_imports_of_ours_have_no_cycle():
    graph = imports_of_ours()
    done: set[str] = set()

    def visit(module: str, path: list[str]) -> None:
        if module in path:
            raise AssertionError("import cycle: " + " -> ".join(path[path.index(module):] + [module]))
        if module in done:
            return
        for imported in sorted(graph.get(module, ())):
            visit(imported, path + [module])
        done.add(module)

    for module in sorted(graph):
        visit(module, [])


def below(graph: dict[str, set[str]], module: str) -> set[str]:
    """Every module ``module`` imports, directly or not."""
    seen: set[str] = set()
    todo = [module]
    while todo:
        for imported in graph.get(todo.pop(), ()):
            if imported not in seen:
                seen.add(imported)
                todo.append(imported)
    return seen


def test_the_layers_are_one_way():
    graph = imports_of_ours()
    assert graph["motionscope.kinematics"] == set()
    assert graph["motionscope.errors"] == set()
    assert graph["motionscope.skeleton"] == {"motionscope.errors"}
    model = below(graph, "motionscope.assemble") | {"motionscope.assemble"}
    assert not {m for m in model if m.startswith("motionscope.io")}, "the model must not import io/"
    io = set().union(*(below(graph, m) for m in graph if m.startswith("motionscope.io")))
    above = ("motionscope.features", "motionscope.keyframes", "motionscope.figures", "motionscope.viewer", "motionscope.cli")
    assert not {m for m in io if m.startswith(above)}, "io/ must not import what is built on it"


LAYERS = [
    "errors", "text", "kinematics", "filters", "peaks", "quantiles", "skeleton", "channels", "roles", "motion", "canonical", "raw", "assemble",
    "transform", "stick", "markers", "io", "features", "keyframes", "comparison", "figures", "viewer", "view", "summary",
    "corpus", "demo", "synthetic", "injected", "cli", "",
]
"""The README's Layout line, bottom first ("" is the package itself)."""


def layer(module: str) -> int:
    part = module.split(".")[1] if "." in module else ""
    return LAYERS.index(part)


def test_each_layer_imports_only_those_below_it():
    upward = [
        f"{module} -> {imported}"
        for module, imported_modules in imports_of_ours().items()
        for imported in imported_modules
        if layer(imported) > layer(module)
    ]
    assert upward == []


def test_kinematics_works_on_plain_arrays():
    """A three-joint arm: the shoulder turned 90 degrees about Z, the elbow 90 more; each
    bone 1 long along local X, so the hand ends at (-1, 1) from the shoulder at (2, 0, 0)."""
    parents = np.array([-1, 0, 1])
    translations = np.array([[2.0, 0, 0], [1.0, 0, 0], [1.0, 0, 0]])
    rotations = Rotation.from_euler("z", [[90.0], [90.0], [0.0]], degrees=True).as_matrix()[None]
    positions, orientations = forward_kinematics(parents, translations, rotations)
    np.testing.assert_allclose(positions[0], [[2, 0, 0], [2, 1, 0], [1, 1, 0]], atol=1e-12)
    np.testing.assert_allclose(orientations[0, 2], Rotation.from_euler("z", 180, degrees=True).as_matrix(), atol=1e-12)
    scaled, none = forward_kinematics(parents, translations, rotations, scale=0.5, with_orientations=False)
    assert none is None
    np.testing.assert_allclose(scaled, positions * 0.5, atol=1e-12)


def test_the_viewer_imports_without_matplotlib():
    code = "import sys, motionscope.viewer; print(sorted(m for m in sys.modules if m.startswith('matplotlib')))"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                            env={"PYTHONPATH": str(SRC.parent)})
    assert result.stdout.strip() == "[]"


def test_one_pose_speed_for_keyframes_figures_and_viewer(data_dir):
    from motionscope.features.angles import POSE_SMOOTHING, pose_speed
    from motionscope.keyframes import extract_keyframes
    from motionscope.keyframes.candidates import smoothing_parameters
    from motionscope.viewer import viewer_payload

    motion = motionscope.load(data_dir / BANDAI)
    speed = pose_speed(motion)
    found = extract_keyframes(motion, "robust")
    assert found.parameters["smoothing"] == smoothing_parameters(POSE_SMOOTHING)
    entry = viewer_payload(motion, found)["pose_speed_deg_s"]
    packed = np.frombuffer(base64.b64decode(entry["data"]), dtype="<f4")
    np.testing.assert_array_equal(packed, speed.astype(np.float32))
    # the speed is the norm of the bone-angle velocities at 3 Hz, computed independently here
    from scipy.signal import butter, filtfilt

    from motionscope.features.angles import bone_angles

    _, raw = bone_angles(motion)
    b, a = butter(4, 3.0, fs=motion.fps)
    smoothed = filtfilt(b, a, raw, axis=0, padlen=min(int(np.ceil(np.log(1e6) / (2 * np.pi * 3.0 * np.sin(np.pi / 8)) * motion.fps)), len(raw) - 1))
    expected = np.linalg.norm(np.gradient(smoothed, 1 / motion.fps, axis=0), axis=1)
    np.testing.assert_allclose(speed, expected, rtol=1e-9, atol=1e-9)


# --- one save() -------------------------------------------------------------------------


def test_save_writes_bvh_csv_by_suffix_and_reads_back(data_dir, tmp_path):
    motion = motionscope.load(data_dir / "asf_amc/cmu/02_01.amc")
    bvh = motionscope.save(motion, tmp_path / "walk.BVH")
    assert bvh == tmp_path / "walk.BVH"
    again = motionscope.load(bvh)
    np.testing.assert_allclose(again.positions, motion.positions, atol=1e-6)
    csv = motionscope.save(motion, tmp_path / "walk.csv")
    table = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert table.shape == (motion.n_frames, 2 + 3 * len(motion.joint_names))
    np.testing.assert_allclose(table[:, 2:].reshape(motion.n_frames, -1, 3), motion.positions, atol=1e-7)


def test_save_names_the_suffixes_it_writes(data_dir, tmp_path):
    motion = motionscope.load(data_dir / BANDAI)
    with pytest.raises(motionscope.OptionError, match=r"cannot save as '.xlsx': expected a path ending in .bvh, .csv, .parquet"):
        motionscope.save(motion, tmp_path / "out.xlsx")
    assert not (tmp_path / "out.xlsx").exists()


def test_a_count_of_frames_is_called_n_frames(data_dir):
    from motionscope.keyframes import extract_keyframes

    motion = motionscope.load(data_dir / BANDAI)
    assert motion.n_frames == motion.frames == len(motion.positions)
    as_json = extract_keyframes(motion, "robust").as_dict()
    assert as_json["n_frames"] == motion.n_frames and "frames" not in as_json


def test_a_motion_and_its_skeleton_print_as_one_line_summary(data_dir):
    motion = motionscope.load(data_dir / "bvh" / "cmu" / "01_01.bvh")
    assert repr(motion) == "<Motion 01_01.bvh: 2752 frames at 120 fps (22.92 s), 38 joints, 1.51 m tall>"
    ends = sum(name.endswith("_end") for name in motion.joint_names)
    assert repr(motion.skeleton) == f"<Skeleton: 38 joints ({ends} end sites), 96 channels, root 'Hips'>"
