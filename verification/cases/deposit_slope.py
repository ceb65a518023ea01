"""``deposit-slope``: a Herschel-Bulkley mass released on a slope flows until it stops.

A rectangular lock of material A, ``reservoir_length`` long and ``lock_thickness`` thick
(bed-normal), behind a gate at x = 0 on ``slope_percent``, is released and run until it
is at rest. The lock is thin (12 mm, < 2 h_c) so that it stops in a few seconds: a thick
release (e.g. the 14 cm wedge of laigle-a) approaches rest only like t^(-n) (Matson &
Hogg 2007; measured here: a 5 cm wedge still 27 % above h_c after 20 s). Exact
references for the final deposit (``analytic``):

* the arrest depth h_c = tau_c / (rho g sin(theta)) (``analytic.arrest_depth``): a layer
  thicker than h_c flows, so the arrested deposit is nowhere thicker than h_c and the
  long body of a deposit is at h_c;
* the deposit front shape of Coussot, Proust & Ancey (1996)
  (``analytic.deposit_front_profile``), X = -H - ln(1 - H), x upslope from the tip, whose
  length scale is tau_c cos(theta) / (rho g sin^2(theta)) = 31.8 mm for material A.

``sw1d`` (exact HB bed stress, implicit friction that stops but never reverses the flow;
the yield criterion includes the pressure gradient, so its static deposit satisfies the
same balance rho g h (sin(theta) + cos(theta) dh/dx) = tau_c as Coussot's profile):

* at rest at t_end: max |u| below ``rest_speed``;
* max deposit thickness vs h_c;
* the front shape: the tip located where sw1d's h crosses ``front_threshold``, shifted by
  the exact distance from the tip at which Coussot's profile has that depth; then the
  relative L1 difference over ``front_window`` lengths upslope of the tip.

``sph`` (sph2d, the flume of ``laigle-a`` with a rectangular lock: lattice of spacing
``sph_dp`` at rho0, single-line walls at dp/3, eq. (14), implicit viscosity, a damped
start with the gate closed, then the gate removed) runs to ``sph_t_end``.
The regularised law has no rest state: under the yield stress it creeps at a shear
rate of at most gamma* ((tau_c + K gamma*^n)(1 - exp(-B gamma*)) = tau_c; 0.23 1/s for
material A), so a deposit of thickness h is "at rest" when no particle is faster than
gamma* h. Its deposit is measured by the volume thickness
(``sph2d.gauges.volume_thickness_profile``, bins of 3 dp, the volume-front convention,
the same quantity as a shallow-water h), and its body by the median over the bins
between the 90 % and the 10 % volume fronts (tail and tip excluded):

* at rest at ``sph_t_end``: max particle speed below gamma* times the deposit's max
  thickness;
* the body thickness vs h_c, bounded above by h_c + h (h = 1.3 dp, the smoothing
  length): the velocity gradient is a kernel average over ~2h, so a yielded bed layer
  thinner than about h is not resolved (its shear rate is smeared below 1/B and the
  particles there see the plug's viscosity B tau_c): SPH arrests with up to ~h of
  material too much on top of h_c, an error expected of first order in dp (measured on
  ``deposit-slump``: 0.163 h_c at dp = 6 mm, 0.043 h_c at 3 mm);
* informational: the SPH volume front x_5% vs sw1d's at ``sph_t_end``, and the SPH
  front vs Coussot's profile (the volume thickness behind the point where it falls
  through dp/2, as sw1d's with its threshold).

SPH is applicable here but not run by default (``--models analytic,sw1d,sph`` asks for
it; ``report --full`` runs it): the thin deposit needs a fine resolution and the whole
~16 s of the release. The viscous terms are implicit by default (:mod:`sph2d.implicit`):
the explicit limit of eq. (19) is 1.25e-6 s at ``sph_dp`` = 1 mm (B tau_c = 190 Pa s),
~2.6e7 steps to 16 s; implicit, 83,840 steps at the acoustic limit, measured 25 min of
wall on this shared 2-core machine (2,400 particles; at dp = 2 mm to 1 s: 8.2 s against
407 s explicit, deposit body 1.715 vs 1.720 h_c).

Measured, and not yet meeting the bounds (so the SPH metrics fail; CI keeps a coarse run
as a strict xfail, ``verification/test_cases.py``): at dp = 1 mm (h_c = 6.7 dp) after 16 s
the body is 1.40 h_c (bound 1 + h / h_c = 1.19), the deposit still creeps at 1.00 of the
creep bound, its front is 68 % short of sw1d's and 50 % off Coussot's shape; at dp = 2 mm
after 4 s 1.62 h_c, creeping at 1.19x the bound. The excess over h_c falls from 0.62 to
0.40 h_c between 2 and 1 mm (order ~0.6): not the O(h) of an unresolved yielded layer
alone. The suspect is the paper's single-line bed (eq. 18's repulsion keeps the fluid
~1.6 dp above it, where the 5.3 mm yielded layer of this release lives): that is the
subject of the wall-boundary work (Adami et al. 2012 dummy particles), not of the time
integration (implicit and explicit agree at 2 mm). The SPH deposit is verified on
``deposit-slump`` (:mod:`verification.cases.deposit_slump`), a release SPH resolves.
"""
import math
from dataclasses import dataclass

