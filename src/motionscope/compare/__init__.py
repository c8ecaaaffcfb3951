"""Comparing a learner's take with an instructor's: alignment, per-part differences, findings
in words, a score (docs/compare.md).

Importing this package sets ``motionscope.compare`` to it (as Python does for every
subpackage), replacing the lazy function of the same name; so the package itself is callable,
and ``motionscope.compare(reference, take)`` works either way.
"""

import sys
import types

from motionscope.compare.result import Comparison
from motionscope.compare.run import compare

__all__ = ["Comparison", "compare"]


class _CallableModule(types.ModuleType):
    def __call__(self, reference, take, **options) -> Comparison:
        return compare(reference, take, **options)


sys.modules[__name__].__class__ = _CallableModule
