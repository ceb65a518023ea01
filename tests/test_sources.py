"""Nothing in the project leans on a folder beside the checkout or on one machine's paths.

The reference data are package data (``muddy_data``), so a clone placed anywhere, or an
installed wheel, is complete. This scans the project's code, tests, docs and CI for

* the sibling ``shared`` folder the data once lived in (the parent-relative path to it,
  its ``data`` and ``reference`` subfolders, a path part ``"shared"`` in Python code);
* absolute paths of a machine (``/work/...``, ``/home/...``, ``/Users/...``, ...);

and fails naming file, line and the text. Two files are allowed to know about the
shared folder, for a stated reason (``ALLOWED``); the data-set folders of ``muddy_data``
are verbatim copies of their sources and are not scanned.
"""
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCANNED_FOLDERS = ("analytic", "muddy_data", "sph2d", "sw1d", "verification", "tests", "docs",
                   "benchmarks", ".ci", "examples", "tools")
SCANNED_TOP_FILES = ("README.md", "pyproject.toml", "conftest.py", "mkdocs.yml")
SCANNED_SUFFIXES = {".py", ".md", ".toml", ".cfg", ".txt", ".sh", ""}
PATTERNS = {
    "the sibling shared folder": re.compile(r"\.\./shared|\bshared/(?:data|reference)\b"),
    "an absolute path of a machine": re.compile(r"(?<![\w.~-])/(?:work|home|Users|root|scratch|mnt|media)/"),
}
PYTHON_PATTERNS = {"a path part 'shared'": re.compile(r"""(["'])shared\1""")}
ALLOWED = {
    "tests/muddy_data/test_data_files.py":
        "compares the packaged data with the shared data beside the checkout, when there are any",
    ".ci/run": "points that comparison at the shared data CI lays beside the checkout",
    "tests/test_sources.py": "this scan's own patterns",
}


def scanned_files():
    """The project's text files (relative paths), the verbatim data-set copies left out."""
    files = [ROOT / name for name in SCANNED_TOP_FILES]
    for folder in SCANNED_FOLDERS:
        for path in (ROOT / folder).rglob("*"):
            parts = path.relative_to(ROOT).parts
            if (path.is_file() and path.suffix in SCANNED_SUFFIXES and "__pycache__" not in parts
                    and not (parts[0] == "muddy_data" and len(parts) > 2)):
                files.append(path)
    return sorted(path.relative_to(ROOT).as_posix() for path in files)


def findings(relative: str, root: Path = ROOT) -> list[str]:
    """'file:line: <what> in: <line>' for every match in one file."""
    patterns = dict(PATTERNS, **(PYTHON_PATTERNS if relative.endswith(".py") else {}))
    found = []
    text = (root / relative).read_text(encoding="utf-8")
    for number, line in enumerate(text.splitlines(), start=1):
        for what, pattern in patterns.items():
            if pattern.search(line):
                found.append(f"{relative}:{number}: {what} in: {line.strip()}")
    return found


def test_no_source_refers_to_a_sibling_shared_folder_or_a_machine_path():
    files = scanned_files()
    assert "analytic/dambreak.py" in files and "README.md" in files and "docs/user_guide.md" in files
    found = [line for relative in files if relative not in ALLOWED for line in findings(relative)]
    assert not found, ("the project must work from a clone placed anywhere: read the reference "
                       "data through muddy_data, write paths relative or from tempfile/tmp_path:\n"
                       + "\n".join(found))


SHARED = "shared"  # the samples are spelled in pieces: the sources must not hold what they forbid


@pytest.mark.parametrize("text, hits", [
    (f'shared = Path(__file__).parents[1].parent / "{SHARED}"', 1),
    (f"The data live in `../{SHARED}/data/` next to the checkout", 1),
    (f"``/work/{SHARED}/data/ancey2008/SOURCE.md``", 2),
    ("see https://example.org/home/page and muddy_data/ancey2008/SOURCE.md", 0),
])
def test_the_patterns(text, hits, tmp_path):
    (tmp_path / "sample.py").write_text(text + "\n")
    assert len(findings("sample.py", root=tmp_path)) == hits
