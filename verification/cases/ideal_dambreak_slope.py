"""``ideal-dambreak-slope``: frictionless dam break of a wedge reservoir on a slope.

Reference: the exact solution of Ancey et al. (2008), dimensionless profiles at
t = 0.2 ... 8 (``analytic.load_ancey2008_profiles``, data set
``muddy_data/ancey2008_ideal_dambreak_slope``), front at x = 2t + t^2/2. Scales
(``analytic.ancey_scales``): L the along-slope reservoir length, H = L tan(theta) the
bed-normal depth at the dam, T = sqrt(L / (g sin(theta))).

The reservoir is the wedge of :mod:`verification.cases.flume` (horizontal free surface,
``gate_depth`` measured vertically at the gate, gate normal to the bed), which is
exactly Ancey's initial state h = H (1 + x/L) on -L <= x <= 0.

* ``sw1d`` without friction: relative L1 error of h against every Ancey profile with
  t <= t_end (integrated on the 41 unequally spaced reference points plus ``REFINED_POINTS``
  equally spaced ones, the reference linearly interpolated between its points), and
  the front at t_end against 2t + t^2/2 (depth threshold ``front_threshold``).
* ``sph`` "loosely" (issue 5): water (``sph_viscosity``, no artificial viscosity) released
  from behind the gate after the damped start; the frictionless front accelerates to
  U (2 + t/T), so the sound speed is set from the front speed at t_end (Ma = ``mach``
  there, c = 23 m/s by default) rather than from 2 U; SPH column thickness against the same
  profiles and the front. SPH is 2D (no long-wave assumption: near the gate in the first
  instants the flow is not shallow), its layer is quantised at dp, and its front is one
  particle layer: tolerances are loose and stated.

Tables: ``profiles`` at the Ancey times t <= t_end, ``front`` (sw1d: every step, since its
metric reads the front at the last Ancey time, between samples). An outside code is scored
like ``sph`` (a 2D code) or like ``sw1d`` (a depth-averaged one).
"""
import math
from dataclasses import dataclass

import numpy as np

from ..compare import Metric, relative_l1_error, worst
from ..parameters import ParameterSet, SPHNumerics, ViscousParameters, parameter
from .base import Case, CaseResult, ConvergenceCheck
from .common import GRAVITY, add_sw1d_run, caption, timed
from .flume import Sampling, add_sph_samples, build_sph_flume, damped_start, run_release, run_sw1d_flume, wedge_reservoir
from .reference2d import (OPENFOAM_REF, OPENFOAM_REF_COARSE, ensure_openfoam_references, profile_l1_against,
                          three_way_note)

__all__ = ["IdealDamBreakParameters", "CASE", "run", "simulate", "score"]


@dataclass(frozen=True)
class IdealDamBreakParameters(ParameterSet):
    rho: float = parameter(1000.0, unit="kg/m3", minimum=1.0, maximum=1e5, doc="density")
    slope_percent: float = parameter(21.0, unit="%", minimum=0.0, maximum=100.0,
                                     exclusive_minimum=True, doc="slope, tan(theta) * 100")
    gate_depth: float = parameter(0.14, unit="m", minimum=0.0, maximum=10.0, exclusive_minimum=True,
                                  doc="vertical depth at the gate (fixes the wedge reservoir)")
    flume_length: float = parameter(4.5, unit="m", minimum=0.0, maximum=1e3, exclusive_minimum=True,
                                    doc="flume length downstream of the gate")
    t_end: float = parameter(1.2, unit="s", minimum=0.0, maximum=1e3, exclusive_minimum=True,
                             doc="end time (Ancey profiles with t <= t_end are compared)")
    dp: float = parameter(0.005, unit="m", minimum=0.0, maximum=0.1, exclusive_minimum=True,
                          doc="SPH particle spacing")
    sw1d_refinement: int = parameter(2, unit="-", minimum=1, maximum=64,
                                     doc="sw1d cells per dp (dx = dp / sw1d_refinement)")
    front_threshold: float = parameter(1e-3, unit="m", minimum=0.0, exclusive_minimum=True,
                                       doc="depth that defines the sw1d front")
    sph_viscosity: float = parameter(1e-3, unit="Pa s", minimum=0.0, exclusive_minimum=True,
                                     doc="SPH Newtonian viscosity (water: the frictionless limit)")
    mach: float = parameter(0.2, unit="-", minimum=0.0, maximum=1.0, exclusive_minimum=True,
                            doc="Mach number of the SPH sound speed")
    relax_steps: int = parameter(1000, unit="-", minimum=0, maximum=10**6,
                                 doc="SPH damped steps with the gate closed")
    viscous: ViscousParameters = parameter(ViscousParameters(), unit="-",
                                           doc="SPH viscous integration (sph2d.implicit)")
    sph: SPHNumerics = parameter(SPHNumerics(density_diffusion=0.1), unit="-",
                                 doc="SPH walls and density diffusion. delta = 0.1 by default: with the "
                                     "paper's eq. (11) alone the one-particle tip of the water sheet can "
                                     "lose 40 % of its density in a step (dp = 5 mm, t = 1.15 s) and stop "
                                     "the run; delta-SPH keeps it smooth at the same errors "
                                     "(sph.density_diffusion=0 gives the paper's)")

    def check_consistency(self):
        from analytic import ancey_front_position, ancey_scales

        reservoir = wedge_reservoir(self.slope_percent, self.gate_depth)
        scales = ancey_scales(reservoir.length, reservoir.theta, g=GRAVITY)
        front = float(ancey_front_position(self.t_end, scales=scales))
        if front >= self.flume_length:
            raise ValueError(f"flume_length = {self.flume_length:g} m is shorter than the exact "
                             f"front at t_end ({front:.3g} m)")
        if self.t_end / scales.time < 0.2:
            raise ValueError(f"t_end = {self.t_end:g} s is before the first Ancey profile "
                             f"(t = 0.2 T = {0.2 * scales.time:.3g} s)")