import numpy as np

from ..compare import Metric, relative_l1_error
from ..parameters import MATERIAL_A, ParameterSet, RheologyParameters, SPHNumerics, ViscousParameters, parameter
from ..runtime import LOGGER, run_sph
from .base import Case, CaseResult, front_table
from .common import GRAVITY, add_sw1d_run, caption, timed
from .flume import damped_start, lock_walls

__all__ = ["DepositParameters", "CASE", "run", "creep_shear_rate", "deposit_body"]


@dataclass(frozen=True)
class DepositParameters(ParameterSet):
    rho: float = parameter(1410.0, unit="kg/m3", minimum=1.0, maximum=1e5, doc="density")
    rheology: RheologyParameters = parameter(MATERIAL_A, unit="-", doc="material A")
    slope_percent: float = parameter(21.0, unit="%", minimum=0.0, maximum=100.0,
                                     exclusive_minimum=True, doc="slope, tan(theta) * 100")
    lock_thickness: float = parameter(0.012, unit="m", minimum=0.0, maximum=10.0,
                                      exclusive_minimum=True, doc="bed-normal thickness of the lock")
    reservoir_length: float = parameter(0.2, unit="m", minimum=0.0, maximum=100.0,
                                        exclusive_minimum=True, doc="lock length behind the gate")
    flume_length: float = parameter(1.0, unit="m", minimum=0.0, maximum=1e3, exclusive_minimum=True,
                                    doc="flume length downstream of the gate")
    t_end: float = parameter(16.0, unit="s", minimum=0.0, maximum=1e4, exclusive_minimum=True,
                             doc="end time (the deposit must be at rest by then)")
    dp: float = parameter(0.002, unit="m", minimum=0.0, maximum=0.1, exclusive_minimum=True,
                          doc="resolution: sw1d cell size x sw1d_refinement")
    sw1d_refinement: int = parameter(1, unit="-", minimum=1, maximum=64, doc="sw1d cells per dp")
    sw1d_scheme: str = parameter("first", unit="-", choices=("first", "muscl"),
                                 doc="sw1d reconstruction")
    front_threshold: float = parameter(1e-4, unit="m", minimum=0.0, exclusive_minimum=True,
                                       doc="depth that locates the sw1d tip")
    rest_speed: float = parameter(1e-4, unit="m/s", minimum=0.0, exclusive_minimum=True,
                                  doc="max |u| that counts as at rest")
    front_window: float = parameter(3.14, unit="-", minimum=0.5, maximum=20.0,
                                    doc="compared front length in units of the Coussot length scale")
    quasi_static: bool = parameter(True, unit="-",
                                   doc="the release arrests quasi-statically: assert sw1d's front vs "
                                       "Coussot and its median vs h_c (false: inertial release, "
                                       "informational)")
    sph_dp: float = parameter(0.001, unit="m", minimum=0.0, maximum=0.1, exclusive_minimum=True,
                              doc="SPH particle spacing (lock_thickness and reservoir_length must be "
                                  "multiples of it)")
    sph_t_end: float = parameter(16.0, unit="s", minimum=0.0, maximum=1e4, exclusive_minimum=True,
                                 doc="end time of the SPH run (~5,200 implicit steps per simulated s at 1 mm)")
    relax_steps: int = parameter(1000, unit="-", minimum=0, maximum=10**6,
                                 doc="SPH damped steps with the gate closed")
    relax_B: float = parameter(1.0, unit="s", minimum=0.0, maximum=1e4,
                               doc="Papanastasiou B of the damped start only (0: the material's; "
                                   "see laigle-a)")
    momentum: str = parameter("eq14", unit="-", choices=("eq12", "eq14"), doc="SPH momentum form")
    mach: float = parameter(0.2, unit="-", minimum=0.0, maximum=1.0, exclusive_minimum=True,
                            doc="SPH Mach number U_ref / c, U_ref = 2 sqrt(g cos(theta) lock_thickness)")
    cfl: float = parameter(0.5, unit="-", minimum=0.0, maximum=1.0, exclusive_minimum=True,
                           doc="CFL number of eq. (19)")
    viscous_dt_factor: float = parameter(0.1, unit="-", minimum=0.0, maximum=1.0,
                                         exclusive_minimum=True, doc="eq. (19)'s viscous limit factor")
    viscous: ViscousParameters = parameter(ViscousParameters(integration="implicit"), unit="-",
                                           doc="SPH viscous integration (sph2d.implicit; explicit: the "
                                               "paper's, ~150x the steps here)")
    sph: SPHNumerics = parameter(SPHNumerics(), unit="-", doc="SPH walls and density diffusion")

    def check_consistency(self):
        for name in ("lock_thickness", "reservoir_length"):
            cells = getattr(self, name) / self.sph_dp
            if abs(cells - round(cells)) > 1e-6 or round(cells) < 2:
                raise ValueError(f"{name} = {getattr(self, name):g} m must be a multiple (>= 2) of "
                                 f"sph_dp = {self.sph_dp:g} m: the SPH lattice fills the lock exactly")


