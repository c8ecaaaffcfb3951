"""RESULTS.md is written by several scripts, a section each (a top-level ``# `` heading).
``write_section`` replaces one script's section and keeps the others as they are."""

from __future__ import annotations

import subprocess
from pathlib import Path

RESULTS = Path(__file__).with_name("RESULTS.md")
REPO = Path(__file__).resolve().parents[1]


def markdown_table(header: list[str], rows: list[list[str]]) -> list[str]:
    """A table with the first column left-aligned and the others right-aligned."""
    return [
        "| " + " | ".join(header) + " |",
        "|---|" + "---:|" * (len(header) - 1),
        *("| " + " | ".join(row) + " |" for row in rows),
    ]


def commit() -> str:
    """The checkout's commit (short), or "unknown" outside a git checkout: the code measured."""
    done = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
    return done.stdout.strip() or "unknown"


def write_section(text: str) -> None:
    """Put ``text`` (starting with its ``# heading`` line) in RESULTS.md: where a section of
    that heading stands, in its place; else at the end."""
    heading = text.splitlines()[0]
    sections = _sections(RESULTS.read_text()) if RESULTS.exists() else []
    headings = [section.splitlines()[0] for section in sections]
    if heading in headings:
        sections[headings.index(heading)] = text
    else:
        sections.append(text)
    RESULTS.write_text("\n\n".join(section.strip("\n") for section in sections) + "\n")


def write_subsections(text: str, keep_head: bool = False) -> None:
    """Put ``text`` (its ``# heading`` line, lines before its first ``## `` subsection, then
    subsections) in RESULTS.md as ``write_section`` does, but keep the subsections of the
    section already there that ``text`` does not have (a script that measured only some of its
    parts): those ``text`` has replace theirs in place, new ones come at the end. ``keep_head``:
    keep the section's lines before its first subsection too (they tell how the parts kept were measured)."""
    heading = text.splitlines()[0]
    sections = _sections(RESULTS.read_text()) if RESULTS.exists() else []
    old = next((section for section in sections if section.splitlines()[0] == heading), None)
    if old is None:
        write_section(text)
        return
    head, *parts = _cut(text, "## ")
    old_head, *old_parts = _cut(old, "## ")
    new = {part.splitlines()[0]: part for part in parts}
    kept = [new.pop(part.splitlines()[0], part) for part in old_parts]
    write_section("\n\n".join(p.strip("\n") for p in (old_head if keep_head else head, *kept, *new.values())))


def _cut(document: str, prefix: str) -> list[str]:
    """The document cut before every line that starts with ``prefix`` (the part before the first kept)."""
    pieces: list[list[str]] = [[]]
    for line in document.splitlines():
        if line.startswith(prefix):
            pieces.append([])
        pieces[-1].append(line)
    return ["\n".join(lines) for lines in pieces]


def _sections(document: str) -> list[str]:
    """The document cut before every line that starts with ``# ``."""
    sections: list[list[str]] = []
    for line in document.splitlines():
        if line.startswith("# ") or not sections:
            sections.append([])
        sections[-1].append(line)
    return ["\n".join(lines) for lines in sections]
