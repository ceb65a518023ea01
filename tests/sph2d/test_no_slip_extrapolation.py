"""The quadratic no-slip fit (``no_slip_extrapolation="quadratic"``, a departure from Morris et
al. 1997's linear mirror): behind a no-slip surface each wall particle carries the value at its
depth of a quadratic u(s) = a s + c s^2 fitted to its fluid neighbours, s the distance in front
of the surface, and the fit's gradient there.

On a periodic channel's fluid in the quadratic shear u(s) = a s + c s^2 (zero on the bottom
wall's surface y = -b; the top wall is not read), the first wall row (d_w = dp/2, fluid
neighbours at two distances, dp/2 and 3 dp/2, at h = 1.3 dp) must carry u(-d_w) = -a d_w +
c d_w^2 and the gradient u'(-d_w) = a - 2 c d_w to round-off, for both wall models. The
second row (d_w = 3 dp/2) reaches one fluid row only: the fit is then linear through the
surface, u_w = -(d_w / s_1) u(s_1), also to round-off. The wall stress takes the fit's
gradient; with the linear mirror its one-sided estimate misses the curvature (the bound can
fail).
"""
import numpy as np
import pytest

from analytic import newtonian
from sph2d import SPHParameters, Simulation, Wall
from sph2d.cases import poiseuille_channel

N_ACROSS, B, SLOPE, CURVATURE = 20, 1.0, 0.7, -2.0   # u = 0.7 s - 2 s^2: u' falls by 0.4 per dp
DP = 2.0 * B / N_ACROSS


def channel_state(wall_model, extrapolation):
    channel = poiseuille_channel(N_ACROSS, B, wall_layers=3)
    s = channel.fluid_positions[:, 1] + B
    velocities = np.column_stack([SLOPE * s + CURVATURE * s * s, -0.5 * (SLOPE * s + CURVATURE * s * s)])
    params = SPHParameters(dp=DP, rho0=1.0, rheology=newtonian(1.0), sound_speed=10.0, gravity=(0.0, 0.0),
                           momentum="eq14", wall_model=wall_model, no_slip_extrapolation=extrapolation,
                           periodic_x=channel.periodic_x, domain=channel.domain)
    sim = Simulation(params, channel.fluid_positions, walls=channel.walls, fluid_velocities=velocities)
    return sim, sim.walls.sorted_x[:, 1]


@pytest.mark.parametrize("wall_model", ["repulsive", "dummy"])
def test_the_fit_continues_a_quadratic_shear_through_the_surface(wall_model):
    sim, y_w = channel_state(wall_model, "quadratic")
    u_w = sim._wall_viscous_velocity
    depth = 0.5 * DP
    row = np.isclose(y_w, -B - depth)
    assert row.sum() == 10
    exact = -SLOPE * depth + CURVATURE * depth * depth
    scale = SLOPE * depth
    np.testing.assert_allclose(u_w[row, 0], exact, rtol=0.0, atol=1e-12 * scale)
    np.testing.assert_allclose(u_w[row, 1], -0.5 * exact, rtol=0.0, atol=1e-12 * scale)
    slope = SLOPE - 2.0 * CURVATURE * depth                        # du/dy at y = -b - d_w
    gradient = sim._wall_fit_grad[row]                               # (xx, xy, yx, yy), n = (0, 1)
    np.testing.assert_allclose(gradient[:, 1], slope, rtol=1e-10)
    np.testing.assert_allclose(gradient[:, 3], -0.5 * slope, rtol=1e-10)
    np.testing.assert_allclose(gradient[:, [0, 2]], 0.0, atol=1e-12 * SLOPE)
    # one fluid row in reach: the linear continuation through the surface of that row
    depth, s_1 = 1.5 * DP, 0.5 * DP
    row = np.isclose(y_w, -B - depth)
    linear = -(depth / s_1) * (SLOPE * s_1 + CURVATURE * s_1 * s_1)
    np.testing.assert_allclose(u_w[row, 0], linear, rtol=0.0, atol=1e-12 * scale)


def wall_gradient(sim):
    """The wall particles' velocity gradients (xx, xy, yx, yy) that eq. (14)'s wall terms use."""
    n, fluid = sim.walls.n, sim.fluid
    grad = np.zeros((n, 4))
    sim._wall_stress(fluid.v, fluid.rho, fluid.mass, sim._wall_viscous_velocity, sim._wall_depth,
                     np.zeros((n, 3)), np.zeros(n), grad)
    return grad


@pytest.mark.parametrize("extrapolation", ["quadratic", "linear"])
def test_the_wall_stress_sees_the_curvature_only_with_the_fit(extrapolation):
    """du/dy of the first wall row, as the wall stress takes it: the fit's is exact; Morris's
    one-sided sum of the mirrored velocities is a mean over its neighbours (measured 0.635 of
    the exact slope here), so the 5 % bound must fail."""
    sim, y_w = channel_state("repulsive", extrapolation)
    depth = 0.5 * DP
    row = np.isclose(y_w, -B - depth)
    slope = SLOPE - 2.0 * CURVATURE * depth
    seen = wall_gradient(sim)[row, 1]
    print(f"{extrapolation}: first wall row du/dy / exact = {seen.mean() / slope:.4f}")
    if extrapolation == "quadratic":
        np.testing.assert_allclose(seen, slope, rtol=1e-10)
    else:
        assert np.abs(seen / slope - 1.0).max() > 0.05


def test_a_bad_extrapolation_is_named():
    with pytest.raises(ValueError, match="no_slip_extrapolation must be one of"):
        SPHParameters(dp=DP, rho0=1.0, rheology=newtonian(1.0), sound_speed=10.0, no_slip_extrapolation="cubic")


def test_the_fit_without_a_no_slip_surface_is_refused():
    """Walls without a no-slip surface (the flume's, for example) have no depth to fit at: the
    option would change nothing, so it is named instead of ignored."""
    channel = poiseuille_channel(N_ACROSS, B, wall_layers=3)
    bare = [Wall(w.name, w.positions, particle_volume=w.particle_volume) for w in channel.walls]
    params = SPHParameters(dp=DP, rho0=1.0, rheology=newtonian(1.0), sound_speed=10.0, gravity=(0.0, 0.0),
                           momentum="eq14", no_slip_extrapolation="quadratic",
                           periodic_x=channel.periodic_x, domain=channel.domain)
    with pytest.raises(ValueError, match="no wall here has one"):
        Simulation(params, channel.fluid_positions, walls=bare)
    Simulation(params, channel.fluid_positions, walls=channel.walls)
