"""The manual (docs/, mkdocs.yml) builds with `mkdocs build --strict`, and its generated pages cannot
drift from the code: every option of every command is in the CLI reference, every scenario key in
the key table. MkDocs is a test dependency (.ci/setup installs it): without it these tests fail."""

import html
import os
import re
import subprocess
import sys
from pathlib import Path

import click
import pytest

from predstop.cli import main
from predstop.scenario import SCHEMA

ROOT = Path(__file__).resolve().parents[2]


def page_text(path: Path) -> str:
    """The visible text of a built page: tags dropped, entities decoded, whitespace collapsed."""
    body = re.sub(r"<(script|style)\b.*?</\1>", " ", path.read_text(encoding="utf-8"), flags=re.S)
    return " ".join(html.unescape(re.sub(r"<[^>]+>", " ", body)).split())


def commands(group: click.Group, prefix: str = "predstop"):
    """(full name, command) of every command below `group`, groups included."""
    for name, command in sorted(group.commands.items()):
        full = f"{prefix} {name}"
        yield full, command
        if isinstance(command, click.Group):
            yield from commands(command, full)


def missing_options(text: str, command: click.Command) -> list[str]:
    """The option strings (--scenario, -h, …) of `command` that `text` does not contain."""
    names = [o for p in command.params if isinstance(p, click.Option) for o in (*p.opts, *p.secondary_opts)]
    return [o for o in names if not re.search(rf"(?<![\w-]){re.escape(o)}(?![\w-])", text)]


def command_sections(page: Path) -> dict[str, str]:
    """The text of each command's section of the CLI reference, keyed by the full command name."""
    source = page.read_text(encoding="utf-8")
    heads = [(m.start(), page_text_fragment(m.group(1))) for m in re.finditer(r"<h[1-6][^>]*>(.*?)</h[1-6]>", source, re.S)]
    sections = {}
    for i, (start, title) in enumerate(heads):
        end = heads[i + 1][0] if i + 1 < len(heads) else len(source)
        sections[title.replace("¶", "").strip()] = " ".join(html.unescape(re.sub(r"<[^>]+>", " ", source[start:end])).split())
    return sections


def page_text_fragment(fragment: str) -> str:
    return " ".join(html.unescape(re.sub(r"<[^>]+>", " ", fragment)).split())


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("site")
    proc = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--quiet", "--site-dir", str(out)],
                          cwd=ROOT, capture_output=True, text=True, timeout=600,
                          env={**os.environ, "NO_MKDOCS_2_WARNING": "1"})
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return out


def test_every_option_of_every_command_is_in_the_cli_reference(site):
    sections = command_sections(site / "cli" / "index.html")
    for name, command in commands(main):
        assert name in sections, f"{name}: no section in the CLI reference"
        assert missing_options(sections[name], command) == [], name
    assert missing_options(sections["predstop"], main) == []
    assert "Sentinel" not in page_text(site / "cli" / "index.html")  # click's "no default" marker


def test_every_scenario_key_is_in_the_key_table_with_its_unit(site):
    text = page_text(site / "scenarios" / "index.html")
    for key in SCHEMA:
        row = re.search(rf"(?<![\w.]){re.escape(key.path)} {key.kind.__name__} (\S+)", text)
        assert row, f"{key.path}: not in the key table"
        if key.unit:
            assert row.group(1) == key.unit, key.path


def test_the_api_page_is_generated_from_the_docstrings(site):
    text = page_text(site / "api" / "index.html")
    for name in ("load_scenario", "run", "compare", "sweep"):
        assert re.search(rf"(?<![\w.]){name} \( scenario|(?<![\w.]){name} \( source", text), name
    assert "Returns:" in text and "Raises:" in text and "ScenarioError" in text


def test_the_recorded_results_are_the_benchmarks_own_file(site):
    text = page_text(site / "results" / "index.html")
    headings = re.findall(r"^## (.+)$", (ROOT / "bench" / "RESULTS.md").read_text(encoding="utf-8"), re.M)
    assert headings and all(" ".join(h.replace("`", "").split()) in text for h in headings)


def test_the_checks_can_fail():
    # A page without the options misses all of them; one with them misses none.
    run = main.commands["run"]
    assert "--scenario" in missing_options("predstop run --scenario-file", run)
    full = " ".join(o for p in run.params if isinstance(p, click.Option) for o in (*p.opts, *p.secondary_opts))
    assert missing_options(full, run) == []


def test_every_design_reference_resolves_inside_the_repository():
    # The code cites the design by section (docs/design.md §n); no file cites a design outside it.
    foreign_notes = "DES" + "IGN"  # spelled so that this file does not contain it
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    design = (ROOT / "docs" / "design.md").read_text(encoding="utf-8")
    sections = set(re.findall(r"^## (\d+)\. ", design, re.M))
    cited = 0
    for name in files:
        path = ROOT / name
        if path.suffix in {".png", ".so"} or not path.is_file():
            continue
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        assert foreign_notes not in text, f"{name} cites {foreign_notes}, which is not in the repository"
        for number in re.findall(r"docs/design\.md §(\d+)", text):
            assert number in sections, f"{name}: docs/design.md has no §{number}"
            cited += 1
    assert cited > 0
