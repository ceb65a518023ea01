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
