"""The OpenFOAM adapter (verification.openfoam): its dictionaries, its converter, its errors,
and real interFoam runs through the adapter and the scorer.

The unit tests need no OpenFOAM. The real runs need interFoam on PATH (Debian: apt-get install
openfoam): without it they are skipped, or fail when MUDDY_REQUIRE_OPENFOAM=1 (a CI that
installs OpenFOAM must not skip them silently).
"""
import json
import math
import os
import shutil

import numpy as np
import pytest

from verification.cases import CASES
from verification.compare import observed_order
from verification.openfoam import cases as of_cases
from verification.openfoam.adapter import resolve
from verification.openfoam.biviscous import (biviscous_open_channel_velocity, biviscous_poiseuille_velocity,
                                            crossover_shear_rate)
from verification.openfoam.convert import (MODEL, column_depths, flume_tables, read_internal_field,
                                           time_folders)
from verification.openfoam.dictionaries import case_files, sampling_step, write_case
from verification.openfoam.errors import INSTALL_HINT, AdapterError
from verification.openfoam.fill import cell_fractions, clip_to_box, polygon_area
from verification.openfoam.settings import OpenFOAMSettings, papanastasiou_plateau

LAIGLE = CASES["laigle-a"]
LAYER = CASES["open-channel-hb"]


def _laigle(cell=0.02, *overrides):
    return resolve("laigle-a", ["t_end=0.5", *overrides], cell=cell)[3]


# ----------------------------------------------------------------------------- settings
def test_settings_are_validated_with_a_clear_message():
    assert OpenFOAMSettings(cell=0.01).threads == 1
    for kwargs, words in ((dict(cell=0.0), "cell"), (dict(cell=0.01, max_courant=2.0), "max_courant"),
                          (dict(cell=0.01, threads=0), "threads"), (dict(cell=0.01, nu0_cap=-1.0), "nu0_cap")):
        with pytest.raises(ValueError, match=words):
            OpenFOAMSettings(**kwargs)


def test_the_default_cap_is_the_papanastasiou_plateau_of_material_a():
    assert papanastasiou_plateau(19.0, 1410.0, 10.0) == pytest.approx(190.0 / 1410.0, rel=1e-15)
    assert _laigle().setup.nu0 == pytest.approx(0.134751773, rel=1e-8)
    assert resolve("laigle-a", ["t_end=0.5"], cell=0.02, nu0_cap=1.0)[3].setup.nu0 == 1.0


def test_gravity_constant_matches_the_cases():
    from verification.cases.common import GRAVITY

    assert of_cases.GRAVITY == GRAVITY


# ----------------------------------------------------------------------------- fill
def test_cell_fractions_integrate_a_triangle_exactly():
    triangle = [(-0.681, 0.0), (0.0, 0.0), (0.0, 0.143)]
    x = np.linspace(-0.7, 0.05, 38)
    y = np.linspace(0.0, 0.2, 11)
    alpha = cell_fractions(triangle, x, y)
    assert alpha.min() >= 0.0 and alpha.max() <= 1.0
    area = float(np.sum(alpha * np.outer(np.diff(y), np.diff(x))))
    assert area == pytest.approx(0.5 * 0.681 * 0.143, rel=1e-12)
    assert polygon_area(clip_to_box(triangle, -1, 1, -1, 1)) == pytest.approx(0.5 * 0.681 * 0.143, rel=1e-14)
    assert clip_to_box(triangle, 0.1, 0.2, 0.0, 1.0) == []


# ----------------------------------------------------------------------------- dictionaries
def test_transport_properties_hold_the_kinematic_herschel_bulkley_law():
    expressed = _laigle()
    text = case_files(expressed.setup)["constant/transportProperties"]
    law = expressed.params.rheology
    assert "transportModel  HerschelBulkley;" in text

    def value(name):
        line = next(l for l in text.splitlines() if l.strip().startswith(name + " "))
        return float(line.split("]")[1].strip(" ;"))

    assert value("tau0") == pytest.approx(law.tau_c / 1410.0, rel=1e-15)
    assert value("k") == pytest.approx(law.K / 1410.0, rel=1e-15)
    assert value("n") == pytest.approx(1.0 / 3.0, rel=1e-15)
    assert value("nu0") == pytest.approx(190.0 / 1410.0, rel=1e-15)
    assert "sigma   [1 0 -2 0 0 0 0] 0;" in text


def _vector(text, key):
    line = next(l for l in text.splitlines() if l.strip().startswith(key))
    return [float(v) for v in line.split("(")[1].split(")")[0].split()]


def test_gravity_is_tilted_into_the_bed_frame():
    expressed = _laigle()
    theta = math.atan(0.21)
    g = _vector(case_files(expressed.setup)["constant/g"], "value")
    assert g == pytest.approx([9.81 * math.sin(theta), -9.81 * math.cos(theta), 0.0], rel=1e-15)