def run(params: DepositParameters, models, progress=False, case_name="deposit-slope") -> CaseResult:
    from analytic import arrest_depth

    result = CaseResult()
    law = params.rheology.law()
    theta = math.atan(params.slope_percent / 100.0)
    h_c = arrest_depth(slope=theta, rho=params.rho, rheology=law, g=GRAVITY)
    scale = law.tau_c * math.cos(theta) / (params.rho * GRAVITY * math.sin(theta) ** 2)
    volume = params.lock_thickness * params.reservoir_length
    result.derived.update(arrest_depth_m=h_c, coussot_length_scale_m=scale, lock_volume_m2=volume,
                          deposit_length_if_all_at_h_c_m=volume / h_c)
    if "sw1d" in models:
        dx = params.dp / params.sw1d_refinement
        with timed(result, "sw1d"):
            sw = _run_sw1d(params, theta, law, dx, progress)
        add_sw1d_run(result, "sw1d", sw)
        h_final, u_final = sw.h[-1], sw.u[-1]
        max_speed = float(np.max(np.abs(u_final)))
        result.add_metric(Metric(
            "sw1d_at_rest", max_speed, params.rest_speed, "m/s", "max |u| at t_end",
            "the friction step stops cells whose driving stress is below tau_c; a deposit that "
            "still moves at t_end is not a deposit"))
        wet = h_final > params.front_threshold
        result.add_metric(Metric(
            "sw1d_max_thickness_over_arrest_depth", float(h_final.max()) / h_c, 1.0, "-",
            "max deposit h / h_c",
            "a static layer thicker than h_c would yield (its driving stress exceeds tau_c), so "
            "no cell of the deposit may exceed h_c"))
        result.add_metric(Metric(
            "sw1d_median_thickness_over_arrest_depth", float(np.median(h_final[wet])) / h_c, 0.85,
            "-", "median deposit h / h_c (wet cells)",
            "the body of the deposit sits near h_c; inertia lets the tail thin below h_c before it "
            "stops (sw1d's own test measured median 0.90 h_c for this release): >= 0.85; "
            "informational for an inertial release (quasi_static = false)",
            comparison=">=", asserted=params.quasi_static))
        x_tip, s, h_model, h_exact = _front_shape(sw.x, h_final, params.front_threshold, params, law,
                                                  theta, scale)
        error = relative_l1_error(s, h_model, s, h_exact)
        result.derived.update(sw1d_tip_m=x_tip, sw1d_front_shape_l1=error)
        result.add_metric(Metric(
            "sw1d_front_shape", error, 0.08, "-",
            f"relative L1 of h over {params.front_window:g} Coussot lengths ({1e3 * params.front_window * scale:.3g} mm) "
            "behind the tip vs Coussot, Proust & Ancey (1996)",
            "same static balance in both (shallow-water yield criterion with the pressure "
            f"gradient); the profile is resolved by {params.front_window * scale / dx:.0f} cells but its "
            "sqrt(x) tip rises over ~3 cells that a cell average cannot follow, and the stopped "
            "state depends on the last time steps at the 2 % level (sw1d's test: 4.7 % at "
            "dx = 2 mm): 8 %; informational for an inertial release (quasi_static = false)",
            asserted=params.quasi_static))
        if "analytic" in models:
            result.table("profiles").extend("analytic", np.full(s.size, params.t_end), x_tip - s, h_exact)
    if "sph" in models:
        with timed(result, "sph"):
            sph_run = _run_sph(params, theta, result, progress)
        _sph_metrics(params, law, theta, h_c, scale, sph_run, result, sw if "sw1d" in models else None)
    text = caption(case_name, params, models)
    if "sph" in models:
        text += f" | SPH dp = {1e3 * params.sph_dp:g} mm, t = {params.sph_t_end:g} s"

    def draw_profiles(path):
        from ..plots import plot_profiles
        plot_profiles(path, result.table("profiles"), text,
                      title=f"deposit on {params.slope_percent:g} %: arrest depth {1e3 * h_c:.2f} mm",
                      x_label="x along the bed from the gate [m]", h_label="bed-normal thickness h [m]")

    result.figures["profiles"] = draw_profiles
    return result