def _references(params):
    """(reservoir, Ancey scales, {dimensionless t: profile} for t <= t_end, sorted times)."""
    from analytic import ancey_scales, load_ancey2008_profiles

    reservoir = wedge_reservoir(params.slope_percent, params.gate_depth)
    scales = ancey_scales(reservoir.length, reservoir.theta, g=GRAVITY)
    profiles = {t: p for t, p in load_ancey2008_profiles().items() if t * scales.time <= params.t_end + 1e-9}
    return reservoir, scales, profiles, sorted(profiles)


def simulate(params: IdealDamBreakParameters, models, progress=False) -> CaseResult:
    from analytic import ancey_front_position

    result = CaseResult()
    reservoir, scales, profiles, times = _references(params)
    if "analytic" in models:
        result.add_model("analytic")
        for t in times:
            p = profiles[t]
            result.table("profiles").extend("analytic", np.full(p.x.size, t * scales.time),
                                            p.x * scales.length, p.h * scales.depth)
        t_front = np.linspace(0.0, params.t_end, 41)
        result.table("front").extend("analytic", t_front,
                                     ancey_front_position(t_front, scales=scales))
    if "sw1d" in models:
        result.add_model("sw1d", "sw1d", "sw1d")
        dx = params.dp / params.sw1d_refinement
        with timed(result, "sw1d"):
            sw = run_sw1d_flume(reservoir, dx=dx, flume_length=params.flume_length, rho=params.rho,
                                friction_law=None, friction_method="exact", t_end=params.t_end,
                                output_times=[t * scales.time for t in times] + (
                                    [params.t_end] if times[-1] * scales.time < params.t_end - 1e-9 else []),
                                gauges=(), front_threshold=params.front_threshold, progress=progress)
        add_sw1d_run(result, "sw1d", sw, front_every_step=True)
    if "sph" in models:
        result.add_model("sph", "sph", "sph")
        with timed(result, "sph"):
            _run_sph(params, reservoir, scales, times, result, progress)
    return result


