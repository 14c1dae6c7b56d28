"""Output files: CSV and JSON, always written atomically (a temporary file in the same folder,
then an atomic rename), so an interrupted or failed run never leaves a partial file."""

from __future__ import annotations

import contextlib
import json
import math
import os
import tempfile
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np

from predstop.errors import PredstopError

# One fixed format for every number so the same run gives byte-identical CSV.
NUMBER_FORMAT = "{:.12g}"


class OutputError(PredstopError, OSError):
    """An output file cannot be written; the message names the user's path (never the temporary)."""


def _cannot_write(target: Path, exc: OSError) -> OutputError:
    return OutputError(f"{target}: cannot write ({exc.strerror or exc.__class__.__name__})")


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str], suffix: str = ".tmp") -> Iterator[str]:
    """A temporary file name next to `path` for a writer that takes a name (e.g. savefig); the
    file appears at `path` only if the block succeeds. Errors name `path`."""
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise OutputError(f"{target}: output folder {folder} does not exist")
    if target.is_dir():
        raise OutputError(f"{target}: is a folder, not a file")
    try:
        fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=suffix, dir=folder)
    except OSError as exc:
        raise _cannot_write(target, exc) from None
    os.close(fd)
    try:
        try:
            yield tmp_name
        except OSError as exc:
            if exc.filename in (None, tmp_name) and not isinstance(exc, PredstopError):
                raise _cannot_write(target, exc) from None
            raise
        try:
            os.replace(tmp_name, target)
        except OSError as exc:
            raise _cannot_write(target, exc) from None
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp_name)
        raise


@contextlib.contextmanager
def atomic_writer(path: str | os.PathLike[str]) -> Iterator[IO[str]]:
    """Open a text file for writing that appears at `path` only if the block succeeds."""
    with atomic_path(path) as tmp_name, open(tmp_name, "w", newline="", encoding="utf-8") as handle:
        yield handle
        handle.flush()
        os.fsync(handle.fileno())


def _format(value: Any) -> str:
    """One CSV cell: numbers in NUMBER_FORMAT, booleans as 1/0, text quoted as RFC 4180 asks when
    it holds a comma, a quote or a line break (e.g. a `landing_reason`)."""
    if isinstance(value, (bool, np.bool_)):
        return "1" if value else "0"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return NUMBER_FORMAT.format(float(value))
    text = str(value)
    if any(c in text for c in ',"\r\n'):
        return '"' + text.replace('"', '""') + '"'
    return text


def write_columns_csv(path: str | os.PathLike[str], columns: Mapping[str, Sequence[Any] | np.ndarray],
                      nan_as: str | None = None) -> None:
    """Write equal-length columns (first column first) as CSV with a header row; NaN is written
    as `nan_as` when given (e.g. "" for an empty cell), else as "nan"."""
    names = list(columns)
    data = [np.asarray(columns[n]) for n in names]
    lengths = {len(d) for d in data}
    if len(lengths) > 1:
        raise ValueError(f"columns: unequal lengths {sorted(lengths)}")

    def cell(v: Any) -> str:
        if nan_as is not None and isinstance(v, (float, np.floating)) and math.isnan(v):
            return nan_as
        return _format(v)

    with atomic_writer(path) as out:
        out.write(",".join(names) + "\n")
        for row in zip(*data):
            out.write(",".join(cell(v) for v in row) + "\n")


@contextlib.contextmanager
def rows_csv_writer(path: str | os.PathLike[str]) -> Iterator[Callable[[Sequence[Mapping[str, Any]]], None]]:
    """Stream flat dicts to a CSV file, written atomically: yields write(rows). The header is the
    union of the keys of the first batch (in order of appearance); a missing value or None is an
    empty cell."""
    with atomic_writer(path) as out:
        names: list[str] = []

        def write(rows: Sequence[Mapping[str, Any]]) -> None:
            if not rows:
                return
            if not names:
                names.extend(dict.fromkeys(k for row in rows for k in row))
                out.write(",".join(names) + "\n")
            for row in rows:
                out.write(",".join("" if row.get(n) is None else _format(row[n]) for n in names) + "\n")

        yield write
        if not names:
            raise ValueError("rows: nothing to write")


def write_rows_csv(path: str | os.PathLike[str], rows: Sequence[Mapping[str, Any]]) -> None:
    """Write a list of flat dicts as CSV (header: the union of their keys; missing → empty)."""
    if not rows:
        raise ValueError("rows: nothing to write")
    with rows_csv_writer(path) as write:
        write(rows)


def write_json(path: str | os.PathLike[str], payload: Any) -> None:
    """Write JSON (sorted keys, 2-space indent) atomically."""
    with atomic_writer(path) as out:
        json.dump(payload, out, indent=2, sort_keys=True, allow_nan=False)
        out.write("\n")
