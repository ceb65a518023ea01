"""``laigle-a``: the paper's mudflow dam break on a 21 % flume (Laigle & Coussot, material A).

Geometry (our stated assumptions, model guide 'Sources' 1: the flume drawing is not published)
----------------------------------------------------------------------------------------------
Bed-aligned frame: x along the bed (downstream positive, gate at x = 0), y normal to the
bed (bed at y = 0); gravity (g sin(theta), -g cos(theta)) with tan(theta) = 0.21.

* The reservoir is the inclined flume itself behind the gate, filled with mud whose
  free surface is horizontal at rest and lies ``gate_depth`` = H_v = 14 cm above the bed
  point of the gate, measured *vertically* (the paper's "14 cm at the gate").
* The gate is a wall across the flume, normal to the bed, at x = 0. In the bed frame
  the reservoir is then the wedge with vertices (-L, 0), (0, 0), (0, h_g) where
  L = H_v / sin(theta) = 0.681 m (along the bed) and h_g = H_v / cos(theta) = 0.143 m is
  the bed-normal depth at the gate; its area is L h_g / 2 = 0.0487 m^2 per unit width
  (a vertical gate would hold 0.0467 m^2, model guide, 'Sources' 1; the 4 % difference is this choice).
* The flume runs ``flume_length`` downstream of the gate; the case checks that nothing
  reaches its end before ``t_end``.

Models
------
* ``sw1d`` with the exact HB bed stress (``sw1d-exact``) and with Coussot's (1994) fit
  (``sw1d-coussot``), as Laigle & Coussot (1997): same grid, MUSCL/HLL, reservoir from
  :func:`sw1d.sloping_reservoir` with the bed-normal gate depth h_g.
* ``sph`` (sph2d), the paper's set-up: boundary particles at dp/3 on the bed, the
  upstream end and the gate; fluid on a square lattice of spacing ``dp`` inside the
  wedge at rho0; ``relax_steps`` damped steps (Monaghan 1994) with the gate closed to
  build the hydrostatic pressure (with the material's B, or ``relax_B`` when > 0, see
  ``_damped_start``); then the gate is removed at once (t = 0). ``bed_layers`` > 1 puts
  rows of boundary particles below the bed line (:func:`~verification.cases.flume.bed_rows`;
  not the paper's, which is one line at dp/3).
  Material A, Papanastasiou B = ``rheology.B`` = 10 s, Ma = ``mach`` = 0.2 with the
  reference speed U_ref = 2 sqrt(g cos(theta) h_g) (the frictionless front-speed scale,
  2.34 m/s: sound speed c = 11.7 m/s), K_b = g H_v (= g H_g of the paper, with the 14 cm
  measured depth), CFL = 0.5. ``momentum`` chooses eq. (12), eq. (14) or both.

Gauges: bed-normal layer thickness at ``gauges`` (m downstream of the gate), from
:func:`sph2d.gauges.layer_thickness` (window 2 dp, free surface = top of the
contiguous particle stack + dp/2) and from the sw1d cell depths. ``volume_gauges.csv``
also holds the SPH volume per bed length in a 4 dp window at each gauge
(:func:`sph2d.gauges.volume_thickness`, the quantity a shallow-water h is): it does not
step in dp, so it is what the implicit/explicit comparison of ``benchmarks/implicit_viscosity.py``
reads.

Fronts (issue 5):

* the asserted one is the **volume front** x_q(t), the x beyond which a fraction
  q = ``front_volume_fraction`` (5 %) of the volume lies, with one definition for both
  models (:func:`sph2d.gauges.downstream_volume_front`: each particle's volume spread over
  its dp-wide cell, each sw1d cell's h dx over the cell), sampled every
  ``sample_interval`` (``volume_front.csv``); the metric is its largest relative difference
  from sw1d-exact over t in [t_end/2, t_end]. At t = 0 both models are checked against the
  exact wedge value L (sqrt(1 - q) - 1).
* the thickness front (``front.csv``; sw1d: depth > ``front_threshold``; SPH:
  :func:`sph2d.gauges.front_position`, one particle layer) is informational: with eq. (12)
  it tracks the tip of a sheet one particle thick that passes the threshold or not, so
  its value jumps by up to 0.5 m between samples.

Why eq. (12) runs ahead (measured, ``benchmarks/laigle_bed_layers.py``): the leading
~5 % of its volume is a sheet one particle thick that floats where eq. (18)'s repulsion
balances its weight, 1.55 dp above the bed line at dp = 8 mm and 1.64 dp at 5 mm (a lone
particle's equilibrium for K_b = g H_v; it rises with refinement because K_b does not
scale with dp). There the Cleary wall term of eq. (12) passes only ~0.18 (8 mm) / 0.12
(5 mm) of the shear stress eta u / d of a linear profile to the sheet, so the sheet's net
resistance (7-17 Pa) is below tau_c while the HB law at its own shear rate gives ~36 Pa.
A thicker bed (``bed_layers``) does not change this: it does not lower the stand-off by
much and rows further down couple even more weakly. Eq. (14) carries the wall particle's
own stress and has no such sheet; eq. (12) in the fluid with eq. (14)'s wall term
(``wall_stress_form = true``, sph2d's ``SPHParameters.wall_stress_form``, a departure)
brings the eq. (12) volume front to 5.6 % of sw1d at dp = 8 mm (21 % without, to 1.5 s;
both in ``verification/test_cases.py``), 3.7 % at 5 mm and 3.9 % at 3 mm. The paper's own
laigle-a results use eq. (14) (its text before Fig. 2), the case default.

Cost: the explicit viscous time-step limit 0.1 rho h^2 / (B tau_c) (eq. 19, eta_max =
190 Pa s) sets dt ~ 8e-5 s at dp = 8 mm and ~1.1e-5 s at the paper's dp = 3 mm, 30x below the
acoustic limit: an explicit run to 3 s at dp = 3 mm took 1,969 s of SPH wall time (507,294
steps). The case therefore runs the viscous terms implicitly by default
(``viscous.integration = "implicit"``, :mod:`sph2d.implicit`, a departure; ``explicit`` is
the paper's path): 18,300 steps to 3 s at the acoustic limit, measured 393 s of SPH wall time
on this shared 2-core machine (benchmarks/implicit_viscosity.py runs both side by side). The
default is the paper's resolution dp = 3 mm to t_end = 1.5 s (a few minutes); CI runs
dp = 8 mm to 1 s; ``report --full`` runs to t_end = 3 s on a 6 m flume.

Tables: ``volume_front``, ``front``, ``gauges``, ``volume_gauges`` (SPH), ``profiles`` (at the
snapshot times and t_end) and ``diagnostics``: sw1d's ``volume_t0_m2``, ``volume_t_end_m2``
and ``outflow_m2`` (the volume balance), SPH's ``relaxed_pressure_error`` and ``max_x_t_end_m``.
An outside code is scored like ``sph`` (against our sw1d-exact, run on demand or read with
``--reference``) or like ``sw1d`` (its own volume balance, and against sw1d-exact).
"""
import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..compare import Metric, arrival_time, relative_error, worst
from ..parameters import MATERIAL_A, ParameterSet, RheologyParameters, SPHNumerics, ViscousParameters, parameter
from ..runtime import LOGGER
from .base import Case, CaseResult
from .common import GRAVITY, add_sw1d_run, caption, timed
from .reference2d import (OPENFOAM_REF, OPENFOAM_REF_COARSE, ensure_openfoam_references, max_deviation_over,
                          three_way_note)
