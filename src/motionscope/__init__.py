"""motionscope: motion-capture recordings turned into features, keyframes and pictures."""

from motionscope.errors import MotionFileNotFoundError, MotionFormatError, RoleError
from motionscope.io.load import load
from motionscope.motion import Decided, Motion, Skeleton, SourceInfo

__all__ = [
    "Decided",
    "Motion",
    "MotionFileNotFoundError",
    "MotionFormatError",
    "RoleError",
    "Skeleton",
    "SourceInfo",
    "load",
]
__version__ = "0.1.0"
