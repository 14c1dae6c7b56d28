"""One marked section of bench/RESULTS.md: the scripts that measure something bench/run.py does not
(the embedded, sweep and adaptation sections) replace their own section between its markers and
leave the rest of the file alone; bench/run.py keeps those sections when it regenerates the file."""

from __future__ import annotations

from pathlib import Path

RESULTS = Path(__file__).resolve().parent / "RESULTS.md"


def write_section(begin: str, end: str, text: str, path: Path = RESULTS) -> None:
    """Replace the text from `begin` through `end` (and its newline) with `text`, which carries both
    markers; append it when the file has no such section yet."""
    old = path.read_text() if path.exists() else ""
    start, stop = old.find(begin), old.find(end)
    if 0 <= start < stop:
        new = old[:start] + text + old[stop + len(end) + 1:]
    else:
        new = old.rstrip("\n") + "\n\n" + text
    path.write_text(new)
