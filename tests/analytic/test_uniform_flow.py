"""Uniform HB flow down an incline: profile, discharge, bed shear stress inversion.

Checks against independent results: numerical quadrature of the profile, the
constitutive law differentiated numerically, the Newtonian closed forms, a scipy
root-finder on the dimensional discharge law, and the round trip q -> tau_b.
"""
import math

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from scipy import integrate, optimize

from analytic import (
    HerschelBulkley,
    arrest_depth,
    bed_shear_stress,
    bed_shear_stress_coussot_scalar,
    bed_shear_stress_exact_scalar,
    mean_velocity_from_bed_stress_scalar,
    mean_velocity_from_excess_stress_scalar,
    newtonian,
    open_channel_discharge,
    open_channel_velocity,
    slope_from_percent,
)

G = 9.81
MATERIAL_A = HerschelBulkley(tau_c=19.0, K=3.5, n=1.0 / 3.0)  # model guide, 'Sources' 1
RHO_A = 1410.0
SLOPE_21 = slope_from_percent(21.0)

# Wide parameter ranges: yield stress from none to a stiff paste, shear-thinning to
# shear-thickening, gentle to steep slopes.
yield_stresses = st.floats(1e-3, 1e3)
consistencies = st.floats(1e-3, 1e3)
flow_indices = st.floats(0.15, 3.0)
slopes = st.floats(0.01, 1.3)
densities = st.floats(800.0, 3000.0)
# S/tau_c: wall stress over yield stress, from barely flowing to fully sheared
stress_ratios = st.floats(1.0 + 1e-6, 1e5)


def depth_for(stress_ratio, *, slope, rho, rheology):
    """Depth whose wall stress rho g sin(theta) h is stress_ratio * tau_c."""
    return stress_ratio * rheology.tau_c / (rho * G * math.sin(slope))


@given(tau_c=yield_stresses, K=consistencies, n=flow_indices, slope=slopes, rho=densities,
       stress_ratio=stress_ratios)
def test_discharge_equals_quadrature_of_profile(tau_c, K, n, slope, rho, stress_ratio):
    rheology = HerschelBulkley(tau_c, K, n)
    depth = depth_for(stress_ratio, slope=slope, rho=rho, rheology=rheology)
    plug_base = depth - arrest_depth(slope=slope, rho=rho, rheology=rheology)
    q = open_channel_discharge(depth, slope=slope, rho=rho, rheology=rheology)
    profile = lambda z: open_channel_velocity(z, depth=depth, slope=slope, rho=rho, rheology=rheology)
    sheared_part, _ = integrate.quad(profile, 0.0, plug_base, epsabs=0.0, epsrel=1e-11)
    plug_part = profile(depth) * (depth - plug_base)  # rigid plug: constant velocity
    # quad's relative tolerance is 1e-11 on a smooth integrand; 1e-8 leaves margin for
    # the (h0 - z)^(1+1/n) endpoint behaviour at small n
    assert q == pytest.approx(sheared_part + plug_part, rel=1e-8)


@given(tau_c=yield_stresses, K=consistencies, n=flow_indices, slope=slopes, rho=densities,
       stress_ratio=st.floats(1.01, 1e4), fraction=st.floats(0.0, 0.98))
@example(tau_c=0.96875, K=0.15625, n=0.15625, slope=0.01, rho=800.0, stress_ratio=8.0,
         fraction=0.96875)  # once failed on round-off alone (u(z +- dz) equal to 12 digits)
def test_profile_obeys_constitutive_law(tau_c, K, n, slope, rho, stress_ratio, fraction):
    """du/dz from the profile satisfies tau_c + K (du/dz)^n = rho g sin(theta) (h - z)."""
    rheology = HerschelBulkley(tau_c, K, n)
    depth = depth_for(stress_ratio, slope=slope, rho=rho, rheology=rheology)
    plug_base = depth - arrest_depth(slope=slope, rho=rho, rheology=rheology)
    z = fraction * plug_base
    dz = 1e-5 * plug_base
    u = lambda zz: open_channel_velocity(zz, depth=depth, slope=slope, rho=rho, rheology=rheology)
    z_low = max(z - dz, 0.0)
    shear_rate = (u(z + dz) - u(z_low)) / (z + dz - z_low)
    stress = rho * G * math.sin(slope) * (depth - z)
    # central (one-sided at z = 0) difference with dz = 1e-5 h0 at least 2 % of h0 away
    # from the plug, where u is smooth: truncation error O(dz/h0) <~ 1e-4 relative.
    # Near the plug at small n, u(z +- dz) agree to ~12 digits (du/dz ~ (h0 - z)^(1/n)), so
    # the difference also carries round-off: eps |u| / (dz du/dz) relative in the shear
    # rate, scaled by d ln(tau)/d ln(gamma_dot) <= n in the stress; allow 10x that.
    round_off = 10.0 * rheology.n * np.finfo(float).eps * abs(u(z + dz)) / (dz * shear_rate)
    assert rheology.stress(shear_rate) == pytest.approx(stress, rel=1e-4 + round_off)