def score(params: IdealDamBreakParameters, result: CaseResult) -> CaseResult:
    from analytic import ancey_front_position

    reservoir, scales, profiles, times = _references(params)
    result.derived.update(L_m=scales.length, H_m=scales.depth, T_s=scales.time,
                          U_m_s=scales.velocity, compared_dimensionless_times=times)

    def compare_profiles(model):
        errors = {}
        for t in times:
            x, h = result.curve_at("profiles", model, t * scales.time)
            errors[t] = relative_l1_error(x / scales.length, h / scales.depth, profiles[t].x, profiles[t].h,
                                          refine=REFINED_POINTS)
        result.derived[f"{model}_l1_errors_by_dimensionless_time"] = errors
        return errors

    t_last = times[-1] * scales.time
    for label in result.labels("sw1d"):
        dx = params.dp / params.sw1d_refinement
        errors = compare_profiles(label)
        result.add_metric(Metric(
            f"{label}_max_l1_h", worst(errors.values()), SW1D_MAX_L1_TOLERANCE, "-",
            f"max over Ancey times t/T in {times} of the relative L1 error of h, dx = {1e3 * dx:g} mm",
            SW1D_MAX_L1_JUSTIFICATION, bound="regression"), model=label)
        front_times, front_positions = result.series("front", label, "t", "x_front")
        if front_times.size == 0:
            result.missing(label, f"{label}_front", "no front.csv rows")
            continue
        front = float(np.interp(t_last, front_times, front_positions))
        exact = _threshold_position(profiles[times[-1]], params.front_threshold / scales.depth)
        exact *= scales.length
        result.derived.update({f"{label}_front_m": front, "exact_threshold_front_m": exact,
                               "exact_dry_front_m": float(ancey_front_position(t_last, scales=scales))})
        result.add_metric(Metric(
            f"{label}_front", abs(front - exact) / exact, 0.02, "-",
            f"|x_front - x(h = threshold) of Ancey| / x at t = {t_last:.3g} s (t/T = {times[-1]:g})",
            "compared with the exact position where h = front_threshold (the dry front 2t + t^2/2 "
            "lies ahead of it by the thin tip, 3 sqrt(g h_threshold) t in Ritter's terms); numerical "
            "diffusion of the tip moves it by a few cells: 2 %"), model=label)
    for label in result.labels("sph"):
        errors = compare_profiles(label)
        thick = [t for t in times if t <= 1.0]
        thin = [t for t in times if t > 1.0]
        if thick:
            result.add_metric(Metric(
                f"{label}_max_l1_h", worst(errors[t] for t in thick), SPH_MAX_L1_TOLERANCE, "-",
                f"max over the Ancey times t/T in {thick} of the relative L1 error of the SPH "
                "column thickness", SPH_MAX_L1_JUSTIFICATION, bound="regression"), model=label)
        fine = params.dp <= 0.005 + 1e-12
        for t in thin:
            result.add_metric(Metric(
                f"{label}_l1_h_t{t:g}T", errors[t], SPH_LATE_L1_TOLERANCE, "-",
                f"relative L1 error of the SPH column thickness at t/T = {t:g} "
                f"({'asserted at dp <= 5 mm' if fine else 'informational at dp > 5 mm'})",
                "the layer is then only a few particles thick (the dp quantisation alone is ~20 % at "
                "2-3 particles), and this error converges: measured (delta = 0.1) at t/T = 2 32.4 / 19.3 / "
                "13.1 % at dp = 10 / 5 / 2.5 mm (order 0.75 then 0.56; the CI asserts >= 0.3 between 10 "
                "and 5 mm); 22 %, asserted where the resolution meets it (dp <= 5 mm)",
                asserted=fine, bound="regression"), model=label)
        front_times, front_positions = result.series("front", label, "t", "x_front")
        if front_times.size == 0:
            result.missing(label, f"{label}_front", "no front.csv rows")
            continue
        if not np.any(profiles[times[-1]].h >= params.dp / scales.depth):
            result.not_applicable(label, f"{label}_front", f"the exact layer at t/T = {times[-1]:g} is thinner than "
                        f"dp = {params.dp:g} m everywhere: no position where h = dp to compare with")
            continue
        front_sph = float(np.interp(t_last, front_times, front_positions))
        exact = scales.length * _threshold_position(profiles[times[-1]], params.dp / scales.depth)
        result.derived.update({f"{label}_front_m": front_sph, "exact_front_at_dp_depth_m": exact})
        result.add_metric(Metric(
            f"{label}_front", abs(front_sph - exact) / exact, 0.2, "-",
            f"|x_front(SPH) - x(h = dp) of Ancey| / x at t = {t_last:.3g} s",
            "SPH front = downstream edge of the continuous layer one particle (dp) thick, compared "
            "with where the exact h = dp; loose (20 %): the tip is only one to two particles thick"),
            model=label)

    if result.labels("sph"):
        _openfoam_metrics(params, result, scales, times, compare_profiles)
    text = caption("ideal-dambreak-slope", params, result.models)

    def draw_profiles(path):
        from ..plots import plot_profiles
        plot_profiles(path, result.table("profiles"), text,
                      title="frictionless dam break on a slope vs Ancey et al. (2008)",
                      x_label="x along the bed from the gate [m]", h_label="bed-normal depth h [m]")

    def draw_front(path):
        from ..plots import plot_front
        plot_front(path, result.table("front"), text)

    result.figures.update(profiles=draw_profiles, front=draw_front)
    return result