def test_periodic_layer_drives_each_phase_with_its_own_weight():
    expressed = resolve("open-channel-hb", [], cell=0.1)[3]
    files = case_files(expressed.setup)
    theta = math.atan(0.1025)
    assert _vector(files["constant/g"], "value") == pytest.approx([0.0, -9.81 * math.cos(theta), 0.0])
    options = files["constant/fvOptions"]
    drives = [float(l.split("((")[1].split()[0]) for l in options.splitlines() if "((" in l]
    assert drives == pytest.approx([9.81 * math.sin(theta), 1e-3 * 9.81 * math.sin(theta)], rel=1e-14)
    mesh = files["system/blockMeshDict"]
    assert "mud (4 10 1)" in mesh and "air (4 3 1)" in mesh and "cyclic" in mesh


def test_mesh_and_control_dictionaries():
    expressed = _laigle(0.02)
    setup = expressed.setup
    files = case_files(setup, processes=2)
    assert setup.x0 <= -0.681 < setup.x0 + setup.cell and setup.x1 == pytest.approx(4.0)
    assert f"({setup.nx} {setup.ny} 1)" in files["system/blockMeshDict"]
    control = files["system/controlDict"]
    for line in ("writeFormat     ascii;", "endTime         0.5;", "writeInterval   0.01;", "objects         (alpha.water);",
                 "adjustTimeStep  yes;", "maxCo           0.5;"):
        assert line in control
    assert "numberOfSubdomains 2;" in files["system/decomposeParDict"]
    assert "momentumPredictor   yes;" in files["system/fvSolution"]
    assert sampling_step([0.0, 0.5, 1.0, 2.0, 8.0]) == pytest.approx(0.5)
    assert sampling_step(setup.sample_times) == pytest.approx(0.01)


def test_alpha_field_reads_back_to_the_exact_wedge(tmp_path):
    expressed = _laigle(0.02)
    setup = expressed.setup
    write_case(tmp_path, setup)
    alpha = read_internal_field(tmp_path / "0" / "alpha.water", setup.n_cells)
    assert alpha == pytest.approx(setup.alpha0.ravel(), abs=1e-15)
    volume = float(column_depths(alpha, setup).sum() * setup.cell)
    assert volume == pytest.approx(0.5 * (0.14 / math.sin(math.atan(0.21))) * (0.14 / math.cos(math.atan(0.21))),
                                   rel=1e-12)


# ----------------------------------------------------------------------------- converter
def _foam_field(values, vector=False):
    kind = "vector" if vector else "scalar"
    body = "\n".join(f"({v[0]!r} {v[1]!r} {v[2]!r})" if vector else repr(float(v)) for v in values)
    return (f"FoamFile\n{{\n    format ascii;\n    class vol{kind.title()}Field;\n}}\n"
            f"dimensions [0 0 0 0 0 0 0];\n\ninternalField   nonuniform List<{kind}> \n{len(values)}\n(\n{body}\n)\n;\n\n"
            "boundaryField\n{\n    bed { type zeroGradient; }\n}\n")


def test_read_internal_field_forms(tmp_path):
    import gzip

    (tmp_path / "a").write_text(_foam_field([0.0, 0.25, 1.0]))
    assert read_internal_field(tmp_path / "a", 3) == pytest.approx([0.0, 0.25, 1.0])
    (tmp_path / "U").write_text(_foam_field([(1.0, -2e-3, 0.0), (0.5, 1e-7, 0.0)], vector=True))
    assert read_internal_field(tmp_path / "U", 2) == pytest.approx(np.array([[1.0, -2e-3, 0.0], [0.5, 1e-7, 0.0]]))
    (tmp_path / "u0").write_text("internalField   uniform (0 0 0);\nboundaryField { }\n")
    assert read_internal_field(tmp_path / "u0", 4).shape == (4, 3)
    (tmp_path / "p").write_text("internalField   uniform 2.5;\nboundaryField { }\n")
    assert read_internal_field(tmp_path / "p", 2) == pytest.approx([2.5, 2.5])
    with gzip.open(tmp_path / "z.gz", "wt") as handle:
        handle.write(_foam_field([0.5, 0.5]))
    assert read_internal_field(tmp_path / "z", 2) == pytest.approx([0.5, 0.5])
    with pytest.raises(ValueError, match="3 values"):
        read_internal_field(tmp_path / "a", 5)


