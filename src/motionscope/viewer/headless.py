"""Headless Chromium for the viewer: how the tests, the benchmark and the README's screenshot
start Debian's Chromium through Playwright (``pip install playwright``; no browser download)."""

from __future__ import annotations

import os
from pathlib import Path

CHROMIUM = Path(os.environ.get("MOTIONSCOPE_CHROMIUM", "/usr/bin/chromium"))
"""The browser: Debian's ``chromium`` package, or ``$MOTIONSCOPE_CHROMIUM``."""

CHROMIUM_ARGS = (
    "--no-sandbox",  # run as root in a container
    "--disable-gpu",  # a software canvas: the same on every machine
    # No background traffic: the browser must make no request the page did not.
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
)


def launch(playwright):
    """A headless ``CHROMIUM`` started by a Playwright (sync API) instance."""
    return playwright.chromium.launch(executable_path=str(CHROMIUM), headless=True, args=list(CHROMIUM_ARGS))
