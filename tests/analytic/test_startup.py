"""FiPy start-up solver: exact Newtonian series, free acceleration, regularised steady state.

Each FiPy run costs a few seconds (FiPy rebuilds its matrices in Python at every
solve), so the cases are few and each checks several things. The convergence study
behind the tolerances is benchmarks/startup_convergence.py.
"""
import math

import numpy as np
import pytest

from analytic import HerschelBulkley, newtonian, open_channel_velocity, poiseuille_velocity
from analytic.startup import (
    regularised_open_channel_velocity,
    regularised_poiseuille_velocity,
    regularised_shear_rate,
    startup_open_channel,
    startup_poiseuille,
)

G_EARTH = 9.81
MATERIAL_A = HerschelBulkley(tau_c=19.0, K=3.5, n=1.0 / 3.0)
RHO_A = 1410.0
B_PAPER = 10.0  # s, the paper's Papanastasiou parameter


def newtonian_layer_series(s, t, *, thickness, forcing, mu, rho, terms=4000):
    """Exact start-up of a Newtonian layer, wall at s = 0, stress-free at s = L (sine series).

    u = F/mu (L s - s^2/2) - sum_k 2F/(mu L k_j^3) sin(k_j s) exp(-k_j^2 mu t/rho),
    k_j = (2j+1) pi/(2L): the steady profile minus its decaying projection on the modes.
    """
    steady = forcing / mu * (thickness * s - s * s / 2)
    j = np.arange(terms)[:, None]
    wavenumber = (2 * j + 1) * np.pi / (2 * thickness)
    modes = 2 * forcing / (mu * thickness * wavenumber**3) * np.sin(wavenumber * s) * np.exp(
        -wavenumber**2 * mu / rho * t)
    return steady - modes.sum(axis=0)


def test_series_reference_is_at_rest_initially():
    """The reference itself: 4000 terms reproduce u(s, 0) = 0 (truncation ~ 1/terms^2)."""
    s = np.linspace(0.0, 0.01, 11)
    at_rest = newtonian_layer_series(s, 0.0, thickness=0.01, forcing=100.0, mu=0.1, rho=1000.0)
    assert np.max(np.abs(at_rest)) < 1e-6 * 100.0 * 0.01**2 / (2 * 0.1)


def test_newtonian_open_channel_startup_matches_fourier_series():
    depth, mu, rho = 0.01, 0.1, 1000.0  # viscous time rho h^2/mu = 1 s
    slope = math.asin(100.0 / (rho * G_EARTH))  # forcing rho g sin(theta) = 100 Pa/m
    z = np.linspace(0.0, depth, 41)
    times = np.array([0.05, 0.2, 1.0])
    u = startup_open_channel(z, times, depth=depth, slope=slope, rho=rho, rheology=newtonian(mu), B=1.0,
                             n_cells=50, dt=0.01)
    scale = 100.0 * depth**2 / (2 * mu)  # steady surface velocity
    for profile, t in zip(u, times):
        exact = newtonian_layer_series(z, t, thickness=depth, forcing=100.0, mu=mu, rho=rho)
        # second order in space and time; measured <= 3e-4 at n_cells = 50, dt = 0.01 s
        # (the convergence study): 1e-3 of the surface velocity
        assert np.max(np.abs(profile - exact)) < 1e-3 * scale, t
    # by t = 1 s (2.5 e-folding times of the slowest mode) the layer has made most of
    # its way to the steady parabola, the series' t -> infinity limit
    steady = open_channel_velocity(z, depth=depth, slope=slope, rho=rho, rheology=newtonian(mu))
    assert 0.9 * steady[-1] < u[-1][-1] < steady[-1]


def test_herschel_bulkley_poiseuille_early_free_acceleration_and_late_steady_state():
    """Material A between walls 4 cm apart, G b = 3 tau_c, B = 10 s (paper's value)."""
    b = 0.02
    G = 3.0 * MATERIAL_A.tau_c / b
    wall_rate = ((G * b - MATERIAL_A.tau_c) / MATERIAL_A.K) ** 3
    viscous_time = RHO_A * b**2 * wall_rate / (G * b)  # ~12.7 s with the wall's secant viscosity
    y = np.linspace(-b, b, 41)
    early = 1e-5  # s; wall layer sqrt(nu t) = 1.2 mm with nu = B tau_c / rho = 0.135 m^2/s
    times = np.array([early, 30.0 * viscous_time])
    u = startup_poiseuille(y, times, G=G, half_width=b, rho=RHO_A, rheology=MATERIAL_A, B=B_PAPER, n_cells=100)
    # early: beyond the wall layers the forcing accelerates the material freely, u = G t / rho
    # (exact for any rheology). The centre half is >= 1 cm = 8.6 sqrt(nu t) from the walls,
    # where a Stokes layer's deficit is ~ erfc(4.3) (1 + 2 * 4.3^2) ~ 4e-8: rtol 1e-6
    centre = np.abs(y) < 0.5 * b
    np.testing.assert_allclose(u[0, centre], G * early / RHO_A, rtol=1e-6)
    assert np.all(u[0] <= G * early / RHO_A * (1 + 1e-9)) and u[0, 0] == 0.0 and u[0, -1] == 0.0
    # late: the regularised steady profile, integrated independently (quad of the
    # regularised shear rate); measured 2.2e-4 of u_max at 100 cells, second order
    steady = regularised_poiseuille_velocity(y, G=G, half_width=b, rheology=MATERIAL_A, B=B_PAPER)
    assert np.max(np.abs(u[1] - steady)) < 1e-3 * steady.max()
    # the regularised and exact HB steady profiles differ by 1.7e-4 of u_max at B = 10 s
    exact = poiseuille_velocity(y, G=G, half_width=b, rheology=MATERIAL_A)
    assert np.max(np.abs(steady - exact)) < 1e-3 * exact.max()
    np.testing.assert_allclose(u[1], u[1][::-1], rtol=0, atol=1e-14 * steady.max())  # symmetric


