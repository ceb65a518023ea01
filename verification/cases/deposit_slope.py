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
* the body thickness vs h_c, within h_c -+ h (h = 1.3 dp, the smoothing length): the
  velocity gradient is a kernel average over ~2h, so a yielded bed layer thinner than
  about h is not resolved (its shear rate is smeared below 1/B and the particles there see
  the plug's viscosity B tau_c): SPH may arrest with up to ~h of material too much on top
  of h_c (measured on ``deposit-slump`` with the paper's walls and eq. 11: 1.242 / 1.182 /
  1.084 h_c at dp = 6 / 4 / 3 mm); within 5 % of h_c on dummy walls with delta-SPH at
  dp <= 4 mm (deposit-slump's default: 1.124 / 1.036 / 0.983 h_c; :func:`body_bounds`);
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

Measured, and not meeting the bounds (so the SPH metrics fail; CI keeps a coarse run as a
strict xfail, ``verification/test_cases.py``): at dp = 1 mm (h_c = 6.7 dp) after 16 s the
body is 1.41 h_c on the paper's walls (bound 1 + h / h_c = 1.19; ``report --full``), its
front 68 % short of sw1d's and 49 % off Coussot's shape, and 1.29 h_c on dummy walls with
delta-SPH (bound 1.05; its front 58 % short, 1,298 s of wall); at dp = 2 mm after 4 s 1.62 /
1.48 / 1.50 h_c (paper's walls / dummy walls / both with delta-SPH; 2026-12-22). The excess
falls from 0.62 to 0.41 h_c between 2 and 1 mm on the paper's walls (order ~0.6).

The cause is the resolution of the yielded bed layer, which better walls do not cure
(measured 2026-12-22): with n = 1/3 the shear rate goes as the cube of the stress excess, so
half of the plug's speed is made in the bottom 16 % of the yielded layer, 0.84 mm of the
lock's 5.3 mm. A steady 12 mm layer of material A on the 21 % slope (``open-channel-hb``
with this material: dummy walls, the linear mirror, h = 1.3 dp, implicit viscosity; ``python
-m verification run open-channel-hb --models analytic,sph --set rho=1410 --set
rheology.tau_c=19 --set rheology.K=3.5 --set rheology.n=0.3333333333333333 --set
slope_percent=21 --set depth=0.012 --set h_factor=1.3 --set t_end=2 --set
sample_times=0.5,1.0 --set viscous.integration=implicit --set dp=...``) carries 0.27 / 0.59
/ 0.88 / 1.02 of the exact HB discharge at dp = 2 / 1 / 0.5 / 0.25 mm (0.13 / 0.36 / 0.69 at
2 / 1 / 0.5 mm with that case's h = 2 dp; the order from 2 to 1 mm is a CI test,
``test_open_channel_material_a_layer_converges``). So at the release's resolutions the SPH
lock spreads at a quarter to three fifths of its rate and misses the fast early spreading
through which sw1d, carried by inertia, stops below h_c (0.90 h_c at dx = 2 mm). It then
reaches ~1.3-1.4 h_c, where the HB law itself leaves little flow: a 9 mm layer (1.35 h_c)
carries 3.3e-5 m^2/s, 1/36 of the 12 mm layer's (the regularised law 3.7e-5; SPH 0.42 / 0.68
of that at dp = 1 / 0.5 mm). The SPH deposit passes the at-rest check (below the regularised
creep bound) while a uniform HB layer of its thickness would still move (1.41 h_c: 7.6 mm/s
at its surface). Meeting the 5 % target needs dp ~ 0.25 mm: 16x the particles of 1 mm at 4x
the steps, at least 60x its 21 minutes. SPH itself converges towards sw1d: at t = 4 s on
dummy walls with delta-SPH its volume front x_5% is 34 / 47 / 57 mm at dp = 2 / 1 / 0.5 mm
against sw1d's 93 mm (0.64 / 0.50 / 0.39 short; over the three Richardson's order 0.33 and
limit -0.05: sw1d's front within the extrapolation's error; 2,970 s of wall at 0.5 mm). The
SPH deposit is verified on ``deposit-slump`` (:mod:`verification.cases.deposit_slump`), a
release whose yielded layer SPH resolves.

