"""Files in and out: ``load(path)`` reads any supported motion file into a ``Motion``,
``save(motion, path)`` writes one as BVH, CSV or Parquet.

This package sits above the model: its readers (``bvh``, ``asf_amc``) hand what a file states
(``motionscope.raw.RawMotion``) to ``motionscope.assemble``, and ``load`` returns the result;
nothing below it imports it.
"""

from motionscope.io.load import load
from motionscope.io.save import SAVE_FORMATS, save

__all__ = ["SAVE_FORMATS", "load", "save"]