REFINED_POINTS = 4001
"""Equally spaced points added to Ancey's 41 per profile for the L1 integrals (the reference
linearly interpolated between its points: ``verification.compare.relative_l1_error``'s
``refine``). On the 41 points alone the trapezoid rule gave the still reservoir, from the
back wall to the rarefaction head (two points, a linear profile), the model's error at the
rarefaction head over its whole length: 0.41 of the weight at t/T = 0.2. Measured with delta
= 0.1 at dp = 10 / 5 / 2.5 mm, on the 41 points -> refined: sw1d 3.5 / 2.5 / 1.4 % -> 0.55 /
0.37 / 0.35 %; SPH max over t/T <= 1 17.3 / 18.5 / 18.1 % -> 18.3 / 13.7 / 12.4 %, at t/T = 2
30.6 / 22.3 / 12.5 % -> 32.4 / 19.3 / 13.1 %."""

SW1D_MAX_L1_TOLERANCE = 0.01
SW1D_MAX_L1_JUSTIFICATION = (
    "measured (MUSCL, refined quadrature) 0.55 / 0.37 / 0.35 % at dx = 5 / 2.5 / 1.25 mm: first-order "
    "L1 convergence at the kinks (rarefaction head, dry front h ~ (x_f - x)^2) down to ~0.2 % for t/T <= 1, "
    "where the linear interpolation of the reference between its points and the thin tip at t/T = 2 "
    "(0.35 %) stop it; 1 %")

SPH_MAX_L1_TOLERANCE = 0.16
SPH_MAX_L1_JUSTIFICATION = (
    "measured (delta = 0.1) 18.3 / 13.7 / 12.4 % at dp = 10 / 5 / 2.5 mm (benchmarks/sph_convergence.py "
    "ideal-dambreak-slope; order 0.42 then 0.14, Richardson's limit ~12 %: a model difference). The 2D "
    "collapse is not shallow: at the gate the depth-averaged bed-normal acceleration is -0.55 to -0.8 g "
    "cos(theta) at t/T = 0.05 (the bed pressure 0.3-0.5 of hydrostatic) at both dp = 10 and 5 mm, so the 2D "
    "front accelerates from rest over ~sqrt(H/g) = 0.2 T while the long-wave front leaves at 2 U at once, "
    "and the still wedge moves before the shallow-water rarefaction reaches it. 16 % at the CI's 5 mm; the "
    "CI also asserts its order >= 0.3 from 10 mm")

SPH_LATE_L1_TOLERANCE = 0.22


OPENFOAM_PHYSICS = ("rho", "slope_percent", "gate_depth", "sph_viscosity")
"""The parameters a stored interFoam run must share with a run to be its reference."""


def _openfoam_metrics(params, result, scales, times, compare_profiles):
    """SPH's profiles against the stored interFoam run (SPH's error as a 2D model) and interFoam's
    against Ancey et al. (the 2D collapse's own departure from the long-wave solution)."""
    if not ensure_openfoam_references(result, "ideal-dambreak-slope", params, OPENFOAM_PHYSICS, params.t_end,
                                      "_vs_openfoam_max_l1_h"):
        return
    thick = [t for t in times if t <= 1.0]
    cell = result.derived[f"{OPENFOAM_REF}_cell_m"]
    for label in result.labels("sph"):
        errors = [profile_l1_against(result, label, OPENFOAM_REF, t * scales.time) for t in thick]
        result.derived[f"{label}_vs_openfoam_l1_by_dimensionless_time"] = dict(zip(thick, errors))
        result.add_metric(Metric(
            f"{label}_vs_openfoam_max_l1_h", worst(errors), sph_vs_openfoam_tolerance(params), "-",
            f"max over the Ancey times t/T in {thick} of the relative L1 of the SPH column thickness vs "
            f"interFoam's ({1e3 * cell:g} mm cells, stored)",
            SPH_VS_OPENFOAM_JUSTIFICATION, bound="regression"), model=label)
    reference = compare_profiles(OPENFOAM_REF)
    reference_vs_ancey = worst(reference[t] for t in thick)
    values = {m.name: m.value for m in result.metrics}
    for label in result.labels("sph"):
        three_way_note(result, f"{label} profiles over t/T <= 1", {
            (label, "Ancey"): values.get(f"{label}_max_l1_h", math.nan),
            (label, "interFoam"): values[f"{label}_vs_openfoam_max_l1_h"],
            ("interFoam", "Ancey"): reference_vs_ancey})
    result.add_metric(Metric(
        f"{OPENFOAM_REF}_max_l1_h", reference_vs_ancey, SPH_MAX_L1_TOLERANCE, "-",
        f"max over the Ancey times t/T in {thick} of the relative L1 of interFoam's depth vs Ancey et al.: "
        "the 2D collapse's own departure from the long-wave solution",
        "a 2D solution of the flow must stay within the model difference the SPH tolerance allows"),
        model=OPENFOAM_REF)
    if result.has("profiles", OPENFOAM_REF_COARSE):
        change = [profile_l1_against(result, OPENFOAM_REF_COARSE, OPENFOAM_REF, t * scales.time) for t in thick]
        result.add_metric(Metric(
            f"{OPENFOAM_REF}_mesh_change_max_l1_h", worst(change), sph_vs_openfoam_tolerance(params), "-",
            f"max over t/T in {thick} of the relative L1 change of interFoam's depth from "
            f"{1e3 * result.derived[f'{OPENFOAM_REF_COARSE}_cell_m']:g} to {1e3 * cell:g} mm cells "
            "(informational: the reference's own mesh error)", "the reference's own mesh convergence",
            asserted=False), model=OPENFOAM_REF)


