"""Every shared case at its CI resolution: all asserted metrics must pass.

Each case runs exactly as ``python -m verification run CASE --ci`` does (the same
``CASE.run`` with the case's ``ci_overrides``), so what is tested is what users run. The
tolerances live with the metrics in the case modules, each with its justification
(resolution, expected order, known model differences); this file never loosens them.

Known disagreements are pinned from both sides (``assert_fails_exactly``): exactly the named
metrics fail, each within a bracket, so a model that improves past its tolerance, or gets
worse, fails the test. Each case's asserted metric names are pinned too (``ASSERTED_AT_CI``).

Each CI run is also written to a run folder and scored from its CSVs alone
(``python -m verification score``'s code path): the metrics must come back exactly, bit
for bit (one definition of every metric for our runs and for any code's), and
``spec CASE`` must describe each of them.

Wall time (2 shared cores): ``pytest verification/ tests/verification/`` took 2 min 57 s
warm (2026-12-15, with deposit-slump's SPH, ~55 s, and open-channel-hb at 20 layers), before the
Newtonian open-channel test (~19 s) was added.
"""
import re

import pytest

from verification.cases import CASES
from verification.overrides import apply_overrides


_CI_RUNS = {}


def run_ci(name, models=None, extra_overrides=()):
    """The case at its CI resolution (plus ``extra_overrides``); each distinct run is made
    once per session (the convergence test reuses the agreement test's run)."""
    case = CASES[name]
    models = tuple(models or case.models_by_default)
    key = (name, models, tuple(extra_overrides))
    if key not in _CI_RUNS:
        params = apply_overrides(case.parameters, [*case.ci_overrides, *extra_overrides])
        _CI_RUNS[key] = case.run(params, models, progress=False)
    result = _CI_RUNS[key]
    for metric in result.metrics:
        print(metric.line())
    for note in result.notes:
        print("note:", note)
    return result


def assert_passed(result):
    failures = result.failures()
    assert not failures, "\n".join(m.line() + "\n    why: " + m.justification for m in failures)


def assert_scoring_the_csvs_reproduces_the_run(name, result, folder):
    """The run's files (as ``run`` writes them), scored as ``score CASE DIR`` does: the same
    metrics, every field equal; and each metric is described by ``spec CASE``."""
    from verification.output import write_results
    from verification.score import score_results
    from verification.spec import spec_text

    case = CASES[name]
    params = apply_overrides(case.parameters, case.ci_overrides)
    write_results(folder, case, params, case.models_by_default, result, draw_figures=False)
    outcome = score_results(case, params, folder, log=lambda *a, **k: None)
    assert [m.as_dict() for m in outcome.metrics] == [m.as_dict() for m in result.metrics]
    spec = spec_text(case, params)
    for metric in result.metrics:
        label = result.metric_models.get(metric.name)
        prefix = next((p for p in (label, (label or "").replace("-", "_")) if p and metric.name.startswith(p)), None)
        if prefix is None:
            continue                    # a comparison of two of our models (sph_eq12_vs_eq14_front)
        pattern = "MODEL" + re.sub(r"gauge\d+$", "gaugeN", re.sub(r"_t[\d.]+T$", "_tNT", metric.name[len(prefix):]))
        assert pattern in spec, f"spec {name} does not describe {metric.name} ({pattern})"


