"""The lines, cells and numbers of a text tracking export, with errors naming the row."""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from prosip.errors import InputFormatError

__all__ = ["csv_cells", "finite_rows", "head_lines", "positive_float", "read_cells"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


def head_lines(text: str, n: int) -> list[str]:
    """The first ``n`` lines of ``text`` (fewer if it is shorter), without line endings."""
    return [line.rstrip("\r") for line in text.split("\n", n)[:n]]


def csv_cells(line: str) -> list[str]:
    """The cells of one CSV line."""
    return next(csv.reader([line.rstrip("\r")]), [])


def positive_float(path: Path, text: str, what: str, row: int | None) -> float:
    """``text`` as a positive finite number, or an error naming ``what``."""
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not (np.isfinite(value) and value > 0.0):
        raise InputFormatError(f"{what} {text!r} is not a positive number", path=path, row=row)
    return value


def read_cells(
    path: Path,
    data: str,
    sep: str,
    width: int,
    columns: Sequence[int],
    labels: Sequence[str],
    first_line: int,
) -> FloatArray:
    """Numbers of some columns of the data part of a file.

    Args:
        data: the text after the header; its first line is line ``first_line`` of the file.
        sep: the field separator.
        width: number of fields of a row, from the header.
        columns: the 0-based fields to read.
        labels: their names, for messages.

    Returns:
        (n, len(columns)) floats; empty cells are NaN.
    """
    data = data.rstrip("\r\n")
    if not data:
        raise InputFormatError("no frames after the header", path=path, row=first_line)
    _check_widths(path, data, sep, width, first_line)
    try:
        cells = pd.read_csv(
            io.StringIO(data),
            sep=sep,
            header=None,
            names=list(range(width)),
            usecols=list(columns),
            dtype=str,
            skip_blank_lines=False,
        )[list(columns)]
    except ValueError as err:
        raise InputFormatError(
            f"data rows do not match the {width} columns of the header: {err}", path=path
        ) from err
    values = np.column_stack(
        [pd.to_numeric(cells[c], errors="coerce").to_numpy(dtype=float) for c in columns]
    )
    # An empty cell is an occluded value; any other cell must be a finite number.
    bad = ~np.isfinite(values) & cells.notna().to_numpy()
    if bad.any():
        i, j = (int(k) for k in np.argwhere(bad)[0])
        raise InputFormatError(
            f"cell {cells.iat[i, j]!r} in column {columns[j] + 1} ({labels[j]}) is not a "
            "finite number",
            path=path,
            row=first_line + i,
        )
    return values


def _check_widths(path: Path, data: str, sep: str, width: int, first_line: int) -> None:
    """Refuse a data row with another number of fields than the header (a row cut short:
    exports write every field, empty where a marker or body is occluded)."""
    fields = np.array([line.count(sep) + 1 for line in data.split("\n")])
    wrong = np.flatnonzero(fields != width)
    if len(wrong):
        i = int(wrong[0])
        raise InputFormatError(
            f"the row has {fields[i]} fields where the header has {width}: the file is cut "
            "short or damaged",
            path=path,
            row=first_line + i,
        )


def finite_rows(values: FloatArray) -> BoolArray:
    """(n,) True where every cell of the row of ``values`` (n, k) is finite."""
    return np.asarray(np.isfinite(values).all(axis=1))
