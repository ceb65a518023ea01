"""The particle-row zig-zag u = A (-1)^row ("odd-even" mode) and eq. (14).

Exact property: on a square lattice every difference-form gradient of the zig-zag
vanishes (the rows above and below a particle carry the same velocity), so eq. (14)'s
two-pass viscous term (gradient, then divergence) returns exactly zero for it, with or
without the kernel-gradient correction: nothing damps the mode, and in a long channel run
it grows out of noise. With ``morris_fraction = 1`` the compact Morris operator takes the
div(eta grad v) part and damps it: measured a / u = -3.43 nu/dp^2 (Wendland C2) and
-3.13 nu/dp^2 (cubic spline) at every particle (the continuum Laplacian of the mode is
-pi^2 nu/dp^2). Bounds: |a| below round-off (1e-12 nu/dp^2 |u|) without Morris; with it,
a / u < -2 nu/dp^2 at every particle, i.e. the mode decays within 0.5 dp^2/nu, faster than
viscosity diffuses momentum over one particle spacing.
"""
import numpy as np
import pytest

from analytic import newtonian
from sph2d import SPHParameters, Simulation
from sph2d.cases import lattice_in_box
from sph2d.kernels import KERNELS

DP, L, NU, AMPLITUDE = 0.05, 1.0, 1.0, 0.01


@pytest.mark.parametrize("kernel", sorted(KERNELS))
@pytest.mark.parametrize("gradient_correction", ["off", "stress"])
def test_zigzag_invisible_to_two_pass_and_damped_by_morris(kernel, gradient_correction):
    x = lattice_in_box(0.0, L, 0.0, L, DP)
    rows = np.round(x[:, 1] / DP - 0.5).astype(int)
    v = np.zeros_like(x)
    v[:, 0] = AMPLITUDE * (-1.0) ** rows
    rates = {}
    for fraction in (0.0, 1.0):
        params = SPHParameters(dp=DP, rho0=1.0, rheology=newtonian(NU), sound_speed=1.0, gravity=(0.0, 0.0),
                               momentum="eq14", kernel=kernel, periodic_x=(0.0, L), periodic_y=(0.0, L),
                               gradient_correction=gradient_correction, morris_fraction=fraction)
        f = Simulation(params, x, fluid_velocities=v).fluid
        assert np.abs(f.acceleration[:, 1]).max() < 1e-12 * NU / DP ** 2 * AMPLITUDE
        rates[fraction] = f.acceleration[:, 0] / f.v[:, 0] * DP ** 2 / NU
    assert np.abs(rates[0.0]).max() < 1e-12
    assert rates[1.0].max() < -2.0
