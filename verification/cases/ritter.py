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

Tables: ``profiles`` (at ``output_times``), ``front``, ``gauges`` (sw1d), and
``coarse_profiles``: sw1d's profile at t_end at twice the cell size, which the observed
order reads. An outside code is scored like ``sph`` (``--as sph``, a 2D code) or like
``sw1d`` (``--as sw1d``, a depth-averaged one; its order needs ``coarse_profiles``).
"""
import math
from dataclasses import dataclass

import numpy as np

from ..compare import Metric, front_position, observed_order, relative_l1_error
from ..parameters import ParameterSet, SPHNumerics, ViscousParameters, parameter
from .base import Case, CaseResult, ConvergenceCheck
from .common import GRAVITY, add_sw1d_run, caption, timed
from .flume import RectangularLock, Sampling, add_sph_samples, damped_start, lock_walls, run_release, run_sw1d_flume
from .reference2d import (OPENFOAM_REF, OPENFOAM_REF_COARSE, ensure_openfoam_references, profile_l1_against,
                          three_way_note)

__all__ = ["RitterParameters", "CASE", "run", "simulate", "score"]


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
    sph: SPHNumerics = parameter(SPHNumerics(density_diffusion=0.1), unit="-",
                                 doc="SPH walls and density diffusion. delta = 0.1 by default (measured, "
                                     "benchmarks/sph_convergence.py: front 0.24 % vs 12.3 % with the paper's "
                                     "eq. 11 alone at dp = 5 mm, body 4.59 vs 4.74 %; "
                                     "sph.density_diffusion=0 gives the paper's)")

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


def _output_times(params):
    """The requested output times up to t_end (later ones are dropped), and t_end."""
    return sorted({t for t in params.output_times if t <= params.t_end} | {params.t_end})


def _sw1d_cells(params):
    total = params.reservoir_length + params.flume_length
    return total, int(round(total * params.sw1d_refinement / params.dp))


# ----------------------------------------------------------------------------- simulate
def simulate(params: RitterParameters, models, progress=False) -> CaseResult:
    from analytic import ritter_depth

    result = CaseResult()
    h0, g = params.gate_depth, GRAVITY
    if "analytic" in models:
        result.add_model("analytic")
        x_exact = _x_exact(params)
        for t in _output_times(params):
            result.table("profiles").extend("analytic", np.full(x_exact.size, t), x_exact,
                                            ritter_depth(x_exact, t, h0=h0, g=g))
        t_front = np.linspace(0.0, params.t_end, 41)
        result.table("front").extend("analytic", t_front, 2.0 * math.sqrt(g * h0) * t_front)
    if "sw1d" in models:
        result.add_model("sw1d", "sw1d", "sw1d")
        _, n_cells = _sw1d_cells(params)
        with timed(result, "sw1d"):
            fine = _run_sw1d(params, n_cells, progress)
            coarse = _run_sw1d(params, n_cells // 2, False)
        add_sw1d_run(result, "sw1d", fine)
        result.table("coarse_profiles").extend("sw1d", np.full(coarse.x.size, float(coarse.times[-1])),
                                               coarse.x, coarse.h[-1])
    if "sph" in models:
        result.add_model("sph", "sph", "sph")
        _run_sph(params, result, progress)
    return result


def _x_exact(params):
    return np.linspace(-params.reservoir_length, params.flume_length, 1201)


def _run_sw1d(params, n_cells, progress):
    from sw1d import Grid

    lock = RectangularLock(params.reservoir_length, params.gate_depth)
    return run_sw1d_flume(lock, grid=Grid(-params.reservoir_length, params.flume_length, n_cells),
                          rho=params.rho, friction_law=None, scheme=params.sw1d_scheme,
                          t_end=params.t_end, output_times=_output_times(params), gauges=params.gauges,
                          front_threshold=params.front_threshold, progress=progress)


def _run_sph(params, result, progress):
    """Water lock in a tank (bed + back wall, gate removed after the damped start)."""
    from analytic import newtonian
    from sph2d import SPHParameters
    from sph2d.cases import lattice_in_box

    dp, h0, length = params.dp, params.gate_depth, params.reservoir_length
    fluid = lattice_in_box(-length, 0.0, 0.0, h0, dp)
    walls = lock_walls(dp, length, h0, params.flume_length, params.sph, back_x=-length - dp / 2, gate_x=dp / 2)
    wave_speed = math.sqrt(GRAVITY * h0)
    margin = 10 * dp
    sph = SPHParameters(dp=dp, rho0=params.rho, rheology=newtonian(params.sph_viscosity), B=10.0,
                        u_ref=2.0 * wave_speed, mach=0.1, gravity=(0.0, -GRAVITY), cfl=0.5,
                        boundary_stiffness=GRAVITY * h0, **params.viscous.sph_options(), **params.sph.sph_options(),
                        domain=(-length - margin, params.flume_length + margin, -margin,
                                2 * h0 + margin))
    times = _output_times(params)
    with timed(result, "sph"):
        sim, _, _ = damped_start(sph, fluid, walls, 1000)
        samples = run_release("sph", sim, params.t_end, sorted(set(times) | set(np.linspace(0, params.t_end, 21))),
                              Sampling(dp, front=True, profile_times=tuple(times)), progress=progress)
    add_sph_samples(result, "sph", samples)
    result.derived.update(sph_fluid_particles=int(fluid.shape[0]), sph_steps=int(sim.step_count))


# ----------------------------------------------------------------------------- score
def score(params: RitterParameters, result: CaseResult) -> CaseResult:
    """The metrics of every sw1d-like and sph-like model of ``result``'s tables."""
    from analytic import ritter_depth

    h0, g = params.gate_depth, GRAVITY
    exact_front = 2.0 * math.sqrt(g * h0) * params.t_end
    result.derived.update(exact_front_at_t_end_m=exact_front,
                          back_wall_reflection_time_s=params.reservoir_length / math.sqrt(g * h0))
    x_exact = _x_exact(params)
    exact_t_end = ritter_depth(x_exact, params.t_end, h0=h0, g=g)
    total, n_cells = _sw1d_cells(params)
    dx = total / n_cells
    for label in result.labels("sw1d"):
        x, h = result.curve_at("profiles", label, params.t_end)
        errors = [relative_l1_error(x, h, x_exact, exact_t_end)]
        if result.has("coarse_profiles", label):
            errors.append(relative_l1_error(*result.curve_at("coarse_profiles", label, params.t_end,
                                                             "coarse profile"), x_exact, exact_t_end))
        result.derived.update({f"{label}_dx_m": dx, f"{label}_l1_errors": errors})
        result.add_metric(Metric(
            f"{label}_l1_h_t_end", errors[0], 0.005 * (dx / 0.0025), "-",
            f"relative L1 error of h at t_end = {params.t_end:g} s, dx = {1e3 * dx:.3g} mm",
            "L1 error ~ C dx / L at first order (kinks, dry front); MUSCL/HLL measured "
            "C = 0.9 (0.23 % at dx = 2.5 mm, L = 1 m, h0 = 0.1 m); the tolerance is 2x that, "
            "scaled linearly with dx (the order metric below guards the rate)", bound="regression"), model=label)
        if len(errors) == 2:
            order = observed_order([dx, 2 * dx], errors)
            result.add_metric(Metric(
                f"{label}_l1_order", order, 0.7, "-",
                f"observed L1 order between dx = {1e3 * dx:.3g} and {2e3 * dx:.3g} mm",
                "expected about 1 (kinks and the dry front limit both schemes to first order); "
                "0.7 allows for the pre-asymptotic range at these resolutions",
                comparison=">="), model=label)
        else:
            result.missing(label, f"{label}_l1_order", "no coarse_profiles.csv rows (the run at 2 dx)", optional=True)
        x_front = front_position(x, h, params.front_threshold)
        exact_at_threshold = _ritter_threshold_position(params.t_end, h0, params.front_threshold)
        front_error = abs(x_front - exact_at_threshold) / exact_front
        result.add_metric(Metric(
            f"{label}_front_t_end", front_error, 0.02 * max(1.0, dx / 0.0025), "-",
            f"|x_front - exact| / exact front at t_end, threshold {1e3 * params.front_threshold:g} mm",
            "compared with the exact position where h = threshold; numerical diffusion of the "
            "tip shifts it by a few cells: measured 0.9 % (3 cells) at dx = 2.5 mm; 2 % "
            "(6 cells, scaled with dx when coarser)", bound="regression"), model=label)
    for label in result.labels("sph"):
        _score_sph(params, result, label, x_exact)
    if result.labels("sph"):
        _openfoam_metrics(params, result, x_exact)
    _figures(params, result)
    return result


