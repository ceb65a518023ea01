"""The cell-list pair search finds exactly the pairs a brute-force O(N^2) search finds,
with periodic wrapping (minimum image), for random clouds."""
import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from sph2d import neighbours
from sph2d.kernels import KERNELS


def brute_force_pairs(x, support, period_x, period_y):
    d = x[:, None, :] - x[None, :, :]
    if period_x:
        d[..., 0] -= period_x * np.round(d[..., 0] / period_x)
    if period_y:
        d[..., 1] -= period_y * np.round(d[..., 1] / period_y)
    r2 = (d ** 2).sum(-1)
    i, j = np.nonzero(np.triu(r2 < support ** 2, k=1))
    return {(a, b) for a, b in zip(i, j)}, d


@given(seed=st.integers(0, 2**20), n=st.integers(2, 120), px=st.booleans(), py=st.booleans(),
       cells=st.integers(3, 6))
def test_pairs_match_brute_force(seed, n, px, py, cells):
    rng = np.random.default_rng(seed)
    h = 0.1
    support = 2 * h
    L = cells * support * 1.07
    x = rng.uniform(0.0, L, size=(n, 2))
    grid = neighbours.CellGrid.build((0.0, L, 0.0, L), support, (0.0, L) if px else None,
                                     (0.0, L) if py else None)
    order, start = neighbours.sort_by_cell(x, grid.x0, grid.y0, grid.cell_x, grid.cell_y, grid.nx, grid.ny)
    assert sorted(order) == list(range(n))
    xs = x[order]
    pairs = neighbours.PairList(4)   # too small on purpose: exercises the regrowth
    neighbours.find_fluid_pairs(pairs, grid, xs, start, h, KERNELS["wendland_c2"].code, support,
                                np.empty((0, 2)), np.empty(0), np.empty(0), np.empty((0, 4)))
    found = {(min(order[a], order[b]), max(order[a], order[b]))
             for a, b in zip(pairs.first[:pairs.count], pairs.second[:pairs.count])}
    assert len(found) == pairs.count              # each pair once
    expected, d = brute_force_pairs(x, support, L if px else 0.0, L if py else 0.0)
    assert found == expected
    for k in range(pairs.count):                  # stored offsets are the minimum image
        a, b = order[pairs.first[k]], order[pairs.second[k]]
        assert np.allclose([pairs.rx[k], pairs.ry[k]], d[a, b], atol=1e-12)


@given(seed=st.integers(0, 2**20))
def test_fused_velocity_gradient_equals_pair_pass(seed):
    """The velocity gradient accumulated during the search equals the separate pair pass."""
    from sph2d.equations import velocity_gradient
    rng = np.random.default_rng(seed)
    h, n, L = 0.1, 80, 1.0
    x = rng.uniform(0.0, L, size=(n, 2))
    v = rng.normal(size=(n, 2))
    rho = rng.uniform(900, 1100, n)
    mass = rng.uniform(5, 15, n)
    grid = neighbours.CellGrid.build((0.0, L, 0.0, L), 2 * h, (0.0, L), None)
    order, start = neighbours.sort_by_cell(x, grid.x0, grid.y0, grid.cell_x, grid.cell_y, grid.nx, grid.ny)
    x, v, rho, mass = x[order], v[order], rho[order], mass[order]
    fused = np.empty((n, 4))
    pairs = neighbours.PairList(10)
    neighbours.find_fluid_pairs(pairs, grid, x, start, h, 0, 2 * h, v, rho, mass, fused)
    separate = np.empty((n, 4))
    velocity_gradient(pairs, v, rho, mass, separate)
    np.testing.assert_allclose(fused, separate, rtol=1e-12, atol=1e-12 * np.abs(separate).max())