def test_bingham_open_channel_late_time_reaches_regularised_steady_state():
    rheology = HerschelBulkley(tau_c=10.0, K=0.5, n=1.0)
    rho, slope, depth, B = 1200.0, 0.3, 0.01, 20.0
    forcing = rho * G_EARTH * math.sin(slope)  # bed stress 3.5 tau_c
    viscous_time = rho * depth**2 / rheology.K  # 0.24 s
    z = np.linspace(0.0, depth, 21)
    u = startup_open_channel(z, 20.0 * viscous_time, depth=depth, slope=slope, rho=rho, rheology=rheology, B=B,
                             n_cells=100)
    steady = regularised_open_channel_velocity(z, depth=depth, slope=slope, rho=rho, rheology=rheology, B=B)
    # second order in space at 100 cells: same accuracy class as the Poiseuille case
    assert np.max(np.abs(u - steady)) < 1e-3 * steady.max()
    exact = open_channel_velocity(z, depth=depth, slope=slope, rho=rho, rheology=rheology)
    assert np.max(np.abs(steady - exact)) < 5e-3 * exact.max()  # regularisation at B = 20 s
    assert forcing * depth / rheology.tau_c == pytest.approx(3.5, abs=0.05)


def test_shear_thickening_power_law_starts_from_zero_viscosity():
    """n = 1.5, tau_c = 0: viscosity vanishes at rest; late time is the exact profile."""
    rheology = HerschelBulkley(tau_c=0.0, K=0.2, n=1.5)
    rho, slope, depth = 1000.0, 0.2, 0.01
    z = np.linspace(0.0, depth, 21)
    exact = open_channel_velocity(z, depth=depth, slope=slope, rho=rho, rheology=rheology)
    wall_rate = (rho * G_EARTH * math.sin(slope) * depth / rheology.K) ** (1 / rheology.n)
    viscous_time = rho * depth**2 * wall_rate / (rho * G_EARTH * math.sin(slope) * depth)
    times = np.array([0.0, 30.0 * viscous_time, 0.5 * viscous_time])  # any order
    u = startup_open_channel(z, times, depth=depth, slope=slope, rho=rho, rheology=rheology, B=1.0, n_cells=100)
    assert u.shape == (3, 21)
    assert np.all(u[0] == 0.0)
    assert np.max(np.abs(u[1] - exact)) < 1e-3 * exact.max()  # second order at 100 cells
    assert np.all(u[2] < u[1] + 1e-12) and np.all(u[2][1:] > 0.0)  # still accelerating


def test_regularised_shear_rate_inverts_the_law():
    stress = np.array([0.0, 1.0, 18.9, 19.0, 19.1, 50.0, 1e4])
    rate = regularised_shear_rate(stress, rheology=MATERIAL_A, B=B_PAPER)
    carried = np.where(rate > 0, MATERIAL_A.viscosity(rate, B=B_PAPER) * rate, 0.0)
    np.testing.assert_allclose(carried, stress, rtol=1e-13)
    # far above yield the regularisation is invisible: gamma = ((tau - tau_c)/K)^(1/n)
    assert rate[-1] == pytest.approx(((1e4 - 19.0) / 3.5) ** 3, rel=1e-12)
    # well below yield the material creeps with eta ~ B tau_c
    assert rate[1] == pytest.approx(1.0 / (B_PAPER * 19.0), rel=0.05)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(G=-1.0), "G"),
        (dict(half_width=0.0), "half_width"),
        (dict(rho=math.nan), "rho"),
        (dict(B=0.0), "B"),
        (dict(n_cells=2), "n_cells"),
        (dict(n_cells=10.5), "n_cells"),
        (dict(dt=-1.0), "dt"),
        (dict(t=[-1.0, 1.0]), "t"),
        (dict(y=0.5), "y"),
        (dict(picard_tolerance=0.0), "picard_tolerance"),
        (dict(max_picard_sweeps=0), "max_picard_sweeps"),
        (dict(rheology=HerschelBulkley(0.0, 1.0, 0.5)), "tau_c"),
    ],
)
def test_startup_invalid_arguments_raise_before_solving(kwargs, field):
    arguments = dict(y=0.0, t=1.0, G=1.0, half_width=0.1, rho=1000.0, rheology=MATERIAL_A, B=10.0)
    arguments.update(kwargs)
    y, t = arguments.pop("y"), arguments.pop("t")
    with pytest.raises(ValueError, match=field):
        startup_poiseuille(y, t, **arguments)


def test_open_channel_invalid_arguments():
    with pytest.raises(ValueError, match="slope"):
        startup_open_channel(0.0, 1.0, depth=0.1, slope=0.0, rho=1000.0, rheology=MATERIAL_A, B=10.0)
    with pytest.raises(ValueError, match="z"):
        startup_open_channel(0.2, 1.0, depth=0.1, slope=0.2, rho=1000.0, rheology=MATERIAL_A, B=10.0)