OPENFOAM_PHYSICS = ("rho", "gate_depth", "reservoir_length", "sph_viscosity")
"""The parameters a stored interFoam run must share with a run to be its reference."""


def _openfoam_metrics(params, result, x_exact):
    """SPH's body against the stored interFoam run at t_end (SPH's error as a 2D model), and the
    interFoam body against Ritter (the 2D flow's own departure from the long-wave solution)."""
    from analytic import ritter_depth

    if not ensure_openfoam_references(result, "ritter", params, OPENFOAM_PHYSICS, params.t_end,
                                      "_vs_openfoam_l1_h_body"):
        return
    x_body = params.sph_compare_front_fraction * 2.0 * math.sqrt(GRAVITY * params.gate_depth) * params.t_end
    cell = result.derived[f"{OPENFOAM_REF}_cell_m"]
    for label in result.labels("sph"):
        result.add_metric(Metric(
            f"{label}_vs_openfoam_l1_h_body", profile_l1_against(result, label, OPENFOAM_REF, params.t_end, x_body),
            openfoam_body_tolerance(params), "-",
            f"relative L1 of the SPH column thickness vs interFoam's ({1e3 * cell:g} mm cells, stored) at "
            f"t_end over x <= {params.sph_compare_front_fraction:g} x_front",
            "two 2D models of the same flow, so SPH's own error, first order towards interFoam (5.72 / "
            "3.02 / 1.59 / 1.06 % at dp = 20 / 10 / 5 / 2.5 mm, 2026-12-24; the order is asserted "
            "beside): 2 % at dp <= 5 mm, scaled with dp coarser", bound="regression"), model=label)
    if result.matching_time("profiles", OPENFOAM_REF, params.t_end) is None:
        result.missing(OPENFOAM_REF, f"{OPENFOAM_REF}_l1_h_body", f"no stored profile at t_end = {params.t_end:g} s")
        return
    body = x_exact <= x_body
    x_of, h_of = result.curve_at("profiles", OPENFOAM_REF, params.t_end)
    exact = ritter_depth(x_exact[body], params.t_end, h0=params.gate_depth, g=GRAVITY)
    reference_vs_ritter = relative_l1_error(x_of, h_of, x_exact[body], exact)
    values = {m.name: m.value for m in result.metrics}
    for label in result.labels("sph"):
        three_way_note(result, f"{label} body at t_end", {
            (label, "Ritter"): values.get(f"{label}_l1_h_body", math.nan),
            (label, "interFoam"): values[f"{label}_vs_openfoam_l1_h_body"],
            ("interFoam", "Ritter"): reference_vs_ritter})
    result.add_metric(Metric(
        f"{OPENFOAM_REF}_l1_h_body", reference_vs_ritter, 0.05, "-",
        "relative L1 of interFoam's depth vs Ritter at t_end over the same body: the 2D flow's own "
        "departure from the long-wave solution",
        "SPH's limit against Ritter is 3.0-3.7 % (Richardson), which this measures independently; "
        "within the SPH tolerance of 5 %"), model=OPENFOAM_REF)
    if result.matching_time("profiles", OPENFOAM_REF_COARSE, params.t_end) is not None:
        result.add_metric(Metric(
            f"{OPENFOAM_REF}_mesh_change_l1_h_body",
            profile_l1_against(result, OPENFOAM_REF_COARSE, OPENFOAM_REF, params.t_end, x_body), 0.05, "-",
            f"relative L1 change of interFoam's body from {1e3 * result.derived[f'{OPENFOAM_REF_COARSE}_cell_m']:g} "
            f"to {1e3 * cell:g} mm cells (informational: the reference's own mesh error)",
            "the reference's own mesh convergence", asserted=False), model=OPENFOAM_REF)