def _run_sw1d(params, theta, law, dx, progress):
    from sw1d import Friction, Grid, ShallowWaterParameters, rectangular_lock, run as run_sw1d

    x_min = -params.reservoir_length - 4 * dx
    n_cells = int(math.ceil((params.flume_length - x_min) / dx))
    grid = Grid(x_min, x_min + n_cells * dx, n_cells)
    model = ShallowWaterParameters(g=GRAVITY, slope=theta, rho=params.rho,
                                   friction=Friction(law, method="exact"), scheme=params.sw1d_scheme,
                                   boundary_left="wall", boundary_right="outflow")
    h0 = rectangular_lock(grid, x_gate=0.0, depth=params.lock_thickness,
                          x_start=-params.reservoir_length)
    times = sorted({t for t in (1.0, 4.0, params.sph_t_end) if t < params.t_end} | {params.t_end})
    return run_sw1d(model, grid, h0, t_end=params.t_end, output_times=times,
                    front_threshold=params.front_threshold, progress=progress)


def creep_shear_rate(law, B: float) -> float:
    """gamma* [1/s]: the regularised law's shear rate at the yield stress, the root of
    (tau_c + K gamma^n)(1 - exp(-B gamma)) = tau_c (eqs. 16-17): below tau_c a
    Papanastasiou material creeps no faster than this."""
    from scipy.optimize import brentq

    def excess(rate):
        return (law.tau_c + law.K * rate ** law.n) * -math.expm1(-B * rate) - law.tau_c

    upper = 1.0 / B
    while excess(upper) < 0.0:
        upper *= 2.0
    return float(brentq(excess, 1e-14 * upper, upper, xtol=1e-14, rtol=1e-12))


def build_sph(params: DepositParameters, theta: float):
    """(SPHParameters, fluid positions, walls) of the lock on the slope, gate closed.

    Bed-aligned frame (``verification.cases.flume``): fluid on a cell-centred lattice of
    spacing ``sph_dp`` filling [-L, 0] x [0, lock_thickness]; single lines of boundary
    particles at dp/3 (the paper's): the bed (y = 0, from x = -L to the flume end), the
    upstream wall (x = -L) and the gate (x = 0), both 1.5 lock thicknesses high. Sound
    speed c = U_ref / mach with U_ref = 2 sqrt(g cos(theta) h_0) (the frictionless front
    speed of the lock, an upper bound for any velocity of the release); K_b = g h_0.
    """
    from sph2d import SPHParameters
    from sph2d.cases import lattice_in_box

    dp, length, depth = params.sph_dp, params.reservoir_length, params.lock_thickness
    fluid = lattice_in_box(-length, 0.0, 0.0, depth, dp)
    walls = lock_walls(dp, length, depth, params.flume_length, params.sph)
    margin = 10 * dp
    sph = SPHParameters(
        dp=dp, rho0=params.rho, rheology=params.rheology.law(), B=params.rheology.B,
        u_ref=2.0 * math.sqrt(GRAVITY * math.cos(theta) * depth), mach=params.mach,
        gravity=(GRAVITY * math.sin(theta), -GRAVITY * math.cos(theta)),
        momentum=params.momentum, cfl=params.cfl, beta=3.0, viscous_dt_factor=params.viscous_dt_factor,
        boundary_stiffness=GRAVITY * depth, **params.viscous.sph_options(), **params.sph.sph_options(),
        domain=(-length - margin, params.flume_length + margin, -margin, 3.0 * depth + margin))
    return sph, fluid, walls


