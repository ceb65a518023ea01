"""Kernel moments (hypothesis properties over h/dp and lattice jitter), for every kernel.

Tolerances: the continuous normalisation is exact up to quadrature (1e-10). Lattice sums
are not exact at finite h/dp: for h/dp in [1.2, 2.0] every kernel's sum_j V_j W_ij and
sum_j V_j (x_j - x_i) (x) grad_i W_ij deviate from 1 and I by at most ~4 % on a square
lattice (measured, the first: Wendland C2 1.8 % at h/dp = 1.2, 1.05 % at 1.3; Wendland C4
1.3 / 0.85 %; cubic spline < 0.5 %; the second: C2 3.6 / 2.6 %, C4 2.2 / 1.6 %);
5 % is the bound. A jitter of amplitude a dp moves them by O(a): 5 % + 2 a bounds it.
"""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from sph2d.kernels import KERNELS

KERNEL_NAMES = sorted(KERNELS)


def lattice(h_over_dp, jitter, seed, dp=1.0):
    """Square lattice around the origin, particle 0 at the centre, jittered (not particle 0)."""
    n = int(math.ceil(2.0 * h_over_dp)) + 2
    g = np.arange(-n, n + 1) * dp
    X, Y = np.meshgrid(g, g)
    pts = np.column_stack([X.ravel(), Y.ravel()])
    pts = pts[np.argsort(np.hypot(pts[:, 0], pts[:, 1]), kind="stable")]
    rng = np.random.default_rng(seed)
    pts[1:] += jitter * dp * rng.uniform(-1.0, 1.0, size=pts[1:].shape)
    return pts


@pytest.mark.parametrize("name", KERNEL_NAMES)
@given(h=st.floats(0.5, 3.0))
def test_continuous_normalisation(name, h):
    kernel = KERNELS[name]
    integral = quad(lambda r: kernel.value(r, h) * 2.0 * math.pi * r, 0.0, 2.0 * h,
                    epsabs=1e-13, epsrel=1e-12, limit=200)[0]
    assert abs(integral - 1.0) < 1e-10


@pytest.mark.parametrize("name", KERNEL_NAMES)
@given(h=st.floats(0.5, 3.0), r=st.floats(0.01, 1.99))
def test_gradient_factor_is_derivative(name, h, r):
    """F r = dW/dr, checked by a central difference (relative error O(eps^2) ~ 1e-8)."""
    kernel = KERNELS[name]
    r = r * h
    eps = 1e-5 * h
    dwdr = (kernel.value(r + eps, h) - kernel.value(r - eps, h)) / (2 * eps)
    scale = abs(kernel.gradient_factor(0.5 * h, h)) * h
    assert abs(kernel.gradient_factor(r, h) * r - dwdr) < 1e-6 * scale


@pytest.mark.parametrize("name", KERNEL_NAMES)
@given(h_over_dp=st.floats(1.2, 2.0), jitter=st.floats(0.0, 0.1), seed=st.integers(0, 2**16))
def test_lattice_moments(name, h_over_dp, jitter, seed):
    kernel = KERNELS[name]
    dp = 0.01
    h = h_over_dp * dp
    pts = lattice(h_over_dp, jitter, seed, dp)
    volume = dp * dp
    rij = pts[0] - pts                      # r_i - r_j
    r = np.hypot(rij[:, 0], rij[:, 1])
    W = kernel.value(r, h)
    grad = kernel.gradient_factor(r, h)[:, None] * rij      # grad_i W_ij
    tolerance = 0.05 + 2.0 * jitter
    # zeroth moment: sum_j V_j W_ij = 1
    assert abs(volume * W.sum() - 1.0) < tolerance
    # first moment: sum_j V_j (x_j - x_i) W_ij = 0 (exact by symmetry on the lattice)
    first = volume * ((pts - pts[0]) * W[:, None]).sum(axis=0)
    assert np.all(np.abs(first) < (1e-12 + 2.0 * jitter) * h)
    # sum_j V_j (x_j - x_i) (x) grad_i W_ij = +I (the brief's -I is for x_i - x_j)
    M = volume * np.einsum("ka,kb->ab", pts - pts[0], grad)
    assert np.all(np.abs(M - np.eye(2)) < tolerance)
    if jitter == 0.0:
        assert abs(M[0, 1]) < 1e-12 and abs(M[0, 0] - M[1, 1]) < 1e-12


@pytest.mark.parametrize("name", KERNEL_NAMES)
@settings(max_examples=settings.default.max_examples // 4)  # a share of the profile's budget
@given(seed=st.integers(0, 2**16), h_factor=st.floats(1.0, 2.0), periodic=st.booleans())
def test_the_solver_pair_list_gradients_are_antisymmetric(name, seed, h_factor, periodic):
    """The pair list a Simulation builds: for each stored pair (i, j), r_ij is x_i - x_j (the
    minimum image across a periodic side), F is the kernel's gradient factor at |r_ij|, so
    grad_i W_ij = F r_ij equals minus grad_j W_ji computed afresh from the positions with the
    pair reversed; every pair within the support appears once. (A mistake in the stored
    offset, its sign, the periodic image or F fails here.)"""
    from analytic import newtonian
    from sph2d import SPHParameters, Simulation

    kernel = KERNELS[name]
    rng = np.random.default_rng(seed)
    dp, n_side = 0.01, 13                                     # the period spans >= 3 supports at h = 2 dp
    length = n_side * dp
    x = rng.uniform(0.0, length, size=(n_side ** 2, 2))
    params = SPHParameters(dp=dp, rho0=1000.0, rheology=newtonian(1e-3), sound_speed=1.0, gravity=(0.0, 0.0),
                           kernel=name, h_factor=h_factor, periodic_x=(0.0, length) if periodic else None,
                           domain=None if periodic else (-0.1, length + 0.1, -0.1, length + 0.1),
                           periodic_y=(0.0, length) if periodic else None)
    sim = Simulation(params, x)
    pos, fp, h = sim.fluid.x, sim.fluid_pairs, params.h
    first, second = fp.first[:fp.count], fp.second[:fp.count]
    reverse = pos[second] - pos[first]                         # r_ji from the positions
    if periodic:
        reverse -= length * np.round(reverse / length)
    distance = np.hypot(reverse[:, 0], reverse[:, 1])
    grad_j = kernel.gradient_factor(distance, h)[:, None] * reverse
    grad_i = fp.f[:fp.count, None] * np.column_stack([fp.rx[:fp.count], fp.ry[:fp.count]])
    assert np.allclose(grad_i, -grad_j, rtol=1e-12, atol=1e-12 * np.abs(grad_i).max())
    # every pair within the support, once
    d = pos[:, None, :] - pos[None, :, :]
    if periodic:
        d -= length * np.round(d / length)
    inside = np.triu((d ** 2).sum(-1) < kernel.support_radius(h) ** 2, k=1)
    assert fp.count == int(inside.sum())
    assert len({(min(a, b), max(a, b)) for a, b in zip(first, second)}) == fp.count