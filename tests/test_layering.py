"""The dependency direction of the packages, read from their import statements (``ast``).

    verification  ->  sph2d, sw1d  ->  analytic  ->  muddy_data

* neither solver imports the other;
* nothing in ``sph2d/``, ``sw1d/`` or ``analytic/`` imports ``verification``, except the
  command-line entry points ``sph2d/__main__.py`` and ``sw1d/__main__.py``, which reuse
  its single-model runner;
* ``analytic`` imports no solver; ``muddy_data`` (the reference data) imports nothing of
  the project.

Both ``import x`` and ``from x import y`` count, wherever they stand (function bodies
too), as do ``importlib.import_module("x")`` and ``__import__("x")`` with a literal name.
"""
import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PROJECT_PACKAGES = {"analytic", "muddy_data", "sph2d", "sw1d", "verification"}
FORBIDDEN = {
    "sph2d": {"sw1d", "verification"},
    "sw1d": {"sph2d", "verification"},
    "analytic": {"sph2d", "sw1d", "verification"},
    "muddy_data": PROJECT_PACKAGES - {"muddy_data"},
}
ENTRY_POINTS_MAY_IMPORT = {"verification"}
"""What ``__main__.py`` of a package may import beyond its library (the runner)."""


def imported_packages(tree):
    """(line, top-level package) of every absolute import in a module's syntax tree."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name.split(".")[0]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.lineno, node.module.split(".")[0]
        elif isinstance(node, ast.Call) and _is_dynamic_import(node.func) and node.args:
            first = node.args[0]
            if isinstance(first, ast.Constant) and isinstance(first.value, str):
                yield node.lineno, first.value.split(".")[0]


def _is_dynamic_import(func) -> bool:
    name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", None)
    return name in ("import_module", "__import__")


def violations(package: str) -> list[str]:
    """'file:line imports X' for every forbidden import in ``package``."""
    found = []
    for path in sorted((ROOT / package).rglob("*.py")):
        forbidden = FORBIDDEN[package]
        if path.name == "__main__.py":
            forbidden = forbidden - ENTRY_POINTS_MAY_IMPORT
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        for line, imported in imported_packages(tree):
            if imported in forbidden:
                found.append(f"{path.relative_to(ROOT)}:{line} imports {imported}")
    return found


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_package_imports_follow_the_layering(package):
    assert (ROOT / package / "__init__.py").is_file()
    found = violations(package)
    assert not found, (f"{package} must not import {', '.join(sorted(FORBIDDEN[package]))} "
                       f"(see {Path(__file__).name}):\n" + "\n".join(found))


def test_the_checker_sees_every_kind_of_import():
    source = ("import sw1d.solver\nfrom verification.cases import CASES\nfrom . import kernels\n"
              "def f():\n    import importlib\n    return importlib.import_module('verification')\n")
    assert sorted(imported_packages(ast.parse(source))) == [
        (1, "sw1d"), (2, "verification"), (5, "importlib"), (6, "verification")]
