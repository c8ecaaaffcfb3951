"""JSON that every parser reads: a non-finite number (NaN, +-inf) is written as ``null``.

Python's ``json`` writes bare ``NaN`` and ``Infinity``, which are not JSON (RFC 8259, sec. 6).
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np


def finite_or_none(value: Any) -> Any:
    """``value`` with every non-finite float, at any depth, replaced by None; numpy arrays and
    scalars become lists and Python numbers; dicts, lists and tuples are rebuilt."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, np.ndarray):
        return finite_or_none(value.tolist())
    if isinstance(value, np.generic):
        return finite_or_none(value.item())
    if isinstance(value, dict):
        return {key: finite_or_none(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite_or_none(item) for item in value]
    return value


def json_text(value: Any, **options: Any) -> str:
    """``json.dumps(value, **options)`` with non-finite numbers as ``null`` (never bare NaN)."""
    return json.dumps(finite_or_none(value), allow_nan=False, **options)