def openfoam_body_tolerance(params) -> float:
    """SPH's body against interFoam: 2 % at dp <= 5 mm (measured 1.59 %), first order coarser."""
    return 0.02 * max(1.0, params.dp / 0.005)


def _ritter_threshold_position(t, h0, threshold):
    """Where the exact Ritter depth equals ``threshold`` (just behind the front)."""
    wave_speed = math.sqrt(GRAVITY * h0)
    return t * (2.0 * wave_speed - 3.0 * math.sqrt(GRAVITY * threshold))


def _score_sph(params, result, label, x_exact):
    from analytic import ritter_depth

    dp, h0 = params.dp, params.gate_depth
    wave_speed = math.sqrt(GRAVITY * h0)
    x_sph, h_sph = result.curve_at("profiles", label, params.t_end)
    body = x_exact <= params.sph_compare_front_fraction * 2.0 * wave_speed * params.t_end
    error = relative_l1_error(x_sph, h_sph, x_exact[body],
                              ritter_depth(x_exact[body], params.t_end, h0=h0, g=GRAVITY))
    body_tolerance, front_tolerance = sph_tolerances(params)
    result.add_metric(Metric(
        f"{label}_l1_h_body", error, body_tolerance, "-",
        f"relative L1 of the SPH column thickness vs Ritter at t_end over x <= "
        f"{params.sph_compare_front_fraction:g} x_front, {int(round(h0 / dp))} particles deep",
        "2D SPH vs the shallow-water exact solution. Measured (delta = 0.1) 7.48 / 5.55 / 4.59 / "
        "3.99 % at h0/dp = 5 / 10 / 20 / 40, the paper's eq. 11 4.74 % at 20: first order towards a "
        "limit of 3.0-3.7 % (Richardson over the last / first three). 2.9 % of it is the same at 5 and "
        "2.5 mm, upstream of the gate: SPH 6.3 mm below Ritter at the rarefaction head (a linear-dispersion "
        "smoothing of that kink predicts 5.5 mm) and 7.4 mm above in the upper fan, the 2D flow's own "
        "departure from the long-wave solution (depth-averaged bed-normal acceleration 0.2-0.3 g there at "
        "t <= 0.2 s); downstream of the gate the error still falls with dp. 5 % at dp <= 5 mm (CI), "
        "10 % coarser", bound="regression"), model=label)
    t_match = result.matching_time("front", label, params.t_end)
    if t_match is None:
        result.missing(label, f"{label}_front", f"no front.csv row at t_end = {params.t_end:g} s")
        return
    front = result.rows("front", model=label, t=t_match)[0][2]
    exact_at_dp = _ritter_threshold_position(params.t_end, h0, dp)
    result.derived.update({f"{label}_front_m": front, "ritter_position_of_depth_dp_m": exact_at_dp})
    result.add_metric(Metric(
        f"{label}_front", abs(front - exact_at_dp) / exact_at_dp, front_tolerance, "-",
        "|x_front(SPH) - x(Ritter h = dp)| / x at t_end",
        "SPH front = edge of the continuous layer one particle thick; the exact tip is infinitely "
        "thin and SPH cannot be thinner than dp: compared where Ritter's h = dp. Measured with "
        "delta = 0.1: 31 / 14 / 0.24 / 1.1 % at h0/dp = 5 / 10 / 20 / 40 (the one-particle tip forms "
        "only once the layer is >= 20 particles deep at the gate); the paper's eq. 11: 33 / 12.6 / 12.3 "
        "%. 5 % with delta at dp <= 5 mm, else 15 %", bound="regression"), model=label)