def sph_vs_openfoam_tolerance(params) -> float:
    """SPH against interFoam: 8.5 % at dp <= 5 mm (measured 6.7 % and a quarter), first order coarser."""
    return 0.085 * max(1.0, params.dp / 0.005)


SPH_VS_OPENFOAM_JUSTIFICATION = (
    "two 2D models of the same flow, so SPH's own error: measured 13.1 / 6.7 % at dp = 10 / 5 mm against "
    "the 5 mm interFoam run (largest at t/T = 1; order 0.97, asserted beside; 2026-12-24), while both are "
    "12-14 % from Ancey's long-wave solution: 8.5 % at dp <= 5 mm, scaled with dp coarser")


def _threshold_position(profile, threshold):
    """Downstream-most x where the dimensionless profile h reaches ``threshold`` (linear)."""
    above = np.nonzero(profile.h >= threshold)[0]
    k = above[-1]
    if k == profile.h.size - 1:
        return float(profile.x[k])
    x0, x1, h0, h1 = profile.x[k], profile.x[k + 1], profile.h[k], profile.h[k + 1]
    return float(x0 + (h0 - threshold) / (h0 - h1) * (x1 - x0))


def _run_sph(params, reservoir, scales, times, result, progress):
    from analytic import newtonian

    sph, fluid, walls = build_sph_flume(
        reservoir, dp=params.dp, flume_length=params.flume_length, rho=params.rho,
        law=newtonian(params.sph_viscosity), B=10.0, mach=params.mach, cfl=0.5, momentum="eq12",
        boundary_stiffness=GRAVITY * params.gate_depth,
        u_ref=scales.velocity * (2.0 + params.t_end / scales.time), viscous=params.viscous,
        numerics=params.sph)
    result.derived["sph_fluid_particles"] = int(fluid.shape[0])
    sim, _, _ = damped_start(sph, fluid, walls, params.relax_steps)
    profile_times = [t * scales.time for t in times]
    front_times = np.linspace(0.0, params.t_end, 41).tolist()
    samples = run_release("sph", sim, params.t_end, sorted(set(profile_times + front_times)),
                          Sampling(params.dp, front=True, profile_times=tuple(profile_times)),
                          progress=progress)
    add_sph_samples(result, "sph", samples)
    result.derived["sph_steps"] = int(sim.step_count)


