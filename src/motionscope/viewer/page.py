"""The viewer page: one HTML file with the project's own CSS and JavaScript and the take's
payload inlined, so it opens from disk with no network and no server.

The scripts share one scope (one function around them all); each says in its header what it
provides and what it uses of the others, and the page puts them in an order that satisfies
those declarations (``script_order``), so no list here has to be kept in step with them."""

from __future__ import annotations

import html
import re
from importlib import resources
from typing import NamedTuple

from motionscope.errors import MotionscopeError
from motionscope.io.jsontext import json_text

ASSETS = resources.files("motionscope.viewer") / "assets"
_HEADER = re.compile(r"^// (provides|uses):(.*(?:\n//   .*)*)", re.MULTILINE)  # "//   " continues a line


class ViewerAssetsError(MotionscopeError):
    """The viewer's own scripts do not fit together (a defect of the installed package, not of
    the user's input): a header missing, a name no script or two scripts provide, a cycle."""


class ScriptHeader(NamedTuple):
    """What one of the page's scripts declares in its header comment: ``// provides: A, B``
    (the names it defines at its top level, which every later script sees, the scripts sharing
    one scope) and ``// uses: C, D`` (the names of other scripts it needs)."""

    name: str
    provides: tuple[str, ...]
    uses: tuple[str, ...]


def script_header(name: str, text: str) -> ScriptHeader:
    """The header of the script ``name``; ``ViewerAssetsError`` unless it has exactly one ``provides``
    and one ``uses`` line."""
    found: dict[str, list[tuple[str, ...]]] = {"provides": [], "uses": []}
    for match in _HEADER.finditer(text):
        words = match.group(2).replace("\n//", " ").split(",")
        found[match.group(1)].append(tuple(word.strip() for word in words if word.strip()))
    if len(found["provides"]) != 1 or len(found["uses"]) != 1:
        raise ViewerAssetsError(f"viewer script {name}: expected one '// provides: ...' and one '// uses: ...' line")
    return ScriptHeader(name, found["provides"][0], found["uses"][0])


def script_order(headers: list[ScriptHeader]) -> list[ScriptHeader]:
    """The scripts in an order where each comes after every script that provides a name it uses
    (by name where there is a choice); ``ViewerAssetsError`` for a name no script provides, a name two
    provide, or scripts that use each other's names in a cycle."""
    provider: dict[str, str] = {}
    for header in headers:
        for provided in header.provides:
            if provided in provider:
                raise ViewerAssetsError(f"viewer scripts {provider[provided]} and {header.name} both provide '{provided}'")
            provider[provided] = header.name
    needs = {}
    for header in headers:
        missing = [used for used in header.uses if used not in provider]
        if missing:
            raise ViewerAssetsError(f"viewer script {header.name} uses {', '.join(missing)}, which no script provides")
        needs[header.name] = {provider[used] for used in header.uses} - {header.name}
    by_name = {header.name: header for header in headers}
    ordered: list[ScriptHeader] = []
    while needs:
        ready = sorted(name for name, before in needs.items() if not before)
        if not ready:
            raise ViewerAssetsError(f"viewer scripts {', '.join(sorted(needs))} use each other's names in a cycle")
        ordered.append(by_name[ready[0]])
        del needs[ready[0]]
        for before in needs.values():
            before.discard(ready[0])
    return ordered


PAGES = {"viewer": ("viewer.html", "app.js"), "comparison": ("compare.html", "compare.js")}
"""Page kind -> (its body's template, its entry script): the script that builds that page. Every
other ``assets/*.js`` is shared by the pages, and so is ``SHELL``."""
SHELL = "page.html"
"""What every page has around its body: the head (charset, the content security policy, the
title and the style) and, after the body, the payload and the scripts."""


def scripts(kind: str = "viewer") -> list[ScriptHeader]:
    """The scripts of the ``kind`` page (the shared ``assets/*.js`` and its entry, not the other
    pages' entries), in the order their headers require."""
    others = {entry for page, (_, entry) in PAGES.items() if page != kind}
    names = sorted(entry.name for entry in ASSETS.iterdir() if entry.name.endswith(".js") and entry.name not in others)
    return script_order([script_header(name, _asset(name)) for name in names])


def _asset(name: str) -> str:
    return (ASSETS / name).read_text(encoding="utf-8")


def _script_safe_json(payload: dict) -> str:
    """JSON that cannot end its ``<script>`` element or open a comment: ``<``, ``>`` and ``&``
    are written as escapes (every file-derived string stays data)."""
    text = json_text(payload, ensure_ascii=True, separators=(",", ":"))
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def viewer_html(payload: dict, kind: str = "viewer") -> str:
    """The ``kind`` page (``PAGES``) for ``payload`` (``payload.viewer_payload``, or
    ``comparison.comparison_payload`` for ``"comparison"``)."""
    script = "\n".join(f"// ---- {header.name}\n{_asset(header.name)}" for header in scripts(kind))
    if "</script" in script.lower():
        raise AssertionError("a viewer script contains '</script'")  # would end the element early
    parts = {
        "title": html.escape(f"{payload['name']} · motionscope"),
        "style": _asset("viewer.css"),
        "payload": _script_safe_json(payload),
        "script": f'"use strict";\n(async () => {{\n{script}\n}})();',  # async: a page may await its payload
    }
    template = _asset(SHELL).replace("{{body}}", _asset(PAGES[kind][0]).rstrip("\n"))  # assets only: no file's text yet
    # One pass over the template: a part holding "{{...}}" (a file named so) stays as it is.
    return re.sub(r"\{\{(title|style|payload|script)\}\}", lambda match: parts[match.group(1)], template)
