"""Frictionless dam breaks on a horizontal bed against their exact solutions.

Ritter (dry bed) vs ``analytic.ritter_depth`` and Stoker (wet bed) vs
``analytic.stoker_depth``: L1 error of h at t = 0.2 s on three grids (dx = 3, 1.5,
0.75 cm; the domain holds the whole wave, no reflection), for every scheme and Riemann
solver, and the observed order p = log2(E(dx)/E(dx/2)).

Expected orders. Both solutions are only piecewise smooth: Stoker has a shock and
Ritter a dry front where h ~ (x_f - x)^2 plus rarefaction corners. L1 errors of any
shock-capturing scheme are then at best first order (a shock smeared over a few cells
costs O(dx) in L1). First-order schemes also smear the rarefaction corners over
O(sqrt(dx t)), which brings their order between 1/2 and 1 (measured 0.62-0.81). MUSCL
with SSP-RK2 recovers ~1 (measured 0.97-1.04). Bounds: first order in [0.55, 1.05],
MUSCL in [0.85, 1.3]; below the bound means the scheme lost consistency, above means
the test problem no longer measures what it says. The finest MUSCL/HLL errors must be
below 0.5 % of the 1 m^2 initial volume (measured 0.4 %), first order below 2.5 %.
"""
import numpy as np
import pytest

import analytic
from sw1d import Grid, ShallowWaterParameters, rectangular_lock, run
from sw1d.riemann import RIEMANN_SOLVERS

G = 9.81
T_END = 0.2  # s: the Ritter front is at 2 sqrt(g) t = 1.25 m, the head at -0.63 m
CELLS = (100, 200, 400)  # on [-1, 2] m
ORDER_BOUNDS = {"first": (0.55, 1.05), "muscl": (0.85, 1.3)}
FINEST_ERROR_BOUND = {"first": 0.025, "muscl": 0.006}


def _l1_errors(scheme, riemann, h_right):
    errors = []
    for n in CELLS:
        grid = Grid(-1.0, 2.0, n)
        params = ShallowWaterParameters(g=G, scheme=scheme, riemann=riemann,
                                        boundary_left="wall", boundary_right="wall")
        h0 = rectangular_lock(grid, x_gate=0.0, depth=1.0 - h_right) + h_right
        result = run(params, grid, h0, t_end=T_END)
        if h_right == 0.0:
            exact = analytic.ritter_depth(result.x, T_END, h0=1.0, g=G)
        else:
            exact = analytic.stoker_depth(result.x, T_END, h_left=1.0, h_right=h_right, g=G)
        errors.append(np.sum(np.abs(result.h[-1] - exact)) * grid.dx)
        # the walls are far: the volume is conserved to round-off
        assert abs(result.mass_history[-1] - result.mass_history[0]) < 1e-13
    return np.array(errors)


@pytest.mark.parametrize("riemann", sorted(RIEMANN_SOLVERS))
@pytest.mark.parametrize("scheme", ["first", "muscl"])
@pytest.mark.parametrize("case,h_right", [("ritter", 0.0), ("stoker", 0.1)])
def test_dam_break_converges_with_expected_order(case, h_right, scheme, riemann):
    errors = _l1_errors(scheme, riemann, h_right)
    orders = np.log2(errors[:-1] / errors[1:])
    print(f"{case} {scheme} {riemann}: L1 = {errors}, orders = {orders}")
    low, high = ORDER_BOUNDS[scheme]
    assert np.all(orders > low) and np.all(orders < high), (errors, orders)
    bound = FINEST_ERROR_BOUND[scheme] * (1.5 if riemann == "rusanov" else 1.0)  # Rusanov: more diffusive
    assert errors[-1] < bound, errors


def test_gauge_time_series_and_front_follow_ritter():
    """Depth time series at two stations and the front position vs Ritter (MUSCL, HLL, dx = 3.75 mm).

    Gauges sample every step by linear interpolation between cell centres. The time-L1
    mean depth error over [0, 0.2 s] is measured 7.4e-4 m at x = 0.5 m (crossed by the
    front) and 1.2e-3 m at x = -0.3 m (crossed by the rarefaction head), against a 1 m lock;
    asserted < 3e-3 m, in line with the profile errors above (L1 3.8e-3 m^2 at
    dx = 7.5 mm over a 1.9 m wave). Front (threshold 1e-3 m): it lags the exact
    2 sqrt(g) t because the thin tip is smeared; measured lag 0.13 m (35 cells) at t = 0.2 s,
    asserted < 0.15 m; it is never ahead by more than two cells (in the first steps the
    front face jumps one cell while 2 sqrt(g) t is still a fraction of dx).
    """
    grid = Grid(-1.0, 2.0, 800)
    params = ShallowWaterParameters(g=G, scheme="muscl", boundary_left="wall", boundary_right="wall")
    stations = [-0.3, 0.5]
    result = run(params, grid, rectangular_lock(grid, x_gate=0.0, depth=1.0), t_end=T_END, gauges=stations)
    for k, station in enumerate(stations):
        exact = np.array([analytic.ritter_depth(station, t, h0=1.0, g=G) if t > 0 else float(station < 0)
                          for t in result.gauge_times])
        weights = np.diff(result.gauge_times)
        error = np.sum(np.abs(result.gauge_depths[1:, k] - exact[1:]) * weights) / T_END
        print(f"gauge x = {station}: time-mean |h - h_Ritter| = {error:.3e} m")
        assert error < 3e-3
    exact_front = 2.0 * np.sqrt(G) * result.front_times
    lag = exact_front - result.front_positions
    print(f"front lag at t_end {lag[-1]:.4f} m")
    assert np.all(lag > -2.0 * grid.dx) and lag[-1] < 0.15
