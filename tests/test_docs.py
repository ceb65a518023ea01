"""The documentation site builds without a warning, and the model guide links every paper
equation to the API entry of the function that implements it.

``mkdocs build --strict`` (``mkdocs.yml``: mkdocs-material, mkdocstrings for the API
pages, the hooks of ``tools/mkdocs_hooks.py``) turns every warning into a failure: a broken
link, a link to an anchor that does not exist (``validation: anchors``), a page missing from
the navigation, a docstring cross-reference that does not resolve. The site goes to a
temporary folder. Measured: 7-17 s on 2 shared cores (griffe reads the sources; nothing
is imported or executed, so numba compiles nothing).

The docs tools are part of the ``test`` extra (``pip install -e ".[test]"``), so CI always
builds the site: nothing here is skipped.
"""
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import link_equations  # noqa: E402  (tools/ is not a package)
import mkdocs_hooks  # noqa: E402


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    out = tmp_path_factory.mktemp("site")
    env = dict(os.environ, NO_MKDOCS_2_WARNING="1")
    done = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(out)],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    output = done.stdout + done.stderr
    assert done.returncode == 0, f"mkdocs build --strict failed:\n{output[-6000:]}"
    assert "WARNING" not in output, output[-6000:]
    return out


def test_every_page_is_built(site):
    for page in ("index.html", "user_guide/index.html", "model_guide/index.html",
                 "verification_report/index.html", "verification_report_full/index.html",
                 "examples/index.html", "api/analytic/index.html", "api/sw1d/index.html",
                 "api/sph2d/index.html", "api/verification/index.html"):
        assert (site / page).is_file(), page
    for script in mkdocs_hooks.example_scripts():
        page = (site / "examples" / script.stem / "index.html").read_text(encoding="utf-8")
        assert (site / "examples" / script.name).is_file()
        shown = re.findall(r'src="\.\./figures/([\w.\-]+\.png)"', page)
        assert shown == [f"{name}.png" for name in mkdocs_hooks._SAVE.findall(script.read_text())]
        for name in shown:
            assert (site / "examples" / "figures" / name).is_file(), name


def test_every_equation_links_to_its_function(site):
    guide = (ROOT / "docs" / "model_guide.md").read_text(encoding="utf-8")
    assert not link_equations.unlinked_rows(guide), "run python tools/link_equations.py"
    rows = [line for line in guide.splitlines() if link_equations._ROW.match(line)]
    assert len(rows) == 17                        # (1)-(19), with (7)-(8) and (9)-(10) joined
    html = {}
    for page, anchor in re.findall(r"\]\(api/(\w+)\.md#([\w.]+)\)", "\n".join(rows)):
        if page not in html:
            html[page] = (site / "api" / page / "index.html").read_text(encoding="utf-8")
        assert f'id="{anchor}"' in html[page], f"api/{page}: no anchor {anchor}"
    built = (site / "model_guide" / "index.html").read_text(encoding="utf-8")
    assert 'href="../api/sph2d/#sph2d.equations.momentum_eq14"' in built


def test_the_linker_is_idempotent():
    guide = (ROOT / "docs" / "model_guide.md").read_text(encoding="utf-8")
    assert link_equations.link_table(guide) == guide
    raw = "| (11) | SPH continuity | `sph2d.equations:continuity`, `momentum_eq12`, `B = inf`, `sph2d.solver:Simulation._evaluate` |"
    linked = link_equations.link_table(raw)
    assert "[`sph2d.equations:continuity`](api/sph2d.md#sph2d.equations.continuity)" in linked
    assert "[`momentum_eq12`](api/sph2d.md#sph2d.equations.momentum_eq12)" in linked
    assert "`B = inf`" in linked and "[`sph2d.solver:Simulation._evaluate`]" not in linked
    assert link_equations.link_table(linked) == linked


def test_api_pages_list_every_module():
    modules = mkdocs_hooks.package_modules("verification")
    assert "verification.cases.laigle_a" in modules and "verification.casefile" in modules
    assert not [m for m in modules if m.rsplit(".", 1)[-1].startswith("test_") or m.endswith("__main__")]
    assert "sph2d.implicit" in mkdocs_hooks.package_modules("sph2d")
