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
  t <= t_end (the model interpolated onto the 41 unequally spaced reference points), and
  the front at t_end against 2t + t^2/2 (depth threshold ``front_threshold``).
* ``sph`` "loosely" (issue 5): water (``sph_viscosity``, no artificial viscosity) released
  from behind the gate after the damped start; the frictionless front accelerates to
  U (2 + t/T), so the sound speed is set from the front speed at t_end (Ma = ``mach``
  there, c = 23 m/s by default) rather than from 2 U; SPH column thickness against the same
  profiles and the front. SPH is 2D (no long-wave assumption: near the gate in the first
  instants the flow is not shallow), its layer is quantised at dp, and its front is one
  particle layer: tolerances are loose and stated.
"""
from dataclasses import dataclass

import numpy as np

from ..compare import Metric, relative_l1_error
from ..parameters import ParameterSet, SPHNumerics, ViscousParameters, parameter
from ..runtime import run_sph
from .base import Case, CaseResult
from .common import GRAVITY, add_sw1d_run, caption, timed
from .flume import build_sph_flume, run_sw1d_flume, wedge_reservoir

__all__ = ["IdealDamBreakParameters", "CASE", "run"]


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


def run(params: IdealDamBreakParameters, models, progress=False) -> CaseResult:
    from analytic import ancey_front_position, ancey_scales, load_ancey2008_profiles

    result = CaseResult()
    reservoir = wedge_reservoir(params.slope_percent, params.gate_depth)
    scales = ancey_scales(reservoir.length, reservoir.theta, g=GRAVITY)
    profiles = {t: p for t, p in load_ancey2008_profiles().items() if t * scales.time <= params.t_end + 1e-9}
    times = sorted(profiles)
    result.derived.update(L_m=scales.length, H_m=scales.depth, T_s=scales.time,
                          U_m_s=scales.velocity, compared_dimensionless_times=times)
    if "analytic" in models:
        for t in times:
            p = profiles[t]
            result.table("profiles").extend("analytic", np.full(p.x.size, t * scales.time),
                                            p.x * scales.length, p.h * scales.depth)
        t_front = np.linspace(0.0, params.t_end, 41)
        result.table("front").extend("analytic", t_front,
                                     ancey_front_position(t_front, scales=scales))

    def compare_profiles(model, profile_at):
        errors = {}
        for t in times:
            x, h = profile_at(t)
            errors[t] = relative_l1_error(x / scales.length, h / scales.depth, profiles[t].x, profiles[t].h)
        result.derived[f"{model}_l1_errors_by_dimensionless_time"] = errors
        return errors

    if "sw1d" in models:
        dx = params.dp / params.sw1d_refinement
        with timed(result, "sw1d"):
            sw = run_sw1d_flume(reservoir, dx=dx, flume_length=params.flume_length, rho=params.rho,
                                friction_law=None, friction_method="exact", t_end=params.t_end,
                                output_times=[t * scales.time for t in times] + (
                                    [params.t_end] if times[-1] * scales.time < params.t_end - 1e-9 else []),
                                gauges=(), front_threshold=params.front_threshold, progress=progress)
        add_sw1d_run(result, "sw1d", sw)
        errors = compare_profiles("sw1d", lambda t: (sw.x, sw.h[times.index(t)]))
        worst = max(errors.values())
        result.add_metric(Metric(
            "sw1d_max_l1_h", worst, 0.03, "-",
            f"max over Ancey times t/T in {times} of the relative L1 error of h, dx = {1e3 * dx:g} mm",
            "first-order L1 convergence (kinks at the rarefaction head, dry front h ~ (x_f - x)^2) "
            "as for Ritter, where C dx/L ~ 0.9 dx/L; here L = 0.68 m and the early profiles "
            "are short (front at 0.42 L for t = 0.2 T), so the relative error is largest there; 3 %",
        ))
        t_last = times[-1] * scales.time
        front = float(np.interp(t_last, sw.front_times, sw.front_positions))
        exact = _threshold_position(profiles[times[-1]], params.front_threshold / scales.depth)
        exact *= scales.length
        result.derived.update(sw1d_front_m=front, exact_threshold_front_m=exact,
                              exact_dry_front_m=float(ancey_front_position(t_last, scales=scales)))
        result.add_metric(Metric(
            "sw1d_front", abs(front - exact) / exact, 0.02, "-",
            f"|x_front - x(h = threshold) of Ancey| / x at t = {t_last:.3g} s (t/T = {times[-1]:g})",
            "compared with the exact position where h = front_threshold (the dry front 2t + t^2/2 "
            "lies ahead of it by the thin tip, 3 sqrt(g h_threshold) t in Ritter's terms); numerical "
            "diffusion of the tip moves it by a few cells: 2 %"))
    if "sph" in models:
        with timed(result, "sph"):
            _run_sph(params, reservoir, scales, times, result, progress)
        errors = compare_profiles("sph", lambda t: _sph_profile(result, t * scales.time))
        thick = [t for t in times if t <= 1.0]
        thin = [t for t in times if t > 1.0]
        if thick:
            result.add_metric(Metric(
                "sph_max_l1_h", max(errors[t] for t in thick), 0.25, "-",
                f"max over the Ancey times t/T in {thick} of the relative L1 error of the SPH "
                "column thickness",
                "loose by design (issue 5): water SPH without artificial viscosity; the column "
                "thickness is quantised at dp (error up to dp/2 per column, <= 12 % while the mean "
                "depth is >= 4 dp, i.e. t <= T at dp = 5 mm), and the first instants after the "
                "gate removal are not shallow; 25 %"))
        for t in thin:
            result.add_metric(Metric(
                f"sph_l1_h_t{t:g}T", errors[t], 0.25, "-",
                f"relative L1 error of the SPH column thickness at t/T = {t:g} (informational)",
                "the layer is then only 2-3 particles thick on average: the dp quantisation "
                "alone is ~20 %, so this is not asserted", asserted=False))
        t_last = times[-1] * scales.time
        front_sph = _sph_front(result, t_last)
        exact = scales.length * _threshold_position(profiles[times[-1]], params.dp / scales.depth)
        result.derived.update(sph_front_m=front_sph, exact_front_at_dp_depth_m=exact)
        result.add_metric(Metric(
            "sph_front", abs(front_sph - exact) / exact, 0.2, "-",
            f"|x_front(SPH) - x(h = dp) of Ancey| / x at t = {t_last:.3g} s",
            "SPH front = downstream edge of the continuous layer one particle (dp) thick, compared "
            "with where the exact h = dp; loose (20 %): the tip is only one to two particles thick"))

    text = caption("ideal-dambreak-slope", params, models)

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


def _threshold_position(profile, threshold):
    """Downstream-most x where the dimensionless profile h reaches ``threshold`` (linear)."""
    above = np.nonzero(profile.h >= threshold)[0]
    k = above[-1]
    if k == profile.h.size - 1:
        return float(profile.x[k])
    x0, x1, h0, h1 = profile.x[k], profile.x[k + 1], profile.h[k], profile.h[k + 1]
    return float(x0 + (h0 - threshold) / (h0 - h1) * (x1 - x0))


def _sph_profile(result, t):
    rows = [r for r in result.table("profiles").select(model="sph") if abs(r[1] - t) < 1e-9]
    return np.array([r[2] for r in rows]), np.array([r[3] for r in rows])


def _sph_front(result, t):
    rows = result.table("front").select(model="sph")
    return float(np.interp(t, [r[1] for r in rows], [r[2] for r in rows]))


def _run_sph(params, reservoir, scales, times, result, progress):
    from analytic import newtonian
    from sph2d import Simulation
    from sph2d.gauges import front_position, thickness_profile

    sph, fluid, walls = build_sph_flume(
        reservoir, dp=params.dp, flume_length=params.flume_length, rho=params.rho,
        law=newtonian(params.sph_viscosity), B=10.0, mach=params.mach, cfl=0.5, momentum="eq12",
        boundary_stiffness=GRAVITY * params.gate_depth,
        u_ref=scales.velocity * (2.0 + params.t_end / scales.time), viscous=params.viscous,
        numerics=params.sph)
    sim = Simulation(sph, fluid, walls=walls)
    result.derived["sph_fluid_particles"] = int(fluid.shape[0])
    sim.relax(n_steps=params.relax_steps)
    sim.remove_wall("gate")
    sim.time = 0.0
    profile_times = [t * scales.time for t in times]
    front_times = np.linspace(0.0, params.t_end, 41).tolist()

    def on_output(s):
        x = s.fluid.x
        if any(abs(s.time - t) < 1e-9 for t in profile_times):
            centres, thickness = thickness_profile(x[:, 0], x[:, 1], params.dp)
            result.table("profiles").extend("sph", np.full(centres.size, s.time), centres, thickness)
        result.table("front").add("sph", s.time, front_position(x[:, 0], x[:, 1], params.dp))

    run_sph("sph", sim, params.t_end, sorted(set(profile_times + front_times)), on_output,
            {"profiles": result.table("profiles").rows, "front": result.table("front").rows},
            progress=progress)
    result.derived["sph_steps"] = int(sim.step_count)


CASE = Case(
    name="ideal-dambreak-slope",
    title="frictionless dam break of a wedge on a 21 % slope vs Ancey et al. (2008)",
    parameters=IdealDamBreakParameters(),
    models=("analytic", "sw1d", "sph"),
    run=run,
    ci_overrides=(),
)