def test_converter_on_a_synthetic_layer_of_known_integral(tmp_path):
    """alpha: full cells up to row m_i and a fraction f_i above, so h_i = (m_i + f_i) dy exactly;
    the tables read the fields from disk as interFoam writes them."""
    expressed = _laigle(0.02)
    setup = expressed.setup
    params = expressed.params
    x = setup.x_centres
    exact = np.clip(0.06 - 0.02 * np.abs(x - 0.8), 0.0, None)       # a hat of mud, 6 cm at x = 0.8 m
    alpha = np.zeros((setup.ny, setup.nx))
    for i, h in enumerate(exact):
        full, part = divmod(h / setup.cell, 1.0)
        alpha[:int(full), i] = 1.0
        if part > 0.0:
            alpha[int(full), i] = part
    for t in setup.sample_times:
        folder = tmp_path / f"{t:g}"
        folder.mkdir()
        (folder / "alpha.water").write_text(_foam_field((alpha if t > 0 else setup.alpha0).ravel()))
    assert len(time_folders(tmp_path)) == len(setup.sample_times)
    from verification.openfoam.convert import fields_at

    result = flume_tables(expressed, fields_at(tmp_path, setup, "alpha.water"))
    t_end = params.t_end
    _, h = result.curve_at("profiles", MODEL, t_end)
    assert h == pytest.approx(exact, abs=1e-15)
    # gauges: the hat is linear between column centres, so the interpolated depth is exact
    for k, station in enumerate(params.gauges):
        _, gauge = result.series("gauges", MODEL, "t", "h", gauge=k)
        assert gauge[-1] == pytest.approx(max(0.0, 0.06 - 0.02 * abs(station - 0.8)), abs=1e-12)
    # volume front: 5 % of the hat's volume lies beyond x_q, with the columns' piecewise-constant depth
    _, fronts = result.series("volume_front", MODEL, "t", "x_front")
    faces = setup.x_faces
    volumes = exact * setup.cell
    beyond = np.array([volumes[faces[:-1] >= f].sum() for f in faces[:-1]])
    k = np.nonzero(beyond >= 0.05 * volumes.sum())[0][-1]
    assert faces[k] <= fronts[-1] <= faces[k + 1]
    # at t = 0 the wedge's exact volume front L (sqrt(1 - q) - 1)
    length = 0.14 / math.sin(math.atan(0.21))
    assert fronts[0] == pytest.approx(length * (math.sqrt(0.95) - 1.0), abs=1e-4)
    _, thickness_front = result.series("front", MODEL, "t", "x_front")
    wet = exact > params.front_threshold
    assert thickness_front[-1] == pytest.approx(faces[np.nonzero(wet)[0][-1] + 1])
    assert result.diagnostic(MODEL, "volume_t_end_m2") == pytest.approx(volumes.sum(), rel=1e-12)


def test_biviscous_profile_tends_to_the_exact_herschel_bulkley_one():
    from analytic import open_channel_velocity

    params = LAYER.parameters
    law, theta = params.rheology.law(), math.atan(params.slope_percent / 100.0)
    z = np.linspace(0.0, 1.0, 21)
    exact = open_channel_velocity(z, depth=1.0, slope=theta, rho=1.0, rheology=law, g=9.81)
    for nu0, bound in ((3.0, 0.08), (3e3, 2e-4), (3e6, 2e-7)):
        capped = biviscous_open_channel_velocity(z, depth=1.0, slope=theta, rho=1.0, tau_c=law.tau_c, K=law.K,
                                                 n=law.n, nu0=nu0)
        assert np.max(np.abs(capped - exact)) / exact.max() < bound
    gamma_c = crossover_shear_rate(3.0, 0.3, 0.5, 0.5)
    assert 3.0 * gamma_c == pytest.approx(0.3 + 0.5 * math.sqrt(gamma_c), rel=1e-12)


def test_biviscous_channel_is_the_layer_twice_and_tends_to_the_exact_poiseuille_profile():
    from analytic import poiseuille_velocity

    law = CASES["poiseuille-hb"].parameters.rheology.law()
    y = np.linspace(-1.0, 1.0, 41)
    exact = poiseuille_velocity(y, G=1.0, half_width=1.0, rheology=law)
    for nu0, bound in ((3.0, 0.08), (3e3, 1e-4), (3e6, 1e-7)):
        capped = biviscous_poiseuille_velocity(y, G=1.0, half_width=1.0, rho=1.0, tau_c=law.tau_c, K=law.K,
                                               n=law.n, nu0=nu0)
        assert np.max(np.abs(capped - exact)) / exact.max() < bound
        assert capped == pytest.approx(capped[::-1], abs=1e-15) and capped[0] == 0.0
    # each half is the open-channel layer of depth b on a slope whose g sin(theta) = body force
    half = biviscous_open_channel_velocity(1.0 - np.abs(y), depth=1.0, slope=math.asin(1.0 / 9.81), rho=1.0,
                                           tau_c=law.tau_c, K=law.K, n=law.n, nu0=3.0)
    assert biviscous_poiseuille_velocity(y, G=1.0, half_width=1.0, rho=1.0, tau_c=law.tau_c, K=law.K, n=law.n,
                                         nu0=3.0) == pytest.approx(half, rel=1e-12)