ASSERTED_AT_CI = {
    "ritter": {"sph_front", "sph_l1_h_body", "sw1d_front_t_end", "sw1d_l1_h_t_end", "sw1d_l1_order",
               "sph_vs_openfoam_l1_h_body", "openfoam-ref_l1_h_body"},
    "ideal-dambreak-slope": {"sph_front", "sph_l1_h_t2T", "sph_max_l1_h", "sw1d_front", "sw1d_max_l1_h",
                             "sph_vs_openfoam_max_l1_h", "openfoam-ref_max_l1_h"},
    "viscous-lock": {"sph_front_vs_data", "sph_front_vs_data_early", "sph_max_speed", "sw1d_front_vs_data",
                     "sw1d_front_vs_similarity", "sph_vs_openfoam_front", "openfoam-ref_front_vs_data"},
    "deposit-slope": {"sw1d_at_rest", "sw1d_front_shape", "sw1d_max_thickness_over_arrest_depth",
                      "sw1d_median_thickness_over_arrest_depth"},
    "deposit-slump": {"sph_at_rest", "sph_body_thickness_over_arrest_depth",
                      "sph_body_thickness_over_arrest_depth_from_below", "sw1d_at_rest",
                      "sw1d_max_thickness_over_arrest_depth"},
    "laigle-a": {"sph-eq14_initial_volume_front", "sph-eq14_relaxed_hydrostatic_pressure", "sph-eq14_stays_in_flume",
                 "sph-eq14_vs_sw1d_arrival_gauge1", "sph-eq14_vs_sw1d_arrival_gauge2", "sph-eq14_vs_sw1d_peak_gauge1",
                 "sph-eq14_vs_sw1d_peak_gauge2", "sph-eq14_dry_gauge3", "sph-eq14_vs_sw1d_volume_front",
                 "sph-eq14_vs_sw1d_front_max_over_time", "sph-eq14_vs_openfoam_volume_front",
                 "sph-eq14_vs_openfoam_peak_gauge1", "sph-eq14_vs_openfoam_arrival_gauge1",
                 "sph-eq14_vs_openfoam_peak_gauge2", "sph-eq14_vs_openfoam_arrival_gauge2",
                 "openfoam-ref_vs_sw1d_volume_front", "sw1d-coussot_outflow", "sw1d-coussot_volume_balance",
                 "sw1d-exact_initial_volume_front", "sw1d-exact_outflow", "sw1d-exact_volume_balance",
                 "sw1d_coussot_vs_exact_arrival", "sw1d_coussot_vs_exact_front",
                 "sw1d_coussot_vs_exact_peak_thickness"},
    "poiseuille-hb": {"sph_startup_vs_fipy_l2", "sph_steady_vs_exact_hb_l2", "sph_steady_vs_regularised_l2"},
}
"""The asserted metrics of each case's CI run, pinned: a metric that stops being computed (or
turns informational) fails the agreement test instead of passing by its absence."""


def assert_asserted_set(result, expected):
    asserted = {m.name for m in result.metrics if m.asserted}
    assert asserted == expected, (f"asserted metrics changed: missing {sorted(expected - asserted)}, "
                                  f"new {sorted(asserted - expected)}")


@pytest.mark.parametrize("name", sorted(ASSERTED_AT_CI))
def test_case_agrees_at_ci_resolution(name, tmp_path):
    result = run_ci(name)
    assert_asserted_set(result, ASSERTED_AT_CI[name])
    assert_scoring_the_csvs_reproduces_the_run(name, result, tmp_path)
    assert_passed(result)


def assert_fails_exactly(result, brackets):
    """A known disagreement, pinned from both sides: exactly the metrics of ``brackets`` fail,
    each with its value inside its (low, high] bracket, and every other asserted metric
    passes. low is the tolerance (the metric must still fail); high is a regression guard,
    the value measured on 2026-12-24 (written beside each) and a margin, so a result that gets
    worse fails too."""
    failed = {m.name: m for m in result.failures()}
    assert set(failed) == set(brackets), (f"failing metrics {sorted(failed)}, expected {sorted(brackets)}:\n"
                                          + "\n".join(m.line() for m in result.metrics))
    for name, (low, high) in brackets.items():
        value = failed[name].value
        assert low < value <= high, f"{failed[name].line()}: outside its known-failure bracket ({low}, {high}]"


