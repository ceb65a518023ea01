"""``ritter``: frictionless dam break on a dry horizontal bed (Ritter 1892).

A rectangular reservoir of depth ``gate_depth`` = h0 and length ``reservoir_length`` = L
(x in [-L, 0], gate at x = 0) is released onto a dry bed. Until the rarefaction
reflected from the back wall comes back (t < L / sqrt(g h0) at the gate: the head of
the rarefaction reaches the wall at L/sqrt(g h0)), the exact solution is Ritter's::

    h = (2 sqrt(g h0) - x/t)^2 / (9 g)    for -sqrt(g h0) t <= x <= 2 sqrt(g h0) t

(``analytic.ritter_depth``), with the front at ``2 sqrt(g h0) t``.

Models and what is compared
---------------------------
* ``sw1d`` (no friction) at cell size dx = dp / sw1d_refinement and at 2 dx: relative L1
  error of h at ``t_end`` over the whole wet range, the observed order between the two,
  and the front position (depth threshold ``front_threshold``) against 2 sqrt(g h0) t.
  The exact profile is continuous but has kinks at both ends and a dry front where
  h ~ (x_f - x)^2, so first and second-order schemes alike converge at about first
  order in L1; the front lags the exact one by a few cells (threshold and numerical
  diffusion of the tip).
* ``sph`` (inviscid limit: water-like Newtonian viscosity, no artificial viscosity):
  relative L1 error of the column thickness against Ritter over the body of the wave
  (x <= ``sph_compare_front_fraction`` * exact front), since the SPH layer cannot be
  thinner than one particle and its tip is resolved only to a few dp.
"""
import math
from dataclasses import dataclass

import numpy as np

from ..compare import Metric, front_position, observed_order, relative_l1_error
from ..parameters import ParameterSet, ViscousParameters, parameter
from ..runtime import run_sph
from .base import Case, CaseResult
from .common import GRAVITY, add_sw1d_run, caption, timed

__all__ = ["RitterParameters", "CASE", "run"]


@dataclass(frozen=True)
class RitterParameters(ParameterSet):
    rho: float = parameter(1000.0, unit="kg/m3", minimum=1.0, maximum=1e5, doc="density")
    gate_depth: float = parameter(0.1, unit="m", minimum=0.0, maximum=100.0,
                                  exclusive_minimum=True, doc="reservoir depth h0 at the gate")
    reservoir_length: float = parameter(1.0, unit="m", minimum=0.0, maximum=1e4,
                                        exclusive_minimum=True, doc="reservoir length L (x in [-L, 0])")
    flume_length: float = parameter(1.5, unit="m", minimum=0.0, maximum=1e4,
                                    exclusive_minimum=True, doc="dry bed downstream of the gate")
    t_end: float = parameter(0.4, unit="s", minimum=0.0, maximum=1e4, exclusive_minimum=True,
                             doc="end time (before the back-wall reflection)")
    output_times: tuple[float, ...] = parameter((0.1, 0.2, 0.4), unit="s", minimum=0.0,
                                                exclusive_minimum=True, doc="profile times (those after t_end are dropped)")
    gauges: tuple[float, ...] = parameter((0.2, 0.5), unit="m", minimum=0.0,
                                          doc="gauge stations downstream of the gate")
    dp: float = parameter(0.005, unit="m", minimum=0.0, maximum=1.0, exclusive_minimum=True,
                          doc="resolution: SPH particle spacing")
    sw1d_refinement: int = parameter(2, unit="-", minimum=1, maximum=64,
                                     doc="sw1d cells per dp (dx = dp / sw1d_refinement)")
    sw1d_scheme: str = parameter("muscl", unit="-", choices=("first", "muscl"),
                                 doc="sw1d reconstruction")
    front_threshold: float = parameter(1e-3, unit="m", minimum=0.0, exclusive_minimum=True,
                                       doc="depth that defines the sw1d front")
    sph_viscosity: float = parameter(1e-3, unit="Pa s", minimum=0.0, exclusive_minimum=True,
                                     doc="SPH Newtonian viscosity (inviscid limit: water)")
    sph_compare_front_fraction: float = parameter(0.8, unit="-", minimum=0.1, maximum=1.0,
                                                  doc="SPH profile compared up to this fraction "
                                                      "of the exact front")
    viscous: ViscousParameters = parameter(ViscousParameters(), unit="-",
                                           doc="SPH viscous integration (sph2d.implicit)")

    def check_consistency(self):
        wave_speed = math.sqrt(GRAVITY * self.gate_depth)
        reflection = self.reservoir_length / wave_speed
        if self.t_end >= reflection:
            raise ValueError(f"t_end = {self.t_end:g} s must be below L/sqrt(g h0) = {reflection:.3g} s "
                             "(Ritter holds until the back-wall reflection)")
        front = 2.0 * wave_speed * self.t_end
        if front >= self.flume_length:
            raise ValueError(f"flume_length = {self.flume_length:g} m is shorter than the exact "
                             f"front at t_end ({front:.3g} m)")
        if max(self.gauges) >= self.flume_length:
            raise ValueError(f"gauges {self.gauges} must lie inside the flume "
                             f"(0 <= x < flume_length = {self.flume_length:g} m)")