def test_channel_dictionaries():
    """poiseuille-hb: the liquid alone between two no-slip walls, cyclic ends, no atmosphere, g = 0 and
    the drive rho body_force over all cells, p_rgh referenced (a closed domain)."""
    expressed = resolve("poiseuille-hb", [], cell=0.1)[3]
    setup = expressed.setup
    assert (setup.nx, setup.ny, setup.y1) == (4, 20, pytest.approx(2.0)) and setup.alpha0.min() == 1.0
    assert expressed.params.dp == 0.1 and expressed.kind == "channel"
    files = case_files(setup)
    assert _vector(files["constant/g"], "value") == [0.0, 0.0, 0.0]
    options = files["constant/fvOptions"]
    assert "selectionMode   all;" in options and "cellZone" not in options
    assert [float(l.split("((")[1].split()[0]) for l in options.splitlines() if "((" in l] == [1.0]
    for field in ("0/U", "0/p_rgh", "0/alpha.water"):
        assert "atmosphere" not in files[field] and "top {" in files[field] and "left { type cyclic; }" in files[field]
    assert "bed { type noSlip; }" in files["0/U"] and "top { type noSlip; }" in files["0/U"]
    assert "pRefCell            0;" in files["system/fvSolution"]
    assert "pRefCell" not in case_files(_laigle().setup)["system/fvSolution"]
    assert "top { type wall; faces ((3 7 6 2)); }" in files["system/blockMeshDict"]
    assert "writeInterval   0.25;" in files["system/controlDict"]
    assert "transportModel  HerschelBulkley;" in files["constant/transportProperties"]
    assert _transport_value(files["constant/transportProperties"], "nu0") == pytest.approx(3.0)


# ----------------------------------------------------------------------------- errors
def test_cases_the_adapter_cannot_express():
    with pytest.raises(AdapterError, match="cannot express case .no-such-case."):
        of_cases.express("no-such-case", None, OpenFOAMSettings(cell=0.01))
    with pytest.raises(AdapterError, match="whole rows"):
        resolve("poiseuille-hb", [], cell=0.3)
    with pytest.raises(AdapterError, match="at least 4"):
        resolve("poiseuille-hb", [], cell=0.6)
    with pytest.raises(AdapterError, match="at least 4"):
        resolve("laigle-a", [], cell=0.05)
    with pytest.raises(AdapterError, match="whole rows"):
        resolve("open-channel-hb", [], cell=0.03)
    with pytest.raises(AdapterError, match="unknown case"):
        resolve("laigle", [], cell=0.01)
    with pytest.raises(AdapterError, match="t_end"):
        resolve("laigle-a", ["t_end=-1"], cell=0.01)


def _main(argv, capsys):
    from verification.openfoam.__main__ import main

    code = main(argv)
    return code, capsys.readouterr().err.strip().splitlines()