def test_profile_is_zero_at_bed_and_flat_in_plug():
    depth = 0.05
    h_c = arrest_depth(slope=SLOPE_21, rho=RHO_A, rheology=MATERIAL_A)
    z = np.array([0.0, depth - h_c, depth - 0.5 * h_c, depth])
    u = open_channel_velocity(z, depth=depth, slope=SLOPE_21, rho=RHO_A, rheology=MATERIAL_A)
    assert u[0] == 0.0
    assert u[1] > 0.0
    assert u[2] == u[1] and u[3] == u[1]


@given(mu=st.floats(1e-3, 1e3), slope=slopes, rho=densities, depth=st.floats(1e-4, 10.0))
def test_newtonian_discharge_limit(mu, slope, rho, depth):
    q = open_channel_discharge(depth, slope=slope, rho=rho, rheology=newtonian(mu))
    # exact closed form: only round-off separates the two expressions
    assert q == pytest.approx(rho * G * math.sin(slope) * depth**3 / (3.0 * mu), rel=1e-12)


def test_arrest_depth_material_a_and_threshold():
    h_c = arrest_depth(slope=SLOPE_21, rho=RHO_A, rheology=MATERIAL_A)
    assert h_c == pytest.approx(19.0 / (RHO_A * G * math.sin(SLOPE_21)), rel=1e-14)
    assert h_c == pytest.approx(6.68e-3, abs=0.005e-3)  # model guide, 'Sources' 1, quotes 6.68 mm
    below = open_channel_discharge(0.999 * h_c, slope=SLOPE_21, rho=RHO_A, rheology=MATERIAL_A)
    above = open_channel_discharge(1.001 * h_c, slope=SLOPE_21, rho=RHO_A, rheology=MATERIAL_A)
    assert below == 0.0 and above > 0.0
    assert arrest_depth(slope=0.0, rho=RHO_A, rheology=MATERIAL_A) == math.inf


@given(tau_c=yield_stresses, K=consistencies, n=flow_indices, slope=slopes, rho=densities,
       stress_ratio=stress_ratios)
def test_bed_shear_stress_round_trip(tau_c, K, n, slope, rho, stress_ratio):
    """bed_shear_stress(q(h)/h, h) returns the wall stress rho g sin(theta) h."""
    rheology = HerschelBulkley(tau_c, K, n)
    depth = depth_for(stress_ratio, slope=slope, rho=rho, rheology=rheology)
    mean_velocity = open_channel_discharge(depth, slope=slope, rho=rho, rheology=rheology) / depth
    wall_stress = rho * G * math.sin(slope) * depth
    vectorised = bed_shear_stress(mean_velocity, depth, rheology=rheology)
    scalar = bed_shear_stress_exact_scalar(mean_velocity, depth, tau_c, K, n)
    # the Newton solve stops at 1e-13 in ln(tau_b/tau_c - 1); the forward law loses a
    # few ulps near the threshold (h0 -> 0): 1e-10 relative is the inversion's accuracy
    assert vectorised == pytest.approx(wall_stress, rel=1e-10)
    assert scalar == pytest.approx(wall_stress, rel=1e-10)


@given(K=consistencies, n=flow_indices, slope=slopes, rho=densities, depth=st.floats(1e-4, 10.0))
def test_bed_shear_stress_round_trip_without_yield_stress(K, n, slope, rho, depth):
    rheology = HerschelBulkley(0.0, K, n)
    mean_velocity = open_channel_discharge(depth, slope=slope, rho=rho, rheology=rheology) / depth
    wall_stress = rho * G * math.sin(slope) * depth
    assert bed_shear_stress(mean_velocity, depth, rheology=rheology) == pytest.approx(wall_stress, rel=1e-12)
    assert bed_shear_stress_exact_scalar(mean_velocity, depth, 0.0, K, n) == pytest.approx(wall_stress, rel=1e-12)


