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
