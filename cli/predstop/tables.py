"""Reading CSV tables (the inputs of ``calibrate``, ``decode`` and ``plot``), with errors that name
the file and the column."""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from predstop.errors import PredstopError


class InputError(PredstopError, ValueError):
    """An input file is missing, unreadable or lacks a required column."""


def read_text_columns(path: Path) -> dict[str, list[str]]:
    """All columns of a CSV file with a header row, as strings."""
    try:
        with Path(path).open(newline="", encoding="utf-8") as handle:
            reader = csv.DictReader(handle)
            if not reader.fieldnames:
                raise InputError(f"{path}: empty CSV (no header row)")
            # A name given twice would read as one column of twice the rows (or the wrong cells).
            seen: set[str] = set()
            for name in reader.fieldnames:
                if name in seen:
                    raise InputError(f"{path}: column {name!r} appears twice in the header")
                seen.add(name)
            columns: dict[str, list[str]] = {name: [] for name in reader.fieldnames}
            width = len(reader.fieldnames)
            for row in reader:
                # A ragged row (more or fewer cells than the header) is an error, not a silent shift.
                if None in row or any(row[name] is None for name in reader.fieldnames):
                    cells = width + len(row.get(None) or []) if None in row else sum(row[n] is not None for n in reader.fieldnames)
                    raise InputError(f"{path}: line {reader.line_num} has {cells} cells, the header has {width}")
                for name in reader.fieldnames:
                    columns[name].append(row[name])
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except (UnicodeDecodeError, csv.Error) as exc:
        raise InputError(f"{path}: not a readable CSV file ({exc})") from None
    return columns


def numeric_column(columns: dict[str, list[str]], name: str, path: Path) -> np.ndarray:
    """Column `name` as floats (empty cells → NaN); InputError naming the file, column and row."""
    if name not in columns:
        raise InputError(f"{path}: missing column {name!r} (has {', '.join(columns)})")
    values = np.empty(len(columns[name]))
    for i, text in enumerate(columns[name]):
        try:
            values[i] = float(text) if text.strip() else np.nan
        except ValueError:
            raise InputError(f"{path}: column {name!r}, row {i + 2}: not a number ({text!r})") from None
    return values


def read_numeric_columns(path: Path, required: Sequence[str], optional: Sequence[str] = ()) -> dict[str, np.ndarray]:
    """The required and (when present) optional columns of a CSV file as float arrays."""
    columns = read_text_columns(path)
    if not next(iter(columns.values()), []):
        raise InputError(f"{path}: no data rows")
    out = {name: numeric_column(columns, name, path) for name in required}
    out.update({name: numeric_column(columns, name, path) for name in optional if name in columns})
    return out
