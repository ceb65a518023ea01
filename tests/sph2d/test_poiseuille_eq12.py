"""Eq. (12) where it is meaningful: Newtonian plane Poiseuille flow at h = 2 dp.

Eq. (12)'s Cleary/Monaghan viscous term returns c times the shear Laplacian on a square
lattice, c a lattice sum fixed by h/dp (tests/sph2d/test_viscous_operators.py): at fixed
h/dp it does NOT converge to the exact Laplacian, so the steady channel flows 1/c times
too fast. This test checks that prediction, not a pretended convergence to the exact
profile: channel |y| < 1 m, mu = 1 Pa s, rho = 1, G = 1 Pa/m (u = (1 - y^2)/2), cubic
spline, h = 2 dp (c = 0.964, 1/c = 1.0375), 4 wall layers with Morris extrapolation,
run 2 s (two viscous times b^2/nu) from the exact profile. The least-squares ratio
u_SPH / u_exact, measured: 1.0516 (20 across), 1.0409 (40 across), tending to 1/c as the
near-wall error shrinks (|ratio - 1/c| = 0.014, 0.0034: order ~2). Bounds: within 1 %
of 1/c at 40 across (3x the measured 0.34 %), the gap to 1/c at least halves from 20 to
40 across (first order, the wall treatment's), and -- the control that shows the bias is
real -- the ratio stays above 1.02 at both resolutions.
"""
import math

import numpy as np
import pytest

from analytic import newtonian
from sph2d import SPHParameters, Simulation
from sph2d.cases import poiseuille_channel
from sph2d.kernels import KERNELS

H_FACTOR, KERNEL = 2.0, "cubic_spline"


def cleary_lattice_factor(kernel, h_factor):
    """c = eq. (12)'s viscous term applied to u = -y^2/2 (Laplacian -1) at a lattice point
    (dp = 1), divided by the exact -1 (same sum as in test_viscous_operators.py)."""
    h = h_factor
    g = np.arange(-6, 7, dtype=float)
    X, Y = (a.ravel() for a in np.meshgrid(g, g))
    keep = (X ** 2 + Y ** 2) > 0
    X, Y = X[keep], Y[keep]
    r = np.hypot(X, Y)
    F = KERNELS[kernel].gradient_factor(r, h)
    return float(-np.sum(8.0 * (Y ** 2 / 2) * (-X) / (r * r + 0.01 * h * h) * F * (-X)))


def steady_ratio(n_across):
    channel = poiseuille_channel(n_across, 1.0, length_cells=math.ceil(6 * H_FACTOR) + 1,
                                 wall_layers=math.ceil(2 * H_FACTOR))
    params = SPHParameters(dp=2.0 / n_across, rho0=1.0, rheology=newtonian(1.0), sound_speed=5.0,
                           gravity=(1.0, 0.0), momentum="eq12", kernel=KERNEL, h_factor=H_FACTOR,
                           boundary_stiffness=0.25, periodic_x=channel.periodic_x, domain=channel.domain)
    y0 = channel.fluid_positions[:, 1]
    v0 = np.zeros_like(channel.fluid_positions)
    v0[:, 0] = 0.5 * (1.0 - y0 ** 2)
    sim = Simulation(params, channel.fluid_positions, walls=channel.walls, fluid_velocities=v0)
    sim.run(2.0)
    snap = sim.snapshot()
    y, u = snap["positions"][:, 1], snap["velocities"][:, 0]
    exact = 0.5 * (1.0 - y ** 2)
    return float(np.dot(u, exact) / np.dot(exact, exact))


def test_eq12_channel_flows_at_the_lattice_predicted_speed():
    predicted = 1.0 / cleary_lattice_factor(KERNEL, H_FACTOR)
    assert predicted == pytest.approx(1.0375, abs=1e-3)
    ratios = {n: steady_ratio(n) for n in (20, 40)}
    gaps = {n: abs(r - predicted) for n, r in ratios.items()}
    assert gaps[40] < 0.01, ratios
    assert gaps[40] < 0.5 * gaps[20], ratios
    assert min(ratios.values()) > 1.02, ratios