def spec(params: IdealDamBreakParameters) -> str:
    reservoir, scales, profiles, times = _references(params)
    return f"""\
## What to simulate

* Geometry: a frictionless bed at slope {params.slope_percent:g} % (theta = {reservoir.theta:.6g} rad),
  bed-aligned frame x along the bed (downstream positive), y normal to it; gravity
  (g sin(theta), -g cos(theta)), g = {GRAVITY:g} m/s^2. The gate is normal to the bed at x = 0, a wall
  closes the reservoir upstream, the flume runs {params.flume_length:g} m downstream (open end).
* Reservoir: the wedge behind the gate under a horizontal free surface {params.gate_depth:g} m above
  the gate's bed point: vertices (-L, 0), (0, 0), (0, H) with L = {reservoir.length:.6g} m along the bed
  and H = L tan(theta) = {reservoir.normal_depth:.6g} m bed-normal at the gate (h = H (1 + x/L)
  on -L <= x <= 0, Ancey et al. 2008's initial state), at rest; the gate disappears at t = 0.
* Material: water, rho = {params.rho:g} kg/m^3 (ours: {params.sph_viscosity:g} Pa s, the frictionless limit).
* Run to t_end = {params.t_end:g} s; Ancey's time scale T = sqrt(L / (g sin(theta))) = {scales.time:.6g} s.

## What to write

* `profiles.csv`: h(x) at the Ancey times t = {", ".join(f"{t * scales.time:.6g}" for t in times)} s
  (t/T = {", ".join(f"{t:g}" for t in times)}).
* `front.csv`: x_front(t) from 0 to at least t = {times[-1] * scales.time:.6g} s (linearly
  interpolated there). Sph-like: the edge of the layer one particle thick; sw1d-like: the
  downstream face of the last cell deeper than front_threshold = {params.front_threshold:g} m.

## How it is scored (MODEL = your model name)

Each profile is compared in Ancey's dimensionless variables (x / L, h / H): relative L1
error, integrated on his 41 points per time plus {REFINED_POINTS} equally spaced ones (his
profile linearly interpolated between his points, yours between yours, 0 outside it).

`--as sph` (particle spacing dp = {params.dp:g} m):
* `MODEL_max_l1_h`: max of the L1 errors over t/T <= 1; must be <= {SPH_MAX_L1_TOLERANCE:g}.
* `MODEL_l1_h_tNT` at each later t/T = N: must be <= {SPH_LATE_L1_TOLERANCE:g} ({"asserted" if params.dp <= 0.005 + 1e-12
  else "informational at dp > 5 mm"}).
* `MODEL_front` = |x_front - x_dp| / x_dp at the last Ancey time, x_dp where Ancey's h = dp; <= 0.2.
* `MODEL_vs_openfoam_max_l1_h`: the same L1 over t/T <= 1 against the stored interFoam run (a 2D
  Navier-Stokes reference shipped with the package, where one was run at these physical
  parameters) instead of Ancey's profiles; must be <= {sph_vs_openfoam_tolerance(params):g}. The
  reference's own: `MODEL_max_l1_h` for MODEL = openfoam-ref (<= {SPH_MAX_L1_TOLERANCE:g}) and
  `MODEL_mesh_change_max_l1_h` (informational).

`--as sw1d` (cell size dx = dp / sw1d_refinement):
* `MODEL_max_l1_h`: max over all the Ancey times <= t_end; must be <= {SW1D_MAX_L1_TOLERANCE:g}.
* `MODEL_front` = |x_front - x_thr| / x_thr, x_thr where Ancey's h = front_threshold; must be <= 0.02.
"""


def scales(params: IdealDamBreakParameters) -> dict:
    reservoir, ancey, _, _ = _references(params)
    return dict(length=reservoir.length + params.flume_length, depth=reservoir.normal_depth,
                speed=ancey.velocity * (2.0 + params.t_end / ancey.time), t_max=params.t_end)


CASE = Case(
    name="ideal-dambreak-slope",
    title="frictionless dam break of a wedge on a 21 % slope vs Ancey et al. (2008)",
    parameters=IdealDamBreakParameters(),
    models=("analytic", "sw1d", "sph"),
    simulate=simulate,
    score=score,
    ci_overrides=(),
    convergence=(ConvergenceCheck(
        coarse=(("dp=0.01",),), refinement=2.0, metrics=("sph_l1_h_t2T", "sph_max_l1_h"), min_order=0.3,
        justification="measured (delta = 0.1) from dp = 10 to 5 mm: at t/T = 2 32.4 -> 19.3 % (order 0.75; "
                      "13.1 % at 2.5 mm), max over t/T <= 1 18.3 -> 13.7 % (0.42; 12.4 % at 2.5 mm, towards "
                      "a model difference of ~12 %)"),
                 ConvergenceCheck(
        coarse=(("dp=0.01",),), refinement=2.0, metrics=("sph_vs_openfoam_max_l1_h",), min_order=0.7,
        justification="against the stored 5 mm interFoam run, the same 2D flow: 13.1 -> 6.7 % from dp = 10 to "
                      "5 mm (order 0.97): SPH's own error falls at first order")),
    tables=("profiles", "front"),
    roles=("sph", "sw1d"),
    spec=spec,
    scales=scales,
)


def run(params: IdealDamBreakParameters, models, progress=False) -> CaseResult:
    """``CASE.run``: simulate the models, then score their tables."""
    return CASE.run(params, models, progress=progress)
