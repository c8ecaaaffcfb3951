"""Keyframes (METHOD.md section 3): static and action states from bone angles, the paper's
rule and ours, and Xiao et al.'s layered curve simplification."""

from motionscope.keyframes.result import Keyframes

__all__ = ["Keyframes"]