from .flume import (Sampling, add_sph_samples, build_sph_flume, damped_start, run_release, run_sw1d_flume,
                    sw1d_volume_fronts, wedge_reservoir)

__all__ = ["LaigleParameters", "CASE", "run", "simulate", "score", "reservoir_geometry"]


@dataclass(frozen=True)
class LaigleParameters(ParameterSet):
    rho: float = parameter(1410.0, unit="kg/m3", minimum=1.0, maximum=1e5,
                           doc="density of material A (Laigle & Coussot)")
    rheology: RheologyParameters = parameter(MATERIAL_A, unit="-", doc="material A, B = 10 s")
    slope_percent: float = parameter(21.0, unit="%", minimum=0.0, maximum=100.0,
                                     exclusive_minimum=True, doc="flume slope, tan(theta) * 100")
    gate_depth: float = parameter(0.14, unit="m", minimum=0.0, maximum=10.0,
                                  exclusive_minimum=True,
                                  doc="vertical mud depth at the gate (horizontal free surface)")
    flume_length: float = parameter(4.0, unit="m", minimum=0.0, maximum=1e3,
                                    exclusive_minimum=True, doc="flume length downstream of the gate")
    t_end: float = parameter(1.5, unit="s", minimum=0.0, maximum=1e3, exclusive_minimum=True,
                             doc="simulated time after the gate opens")
    gauges: tuple[float, ...] = parameter((0.5, 1.0, 2.0), unit="m", minimum=0.0,
                                          exclusive_minimum=True,
                                          doc="gauge stations downstream of the gate")
    dp: float = parameter(0.003, unit="m", minimum=0.0, maximum=0.1, exclusive_minimum=True,
                          doc="SPH particle spacing (paper: 0.003)")
    sw1d_refinement: int = parameter(4, unit="-", minimum=1, maximum=64,
                                     doc="sw1d cells per dp (dx = dp / sw1d_refinement)")
    front_threshold: float = parameter(1e-3, unit="m", minimum=0.0, exclusive_minimum=True,
                                       doc="depth that defines the sw1d front")
    momentum: str = parameter("eq14", unit="-", choices=("eq12", "eq14", "both"),
                              doc="SPH momentum form: eq. (12), eq. (14) or both (paper's "
                                  "laigle-a results: eq. 14)")
    mach: float = parameter(0.2, unit="-", minimum=0.0, maximum=1.0, exclusive_minimum=True,
                            doc="Mach number U_ref / c (paper: 0.2)")
    cfl: float = parameter(0.5, unit="-", minimum=0.0, maximum=1.0, exclusive_minimum=True,
                           doc="CFL number of eq. (19) (paper: 0.5)")
    relax_steps: int = parameter(3000, unit="-", minimum=0, maximum=10**6,
                                 doc="damped steps with the gate closed (paper: ~3000)")
    relax_B: float = parameter(0.0, unit="s", minimum=0.0, maximum=1e4,
                               doc="Papanastasiou B during the damped start only (0: the "
                                   "material's rheology.B, the paper's choice)")
    sample_interval: float = parameter(0.01, unit="s", minimum=1e-5, maximum=1.0,
                                       doc="SPH gauge/front sampling interval")
    front_volume_fraction: float = parameter(0.05, unit="-", minimum=0.0, maximum=0.5,
                                             exclusive_minimum=True,
                                             doc="volume front: x beyond which this fraction of "
                                                 "the volume lies (SPH and sw1d alike)")
    wall_stress_form: bool = parameter(False, unit="-",
                                       doc="eq. (12) only: fluid-wall viscous term in eq. (14)'s "
                                           "stress form (a departure; see sph2d.SPHParameters)")
    bed_layers: int = parameter(1, unit="-", minimum=1, maximum=20,
                                doc="SPH bed: rows of boundary particles (1: the paper's line)")
    bed_layer_spacing: float = parameter(1.0 / 3.0, unit="dp", minimum=0.0, maximum=2.0,
                                         exclusive_minimum=True,
                                         doc="SPH bed: spacing of the rows below the bed line")
    sph: SPHNumerics = parameter(SPHNumerics(), unit="-", doc="SPH walls and density diffusion")
    viscous: ViscousParameters = parameter(ViscousParameters(integration="implicit"), unit="-",
                                           doc="SPH viscous integration (sph2d.implicit; explicit: the "
                                               "paper's)")
    snapshot_times: tuple[float, ...] = parameter((0.15, 0.6), unit="s", minimum=0.0,
                                                  doc="particle figures after opening (paper "
                                                      "Figs. 3-4); later than t_end: skipped")

    def check_consistency(self):
        if max(self.gauges) >= self.flume_length:
            raise ValueError(f"gauges {self.gauges} must lie inside the flume "
                             f"(0 < x < flume_length = {self.flume_length:g} m)")


def reservoir_geometry(params: LaigleParameters):
    """The wedge reservoir of the case (see :mod:`verification.cases.flume`)."""
    return wedge_reservoir(params.slope_percent, params.gate_depth)


def _sph_forms(params):
    return ("eq12", "eq14") if params.momentum == "both" else (params.momentum,)


def _sample_times(params):
    """The output times of the front/gauge series: every ``sample_interval`` from 0 to t_end."""
    n_samples = int(round(params.t_end / params.sample_interval))
    return np.linspace(0.0, params.t_end, n_samples + 1)


def _profile_times(params):
    return sorted({t for t in (*params.snapshot_times, params.t_end) if t <= params.t_end})


