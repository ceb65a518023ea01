"""Every example of ``examples/`` runs, checks its own physics and draws what the site shows.

Each example script runs as a student runs it (``python examples/NN_name.py``), in a fresh
temporary folder, with ``MPLBACKEND=Agg`` and its figures sent to that folder
(``MUDDY_EXAMPLES_OUT``). It must exit 0, which means that its own assertions held (the
plug half-width is tau_c / G, the observed Ritter order is about 1, SPH is within 5 % of
FiPy, ...: each example's last cell), print its closing "checks passed" line, and write
exactly the figures that its documentation page shows: the committed copies in
``docs/examples/figures/`` (refresh them with ``MUDDY_EXAMPLES_OUT=docs/examples/figures
python examples/NN_name.py``).

The scripts are Jupyter notebooks in jupytext's percent format; the notebook test reads
each one with jupytext, as Jupyter would, and checks the teaching frame: a markdown cell
first, saying what the student learns and what to look at. The first example is also
converted to an ``.ipynb`` and its code cells run one after the other in one namespace
without ``__file__``, as a Jupyter kernel runs them (figures then go to ``figures/`` in
the working folder).

Measured on 2 shared cores with a warm numba cache (sph2d compiled by the tests before
these, as in CI): 01 4-5 s, 02 5-6 s, 03 4-5 s, 04 17-26 s, 05 21-24 s, 06 24-28 s, the
notebook run of 01 4 s: 85-105 s in all. A cold cache adds about 40 s of sph2d
compilation (explicit and implicit paths) to example 04.
"""
import os
import re
import subprocess
import sys
from pathlib import Path

import jupytext
import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob("[0-9][0-9]_*.py"))
FIGURES = ROOT / "docs" / "examples" / "figures"
SAVED = re.compile(r"""\bsave\(\s*\w+\s*,\s*["']([\w.\-]+)["']\s*\)""")


def test_the_series_is_complete():
    assert [p.name[:2] for p in EXAMPLES] == ["01", "02", "03", "04", "05", "06"]


@pytest.mark.parametrize("script", EXAMPLES, ids=lambda p: p.stem)
def test_example_is_a_teaching_notebook(script):
    notebook = jupytext.read(script, fmt="py:percent")
    cells = notebook.cells
    assert cells[0].cell_type == "markdown" and cells[0].source.startswith("# ")
    assert "**What you learn.**" in cells[0].source and "**What to look at.**" in cells[0].source
    assert sum(c.cell_type == "code" for c in cells) >= 3
    assert sum(c.cell_type == "markdown" for c in cells) >= 3
    assert cells[-1].cell_type == "code" and "assert" in cells[-1].source


@pytest.mark.parametrize("script", EXAMPLES, ids=lambda p: p.stem)
def test_example_runs_and_checks_itself(script, tmp_path):
    figures = tmp_path / "figures"
    env = dict(os.environ, MPLBACKEND="Agg", MUDDY_EXAMPLES_OUT=str(figures))
    done = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=900)
    output = done.stdout + done.stderr
    assert done.returncode == 0, f"{script.name} failed:\n{output[-6000:]}"
    assert "checks passed" in done.stdout.splitlines()[-1], output[-3000:]

    written = sorted(p.name for p in figures.glob("*.png"))
    shown = sorted(f"{name}.png" for name in SAVED.findall(script.read_text(encoding="utf-8")))
    committed = sorted(p.name for p in FIGURES.glob(f"{script.name[:2]}_*.png"))
    assert written == shown, "every save(fig, NAME) call must write NAME.png"
    assert committed == written, (
        f"docs/examples/figures/ must hold exactly the figures {script.name} draws; refresh with "
        f"MUDDY_EXAMPLES_OUT=docs/examples/figures python examples/{script.name}")
    for name in written:
        assert (figures / name).stat().st_size > 5000, f"{name} looks empty"


NOTEBOOK_RUNNER = """
import sys, nbformat
notebook = nbformat.read(sys.argv[1], as_version=4)
namespace = {"__name__": "__main__"}              # a kernel has no __file__
for cell in notebook.cells:
    if cell.cell_type == "code":
        exec(compile(cell.source, "<cell>", "exec"), namespace)
"""


def test_first_example_runs_as_a_notebook(tmp_path):
    script = EXAMPLES[0]
    jupytext.write(jupytext.read(script, fmt="py:percent"), tmp_path / f"{script.stem}.ipynb")
    env = {k: v for k, v in os.environ.items() if k != "MUDDY_EXAMPLES_OUT"}
    env["MPLBACKEND"] = "Agg"
    done = subprocess.run([sys.executable, "-c", NOTEBOOK_RUNNER, f"{script.stem}.ipynb"], cwd=tmp_path,
                          env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, (done.stdout + done.stderr)[-4000:]
    assert sorted(p.name for p in (tmp_path / "figures").glob("*.png")) == \
        sorted(p.name for p in FIGURES.glob("01_*.png"))

