"""Threads never change the bits (sph2d.threads): every state array after a run on 1 and
on 2 threads is identical, for the explicit and both implicit viscous paths, eq. (12)
and eq. (14), free surfaces, single-line walls, Morris wall rows, a moving wall and a
periodic channel, a damped start and a wall removed mid-run (the gate), and the
departures' own kernels: Adami dummy walls (with the linear mirror where a wall has a
no-slip surface), the quadratic no-slip fit, delta-SPH density diffusion and particle
shifting."""
import dataclasses
import math
import os

import numba
import numpy as np
import pytest

from analytic import HerschelBulkley
from sph2d import SPHParameters, Simulation, Wall, threads
from sph2d.cases import dam_break_tank, lattice_in_box, poiseuille_channel, wall_segment

if numba.config.NUMBA_NUM_THREADS < 2:
    # A 1-core machine cannot run two threads; CI (.ci/run sets NUMBA_NUM_THREADS=2) must.
    if os.environ.get("CI"):
        raise RuntimeError("CI runs the thread tests: set NUMBA_NUM_THREADS=2 (numba has "
                           f"{numba.config.NUMBA_NUM_THREADS} thread here)")
    pytestmark = pytest.mark.skip(reason="numba has a single thread here (NUMBA_NUM_THREADS < 2); "
                                         "CI fails instead")

MUD = HerschelBulkley(19.0, 3.5, 1.0 / 3.0)
PATHS = [dict(viscous_integration="explicit"),
         dict(viscous_integration="implicit", implicit_solver="cg"),
         dict(viscous_integration="implicit", implicit_solver="pairwise")]


def mud_column(momentum, **options):
    """A 0.2 m x 0.2 m mud column in a tank with a gate (single lines at dp/3), gravity."""
    dp = 0.02
    tank = dam_break_tank(dp=dp, column_width=0.2, column_height=0.2, tank_width=1.0, tank_height=0.5)
    gate = Wall("gate", wall_segment((0.25, dp / 3), (0.25, 0.3), dp / 3))
    params = SPHParameters(dp=dp, rho0=1410.0, rheology=MUD, B=10.0, u_ref=2.0 * math.sqrt(9.81 * 0.2),
                           gravity=(0.0, -9.81), momentum=momentum, boundary_stiffness=9.81 * 0.2,
                           domain=tank.domain, **options)
    return params, tank.fluid_positions, tank.walls + [gate], None


def sheared_channel(momentum, **options):
    """A periodic HB channel with 3 Morris wall rows, the top wall moving."""
    ch = poiseuille_channel(12, 1.0, wall_layers=3)
    walls = [w if w.name != "top" else dataclasses.replace(w, velocity=(0.3, 0.0)) for w in ch.walls]
    params = SPHParameters(dp=2.0 / 12, rho0=1.0, rheology=HerschelBulkley(0.3, 0.5, 0.5), B=10.0, sound_speed=5.0,
                           gravity=(1.0, 0.0), momentum=momentum, boundary_stiffness=0.0625,
                           periodic_x=ch.periodic_x, domain=ch.domain, **options)
    rng = np.random.default_rng(4)
    v = rng.normal(0.0, 0.02, size=ch.fluid_positions.shape)
    return params, ch.fluid_positions, walls, v


def dummy_channel(momentum, **options):
    """The sheared channel on its 3 rows as dummy particles: the walls have a no-slip surface,
    so the mirrored velocity takes the linear mirror's branch (dummy_mirror = "linear")."""
    params, x, walls, v = sheared_channel(momentum, **options)
    return dataclasses.replace(params, wall_model="dummy"), x, walls, v


def fitted_channel(momentum, **options):
    """The sheared channel with the quadratic no-slip fit (no_slip_extrapolation =
    "quadratic") on its Morris rows."""
    params, x, walls, v = sheared_channel(momentum, **options)
    return dataclasses.replace(params, no_slip_extrapolation="quadratic"), x, walls, v


def dummy_column(momentum, **options):
    """A 0.2 m x 0.2 m mud column slumping in a 0.4 m wide box of 3 dummy rows at dp, with
    delta-SPH and particle shifting (wall_model = "dummy", density_diffusion = 0.1,
    shifting = 2)."""
    dp, width, height = 0.02, 0.4, 0.2
    depths = (np.arange(3) + 0.5) * dp
    xs = (np.arange(-3, int(round(width / dp)) + 3) + 0.5) * dp
    ys = (np.arange(int(round(1.5 * height / dp))) + 0.5) * dp
    rows = {"bottom": [np.column_stack([xs, np.full_like(xs, -d)]) for d in depths],
            "left": [np.column_stack([np.full_like(ys, -d), ys]) for d in depths],
            "right": [np.column_stack([np.full_like(ys, width + d), ys]) for d in depths]}
    walls = [Wall(name, np.concatenate(points), particle_volume=dp * dp) for name, points in rows.items()]
    params = SPHParameters(dp=dp, rho0=1410.0, rheology=MUD, B=10.0, u_ref=2.0 * math.sqrt(9.81 * height),
                           gravity=(0.0, -9.81), momentum=momentum, wall_model="dummy",
                           density_diffusion=0.1, shifting=2.0, **options)
    return params, lattice_in_box(0.0, 0.5 * width, 0.0, height, dp), walls, None


def run(count, builder, momentum, path):
    threads.set_threads(count)
    try:
        params, x, walls, v = builder(momentum, **path)
        sim = Simulation(params, x, walls=walls, fluid_velocities=v)
        if builder is mud_column:
            sim.relax(n_steps=10)
            sim.remove_wall("gate")
        sim.advance(15)
        return sim.state()
    finally:
        threads.set_threads(1)


COMBINATIONS = [  # every kernel: both momentum forms, Cleary and stress-form walls, Morris rows, both solvers
    ("mud-column", "eq12", 0), ("mud-column", "eq14", 1), ("mud-column", "eq14", 2),
    ("sheared-channel", "eq14", 0), ("sheared-channel", "eq12", 1), ("sheared-channel", "eq12", 2),
    ("dummy-column", "eq14", 0), ("dummy-column", "eq14", 1), ("dummy-column", "eq12", 2),
    ("dummy-channel", "eq14", 0), ("dummy-channel", "eq14", 1),
    ("fitted-channel", "eq14", 0), ("fitted-channel", "eq14", 1),
]


@pytest.mark.parametrize("case, momentum, path", COMBINATIONS)
def test_one_and_two_threads_give_the_same_bits(case, momentum, path):
    builder = {"mud-column": mud_column, "sheared-channel": sheared_channel, "dummy-column": dummy_column,
               "dummy-channel": dummy_channel, "fitted-channel": fitted_channel}[case]
    serial = run(1, builder, momentum, PATHS[path])
    threaded = run(2, builder, momentum, PATHS[path])
    assert serial.keys() == threaded.keys()
    for key in serial:
        assert np.array_equal(serial[key], threaded[key]), key
