"""HerschelBulkley rheology: Papanastasiou limits, numba scalar vs numpy, validation."""
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from analytic import HerschelBulkley, slope_from_percent, stress_scalar, viscosity_scalar

yield_stresses = st.one_of(st.just(0.0), st.floats(1e-3, 1e3))  # none, or a physical one
consistencies = st.floats(1e-3, 1e3)
flow_indices = st.floats(0.15, 3.0)
shear_rates = st.floats(1e-4, 1e4)


@given(tau_c=st.floats(1e-2, 1e3), K=consistencies, n=flow_indices, rate=shear_rates,
       B_rate=st.floats(1e-3, 30.0))
def test_papanastasiou_tends_to_herschel_bulkley_as_B_grows(tau_c, K, n, rate, B_rate):
    """The governing number is B gamma_dot (drawn directly, 1e-3 .. 30): eta_B / eta =
    1 - exp(-B gamma_dot), whatever tau_c, K, n and the rate; above B gamma_dot ~ 37 the two
    agree to double precision."""
    rheology = HerschelBulkley(tau_c, K, n)
    exact = rheology.viscosity(rate)
    B = B_rate / rate
    regularised = rheology.viscosity(rate, B=B)
    assert regularised <= exact
    # 1 - exp(-x) by expm1 is exact to 1e-16 relative; the law's own product adds a few ulps
    assert -math.expm1(-B_rate) == pytest.approx(regularised / exact, rel=1e-12)
    assert rheology.viscosity(rate, B=50.0 / rate) == pytest.approx(exact, rel=1e-15)


@given(tau_c=st.floats(1e-2, 1e3), K=consistencies, n=flow_indices, B=st.floats(1e-3, 1e3))
def test_papanastasiou_finite_at_zero_shear(tau_c, K, n, B):
    rheology = HerschelBulkley(tau_c, K, n)
    with np.errstate(divide="raise", invalid="raise", over="raise"):  # no 0/0, no overflow
        at_rest = rheology.viscosity(np.array([0.0, 1e-300]), B=B)
    assert np.all(np.isfinite(at_rest))
    assert at_rest[0] == pytest.approx(B * tau_c, rel=1e-14)  # eq. (17)
    assert at_rest[1] == pytest.approx(B * tau_c, rel=1e-12)  # continuous limit
    assert viscosity_scalar(0.0, tau_c, K, n, B) == pytest.approx(B * tau_c, rel=1e-14)


@given(tau_c=yield_stresses, K=consistencies, n=flow_indices, rate=st.floats(0.0, 1e4),
       B=st.one_of(st.none(), st.floats(1e-3, 1e3)))
def test_numba_scalar_matches_numpy(tau_c, K, n, rate, B):
    rheology = HerschelBulkley(tau_c, K, n)
    numpy_value = rheology.viscosity(rate, B=B)
    scalar_value = viscosity_scalar(rate, tau_c, K, n, math.inf if B is None else B)
    if math.isinf(numpy_value):
        assert math.isinf(scalar_value)
    else:
        assert scalar_value == pytest.approx(numpy_value, rel=1e-13)
    assert stress_scalar(rate, tau_c, K, n) == pytest.approx(rheology.stress(rate), rel=1e-14)


@given(tau_c=yield_stresses, K=consistencies, n=flow_indices, rate=shear_rates)
def test_viscosity_times_rate_is_stress(tau_c, K, n, rate):
    rheology = HerschelBulkley(tau_c, K, n)
    assert rheology.viscosity(rate) * rate == pytest.approx(tau_c + K * rate**n, rel=1e-13)


def test_slope_from_percent_21():
    theta = slope_from_percent(21.0)
    assert math.tan(theta) == pytest.approx(0.21, rel=1e-15)
    assert math.degrees(theta) == pytest.approx(11.86, abs=0.005)  # model guide, 'Sources': 11.86 deg


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(tau_c=-1.0, K=1.0, n=1.0), "tau_c"),
        (dict(tau_c=1.0, K=0.0, n=1.0), "K"),
        (dict(tau_c=1.0, K=1.0, n=-0.5), "n"),
        (dict(tau_c=math.nan, K=1.0, n=1.0), "tau_c"),
        (dict(tau_c=1.0, K=math.inf, n=1.0), "K"),
        (dict(tau_c=1.0, K=1.0, n="soft"), "n"),
    ],
)
def test_invalid_parameters_raise_value_error_naming_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        HerschelBulkley(**kwargs)


def test_invalid_B_raises():
    with pytest.raises(ValueError, match="B"):
        HerschelBulkley(1.0, 1.0, 1.0).viscosity(1.0, B=-1.0)


def _regularised_stress(rate, tau_c, K, n, B):
    """eta_B(gamma_dot) gamma_dot, the stress SPH feels (eq. 16), through the numba scalar."""
    return viscosity_scalar(rate, tau_c, K, n, B) * rate


@given(tau_c=yield_stresses, K=consistencies, n=flow_indices, B=st.floats(1e-2, 1e3),
       rate=shear_rates, factor=st.floats(1.001, 10.0))
def test_stress_rises_with_the_shear_rate_and_with_tau_c_K_and_B(tau_c, K, n, B, rate, factor):
    """Monotonicity, the property every flow argument leans on: the exact stress (eq. 5) and
    the regularised one (eq. 16) rise with the shear rate, with tau_c and with K; the
    regularised one rises with B (1 - exp(-B gamma_dot) does). A rise of the argument by a
    factor 1.001-10 never lowers the stress (>=: a small rise can be lost to round-off, or to
    exp's underflow, but never turn into a fall).
    The regularised law rises in tau_c on tau_c > 0 only: at tau_c = 0 it is the unregularised
    power law (``HerschelBulkley.viscosity``), and any yield stress switches eq. (16)'s factor
    1 - exp(-B gamma_dot) on, lowering the stress below B^-1-ish rates."""
    exact = HerschelBulkley(tau_c, K, n)
    assert exact.stress(factor * rate) >= exact.stress(rate)
    assert HerschelBulkley(tau_c * factor + 1e-3, K, n).stress(rate) >= exact.stress(rate)
    assert HerschelBulkley(tau_c, K * factor, n).stress(rate) >= exact.stress(rate)
    base = _regularised_stress(rate, tau_c, K, n, B)
    assert _regularised_stress(factor * rate, tau_c, K, n, B) >= base
    if tau_c > 0.0:
        assert _regularised_stress(rate, tau_c * factor, K, n, B) >= base
    assert _regularised_stress(rate, tau_c, K * factor, n, B) >= base
    assert _regularised_stress(rate, tau_c, K, n, B * factor) >= base


@given(tau_c=yield_stresses, K=consistencies, n=flow_indices, log_rate=st.floats(-4.0, 4.0),
       step=st.floats(0.01, 1.0))
def test_stress_rises_with_n_above_unit_shear_rate_and_falls_below(tau_c, K, n, log_rate, step):
    """K gamma_dot^n rises with n where gamma_dot > 1 s^-1 and falls where gamma_dot < 1
    (equal at 1): the flow index sharpens the law about the unit rate, it does not scale it."""
    rate = 10.0 ** log_rate
    lower, higher = HerschelBulkley(tau_c, K, n).stress(rate), HerschelBulkley(tau_c, K, n + step).stress(rate)
    if rate > 1.0:
        assert higher >= lower
    elif rate < 1.0:
        assert higher <= lower