def sph_tolerances(params) -> tuple:
    """(body L1, front) tolerances of the SPH model: 5 % / 5 % with delta-SPH at dp <= 5 mm
    (h0 / dp >= 20, the CI resolution), from the measured convergence in the metrics' reasons;
    10 % / 15 % coarser or with the paper's eq. (11) alone (its front stays 12 % off)."""
    fine = params.dp <= 0.005 + 1e-12
    body = 0.05 if fine else 0.10
    front = 0.05 if fine and params.sph.density_diffusion > 0 else 0.15
    return body, front


def _figures(params, result):
    models = result.models
    h0 = params.gate_depth

    def draw_profiles(path):
        from ..plots import plot_profiles
        plot_profiles(path, result.table("profiles"), caption("ritter", params, models),
                      title=f"Ritter dam break, h0 = {h0:g} m: depth profiles")

    def draw_front(path):
        from ..plots import plot_front
        plot_front(path, result.table("front"), caption("ritter", params, models))

    result.figures.update(profiles=draw_profiles, front=draw_front)
    converging = [label for label in result.labels("sw1d") if len(result.derived[f"{label}_l1_errors"]) == 2]
    if converging:
        def draw_convergence(path):
            from ..plots import plot_convergence
            label = converging[0]
            dx = result.derived[f"{label}_dx_m"]
            plot_convergence(path, [2 * dx, dx], result.derived[f"{label}_l1_errors"][::-1],
                             caption("ritter", params, [label]), f"{label} relative L1 error of h at t_end",
                             x_label="sw1d cell size dx [m]")
        result.figures["convergence"] = draw_convergence