# ----------------------------------------------------------------------------- simulate
def simulate(params: LaigleParameters, models, progress=False) -> CaseResult:
    result = CaseResult()
    geometry = reservoir_geometry(params)
    if "sw1d" in models:
        result.add_model("sw1d")
        for method, label in (("exact", "sw1d-exact"), ("coussot1994", "sw1d-coussot")):
            result.add_model("sw1d", label, "sw1d")
            with timed(result, label):
                run_ = _run_sw1d(params, geometry, method, progress)
            result.table("volume_front").extend(label, *sw1d_volume_fronts(run_, params.front_volume_fraction))
            add_sw1d_run(result, label, _at_snapshot_times(params, run_))
            result.add_diagnostic(label, "volume_t0_m2", float(run_.mass_history[0]))
            result.add_diagnostic(label, "volume_t_end_m2", float(run_.mass_history[-1]))
            result.add_diagnostic(label, "outflow_m2", float(np.asarray(run_.boundary_outflow)[-1]))
    if "sph" in models:
        result.add_model("sph")
        for form in _sph_forms(params):
            label = f"sph-{form}"
            result.add_model("sph", label, "sph")
            with timed(result, label):
                _run_sph(params, geometry, form, result, progress)
    return result


def _run_sw1d(params, geometry, method, progress):
    """sw1d with profiles at every sample time (for the volume front) and snapshot time."""
    output_times = sorted(set(np.round(_sample_times(params), 12).tolist())
                          | set(np.round(_profile_times(params), 12).tolist()))
    return run_sw1d_flume(geometry, dx=params.dp / params.sw1d_refinement,
                          flume_length=params.flume_length, rho=params.rho,
                          friction_law=params.rheology.law(), friction_method=method,
                          t_end=params.t_end, output_times=output_times, gauges=params.gauges,
                          front_threshold=params.front_threshold, progress=progress)


def _at_snapshot_times(params, run_):
    """The run with its profiles cut to the snapshot times and t_end (profiles.csv)."""
    keep = np.isin(np.round(run_.times, 12), np.round(_profile_times(params), 12))
    return dataclasses.replace(run_, times=run_.times[keep], h=run_.h[keep], q=run_.q[keep])


def _build_sph(params, geometry, momentum):
    return build_sph_flume(geometry, dp=params.dp, flume_length=params.flume_length, rho=params.rho,
                           law=params.rheology.law(), B=params.rheology.B, mach=params.mach,
                           cfl=params.cfl, momentum=momentum,
                           boundary_stiffness=GRAVITY * params.gate_depth,
                           bed_layers=params.bed_layers, wall_stress_form=params.wall_stress_form,
                           bed_layer_spacing=params.bed_layer_spacing * params.dp,
                           viscous=params.viscous, numerics=params.sph)


def _run_sph(params, geometry, momentum, result, progress):
    label = f"sph-{momentum}"
    sph, fluid, walls = _build_sph(params, geometry, momentum)
    LOGGER.info("%s: damped start with the gate closed", label)
    sim, relaxed, relax_dt_limits = damped_start(sph, fluid, walls, params.relax_steps, params.relax_B)
    result.derived[f"{label}_fluid_particles"] = int(fluid.shape[0])
    result.derived[f"{label}_wall_particles"] = int(sum(len(w.positions) for w in walls))
    result.derived[f"{label}_lattice_area_m2"] = float(fluid.shape[0] * params.dp ** 2)
    result.derived["sph_sound_speed_m_s"] = sph.sound_speed
    result.derived["sph_boundary_stiffness_m2_s2"] = sph.boundary_stiffness
    result.derived[f"{label}_dt_limits_after_relaxation_s"] = relax_dt_limits
    x, y = relaxed["positions"][:, 0], relaxed["positions"][:, 1]
    hydrostatic = geometry.hydrostatic_pressure(x, y, params.rho)
    pressure_error = float(np.mean(np.abs(relaxed["pressure"] - hydrostatic)) / hydrostatic.max())
    result.derived[f"{label}_relaxed_pressure_error"] = pressure_error
    result.add_diagnostic(label, "relaxed_pressure_error", pressure_error)

    snapshots = {"relaxed": relaxed}
    snapshot_times = [t for t in params.snapshot_times if t <= params.t_end]
    n_samples = int(round(params.t_end / params.sample_interval))
    times = sorted(set(np.linspace(0.0, params.t_end, n_samples + 1).tolist()) | set(snapshot_times))
    sampling = Sampling(params.dp, params.rho, front=True, volume_front=params.front_volume_fraction,
                        gauges=tuple(params.gauges), volume_gauges=True,
                        profile_times=tuple(_profile_times(params)),
                        snapshot_times=tuple(snapshot_times + [params.t_end]))
    samples = run_release(label, sim, params.t_end, times, sampling, progress=progress, snapshots=snapshots)
    add_sph_samples(result, label, samples, params.gauges)
    diagnostics = sim.diagnostics
    result.derived[f"{label}_steps"] = int(sim.step_count)
    result.derived[f"{label}_mass_drift"] = float(
        abs(diagnostics["total_mass"][-1] - diagnostics["total_mass"][0]) / diagnostics["total_mass"][0])
    max_x = float(sim.fluid.x[:, 0].max())
    result.derived[f"{label}_max_x_m"] = max_x
    result.add_diagnostic(label, "max_x_t_end_m", max_x)
    _particle_figures(params, result, label, snapshots, relaxed["wall_positions"])


# ----------------------------------------------------------------------------- score
def score(params: LaigleParameters, result: CaseResult) -> CaseResult:
    from analytic import arrest_depth

    geometry = reservoir_geometry(params)
    law = params.rheology.law()
    result.derived.update(
        theta_rad=geometry.theta, gate_normal_depth_m=geometry.normal_depth,
        reservoir_length_along_bed_m=geometry.length, reservoir_area_m2=geometry.area,
        arrest_depth_m=arrest_depth(slope=geometry.theta, rho=params.rho, rheology=law, g=GRAVITY),
    )
    if result.labels("sw1d"):
        _sw1d_metrics(params, geometry, result)
    if result.labels("sph"):
        _sph_metrics(params, geometry, result)
        _openfoam_metrics(params, result)
    _figures(params, result)
    return result


OPENFOAM_PHYSICS = ("slope_percent", "gate_depth", "rho", "rheology.tau_c", "rheology.K", "rheology.n",
                    "rheology.B")
"""The parameters a stored interFoam run must share with a run to be its reference (the flume
length does not matter before the front reaches the end; the gauges are matched by station)."""

OPENFOAM_VOLUME_FRONT_TOLERANCE = 0.08
SW1D_VOLUME_FRONT_TOLERANCE = 0.13
"""SPH (any 2D model) against sw1d's volume front: the measured model difference and a margin."""
OPENFOAM_SW1D_TOLERANCE = SW1D_VOLUME_FRONT_TOLERANCE


