"""mkdocs hooks of the documentation site (``mkdocs.yml``: ``hooks``).

What the site needs that plain mkdocs does not do, kept here so that the Markdown files
stay readable on their own (on GitHub, in an editor):

* **Home page**: ``README.md`` becomes ``index.md``.
* **Links out of docs/** (README's ``docs/user_guide.md``, the user guide's sweep figure in
  ``verification/figures/``): a link into ``docs/`` points at the page, a repository image
  is copied to ``repo/PATH`` on the site, any other repository file is shown as its path.
* **Examples**: every ``examples/NN_name.py`` (a jupytext percent script) becomes a page
  ``examples/NN_name.md``: its markdown cells as text, its code cells as Python blocks, and
  after each code cell the figures it saves (``save(fig, "NAME")``) from the committed
  copies in ``docs/examples/figures/NAME.png``; the script itself is offered for download.
* **API reference**: a line ``<!-- api-modules PACKAGE -->`` in ``docs/api/*.md`` becomes one
  mkdocstrings section per module of the package (found on disk: new modules appear without
  editing the page; ``__main__`` and ``test_*`` modules are left out).
* **Verification report**: its figure links point at ``verification-output/``, which only
  ``python -m verification report`` writes; on the site they become a line saying so.
* **Code names as links**: on the guides and example pages, a code span that names an
  object of the project (``sph2d.equations:momentum_eq14``, ``analytic.HerschelBulkley``,
  ``sw1d.solver``) links to its API entry when the API pages render it (an *optional*
  mkdocs-autorefs reference: a name they do not render, e.g. a private helper, stays plain
  code, without a warning). Explicit Markdown links (the model guide's equation table,
  ``tools/link_equations.py``) are left as they are.
"""
from __future__ import annotations

import os
import re
from pathlib import Path

from mkdocs.structure.files import File

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
EXAMPLES = ROOT / "examples"
EXAMPLE_FIGURES = ROOT / "docs" / "examples" / "figures"

_LINK = re.compile(r"(!?)\[([^\]]*)\]\(([^)\s]+)\)")
_SAVE = re.compile(r"""\bsave\(\s*\w+\s*,\s*["']([\w.\-]+)["']\s*\)""")
_API_MODULES = re.compile(r"^<!-- api-modules (\w+) -->$", re.MULTILINE)
_CODE_NAME = re.compile(r"(?<![\[`])`((?:analytic|muddy_data|sph2d|sw1d|verification)"
                        r"(?:\.[A-Za-z]\w*)*(?::[A-Za-z]\w*(?:\.[A-Za-z]\w*)*)?)`(?![\]`])")
_REPORT_FIGURE = re.compile(r"^!\[([^\]]*)\]\(\.\./verification-output/(\S+)\)$", re.MULTILINE)


def example_scripts() -> list[Path]:
    """The example scripts, in the order a student runs them."""
    return sorted(EXAMPLES.glob("[0-9][0-9]_*.py"))


# ---------------------------------------------------------------------------- repository links
def _is_external(target: str) -> bool:
    return bool(re.match(r"[a-z]+:", target)) or target.startswith("#")


def repository_images(source: Path) -> list[Path]:
    """Images of the repository outside docs/ that the Markdown file ``source`` shows."""
    found = []
    for bang, _, target in _LINK.findall(source.read_text(encoding="utf-8")):
        if bang and not _is_external(target):
            path = (source.parent / target.partition("#")[0]).resolve()
            if path.is_file() and DOCS not in path.parents and ROOT in path.parents:
                found.append(path)
    return found


def site_uri(path: Path) -> str:
    """Where a repository file outside docs/ lies on the site: under repo/."""
    return "repo/" + path.relative_to(ROOT).as_posix()


def relink(markdown: str, source: Path, page_uri: str) -> str:
    """The links of ``markdown`` (from the file ``source``, the page ``page_uri``) that leave
    docs/: into docs/ -> the page; a repository image -> its copy under repo/ (see
    :func:`site_uri`); any other repository file -> its path as code (the site does not
    serve the sources; the API pages show them)."""
    page_dir = Path(page_uri).parent

    def replace(match):
        bang, title, target = match.groups()
        if _is_external(target):
            return match.group(0)
        path_text, _, anchor = target.partition("#")
        path = (source.parent / path_text).resolve()
        if DOCS == path or DOCS in path.parents:
            if source.parent == DOCS or DOCS in source.parents:
                return match.group(0)                  # a link within docs/: as it is
            new = Path(os.path.relpath(path, DOCS / page_dir)).as_posix()
        elif bang and path.is_file() and ROOT in path.parents:
            new = Path(os.path.relpath(ROOT / "docs" / site_uri(path), DOCS / page_dir)).as_posix()
        else:
            shown = path.relative_to(ROOT).as_posix() if ROOT in path.parents else path_text
            return f"`{shown}`" if title in (path_text, shown, f"`{shown}`") else f"{title} (`{shown}`)"
        return f"{bang}[{title}]({new}{'#' + anchor if anchor else ''})"

    return _LINK.sub(replace, markdown)


