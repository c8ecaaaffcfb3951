"""Comparing a learner's take with an instructor's: alignment, per-part differences, findings
in words, a score (docs/compare.md). ``motionscope.compare`` is ``compare`` here, imported when
first called; ``motionscope.repetitions`` is ``repetitions``."""

from motionscope.comparison.repetitions import Repetition, repetitions
from motionscope.comparison.result import Comparison
from motionscope.comparison.run import compare

__all__ = ["Comparison", "Repetition", "compare", "repetitions"]
