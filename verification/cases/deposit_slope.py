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

SPH is not run for this case yet (to rest takes ~10 s of simulated time at a viscous
dt of ~2e-5 s: see the report).
"""
import math
from dataclasses import dataclass

import numpy as np

from ..compare import Metric, relative_l1_error
from ..parameters import MATERIAL_A, ParameterSet, RheologyParameters, parameter
from .base import Case, CaseResult
from .common import GRAVITY, add_sw1d_run, caption, timed

__all__ = ["DepositParameters", "CASE", "run"]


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


def run(params: DepositParameters, models, progress=False) -> CaseResult:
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
            "stops (sw1d's own test measured median 0.90 h_c for this release): >= 0.85",
            comparison=">="))
        x_tip, s, h_model, h_exact = _front_shape(sw.x, h_final, params, law, theta, scale)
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
            "dx = 2 mm): 8 %"))
        if "analytic" in models:
            result.table("profiles").extend("analytic", np.full(s.size, params.t_end), x_tip - s, h_exact)
    text = caption("deposit-slope", params, models)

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
    times = [t for t in (1.0, 4.0) if t < params.t_end] + [params.t_end]
    return run_sw1d(model, grid, h0, t_end=params.t_end, output_times=times,
                    front_threshold=params.front_threshold, progress=progress)


def _front_shape(x, h, params, law, theta, scale):
    """sw1d deposit behind its tip and Coussot's profile on the same upslope distances."""
    from analytic import deposit_front_profile

    wet = np.nonzero(h > params.front_threshold)[0]
    k = wet[-1]
    # where h crosses the threshold between cell centres k and k+1
    x_cross = x[k] + (h[k] - params.front_threshold) / (h[k] - h[k + 1]) * (x[k + 1] - x[k])
    H = params.rho * GRAVITY * params.front_threshold * math.sin(theta) / law.tau_c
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
    models=("analytic", "sw1d"),
    run=run,
)