def test_missing_interfoam_is_one_line_naming_the_package(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("PATH", str(tmp_path))
    code, err = _main(["run", "laigle-a", "--cell", "0.02", "--out", str(tmp_path / "out")], capsys)
    assert code == 2 and len(err) == 1 and INSTALL_HINT in err[0]
    assert not (tmp_path / "out").exists()


def test_inexpressible_case_and_coarse_mesh_exit_2(tmp_path, capsys, monkeypatch):
    monkeypatch.delitem(of_cases.SUPPORTED, "poiseuille-hb")     # every case is expressible now
    code, err = _main(["run", "poiseuille-hb", "--out", str(tmp_path / "o")], capsys)
    assert code == 2 and len(err) == 1 and "cannot express" in err[0]
    code, err = _main(["run", "laigle-a", "--cell", "0.06", "--out", str(tmp_path / "o")], capsys)
    assert code == 2 and len(err) == 1 and "cells across" in err[0]


def test_a_failed_interfoam_run_quotes_its_log_and_leaves_no_results(tmp_path, monkeypatch, capsys):
    """Fake OpenFOAM tools: blockMesh succeeds, interFoam dies with a FATAL ERROR."""
    bin_dir, project = tmp_path / "bin", tmp_path / "project"
    bin_dir.mkdir()
    (project / "etc").mkdir(parents=True)
    (project / "etc" / "controlDict").write_text("")
    (bin_dir / "blockMesh").write_text("#!/bin/sh\necho End\n")
    (bin_dir / "interFoam").write_text("#!/bin/sh\necho 'Time = 0.001'\necho '--> FOAM FATAL ERROR: '\n"
                                       "echo 'Maximum number of iterations exceeded'\nexit 1\n")
    for tool in bin_dir.iterdir():
        tool.chmod(0o755)
    monkeypatch.setenv("PATH", f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}")
    monkeypatch.setenv("WM_PROJECT_DIR", str(project))
    out = tmp_path / "out"
    code, err = _main(["run", "laigle-a", "--cell", "0.02", "--set", "t_end=0.1", "--quiet", "--out", str(out)],
                      capsys)
    assert code == 2 and len(err) == 1
    assert "interFoam failed (exit 1)" in err[0] and "Maximum number of iterations exceeded" in err[0]
    assert not out.exists()
    assert (tmp_path / "out.failed" / "openfoam" / "log.interFoam").is_file()
    assert not list(tmp_path.glob(".out.partial-*"))


# ----------------------------------------------------------------------------- real interFoam runs
def _require_openfoam():
    if shutil.which("interFoam") is None:
        message = f"interFoam is not on PATH (install OpenFOAM: {INSTALL_HINT})"
        if os.environ.get("MUDDY_REQUIRE_OPENFOAM") == "1":
            pytest.fail(message + "; MUDDY_REQUIRE_OPENFOAM=1 requires it")
        pytest.skip(message)


def _run(tmp_path, name, *argv):
    from verification.openfoam.__main__ import main

    out = tmp_path / name
    assert main(["run", *argv, "--quiet", "--out", str(out)]) == 0
    return out


def _score(tmp_path, case, folder):
    from verification.__main__ import main

    out = tmp_path / f"{folder.name}-score"
    code = main(["score", case, str(folder), "--as", "sph", "--no-figures", "--quiet", "--out", str(out)])
    metrics = {m["name"]: m for m in json.loads((out / "metrics.json").read_text())}
    return code, metrics


# Measured (python -m verification.openfoam run open-channel-hb --cell C --set t_end=16, relative L2 of
# u at t_end against biviscous_open_channel_velocity at nu0 = B tau_c / rho = 3 m^2/s): 0.681 % at
# 10 cells across (0.1 m), 0.246 % at 20 (0.05 m): order 1.47. At t_end = 8 s the layer is not yet
# steady to this level (0.719 / 0.378 / 0.226 % at 10 / 20 / 40 cells), so the test runs to 16 s.
LAYER_TOLERANCES = {0.1: 0.010, 0.05: 0.004}
"""The measured errors and about half of them again (the run is deterministic; a change of
scheme or solver that loses accuracy fails)."""


def _mesh_convergence(tmp_path, case, tolerances, errors_of, width):
    """Run ``case`` to t = 16 s at each cell size of ``tolerances`` (a flow ``width`` m across):
    each error against the capped law's exact profile (``errors_of``) within its tolerance.
    Returns ({cell: error}, the finest run's errors, its folder)."""
    _require_openfoam()
    errors = {}
    for cell, tolerance in tolerances.items():
        folder = _run(tmp_path, f"{case}-{cell:g}", case, "--cell", str(cell), "--set", "t_end=16")
        measured = errors_of(folder, t=16.0)
        assert measured["cells_across"] == round(width / cell)
        errors[cell] = measured["biviscous"]
        assert errors[cell] <= tolerance, f"cell {cell}: {errors[cell]:.4%} > {tolerance:.2%}"
    return errors, measured, folder


def test_interfoam_layer_converges_to_the_exact_capped_herschel_bulkley_profile(tmp_path):
    """open-channel-hb at 10 and 20 cells across to t = 16 s (about 10 s of one core): the error
    against the exact steady profile of interFoam's own law falls at order >= 1.2 and is within
    the measured tolerance; against the exact (uncapped) HB profile it is the cap's model
    difference, 3.7 % (biviscous_open_channel_velocity at nu0 = 3 m^2/s is 3.6 % from it). The
    scorer reads the folder as an outside 2D code."""
    from verification.openfoam.layer_convergence import layer_errors

    errors, measured, folder = _mesh_convergence(tmp_path, "open-channel-hb", LAYER_TOLERANCES, layer_errors, 1.0)
    assert 0.025 < measured["exact"] < 0.05
    assert observed_order(list(errors), list(errors.values())) >= 1.2
    code, metrics = _score(tmp_path, "open-channel-hb", folder)
    steady = metrics["openfoam_steady_vs_regularised_l2"]["value"]
    assert code == 1 and 0.015 < steady < 0.035   # the two regularisations differ by ~2.5 % (module doc)


# Measured (python -m verification.openfoam.layer_convergence --case poiseuille-hb --t-end 16: relative L2
# of u at t_end against biviscous_poiseuille_velocity at nu0 = B tau_c / rho = 3 m^2/s): 4.978 / 0.691 /
# 0.276 % at 10 / 20 / 40 cells across (0.2 / 0.1 / 0.05 m), orders 2.85 then 1.32; 4.979 / 0.691 / 0.276 %
# at t_end = 32 s (steady); at t_end = 8 s (the case's) 4.825 / 0.737 / 0.420 % (40 across not yet steady).
CHANNEL_TOLERANCES = {0.2: 0.075, 0.1: 0.010}
"""The measured errors and about half of them again (deterministic runs; a loss of accuracy fails)."""


def test_interfoam_channel_converges_to_the_exact_capped_herschel_bulkley_profile(tmp_path):
    """poiseuille-hb at 10 and 20 cells across to t = 16 s (about 5 s of one core): the error against
    the exact steady profile of interFoam's own capped law falls at order >= 2 and is within the
    measured tolerance; against the exact HB profile it is the cap's model difference (3.7 % at 20
    across; the capped law itself is 3.6 % from it). Scored --as sph: the steady profile is 2.5 % from
    Papanastasiou's (the two regularisations differ) and the start-up 7.1 % from FiPy's (8.1 % at
    40 across, so not a mesh error; likely the two laws at rest, untested: Papanastasiou's K
    gamma^(n-1) with n = 0.5 is unbounded there, the cap is 3 m^2/s), so the case's SPH bounds fail,
    as measured."""
    from verification.openfoam.layer_convergence import channel_errors

    errors, measured, folder = _mesh_convergence(tmp_path, "poiseuille-hb", CHANNEL_TOLERANCES, channel_errors, 2.0)
    assert 0.03 < measured["exact"] < 0.045
    assert observed_order(list(errors), list(errors.values())) >= 2.0
    code, metrics = _score(tmp_path, "poiseuille-hb", folder)
    assert code == 1
    assert 0.02 < metrics["openfoam_steady_vs_regularised_l2"]["value"] < 0.03
    assert metrics["openfoam_steady_vs_exact_hb_l2"]["passed"]
    assert 0.05 < metrics["openfoam_startup_vs_fipy_l2"]["value"] < 0.09


def test_interfoam_laigle_a_tiny_through_the_scorer(tmp_path):
    """laigle-a at 10 mm cells (14 across the gate) to 1 s, the CI's t_end (about 12 s of one core):
    the chain writes what the scorer reads, and every asserted metric of the case passes as an
    outside 2D code (measured: initial volume front 0.015 mm from the exact wedge's, volume front
    0.78 % from sw1d-exact over [0.5, 1] s, gauge peaks 0.9 / 4.0 % from sw1d's)."""
    _require_openfoam()
    folder = _run(tmp_path, "laigle", "laigle-a", "--cell", "0.01", "--set", "t_end=1.0")
    summary = json.loads((folder / "openfoam.json").read_text())
    assert summary["cells"] == [69 + 400, 22]     # ceil(L / cell) + flume_length / cell, ceil(1.5 h_g / cell)
    code, metrics = _score(tmp_path, "laigle-a", folder)
    assert code == 0, [m["name"] for m in metrics.values() if m.get("asserted") and not m["passed"]]
    assert metrics["openfoam_initial_volume_front"]["value"] < 1e-4
    assert metrics["openfoam_vs_sw1d_volume_front"]["value"] < 0.03


# ----------------------------------------------------------------------------- the new cases' dictionaries
def _express(case, cell, *overrides):
    return resolve(case, list(overrides), cell=cell)[3]


def _transport_value(text, name):
    line = next(l for l in text.splitlines() if l.strip().startswith(name + " "))
    return float(line.split("]")[1].strip(" ;"))


NEW_CASES = {
    # case: (cell, overrides, theta, initial area [m^2], law, walls)
    "ritter": (0.01, (), 0.0, 1.0 * 0.1, "Newtonian", "slip"),
    "ideal-dambreak-slope": (0.02, (), math.atan(0.21),
                             0.5 * (0.14 / math.sin(math.atan(0.21))) * (0.14 / math.cos(math.atan(0.21))),
                             "Newtonian", "slip"),
    "viscous-lock": (0.006, (), 0.0, 0.2 * 0.084, "HerschelBulkley", "noSlip"),
    "deposit-slump": (0.006, ("sph_t_end=4",), math.atan(0.21), 0.252 * 0.06, "HerschelBulkley", "noSlip"),
    "deposit-slope": (0.002, (), math.atan(0.21), 0.2 * 0.012, "HerschelBulkley", "noSlip"),
}


@pytest.mark.parametrize("case", list(NEW_CASES))
def test_new_cases_write_their_dictionaries(case, tmp_path):
    """Each new case: gravity tilted by the case's slope, the initial volume the lock's or the
    wedge's exact area to round-off (read back from 0/alpha.water), the liquid's law, the walls."""
    cell, overrides, theta, area, law, walls = NEW_CASES[case]
    expressed = _express(case, cell, *overrides)
    setup = expressed.setup
    files = case_files(setup)
    g = _vector(files["constant/g"], "value")
    assert g == pytest.approx([9.81 * math.sin(theta), -9.81 * math.cos(theta), 0.0], rel=1e-15, abs=1e-15)
    write_case(tmp_path, setup)
    alpha = read_internal_field(tmp_path / "0" / "alpha.water", setup.n_cells)
    assert 0.0 <= alpha.min() and alpha.max() <= 1.0
    assert float(alpha.sum()) * setup.cell ** 2 == pytest.approx(area, rel=1e-12)
    transport = files["constant/transportProperties"]
    assert f"transportModel  {law};" in transport
    params = expressed.params
    if law == "Newtonian":
        assert _transport_value(transport, "nu") == pytest.approx(params.sph_viscosity / params.rho, rel=1e-15)
    else:
        assert _transport_value(transport, "tau0") == pytest.approx(params.rheology.tau_c / params.rho, rel=1e-15)
        assert _transport_value(transport, "k") == pytest.approx(params.rheology.K / params.rho, rel=1e-15)
    assert f"upstream {{ type {walls}; }}" in files["0/U"] and f"bed {{ type {walls}; }}" in files["0/U"]
    assert setup.x0 <= -params.reservoir_length + 1e-12 if hasattr(params, "reservoir_length") else True
    assert setup.x1 >= params.flume_length - 1e-12
    control = files["system/controlDict"]
    assert f"endTime         {float(params.t_end)!r};" in control
    assert expressed.tables == CASES[case].tables or set(expressed.tables) <= set(CASES[case].tables)


def test_new_cases_sampling_and_resolution():
    ritter = _express("ritter", 0.01)
    assert "writeInterval   0.01;" in case_files(ritter.setup)["system/controlDict"]
    assert ritter.params.dp == 0.01 and ritter.front_threshold == 0.01
    ideal = _express("ideal-dambreak-slope", 0.02)
    T = math.sqrt((0.14 / math.sin(math.atan(0.21))) / (9.81 * math.sin(math.atan(0.21))))
    assert ideal.setup.sample_step == pytest.approx(T / 20.0, rel=1e-12)
    assert ideal.profile_times == pytest.approx([T * k for k in (0.2, 0.4, 0.6, 0.8, 1.0, 2.0)], rel=1e-12)
    lock = _express("viscous-lock", 0.006)
    assert lock.params.dp * lock.params.sph_coarsening == pytest.approx(0.006)
    assert lock.setup.nu0 == pytest.approx((10.0 * 0.1 + 15.61 * 100.0 ** 0.041) / 1391.0, rel=1e-12)
    control = case_files(lock.setup)["system/controlDict"]
    assert "objects         (U);" in control and "timeEnd" in control
    assert max(lock.setup.velocity_times) == pytest.approx(3.0) and lock.speed == "max_speed_m_s"
    slope = _express("deposit-slope", 0.002)
    assert slope.params.sph_dp == 0.002 and slope.params.dp == CASES["deposit-slope"].parameters.dp
    assert slope.setup.velocity_times == (16.0,) and slope.speed == "max_speed_t_end_m_s"
    with pytest.raises(AdapterError, match="sph_t_end=4"):
        resolve("deposit-slump", [], cell=0.006)
    with pytest.raises(AdapterError, match="must divide the lock length"):
        resolve("deposit-slope", [], cell=0.003)
    with pytest.raises(AdapterError, match="at least 4"):
        resolve("deposit-slope", [], cell=0.004)


def test_max_liquid_speed_ignores_the_air():
    from verification.openfoam.convert import max_liquid_speed

    setup = _laigle(0.02).setup
    alpha = np.zeros(setup.n_cells)
    alpha[:5] = 1.0
    velocity = np.zeros((setup.n_cells, 3))
    velocity[:5, 0] = [0.1, 0.2, 0.3, 0.2, 0.1]
    velocity[10, 0] = 50.0          # an air cell
    assert max_liquid_speed(alpha, velocity, setup) == pytest.approx(0.3)


# ----------------------------------------------------------------------------- stored references
REFERENCE_CASES = {
    # case: the parameters a reference departs from the defaults in (documented in references.py and
    # cases.py): the resolution key (= the cell, viscous-lock's dp = cell / sph_coarsening) and
    # deposit-slump's sph_t_end = t_end (the 2D role's end is the run's end)
    "laigle-a": ("dp",),
    "ritter": ("dp",),
    "ideal-dambreak-slope": ("dp",),
    "viscous-lock": ("dp",),
    "deposit-slump": ("sph_dp", "sph_t_end"),
    "deposit-slope": ("sph_dp",),
}


def test_folder_names():
    from verification.openfoam.references import folder_name

    assert [folder_name(c) for c in (0.01, 0.005, 0.0025, 0.001)] == ["cell_10mm", "cell_5mm", "cell_2.5mm",
                                                                       "cell_1mm"]


@pytest.mark.parametrize("case", list(REFERENCE_CASES))
def test_stored_references_load_with_their_provenance(case):
    from verification.openfoam.references import PROVENANCE_KEYS, available, folder_name
    from verification.parameters import flatten

    references = available(case)
    assert len(references) >= 2, f"{case}: {len(references)} stored references"
    assert [r.cell for r in references] == sorted((r.cell for r in references), reverse=True)
    defaults = flatten(CASES[case].parameters)
    for reference in references:
        assert reference.folder.name == folder_name(reference.cell)
        assert set(PROVENANCE_KEYS) <= set(reference.provenance)
        provenance = reference.provenance
        assert provenance["case"] == case and provenance["cores"] == 1 and provenance["steps"] > 0
        assert provenance["openfoam_version"].startswith("v")
        assert provenance["command"].startswith(f"python -m verification.openfoam reference {case} --cell ")
        assert provenance["cells"] == provenance["mesh"][0] * provenance["mesh"][1]
        values = flatten(reference.parameters)
        changed = {k for k in defaults if values[k] != defaults[k]}
        assert changed <= set(REFERENCE_CASES[case]), f"{reference.folder}: {sorted(changed)}"
        assert values["t_end"] >= defaults["t_end"]
        resolution = values["dp"] * values["sph_coarsening"] if case == "viscous-lock" else values[
            REFERENCE_CASES[case][0]]
        assert resolution == pytest.approx(reference.cell, rel=1e-12)
        tables = reference.tables()
        assert set(tables) == set(CASES[case].tables) - {"volume_gauges", "coarse_profiles"}
        assert all(set(t.models()) == {MODEL} for t in tables.values())
        size = sum(p.stat().st_size for p in reference.folder.iterdir())
        assert size < 2e6, f"{reference.folder}: {size / 1e6:.2f} MB"


def _stored_references():
    from verification.openfoam.references import available

    return [(case, reference) for case in REFERENCE_CASES for reference in available(case)]


REFERENCE_FAILURES = {
    # (case, folder): the asserted metrics that fail when the stored reference is scored --as sph (measured;
    # every other asserted metric passes). viscous-lock: interFoam's front is 3-5 % ahead of the data
    # over [1, 3] s (5.7 % at 3 mm, 7.1 % at 6 mm, converging towards it), the 2D role's bound is 5 %.
    ("viscous-lock", "cell_6mm"): {"openfoam_front_vs_data"},
    ("viscous-lock", "cell_3mm"): {"openfoam_front_vs_data"},
    # deposit-slump at 3 mm: the band 0.95-1.05 h_c (SPH's, at sph_dp <= 4 mm) against interFoam's 0.70 h_c
    # (0.67 at 6 mm, where the band is one smoothing length wide); at 4 s a patch of the body still moves at
    # 0.5-1 cm/s with a non-monotonic u(y) (the rest creeps at the cap's 0.5 mm/s): not at rest
    ("deposit-slump", "cell_3mm"): {"openfoam_at_rest", "openfoam_body_thickness_over_arrest_depth_from_below"},
    # deposit-slope at 1 mm: 0.77 h_c (0.976 at 2 mm): near its front the layer keeps flowing to ~10 s in
    # patches of 0.5-1 cm/s, u reversed next to the bed (the body creeps at 0.2 mm/s): suspect, see the doc
    ("deposit-slope", "cell_1mm"): {"openfoam_body_thickness_over_arrest_depth_from_below"},
}


@pytest.mark.parametrize("case, reference", _stored_references(),
                         ids=[f"{c}-{r.folder.name}" for c, r in _stored_references()])
def test_stored_references_score_as_a_2d_code(case, reference):
    """Each stored folder scores --as sph at its own case.toml without an input error, and its
    asserted metrics pass except the measured ones of REFERENCE_FAILURES (see the package doc).
    Only each case's two coarsest: the finer ones' on-demand sw1d reference (laigle-a at 2.5 mm:
    sw1d-exact at dx = 0.6 mm) would take most of this file's time budget; their metrics are in
    the package doc."""
    from verification.openfoam.references import available

    if reference.cell < available(case)[1].cell - 1e-12:
        pytest.skip(f"{case} {reference.folder.name}: finer than the two coarsest stored meshes (scored in the "
                    f"package doc, not here)")
    from verification.score import score_results

    outcome = score_results(CASES[case], reference.parameters, reference.folder, role="sph", log=lambda *a: None)
    metrics = outcome.metrics
    assert metrics and all(m.name.startswith("openfoam") for m in metrics)
    # the cases' comparisons with the stored references themselves (MODEL_vs_openfoam_*, cases/reference2d.py)
    # compare a folder with the finest stored mesh: a coarse folder's mesh error, not what is pinned here
    failing = {m.name for m in outcome.failures() if "_vs_openfoam_" not in m.name}
    assert failing == REFERENCE_FAILURES.get((case, reference.folder.name), set()), \
        {m.name: m.value for m in metrics}


def test_interfoam_ritter_tiny_through_the_scorer(tmp_path):
    """ritter at 10 mm cells (10 across h0; about 1.5 s of one core): Newtonian water on slip walls
    through the chain and the scorer as a 2D code (measured: body L1 3.77 %, front 8.8 % at this mesh;
    3.56 / 1.60 % at 5 mm, the stored reference)."""
    _require_openfoam()
    folder = _run(tmp_path, "ritter", "ritter", "--cell", "0.01")
    summary = json.loads((folder / "openfoam.json").read_text())
    assert summary["cells"] == [250, 15] and summary["viscosity_model"] == "Newtonian" and summary["walls"] == "slip"
    code, metrics = _score(tmp_path, "ritter", folder)
    assert code == 0, [m["name"] for m in metrics.values() if m.get("asserted") and not m["passed"]]
    assert 0.03 < metrics["openfoam_l1_h_body"]["value"] < 0.045