def _bed_stress_by_brentq(U, depth, rheology):
    """Independent inversion: brentq on the dimensional q(S)/h - U.

    The discharge formula of the model guide, 'Sources' 2.
    """
    tau_c, K, n = rheology.tau_c, rheology.K, rheology.n

    def mean_velocity_minus_U(log_stress):
        S = math.exp(log_stress)
        h0 = depth * (1.0 - tau_c / S)
        q = n / ((n + 1) * (2 * n + 1)) * (S / (K * depth)) ** (1 / n) * h0 ** (1 + 1 / n) * (
            (2 * n + 1) * depth - n * h0)
        return q / depth - U

    low = math.log(tau_c) + 1e-15
    high = low + 1.0
    while mean_velocity_minus_U(high) < 0.0:
        high += 1.0
    return math.exp(optimize.brentq(mean_velocity_minus_U, low, high, xtol=1e-15, rtol=1e-15))


@given(tau_c=yield_stresses, K=consistencies, n=flow_indices,
       U=st.floats(1e-6, 1e2), depth=st.floats(1e-4, 10.0))
def test_scalar_matches_vectorised_and_independent_root_finder(tau_c, K, n, U, depth):
    rheology = HerschelBulkley(tau_c, K, n)
    scalar = bed_shear_stress_exact_scalar(U, depth, tau_c, K, n)
    vectorised = bed_shear_stress(U, depth, rheology=rheology)
    # same equation, two implementations (numba, numpy): round-off only
    assert scalar == pytest.approx(vectorised, rel=1e-12)
    # brentq with xtol 1e-15 in ln S: its answer is good to ~1e-13 relative
    assert scalar == pytest.approx(_bed_stress_by_brentq(U, depth, rheology), rel=1e-11)


def test_bed_shear_stress_vectorised_shapes_and_threshold():
    U = np.array([[0.0, 0.1, 1.0], [2.0, 0.0, 5.0]])
    depth = np.array([0.01, 0.05, 0.1])
    stress = bed_shear_stress(U, depth, rheology=MATERIAL_A)
    assert stress.shape == (2, 3)
    assert stress[0, 0] == MATERIAL_A.tau_c and stress[1, 1] == MATERIAL_A.tau_c
    expected = [[bed_shear_stress_exact_scalar(u, h, 19.0, 3.5, 1 / 3) for u, h in zip(row, depth)] for row in U]
    np.testing.assert_allclose(stress, expected, rtol=1e-12)
    # the sign of U is irrelevant to the magnitude
    np.testing.assert_array_equal(bed_shear_stress(-U, depth, rheology=MATERIAL_A), stress)


def test_scalar_extremes_never_nan_and_monotone():
    tau_c, K, n = 19.0, 3.5, 1.0 / 3.0
    speeds = np.logspace(-300, 300, 601)
    for depth in (1e-300, 1e-6, 0.1, 1e6):
        stress = np.array([bed_shear_stress_exact_scalar(u, depth, tau_c, K, n) for u in speeds])
        assert not np.any(np.isnan(stress))
        assert np.all(stress >= tau_c)
        assert np.all(np.diff(stress) >= 0.0)  # faster flow, larger stress
    assert bed_shear_stress_exact_scalar(0.0, 0.1, tau_c, K, n) == tau_c
    assert bed_shear_stress_exact_scalar(0.0, 0.0, tau_c, K, n) == tau_c
    assert bed_shear_stress_exact_scalar(1.0, 0.0, tau_c, K, n) == math.inf
    # tiny speed: stress tends to the threshold from above
    assert bed_shear_stress_exact_scalar(1e-12, 0.1, tau_c, K, n) == pytest.approx(tau_c, rel=1e-3)
    for function in (bed_shear_stress_exact_scalar, bed_shear_stress_coussot_scalar):
        assert function(-0.3, 0.05, tau_c, K, n) == function(0.3, 0.05, tau_c, K, n)


def test_newtonian_bed_stress_is_3_mu_U_over_h():
    mu, U, depth = 0.7, 0.4, 0.03
    assert bed_shear_stress(U, depth, rheology=newtonian(mu)) == pytest.approx(3 * mu * U / depth, rel=1e-13)