# ---------------------------------------------------------------------------- examples
def _cells(text: str):
    """(kind, lines) of a jupytext percent script, its YAML header left out."""
    lines = text.splitlines()
    if lines and lines[0].strip() == "# ---":
        end = next(k for k in range(1, len(lines)) if lines[k].strip() == "# ---")
        lines = lines[end + 1:]
    cells, kind, body = [], None, []
    for line in lines:
        if line.startswith("# %%"):
            if kind is not None:
                cells.append((kind, body))
            kind, body = ("markdown" if "[markdown]" in line else "code"), []
        elif kind is not None:
            body.append(line)
    if kind is not None:
        cells.append((kind, body))
    return cells


def _strip_blank(lines):
    while lines and not lines[0].strip():
        lines = lines[1:]
    while lines and not lines[-1].strip():
        lines = lines[:-1]
    return lines


def example_page(script: Path) -> str:
    """The Markdown page of one example script (see the module docstring)."""
    out, titled = [], False
    for kind, body in _cells(script.read_text(encoding="utf-8")):
        body = _strip_blank(body)
        if not body:
            continue
        if kind == "markdown":
            text = [line[2:] if line.startswith("# ") else line.lstrip("#") for line in body]
            out.append("\n".join(text))
            if not titled and text[0].startswith("# "):
                titled = True
                out.append(
                    f'!!! tip "Run it yourself"\n'
                    f"    `python examples/{script.name}` from the repository root (figures go to\n"
                    f"    `examples/figures/`), or open it as a notebook: `jupytext --to notebook\n"
                    f"    examples/{script.name}` (or the jupytext extension of Jupyter). "
                    f"[Download the script]({script.name}).\n"
                    f"    It runs in CI (`tests/test_examples.py`), so what you read here works.")
        else:
            code = "\n".join(body)
            out.append(f"```python\n{code}\n```")
            for name in _SAVE.findall(code):
                out.append(f"![{name}](figures/{name}.png)")
    return "\n\n".join(out) + "\n"


# ---------------------------------------------------------------------------- API pages
def package_modules(package: str) -> list[str]:
    """Dotted names of the modules of ``package`` (subpackages too), from the files."""
    base = ROOT / package
    names = []
    for path in sorted(base.rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        if "__pycache__" in parts or not (path.parent / "__init__.py").is_file():
            continue
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if parts[-1] == "__main__" or parts[-1].startswith("test_") or \
                any(p.startswith("_") for p in parts[1:]):
            continue
        names.append(".".join(parts))
    return sorted(set(names) - {package})


def api_modules_markdown(package: str) -> str:
    return "\n\n".join(f"::: {name}" for name in package_modules(package))


# ---------------------------------------------------------------------------- code names
def link_code_names(markdown: str) -> str:
    """Code spans naming project objects as optional autorefs (fenced blocks untouched)."""
    out, fenced = [], False
    for line in markdown.split("\n"):
        if line.lstrip().startswith("```"):
            fenced = not fenced
        if not fenced:
            line = _CODE_NAME.sub(
                lambda m: f'<autoref identifier="{m.group(1).replace(":", ".")}" optional>'
                          f"<code>{m.group(1)}</code></autoref>", line)
        out.append(line)
    return "\n".join(out)


# ---------------------------------------------------------------------------- hooks
def on_files(files, config):
    readme = ROOT / "README.md"
    files.append(File.generated(config, "index.md",
                                content=relink(readme.read_text(encoding="utf-8"), readme, "index.md")))
    images = {path for source in [readme, *sorted(DOCS.rglob("*.md"))] for path in repository_images(source)}
    for path in sorted(images):
        files.append(File.generated(config, site_uri(path), abs_src_path=str(path)))
    for script in example_scripts():
        files.append(File.generated(config, f"examples/{script.stem}.md", content=example_page(script)))
        files.append(File.generated(config, f"examples/{script.name}", abs_src_path=str(script)))
    return files


def on_page_markdown(markdown, page, config, files):
    src = page.file.src_uri
    if src.startswith("api/"):
        return _API_MODULES.sub(lambda m: api_modules_markdown(m.group(1)), markdown)
    if src.startswith("verification_report"):
        markdown = _REPORT_FIGURE.sub(
            lambda m: f"*Figure `{m.group(1)}`: drawn by `python -m verification report` into "
                      f"`verification-output/{m.group(2)}`.*\n", markdown)
    if not page.file.generated_by:
        markdown = relink(markdown, DOCS / src, src)
    return link_code_names(markdown)
