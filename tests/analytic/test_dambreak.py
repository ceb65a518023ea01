"""Frictionless dam breaks: Ritter (dry bed), Stoker (wet bed), Ancey et al. (2008) on a slope."""
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import muddy_data
from analytic import (
    ANCEY2008_RELATIVE_PATH,
    ancey_front_position,
    ancey_scales,
    load_ancey2008_profiles,
    ritter_depth,
    ritter_velocity,
    slope_from_percent,
    stoker_depth,
    stoker_solution,
    stoker_velocity,
)

G = 9.81


@given(h0=st.floats(1e-3, 10.0), t=st.floats(1e-3, 100.0))
def test_ritter_conserves_mass_and_front_at_2_c0_t(h0, t):
    c0 = math.sqrt(G * h0)
    # the fan spans [-c0 t, 2 c0 t]: integrate exactly there (the fan is a quadratic in x,
    # so Simpson's rule with any even number of panels is exact up to round-off)
    x = np.linspace(-c0 * t, 2 * c0 * t, 2001)
    depth = ritter_depth(x, t, h0=h0)
    weights = np.full(x.size, 2.0)
    weights[1:-1:2] = 4.0
    weights[0] = weights[-1] = 1.0
    fan_volume = (x[1] - x[0]) / 3.0 * np.sum(weights * depth)
    # mass that left the reservoir [-c0 t, 0] equals what lies in the fan
    assert fan_volume == pytest.approx(h0 * c0 * t, rel=1e-10)
    front = 2 * c0 * t
    assert ritter_depth(front * (1 + 1e-9), t, h0=h0) == 0.0
    assert ritter_depth(front * (1 - 1e-3), t, h0=h0) > 0.0
    assert ritter_depth(-c0 * t * (1 + 1e-9), t, h0=h0) == h0
    # at the dam, h = 4 h0 / 9 and u = 2 c0 / 3 for all t > 0
    assert ritter_depth(0.0, t, h0=h0) == pytest.approx(4 * h0 / 9, rel=1e-14)
    assert ritter_velocity(0.0, t, h0=h0) == pytest.approx(2 * c0 / 3, rel=1e-14)


def test_ritter_satisfies_shallow_water_equations_in_fan():
    """h_t + (hu)_x = 0 and u_t + u u_x + g h_x = 0, checked by central differences."""
    h0, x, t, d = 1.0, 0.7, 0.5, 1e-5
    h = lambda xx, tt: ritter_depth(xx, tt, h0=h0)
    u = lambda xx, tt: ritter_velocity(xx, tt, h0=h0)
    h_t = (h(x, t + d) - h(x, t - d)) / (2 * d)
    flux_x = (h(x + d, t) * u(x + d, t) - h(x - d, t) * u(x - d, t)) / (2 * d)
    u_t = (u(x, t + d) - u(x, t - d)) / (2 * d)
    u_x = (u(x + d, t) - u(x - d, t)) / (2 * d)
    h_x = (h(x + d, t) - h(x - d, t)) / (2 * d)
    # smooth fan: truncation O(d^2) ~ 1e-10, round-off ~ 1e-16/d ~ 1e-11 (scale ~ 1-10)
    assert h_t + flux_x == pytest.approx(0.0, abs=1e-8)
    assert u_t + u(x, t) * u_x + G * h_x == pytest.approx(0.0, abs=1e-8)


@given(h_left=st.floats(1e-2, 10.0), ratio=st.floats(1e-4, 0.95))
def test_stoker_satisfies_rankine_hugoniot_and_riemann_invariant(h_left, ratio):
    h_right = ratio * h_left
    solution = stoker_solution(h_left=h_left, h_right=h_right)
    t = 1.0
    s = solution.shock_speed
    behind, ahead = s * t * (1 - 1e-9), s * t * (1 + 1e-9)
    h_m, u_m = stoker_depth(behind, t, h_left=h_left, h_right=h_right), stoker_velocity(behind, t, h_left=h_left, h_right=h_right)
    h_r, u_r = stoker_depth(ahead, t, h_left=h_left, h_right=h_right), stoker_velocity(ahead, t, h_left=h_left, h_right=h_right)
    assert (h_r, u_r) == (h_right, 0.0)
    # brentq at 1e-15 relative: the jump conditions hold to round-off (scale h u^2 + g h^2)
    momentum_scale = h_m * u_m**2 + G * h_m**2
    assert s * (h_m - h_r) == pytest.approx(h_m * u_m - h_r * u_r, rel=1e-11)
    assert s * (h_m * u_m - h_r * u_r) == pytest.approx(
        h_m * u_m**2 + G * h_m**2 / 2 - G * h_r**2 / 2, abs=1e-11 * momentum_scale)
    # Riemann invariant u + 2 sqrt(g h) is carried from the left state through the fan
    tail = solution.rarefaction_tail_speed * t
    for x in (solution.rarefaction_head_speed * t * 0.999, 0.5 * (solution.rarefaction_head_speed * t + tail), tail * 1.001 if tail > 0 else tail * 0.999):
        invariant = stoker_velocity(x, t, h_left=h_left, h_right=h_right) + 2 * math.sqrt(G * stoker_depth(x, t, h_left=h_left, h_right=h_right))
        assert invariant == pytest.approx(2 * math.sqrt(G * h_left), rel=1e-12)
    # ordering of the waves and states
    assert h_right < solution.h_middle < h_left and s > solution.rarefaction_tail_speed