def _arrival_tolerance(params) -> float:
    """Gauge arrival against sw1d: 20 % at dp > 5 mm, 13 % finer (measured and a margin)."""
    return 0.2 if params.dp > 0.005 + 1e-12 else 0.13


def _peak_tolerance(params, peak: float) -> float:
    """Gauge peak: SPH's thickness is quantised at dp, max(25 %, 1.5 dp / peak)."""
    return max(0.25, 1.5 * params.dp / peak)


def _openfoam_metrics(params, result):
    """SPH against the stored interFoam run (SPH's own error as a 2D model) and interFoam against
    sw1d (the measured size of the shallow-water model difference), where a stored run applies."""
    if not ensure_openfoam_references(result, "laigle-a", params, OPENFOAM_PHYSICS, params.t_end,
                                      "_vs_openfoam_volume_front"):
        return
    window = (0.5 * params.t_end, params.t_end)
    t_o, x_o = _volume_front_series(result, OPENFOAM_REF)
    cell = result.derived[f"{OPENFOAM_REF}_cell_m"]
    for label in result.labels("sph"):
        t_v, x_v = _volume_front_series(result, label)
        value = max_deviation_over(t_v, x_v, t_o, x_o, *window) if t_v.size else math.nan
        result.add_metric(Metric(
            f"{label}_vs_openfoam_volume_front", value, OPENFOAM_VOLUME_FRONT_TOLERANCE, "-",
            f"max over t in [t_end/2, t_end] of |x_q - x_q(interFoam)| / x_q(interFoam), interFoam at "
            f"{1e3 * cell:g} mm cells (stored)",
            "two 2D models of the same flow, so SPH's own error: measured against 2.5 mm cells 3.4 % at dp = "
            "8 mm to 1 s, 4.5 / 5.2 % at 5 / 3 mm to 1.5 s (2026-12-24; the two 2D models tend to limits "
            "~3.5 % apart, model guide, section 6): 8 %", bound="regression"), model=label)
        for gauge, station in enumerate(params.gauges):
            t_r, h_r = _reference_gauge(result, station)
            t_s, h_s = result.series("gauges", label, "t", "h", gauge=gauge)
            if h_r is None or h_r[t_r <= params.t_end + 1e-9].max() <= 0.5 * params.dp:
                continue        # no stored station here, or interFoam dry there up to t_end
            h_r, t_r = h_r[t_r <= params.t_end + 1e-9], t_r[t_r <= params.t_end + 1e-9]
            peak = relative_error(h_s.max(), h_r.max()) if h_s.size and h_s.max() > 0.0 else math.nan
            arrival_r = arrival_time(t_r, h_r, 0.5 * params.dp)
            arrival = abs(arrival_time(t_s, h_s, 0.5 * params.dp) - arrival_r) / arrival_r if h_s.size else math.nan
            result.add_metric(Metric(
                f"{label}_vs_openfoam_peak_gauge{gauge + 1}", peak, _peak_tolerance(params, h_r.max()), "-",
                f"relative difference of the peak thickness from interFoam's at x = {station:g} m",
                "SPH thickness is quantised at dp: max(25 %, 1.5 dp / peak), as against sw1d"), model=label)
            result.add_metric(Metric(
                f"{label}_vs_openfoam_arrival_gauge{gauge + 1}", arrival, 0.1, "-",
                f"relative difference of the arrival time (h > dp/2) from interFoam's at x = {station:g} m",
                "two 2D models of the same flow (measured at dp = 8 mm and 1 s against 2.5 mm cells: 3.7 / "
                "5.3 %; at 5 and 3 mm to 1.5 s <= 4.8 %, 2026-12-24)", bound="regression"), model=label)
    if "sw1d-exact" in result.roles:
        t_w, x_w = _volume_front_series(result, "sw1d-exact")
        reference_vs_sw1d = max_deviation_over(t_o, x_o, t_w, x_w, *window)
        values = {m.name: m.value for m in result.metrics}
        for label in result.labels("sph"):
            three_way_note(result, f"{label} volume front", {
                (label, "sw1d"): values.get(f"{label}_vs_sw1d_volume_front", math.nan),
                (label, "interFoam"): values[f"{label}_vs_openfoam_volume_front"],
                ("interFoam", "sw1d"): reference_vs_sw1d})
        result.add_metric(Metric(
            f"{OPENFOAM_REF}_vs_sw1d_volume_front", reference_vs_sw1d, OPENFOAM_SW1D_TOLERANCE, "-",
            "max over t in [t_end/2, t_end] of |x_q(interFoam) - x_q(sw1d exact)| / x_q(sw1d): the "
            "shallow-water model difference, measured by a 2D Navier-Stokes code",
            "the model difference the SPH metric against sw1d allows (13 %) must hold for any 2D "
            "solution of the flow (measured 1.0 / 6.4 / 7.3 % at 10 / 5 / 2.5 mm cells to 1.5 s)"),
            model=OPENFOAM_REF)
    if result.has("volume_front", OPENFOAM_REF_COARSE):
        t_c, x_c = _volume_front_series(result, OPENFOAM_REF_COARSE)
        result.add_metric(Metric(
            f"{OPENFOAM_REF}_mesh_change_volume_front", max_deviation_over(t_c, x_c, t_o, x_o, *window),
            OPENFOAM_VOLUME_FRONT_TOLERANCE, "-",
            f"max over [t_end/2, t_end] of the change of interFoam's x_q from "
            f"{1e3 * result.derived[f'{OPENFOAM_REF_COARSE}_cell_m']:g} to {1e3 * cell:g} mm cells "
            "(informational: the reference's own mesh error)",
            "the reference's own mesh convergence", asserted=False), model=OPENFOAM_REF)


def _reference_gauge(result, station):
    """(t, h) of the stored interFoam run's gauge at ``station`` [m] (None, None if it has none)."""
    rows = [row for row in result.rows("gauges", model=OPENFOAM_REF) if abs(row[2] - station) <= 1e-9]
    if not rows:
        return None, None
    return np.array([row[3] for row in rows]), np.array([row[4] for row in rows])


def _wedge_volume_front(geometry, fraction):
    """Exact volume front of the wedge at rest: h grows linearly from 0 at x = -L to h_g at
    the gate, so the volume beyond x is 1 - ((x + L) / L)^2 of the total and
    x_q = L (sqrt(1 - q) - 1) [m] (-0.0172 m for q = 5 %)."""
    return geometry.length * (math.sqrt(1.0 - fraction) - 1.0)


