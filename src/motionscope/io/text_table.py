"""Rows of numbers in a text file (TRC, Qualisys TSV, plain marker tables), blank cells as NaN."""

from __future__ import annotations

import io
import os
import warnings

import numpy as np

from motionscope.errors import MotionFormatError
from motionscope.raw import shown


def split_cells(line: str, delimiter: str | None) -> list[str]:
    """A line's cells: split at ``delimiter``, or at runs of whitespace when it is None."""
    return line.split() if delimiter is None else line.rstrip("\r\n").split(delimiter)


def numeric_rows(
    path: str | os.PathLike[str],
    lines: list[tuple[int, str]],
    delimiter: str | None,
    width: int,
    expected: str,
) -> np.ndarray:
    """``(len(lines), width)`` float64 from rows of ``width`` cells each; a blank cell is NaN, and
    one more blank cell at the end of a row (a trailing delimiter) is ignored; an infinite value
    (``inf``, ``1e999``) is refused.

    Args:
        path: the file, for errors.
        lines: the rows, without the header, each with its 1-based line number in the file.
        delimiter: the cell separator, or None for whitespace.
        width: the number of cells every row has.
        expected: what a row holds, for errors (``"2 + 3 x 41 cells: Frame#, Time, X1 Y1 Z1 ..."``).

    Raises:
        MotionFormatError: a row with another number of cells, or a cell that is not a number
            (file, line, what was expected), or an infinite one.
    """
    values = _read_whole(lines, delimiter, width)
    if values is None:
        values = _read_cells(path, lines, delimiter, width, expected)
    infinite = np.argwhere(np.isinf(values))
    if len(infinite):
        row, column = infinite[0]
        raise MotionFormatError(path, f"cell {column + 1} is {values[row, column]}: expected a finite number or a blank",
                                line=lines[row][0])
    return values


def _read_cells(path: str | os.PathLike[str], lines: list[tuple[int, str]], delimiter: str | None, width: int,
                expected: str) -> np.ndarray:
    """The rows read cell by cell (blank cells, a trailing delimiter), the first bad one named."""
    rows = [split_cells(line, delimiter) for _, line in lines]
    for (number, _), cells in zip(lines, rows):
        if len(cells) == width + 1 and not cells[-1].strip():
            cells.pop()
        if len(cells) != width:
            raise MotionFormatError(path, f"expected {expected}, got {len(cells)} cells", line=number)
    values = np.empty((len(rows), width))
    for index, ((number, _), cells) in enumerate(zip(lines, rows)):
        try:
            values[index] = [float(cell) if cell.strip() else np.nan for cell in cells]
        except ValueError:
            column = next(column for column, cell in enumerate(cells) if cell.strip() and not _is_number(cell))
            raise MotionFormatError(
                path, f"cell {column + 1} is '{shown(cells[column].strip())}': expected a number or a blank", line=number
            ) from None
    return values


def _read_whole(lines: list[tuple[int, str]], delimiter: str | None, width: int) -> np.ndarray | None:
    """The rows read by numpy's C parser in one pass, or None when they are not all ``width``
    numbers (a blank cell, a trailing delimiter, a bad row): then they are read cell by cell."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "input contained no data": the caller says what is wrong
        try:
            values = np.loadtxt(io.StringIO("\n".join(line for _, line in lines)), dtype=np.float64, delimiter=delimiter,
                                comments=None, ndmin=2)
        except ValueError:
            return None
    return values if values.shape == (len(lines), width) else None


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def numbered_lines(lines: list[str], start: int = 0) -> list[tuple[int, str]]:
    """The non-blank lines from ``lines[start]`` on, each with its 1-based line number."""
    return [(number, line) for number, line in enumerate(lines[start:], start + 1) if line.strip()]
