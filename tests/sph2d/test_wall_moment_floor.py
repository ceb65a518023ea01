"""The one-sided wall moment M_w is inverted with its singular-value ratio floored
(sph2d.boundaries.WALL_MOMENT_MIN_SINGULAR_RATIO).

Why it matters: a wall particle at a flow's tip sees one or two fluid particles, so its
M_w is nearly rank one. Inverted as it stood, it amplified the velocity gradient without
bound, and with implicit viscosity (acoustic dt, the explicit part of eq. 14's wall stress)
that flung a particle at 4-5 m/s in viscous-lock at dp = 6 mm (docs/model_guide.md).
"""
import numpy as np
import pytest
from analytic import newtonian

from sph2d.boundaries import WALL_MOMENT_MIN_SINGULAR_RATIO, _wall_stress_from_sums

RATIO = WALL_MOMENT_MIN_SINGULAR_RATIO
LAW = newtonian(2.0)
SUMS = np.array([[0.3, -1.2], [0.8, 0.4]])


def wall_gradient(gradient_sums, moment):
    """L_w (2 x 2), tau_w and eta_w from one wall particle's gradient sums G and moment M."""
    tau, eta, grad = np.zeros((1, 3)), np.zeros(1), np.zeros((1, 4))
    _wall_stress_from_sums(np.reshape(gradient_sums, (1, 4)), np.reshape(moment, (1, 4)),
                           LAW.tau_c, LAW.K, LAW.n, 10.0, tau, eta, grad)
    return grad[0].reshape(2, 2), tau[0], eta[0]


def floored_pseudo_inverse(moment):
    """V diag(s / max(s^2, (RATIO s_max)^2)) U^T: the inverse where s_min >= RATIO s_max."""
    u, s, vt = np.linalg.svd(moment)
    floor = RATIO * s[0]
    return vt.T @ np.diag(s / np.maximum(s * s, floor * floor)) @ u.T


def moment_with(singular_values, seed):
    rng = np.random.default_rng(seed)
    q1, _ = np.linalg.qr(rng.normal(size=(2, 2)))
    q2, _ = np.linalg.qr(rng.normal(size=(2, 2)))
    return q1 @ np.diag(singular_values) @ q2


@pytest.mark.parametrize("singular_values", [(0.55, 0.17), (0.055, 0.0044)])
@pytest.mark.parametrize("seed", range(3))
def test_a_well_conditioned_moment_is_inverted_exactly(singular_values, seed):
    """A wall under a flow (0.55 / 0.17, viscous-lock at dp = 6 mm) and the deepest row of
    open-channel-hb's dummy bed, which sees a sliver of fluid (0.055 / 0.0044, ratio 0.08):
    L_w = G M^-1 to round-off, as before the floor."""
    moment = moment_with(singular_values, seed)
    sums = np.random.default_rng(100 + seed).normal(size=(2, 2))
    grad, _, _ = wall_gradient(sums, moment)
    np.testing.assert_allclose(grad, sums @ np.linalg.inv(moment), rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("small", [1e-9, 1e-4, 0.01, 0.0249])
def test_a_nearly_rank_one_moment_is_damped_not_amplified(small):
    """One direction nearly unseen (s_min < RATIO s_max): the gradient follows the floored
    pseudo-inverse, never amplified beyond 1 / (RATIO s_max); the plain inverse amplifies by
    1 / s_min."""
    moment = moment_with([0.5, small], 7)
    grad, _, _ = wall_gradient(SUMS, moment)
    np.testing.assert_allclose(grad, SUMS @ floored_pseudo_inverse(moment), rtol=1e-9, atol=1e-12)
    assert np.linalg.norm(grad, 2) <= np.linalg.norm(SUMS, 2) / (RATIO * 0.5) * (1 + 1e-12)
    if small < 1e-3:
        assert np.linalg.norm(SUMS @ np.linalg.inv(moment), 2) > 100 * np.linalg.norm(grad, 2)


def test_the_floor_is_continuous():
    """No jump where s_min / s_max crosses the floor."""
    below, _, _ = wall_gradient(SUMS, moment_with([0.5, 0.5 * RATIO * (1 - 1e-9)], 3))
    above, _, _ = wall_gradient(SUMS, moment_with([0.5, 0.5 * RATIO * (1 + 1e-9)], 3))
    np.testing.assert_allclose(below, above, rtol=1e-7)


def test_a_wall_particle_without_fluid_carries_nothing():
    grad, tau, eta = wall_gradient(np.zeros((2, 2)), np.zeros((2, 2)))
    assert not grad.any() and not tau.any() and eta == 0.0
