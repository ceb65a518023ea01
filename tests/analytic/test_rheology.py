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
    assert math.degrees(theta) == pytest.approx(11.86, abs=0.005)  # NOTES.md: 11.86 deg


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
