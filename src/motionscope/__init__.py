"""motionscope: motion-capture recordings turned into features, keyframes and pictures.

References cited in the modules:

* Hirao & Saitoh, "Feature Extraction of Motion Data and its Visualization" (Tokyo Denki
  University): hand directions on a sphere (sec. 2.1), facing normalization and frontal-plane
  symmetry (sec. 2.2), keyframes from bone angles (sec. 3, eq. 1).
* Xiao, Zhuang, Yang & Wu, "An Efficient Keyframe Extraction from Motion Capture Data",
  Computer Graphics International (CGI 2006), LNCS 4035, pp. 494-501, 2006: layered curve
  simplification.
"""

from motionscope.canonical import UnitsWarning
from motionscope.errors import (
    MotionFileNotFoundError,
    MotionFormatError,
    MotionscopeError,
    MotionscopeWarning,
    OptionError,
    RoleError,
)
from motionscope.io import load, save
from motionscope.motion import Decided, Motion, SourceInfo
from motionscope.skeleton import Skeleton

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
    """``motionscope.view`` (``write_viewer``, ``write_comparison``), imported when first used,
    so that ``import motionscope`` stays light."""
    if name == "view":
        import importlib

        return importlib.import_module("motionscope.view")
    raise AttributeError(f"module 'motionscope' has no attribute {name!r}")


def repetitions(reference, take, **options):
    """Every occurrence of a reference's movement in a longer take, in the order of time:
    ``motionscope.comparison.repetitions.repetitions`` (imported when first called;
    docs/compare.md, "Repetitions")."""
    from motionscope.comparison.repetitions import repetitions as find

    return find(reference, take, **options)