def _add_initial_volume_front_metric(params, geometry, result, model, spacing, what):
    t, x_q = _volume_front_series(result, model)
    if t.size == 0 or abs(t[0]) > 1e-6:
        result.missing(model, f"{model}_initial_volume_front", "no volume_front.csv row at t = 0")
        return
    exact = _wedge_volume_front(geometry, params.front_volume_fraction)
    result.add_metric(Metric(
        f"{model}_initial_volume_front", abs(float(x_q[0]) - exact), spacing, "m",
        "|x_q(t = 0) - L (sqrt(1 - q) - 1)|: the volume front of the wedge at rest vs exact",
        f"checks the volume front's definition on this model's discretisation at t = 0: {what}"),
        model=model)


def _volume_front_series(result, model):
    return result.series("volume_front", model, "t", "x_front")


def _gauge_series(result, model, gauge):
    return result.series("gauges", model, "t", "h", gauge=gauge)


def _front_at(result, model, t):
    times, fronts = result.series("front", model, "t", "x_front")
    return float(np.interp(t, times, fronts))


def _sw1d_metrics(params, geometry, result):
    labels = result.labels("sw1d")
    has_exact = "sw1d-exact" in labels
    mass0 = result.diagnostic("sw1d-exact", "volume_t0_m2") if has_exact else None
    if mass0 is not None:
        result.derived["sw1d_initial_volume_m2"] = mass0
    for label in labels:
        volume0 = result.diagnostic(label, "volume_t0_m2")
        volume1 = result.diagnostic(label, "volume_t_end_m2")
        outflow = result.diagnostic(label, "outflow_m2")
        if None in (volume0, volume1, outflow):
            result.missing(label, f"{label}_volume_balance", "no diagnostics.csv quantities volume_t0_m2, "
                        "volume_t_end_m2, outflow_m2", optional=True)
            continue
        reference = mass0 if mass0 is not None else volume0
        balance = abs(volume1 + outflow - reference) / reference
        result.add_metric(Metric(
            f"{label}_volume_balance", balance, 1e-10, "-",
            "|volume(t_end) + outflow - volume(0)| / volume(0)",
            "finite volumes with a wall upstream conserve volume to round-off"), model=label)
        result.add_metric(Metric(
            f"{label}_outflow", outflow / reference, 1e-9, "-",
            "volume that left the flume's downstream end / initial volume",
            "the flume must be long enough that nothing leaves before t_end (issue 5)"), model=label)
    others = [k for k in labels if k != "sw1d-exact"] if has_exact else []
    for label in others:
        if label == "sw1d-coussot":
            justification = ("the Coussot (1994) fit is within ~2 % of the exact uniform-flow bed stress "
                             "for h <= 2 cm of material A and 4-12 % low at 5-14 cm (model guide, 'Sources' 2); "
                             "the gauges see h <= 3 cm, so the models should agree within 5 %")
        else:
            justification = ("an independent solver of the same shallow-water equations should agree "
                             "with sw1d-exact within the 5 % the Coussot (1994) fit is allowed")
        name = label.replace("-", "_")
        peaks, arrivals = [], []      # over the gauges sw1d-exact wets; NaN where label has none
        for gauge in range(len(params.gauges)):
            t_e, h_e = _gauge_series(result, "sw1d-exact", gauge)
            t_c, h_c = _gauge_series(result, label, gauge)
            if h_e.max() <= params.front_threshold:
                continue
            peaks.append(relative_error(h_c.max(), h_e.max()) if h_c.size else math.nan)
            arrival_e = arrival_time(t_e, h_e, params.front_threshold)
            arrival_c = arrival_time(t_c, h_c, params.front_threshold) if h_c.size else math.nan
            arrivals.append(abs(arrival_c - arrival_e) / arrival_e)     # NaN if label never arrives
        peak_deviation, arrival_deviation = worst(peaks), worst(arrivals)
        if result.has("gauges", label):
            who = "Coussot" if label == "sw1d-coussot" else label
            result.add_metric(Metric(f"{name}_vs_exact_peak_thickness", peak_deviation, 0.05, "-",
                                     f"max over gauges of |peak h ({who}) - peak h (exact)| / peak h (exact)",
                                     justification), model=label)
            result.add_metric(Metric(f"{name}_vs_exact_arrival", arrival_deviation, 0.05, "-",
                                     "max over gauges of the relative difference in arrival time",
                                     justification), model=label)
        else:
            for metric in ("peak_thickness", "arrival"):
                result.missing(label, f"{name}_vs_exact_{metric}", "no gauges.csv rows")
        if not result.has("front", label):
            result.missing(label, f"{name}_vs_exact_front", "no front.csv rows")
            continue
        front_e = _front_at(result, "sw1d-exact", params.t_end)
        front_c = _front_at(result, label, params.t_end)
        result.derived.update({"sw1d_exact_front_t_end_m": front_e, f"{name}_front_t_end_m": front_c})
        result.add_metric(Metric(f"{name}_vs_exact_front", relative_error(front_c, front_e), 0.05,
                                 "-", "relative difference of the fronts at t_end", justification),
                          model=label)
    for label in labels:
        if label == "sw1d-coussot":
            continue   # the same initial state as sw1d-exact
        _add_initial_volume_front_metric(params, geometry, result, label, params.dp / params.sw1d_refinement,
                                         "sw1d.sloping_reservoir's cell depths follow the wedge to O(dx) "
                                         "(measured 0.8 mm at dx = 2 mm); tolerance one cell dx")


