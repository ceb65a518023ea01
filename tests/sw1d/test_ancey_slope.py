"""Frictionless dam break on a slope vs the exact profiles of Ancey et al. (2008).

Dimensionless units of the data set's SOURCE.md: g cos(theta) = g sin(theta) = 1
(g = sqrt(2), theta = pi/4), triangular reservoir h = 1 + x on -1 <= x <= 0 with a
horizontal free surface (``sloping_reservoir``), wall at x = -1, outflow at x = 6.4.
Compared at every listed time t <= 2 (0.2, 0.4, 0.6, 0.8, 1, 2; later fronts leave the
grid), with the reference interpolated linearly between its 41 points onto the cell
centres (it is h = 0 beyond its last point, the front x_f = 2t + t^2/2; cells upstream
of its first point are skipped for t > 1, where the reference lists nothing there).

Measured L1 errors (dx = 0.04, 0.02, 0.01), MUSCL/HLL: 0.016-0.018, 0.0076-0.0096,
0.0036-0.0049, i.e. order ~1 at every time, as for Ritter (dry front, rarefaction
corners); first order 0.023-0.065, 0.016-0.038, 0.011-0.021 (order 0.5-0.85).
Bounds: order of the finest pair > 0.85 (MUSCL) and > 0.45 (first) at every time, and the MUSCL error at
dx = 0.01 below 1 % of the initial volume 1/2 (0.005).

Front. The numerical front (threshold 1e-3) lags the exact dry front because the
scheme smears the thin tip, where h ~ (x_f - x)^2, over many cells. The lag must
shrink under refinement once it has run 30 coarse cells (t >= 0.6), and at dx = 0.01 be within 0.1 + 0.3 t (measured
0.08 at t = 0.2 ... 0.49 at t = 2, MUSCL). Mass (with the outflow) is conserved to
round-off.
"""
import numpy as np
import pytest

import analytic
from sw1d import Grid, ShallowWaterParameters, run, sloping_reservoir

PROFILES = analytic.load_ancey2008_profiles()
TIMES = [t for t in sorted(PROFILES) if t <= 2.0]
SPACINGS = (0.04, 0.02, 0.01)
ORDER_BOUND = {"first": 0.45, "muscl": 0.85}


def _run(scheme, dx):
    grid = Grid(-1.0, 6.4, int(round(7.4 / dx)))
    params = ShallowWaterParameters(g=np.sqrt(2.0), slope=np.pi / 4, scheme=scheme,
                                    boundary_left="wall", boundary_right="outflow")
    h0 = sloping_reservoir(params, grid, x_gate=0.0, gate_depth=1.0)
    assert abs(np.sum(h0) * grid.dx - 0.5) < 1e-12  # the reservoir holds 1/2 (midpoint rule, linear h)
    result = run(params, grid, h0, t_end=max(TIMES), output_times=TIMES)
    balance = result.mass_history + result.boundary_outflow - result.mass_history[0]
    assert np.max(np.abs(balance)) < 1e-13
    errors, lags = [], []
    for k, t in enumerate(TIMES):
        profile = PROFILES[t]
        reference = np.interp(result.x, profile.x, profile.h, left=np.nan, right=0.0)
        if t <= 1.0:
            reference[result.x < profile.x[0]] = 0.0  # upstream of x = -1: dry (the wedge is in profile.x)
        known = np.isfinite(reference)
        errors.append(np.sum(np.abs(result.h[k] - reference)[known]) * grid.dx)
        front = result.front_positions[np.searchsorted(result.step_times, t)]
        lags.append(analytic.ancey_front_position(t) - front)
    return np.array(errors), np.array(lags)


@pytest.mark.parametrize("scheme", ["first", "muscl"])
def test_ancey_profiles_and_front(scheme):
    runs = [_run(scheme, dx) for dx in SPACINGS]
    errors = np.array([r[0] for r in runs])  # [spacing, time]
    lags = np.array([r[1] for r in runs])
    orders = np.log2(errors[:-1] / errors[1:])
    print(f"{scheme}: L1 per time {TIMES}:\n{errors}\norders:\n{orders}\nfront lags:\n{lags}")
    # Order from the finest pair: at t = 0.2 the wave spans only ~15 cells of the coarsest grid,
    # which is pre-asymptotic (MUSCL coarse-pair order there 0.74, finest pair 0.96).
    assert np.all(orders[-1] > ORDER_BOUND[scheme]), orders
    assert np.all(lags > -SPACINGS[0])  # the front never runs ahead of the exact one (beyond a cell)
    # Once the front has run > 30 coarse cells (t >= 0.6) the lag shrinks under refinement, up to
    # the face quantisation of the coarser grid. Earlier, the lag is a few cells either way and
    # dominated by the threshold itself (the exact profile falls below 1e-3 at x_f - 0.02, t = 0.2).
    late = np.array(TIMES) >= 0.6
    assert np.all(np.diff(lags[:, late], axis=0) <= np.array(SPACINGS[:-1])[:, None] + 1e-12), lags
    if scheme == "muscl":
        assert np.all(errors[-1] < 0.005), errors[-1]
        assert np.all(lags[-1] < 0.1 + 0.3 * np.array(TIMES)), lags[-1]