@pytest.mark.parametrize("name", sorted(name for name, case in CASES.items() if case.convergence))
def test_sph_error_falls_with_resolution(name):
    """The order as the second assertion (issue 15): each check's error metrics at its coarser
    resolutions and at the CI one must fall with an observed order >= min_order (and, read
    with Richardson over three resolutions, tend to a limit <= max_limit)."""
    case = CASES[name]
    for check in case.convergence:
        levels = [{m.name: m.value for m in run_ci(name, check.models or None, overrides).metrics}
                  for overrides in (*check.coarse, ())]
        for metric in check.metrics:
            assert all(metric in level for level in levels), f"{name}: no metric {metric} at some level"
            values = [level[metric] for level in levels]
            order, limit, problem = check.assess(values)
            summary = (f"{name}: {metric} = {' -> '.join(f'{v:.4g}' for v in values)} over {check.coarse} "
                       f"and the CI run: observed order {order:.2f} (min {check.min_order:g})"
                       + ("" if limit is None else f", extrapolated limit {limit:.4g} (max {check.max_limit:g})"))
            print(summary)
            assert problem is None, f"{summary}: {problem}; {check.justification}"
            assert order >= check.min_order, f"{summary}; {check.justification}"
            assert limit is None or limit <= check.max_limit, f"{summary}; {check.justification}"


def test_open_channel_sw1d_uniform_discharge(tmp_path):
    result = run_ci("open-channel-hb", models=("analytic", "sw1d"))
    assert_asserted_set(result, {"sw1d_uniform_discharge"})
    assert_scoring_the_csvs_reproduces_the_run("open-channel-hb", result, tmp_path)
    assert_passed(result)


def test_open_channel_sph_layer(tmp_path):
    """eq. (14) on 3 rows of dummy wall particles (the case default), 20 layers. Its order
    from 10 layers is the case's ConvergenceCheck (``test_sph_error_falls_with_resolution``
    reuses this run)."""
    result = run_ci("open-channel-hb", models=("analytic", "sph"))
    assert_asserted_set(result, {"sph_discharge_vs_regularised", "sph_startup_vs_fipy_l2",
                                 "sph_steady_vs_regularised_l2"})
    assert_scoring_the_csvs_reproduces_the_run("open-channel-hb", result, tmp_path)
    assert_passed(result)


def test_open_channel_sph_layer_on_morris_rows():
    """The same layer on poiseuille-hb's Morris rows (``sph.wall_model=repulsive``) with the
    cubic spline, h = 1.3 dp and the damped start from rho0, as measured, with their own tolerances
    (8.3 / 8.9 / 12.6 % at 20 layers)."""
    case = CASES["open-channel-hb"]
    params = apply_overrides(case.parameters, ["sph.wall_model=repulsive", "kernel=cubic_spline",
                                               "sph.initial_density=reference", "h_factor=1.3"])
    assert_passed(case.run(params, ("analytic", "sph"), progress=False))


def test_open_channel_newtonian_layer_has_no_slip_at_the_bed():
    """The SPH layer on its Morris rows (cubic spline) with a Newtonian fluid (tau_c = 0,
    eta = 3 Pa s, rho = 1: viscous time rho H^2 / eta = 0.33 s, steady long before t_end = 8 s),
    20 layers, against the exact
    u(z) = rho g sin(theta) (H z - z^2 / 2) / eta. The bed row (z_1 ~ dp/2) must move at the exact
    velocity of its own height within 25 % (25 % of z_1 is a slip length of ~dp/8; measured
    +12 %): the wall rows without their no-slip surface (a bug of this case, fixed) gave +130 %.
    The whole profile within 5 % relative L2 (measured 2.95 %; SPH at 20 across is ~3 % accurate,
    sph2d's channel study)."""
    import math

    import numpy as np

    case = CASES["open-channel-hb"]
    params = apply_overrides(case.parameters, ["rheology.tau_c=0", "rheology.K=3", "rheology.n=1",
                                               "sample_times=[1.0]", "sph.wall_model=repulsive",
                                               "kernel=cubic_spline", "sph.initial_density=reference", "h_factor=1.3"])
    result = case.run(params, ("sph",), progress=False)
    rows = sorted((y, u) for model, t, y, u in result.table("velocity_profile").rows
                  if model == "sph" and t == params.t_end)
    z, u = np.array(rows).T
    drive = 9.81 * math.sin(math.atan(params.slope_percent / 100.0)) * params.rho / params.rheology.K
    exact = drive * (params.depth * z - 0.5 * z * z)
    assert abs(u[0] / exact[0] - 1.0) <= 0.25, (z[0], u[0], exact[0])
    assert np.linalg.norm(u - exact) / np.linalg.norm(exact) <= 0.05


