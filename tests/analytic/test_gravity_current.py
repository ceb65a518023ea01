"""Similarity solution of a power-law viscous gravity current: Huppert's constant, the
volume, and the lubrication equation itself, checked by finite differences."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from analytic import HerschelBulkley, newtonian, power_law, viscous_current_depth, viscous_current_front

G = 9.81
# the governing number is n alone; the dimensional scales are drawn over decades
flow_indices = st.floats(0.3, 2.0)
volumes = st.floats(1e-4, 1.0)
consistencies = st.floats(0.1, 100.0)
times = st.floats(0.1, 100.0)


def test_newtonian_front_is_huppert_1982():
    """n = 1: x_N = 1.411 (rho g V^3 t / (3 mu))^(1/5) (Huppert's constant, 4 digits)."""
    volume, rho, mu = 0.0168, 1391.0, 15.6
    t = np.array([1.0, 5.0, 24.9])
    huppert = 1.411 * (rho * G * volume**3 * t / (3.0 * mu)) ** 0.2
    front = viscous_current_front(t, volume=volume, rho=rho, rheology=newtonian(mu))
    np.testing.assert_allclose(front, huppert, rtol=5e-4)


@given(n=flow_indices, volume=volumes, K=consistencies, t=times)
def test_profile_holds_the_volume(n, volume, K, t):
    args = dict(volume=volume, rho=1000.0, rheology=power_law(K, n))
    front = viscous_current_front(t, **args)
    held, _ = quad(lambda x: viscous_current_depth(x, t, **args), 0.0, front, limit=200)
    assert held == pytest.approx(volume, rel=1e-6)
    assert viscous_current_depth(1.0001 * front, t, **args) == 0.0


def _derivative(function, at, step):
    """Fourth-order centred difference."""
    return (8.0 * (function(at + step) - function(at - step))
            - (function(at + 2.0 * step) - function(at - 2.0 * step))) / (12.0 * step)


@settings(max_examples=3 * settings.default.max_examples // 4)  # a share of the profile's budget
@given(n=flow_indices, volume=volumes, K=consistencies, t=times,
       fraction=st.floats(0.05, 0.8))
def test_solves_the_lubrication_equation(n, volume, K, t, fraction):
    """h_t + q_x = 0 with q = -n/(2n+1) (rho g |h_x| / K)^(1/n) h^((2n+1)/n) sign(h_x),
    by fourth-order centred differences inside the current, steps 1e-3 t and 1e-3 x:
    truncation <~ 1e-9 at 0.8 x_N (the depth's derivatives grow as 1 / (x_N - x)), round-off
    <~ 1e-6 at 0.05 x_N (where h_x ~ (x / x_N)^n is small)."""
    rho = 1000.0
    args = dict(volume=volume, rho=rho, rheology=power_law(K, n))
    x = fraction * viscous_current_front(t, **args)
    step = 1e-3 * x

    def flux(xx):
        slope = _derivative(lambda s: float(viscous_current_depth(s, t, **args)), xx, step)
        depth = float(viscous_current_depth(xx, t, **args))
        return (-n / (2.0 * n + 1.0) * (rho * G * abs(slope) / K) ** (1.0 / n)
                * depth ** ((2.0 * n + 1.0) / n) * math.copysign(1.0, slope))

    h_t = _derivative(lambda tt: float(viscous_current_depth(x, tt, **args)), t, 1e-3 * t)
    q_x = _derivative(flux, x, step)
    assert abs(h_t + q_x) <= 1e-5 * abs(h_t)


def test_front_grows_as_t_to_n_over_2n_plus_3():
    n = 0.5
    args = dict(volume=0.01, rho=1000.0, rheology=power_law(2.0, n))
    ratio = viscous_current_front(8.0, **args) / viscous_current_front(1.0, **args)
    assert ratio == pytest.approx(8.0 ** (n / (2.0 * n + 3.0)), rel=1e-12)


@pytest.mark.parametrize("kwargs, message", [
    (dict(rheology=HerschelBulkley(tau_c=0.1, K=15.6, n=1.0)), "power-law fluid"),
    (dict(volume=0.0), "volume must be > 0"),
    (dict(rho=-1.0), "rho must be > 0"),
])
def test_bad_input_is_named(kwargs, message):
    args = dict(volume=0.01, rho=1000.0, rheology=newtonian(1.0)) | kwargs
    with pytest.raises(ValueError, match=message):
        viscous_current_front(1.0, **args)
    with pytest.raises(ValueError, match="t must be > 0"):
        viscous_current_front(0.0, volume=0.01, rho=1000.0, rheology=newtonian(1.0))
