"""motionscope: motion-capture recordings turned into features, keyframes and pictures.

References cited in the modules:

* Hirao & Saitoh, "Feature Extraction of Motion Data and its Visualization" (Tokyo Denki
  University): hand directions on a sphere (sec. 2.1), facing normalization and frontal-plane
  symmetry (sec. 2.2), keyframes from bone angles (sec. 3, eq. 1).
* Xiao, Zhuang, Yang & Wu, "An Efficient Keyframe Extraction from Motion Capture Data",
  Computer Graphics International (CGI 2006), LNCS 4035, pp. 494-501, 2006: layered curve
  simplification.
"""

from typing import TYPE_CHECKING

from motionscope.errors import (
    MotionFileNotFoundError,
    MotionFormatError,
    MotionscopeError,
    MotionscopeWarning,
    OptionError,
    RoleError,
)

if TYPE_CHECKING:
    from motionscope.canonical import UnitsWarning
    from motionscope.corpus import batch
    from motionscope.io import load, save
    from motionscope.motion import Decided, Motion, SourceInfo
    from motionscope.skeleton import Skeleton

LAZY = {
    "UnitsWarning": "motionscope.canonical",
    "batch": "motionscope.corpus",
    "load": "motionscope.io",
    "save": "motionscope.io",
    "Decided": "motionscope.motion",
    "Motion": "motionscope.motion",
    "SourceInfo": "motionscope.motion",
    "Skeleton": "motionscope.skeleton",
}
"""Public name -> the module that defines it, imported when the name is first used, so that
``import motionscope`` (and so every ``motionscope`` command's start) does not pay for numpy."""

__all__ = [
    "Decided",
    "Motion",
    "MotionFileNotFoundError",
    "MotionFormatError",
    "MotionscopeError",
    "MotionscopeWarning",
    "OptionError",
    "RoleError",
    "Skeleton",
    "SourceInfo",
    "UnitsWarning",
    "batch",
    "compare",
    "load",
    "repetitions",
    "save",
]
__version__ = "0.1.0"


def compare(reference, take, **options):
    """Compare a learner's take with a reference: ``motionscope.comparison.compare`` (imported
    when first called, so that ``import motionscope`` stays light; docs/compare.md)."""
    from motionscope.comparison.run import compare as run

    return run(reference, take, **options)


def __getattr__(name: str):
    """The names of ``LAZY``, and ``motionscope.view`` (``write_viewer``, ``write_comparison``),
    imported when first used, so that ``import motionscope`` stays light."""
    import importlib

    if name in LAZY:
        value = getattr(importlib.import_module(LAZY[name]), name)
        globals()[name] = value
        return value
    if name == "view":
        return importlib.import_module("motionscope.view")
    raise AttributeError(f"module 'motionscope' has no attribute {name!r}")


def repetitions(reference, take, **options):
    """Every occurrence of a reference's movement in a longer take, in the order of time:
    ``motionscope.comparison.repetitions.repetitions`` (imported when first called;
    docs/compare.md, "Repetitions")."""
    from motionscope.comparison.repetitions import repetitions as find

    return find(reference, take, **options)


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(LAZY) | {"view"})