MATERIAL_A_LAYER = ["rho=1410", "rheology.tau_c=19", "rheology.K=3.5", "rheology.n=0.3333333333333333",
                    "slope_percent=21", "depth=0.012", "h_factor=1.3", "t_end=2", "sample_times=[0.5, 1.0]",
                    "viscous.integration=implicit"]


def test_open_channel_material_a_layer_converges():
    """deposit-slope's release as a uniform layer: 12 mm of material A (n = 1/3) on 21 %, whose
    yielded layer (5.3 mm) makes half of the plug's speed in its bottom 0.84 mm. SPH (the case's
    dummy walls, h = 1.3 dp) carries too little of the regularised law's steady discharge while
    that sub-layer is under ~2 dp, and must approach it: observed order >= 0.6 from dp = 2 to 1 mm
    (measured deficits 0.726 -> 0.411, order 0.82, then 0.121 at 0.5 mm and -0.016 at 0.25 mm: the
    order grows towards the resolved regime; 0.6 is the measured order less a quarter). It is why
    deposit-slope's SPH deposit stops thick (its known failure below), and it shows that this is
    an error of resolution, not a model difference."""
    from verification.compare import observed_order

    case = CASES["open-channel-hb"]
    dps = (0.002, 0.001)
    deficits = []
    for dp in dps:
        params = apply_overrides(case.parameters, [*MATERIAL_A_LAYER, f"dp={dp}"])
        derived = case.run(params, ("analytic", "sph"), progress=False).derived
        deficits.append(1.0 - derived["sph_discharge_m2_s"] / derived["regularised_discharge_m2_s"])
    assert all(d > 0.0 for d in deficits), deficits
    order = observed_order(dps, deficits)
    assert order >= 0.6, (deficits, order)


def test_open_channel_sph_layer_with_the_paper_eq12_and_wall_line_fails_by_a_known_amount():
    """A known failure: the paper's discretisation (eq. 12, single wall line at dp/3) of the
    free-surface HB layer does not converge. At 20 layers the steady profile is 13.7 % off the
    regularised one (tolerance 12 %); its discharge 10.4 % above (tolerance 15 %). The single
    line's bed drag (O(dp)) and eq. (12)'s Cleary viscous term (a shear Laplacian x ~0.81 at
    h = 1.3 dp, fixed in dp) err in opposite directions (model guide)."""
    case = CASES["open-channel-hb"]
    params = apply_overrides(case.parameters, ["momentum=eq12", "sph_wall_layers=0", "sph.wall_model=repulsive",
                                               "kernel=cubic_spline", "sph.initial_density=reference", "h_factor=1.3"])
    result = case.run(params, ("analytic", "sph"), progress=False)
    assert_fails_exactly(result, {"sph_steady_vs_regularised_l2": (0.12, 0.17)})     # measured 0.1366


