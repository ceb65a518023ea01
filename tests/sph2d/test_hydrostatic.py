"""Still water column (Newtonian sanity anchor): after the damped start (Monaghan 1994)
the pressure is hydrostatic, p = rho0 g (y_top - y), within stated tolerances.

Column 0.2 m x 0.2 m at dp = 0.01 m (400 particles) in a box of single-line walls at
dp/3 (eq. 18, K_b = g H), c = 10 sqrt(g H). Measured on interior particles (>= 3 h from
the walls, so the one-sided kernel support of the wall rows is excluded):
* the least-squares vertical pressure gradient matches rho0 g to 5 % (measured ~2 %);
* the rms deviation from the hydrostatic line is below 8 % of rho0 g H (measured 4.6 %;
  weakly compressible SPH without density diffusion carries acoustic noise of this size).
Control: without relaxation (p = 0 everywhere) the same check fails.
"""
import dataclasses

import numpy as np
import pytest

from analytic import newtonian
from sph2d import SPHParameters, Simulation, Wall
from sph2d.cases import lattice_in_box, wall_segment

G, DP, WIDTH, HEIGHT = 9.81, 0.01, 0.2, 0.2


def column():
    s = DP / 3.0
    walls = [Wall("bed", wall_segment((-DP / 2, -DP / 2), (WIDTH + DP / 2, -DP / 2), s)),
             Wall("left", wall_segment((-DP / 2, -DP / 2 + s), (-DP / 2, 2 * HEIGHT), s)),
             Wall("right", wall_segment((WIDTH + DP / 2, -DP / 2 + s), (WIDTH + DP / 2, 2 * HEIGHT), s))]
    p = SPHParameters(dp=DP, rho0=1000.0, rheology=newtonian(1e-3), sound_speed=10 * np.sqrt(G * HEIGHT),
                      boundary_stiffness=G * HEIGHT, gravity=(0.0, -G))
    return Simulation(p, lattice_in_box(0, WIDTH, 0, HEIGHT, DP), walls=walls)


def hydrostatic_errors(sim):
    f = sim.fluid
    top = f.x[:, 1].max()
    interior = ((f.x[:, 0] > 3 * sim.h) & (f.x[:, 0] < WIDTH - 3 * sim.h) & (f.x[:, 1] > 3 * sim.h))
    y, p = f.x[interior, 1], f.p[interior]
    slope = np.polyfit(y, p, 1)[0]
    rms = np.sqrt(np.mean((p - 1000.0 * G * (top - y)) ** 2)) / (1000.0 * G * HEIGHT)
    return -slope / (1000.0 * G), rms


@pytest.fixture(scope="module")
def relaxed():
    sim = column()
    sim.relax(2000)
    return sim


def test_relaxed_column_is_hydrostatic(relaxed):
    gradient_ratio, rms = hydrostatic_errors(relaxed)
    assert abs(gradient_ratio - 1.0) < 0.05
    assert rms < 0.08
    assert relaxed.time == 0.0 and np.all(relaxed.fluid.v == 0.0)


def test_unrelaxed_column_fails_the_check():
    gradient_ratio, rms = hydrostatic_errors(column())
    assert abs(gradient_ratio - 1.0) > 0.5 and rms > 0.3


def test_hydrostatic_densities_carry_the_weight_of_each_column():
    """Two columns of 20 and 10 particles: p = c^2 (rho - rho0) must be rho0 g (y_top + dp/2
    - y) in each (eq. 15 inverted, round-off only), and rho0 without a downward gravity."""
    from sph2d.cases import hydrostatic_densities

    fluid = np.concatenate([lattice_in_box(0.0, DP, 0.0, 20 * DP, DP), lattice_in_box(DP, 2 * DP, 0.0, 10 * DP, DP)])
    params = column().params
    rho = hydrostatic_densities(fluid, params)
    top = np.where(fluid[:, 0] < DP, 20 * DP, 10 * DP)
    exact = params.rho0 * G * (top - fluid[:, 1])
    assert np.allclose(params.sound_speed ** 2 * (rho - params.rho0), exact, rtol=1e-12, atol=1e-9)
    level = dataclasses.replace(params, gravity=(G, 0.0))
    assert np.array_equal(hydrostatic_densities(fluid, level), np.full(len(fluid), params.rho0))


def _breathing_speed(initial_density, n_layers=20, damped_steps=200):
    """Largest vertical speed over 0.2 s after the damped start of a periodic 1 m layer
    (Newtonian, eta = 3 Pa s, rho0 = 1, c = 10 sqrt(g H)) on 3 dummy bed rows, in units of
    g H / c (the speed scale of its acoustic collapse)."""
    from sph2d.cases import poiseuille_channel

    depth, dp = 1.0, 1.0 / n_layers
    channel = poiseuille_channel(2 * n_layers, depth, wall_layers=3)
    fluid = channel.fluid_positions[channel.fluid_positions[:, 1] < 0.0] + np.array([0.0, depth])
    bed = next(w for w in channel.walls if w.name == "bottom").translated((0.0, depth), name="bed")
    c = 10.0 * np.sqrt(G * depth)
    params = SPHParameters(dp=dp, rho0=1.0, rheology=newtonian(3.0), sound_speed=c, gravity=(0.0, -G),
                           momentum="eq14", wall_model="dummy", periodic_x=channel.periodic_x,
                           domain=(*channel.periodic_x, -6 * dp, 2 * depth), initial_density=initial_density)
    sim = Simulation(params, fluid, walls=[bed])
    sim.relax(damped_steps)
    speeds = []
    sim.run(0.2, on_step=lambda s: speeds.append(np.abs(s.fluid.v[:, 1]).max()))
    return max(speeds) / (G * depth / c)


def test_a_hydrostatic_start_leaves_the_layer_at_rest():
    """From rho0 the damped steps must build the whole pressure: an over-damped collapse over
    several acoustic periods of the layer, a pseudo-time that does not shrink with dp while
    the step does, so 200 steps leave a layer of 20 particles breathing (measured 0.68 g H / c;
    0.17 at 10 layers). From the hydrostatic densities (``initial_density = "hydrostatic"``)
    the same steps leave 0.027 g H / c. Bounds: above 0.3 from rho0, below 0.1 hydrostatic."""
    assert _breathing_speed("reference") > 0.3
    assert _breathing_speed("hydrostatic") < 0.1
