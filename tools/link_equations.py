"""Link the model guide's equation table to the API reference: ``python tools/link_equations.py``.

In the table of section 1 of ``docs/model_guide.md`` (one row per equation of the paper),
every code span that names a public function or class of the project, written
``module:name`` (or a bare ``name`` after such a mention in the same cell, e.g.
``sph2d.equations:momentum_eq12``, ``momentum_eq14``), becomes a link to its anchor on
the API pages, ``api/PACKAGE.md#module.name``: a link that also works on GitHub (to the
page). The text stays as it was. Names that the API pages do not render (private ones such
as ``Simulation._evaluate``) and code that is not a name (``B = inf``) are left alone.

The script is idempotent: run it again after editing the table. ``--check`` only reports
the rows that have no link (exit status 1 if any); ``tests/test_docs.py`` asserts that
every row links, and ``mkdocs build --strict`` that every anchor exists.
"""
from __future__ import annotations

import argparse
import importlib
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GUIDE = ROOT / "docs" / "model_guide.md"
PACKAGES = ("analytic", "muddy_data", "sph2d", "sw1d", "verification")
_ROW = re.compile(r"^\| \(\d+\)")
_SPAN = re.compile(r"(?<!\[)`([^`]+)`(?!\]\()")
_NAME = re.compile(r"^[A-Za-z][\w]*(?:\.[A-Za-z][\w]*)*$")


def table_rows(lines):
    """Indices of the rows of the equation table (the first table of section 1)."""
    return [k for k, line in enumerate(lines) if _ROW.match(line)]


def resolve(module: str, name: str) -> bool:
    """Whether ``module`` has the public attribute path ``name``."""
    if any(part.startswith("_") for part in name.split(".")):
        return False
    try:
        obj = importlib.import_module(module)
    except ImportError:
        return False
    for part in name.split("."):
        if not hasattr(obj, part):
            return False
        obj = getattr(obj, part)
    return True


def link_cell(cell: str) -> str:
    """The cell with every resolvable name linked (see the module docstring)."""
    current = None

    def replace(match):
        nonlocal current
        text = match.group(1)
        module, sep, name = text.partition(":")
        if sep and module.split(".")[0] in PACKAGES and _NAME.match(module) and _NAME.match(name):
            current = module
        elif not sep and current and _NAME.match(text):
            module, name = current, text
        else:
            return match.group(0)
        if not resolve(module, name):
            return match.group(0)
        return f"[`{text}`](api/{module.split('.')[0]}.md#{module}.{name})"

    return _SPAN.sub(replace, cell)


def link_table(text: str) -> str:
    lines = text.split("\n")
    for k in table_rows(lines):
        cells = lines[k].split("|")
        cells[3] = link_cell(cells[3])            # "| eq. | what | implemented in |"
        lines[k] = "|".join(cells)
    return "\n".join(lines)


def unlinked_rows(text: str) -> list[str]:
    lines = text.split("\n")
    return [lines[k] for k in table_rows(lines) if "](api/" not in lines[k]]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only report rows without a link")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    text = GUIDE.read_text(encoding="utf-8")
    if not args.check:
        text = link_table(text)
        GUIDE.write_text(text, encoding="utf-8")
    missing = unlinked_rows(text)
    for row in missing:
        print(f"no API link: {row}")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
