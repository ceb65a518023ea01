"""Lake at rest with a dry region and a slope break: the well-balanced property.

A flume at 0.3 rad upstream of x = 1 m runs out onto a plane at 0.05 rad; the lake
fills the low part and leaves the upstream bed dry (h = 0 there) and, with an adverse
final segment, a dry region downstream too. In exact arithmetic the hydrostatic
reconstruction keeps h + b = const, q = 0 for ever; in floating point the residual is
round-off: after 200 steps |u| must stay below 1e-12 m/s and h within 1e-13 m of the
initial state (the depths are O(0.1 m), double precision eps 2.2e-16, i.e. a few
hundred ulps of slack for the accumulated sums).
"""
import numpy as np
import pytest

import analytic
from sw1d import Friction, Grid, ShallowWaterParameters, SlopeProfile, lake_at_rest, run
from sw1d.riemann import RIEMANN_SOLVERS

SLOPE = SlopeProfile(angles=(0.3, 0.05, -0.2), breaks=(1.0, 2.0))


@pytest.mark.parametrize("riemann", sorted(RIEMANN_SOLVERS))
@pytest.mark.parametrize("scheme", ["first", "muscl"])
@pytest.mark.parametrize("with_friction", [False, True])
def test_lake_at_rest_stays_at_rest(scheme, riemann, with_friction):
    friction = Friction(analytic.HerschelBulkley(19.0, 3.5, 1.0 / 3.0)) if with_friction else None
    params = ShallowWaterParameters(g=9.81, slope=SLOPE, rho=1410.0, friction=friction, scheme=scheme,
                                    riemann=riemann, boundary_left="wall", boundary_right="wall")
    grid = Grid(0.0, 3.0, 150)
    bed = params.bed_elevation(grid.centres)
    level = bed[np.searchsorted(grid.centres, 1.0)] + 0.12  # 12 cm of water at the break
    h0 = lake_at_rest(params, grid, level=level)
    assert h0[0] == 0.0 and h0[-1] == 0.0 and h0.max() > 0.1  # dry at both ends, wet across the break
    result = run(params, grid, h0, t_end=10.0, output_times=[10.0], )
    assert result.steps > 100
    assert np.max(np.abs(result.u[-1])) < 1e-12
    assert np.max(np.abs(result.h[-1] - h0)) < 1e-13
    assert np.all(result.h[-1][h0 == 0.0] == 0.0)  # dry cells stay exactly dry
