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


def write_subsection(heading: str, text: str) -> None:
    """Put ``text`` (starting with its ``## subheading`` line) in the section ``heading`` of
    RESULTS.md: in place of the subsection of that subheading, else at the section's end; the
    section's other lines are kept (one script's measures rerun apart from its others)."""
    sections = _sections(RESULTS.read_text()) if RESULTS.exists() else []
    headings = [section.splitlines()[0] for section in sections]
    old = sections[headings.index(heading)] if heading in headings else heading
    parts = _cut(old, "## ")
    subheadings = [part.splitlines()[0] for part in parts]
    subheading = text.splitlines()[0]
    if subheading in subheadings:
        parts[subheadings.index(subheading)] = text
    else:
        parts.append(text)
    write_section("\n\n".join(part.strip("\n") for part in parts))


def _sections(document: str) -> list[str]:
    """The document cut before every line that starts with ``# ``."""
    return _cut(document, "# ")


def _cut(document: str, prefix: str) -> list[str]:
    """The document cut before every line that starts with ``prefix`` (the first part is what
    comes before the first such line, if anything)."""
    parts: list[list[str]] = []
    for line in document.splitlines():
        if line.startswith(prefix) or not parts:
            parts.append([])
        parts[-1].append(line)
    return ["\n".join(lines) for lines in parts]