# ----------------------------------------------------------------------------- spec
def spec(params: RitterParameters) -> str:
    h0, L = params.gate_depth, params.reservoir_length
    c = math.sqrt(GRAVITY * h0)
    times = ", ".join(f"{t:g}" for t in _output_times(params))
    total, n_cells = _sw1d_cells(params)
    return f"""\
## What to simulate

* Geometry: a horizontal, frictionless bed; a reservoir x in [-{L:g}, 0] m behind a gate at
  x = 0 (a wall at x = -{L:g} m), a dry bed x in [0, {params.flume_length:g}] m downstream,
  open (outflow) at its end. A 2D code: bed at y = 0, gravity (0, -{GRAVITY:g}) m/s^2.
* Material: water-like, rho = {params.rho:g} kg/m^3 (our SPH: Newtonian, {params.sph_viscosity:g} Pa s,
  the inviscid limit).
* Initial state: depth h0 = {h0:g} m at rest behind the gate, dry downstream; the gate
  disappears at t = 0 (our SPH: a damped start with the gate closed first, so the
  reservoir is hydrostatic at t = 0).
* Run to t_end = {params.t_end:g} s (before the back-wall reflection, L/sqrt(g h0) =
  {L / c:.3g} s).

## What to write

* `profiles.csv`: h(x) at t = {times} s (at least at t_end), x covering the wet region.
  A 2D code: the thickness of its fluid layer per column (ours: `sph2d.gauges.thickness_profile`,
  bins dp wide).
* `front.csv`: the front x_front(t) at least at t_end. Sph-like: the downstream edge of
  the continuous layer one particle thick; sw1d-like: not read (the front is taken from
  the profile, the last x where h > front_threshold = {params.front_threshold:g} m).
* `coarse_profiles.csv` (sw1d-like, optional): the profile at t_end of a second run at
  twice the cell size, for the observed order.
* `gauges.csv` (optional, drawn only): h(t) at x = {", ".join(f"{x:g}" for x in params.gauges)} m.

## How it is scored (MODEL = your model name)

Exact solution (Ritter 1892): h = (2 sqrt(g h0) - x/t)^2 / (9 g) for -sqrt(g h0) t <= x <=
2 sqrt(g h0) t, front 2 sqrt(g h0) t = {2 * c * params.t_end:.4g} m at t_end.

`--as sph` (a 2D code of particle spacing dp = {params.dp:g} m; `--set dp=...` for yours):
* `MODEL_l1_h_body` = int |h - h_exact| dx / int h_exact dx at t_end over x <=
  {params.sph_compare_front_fraction:g} x 2 sqrt(g h0) t_end (the model linearly interpolated
  onto 1201 points from -L to the flume end, 0 outside its range); must be <= {sph_tolerances(params)[0]:g}.
* `MODEL_front` = |x_front(t_end) - x_R| / x_R with x_R = t (2 sqrt(g h0) - 3 sqrt(g dp)),
  where Ritter's depth is dp; must be <= {sph_tolerances(params)[1]:g}.
* `MODEL_vs_openfoam_l1_h_body`: the same L1 over the same body against the stored interFoam
  run (a 2D Navier-Stokes reference shipped with the package, where one was run at these
  physical parameters) instead of Ritter; must be <= {openfoam_body_tolerance(params):g}. The
  reference's own: `MODEL_l1_h_body` for MODEL = openfoam-ref (<= 0.05) and
  `MODEL_mesh_change_l1_h_body` (informational).

`--as sw1d` (a depth-averaged code of cell size dx = (L + flume_length) / round((L +
flume_length) sw1d_refinement / dp) = {1e3 * total / n_cells:.4g} mm; set dp and
sw1d_refinement to yours):
* `MODEL_l1_h_t_end`: the same L1 error over the whole range; must be <= 0.005 dx / 2.5 mm.
* `MODEL_l1_order`: log(e(2 dx) / e(dx)) / log 2 from `coarse_profiles.csv`; must be >= 0.7.
* `MODEL_front_t_end` = |x_f - x_thr| / (2 sqrt(g h0) t_end), x_f the last profile x where
  h > front_threshold and x_thr where Ritter's depth equals it; must be <= 0.02 max(1, dx / 2.5 mm).
"""


