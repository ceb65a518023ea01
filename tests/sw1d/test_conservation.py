"""Mass conservation and positivity on random states, for every scheme, limiter, Riemann solver.

With walls at both ends the scheme is conservative by construction (one mass flux per
face, zero at the walls), so the volume may only change by round-off: we allow
1e-13 relative (a 40-cell sum of O(1) terms over 30 steps accumulates ~100 ulps). Depths
must stay >= 0 (Audusse et al. 2004 positivity under the CFL condition), with friction
(exact HB and Coussot) or without, on bumpy beds with slope breaks and dry cells.
"""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import analytic
from sw1d import Friction, Grid, ShallowWaterParameters, SlopeProfile, run
from sw1d.riemann import RIEMANN_SOLVERS

FRICTIONS = [None, Friction(analytic.HerschelBulkley(19.0, 3.5, 1.0 / 3.0)),
             Friction(analytic.HerschelBulkley(19.0, 3.5, 1.0 / 3.0), method="coussot1994"),
             Friction(analytic.newtonian(0.5))]


@settings(max_examples=5 * settings.default.max_examples // 8)  # a share of the profile's budget
@given(
    seed=st.integers(0, 2**32 - 1),
    scheme=st.sampled_from(["first", "muscl"]),
    limiter=st.sampled_from(["minmod", "mc"]),
    riemann=st.sampled_from(sorted(RIEMANN_SOLVERS)),
    friction=st.sampled_from(FRICTIONS),
    angles=st.lists(st.floats(-0.4, 0.4), min_size=1, max_size=3),
    dry_fraction=st.floats(0.0, 0.6),
)
def test_mass_conserved_and_depth_positive(seed, scheme, limiter, riemann, friction, angles, dry_fraction):
    rng = np.random.default_rng(seed)
    grid = Grid(0.0, 1.0, 40)
    breaks = tuple(np.sort(rng.uniform(0.1, 0.9, len(angles) - 1)))
    params = ShallowWaterParameters(slope=SlopeProfile(angles=tuple(angles), breaks=breaks), rho=1410.0,
                                    friction=friction, scheme=scheme, limiter=limiter, riemann=riemann,
                                    boundary_left="wall", boundary_right="wall")
    h0 = rng.uniform(0.0, 0.05, grid.n_cells) * (rng.uniform(size=grid.n_cells) > dry_fraction)
    q0 = rng.normal(0.0, 0.02, grid.n_cells) * (h0 > 0)
    result = run(params, grid, h0, q0, t_end=0.05, output_times=[0.025, 0.05])
    volume = result.mass_history
    assert np.max(np.abs(volume - volume[0])) <= 1e-13 * max(volume[0], 1e-12)
    assert np.all(result.h >= 0.0)
    assert np.all(np.isfinite(result.q))