def _run_sw1d(params, n_cells, progress):
    from sw1d import Grid, ShallowWaterParameters, rectangular_lock, run as run_sw1d

    grid = Grid(-params.reservoir_length, params.flume_length, n_cells)
    model = ShallowWaterParameters(g=GRAVITY, slope=0.0, rho=params.rho, friction=None,
                                   scheme=params.sw1d_scheme, boundary_left="wall",
                                   boundary_right="outflow")
    h0 = rectangular_lock(grid, x_gate=0.0, depth=params.gate_depth)
    return run_sw1d(model, grid, h0, t_end=params.t_end, output_times=_output_times(params),
                    gauges=list(params.gauges), front_threshold=params.front_threshold,
                    progress=progress)


def run(params: RitterParameters, models, progress=False) -> CaseResult:
    from analytic import ritter_depth

    result = CaseResult()
    h0, g = params.gate_depth, GRAVITY
    exact_front = 2.0 * math.sqrt(g * h0) * params.t_end
    result.derived.update(exact_front_at_t_end_m=exact_front,
                          back_wall_reflection_time_s=params.reservoir_length / math.sqrt(g * h0))
    x_exact = np.linspace(-params.reservoir_length, params.flume_length, 1201)

    if "analytic" in models:
        for t in _output_times(params):
            result.table("profiles").extend("analytic", np.full(x_exact.size, t), x_exact,
                                            ritter_depth(x_exact, t, h0=h0, g=g))
        t_front = np.linspace(0.0, params.t_end, 41)
        result.table("front").extend("analytic", t_front, 2.0 * math.sqrt(g * h0) * t_front)

    if "sw1d" in models:
        total = params.reservoir_length + params.flume_length
        n_cells = int(round(total * params.sw1d_refinement / params.dp))
        with timed(result, "sw1d"):
            fine = _run_sw1d(params, n_cells, progress)
            coarse = _run_sw1d(params, n_cells // 2, False)
        add_sw1d_run(result, "sw1d", fine)
        errors = []
        for run_ in (fine, coarse):
            h_end = run_.h[-1]
            errors.append(relative_l1_error(run_.x, h_end, x_exact,
                                            ritter_depth(x_exact, params.t_end, h0=h0, g=g)))
        dx = total / n_cells
        result.derived.update(sw1d_dx_m=dx, sw1d_l1_errors=errors)
        result.add_metric(Metric(
            "sw1d_l1_h_t_end", errors[0], 0.005 * (dx / 0.0025), "-",
            f"relative L1 error of h at t_end = {params.t_end:g} s, dx = {1e3 * dx:.3g} mm",
            "L1 error ~ C dx / L at first order (kinks, dry front); MUSCL/HLL measured "
            "C = 0.9 (0.23 % at dx = 2.5 mm, L = 1 m, h0 = 0.1 m); the tolerance is 2x that, "
            "scaled linearly with dx (the order metric below guards the rate)"))
        order = observed_order([dx, 2 * dx], errors)
        result.add_metric(Metric(
            "sw1d_l1_order", order, 0.7, "-",
            f"observed L1 order between dx = {1e3 * dx:.3g} and {2e3 * dx:.3g} mm",
            "expected about 1 (kinks and the dry front limit both schemes to first order); "
            "0.7 allows for the pre-asymptotic range at these resolutions",
            comparison=">="))
        x_front = front_position(fine.x, fine.h[-1], params.front_threshold)
        exact_at_threshold = _ritter_threshold_position(params.t_end, h0, params.front_threshold)
        front_error = abs(x_front - exact_at_threshold) / exact_front
        result.add_metric(Metric(
            "sw1d_front_t_end", front_error, 0.02 * max(1.0, dx / 0.0025), "-",
            f"|x_front - exact| / exact front at t_end, threshold {1e3 * params.front_threshold:g} mm",
            "compared with the exact position where h = threshold; numerical diffusion of the "
            "tip shifts it by a few cells: measured 0.9 % (3 cells) at dx = 2.5 mm; 2 % "
            "(6 cells, scaled with dx when coarser)"))

    if "sph" in models:
        _run_sph(params, result, x_exact, progress)

    def draw_profiles(path):
        from ..plots import plot_profiles
        plot_profiles(path, result.table("profiles"), caption("ritter", params, models),
                      title=f"Ritter dam break, h0 = {h0:g} m: depth profiles")

    def draw_front(path):
        from ..plots import plot_front
        plot_front(path, result.table("front"), caption("ritter", params, models))

    result.figures.update(profiles=draw_profiles, front=draw_front)
    if "sw1d" in models:
        def draw_convergence(path):
            from ..plots import plot_convergence
            dx = result.derived["sw1d_dx_m"]
            plot_convergence(path, [2 * dx, dx], result.derived["sw1d_l1_errors"][::-1],
                             caption("ritter", params, ["sw1d"]), "sw1d relative L1 error of h at t_end",
                             x_label="sw1d cell size dx [m]")
        result.figures["convergence"] = draw_convergence
    return result


def _output_times(params):
    """The requested output times up to t_end (later ones are dropped), and t_end."""
    return sorted({t for t in params.output_times if t <= params.t_end} | {params.t_end})


def _ritter_threshold_position(t, h0, threshold):
    """Where the exact Ritter depth equals ``threshold`` (just behind the front)."""
    wave_speed = math.sqrt(GRAVITY * h0)
    return t * (2.0 * wave_speed - 3.0 * math.sqrt(GRAVITY * threshold))


def _run_sph(params, result, x_exact, progress):
    """Water lock in a tank (bed + back wall, gate removed after the damped start)."""
    from analytic import newtonian, ritter_depth
    from sph2d import SPHParameters, Simulation, Wall
    from sph2d.cases import lattice_in_box, wall_segment
    from sph2d.gauges import front_position, thickness_profile

    dp, h0, length = params.dp, params.gate_depth, params.reservoir_length
    spacing = dp / 3.0
    fluid = lattice_in_box(-length, 0.0, 0.0, h0, dp)
    walls = [
        Wall("bed", wall_segment((-length - dp / 2, 0.0), (params.flume_length, 0.0), spacing)),
        Wall("back", wall_segment((-length - dp / 2, spacing), (-length - dp / 2, 1.5 * h0), spacing)),
        Wall("gate", wall_segment((dp / 2, spacing), (dp / 2, 1.5 * h0), spacing)),
    ]
    wave_speed = math.sqrt(GRAVITY * h0)
    margin = 10 * dp
    sph = SPHParameters(dp=dp, rho0=params.rho, rheology=newtonian(params.sph_viscosity), B=10.0,
                        u_ref=2.0 * wave_speed, mach=0.1, gravity=(0.0, -GRAVITY), cfl=0.5,
                        boundary_stiffness=GRAVITY * h0, **params.viscous.sph_options(),
                        domain=(-length - margin, params.flume_length + margin, -margin,
                                2 * h0 + margin))
    with timed(result, "sph"):
        sim = Simulation(sph, fluid, walls=walls)
        sim.relax(n_steps=1000)
        sim.remove_wall("gate")
        sim.time = 0.0
        times = _output_times(params)

        def on_output(s):
            x = s.fluid.x
            if any(abs(s.time - t) < 1e-9 for t in times):
                centres, thickness = thickness_profile(x[:, 0], x[:, 1], dp)
                result.table("profiles").extend("sph", np.full(centres.size, s.time), centres, thickness)
            result.table("front").add("sph", s.time, front_position(x[:, 0], x[:, 1], dp))

        run_sph("sph", sim, params.t_end, sorted(set(times) | set(np.linspace(0, params.t_end, 21))),
                on_output, {"profiles": result.table("profiles").rows,
                            "front": result.table("front").rows}, progress=progress)
    result.derived.update(sph_fluid_particles=int(fluid.shape[0]), sph_steps=int(sim.step_count))
    rows = [r for r in result.table("profiles").select(model="sph") if abs(r[1] - params.t_end) < 1e-9]
    x_sph, h_sph = np.array([r[2] for r in rows]), np.array([r[3] for r in rows])
    body = x_exact <= params.sph_compare_front_fraction * 2.0 * wave_speed * params.t_end
    error = relative_l1_error(x_sph, h_sph, x_exact[body],
                              ritter_depth(x_exact[body], params.t_end, h0=h0, g=GRAVITY))
    result.add_metric(Metric(
        "sph_l1_h_body", error, 0.1, "-",
        f"relative L1 of the SPH column thickness vs Ritter at t_end over x <= "
        f"{params.sph_compare_front_fraction:g} x_front, {int(round(h0 / dp))} particles deep",
        "2D SPH vs the shallow-water exact solution: thickness quantised at dp (<= dp/2 per column, "
        "~5 % of the mean depth at h0/dp = 20), non-hydrostatic flow at the gate at early times, "
        "no artificial viscosity: 10 %"))
    front = [r for r in result.table("front").select(model="sph") if abs(r[1] - params.t_end) < 1e-9][0][2]
    exact_at_dp = _ritter_threshold_position(params.t_end, h0, dp)
    result.derived.update(sph_front_m=front, ritter_position_of_depth_dp_m=exact_at_dp)
    result.add_metric(Metric(
        "sph_front", abs(front - exact_at_dp) / exact_at_dp, 0.15, "-",
        "|x_front(SPH) - x(Ritter h = dp)| / x at t_end",
        "SPH front = edge of the continuous layer one particle thick; the exact tip is infinitely "
        "thin and SPH cannot be thinner than dp: compared where Ritter's h = dp; 15 %"))


CASE = Case(
    name="ritter",
    title="frictionless dam break on a dry horizontal bed vs Ritter's exact solution",
    parameters=RitterParameters(),
    models=("analytic", "sw1d", "sph"),
    run=run,
    ci_overrides=("dp=0.01",),
)