def test_laigle_sph_eq12_agrees_with_sw1d_at_ci_time_but_its_sheet_wets_a_dry_gauge():
    """The other momentum form (eq. 12; the case default is eq. 14, the paper's choice for
    laigle-a) on the paper's case, sw1d as the reference. Up to the CI end time (1 s) the
    eq. (12) sheet has not yet run far ahead (10.3 % over [0.5, 1] s at dp = 8 mm; at 1.5 s
    it leads sw1d's volume front by ~21 %, the test after next), so its fronts, peaks and
    arrivals against sw1d pass, but the sheet's tip, one particle thick (8.6 mm measured),
    already stands at the 2 m gauge that sw1d leaves dry, and the stored interFoam run, whose
    front trails sw1d's as eq. (14)'s does, puts the sheet 18 % ahead: known failures, pinned
    from both sides."""
    case = CASES["laigle-a"]
    params = apply_overrides(case.parameters, list(case.ci_overrides) + ["momentum=eq12",
                                                                         "viscous.integration=explicit"])
    result = case.run(params, ("sw1d", "sph"), progress=False)
    for metric in result.metrics:
        print(metric.line())
    asserted = {m.name for m in result.metrics if m.asserted}
    assert {"sph-eq12_vs_sw1d_volume_front", "sph-eq12_initial_volume_front",
            "sw1d-exact_initial_volume_front"} <= asserted
    assert "sph-eq12_vs_sw1d_front" not in asserted     # the 1-dp thickness front is informational
    assert_fails_exactly(result, {"sph-eq12_dry_gauge3": (0.004, 0.011),            # measured 0.00858
                                  "sph-eq12_vs_openfoam_volume_front": (0.08, 0.23)})  # measured 0.1793


LAIGLE_EQ12_TO_1_5_S = ["dp=0.008", "t_end=1.5", "relax_steps=1000", "momentum=eq12",
                        "viscous.integration=explicit"]     # the paper's discretisation


def test_laigle_eq12_with_the_stress_form_wall_term_agrees_at_1_5_s():
    """eq. (12) in the fluid with eq. (14)'s stress form for the wall term (a departure,
    ``wall_stress_form``): the front sheet feels the bed and the volume front stays within
    15 % of sw1d to 1.5 s (measured 5.6 % at dp = 8 mm; 3.9 % at dp = 3 mm, issue 5)."""
    case = CASES["laigle-a"]
    params = apply_overrides(case.parameters, LAIGLE_EQ12_TO_1_5_S + ["wall_stress_form=true"])
    assert_passed(case.run(params, ("sw1d", "sph"), progress=False))


def test_laigle_eq12_with_the_paper_wall_term_runs_ahead_at_1_5_s():
    """A known failure: the paper's eq. (12) with its Cleary wall term. The leading 5 % of the
    volume is a sheet one particle thick floating ~1.6 dp above the bed line that receives only
    ~0.18 of the wall shear stress, so it runs ahead: volume front 21 % ahead of sw1d over
    [0.75, 1.5] s at dp = 8 mm (tolerance 13 %), 28 % ahead of the stored interFoam run, and
    it reaches the 2 m gauge 22 % early; everything else passes."""
    case = CASES["laigle-a"]
    params = apply_overrides(case.parameters, LAIGLE_EQ12_TO_1_5_S)
    result = case.run(params, ("sw1d", "sph"), progress=False)
    assert_fails_exactly(result, {"sph-eq12_vs_sw1d_volume_front": (0.13, 0.26),       # measured 0.2106
                                  "sph-eq12_vs_openfoam_volume_front": (0.08, 0.35),   # measured 0.2772
                                  "sph-eq12_vs_openfoam_arrival_gauge3": (0.1, 0.28)})  # measured 0.2223


def test_deposit_slope_sph_deposit_at_2mm_stops_thick_by_a_known_amount():
    """A known failure, the SPH side of deposit-slope in CI: at sph_dp = 2 mm after 4 s the
    deposit body is 1.62 h_c (bound 1 + h / h_c = 1.39; from below 0.61 passes) and still creeps
    at 1.17x the creep bound. Its yielded bed layer is not resolved: a steady 12 mm layer of
    material A carries 0.27 / 0.59 / 0.88 / 1.02 of the exact HB discharge at dp = 2 / 1 / 0.5 /
    0.25 mm (h = 1.3 dp; the material-A layer test above). The sw1d metrics pass."""
    case = CASES["deposit-slope"]
    params = apply_overrides(case.parameters, ["sph_dp=0.002", "sph_t_end=4"])
    result = case.run(params, ("analytic", "sw1d", "sph"), progress=False)
    assert_fails_exactly(result, {"sph_body_thickness_over_arrest_depth": (1.39, 1.8),   # measured 1.617
                                  "sph_at_rest": (1.0, 1.47)})                            # measured 1.173