def _sph_metrics(params, geometry, result):
    labels = result.labels("sph")
    for label in labels:
        _add_initial_volume_front_metric(params, geometry, result, label, 0.5 * params.dp,
                                         "the relaxed lattice of spacing dp fills the wedge "
                                         "as a staircase, each particle standing for its dp x dp cell "
                                         "(measured 1.5-2.0 mm at dp = 8 mm); tolerance dp/2")
        implicit = params.viscous.integration == "implicit"
        pressure_error = result.diagnostic(label, "relaxed_pressure_error")
        if pressure_error is None:
            result.missing(label, f"{label}_relaxed_hydrostatic_pressure",
                        "no diagnostics.csv quantity relaxed_pressure_error", optional=True)
        else:
            result.add_metric(Metric(
                f"{label}_relaxed_hydrostatic_pressure", pressure_error,
                0.05 if implicit else 0.1, "-", "mean |p - rho g (depth below the free surface)| / max "
                "hydrostatic p, after the damped start",
                "implicit viscosity: the damped steps run at the acoustic dt, so relax_steps = 3000 (1000 in "
                "CI) is a pseudo-time of ~0.5 s, several long-wave crossings of the reservoir (measured 2.2 % "
                "at dp = 3 mm, 4.4 % at 8 mm): within 5 % (the issue's bound). Explicit: informational, "
                "with B tau_c = 190 Pa s at rest the damped steps run at the viscous dt and do not reach "
                "hydrostatic equilibrium in relax_steps steps (see the note)", asserted=implicit), model=label)
            if not implicit:
                result.notes.append(
                    f"{label}: after {params.relax_steps} damped steps (B = "
                    f"{params.relax_B if params.relax_B > 0 else params.rheology.B:g} s) the SPH pressure "
                    f"differs from the hydrostatic rho g (depth) on average by "
                    f"{100 * pressure_error:.0f} % of its maximum (an "
                    "over-pressure). Measured at dp = 8 mm, eq12: with B = 10 s 22.6 / 14.8 / 5.9 / 4.7 % after "
                    "1000 / 2804 / 14472 / 29131 steps (the damped steps run at the viscous dt limit of "
                    "eta_0 = B tau_c = 190 Pa s); with relax_B = 1 s 4.4 % after 375 steps and 4.3-4.5 % "
                    "up to 4524 (benchmarks/laigle_relaxation.py); with viscous.integration = implicit "
                    "(the default) 2.2 % at dp = 3 mm.")
        max_x = result.diagnostic(label, "max_x_t_end_m")
        if max_x is None:
            result.missing(label, f"{label}_stays_in_flume", "no diagnostics.csv quantity max_x_t_end_m", optional=True)
        else:
            result.add_metric(Metric(
                f"{label}_stays_in_flume", max_x, params.flume_length, "m",
                "downstream-most fluid particle at t_end",
                "the flume must be long enough that nothing leaves before t_end (issue 5)"), model=label)
        if "sw1d-exact" not in result.roles:
            continue
        _sph_vs_sw1d(params, result, label)
    if {"sph-eq12", "sph-eq14"} <= set(labels):
        a, b = (_volume_front_series(result, f)[1][-1] for f in ("sph-eq12", "sph-eq14"))
        result.add_metric(Metric(
            "sph_eq12_vs_eq14_front", relative_error(b, a), 0.05, "-",
            "relative difference of the SPH volume fronts x_q of the two momentum forms at t_end",
            "eq. (12) and eq. (14) discretise the same stress divergence; they differ by the "
            "(2/3) eta div v term and the discretisation error, O(few %) at these resolutions"),
            model="sph-eq14")


def _front_max_over_time_tolerance(params) -> float:
    """15 % where the resolution meets it (dp <= 5 mm); coarser, a regression guard of 18 %."""
    return 0.15 if params.dp <= 0.005 + 1e-12 else 0.18


def _sph_vs_sw1d(params, result, label):
    percent = f"{100 * params.front_volume_fraction:g} %"
    t_v, x_v = _volume_front_series(result, label)
    if t_v.size == 0:
        result.missing(label, f"{label}_vs_sw1d_volume_front", "no volume_front.csv rows")
    else:
        x_v_sw = np.interp(t_v, *_volume_front_series(result, "sw1d-exact"))
        late = t_v >= 0.5 * params.t_end - 1e-9
        deviation = np.abs(x_v[late] - x_v_sw[late]) / x_v_sw[late]
        result.derived[f"{label}_volume_front_t_end_m"] = float(x_v[-1])
        result.derived[f"{label}_volume_front_t_end_vs_sw1d"] = float(x_v[-1] / x_v_sw[-1] - 1.0)
        result.add_metric(Metric(
            f"{label}_vs_sw1d_volume_front", float(np.max(deviation)), SW1D_VOLUME_FRONT_TOLERANCE, "-",
            f"max over the outputs t in [t_end/2, t_end] of |x_q(SPH) - x_q(sw1d exact)| / "
            f"x_q(sw1d), x_q = the x beyond which {percent} of the volume lies (same definition "
            "for both models: sph2d.gauges.downstream_volume_front on particles and on cells)",
            "different models: 2D SPH (no shallow-water or uniform-profile assumption, "
            "Papanastasiou B = 10 s) vs 1D shallow water with the uniform-flow bed stress. SPH "
            "converges away from sw1d, not towards it (benchmarks/sph_convergence.py laigle-a, "
            "t_end = 1.5 s): 8.4 / 9.4 / 10.1 % behind at dp = 8 / 5 / 3 mm, a limit of ~11.8 % "
            "(Richardson, order 0.7): a model difference, not a discretisation error. Measured at "
            "8 and 5 mm: the SPH bed force is 0.95-1.06 of the uniform-flow law on SPH's own (h, U) "
            "(worth <= 2 % of the front), but SPH's x-momentum is ~5 % below sw1d's 0.1 s after the "
            "gate opens (the non-hydrostatic collapse; the same at both dp), 6-8 % by 0.75 s, and its "
            "depth-integrated pressure is 0.65-0.95 of hydrostatic in the flowing layer. Adami dummy "
            "walls (16.9 / 18.2 % at 8 / 5 mm): bed force 1.37x the law on a layer only 3-4 particles "
            "thick, under-resolved. 13 %: the limit and a margin "
            "(6.8 % at the CI's 8 mm and 1 s). The volume front does not depend on a thickness "
            "threshold that a one-particle sheet passes or not (issue 5)",
            asserted=True, bound="regression"), model=label)
    if not result.has("front", label):
        result.missing(label, f"{label}_vs_sw1d_front", "no front.csv rows", asserted=False)
        result.missing(label, f"{label}_vs_sw1d_front_max_over_time", "no front.csv rows")
    else:
        front_sph = _front_at(result, label, params.t_end)
        front_sw = _front_at(result, "sw1d-exact", params.t_end)
        result.derived[f"{label}_front_t_end_m"] = front_sph
        result.add_metric(Metric(
            f"{label}_vs_sw1d_front", relative_error(front_sph, front_sw), 0.15, "-",
            "|x_front(SPH) - x_front(sw1d exact)| / x_front(sw1d) at t_end, SPH front = end of "
            "the main body one particle layer thick, sw1d = depth > front_threshold "
            "(informational)",
            "the thickness-threshold front: at dp = 8 mm it tracks a one-particle sheet that "
            "passes the threshold or not, and its t_end value moves by about +-10 % with the output "
            "times or relax_steps (issue 5); the asserted front is the volume front",
            asserted=False), model=label)
        t_s, x_s_all = result.series("front", label, "t", "x_front")
        t_w_all, x_w_all = result.series("front", "sw1d-exact", "t", "x_front")
        window = t_s >= min(0.3, 0.5 * params.t_end)
        x_w = np.interp(t_s[window], t_w_all, x_w_all)
        x_s = x_s_all[window]
        result.add_metric(Metric(
            f"{label}_vs_sw1d_front_max_over_time", float(np.max(np.abs(x_s - x_w) / x_w)),
            _front_max_over_time_tolerance(params), "-",
            f"max over t in [{t_s[window][0]:.2g}, {params.t_end:g}] s of |x_front(SPH) - x_front(sw1d)| / "
            f"x_front(sw1d)",
            "the early front (gate removal, not shallow) is where the models differ most; measured "
            "15.6 / 14.0 / 11.8 % at dp = 8 / 5 / 3 mm (t_end = 1.5 s; 16.3 % at the CI's 8 mm and 1 s), "
            "falling with dp: 15 % at dp <= 5 mm; coarser, a regression guard of 18 % (measured 16.3 %, "
            "2026-12-24)", bound="regression"), model=label)
    for gauge, station in enumerate(params.gauges):
        t_s, h_s = _gauge_series(result, label, gauge)
        t_w, h_w = _gauge_series(result, "sw1d-exact", gauge)
        if h_w.max() <= params.front_threshold:
            if h_s.size == 0:
                result.missing(label, f"{label}_dry_gauge{gauge + 1}", f"no gauges.csv rows of gauge {gauge}")
                continue
            result.add_metric(Metric(
                f"{label}_dry_gauge{gauge + 1}", float(h_s.max()), 0.5 * params.dp, "m",
                f"peak thickness at x = {station:g} m, a gauge sw1d leaves dry up to t_end = {params.t_end:g} s",
                "SPH trails sw1d (the volume front's model difference), so where sw1d has not arrived SPH "
                "must not have either: its peak stays below its own arrival threshold dp/2"), model=label)
            continue
        if h_s.size == 0:
            for metric in ("peak", "arrival"):
                result.missing(label, f"{label}_vs_sw1d_{metric}_gauge{gauge + 1}",
                               f"no gauges.csv rows of gauge {gauge}")
            continue
        # a gauge that sw1d wets and SPH leaves dry fails: no reading, both differences inf
        peak = relative_error(h_s.max(), h_w.max()) if h_s.max() > 0.0 else math.inf
        result.add_metric(Metric(
            f"{label}_vs_sw1d_peak_gauge{gauge + 1}", peak,
            _peak_tolerance(params, h_w.max()), "-",
            f"relative difference of the peak thickness at x = {station:g} m (inf if SPH stays dry)",
            "SPH thickness is quantised at dp (one particle layer) and the peak at the gauges "
            "is only a few dp thick; tolerance = max(25 %, 1.5 dp / peak)"), model=label)
        arrival_s = arrival_time(t_s, h_s, 0.5 * params.dp)
        arrival_w = arrival_time(t_w, h_w, params.front_threshold)
        arrival = abs(arrival_s - arrival_w) / arrival_w if math.isfinite(arrival_s) else math.inf
        result.add_metric(Metric(
            f"{label}_vs_sw1d_arrival_gauge{gauge + 1}", arrival, _arrival_tolerance(params), "-",
            f"relative difference of the arrival time at x = {station:g} m (inf if SPH stays dry)",
            "SPH arrives later than sw1d (the volume front's model difference). Measured at gauges 1 / "
            "2 / 3 (t_end = 1.5 s): 12.2 / 2.2 / 7.1 % at dp = 8 mm, 11.8 / 1.2 / 10.2 % at 5 mm, "
            "9.1 / 3.1 / 9.6 % at 3 mm (15.1 / 0.5 % at the CI's 8 mm and 1 s): 20 % at dp > 5 mm, "
            "13 % finer", bound="regression"), model=label)


