"""MkDocs hook (mkdocs.yml `hooks:`): the manual's tables that are generated from the code at build
time, so they cannot drift from it. A page asks for one with a marker comment on a line of its own:

    <!-- predstop:scenario-keys -->   every scenario key (predstop.scenario.SCHEMA), by section
    <!-- predstop:builtin-scenarios -->  the built-in scenarios, each with its file's leading comment
    <!-- predstop:include PATH -->  a file of the repository (PATH from its root) without its title,
                                     e.g. bench/RESULTS.md, which the benchmark scripts write
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

KEYS_MARKER = "<!-- predstop:scenario-keys -->"
# mkdocs-click prints an option without a default as click's sentinel (click >= 8.3): no default.
UNSET_DEFAULT = "<code>Sentinel.UNSET</code>"
BUILTINS_MARKER = "<!-- predstop:builtin-scenarios -->"
INCLUDE_MARKER = re.compile(r"^<!-- predstop:include (\S+) -->$", re.M)


def _cell(text: str) -> str:
    """Text for a Markdown table cell: pipes escaped, no line breaks."""
    return " ".join(str(text).split()).replace("|", "\\|")


def _value(value: Any) -> str:
    if isinstance(value, bool):
        return "`true`" if value else "`false`"
    if isinstance(value, str):
        return f'`"{value}"`'
    if isinstance(value, float):
        return f"`{value:.12g}`" if math.isfinite(value) else f"`{value}`"
    return f"`{value}`"


def _range(key: Any) -> str:
    """The allowed values of a key, from its declared limits."""
    if key.choices:
        text = " / ".join(f"`{c}`" for c in key.choices)
    elif key.kind is bool:
        text = "`true` / `false`"
    elif key.kind is str:
        text = "text"
    else:
        low = key.minimum
        high = key.maximum
        if low is not None and high is not None:
            text = f"{'(' if key.exclusive_minimum else '['}{low:g}, {high:g}]"
        elif low is not None:
            text = f"{'>' if key.exclusive_minimum else '≥'} {low:g}"
        elif high is not None:
            text = f"≤ {high:g}"
        else:
            text = "any finite" if key.kind is float else "any integer"
    if key.auto:
        text += ' or `"auto"`'
    return text


def scenario_key_table() -> str:
    """One table per section: key, type, unit, value on `paper`, allowed values, meaning, and the
    engine field(s) it sets with the scale into SI (keys.py; "derived": engine_config.DERIVED)."""
    from predstop.scenario import SCHEMA

    out: list[str] = []
    section = None
    for key in SCHEMA:
        if key.section != section:
            section = key.section
            out += ["", f"### `[{section}]`", "",
                    "| key | type | unit | `paper` | allowed | meaning | engine field |",
                    "|---|---|---|---|---|---|---|"]
        engine = ", ".join(f"`{path}`" for path in key.engine) or "derived"
        if key.engine and key.si.text != "as is":
            engine += f" ({key.si.text})"
        out.append(f"| `{key.path}` | {key.kind.__name__} | {_cell(key.unit)} | {_cell(_value(key.default))} "
                   f"| {_cell(_range(key))} | {_cell(key.help)} | {_cell(engine)} |")
    return "\n".join(out).lstrip("\n") + "\n"


def builtin_scenarios() -> str:
    """A list of the built-in scenarios, each with what it is (scenario.builtin_about)."""
    from predstop.scenario import builtin_about, builtin_names

    lines = []
    for name in builtin_names():
        about = builtin_about(name)
        lines.append(f"- `{name}` — {_cell(about)}" if about else f"- `{name}`")
    return "\n".join(lines) + "\n"


def included(path: str, root: Path) -> str:
    """A repository file's Markdown without its first-level title (the page has its own)."""
    text = (root / path).read_text(encoding="utf-8")
    return re.sub(r"\A# .*\n", "", text)


def on_page_markdown(markdown: str, page: Any, config: Any, files: Any) -> str:
    root = Path(config["config_file_path"]).parent
    markdown = INCLUDE_MARKER.sub(lambda m: included(m.group(1), root), markdown)
    if KEYS_MARKER in markdown:
        markdown = markdown.replace(KEYS_MARKER, scenario_key_table())
    if BUILTINS_MARKER in markdown:
        markdown = markdown.replace(BUILTINS_MARKER, builtin_scenarios())
    return markdown


def on_page_content(html: str, page: Any, config: Any, files: Any) -> str:
    return html.replace(UNSET_DEFAULT, "")
