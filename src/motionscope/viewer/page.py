"""The viewer page: one HTML file with the project's own CSS and JavaScript and the take's
payload inlined, so it opens from disk with no network and no server."""

from __future__ import annotations

import html
import re
from importlib import resources

from motionscope.io.jsontext import json_text

ASSETS = resources.files("motionscope.viewer") / "assets"
SCRIPTS = (
    "data.js",  # the payload decoded into typed arrays
    "colours.js",  # the theme's colours, read from CSS
    "camera.js",  # orbit, zoom and pan by mouse and touch
    "figure.js",  # the stick figure on its floor, with the hand directions and body front
    "sphere.js",  # the direction sphere
    "frontal.js",  # the frontal (YZ) plane
    "timeline.js",  # pose speed, keyframe markers, seeking and the loop
    "strip.js",  # keyframe thumbnails
    "player.js",  # the frame, playback, speed and loop
    "app.js",  # wiring: header, controls, keyboard, window.motionscope
)


def _asset(name: str) -> str:
    return (ASSETS / name).read_text(encoding="utf-8")


def _script_safe_json(payload: dict) -> str:
    """JSON that cannot end its ``<script>`` element or open a comment: ``<``, ``>`` and ``&``
    are written as escapes (every file-derived string stays data)."""
    text = json_text(payload, ensure_ascii=True, separators=(",", ":"))
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def viewer_html(payload: dict) -> str:
    """The page for ``payload`` (see ``payload.viewer_payload``)."""
    script = "\n".join(f"// ---- {name}\n{_asset(name)}" for name in SCRIPTS)
    if "</script" in script.lower():
        raise AssertionError("a viewer script contains '</script'")  # would end the element early
    parts = {
        "title": html.escape(f"{payload['name']} · motionscope"),
        "style": _asset("viewer.css"),
        "payload": _script_safe_json(payload),
        "script": f'"use strict";\n(() => {{\n{script}\n}})();',
    }
    # One pass over the template: a part holding "{{...}}" (a file named so) stays as it is.
    return re.sub(r"\{\{(title|style|payload|script)\}\}", lambda match: parts[match.group(1)], _asset("viewer.html"))
