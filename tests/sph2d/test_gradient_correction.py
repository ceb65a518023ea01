"""Bonet-Lok kernel-gradient correction of the strain rate (``gradient_correction=True``).

Exact property: the corrected gradient L_i M_i^-1 differentiates every LINEAR velocity
field exactly (to round-off) wherever M_i is invertible -- on a jittered cloud, and next
to a wall with Morris extrapolation. The paper's plain gradient does not: on a lattice it
returns M v' (M = 0.974 for Wendland C2 at h = 1.3 dp), which the controls check, so the
tests can fail. The eigenvalue floor is checked against numpy's eigen-decomposition.
"""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from analytic import newtonian
from sph2d import SPHParameters, Simulation, Wall
from sph2d.cases import lattice_in_box, poiseuille_channel
from sph2d.equations import CORRECTION_MIN_EIGENVALUE, correct_velocity_gradient, floored_inverse_moment
from sph2d.kernels import KERNELS

# round-off of sums of O(50) terms of size O(1) (the moment and gradient sums)
ROUND_OFF = 1e-10


def strain_of(sim):
    f = sim.fluid
    return f.strain_rate, f.div_v, f.x


@pytest.mark.parametrize("kernel", sorted(KERNELS))
@settings(max_examples=settings.default.max_examples // 4)  # a share of the profile's budget
@given(seed=st.integers(0, 2**20), A=st.lists(st.floats(-2.0, 2.0), min_size=4, max_size=4))
def test_linear_field_exact_on_jittered_cloud(kernel, seed, A):
    """v = A x on a jittered cluster: interior particles (full support) get D = sym(A) to
    round-off. Edge particles are not checked (their M may be floored)."""
    rng = np.random.default_rng(seed)
    dp, n_side = 0.01, 14
    x = lattice_in_box(0.0, n_side * dp, 0.0, n_side * dp, dp)
    x += 0.2 * dp * rng.uniform(-1, 1, size=x.shape)
    A = np.array(A).reshape(2, 2)
    v = x @ A.T
    params = SPHParameters(dp=dp, rho0=1000.0, rheology=newtonian(1e-3), sound_speed=10.0,
                           gravity=(0.0, 0.0), kernel=kernel)
    D, div, xs = strain_of(Simulation(params, x, fluid_velocities=v))
    margin = params.support_radius + 0.2 * dp
    inner = ((xs > margin) & (xs < n_side * dp - margin)).all(axis=1)
    assert inner.sum() >= 16
    exact = np.array([A[0, 0], 0.5 * (A[0, 1] + A[1, 0]), A[1, 1]])
    scale = max(np.abs(A).max(), 1e-3)
    assert np.abs(D[inner] - exact).max() < ROUND_OFF * scale * 1e2
    assert np.abs(div[inner] - np.trace(A)).max() < ROUND_OFF * scale * 1e2


@pytest.mark.parametrize("kernel", sorted(KERNELS))
def test_linear_shear_exact_up_to_the_walls(kernel):
    """Couette profile u = y + 1 between a fixed bottom (u = 0 at y = -1) and a top moving
    at 2 m/s, 3 wall layers with Morris extrapolation: corrected shear rate 1 at EVERY
    fluid particle; the plain gradient gives the lattice factor M_yy instead (control)."""
    channel = poiseuille_channel(20, 1.0, wall_layers=3)
    bottom, top = channel.walls
    top = Wall("top", top.positions, velocity=(2.0, 0.0), particle_volume=top.particle_volume,
               no_slip_surface=top.no_slip_surface)
    v = np.zeros_like(channel.fluid_positions)
    v[:, 0] = channel.fluid_positions[:, 1] + 1.0
    rates = {}
    for correction in ("off", "strain_rate"):
        params = SPHParameters(dp=0.1, rho0=1.0, rheology=newtonian(1.0), sound_speed=1.0, gravity=(0.0, 0.0),
                               kernel=kernel, periodic_x=channel.periodic_x, domain=channel.domain,
                               gradient_correction=correction)
        sim = Simulation(params, channel.fluid_positions, walls=[bottom, top], fluid_velocities=v)
        rates[correction] = sim.fluid.shear_rate
    assert np.abs(rates["strain_rate"] - 1.0).max() < ROUND_OFF
    assert np.abs(rates["off"] - 1.0).max() > 5e-3      # 0.974 (Wendland), 1.011 (cubic)


def random_symmetric(seed, low, high):
    rng = np.random.default_rng(seed)
    angle = rng.uniform(0.0, np.pi)
    R = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    return R @ np.diag(rng.uniform(low, high, size=2)) @ R.T


@given(seed=st.integers(0, 2**20), low=st.floats(0.01, 1.5), spread=st.floats(0.0, 1.0))
def test_correction_matches_floored_inverse(seed, low, spread):
    """L M^-1 with M's eigenvalues floored at CORRECTION_MIN_EIGENVALUE, against numpy."""
    M = random_symmetric(seed, low, low + spread)
    L = np.random.default_rng(seed + 1).normal(size=(2, 2))
    w, V = np.linalg.eigh(M)
    expected = L @ (V @ np.diag(1.0 / np.maximum(w, CORRECTION_MIN_EIGENVALUE)) @ V.T)
    grad_v = L.reshape(1, 4).copy()
    inverse = np.empty((1, 3))
    floored_inverse_moment(np.array([[M[0, 0], M[0, 1], M[1, 1]]]), CORRECTION_MIN_EIGENVALUE, inverse)
    correct_velocity_gradient(inverse, grad_v)
    assert np.allclose(grad_v.reshape(2, 2), expected, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("moment", [(0.48696074107168813, 0.0, 0.4869607410716882),
                                    (0.3, 0.0, 0.3), (0.3, 1e-18, 0.3), (0.0, 0.0, 0.0), (0.2, 0.0, 0.6)])
def test_floored_inverse_of_nearly_isotropic_moments(moment):
    """Eigenvalues equal to within an ulp (a symmetric corner particle: M_xx = M_yy +- 1 ulp,
    M_xy = 0 made the eigenvector 0/0 in a laigle-a run at dp = 5 mm): finite, and the
    floored inverse of numpy's eigen-decomposition."""
    M = np.array([[moment[0], moment[1]], [moment[1], moment[2]]])
    w, V = np.linalg.eigh(M)
    expected = V @ np.diag(1.0 / np.maximum(w, CORRECTION_MIN_EIGENVALUE)) @ V.T
    inverse = np.empty((1, 3))
    floored_inverse_moment(np.array([moment]), CORRECTION_MIN_EIGENVALUE, inverse)
    assert np.allclose(inverse[0], [expected[0, 0], expected[0, 1], expected[1, 1]], rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("field, value", [("gradient_correction", "yes"), ("gradient_correction", True),
                                          ("morris_fraction", -0.1), ("morris_fraction", 1.5),
                                          ("morris_fraction", float("nan"))])
def test_bad_correction_parameters(field, value):
    with pytest.raises(ValueError, match=field):
        SPHParameters(dp=0.01, rho0=1000.0, rheology=newtonian(1e-3), sound_speed=10.0, gravity=(0.0, 0.0),
                      **{field: value})
