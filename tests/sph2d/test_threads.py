"""Threads never change the bits (sph2d.threads): every state array after a run on 1 and
on 2 threads is identical, for the explicit and both implicit viscous paths, eq. (12)
and eq. (14), free surfaces, single-line walls, Morris wall rows, a moving wall and a
periodic channel, a damped start and a wall removed mid-run (the gate)."""
import dataclasses
import math

import numba
import numpy as np
import pytest

from analytic import HerschelBulkley
from sph2d import SPHParameters, Simulation, Wall, threads
from sph2d.cases import dam_break_tank, poiseuille_channel, wall_segment

pytestmark = pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="numba has a single thread here")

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
]


@pytest.mark.parametrize("case, momentum, path", COMBINATIONS)
def test_one_and_two_threads_give_the_same_bits(case, momentum, path):
    builder = {"mud-column": mud_column, "sheared-channel": sheared_channel}[case]
    serial = run(1, builder, momentum, PATHS[path])
    threaded = run(2, builder, momentum, PATHS[path])
    assert serial.keys() == threaded.keys()
    for key in serial:
        assert np.array_equal(serial[key], threaded[key]), key
