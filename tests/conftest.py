"""Shared fixtures: where the real motion data lives."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def data_dir() -> Path:
    """The shared data folder: ``$MOTIONSCOPE_DATA`` or ``<repo>/../shared/data``.

    Missing data skips the test, except on CI (``CI=true``), where it fails.
    """
    folder = Path(os.environ.get("MOTIONSCOPE_DATA", REPO.parent / "shared" / "data"))
    if not folder.is_dir():
        reason = f"motion data folder {folder} not found (set MOTIONSCOPE_DATA)"
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(reason)
        pytest.skip(reason)
    return folder