def test_coussot_fit_close_to_exact_for_shallow_material_a():
    """Coussot (1994) fit vs exact inversion for uniform flows of material A on 21 %.

    Model guide, 'Sources' 2: within ~2 % for h <= 2 cm; 4-12 % low at 5-14 cm. The exact value is
    rho g sin(theta) h (round trip above), so this measures the fit, not our solver.
    """
    depths = np.linspace(0.008, 0.02, 13)
    mean_velocity = open_channel_discharge(depths, slope=SLOPE_21, rho=RHO_A, rheology=MATERIAL_A) / depths
    exact = RHO_A * G * math.sin(SLOPE_21) * depths
    fit = bed_shear_stress(mean_velocity, depths, rheology=MATERIAL_A, method="coussot1994")
    assert np.max(np.abs(fit / exact - 1.0)) < 0.025  # measured max 2.3 % at h = 8 mm
    scalar = [bed_shear_stress_coussot_scalar(u, h, 19.0, 3.5, 1 / 3) for u, h in zip(mean_velocity, depths)]
    np.testing.assert_allclose(scalar, fit, rtol=1e-14)
    deep = 0.14
    U_deep = open_channel_discharge(deep, slope=SLOPE_21, rho=RHO_A, rheology=MATERIAL_A) / deep
    fit_deep = bed_shear_stress(U_deep, deep, rheology=MATERIAL_A, method="coussot1994")
    assert 0.04 < 1.0 - fit_deep / (RHO_A * G * math.sin(SLOPE_21) * deep) < 0.13  # "4-12 % low"
    assert bed_shear_stress(0.0, 0.05, rheology=MATERIAL_A, method="coussot1994") == MATERIAL_A.tau_c


def test_coussot_refuses_other_flow_index():
    with pytest.raises(ValueError, match="n = 1/3"):
        bed_shear_stress(0.1, 0.05, rheology=HerschelBulkley(19.0, 3.5, 0.5), method="coussot1994")
    with pytest.raises(ValueError, match="tau_c"):
        bed_shear_stress(0.1, 0.05, rheology=HerschelBulkley(0.0, 3.5, 1 / 3), method="coussot1994")
    with pytest.raises(ValueError, match="method"):
        bed_shear_stress(0.1, 0.05, rheology=MATERIAL_A, method="laigle")


@pytest.mark.parametrize(
    "call, field",
    [
        (lambda: open_channel_discharge(-0.1, slope=0.2, rho=1000.0, rheology=MATERIAL_A), "depth"),
        (lambda: open_channel_discharge(0.1, slope=-0.2, rho=1000.0, rheology=MATERIAL_A), "slope"),
        (lambda: open_channel_discharge(0.1, slope=2.0, rho=1000.0, rheology=MATERIAL_A), "slope"),
        (lambda: open_channel_discharge(0.1, slope=0.2, rho=0.0, rheology=MATERIAL_A), "rho"),
        (lambda: open_channel_discharge(0.1, slope=0.2, rho=1000.0, rheology=MATERIAL_A, g=-1), "g"),
        (lambda: open_channel_discharge(0.1, slope=0.2, rho=1000.0, rheology="mud"), "rheology"),
        (lambda: open_channel_velocity(0.2, depth=0.1, slope=0.2, rho=1000.0, rheology=MATERIAL_A), "z"),
        (lambda: open_channel_velocity(0.05, depth=math.nan, slope=0.2, rho=1e3, rheology=MATERIAL_A), "depth"),
        (lambda: bed_shear_stress(0.1, 0.0, rheology=MATERIAL_A), "depth"),
        (lambda: bed_shear_stress(math.inf, 0.1, rheology=MATERIAL_A), "U"),
        (lambda: arrest_depth(slope=0.2, rho=-1.0, rheology=MATERIAL_A), "rho"),
    ],
)
def test_invalid_arguments_raise_value_error_naming_field(call, field):
    with pytest.raises(ValueError, match=field):
        call()


# ------------------------------------------------- forward law U(S), closed form
@given(tau_c=yield_stresses, K=consistencies, n=flow_indices, slope=slopes, rho=densities,
       stress_ratio=stress_ratios)
def test_forward_law_is_open_channel_discharge_over_depth(tau_c, K, n, slope, rho, stress_ratio):
    """U(S = rho g sin(theta) h, h) h equals open_channel_discharge(h) (two algebraic forms)."""
    rheology = HerschelBulkley(tau_c, K, n)
    depth = depth_for(stress_ratio, slope=slope, rho=rho, rheology=rheology)
    wall_stress = rho * G * math.sin(slope) * depth
    q = open_channel_discharge(depth, slope=slope, rho=rho, rheology=rheology)
    U = mean_velocity_from_bed_stress_scalar(wall_stress, depth, tau_c, K, n)
    # both forms subtract the threshold once (h - h_c, resp. S - tau_c): relative error
    # eps S/(S - tau_c) in the sheared thickness, raised to the power 1 + 1/n <= 7.7
    cancellation = 2.2e-16 * stress_ratio / (stress_ratio - 1.0) * (1.0 + 1.0 / n)
    assert U * depth == pytest.approx(q, rel=1e-12 + 10.0 * cancellation)


