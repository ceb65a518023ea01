"""Steady HB plane Poiseuille flow: quadrature, force balance, Newtonian parabola."""
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import integrate

from analytic import (
    HerschelBulkley,
    newtonian,
    poiseuille_flux,
    poiseuille_plug_half_width,
    poiseuille_velocity,
    poiseuille_wall_shear_rate,
    poiseuille_wall_shear_stress,
)

yield_stresses = st.one_of(st.just(0.0), st.floats(1e-3, 1e3))  # none, or a physical one
consistencies = st.floats(1e-3, 1e3)
flow_indices = st.floats(0.15, 3.0)
half_widths = st.floats(1e-4, 1.0)
# G b / tau_c: from just above the yield threshold to fully sheared
wall_stress_ratios = st.floats(1.0 + 1e-6, 1e5)


def gradient_for(ratio, *, half_width, rheology):
    """G such that the wall stress G b is ratio * tau_c (or a fixed G b = 10 Pa without yield stress)."""
    wall_stress = ratio * rheology.tau_c if rheology.tau_c > 0 else 10.0
    return wall_stress / half_width


@given(tau_c=yield_stresses, K=consistencies, n=flow_indices, b=half_widths, ratio=wall_stress_ratios)
def test_flux_equals_quadrature_of_profile(tau_c, K, n, b, ratio):
    rheology = HerschelBulkley(tau_c, K, n)
    G = gradient_for(ratio, half_width=b, rheology=rheology)
    plug = poiseuille_plug_half_width(G=G, half_width=b, rheology=rheology)
    profile = lambda y: poiseuille_velocity(y, G=G, half_width=b, rheology=rheology)
    sheared, _ = integrate.quad(profile, plug, b, epsabs=0.0, epsrel=1e-11)
    expected = 2.0 * (sheared + plug * profile(0.0))  # symmetric; rigid plug in the middle
    # quad at 1e-11 relative on a smooth integrand: 1e-8 leaves margin for small n
    assert poiseuille_flux(G=G, half_width=b, rheology=rheology) == pytest.approx(expected, rel=1e-8)


@given(tau_c=yield_stresses, K=consistencies, n=flow_indices, b=half_widths, ratio=wall_stress_ratios)
def test_wall_shear_stress_balances_driving_gradient(tau_c, K, n, b, ratio):
    """The rheology at the profile's wall shear rate carries G b (force balance of the gap)."""
    rheology = HerschelBulkley(tau_c, K, n)
    G = gradient_for(ratio, half_width=b, rheology=rheology)
    assert poiseuille_wall_shear_stress(G=G, half_width=b, rheology=rheology) == pytest.approx(G * b, rel=1e-12)
    # the wall shear rate is the profile's slope at the wall (one-sided difference,
    # dy = 1e-6 of the sheared width: truncation O(dy) ~ 1e-6 relative, 1e-4 allowed)
    plug = poiseuille_plug_half_width(G=G, half_width=b, rheology=rheology)
    dy = 1e-6 * (b - plug)
    u_near_wall = poiseuille_velocity(b - dy, G=G, half_width=b, rheology=rheology)
    rate = poiseuille_wall_shear_rate(G=G, half_width=b, rheology=rheology)
    assert u_near_wall / dy == pytest.approx(rate, rel=1e-4)


@given(mu=st.floats(1e-3, 1e3), G=st.floats(1e-2, 1e5), b=half_widths, fraction=st.floats(-1.0, 1.0))
def test_newtonian_parabola(mu, G, b, fraction):
    y = fraction * b
    u = poiseuille_velocity(y, G=G, half_width=b, rheology=newtonian(mu))
    # exact closed forms: round-off only (absolute scale u_max for points near the walls)
    assert u == pytest.approx(G * (b**2 - y**2) / (2 * mu), rel=1e-12, abs=1e-14 * G * b**2 / mu)
    assert poiseuille_flux(G=G, half_width=b, rheology=newtonian(mu)) == pytest.approx(2 * G * b**3 / (3 * mu), rel=1e-12)


def test_bingham_profile_has_plug_and_no_flow_below_yield():
    rheology = HerschelBulkley(tau_c=10.0, K=1.0, n=1.0)
    b = 0.01
    G = 4.0 * rheology.tau_c / b  # plug half-width b/4
    y = np.linspace(-b, b, 201)
    u = poiseuille_velocity(y, G=G, half_width=b, rheology=rheology)
    plug = np.abs(y) <= b / 4
    assert np.all(u[plug] == u[100]) and u[0] == 0.0 and u[-1] == 0.0
    # Bingham: outside the plug u = G/(2K) ((b - y_p)^2 - (|y| - y_p)^2)
    y_p = b / 4
    np.testing.assert_allclose(u[~plug], G / 2 * ((b - y_p) ** 2 - (np.abs(y[~plug]) - y_p) ** 2), rtol=1e-12)
    stuck = poiseuille_velocity(y, G=0.9 * rheology.tau_c / b, half_width=b, rheology=rheology)
    assert np.all(stuck == 0.0)
    assert poiseuille_flux(G=0.9 * rheology.tau_c / b, half_width=b, rheology=rheology) == 0.0
    assert poiseuille_wall_shear_stress(G=0.9 * rheology.tau_c / b, half_width=b, rheology=rheology) == pytest.approx(
        0.9 * rheology.tau_c)


@pytest.mark.parametrize(
    "call, field",
    [
        (lambda r: poiseuille_velocity(0.0, G=-1.0, half_width=0.1, rheology=r), "G"),
        (lambda r: poiseuille_velocity(0.0, G=1.0, half_width=0.0, rheology=r), "half_width"),
        (lambda r: poiseuille_velocity(0.2, G=1.0, half_width=0.1, rheology=r), "y"),
        (lambda r: poiseuille_flux(G=math.nan, half_width=0.1, rheology=r), "G"),
        (lambda r: poiseuille_flux(G=1.0, half_width=0.1, rheology=None), "rheology"),
    ],
)
def test_invalid_arguments_raise_value_error_naming_field(call, field):
    with pytest.raises(ValueError, match=field):
        call(HerschelBulkley(1.0, 1.0, 0.5))
