"""Plain text for the terminal: messages on one line, and tables for the commands that must
start fast (``info`` prints its facts with these rather than with rich, whose import and
console cost a tenth to a fifth of a second, as much as reading a small take)."""

from __future__ import annotations

from collections.abc import Sequence


def text_table(rows: Sequence[Sequence[str]], title: str | None = None, header: Sequence[str] | None = None,
               right: Sequence[int] = ()) -> str:
    """``rows`` of cells as lines of columns two spaces apart, indented under ``title``, with
    ``header`` above a rule; the columns numbered in ``right`` aligned to the right. A cell may
    be as long as it is: the last column is never padded."""
    lines = [list(header)] if header else []
    lines += [list(row) for row in rows]
    widths = [max(len(line[column]) for line in lines) for column in range(len(lines[0]))] if lines else []
    if header:
        lines.insert(1, ["-" * width for width in widths])

    def laid_out(cells: list[str]) -> str:
        padded = [cell.rjust(width) if column in right else cell.ljust(width)
                  for column, (cell, width) in enumerate(zip(cells, widths, strict=True))]
        return ("  " + "  ".join(padded)).rstrip()

    return "\n".join(([title] if title else []) + [laid_out(cells) for cells in lines])


def one_line(text: str) -> str:
    """``text`` on one line: its line breaks (and runs of spaces) as one space each."""
    return " ".join(text.split())