# ----------------------------------------------------------------------------- figures
def _figures(params, result):
    from .. import plots

    text = caption("laigle-a", params, result.models)

    def draw_gauge(gauge):
        return lambda path: plots.plot_gauge(path, result.table("gauges"), gauge, text)

    for gauge in range(len(params.gauges)):
        result.figures[f"gauge{gauge + 1}"] = draw_gauge(gauge)
    result.figures["front"] = lambda path: plots.plot_front(path, result.table("front"), text,
                                                            title="front position after gate opening")
    if "volume_front" in result.tables:
        result.figures["volume_front"] = lambda path: plots.plot_front(
            path, result.tables["volume_front"], text,
            title=f"volume front: x beyond which {100 * params.front_volume_fraction:g} % of the volume lies")
    result.figures["profiles"] = lambda path: plots.plot_profiles(
        path, result.table("profiles"), text, x_label="x along the bed from the gate [m]",
        h_label="bed-normal thickness h [m]")


def _particle_figures(params, result, label, snapshots, walls):
    """The paper's Figs. 2-4 from the SPH particles (the run's in-memory state, not a table)."""
    from .. import plots

    text_sph = caption("laigle-a", params, [label])

    def draw_pressure(path, snap=snapshots["relaxed"], walls=walls, text_sph=text_sph):
        plots.plot_particles(path, snap["positions"], snap["pressure"], text_sph, "pressure p [Pa]",
                             "before the gate opens: pressure after the damped start (paper Fig. 2)",
                             walls=walls)

    result.figures[f"{label}_pressure_before_opening"] = draw_pressure
    for time_ in [t for t in snapshots if t != "relaxed"]:
        def draw_speed(path, snap=snapshots[time_], time_=time_, text_sph=text_sph):
            speed = np.hypot(snap["velocities"][:, 0], snap["velocities"][:, 1])
            plots.plot_particles(path, snap["positions"], speed, text_sph, "|v| [m/s]",
                                 f"{time_:g} s after the gate opens (paper Figs. 3-4)",
                                 walls=snap["wall_positions"])
        result.figures[f"{label}_speed_t{time_:g}s"] = draw_speed


