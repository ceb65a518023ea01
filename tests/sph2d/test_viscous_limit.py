"""Eq. (19)'s viscous limit 0.1 rho h^2 / eta really bounds stability.

A very viscous Newtonian fluid (eta = 100 Pa s, rho = 1000, h = 1.3 cm: the viscous limit
is 80x below the acoustic one) with random velocities in a periodic box. At the paper's
CFL = 0.5 the run is stable and the kinetic energy decays; with the viscous coefficient
raised above the limit (eq. 12: 0.4 instead of 0.1; measured threshold between 0.1 and
0.2; eq. 14: 4.0, measured threshold between 1 and 2) it blows up within 300 steps.

On a perfect lattice the paper's 0.1 has some margin for eq. (12); on a disordered one it
has none: with positions jittered by +-0.3 dp, eq. (12) at 0.1 blows up (step 80 with this
seed) and at 0.05 it is stable, while eq. (14) is stable at 0.1. The position-Verlet kick
uses the predicted velocity v_n + dt/2 a_(n-1), which is stable for a viscous mode
a = -lambda v only while lambda dt <= 1 (explicit Euler: 2); the viscous-lock case measured
lambda dt = 1.04-1.12 for eq. (12) at 0.1 once its particles had become disordered, and
runs with 0.05 (see ``verification/cases/viscous_lock.py`` and the model guide).
"""
import numpy as np
import pytest

from analytic import newtonian
from sph2d import SPHParameters, Simulation, SimulationUnstable
from sph2d.cases import lattice_in_box

DP, N = 0.01, 12


def viscous_box(momentum, factor, jitter=0.0):
    L = N * DP
    x = lattice_in_box(0, L, 0, L, DP)
    rng = np.random.default_rng(1)
    if jitter:
        x = (x + rng.uniform(-jitter, jitter, size=x.shape) * DP) % L
    v = rng.normal(0.0, 0.01, size=x.shape)
    p = SPHParameters(dp=DP, rho0=1000.0, rheology=newtonian(100.0), sound_speed=1.0, gravity=(0.0, 0.0),
                      momentum=momentum, viscous_dt_factor=factor, cfl=0.5, periodic_x=(0, L), periodic_y=(0, L))
    return Simulation(p, x, fluid_velocities=v)


@pytest.mark.parametrize("momentum", ["eq12", "eq14"])
def test_below_the_viscous_limit_is_stable(momentum):
    sim = viscous_box(momentum, 0.1)
    assert sim.dt_limits["viscous"] < 0.02 * sim.dt_limits["acoustic"]
    sim.advance(300)
    ke = sim.diagnostics["kinetic_energy"]
    assert ke[-1] < 0.2 * ke[0]
    assert np.all(np.diff(ke) <= 1e-12 * ke[0])      # viscosity only dissipates


@pytest.mark.parametrize("momentum, factor", [("eq12", 0.4), ("eq14", 4.0)])
def test_above_the_viscous_limit_goes_unstable(momentum, factor):
    sim = viscous_box(momentum, factor)
    with pytest.raises(SimulationUnstable):
        sim.advance(300)


@pytest.mark.parametrize("momentum, factor, stable", [("eq12", 0.1, False), ("eq12", 0.05, True),
                                                      ("eq14", 0.1, True)])
def test_the_paper_limit_on_a_disordered_lattice(momentum, factor, stable):
    sim = viscous_box(momentum, factor, jitter=0.3)
    if stable:
        sim.advance(600)
        ke = sim.diagnostics["kinetic_energy"]
        assert ke[-1] < ke[0]
    else:
        with pytest.raises(SimulationUnstable):
            sim.advance(600)