@given(tau_c=yield_stresses, K=consistencies, n=flow_indices,
       U=st.floats(1e-6, 1e2), depth=st.floats(1e-4, 10.0))
@example(tau_c=395.0, K=0.00390625, n=0.1875, U=1.0, depth=2.0)   # tau_b/tau_c - 1 = 7.3e-5 (CI)
def test_forward_law_inverts_exact_bed_stress(tau_c, K, n, U, depth):
    """U(tau_b(U, h), h) = U: the closed form undoes the iterative inversion."""
    stress = bed_shear_stress_exact_scalar(U, depth, tau_c, K, n)
    # the inversion is accurate to 1e-13 in w = ln(tau_b/tau_c - 1) and U depends on w
    # with log-slope at most 1 + 1/n <= 7.7: 1e-11 relative leaves a margin of ~10. The
    # forward law then subtracts tau_c from the stored tau_b once: relative error
    # eps tau_b/(tau_b - tau_c) in the excess, raised to the power 1 + 1/n (as in the test
    # above); it dominates near yield (e.g. 1.9e-11 at tau_b/tau_c - 1 = 7.3e-5, n = 0.1875)
    cancellation = 2.2e-16 * stress / (stress - tau_c) * (1.0 + 1.0 / n)
    assert mean_velocity_from_bed_stress_scalar(stress, depth, tau_c, K, n) == pytest.approx(
        U, rel=1e-11 + 10.0 * cancellation)


@given(tau_c=yield_stresses, K=consistencies, n=flow_indices, depth=st.floats(1e-4, 10.0),
       excess_ratio=st.floats(1e-6, 1e5))
def test_forward_law_derivative_matches_finite_difference(tau_c, K, n, depth, excess_ratio):
    """dU/dS from the closed form equals a central difference of U, and is positive."""
    excess = excess_ratio * max(tau_c, 1.0)
    velocity, slope = mean_velocity_from_excess_stress_scalar(excess, depth, tau_c, K, n)
    step = 1e-5 * excess
    forward, _ = mean_velocity_from_excess_stress_scalar(excess + step, depth, tau_c, K, n)
    backward, _ = mean_velocity_from_excess_stress_scalar(excess - step, depth, tau_c, K, n)
    # central difference with relative step 1e-5 of a function with log-derivatives of
    # order 1/n: truncation ~ (1e-5/n)^2 ~ 5e-9, round-off ~ 1e-16/1e-5 = 1e-11
    assert slope > 0.0 and velocity > 0.0
    assert slope == pytest.approx((forward - backward) / (2.0 * step), rel=1e-7)


def test_forward_law_limits():
    """No flow at or below yield; Newtonian U = S h/(3 mu); power law K((2n+1)U/(n h))^n inverted."""
    for stress in (0.0, 10.0, 19.0):
        assert mean_velocity_from_bed_stress_scalar(stress, 0.05, 19.0, 3.5, 1 / 3) == 0.0
    assert mean_velocity_from_excess_stress_scalar(0.0, 0.05, 19.0, 3.5, 1 / 3) == (0.0, 0.0)
    assert mean_velocity_from_bed_stress_scalar(12.0, 0.05, 0.0, 0.7, 1.0) == pytest.approx(
        12.0 * 0.05 / (3.0 * 0.7), rel=1e-14)
    n, K, depth, U = 0.4, 2.0, 0.03, 0.8
    power_law_stress = K * ((2 * n + 1) * U / (n * depth)) ** n
    assert mean_velocity_from_bed_stress_scalar(power_law_stress, depth, 0.0, K, n) == pytest.approx(U, rel=1e-13)
    # just above the threshold U ~ (S - tau_c)^(1 + 1/n): no cancellation in the excess form
    tiny, _ = mean_velocity_from_excess_stress_scalar(1e-12, 0.05, 19.0, 3.5, 1 / 3)
    small, _ = mean_velocity_from_excess_stress_scalar(1e-11, 0.05, 19.0, 3.5, 1 / 3)
    assert small / tiny == pytest.approx(10.0**4, rel=1e-9)