Tables: ``profiles`` (sw1d at its output times; the SPH volume thickness at ``sph_t_end``;
Coussot's profile placed at sw1d's tip as ``analytic``), ``volume_front`` (x_5 % of each
model at its outputs), ``front`` (sw1d, drawn only) and ``diagnostics`` (``max_speed_t_end_m_s``:
each model's largest speed at its end time, which the at-rest metrics read). An outside code
is scored like ``sw1d`` (a depth-averaged code, its final time t_end) or like ``sph`` (a 2D code,
its final time ``sph_t_end``, its spacing ``sph_dp``).
"""
import math
from dataclasses import dataclass

import numpy as np

from ..compare import Metric, relative_l1_error
from ..parameters import MATERIAL_A, ParameterSet, RheologyParameters, SPHNumerics, ViscousParameters, parameter
from ..runtime import LOGGER
from .base import Case, CaseResult
from .common import GRAVITY, add_sw1d_run, caption, timed
from .flume import (RectangularLock, Sampling, add_sph_samples, damped_start, lock_walls, run_release,
                    run_sw1d_flume, sw1d_volume_fronts)

__all__ = ["DepositParameters", "CASE", "run", "simulate", "score", "spec", "scales", "creep_shear_rate",
           "deposit_body", "DEPOSIT_TABLES"]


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


DEPOSIT_TABLES = ("profiles", "volume_front", "front", "diagnostics")


def _material(params):
    from analytic import arrest_depth

    law = params.rheology.law()
    theta = math.atan(params.slope_percent / 100.0)
    h_c = arrest_depth(slope=theta, rho=params.rho, rheology=law, g=GRAVITY)
    scale = law.tau_c * math.cos(theta) / (params.rho * GRAVITY * math.sin(theta) ** 2)
    return law, theta, h_c, scale


# ----------------------------------------------------------------------------- simulate
def simulate(params: DepositParameters, models, progress=False) -> CaseResult:
    result = CaseResult()
    law, theta, _, _ = _material(params)
    if "analytic" in models:
        result.add_model("analytic")     # Coussot's profile is placed at sw1d's tip by score
    if "sw1d" in models:
        result.add_model("sw1d", "sw1d", "sw1d")
        dx = params.dp / params.sw1d_refinement
        with timed(result, "sw1d"):
            sw = _run_sw1d(params, theta, law, dx, progress)
        add_sw1d_run(result, "sw1d", sw)
        result.table("volume_front").extend("sw1d", *sw1d_volume_fronts(sw))
        result.add_diagnostic("sw1d", "max_speed_t_end_m_s", float(np.max(np.abs(sw.u[-1]))))
    if "sph" in models:
        result.add_model("sph", "sph", "sph")
        with timed(result, "sph"):
            _run_sph(params, theta, result, progress)
    return result


def _run_sw1d(params, theta, law, dx, progress):
    lock = RectangularLock(params.reservoir_length, params.lock_thickness, theta, x_start=-params.reservoir_length)
    times = sorted({t for t in (1.0, 4.0, params.sph_t_end) if t < params.t_end} | {params.t_end})
    return run_sw1d_flume(lock, dx=dx, flume_length=params.flume_length, rho=params.rho, friction_law=law,
                          friction_method="exact", scheme=params.sw1d_scheme, t_end=params.t_end,
                          output_times=times, front_threshold=params.front_threshold, progress=progress)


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
    upstream wall (x = -L) and the gate (x = 0), both 1.5 lock thicknesses high
    (:func:`~verification.cases.flume.lock_walls`). Sound speed c = U_ref / mach with
    U_ref = 2 sqrt(g cos(theta) h_0) (the frictionless front speed of the lock, an upper
    bound for any velocity of the release); K_b = g h_0.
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
    """Damped start, gate removal, run to sph_t_end; samples every 0.05 s; the volume
    thickness profile of the final state (bins of 3 dp, one dry bin past the tip)."""
    from sph2d.gauges import DEFAULT_VOLUME_FRACTION, volume_thickness_profile

    sph, fluid, walls = build_sph(params, theta)
    sim, _, _ = damped_start(sph, fluid, walls, params.relax_steps, params.relax_B)
    LOGGER.info("sph: %d particles, dt ~ %.3g s (eq. 19 at rest): ~%.3g steps to %g s",
                fluid.shape[0], sim.dt_next, params.sph_t_end / sim.dt_next, params.sph_t_end)
    n = max(int(round(params.sph_t_end / 0.05)), 1)
    samples = run_release("sph", sim, params.sph_t_end, np.linspace(0.0, params.sph_t_end, n + 1).tolist(),
                          Sampling(sph.dp, params.rho, volume_front=DEFAULT_VOLUME_FRACTION,
                                   final_time=params.sph_t_end), progress=progress)
    result.derived.update(sph_fluid_particles=int(fluid.shape[0]), sph_steps=int(sim.step_count),
                          sph_smoothing_length_m=sph.h)
    add_sph_samples(result, "sph", samples)
    final = samples["final"]
    dp, width = sph.dp, 3.0 * sph.dp
    x = final["x"][:, 0]
    centres, thickness = volume_thickness_profile(x, dp, width=width, volume=final["volume"],
                                                  x_max=x.max() + 0.5 * dp + width)
    result.table("profiles").extend("sph", np.full(centres.size, params.sph_t_end), centres, thickness)
    result.add_diagnostic("sph", "max_speed_t_end_m_s", final["max_speed"])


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


# ----------------------------------------------------------------------------- score
def score(params: DepositParameters, result: CaseResult, case_name="deposit-slope") -> CaseResult:
    law, theta, h_c, scale = _material(params)
    volume = params.lock_thickness * params.reservoir_length
    result.derived.update(arrest_depth_m=h_c, coussot_length_scale_m=scale, lock_volume_m2=volume,
                          deposit_length_if_all_at_h_c_m=volume / h_c)
    dx = params.dp / params.sw1d_refinement
    anchored = False
    for label in result.labels("sw1d"):
        x, h_final = result.curve_at("profiles", label, params.t_end)
        max_speed = result.diagnostic(label, "max_speed_t_end_m_s")
        if max_speed is None:
            result.missing(label, f"{label}_at_rest", "no diagnostics.csv quantity max_speed_t_end_m_s")
        else:
            result.add_metric(Metric(
                f"{label}_at_rest", max_speed, params.rest_speed, "m/s", "max |u| at t_end",
                "the friction step stops cells whose driving stress is below tau_c; a deposit that "
                "still moves at t_end is not a deposit"), model=label)
        wet = h_final > params.front_threshold
        result.add_metric(Metric(
            f"{label}_max_thickness_over_arrest_depth", float(h_final.max()) / h_c, 1.0, "-",
            "max deposit h / h_c",
            "a static layer thicker than h_c would yield (its driving stress exceeds tau_c), so "
            "no cell of the deposit may exceed h_c"), model=label)
        result.add_metric(Metric(
            f"{label}_median_thickness_over_arrest_depth", float(np.median(h_final[wet])) / h_c, 0.85,
            "-", "median deposit h / h_c (wet cells)",
            "the body of the deposit sits near h_c; inertia lets the tail thin below h_c before it "
            "stops (sw1d's own test measured median 0.90 h_c for this release): >= 0.85; "
            "informational for an inertial release (quasi_static = false)",
            comparison=">=", asserted=params.quasi_static, bound="regression"), model=label)
        x_tip, s, h_model, h_exact = _front_shape(x, h_final, params.front_threshold, params, law,
                                                  theta, scale)
        error = relative_l1_error(s, h_model, s, h_exact)
        result.derived.update({f"{label}_tip_m": x_tip, f"{label}_front_shape_l1": error})
        result.add_metric(Metric(
            f"{label}_front_shape", error, 0.08, "-",
            f"relative L1 of h over {params.front_window:g} Coussot lengths ({1e3 * params.front_window * scale:.3g} mm) "
            "behind the tip vs Coussot, Proust & Ancey (1996)",
            "same static balance in both (shallow-water yield criterion with the pressure "
            f"gradient); the profile is resolved by {params.front_window * scale / dx:.0f} cells but its "
            "sqrt(x) tip rises over ~3 cells that a cell average cannot follow, and the stopped "
            "state depends on the last time steps at the 2 % level (sw1d's test: 4.7 % at "
            "dx = 2 mm): 8 %; informational for an inertial release (quasi_static = false)",
            asserted=params.quasi_static), model=label)
        if "analytic" in result.models and not anchored:
            # Coussot's profile drawn at this model's tip, after its rows (profiles.csv order)
            rows = [("analytic", t, xx, hh) for t, xx, hh in zip(np.full(s.size, params.t_end), x_tip - s, h_exact)]
            table = result.table("profiles")
            last = max(k for k, row in enumerate(table.rows) if row[0] == label)
            table.rows[last + 1:last + 1] = rows
            anchored = True
    references = result.labels("sw1d")
    for label in result.labels("sph"):
        _sph_metrics(params, law, theta, h_c, scale, result, label, references[0] if references else None)
    text = caption(case_name, params, result.models)
    if result.labels("sph"):
        text += f" | SPH dp = {1e3 * params.sph_dp:g} mm, t = {params.sph_t_end:g} s"

    def draw_profiles(path):
        from ..plots import plot_profiles
        plot_profiles(path, result.table("profiles"), text,
                      title=f"deposit on {params.slope_percent:g} %: arrest depth {1e3 * h_c:.2f} mm",
                      x_label="x along the bed from the gate [m]", h_label="bed-normal thickness h [m]")

    result.figures["profiles"] = draw_profiles
    return result


def body_bounds(params, h, h_c) -> tuple:
    """(lower, upper, justification) of the SPH deposit body / h_c.

    Within 5 % of h_c on dummy walls with delta-SPH at dp <= 4 mm (issue 15's target, met
    there: measured on deposit-slump 1.124 / 1.036 / 0.983 h_c at dp = 6 / 4 / 3 mm); otherwise
    within one smoothing length h of h_c, the resolution of the yielded bed layer."""
    if params.sph.wall_model == "dummy" and params.sph.density_diffusion > 0 and params.sph_dp <= 0.004 + 1e-12:
        return 0.95, 1.05, (
            "dummy walls with delta-SPH at dp <= 4 mm: measured on deposit-slump 1.124 / 1.036 / 0.983 h_c "
            "at dp = 6 / 4 / 3 mm (1.104 / 1.009 / 0.972 before sph2d's wall-moment floor; before it too, "
            "the paper's walls and eq. 11: 1.242 / 1.182 / 1.084; dummy walls alone 1.167 / 1.058 / "
            "1.070): within 5 % of h_c, issue 15's target. Below h_c is not "
            "excluded by the physics (an inertial release can thin below it before it stops: sw1d "
            "0.78 h_c), but every SPH deposit measured sits within a smoothing length of it")
    return 1.0 - h / h_c, 1.0 + h / h_c, (
        f"within one smoothing length h = {1e3 * h:.2g} mm of h_c: a yielded bed layer thinner than ~h "
        "is not resolved, so SPH may arrest up to ~h off h_c (measured on deposit-slump with the "
        "paper's walls 1.242 / 1.182 / 1.084 h_c at dp = 6 / 4 / 3 mm, deposit-slope 1.40-1.62 h_c; "
        "module doc); 5 % on dummy walls with delta-SPH at dp <= 4 mm: 1 -+ h / h_c here")


def _smoothing_length(params, theta):
    """sph2d's smoothing length h of the case's SPH set-up [m] (h_factor x sph_dp)."""
    return build_sph(params, theta)[0].h


def _sph_metrics(params, law, theta, h_c, scale, result, label, reference):
    dp = params.sph_dp
    h = _smoothing_length(params, theta)
    width = 3.0 * dp
    centres, thickness = result.curve_at("profiles", label, params.sph_t_end, "volume thickness profile")
    body, rear, tip = deposit_body(centres, thickness, width)
    creep = creep_shear_rate(law, params.rheology.B)
    creep_speed = creep * float(thickness.max())
    max_speed = result.diagnostic(label, "max_speed_t_end_m_s")
    result.derived.update({f"{label}_creep_shear_rate_1_s": creep, f"{label}_creep_speed_bound_m_s": creep_speed,
                           f"{label}_max_speed_at_end_m_s": max_speed,
                           f"{label}_body_thickness_m": body, f"{label}_body_from_m": rear,
                           f"{label}_body_to_m": tip, f"{label}_max_thickness_m": float(thickness.max())})
    if max_speed is None:
        result.missing(label, f"{label}_at_rest", "no diagnostics.csv quantity max_speed_t_end_m_s")
    else:
        result.add_metric(Metric(
            f"{label}_at_rest", max_speed / creep_speed, 1.0, "-",
            f"max particle speed at sph_t_end = {params.sph_t_end:g} s / (gamma* h_max), "
            f"gamma* = {creep:.3g} 1/s",
            "the regularised law (B finite) has no rest state: below tau_c it creeps at shear rates "
            "<= gamma*, so a deposit h_max thick moves at <= gamma* h_max; a faster particle means "
            "the release is still flowing"), model=label)
    lower, upper, why = body_bounds(params, h, h_c)
    result.add_metric(Metric(
        f"{label}_body_thickness_over_arrest_depth", body / h_c, upper, "-",
        f"median volume thickness of the SPH deposit between its 90 % and 10 % volume fronts / "
        f"h_c, dp = {1e3 * dp:g} mm (h_c = {h_c / dp:.2g} dp)", why), model=label)
    result.add_metric(Metric(
        f"{label}_body_thickness_over_arrest_depth_from_below", body / h_c, lower, "-",
        "the same median thickness / h_c, bounded from below", why, comparison=">="), model=label)
    x_tip, s, h_model, h_exact = _front_shape(centres, thickness, 0.5 * dp, params, law, theta, scale)
    error = relative_l1_error(s, h_model, s, h_exact)
    result.derived.update({f"{label}_tip_m": x_tip, f"{label}_front_shape_l1": error})
    result.add_metric(Metric(
        f"{label}_front_shape", error, 0.08, "-",
        f"relative L1 of the SPH volume thickness over {params.front_window:g} Coussot lengths "
        "behind its tip (where it falls through dp/2) vs Coussot, Proust & Ancey (1996) (informational)",
        "sw1d's tolerance; informational: measured on deposit-slump 0.24 / 0.17 / 0.12 at dp = 6 / 4 "
        "/ 3 mm on dummy walls with delta-SPH (order 0.97; the CI asserts it from 6 to 4 mm), 0.43 / "
        "0.30 / 0.22 on the paper's walls: first order, but Coussot's quasi-static profile is not "
        "that of an inertial release (sw1d 0.14)", asserted=False), model=label)
    if reference is None:
        return
    t_sw, x_sw = result.series("volume_front", reference, "t", "x_front")
    t_sph, x_sph = result.series("volume_front", label, "t", "x_front")
    match = result.matching_time("volume_front", label, params.sph_t_end)
    if t_sw.size == 0 or match is None:
        result.missing(label, f"{label}_vs_sw1d_volume_front", "no volume_front.csv row at sph_t_end", optional=True)
        return
    k = int(np.argmin(np.abs(t_sw - params.sph_t_end)))
    sw_front = float(x_sw[k])
    sph_front = float(x_sph[list(t_sph).index(match)])
    result.derived.update({f"{reference}_volume_front_at_sph_t_end_m": sw_front,
                           f"{label}_volume_front_m": sph_front})
    result.add_metric(Metric(
        f"{label}_vs_sw1d_volume_front", abs(sph_front - sw_front) / abs(sw_front), 0.15, "-",
        f"|x_5%(SPH) - x_5%(sw1d)| / |x_5%(sw1d)| at t = {float(t_sw[k]):g} s (informational)",
        "laigle-a's SPH vs sw1d tolerance; informational: the models arrest at different "
        "thicknesses (SPH at h_c + O(dp), sw1d below h_c by inertia) and for a given volume "
        "the deposit length goes as 1 / thickness", asserted=False, bound="regression"), model=label)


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


# ----------------------------------------------------------------------------- spec
def spec(params: DepositParameters) -> str:
    law, theta, h_c, scale = _material(params)
    body_lower, body_upper, _ = body_bounds(params, _smoothing_length(params, theta), h_c)
    return f"""\
## What to simulate

* Geometry: a bed at slope {params.slope_percent:g} % (theta = {theta:.6g} rad); bed-aligned frame x along
  the bed (downstream positive, gate at x = 0), y normal to it, gravity (g sin(theta),
  -g cos(theta)), g = {GRAVITY:g} m/s^2. A wall at x = -{params.reservoir_length:g} m, the gate normal to the
  bed at x = 0, the flume open at x = {params.flume_length:g} m. No-slip bed (a depth-averaged code:
  the exact HB bed stress of a uniform layer, `analytic.bed_shear_stress`).
* Reservoir: a rectangular lock {params.reservoir_length:g} m long, {params.lock_thickness:g} m thick
  (bed-normal), at rest; the gate disappears at t = 0 (ours: after a damped start).
* Material: rho = {params.rho:g} kg/m^3, Herschel-Bulkley tau_c = {law.tau_c:g} Pa, K = {law.K:g} Pa s^n,
  n = {law.n:.6g} (our SPH regularises it, B = {params.rheology.B:g} s).
* Run until the mass is at rest: to t_end = {params.t_end:g} s (a depth-averaged code) or
  sph_t_end = {params.sph_t_end:g} s (a 2D code).

## What to write

* `profiles.csv`: the final deposit h(x), at t_end (sw1d-like) or sph_t_end (sph-like), with at
  least one dry point past the tip. Sph-like: the volume per bed length in bins 3 sph_dp
  wide (`sph2d.gauges.volume_thickness_profile`).
* `diagnostics.csv`: `max_speed_t_end_m_s`, the largest speed at that final time.
* `volume_front.csv` (sph-like, optional): x_5 %, the x beyond which 5 % of the volume lies,
  at least at sph_t_end.

## How it is scored (MODEL = your model name)

References: the arrest depth h_c = tau_c / (rho g sin(theta)) = {1e3 * h_c:.4g} mm and Coussot, Proust &
Ancey (1996)'s front X = -H - ln(1 - H) (`analytic.deposit_front_profile`), length scale
tau_c cos(theta) / (rho g sin^2(theta)) = {1e3 * scale:.4g} mm. The front shape: the tip is where your h
falls through a threshold, shifted by the exact distance from Coussot's tip at which his
profile has that depth; then the relative L1 difference over {params.front_window:g} length scales
upslope (200 points).

`--as sw1d` (threshold front_threshold = {1e3 * params.front_threshold:g} mm, cell size dx = dp / sw1d_refinement):
* `MODEL_at_rest` = max_speed_t_end_m_s; must be <= rest_speed = {params.rest_speed:g} m/s.
* `MODEL_max_thickness_over_arrest_depth` = max h / h_c; must be <= 1.
* `MODEL_median_thickness_over_arrest_depth` = median h / h_c over h > threshold; must be >= 0.85
  ({"asserted" if params.quasi_static else "informational: quasi_static = false"}).
* `MODEL_front_shape`: must be <= 0.08 ({"asserted" if params.quasi_static else "informational"}).

`--as sph` (spacing sph_dp = {1e3 * params.sph_dp:g} mm, threshold sph_dp / 2):
* `MODEL_at_rest` = max_speed_t_end_m_s / (gamma* max h), gamma* the regularised law's creep
  shear rate at the yield stress; must be <= 1.
* `MODEL_body_thickness_over_arrest_depth`: the median h between the 90 % and the 10 % volume
  fronts of your profile (bins 3 sph_dp wide) / h_c; must be <= {body_upper:.3g}, and
  `MODEL_body_thickness_over_arrest_depth_from_below` the same, >= {body_lower:.3g}
  (1 -+ 1.3 sph_dp / h_c; 1 -+ 0.05 on our dummy walls with delta-SPH at sph_dp <= 4 mm).
* `MODEL_front_shape` (informational) and `MODEL_vs_sw1d_volume_front` (informational:
  |x_5 % - x_5 %(sw1d)| / |x_5 %(sw1d)| at sph_t_end, our sw1d run on demand).
"""


def scales(params: DepositParameters) -> dict:
    theta = math.atan(params.slope_percent / 100.0)
    return dict(length=params.reservoir_length + params.flume_length, depth=params.lock_thickness,
                speed=2.0 * math.sqrt(GRAVITY * math.cos(theta) * params.lock_thickness),
                t_max=max(params.t_end, params.sph_t_end))


CASE = Case(
    name="deposit-slope",
    title="HB mass released on a 21 % slope until rest vs arrest depth and Coussot's deposit front",
    parameters=DepositParameters(),
    models=("analytic", "sw1d", "sph"),
    simulate=simulate,
    score=score,
    default_models=("analytic", "sw1d"),  # SPH only when asked for (module doc)
    full_models=("analytic", "sw1d", "sph"),
    tables=DEPOSIT_TABLES,
    roles=("sw1d", "sph"),
    references={"sph": ("sw1d",)},
    spec=spec,
    scales=scales,
)


def run(params: DepositParameters, models, progress=False) -> CaseResult:
    """``CASE.run``: simulate the models, then score their tables."""
    return CASE.run(params, models, progress=progress)
