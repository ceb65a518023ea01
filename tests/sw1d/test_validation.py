"""Bad input raises a clear ValueError before any kernel runs; blow-ups stop with a message."""
import numpy as np
import pytest

import analytic
from sw1d import Friction, Grid, Inflow, ShallowWaterParameters, SlopeProfile, UnstableRunError, run
from sw1d.riemann import RIEMANN_SOLVERS, numerical_flux, physical_flux

GRID = Grid(0.0, 1.0, 20)
PARAMS = ShallowWaterParameters()


@pytest.mark.parametrize("kwargs,field", [
    ({"n_cells": 0}, "n_cells"), ({"n_cells": -3}, "n_cells"), ({"n_cells": 2.5}, "n_cells"),
    ({"x_max": 0.0}, "x_max"), ({"x_min": float("nan")}, "x_min"),
])
def test_bad_grid(kwargs, field):
    values = {"x_min": 0.0, "x_max": 1.0, "n_cells": 10, **kwargs}
    with pytest.raises(ValueError, match=field):
        Grid(**values)


@pytest.mark.parametrize("kwargs,field", [
    ({"cfl": 0.0}, "cfl"), ({"cfl": 1.5}, "cfl"), ({"cfl": float("nan")}, "cfl"),
    ({"boundary_left": "periodic"}, "boundary_left"), ({"boundary_right": "open"}, "boundary_right"),
    ({"scheme": "weno"}, "scheme"), ({"limiter": "superbee"}, "limiter"), ({"riemann": "roe"}, "riemann"),
    ({"g": -9.81}, "g"), ({"rho": 0.0}, "rho"), ({"slope": 2.0}, "slope"), ({"dry_depth": 0.0}, "dry_depth"),
    ({"friction": "mud"}, "friction"), ({"max_steps": 0}, "max_steps"),
])
def test_bad_parameters(kwargs, field):
    with pytest.raises(ValueError, match=field):
        ShallowWaterParameters(**kwargs)


def test_bad_slope_profile_friction_and_inflow():
    with pytest.raises(ValueError, match="len"):
        SlopeProfile(angles=(0.1, 0.2), breaks=())
    with pytest.raises(ValueError, match="increasing"):
        SlopeProfile(angles=(0.1, 0.2, 0.3), breaks=(2.0, 1.0))
    with pytest.raises(ValueError, match="method"):
        Friction(analytic.HerschelBulkley(19.0, 3.5, 1 / 3), method="manning")
    with pytest.raises(ValueError, match="n = 1/3"):
        Friction(analytic.HerschelBulkley(19.0, 3.5, 0.5), method="coussot1994")
    with pytest.raises(ValueError, match="Inflow.depth"):
        Inflow(depth=-0.1)


@pytest.mark.parametrize("h0,field", [
    (-np.ones(20), "h0"), (np.full(20, np.nan), "h0"), (np.ones(19), "h0"),
])
def test_bad_initial_state(h0, field):
    with pytest.raises(ValueError, match=field):
        run(PARAMS, GRID, h0, t_end=1.0)


@pytest.mark.parametrize("kwargs,field", [
    ({"t_end": 0.0}, "t_end"), ({"t_end": float("inf")}, "t_end"),
    ({"t_end": 1.0, "output_times": [2.0]}, "output_times"),
    ({"t_end": 1.0, "output_times": [0.5, 0.2]}, "output_times"),
    ({"t_end": 1.0, "gauges": [5.0]}, "gauges"),
    ({"t_end": 1.0, "front_threshold": 0.0}, "front_threshold"),
    ({"t_end": 1.0, "q0": np.full(20, np.inf)}, "q0"),
])
def test_bad_run_arguments(kwargs, field):
    with pytest.raises(ValueError, match=field):
        run(PARAMS, GRID, np.ones(20), **kwargs)


def test_unstable_run_stops_with_when_and_where():
    """A state whose pressure g h^2/2 overflows to inf gives NaN in the first step: the run stops
    with time, step, cell and position (the scheme stayed positive even at cfl = 1 with MUSCL/MC
    on rough alternating states, so an overflow is the reliable way to reach this path)."""
    grid = Grid(0.0, 1.0, 100)
    h0 = np.where(grid.centres < 0.5, 1e160, 1.0)
    with pytest.raises(UnstableRunError, match=r"t = 0 s \(step 1.*cell 0 \(x = 0.005 m\)"):
        run(PARAMS, grid, h0, t_end=1.0)


@pytest.mark.parametrize("solver", sorted(RIEMANN_SOLVERS))
def test_fluxes_are_consistent_and_symmetric(solver):
    """F(U, U) = F(U) (needed for well-balancing) and mirror symmetry, on random states."""
    code = RIEMANN_SOLVERS[solver]
    rng = np.random.default_rng(4)
    for h_left, h_right, u_left, u_right in zip(rng.uniform(0, 2, 50), rng.uniform(0, 2, 50),
                                                rng.normal(0, 2, 50), rng.normal(0, 2, 50)):
        same = numerical_flux(code, h_left, u_left, h_left, u_left, 9.81, False)
        assert np.allclose(same, physical_flux(h_left, u_left, 9.81), rtol=1e-14, atol=1e-14)
        forward = numerical_flux(code, h_left, u_left, h_right, u_right, 9.81, False)
        mirrored = numerical_flux(code, h_right, -u_right, h_left, -u_left, 9.81, False)
        assert np.allclose([forward[0], forward[1]], [-mirrored[0], mirrored[1]], rtol=1e-12, atol=1e-12)