def test_laigle_a_dry_sph_gauge_fails():
    """A gauge that sw1d wets and SPH leaves dry must fail its peak and arrival metrics
    (before, such a gauge was skipped, so a run whose SPH never reached a gauge passed).
    A coarse run (dp = 2 cm, 0.6 s), then the SPH series of gauge 1 set to zero and the tables
    scored again (``score`` reads only the tables)."""
    case = CASES["laigle-a"]
    params = apply_overrides(case.parameters, ["dp=0.02", "t_end=0.6", "relax_steps=300", "gauges=0.5"])
    result = case.run(params, ("sw1d", "sph"), progress=False)
    label = "sph-eq14"
    assert result.table("gauges").select(model="sw1d-exact", gauge=0)[-1][4] > params.front_threshold
    gauges = result.table("gauges")
    gauges.rows = [row if row[0] != label else (*row[:4], 0.0) for row in gauges.rows]
    result.metrics, result.metric_models = [], {}
    case.score(params, result)
    failed = {m.name for m in result.failures()}
    assert {f"{label}_vs_sw1d_peak_gauge1", f"{label}_vs_sw1d_arrival_gauge1"} <= failed


def test_convergence_check_reads_order_and_limit_exactly():
    """``ConvergenceCheck.assess`` on errors built as e_inf + C dp^p: p and e_inf come back; an
    error that stalls or grows fails."""
    from verification.cases import ConvergenceCheck

    two = ConvergenceCheck(coarse=(("dp=0.02",),), refinement=2.0, metrics=("e",), min_order=0.5,
                           justification="-")
    order, limit, problem = two.assess([0.08, 0.02])
    assert problem is None and limit is None and abs(order - 2.0) < 1e-12
    three = ConvergenceCheck(coarse=(("dp=0.04",), ("dp=0.02",)), refinement=2.0, metrics=("e",),
                             min_order=0.5, justification="-", max_limit=0.05)
    e = [0.03 + 0.7 * dp ** 1.5 for dp in (0.04, 0.02, 0.01)]
    order, limit, problem = three.assess(e)
    assert problem is None and abs(order - 1.5) < 1e-9 and abs(limit - 0.03) < 1e-12
    assert three.assess([0.05, 0.04, 0.045])[2] is not None      # not monotone
    assert two.assess([0.02, 0.0])[2] is not None
    with pytest.raises(ValueError):
        ConvergenceCheck(coarse=(), refinement=2.0, metrics=("e",), min_order=0.5, justification="-")


def test_the_cases_kernel_choices_are_sph2d_kernels():
    """The channel cases' ``kernel`` choices (``verification.cases.common.SPH_KERNELS``, written
    out so that the cases import without sph2d) name exactly sph2d's kernel registry."""
    from sph2d.kernels import KERNELS
    from verification.cases.common import SPH_KERNELS

    assert sorted(SPH_KERNELS) == sorted(KERNELS)


def test_the_interfoam_comparison_is_declared_not_applicable_at_other_physics():
    """ritter with another gate depth has no stored interFoam run: its SPH-vs-interFoam metric
    is listed as not applicable, with the reason naming the parameter, and nothing fails."""
    case = CASES["ritter"]
    params = apply_overrides(case.parameters, ["dp=0.02", "gate_depth=0.12"])
    result = case.run(params, ("analytic", "sph"), progress=False)
    assert not any("openfoam" in m.name for m in result.metrics)
    (label, metric, reason), = [u for u in result.unscored if "openfoam" in u[1]]
    assert (label, metric) == ("sph", "sph_vs_openfoam_l1_h_body") and "gate_depth" in reason
