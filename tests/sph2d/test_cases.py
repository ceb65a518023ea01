"""Geometry builders and wall mechanics (moving, removable walls)."""
import numpy as np

from analytic import newtonian
from sph2d import SPHParameters, Simulation, Wall
from sph2d.cases import dam_break_tank, lattice_in_box, lattice_in_polygon, poiseuille_channel, wall_segment


def test_dam_break_tank_has_pysph_particle_count():
    tank = dam_break_tank(dp=0.03)
    assert len(tank.fluid_positions) == 2278            # PySPH dam_break_2d: 34 x 67
    x, y = tank.fluid_positions.T
    assert x.min() > 0.0 and x.max() < 4.0 and y.min() > 0.0


def test_lattice_in_polygon_matches_box_and_triangle_area():
    square = [(0, 0), (1, 0), (1, 1), (0, 1)]
    np.testing.assert_allclose(np.sort(lattice_in_polygon(square, 0.1), axis=0),
                               np.sort(lattice_in_box(0, 1, 0, 1, 0.1), axis=0))
    triangle = [(0, 0), (1, 0), (0, 1)]
    n = len(lattice_in_polygon(triangle, 0.01))
    assert abs(n * 0.01 ** 2 - 0.5) < 0.02 * 0.5           # area within 2 % (edge cells)


def test_wall_segment_spacing():
    pts = wall_segment((0, 0), (1, 0), 0.01)
    assert len(pts) == 101 and np.allclose(np.diff(pts[:, 0]), 0.01)


def test_poiseuille_channel_layout():
    ch = poiseuille_channel(20, 1.0)
    assert len(ch.fluid_positions) == 200
    assert all(len(w.positions) == 30 for w in ch.walls)


def test_moving_wall_moves_rigidly_and_gate_removal():
    p = SPHParameters(dp=0.01, rho0=1000.0, rheology=newtonian(1e-3), sound_speed=5.0, gravity=(0.0, 0.0),
                      domain=(-0.1, 0.5, -0.1, 0.5))
    gate = Wall("gate", wall_segment((0.2, 0.0), (0.2, 0.1), 0.01 / 3), velocity=(0.0, 0.5))
    sim = Simulation(p, lattice_in_box(0.0, 0.1, 0.0, 0.1, 0.01), walls=[gate])
    y0 = sim.walls.x[:, 1].copy()
    sim.run(0.05)
    np.testing.assert_allclose(sim.walls.x[:, 1], y0 + 0.5 * 0.05, atol=1e-12)
    sim.remove_wall("gate")
    assert sim.walls.n == 0
    sim.run(0.06)                                        # runs on without walls
    assert sim.wall_pairs.count == 0
