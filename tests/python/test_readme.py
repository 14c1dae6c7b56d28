"""The README is the front door: at most 200 lines, it starts with the two set-up commands (the
contract .ci/run relies on), and its Python and C++ examples are run exactly as printed, their
output compared with the output the README shows under them."""

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"


def fenced_block(text: str, marker: str) -> str:
    """The body of the fenced block that follows the line `<!-- marker -->`."""
    match = re.search(rf"^<!-- {re.escape(marker)} -->\n+```[a-z+]*\n(.*?)^```$", text, re.M | re.S)
    assert match, f"README has no fenced block after <!-- {marker} -->"
    return match.group(1)


def test_the_readme_is_short_and_starts_with_the_two_commands():
    lines = README.read_text(encoding="utf-8").splitlines()
    assert len(lines) <= 200
    assert lines[:6] == ["# predstop", "", "```sh", "bash .ci/setup && .venv/bin/predstop compare",
                         "bash .ci/test", "```"]


def test_the_readme_names_the_python_the_tests_run_on_as_tested():
    major, minor = sys.version_info[:2]
    assert f"Tested on CPython {major}.{minor}" in README.read_text(encoding="utf-8")


def test_the_examples_are_at_most_15_lines():
    text = README.read_text(encoding="utf-8")
    for language in ("python", "cpp"):
        assert len(fenced_block(text, f"readme-example: {language}").splitlines()) <= 15, language


def test_the_python_example_runs_as_printed(tmp_path):
    text = README.read_text(encoding="utf-8")
    code = fenced_block(text, "readme-example: python")
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == fenced_block(text, "readme-output: python")


def _eigen_flags() -> list[str]:
    proc = subprocess.run(["pkg-config", "--cflags", "eigen3"], capture_output=True, text=True)
    assert proc.returncode == 0, f"pkg-config finds no eigen3: {proc.stderr}"
    return shlex.split(proc.stdout)


def test_the_cpp_example_compiles_strictly_and_runs_as_printed(tmp_path):
    text = README.read_text(encoding="utf-8")
    source = tmp_path / "example.cpp"
    source.write_text(fenced_block(text, "readme-example: cpp"), encoding="utf-8")
    compiler = os.environ.get("CXX") or shutil.which("c++") or shutil.which("g++")
    assert compiler, "no C++ compiler (.ci/setup installs g++)"
    exe = tmp_path / "example"
    # The core's own rules: -fno-exceptions -fno-rtti, warnings as errors (as core_strict_compile).
    build = subprocess.run([compiler, "-std=c++17", "-O1", "-fno-exceptions", "-fno-rtti", "-Wall", "-Wextra",
                            "-Werror", f"-I{ROOT / 'cpp' / 'include'}", *_eigen_flags(), str(source), "-o", str(exe)],
                           capture_output=True, text=True, timeout=600)
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert run.stdout == fenced_block(text, "readme-output: cpp")


def test_every_link_of_the_readme_resolves_to_a_file_in_the_repository():
    text = README.read_text(encoding="utf-8")
    targets = re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", text)
    assert targets, "the README links into the manual"
    for target in targets:
        assert not target.startswith(("http:", "https:", "/")), target
        assert (ROOT / target).is_file(), target


def test_the_readme_shows_what_predstop_compare_prints():
    from click.testing import CliRunner

    from predstop.cli import main

    text = README.read_text(encoding="utf-8")
    shown = re.search(r"^```console\n\$ predstop compare\n(.*?)^```$", text, re.M | re.S)
    assert shown, "README shows no `predstop compare`"
    result = CliRunner().invoke(main, ["compare"], catch_exceptions=False)
    assert result.exit_code == 0
    assert result.output == shown.group(1)