def _run_sph(params, theta, result, progress):
    """Damped start, gate removal, run to sph_t_end; samples every 0.05 s."""
    from sph2d.gauges import volume_front

    sph, fluid, walls = build_sph(params, theta)
    sim, _, _ = damped_start(sph, fluid, walls, params.relax_steps, params.relax_B)
    LOGGER.info("sph: %d particles, dt ~ %.3g s (eq. 19 at rest): ~%.3g steps to %g s",
                fluid.shape[0], sim.dt_next, params.sph_t_end / sim.dt_next, params.sph_t_end)
    sim.remove_wall("gate")
    sim.time = 0.0
    samples = {"t": [], "volume_front": []}
    final = {}

    def on_output(s):
        x, v = s.fluid.x, s.fluid.v
        samples["t"].append(s.time)
        samples["volume_front"].append(volume_front(x[:, 0], sph.dp, volume=s.fluid.mass / params.rho))
        if abs(s.time - params.sph_t_end) < 1e-9:
            final.update(x=x.copy(), volume=s.fluid.mass / params.rho,
                         max_speed=float(np.max(np.hypot(v[:, 0], v[:, 1]))))

    n = max(int(round(params.sph_t_end / 0.05)), 1)
    run_sph("sph", sim, params.sph_t_end, np.linspace(0.0, params.sph_t_end, n + 1).tolist(),
            on_output, {"samples": samples, "final": final}, progress=progress)
    result.derived.update(sph_fluid_particles=int(fluid.shape[0]), sph_steps=int(sim.step_count),
                          sph_smoothing_length_m=sph.h)
    t = np.asarray(samples["t"])
    result.tables.setdefault("volume_front", front_table()).extend(
        "sph", t, np.asarray(samples["volume_front"]))
    return dict(final, dp=sph.dp, h=sph.h)


def deposit_body(centres, thickness, width):
    """Median thickness [m] over the bins between the 90 % and the 10 % volume fronts
    (the deposit without its thin tail and tip), and those two fronts [m]."""
    from sph2d.gauges import downstream_volume_front

    lower, upper = centres - 0.5 * width, centres + 0.5 * width
    volume = thickness * width
    rear = downstream_volume_front(lower, upper, volume, 0.9)
    tip = downstream_volume_front(lower, upper, volume, 0.1)
    body = (centres >= rear) & (centres <= tip)
    return float(np.median(thickness[body])), rear, tip