def test_stoker_known_value_and_mass_conservation():
    """h_left = 1, h_right = 0.1: h_m = 0.3962 (classical value, e.g. Toro's Shock-Capturing Methods)."""
    solution = stoker_solution(h_left=1.0, h_right=0.1)
    assert solution.h_middle == pytest.approx(0.3962, abs=5e-5)
    t = 2.0
    x = np.linspace(-8.0, 8.0, 400_001)
    depth = stoker_depth(x, t, h_left=1.0, h_right=0.1)
    initial = stoker_depth(x, 0.0, h_left=1.0, h_right=0.1)
    # piecewise-smooth with one jump: trapezoid error O(dx) at the shock, dx = 4e-5 -> ~1e-5
    assert np.trapezoid(depth - initial, x) == pytest.approx(0.0, abs=5e-5)


def test_stoker_tends_to_ritter_as_downstream_depth_vanishes():
    x = np.linspace(-3.0, 0.5, 36)  # inside the fan and upstream, away from the shock
    wet = stoker_depth(x, 1.0, h_left=1.0, h_right=1e-8)
    dry = ritter_depth(x, 1.0, h0=1.0)
    np.testing.assert_allclose(wet, dry, rtol=1e-12)  # the fan is the same until its tail


def test_stoker_refuses_bad_states():
    with pytest.raises(ValueError, match="h_left"):
        stoker_solution(h_left=0.1, h_right=0.2)
    with pytest.raises(ValueError, match="h_right"):
        stoker_solution(h_left=1.0, h_right=0.0)


def test_ancey_front_law_and_scales():
    t = np.array([0.0, 1.0, 2.0])
    np.testing.assert_allclose(ancey_front_position(t), [0.0, 2.5, 6.0], rtol=0)
    slope = slope_from_percent(21.0)
    scales = ancey_scales(0.681, slope)
    # SOURCE.md example: L = 0.681 m -> H = 0.143 m, T = 0.581 s, U = 1.172 m/s
    assert (scales.depth, scales.time, scales.velocity) == pytest.approx((0.143, 0.581, 1.172), abs=1e-3)
    assert scales.velocity == pytest.approx(math.sqrt(G * scales.depth * math.cos(slope)), rel=1e-14)
    L, H, T, U = scales
    assert (L, H / L, U * T) == pytest.approx((0.681, 0.21, 0.681), rel=1e-14)
    seconds = 0.3
    dimensional = ancey_front_position(seconds, scales=scales)
    # x_f = 2 U t + g sin(theta) t^2 / 2: the frictionless front accelerates freely
    assert dimensional == pytest.approx(2 * scales.velocity * seconds + G * math.sin(slope) * seconds**2 / 2, rel=1e-14)


def test_ancey_loader_mass_front_and_wedge():
    profiles = load_ancey2008_profiles()
    assert sorted(profiles) == [0.2, 0.4, 0.6, 0.8, 1.0, 2.0, 4.0, 8.0]
    for time, profile in profiles.items():
        # initial reservoir mass 1/2; 41-point trapezoid over a curved profile, SOURCE.md
        # reports 0.4991-0.5001 for the same sum: 1e-3 is that resolution limit
        assert profile.mass == pytest.approx(0.5, abs=1e-3)
        assert profile.front == pytest.approx(ancey_front_position(time), abs=5e-3)  # printed to 2 decimals
        assert profile.h[-1] == 0.0
        assert np.all(np.diff(profile.x) > 0.0)
        if time <= 1.0:
            assert profile.x[0] == -1.0 and profile.h[0] == 0.0
            head = (1 - time / 2) ** 2 - 1
            assert profile.h[1] == pytest.approx(1 + head)


def test_ancey_loader_missing_file_and_env_override(tmp_path, monkeypatch):
    """The default is the packaged copy; an explicit path or MUDDY_SHARED_DIR replaces it,
    and a file missing there says where it looked (the override: naming the variable)."""
    monkeypatch.delenv("MUDDY_SHARED_DIR", raising=False)
    packaged = load_ancey2008_profiles()
    packaged_bytes = muddy_data.read_bytes("ancey2008_ideal_dambreak_slope", "ancey2008_profiles_long.csv")
    with pytest.raises(FileNotFoundError, match="nothing.csv"):
        load_ancey2008_profiles(tmp_path / "nothing.csv")
    monkeypatch.setenv("MUDDY_SHARED_DIR", str(tmp_path))
    with pytest.raises(muddy_data.DataFileError, match=f"MUDDY_SHARED_DIR={tmp_path} is set"):
        load_ancey2008_profiles()
    copy = tmp_path / ANCEY2008_RELATIVE_PATH
    copy.parent.mkdir(parents=True)
    copy.write_bytes(packaged_bytes)
    from_override = load_ancey2008_profiles()
    assert sorted(from_override) == sorted(packaged)
    for time, profile in packaged.items():
        np.testing.assert_array_equal(from_override[time].x, profile.x)
        np.testing.assert_array_equal(from_override[time].h, profile.h)