# ----------------------------------------------------------------------------- spec
def spec(params: LaigleParameters) -> str:
    g = reservoir_geometry(params)
    law = params.rheology
    stations = ", ".join(f"{x:g}" for x in params.gauges)
    q = params.front_volume_fraction
    return f"""\
## What to simulate

* Geometry: a flume at slope {params.slope_percent:g} % (theta = {g.theta:.6g} rad); bed-aligned frame x
  along the bed (downstream positive, gate at x = 0), y normal to it; gravity (g sin(theta),
  -g cos(theta)), g = {GRAVITY:g} m/s^2. No-slip bed; a wall closes the reservoir upstream; the
  gate is normal to the bed; the flume runs {params.flume_length:g} m downstream of the gate.
* Reservoir: the wedge behind the gate under a horizontal free surface {params.gate_depth:g} m above
  the gate's bed point: vertices (-L, 0), (0, 0), (0, h_g), L = {g.length:.6g} m along the bed,
  h_g = {g.normal_depth:.6g} m bed-normal at the gate, area {g.area:.6g} m^2 per unit width, at rest
  (hydrostatic); the gate disappears at t = 0.
* Material A (Laigle & Coussot 1997): rho = {params.rho:g} kg/m^3, Herschel-Bulkley tau_c = {law.tau_c:g} Pa,
  K = {law.K:g} Pa s^n, n = {law.n:.6g} (our SPH regularises it, B = {law.B:g} s; our sw1d uses the exact
  uniform-flow bed stress).
* Run to t_end = {params.t_end:g} s.

## What to write

* `volume_front.csv`: x_q(t) every {params.sample_interval:g} s from t = 0 to t_end, the x beyond which
  q = {q:g} of the volume lies (ours: each particle's volume spread over its dp-wide cell, or each
  cell's h dx over the cell; `sph2d.gauges.downstream_volume_front`).
* `front.csv`: the thickness front at the same times (sph-like: the edge of the layer one particle
  thick; sw1d-like: the downstream face of the last cell deeper than {1e3 * params.front_threshold:g} mm).
* `gauges.csv`: the bed-normal thickness h(t) at the stations x = {stations} m (gauge = 0, 1, ...),
  the same times.
* `profiles.csv` (drawn only): h(x) at t = {", ".join(f"{t:g}" for t in _profile_times(params))} s.
* `diagnostics.csv`: sph-like `relaxed_pressure_error` (mean |p - rho g (depth below the free surface)|
  / max of it, at t = 0) and `max_x_t_end_m` (the downstream-most fluid at t_end); sw1d-like
  `volume_t0_m2`, `volume_t_end_m2`, `outflow_m2` (volumes per unit width, the outflow cumulative).
  Each is optional: a metric whose quantity is missing is listed as not scored.

## How it is scored (MODEL = your model name)

There are no published measurements of this flume: the reference is our sw1d with the exact
HB bed stress (`sw1d-exact`, dx = dp / sw1d_refinement), run by `score` at the same parameters
or read with `--reference DIR`.

`--as sph` (particle spacing dp = {1e3 * params.dp:g} mm):
* `MODEL_initial_volume_front` = |x_q(0) - L (sqrt(1 - q) - 1)| [m]; must be <= dp / 2.
* `MODEL_relaxed_hydrostatic_pressure`: <= 0.05 ({"asserted" if params.viscous.integration == "implicit" else "informational"}).
* `MODEL_stays_in_flume` = max_x_t_end_m; must be <= flume_length.
* `MODEL_vs_sw1d_volume_front` = max over your outputs t in [t_end/2, t_end] of |x_q - x_q(sw1d-exact)| /
  x_q(sw1d-exact) (sw1d-exact interpolated onto your times); must be <= {SW1D_VOLUME_FRONT_TOLERANCE:g}.
* per gauge N that sw1d-exact wets: `MODEL_vs_sw1d_peak_gaugeN` (relative difference of the peak h;
  must be <= max(0.25, 1.5 dp / peak)) and `MODEL_vs_sw1d_arrival_gaugeN` (of the time h first exceeds
  dp/2, sw1d's front_threshold; must be <= {_arrival_tolerance(params):g}); inf, a failure, if your gauge stays dry.
* per gauge N that sw1d-exact leaves dry: `MODEL_dry_gaugeN` = your peak h there [m]; must be <= dp / 2.
* `MODEL_vs_sw1d_front_max_over_time`: max over t >= 0.3 s of the same for the thickness-threshold fronts;
  must be <= {_front_max_over_time_tolerance(params):g}.
* Against the stored interFoam run (OpenFOAM v1912, a 2D Navier-Stokes reference shipped with the
  package, where one was run at these physical parameters): `MODEL_vs_openfoam_volume_front` (as
  against sw1d, over [t_end/2, t_end]; must be <= {OPENFOAM_VOLUME_FRONT_TOLERANCE:g}) and, per gauge
  interFoam wets, `MODEL_vs_openfoam_peak_gaugeN` (<= max(0.25, 1.5 dp / peak)) and
  `MODEL_vs_openfoam_arrival_gaugeN` (<= 0.1). The reference's own (not yours): `MODEL_vs_sw1d_volume_front`
  for MODEL = openfoam-ref (<= {OPENFOAM_SW1D_TOLERANCE:g}) and `MODEL_mesh_change_volume_front` (informational).
* A metric above whose table or gauge rows are missing fails (value NaN); only the diagnostics'
  metrics are listed as not scored when you leave a quantity out.
* informational: `MODEL_vs_sw1d_front` (at t_end).

`--as sw1d`:
* `MODEL_volume_balance` = |V(t_end) + outflow - V(0)| / V(0) <= 1e-10; `MODEL_outflow` = outflow / V(0) <= 1e-9.
* `MODEL_vs_exact_peak_thickness`, `MODEL_vs_exact_arrival` (max over the gauges, arrival: h first above
  front_threshold), `MODEL_vs_exact_front` (at t_end): relative differences from sw1d-exact, each <= 0.05.
* `MODEL_initial_volume_front` <= dx.
"""


def scales(params: LaigleParameters) -> dict:
    g = reservoir_geometry(params)
    return dict(length=g.length + params.flume_length, depth=g.normal_depth,
                speed=2.0 * math.sqrt(GRAVITY * math.cos(g.theta) * g.normal_depth), t_max=params.t_end)


CASE = Case(
    name="laigle-a",
    title="the paper's mudflow dam break, material A on 21 % (SPH, sw1d exact + Coussot)",
    parameters=LaigleParameters(),
    models=("sw1d", "sph"),
    simulate=simulate,
    score=score,
    # t_end = 1 s: the asserted window [t_end/2, t_end] then starts after the gate-removal
    # transient (eq. 14 at dp = 8 mm: 14.7 % behind sw1d at 0.3 s, 9.2 % at 0.5 s, 7.3 % at 1 s)
    ci_overrides=("dp=0.008", "t_end=1.0", "relax_steps=1000"),
    full_overrides=("dp=0.003", "t_end=3.0", "flume_length=6.0"),
    tables=("volume_front", "front", "gauges", "volume_gauges", "profiles", "diagnostics"),
    roles=("sph", "sw1d"),
    references={"sph": ("sw1d",), "sw1d": ("sw1d",)},
    spec=spec,
    scales=scales,
)


def run(params: LaigleParameters, models, progress=False) -> CaseResult:
    """``CASE.run``: simulate the models, then score their tables."""
    return CASE.run(params, models, progress=progress)