def _sph_metrics(params, law, theta, h_c, scale, sph_run, result, sw):
    from sph2d.gauges import downstream_volume_front, volume_thickness_profile

    dp, h = sph_run["dp"], sph_run["h"]
    width = 3.0 * dp
    x = sph_run["x"][:, 0]
    # one dry bin past the tip, for the front shape
    centres, thickness = volume_thickness_profile(x, dp, width=width, volume=sph_run["volume"],
                                                  x_max=x.max() + 0.5 * dp + width)
    result.table("profiles").extend("sph", np.full(centres.size, params.sph_t_end), centres, thickness)
    body, rear, tip = deposit_body(centres, thickness, width)
    creep = creep_shear_rate(law, params.rheology.B)
    creep_speed = creep * float(thickness.max())
    result.derived.update(sph_creep_shear_rate_1_s=creep, sph_creep_speed_bound_m_s=creep_speed,
                          sph_max_speed_at_end_m_s=sph_run["max_speed"],
                          sph_body_thickness_m=body, sph_body_from_m=rear, sph_body_to_m=tip,
                          sph_max_thickness_m=float(thickness.max()))
    result.add_metric(Metric(
        "sph_at_rest", sph_run["max_speed"] / creep_speed, 1.0, "-",
        f"max particle speed at sph_t_end = {params.sph_t_end:g} s / (gamma* h_max), "
        f"gamma* = {creep:.3g} 1/s",
        "the regularised law (B finite) has no rest state: below tau_c it creeps at shear rates "
        "<= gamma*, so a deposit h_max thick moves at <= gamma* h_max; a faster particle means "
        "the release is still flowing"))
    result.add_metric(Metric(
        "sph_body_thickness_over_arrest_depth", body / h_c, 1.0 + h / h_c, "-",
        f"median volume thickness of the SPH deposit between its 90 % and 10 % volume fronts / "
        f"h_c, dp = {1e3 * dp:g} mm (h_c = {h_c / dp:.2g} dp)",
        f"a yielded bed layer thinner than ~h = {1e3 * h:.2g} mm (the smoothing length) is not "
        "resolved, so SPH arrests with up to ~h too much on top of h_c (expected first order in "
        "dp, measured 0.163 / 0.043 h_c at dp = 6 / 3 mm on deposit-slump; module doc): 1 + h / h_c"))
    result.add_metric(Metric(
        "sph_body_thickness_over_arrest_depth_from_below", body / h_c, 1.0 - h / h_c, "-",
        "the same median thickness / h_c, bounded from below",
        "not a law (any layer thinner than h_c is static, and an inertial release can thin "
        "below it: sw1d's slump median is 0.78 h_c), but every SPH deposit measured sits at h_c + "
        "O(h) (deposit-slump 1.04-1.24 h_c at dp = 3-6 mm, deposit-slope 1.40-1.62 h_c): a body "
        "more than one smoothing length below h_c would be a change of model, not of resolution",
        comparison=">="))
    x_tip, s, h_model, h_exact = _front_shape(centres, thickness, 0.5 * dp, params, law, theta, scale)
    error = relative_l1_error(s, h_model, s, h_exact)
    result.derived.update(sph_tip_m=x_tip, sph_front_shape_l1=error)
    result.add_metric(Metric(
        "sph_front_shape", error, 0.08, "-",
        f"relative L1 of the SPH volume thickness over {params.front_window:g} Coussot lengths "
        "behind its tip (where it falls through dp/2) vs Coussot, Proust & Ancey (1996) (informational)",
        "sw1d's tolerance; informational: the SPH deposit stands h_c + O(dp) thick (measured on "
        "deposit-slump 0.29 / 0.16 at dp = 6 / 3 mm: first order)", asserted=False))
    if sw is not None:
        k = int(np.argmin(np.abs(np.asarray(sw.times) - params.sph_t_end)))
        sw_front = downstream_volume_front(sw.faces[:-1], sw.faces[1:], sw.h[k] * sw.dx)
        sph_front = downstream_volume_front(x - 0.5 * dp, x + 0.5 * dp, sph_run["volume"])
        result.derived.update(sw1d_volume_front_at_sph_t_end_m=sw_front, sph_volume_front_m=sph_front)
        result.add_metric(Metric(
            "sph_vs_sw1d_volume_front", abs(sph_front - sw_front) / abs(sw_front), 0.15, "-",
            f"|x_5%(SPH) - x_5%(sw1d)| / |x_5%(sw1d)| at t = {float(sw.times[k]):g} s (informational)",
            "laigle-a's SPH vs sw1d tolerance; informational: the models arrest at different "
            "thicknesses (SPH at h_c + O(dp), sw1d below h_c by inertia) and for a given volume "
            "the deposit length goes as 1 / thickness", asserted=False))


def _front_shape(x, h, threshold, params, law, theta, scale):
    """A deposit profile h(x) behind its tip and Coussot's profile on the same upslope
    distances: the tip is where h falls through ``threshold`` [m] (the last wet point must
    have a dry one after it), shifted by the exact distance from Coussot's tip at which
    his profile is ``threshold`` deep."""
    from analytic import deposit_front_profile

    wet = np.nonzero(h > threshold)[0]
    k = wet[-1]
    # where h crosses the threshold between centres k and k+1
    x_cross = x[k] + (h[k] - threshold) / (h[k] - h[k + 1]) * (x[k + 1] - x[k])
    H = params.rho * GRAVITY * threshold * math.sin(theta) / law.tau_c
    tip_offset = scale * (-H - math.log1p(-H))  # exact distance from the tip where h = threshold
    x_tip = x_cross + tip_offset
    s = np.linspace(0.0, params.front_window * scale, 200)
    h_model = np.interp(x_tip - s, x, h)
    h_exact = deposit_front_profile(s, slope=theta, rho=params.rho, rheology=law, g=GRAVITY)
    return x_tip, s, h_model, np.asarray(h_exact)


CASE = Case(
    name="deposit-slope",
    title="HB mass released on a 21 % slope until rest vs arrest depth and Coussot's deposit front",
    parameters=DepositParameters(),
    models=("analytic", "sw1d", "sph"),
    run=run,
    default_models=("analytic", "sw1d"),  # SPH only when asked for (module doc)
    full_models=("analytic", "sw1d", "sph"),
)
