"""Shared fixtures: where the real motion data lives."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from motionscope.viewer.headless import CHROMIUM, launch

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


# ---------------------------------------------------------------- a real browser for the viewer

READY_TIMEOUT_MS = 30_000
LOCAL_SCHEMES = ("file:", "data:", "blob:")  # blob: is in-memory, never the network


def _unavailable(reason: str) -> None:
    """Skip, except on CI (``CI=true``), where a missing browser fails the test."""
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(reason)
    pytest.skip(reason)


@pytest.fixture(scope="session")
def browser():
    """Headless Chromium (Debian's ``/usr/bin/chromium``, or ``$MOTIONSCOPE_CHROMIUM``) driven
    by Playwright's sync API, one for the whole session."""
    try:
        from playwright.sync_api import sync_playwright
    except ImportError as error:
        _unavailable(f"playwright is not installed ({error}): pip install -e '.[test]'")
    if not CHROMIUM.is_file():
        _unavailable(f"no Chromium at {CHROMIUM} (apt-get install chromium, or set MOTIONSCOPE_CHROMIUM)")
    manager = sync_playwright().start()
    try:
        launched = launch(manager)
    except Exception as error:  # noqa: BLE001  (any launch failure means: no browser here)
        manager.stop()
        _unavailable(f"Chromium at {CHROMIUM} did not start: {error}")
    yield launched
    launched.close()
    manager.stop()


class ViewerPage:
    """A browser page that records what went wrong while a viewer was open.

    ``console_errors`` (console messages of type error), ``page_errors`` (uncaught exceptions),
    ``dialogs`` (alert, confirm, prompt: dismissed) and ``requests`` (every request whose URL is
    not ``file:``, ``data:`` or ``blob:``, attempted even if refused), with ``failures`` (URL ->
    Chromium's error, e.g. ``net::ERR_BLOCKED_BY_CSP``, for those that failed). ``goto(path)``
    clears them, opens the file and waits for ``window.motionscope.ready``.
    """

    def __init__(self, page) -> None:
        self.page = page
        self.console_errors: list[str] = []
        self.page_errors: list[str] = []
        self.dialogs: list[str] = []
        self.requests: list[str] = []
        self.failures: dict[str, str] = {}
        page.on("console", lambda message: message.type == "error" and self.console_errors.append(message.text))
        page.on("pageerror", lambda error: self.page_errors.append(str(error)))
        page.on("dialog", self._dialog)
        page.on("request", lambda request: request.url.startswith(LOCAL_SCHEMES) or self.requests.append(request.url))
        page.on("requestfailed", lambda request: self.failures.__setitem__(request.url, request.failure or ""))

    def _dialog(self, dialog) -> None:
        self.dialogs.append(f"{dialog.type}: {dialog.message}")
        dialog.dismiss()

    def clear(self) -> None:
        for record in (self.console_errors, self.page_errors, self.dialogs, self.requests, self.failures):
            record.clear()

    @property
    def problems(self) -> dict[str, list[str]]:
        """Every record that is not empty."""
        records = {
            "console errors": self.console_errors,
            "page errors": self.page_errors,
            "dialogs": self.dialogs,
            "network requests": self.requests,
        }
        return {what: list(items) for what, items in records.items() if items}

    def goto(self, path: str | os.PathLike[str], wait_ready: bool = True):
        """Open ``path`` (a file) and, unless ``wait_ready`` is false, wait until the viewer is ready."""
        self.clear()
        self.page.goto(Path(path).resolve().as_uri())
        if wait_ready:
            try:
                self.page.wait_for_function(
                    "() => Boolean(window.motionscope && window.motionscope.ready)", timeout=READY_TIMEOUT_MS
                )
            except Exception as error:  # noqa: BLE001  (say what the page reported, not just "timeout")
                raise AssertionError(f"{path}: window.motionscope.ready never became true ({error}); {self.problems}") from None
        return self.page

    def evaluate(self, expression: str, argument=None):
        return self.page.evaluate(expression, argument)


@pytest.fixture
def page_for(browser):
    """``page_for(path, viewport=(1280, 720))`` -> a ready ``ViewerPage`` on ``path``, in a
    fresh browser context; every context is closed after the test."""
    contexts = []

    def open_page(path: str | os.PathLike[str], viewport: tuple[int, int] = (1280, 720), wait_ready: bool = True) -> ViewerPage:
        context = browser.new_context(viewport={"width": viewport[0], "height": viewport[1]})
        contexts.append(context)
        viewer = ViewerPage(context.new_page())
        viewer.goto(path, wait_ready=wait_ready)
        return viewer

    yield open_page
    for context in contexts:
        context.close()
