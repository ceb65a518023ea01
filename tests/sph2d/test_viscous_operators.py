"""The viscous operators of eq. (12) and eq. (14) against the exact Laplacian, and their
known lattice bias predicted independently from kernel lattice sums.

A Newtonian shear wave u = sin(k y), v = 0 (nu = 1 m^2/s) on an 80 x 80 periodic lattice:
the exact viscous acceleration is -k^2 sin(k y). One force evaluation (rho = rho0, so no
pressure). On a square lattice each SPH operator returns c * (exact) where c is a lattice
sum that tends to 1 only as h/dp grows (at fixed h/dp it does NOT converge with dp):

* eq. (12), Cleary/Monaghan term: c = sum_j V_j 8 (y_j^2/2) x_ij^2 F_ij / (r^2 + 0.01 h^2)
  (the term applied to u = -y^2/2 at the origin): 0.80 / 0.95 for Wendland C2 at h = 1.3 /
  2 dp, 0.86 / 0.96 for the cubic spline, 0.69 / 0.93 for Wendland C4 (narrower at the same
  h: its second moment is 0.76 of C2's, so it needs a wider h for the same lattice sums);
* eq. (14), gradient then divergence: c = M_yy^2 with M_yy = sum_j V_j (y_j - y_i) dW/dy_i
  for the paper's plain sums (``gradient_correction="off"``); c = M_yy with the
  Bonet-Lok corrected strain rate only (``"strain_rate"``: the first pass is exact, the
  divergence keeps its lattice factor); c = 1 with ``"stress"`` (the divergence's
  pair-averaged corrected gradient is M_yy^-1 grad W on a uniform lattice), with or
  without Morris' compact part (``morris_fraction``; corrected, it also sums to 1).

The wave's own smoothing error is O((k h)^2) (k h = 0.10-0.16): measured at most
0.32 (k h)^2 (eq. 14, whose two passes smooth twice; eq. 12 below 0.1 %), so the solver
must match the lattice prediction to 0.2 % + 0.5 (k h)^2; and at h = 2 dp
every operator must be within 6 % of the exact Laplacian (measured 0.8-5.3 %), eq. (12) with
Wendland C4 within 8 % (its lattice factor there is 0.926, measured 0.925; eq. 14 with C4
0.1-0.8 % off).
"""
import math

import numpy as np
import pytest

from analytic import newtonian
from sph2d import SPHParameters, Simulation
from sph2d.cases import lattice_in_box
from sph2d.kernels import KERNELS

N, L = 80, 1.0
DP = L / N
K = 2.0 * math.pi / L
WIDE_KERNEL_BOUND = {"wendland_c4": 0.08}
"""At h = 2 dp, |c - 1| <= 6 % for every kernel and operator except those named here, whose
eq. (12) lattice factor is further from 1 at that h (see the module docstring)."""


def lattice_prediction(kernel, momentum, h_factor, gradient_correction="off"):
    h = h_factor * DP
    g = np.arange(-6, 7) * DP
    X, Y = np.meshgrid(g, g)
    X, Y = X.ravel(), Y.ravel()
    keep = (X ** 2 + Y ** 2) > 0
    X, Y = X[keep], Y[keep]
    r = np.hypot(X, Y)
    F = KERNELS[kernel].gradient_factor(r, h)
    volume = DP * DP
    if momentum == "eq12":
        # u = -y^2/2 (Laplacian -1) at the origin: v_ij . r_ij = (Y^2/2)(-X), grad_i W = F (-X, -Y)
        return -np.sum(volume * 8.0 * (Y ** 2 / 2) * (-X) / (r * r + 0.01 * h * h) * F * (-X))
    # M_yy = sum_j V_j (y_j - y_i) (grad_i W_ij)_y with y_i = 0, grad_i W_ij = F (0 - Y)
    M_yy = np.sum(volume * Y * F * (-Y))
    return {"off": M_yy ** 2, "strain_rate": M_yy, "stress": 1.0}[gradient_correction]


@pytest.mark.parametrize("kernel", sorted(KERNELS))
@pytest.mark.parametrize("momentum", ["eq12", "eq14"])
@pytest.mark.parametrize("h_factor", [1.3, 2.0])
@pytest.mark.parametrize("gradient_correction, morris_fraction",
                         [("off", 0.0), ("strain_rate", 0.0), ("stress", 0.0), ("stress", 1.0)])
def test_shear_wave_viscous_acceleration(kernel, momentum, h_factor, gradient_correction, morris_fraction):
    x = lattice_in_box(0.0, L, 0.0, L, DP)
    v = np.zeros_like(x)
    v[:, 0] = np.sin(K * x[:, 1])
    params = SPHParameters(dp=DP, rho0=1.0, rheology=newtonian(1.0), sound_speed=1.0, gravity=(0.0, 0.0),
                           momentum=momentum, kernel=kernel, h_factor=h_factor,
                           periodic_x=(0.0, L), periodic_y=(0.0, L), gradient_correction=gradient_correction,
                           morris_fraction=morris_fraction)
    f = Simulation(params, x, fluid_velocities=v).fluid
    exact = -K * K * np.sin(K * f.x[:, 1])
    ratio = np.dot(f.acceleration[:, 0], exact) / np.dot(exact, exact)
    shape_error = np.abs(f.acceleration[:, 0] - ratio * exact).max() / np.abs(exact).max()
    assert shape_error < 1e-6                          # a pure multiple of the exact profile
    assert np.abs(f.acceleration[:, 1]).max() < 1e-9 * K * K
    kh = K * h_factor * DP
    assert abs(ratio - lattice_prediction(kernel, momentum, h_factor, gradient_correction)) < 0.002 + 0.5 * kh ** 2
    if h_factor == 2.0:
        bound = WIDE_KERNEL_BOUND.get(kernel, 0.06) if momentum == "eq12" else 0.06
        assert abs(ratio - 1.0) < bound