def scales(params: RitterParameters) -> dict:
    return dict(length=params.reservoir_length + params.flume_length, depth=params.gate_depth,
                speed=2.0 * math.sqrt(GRAVITY * params.gate_depth), t_max=params.t_end)


CASE = Case(
    name="ritter",
    title="frictionless dam break on a dry horizontal bed vs Ritter's exact solution",
    parameters=RitterParameters(),
    models=("analytic", "sw1d", "sph"),
    simulate=simulate,
    score=score,
    ci_overrides=("dp=0.005",),
    convergence=(ConvergenceCheck(
        coarse=(("dp=0.02",), ("dp=0.01",)), refinement=2.0, metrics=("sph_l1_h_body",),
        min_order=0.5, max_limit=0.05,
        justification="measured (delta = 0.1) 7.48 / 5.55 / 4.59 % at dp = 20 / 10 / 5 mm: order 1.01 "
                      "towards 3.65 % (the 2D flow's departure from Ritter; 3.99 % at 2.5 mm, 2.97 % "
                      "extrapolated from 10 / 5 / 2.5 mm)"),
                 ConvergenceCheck(
        coarse=(("dp=0.02",), ("dp=0.01",)), refinement=2.0, metrics=("sph_vs_openfoam_l1_h_body",),
        min_order=0.7, max_limit=0.01,
        justification="against the stored interFoam run (2.5 mm cells) 5.72 / 3.02 / 1.59 % at dp = 20 / 10 / "
                      "5 mm: order 0.92 towards -0.02 %, the same 2D flow (1.06 % at 2.5 mm; interFoam's own "
                      "mesh change from 5 to 2.5 mm cells 0.36 %)")),
    tables=("profiles", "front", "gauges", "coarse_profiles"),
    roles=("sph", "sw1d"),
    spec=spec,
    scales=scales,
)


def run(params: RitterParameters, models, progress=False) -> CaseResult:
    """``CASE.run``: simulate the models, then score their tables."""
    return CASE.run(params, models, progress=progress)
