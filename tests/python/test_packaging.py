"""pyproject.toml tells the truth about what the package needs: requires-python is at least the
oldest version whose standard library has every module the package imports (tomllib: 3.11), and
the interpreter running the tests is one it admits."""

import ast
import re
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "cli" / "predstop"
# Standard-library modules newer than 3.8, with the version that added them.
NEW_MODULES = {"tomllib": (3, 11), "zoneinfo": (3, 9), "graphlib": (3, 9)}


def imported_modules() -> set[str]:
    names = set()
    for path in PACKAGE.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                names.update(a.name.split(".")[0] for a in node.names)
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                names.add(node.module.split(".")[0])
    return names


def lower_bound() -> tuple[int, int]:
    spec = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]["requires-python"]
    match = re.fullmatch(r">=\s*(\d+)\.(\d+)", spec.strip())
    assert match, f"requires-python {spec!r} is not of the form >=X.Y"
    return int(match.group(1)), int(match.group(2))


def test_requires_python_admits_no_version_without_a_module_the_package_imports():
    needed = max((NEW_MODULES[m] for m in imported_modules() if m in NEW_MODULES), default=(3, 8))
    assert lower_bound() >= needed


def test_the_running_interpreter_is_admitted():
    assert sys.version_info[:2] >= lower_bound()


def test_the_toml_writer_is_a_declared_dependency():
    deps = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]["dependencies"]
    assert "tomli_w" in imported_modules()
    assert any(re.match(r"tomli-w\b", d) for d in deps)
