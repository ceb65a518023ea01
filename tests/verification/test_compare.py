"""verification.compare on inputs whose answers are known in closed form."""
import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

from verification.compare import (Metric, arrival_time, front_position, max_relative_deviation,
                                  observed_order, relative_l1_error, relative_l2_error, richardson_limit)


@given(order=st.floats(0.5, 3.0), constant=st.floats(1e-3, 10.0))
def test_observed_order_recovers_a_power_law(order, constant):
    dx = np.array([0.04, 0.02, 0.01])
    assert observed_order(dx, constant * dx**order) == pytest.approx(order, rel=1e-9)


@given(order=st.floats(0.3, 3.0), constant=st.floats(1e-2, 10.0), limit=st.floats(0.0, 0.2),
       refinement=st.floats(1.2, 3.0))
def test_richardson_limit_recovers_order_and_limit(order, constant, limit, refinement):
    dp = 0.04 / refinement ** np.arange(3)
    found_order, found_limit = richardson_limit(limit + constant * dp**order, refinement)
    assert found_order == pytest.approx(order, rel=1e-6)
    assert found_limit == pytest.approx(limit, abs=1e-9 * (1.0 + constant))


def test_richardson_limit_refuses_values_that_do_not_fall():
    with pytest.raises(ValueError, match="monotonically"):
        richardson_limit([0.05, 0.04, 0.045], 2.0)
    with pytest.raises(ValueError, match="refinement"):
        richardson_limit([0.05, 0.04, 0.035], 1.0)


def test_relative_l1_of_a_shifted_triangle():
    """h = 1 - |x| on [-1, 1] against itself raised by 0.1 on the reference points: 0.1 * 2 / 1."""
    x = np.linspace(-1.0, 1.0, 2001)
    h = 1.0 - np.abs(x)
    assert relative_l1_error(x, h + 0.1, x, h) == pytest.approx(0.2, rel=1e-9)
    # a model that is dry where the reference is wet counts fully (zero outside its extent)
    assert relative_l1_error(x[x < 0], h[x < 0], x, h) == pytest.approx(0.5, rel=1e-3)


def test_relative_l1_on_a_sparse_reference_needs_the_refined_quadrature():
    """Ancey-like: the reference h = 1 + x on [-1, 0] given by its two end points and 10
    more on [0, 0.1]. A model equal to it except for a triangular dip of depth 0.1 and
    half-width 0.01 at x = 0: the true error is 0.1 * 0.01 / int h (= 0.5 + 0.1 - 0.005).
    On the reference points alone the trapezoid rule spreads the dip over [-1, 0]: 50x too
    large; refined, it is found to 1 %."""
    x_ref = np.concatenate([[-1.0], np.linspace(0.0, 0.1, 11)])
    h_ref = 1.0 + x_ref
    x_model = np.linspace(-1.0, 0.1, 11001)
    h_model = 1.0 + x_model - 0.1 * np.clip(1.0 - np.abs(x_model) / 0.01, 0.0, None)
    exact = 0.1 * 0.01 / (0.5 + 0.1 + 0.005)
    assert relative_l1_error(x_model, h_model, x_ref, h_ref) > 40 * exact
    assert relative_l1_error(x_model, h_model, x_ref, h_ref, refine=20001) == pytest.approx(exact, rel=0.01)
    # a model that is the reference's own linear interpolant has no error either way
    between = np.interp(x_model, x_ref, h_ref)
    assert relative_l1_error(x_model, between, x_ref, h_ref, refine=4001) < 1e-12


def test_relative_l2_and_deviation():
    assert relative_l2_error([1.1, 2.2], [1.0, 2.0]) == pytest.approx(0.1)
    t = np.linspace(0.0, 10.0, 101)
    assert max_relative_deviation(t, 1.05 * t, t, t, t_min=1.0) == pytest.approx(0.05)


def test_arrival_time_interpolates_the_threshold_crossing():
    t = np.linspace(0.0, 1.0, 11)
    h = np.maximum(0.0, 2.0 * (t - 0.35))  # crosses 0.1 at t = 0.4
    assert arrival_time(t, h, 0.1) == pytest.approx(0.4)
    assert math.isnan(arrival_time(t, np.zeros_like(t), 0.1))
    assert front_position([0.0, 1.0, 2.0], [1.0, 0.5, 0.0], 0.1) == 1.0


def test_metric_pass_flags_both_senses_and_nan_fails():
    assert Metric("e", 0.1, 0.2, "-", "", "").passed
    assert not Metric("e", 0.3, 0.2, "-", "", "").passed
    assert Metric("order", 1.2, 0.7, "-", "", "", comparison=">=").passed
    assert not Metric("e", float("nan"), 0.2, "-", "", "").passed
    with pytest.raises(ValueError, match="comparison"):
        Metric("e", 0.1, 0.2, "-", "", "", comparison="<")
