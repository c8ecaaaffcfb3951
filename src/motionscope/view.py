"""The pages a browser opens: ``write_viewer`` (one take) and ``write_comparison`` (a learner's
take beside the instructor's, in step: docs/compare-viewer.md). Imported from
``motionscope.viewer``, where they are built."""

from motionscope.viewer import write_viewer
from motionscope.viewer.comparison import write_comparison

__all__ = ["write_comparison", "write_viewer"]
