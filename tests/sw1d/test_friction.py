"""Herschel-Bulkley friction: uniform flow, arrest and deposit shape, no creep, mass.

Material A of Laigle & Coussot (model guide, 'Sources' 1): rho = 1410 kg/m^3, tau_c = 19 Pa,
K = 3.5 Pa s^n, n = 1/3, slope 21 % (theta = 11.86 deg); arrest depth
h_c = tau_c/(rho g sin(theta)) = 6.68 mm, deposit length scale 31.8 mm.
"""
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import analytic
from sw1d import Friction, Grid, Inflow, ShallowWaterParameters, rectangular_lock, run
from sw1d.friction import FRICTION_METHOD_CODES, discharge_after_friction, friction_step

RHO = 1410.0
MATERIAL_A = analytic.HerschelBulkley(tau_c=19.0, K=3.5, n=1.0 / 3.0)
THETA = analytic.slope_from_percent(21.0)
ARREST_DEPTH = analytic.arrest_depth(slope=THETA, rho=RHO, rheology=MATERIAL_A)


# ------------------------------------------------------------------ the friction step
@pytest.mark.parametrize("method", sorted(FRICTION_METHOD_CODES))
def test_friction_step_solves_backward_euler_and_never_reverses(method):
    """q_new + dt tau_b(q_new/h)/rho = q* exactly (to 1e-12 relative); below yield q_new = 0."""
    code = FRICTION_METHOD_CODES[method]
    depth, dt = 0.02, 1e-3
    for predicted in (-0.05, -1e-3, 1e-4, 0.01, 0.3):
        new = discharge_after_friction(predicted, depth, dt, RHO, code, 19.0, 3.5, 1.0 / 3.0)
        assert np.sign(new) == np.sign(predicted) and abs(new) < abs(predicted)
        stress = analytic.bed_shear_stress(abs(new) / depth, depth, rheology=MATERIAL_A, method=method)
        assert abs(abs(new) + dt * stress / RHO - abs(predicted)) < 1e-12 * abs(predicted)
    threshold = dt * 19.0 / RHO  # |q*| at or below dt tau_c/rho: stopped
    for predicted in (0.0, 0.999 * threshold, -0.5 * threshold):
        assert discharge_after_friction(predicted, depth, dt, RHO, code, 19.0, 3.5, 1.0 / 3.0) == 0.0


@given(tau_c=st.one_of(st.just(0.0), st.floats(1e-3, 1e3)), K=st.floats(1e-3, 1e3), n=st.floats(0.15, 3.0),
       depth=st.floats(1e-5, 10.0), dt=st.floats(1e-7, 1.0), rho=st.floats(800.0, 3000.0),
       log_excess=st.floats(-8.0, 4.0), log_discharge=st.floats(-8.0, 1.0))
def test_exact_friction_step_residual_over_wide_ranges(tau_c, K, n, depth, dt, rho, log_excess, log_discharge):
    """The exact step satisfies backward Euler through the *independent* inversion tau_b(U).

    |q*| = dt tau_c/rho (1 + 10^log_excess) spans barely-above-yield (q_new ~ 1e-20 |q*|,
    near arrest) to friction-negligible; without yield stress |q*| = 10^log_discharge.
    The step solves the forward law U(S) by Newton; the check inverts q_new/h with
    ``analytic.bed_shear_stress_exact_scalar`` (accurate to ~1e-13 in ln(tau_b/tau_c - 1)).
    Measured residual <= 7e-15 |q*| over 20000 random cases: tolerance 1e-13. (The former
    nested solve returned q_new at round-off level near arrest and failed this, up to 1e2.)
    A warm start from a nearby solve gives the same q_new to 1e-12 relative.
    """
    predicted = dt * tau_c / rho * (1.0 + 10.0**log_excess) if tau_c > 0.0 else 10.0**log_discharge
    new, excess, rate, rate_slope = friction_step(predicted, depth, dt, rho, 0, tau_c, K, n, 0.0, 0.0, 0.0)
    assert 0.0 <= new <= predicted and excess > 0.0  # equal when dt tau_b/rho is below round-off
    stress = analytic.bed_shear_stress_exact_scalar(new / depth, depth, tau_c, K, n)
    assert abs(new + dt * stress / rho - predicted) <= 1e-13 * predicted
    cold = discharge_after_friction(1.001 * predicted, depth, dt, rho, 0, tau_c, K, n)
    warm = friction_step(1.001 * predicted, depth, dt, rho, 0, tau_c, K, n, excess, rate, rate_slope)[0]
    assert warm == pytest.approx(cold, rel=1e-12, abs=1e-14 * predicted)


@given(tau_c=st.floats(1e-3, 1e3), K=st.floats(1e-3, 1e3), depth=st.floats(1e-5, 10.0),
       dt=st.floats(1e-7, 1.0), rho=st.floats(800.0, 3000.0), log_excess=st.floats(-8.0, 4.0))
def test_coussot_friction_step_residual_over_wide_ranges(tau_c, K, depth, dt, rho, log_excess):
    """Same check for Coussot's fit (n = 1/3), against its explicit formula tau_b(U, h).

    The fit is explicit in U, so the residual is evaluated exactly: the solve's own
    accuracy (1e-16 after the last Newton step) plus round-off; tolerance 1e-13 as above.
    """
    n = 1.0 / 3.0
    code = FRICTION_METHOD_CODES["coussot1994"]
    predicted = dt * tau_c / rho * (1.0 + 10.0**log_excess)
    new, excess, rate, rate_slope = friction_step(predicted, depth, dt, rho, code, tau_c, K, n, 0.0, 0.0, 0.0)
    assert 0.0 <= new <= predicted
    stress = analytic.bed_shear_stress_coussot_scalar(new / depth, depth, tau_c, K, n)
    assert abs(new + dt * stress / rho - predicted) <= 1e-13 * predicted
    warm = friction_step(1.001 * predicted, depth, dt, rho, code, tau_c, K, n, excess, rate, rate_slope)[0]
    cold = discharge_after_friction(1.001 * predicted, depth, dt, rho, code, tau_c, K, n)
    assert warm == pytest.approx(cold, rel=1e-12, abs=1e-14 * predicted)


# ------------------------------------------------------------------ uniform flow
UNIFORM_DEPTH = 0.015  # m: U = 0.57 m/s, Froude 1.5 (supercritical: the inflow sets h, the flow sets q)


def _uniform_run(scheme, n_cells):
    grid = Grid(0.0, 0.4, n_cells)
    params = ShallowWaterParameters(slope=THETA, rho=RHO, friction=Friction(MATERIAL_A), scheme=scheme,
                                    boundary_left=Inflow(UNIFORM_DEPTH), boundary_right="outflow")
    # start from rest at the uniform depth: every cell accelerates until friction balances gravity
    result = run(params, grid, UNIFORM_DEPTH, t_end=20.0, output_times=[20.0])
    middle = slice(n_cells // 4, 3 * n_cells // 4)
    return result.q[-1][middle], result.h[-1][middle]


def test_uniform_flow_reaches_open_channel_discharge():
    """The fed channel reaches q = analytic.open_channel_discharge(h_n).

    Relaxation: near the uniform state q - q_n decays at the rate (d tau_b/dU)/(rho h)
    = 0.65 1/s, so after 20 s the residual is ~e^-13 ~ 2e-6 relative (measured 6.4e-6
    with MUSCL at dx = 8 mm, and h uniform to 1e-15). MUSCL reconstructs the linear
    eta exactly, so its gravity source is exact for uniform flow: tolerance 1e-4.

    First order: the hydrostatic reconstruction's source is g h sin(theta)(1 - tan(theta)
    dx/(2h)), an O(dx) deficit on a steep slope (Delestre et al. 2012), amplified in q by
    d ln q/d ln tau_b ~ tau_b/(n (tau_b - tau_c)) ~ 5: measured errors 30 % (dx = 8 mm)
    and 16 % (dx = 4 mm), order 0.9; asserted order in [0.8, 1.2].
    """
    discharge = analytic.open_channel_discharge(UNIFORM_DEPTH, slope=THETA, rho=RHO, rheology=MATERIAL_A)
    q, h = _uniform_run("muscl", 50)
    assert np.max(np.abs(q / discharge - 1.0)) < 1e-4
    assert np.max(np.abs(h / UNIFORM_DEPTH - 1.0)) < 1e-10
    errors = []
    for n_cells in (50, 100):
        q, h = _uniform_run("first", n_cells)
        errors.append(np.max(np.abs(q / discharge - 1.0)))
    order = np.log2(errors[0] / errors[1])
    print(f"first-order uniform-flow discharge errors {errors}, order {order}")
    assert 0.8 < order < 1.2 and errors[1] < 0.2


# ------------------------------------------------------------------ arrest
def test_released_mass_stops_matches_deposit_profile_and_never_creeps():
    """A 12 mm x 0.2 m lock of material A released on the 21 % slope (first order, HLL, dx = 2 mm).

    It comes to rest: every q is exactly 0 at t = 16 s (measured: still moving at 8 s,
    max|u| = 2.5e-4 m/s). Once at rest it stays bit-for-bit at rest (no creep) until
    t = 24 s. Checks against the exact static shapes:

    * front: h within 0.1 m behind the tip vs ``analytic.deposit_front_profile``, relative
      L1 error measured 4.7 % at dx = 2 mm (the profile rises over ~3 cells near the tip,
      where a cell average cannot follow h ~ sqrt(x)). The stopped state depends on the
      dt sequence at the 2 % level (2.9 % for the same release with other output times,
      hence other final steps); asserted < 8 %.
    * upslope thickness: the stopped layer lies below the arrest depth everywhere (a
      static uniform layer thicker than h_c would yield); measured max h = 0.926 h_c and
      median 0.90 h_c (inertia lets the tail thin below h_c before it stops); asserted
      0.85 h_c < median, max <= 1.0 h_c.
    * mass: conserved to round-off (walls at both ends).

    Why first order stops in finite time: the exact model does not. Its body drains as a
    kinematic wave with q ~ (h - h_c)^(1+1/n), so h - h_c decays like t^-n and never
    reaches 0 (Matson & Hogg 2007, model guide, 'Sources' 7; verified with MUSCL in
    :func:`test_muscl_release_approaches_arrest_like_t_to_the_minus_n`). The first-order
    scheme's numerical diffusion spreads the thinning body below h_c, where every cell
    meets the discrete yield criterion and stops exactly. The front shape of the stopped
    deposit is set by the static yield balance only, which is what is compared here.
    """
    grid = Grid(0.0, 1.2, 600)
    params = ShallowWaterParameters(slope=THETA, rho=RHO, friction=Friction(MATERIAL_A), scheme="first",
                                    boundary_left="wall", boundary_right="wall")
    h0 = rectangular_lock(grid, x_gate=0.3, depth=0.012, x_start=0.1)
    result = run(params, grid, h0, t_end=24.0, output_times=[8.0, 16.0, 24.0])
    assert np.any(result.q[0] != 0.0)
    assert np.all(result.q[1] == 0.0) and np.all(result.q[2] == 0.0)
    assert np.array_equal(result.h[1], result.h[2])  # no creep
    assert np.max(np.abs(result.mass_history - result.mass_history[0])) < 1e-15

    deposit = result.h[2]
    wet = deposit > 1e-4
    front = result.front_positions[-1]
    behind = front - result.x
    near_front = (behind > 0.0) & (behind < 0.1) & wet
    exact = analytic.deposit_front_profile(behind[near_front], slope=THETA, rho=RHO, rheology=MATERIAL_A)
    front_error = np.sum(np.abs(deposit[near_front] - exact)) / np.sum(exact)
    median, highest = np.median(deposit[wet]) / ARREST_DEPTH, deposit.max() / ARREST_DEPTH
    print(f"deposit: front {front:.4f} m, front-profile L1 rel {front_error:.4f}, "
          f"median h/h_c {median:.3f}, max h/h_c {highest:.3f}")
    assert front_error < 0.08
    assert 0.85 < median and highest <= 1.0


def test_muscl_release_approaches_arrest_like_t_to_the_minus_n():
    """The same release with MUSCL (minmod, HLL, dx = 4 mm) follows the exact slow arrest.

    Upslope of its front the released body is a layer slightly thicker than h_c that
    drains as a kinematic wave: with q(h) ~ C (h - h_c)^(1+1/n) near h_c (uniform-flow
    discharge law), the rarefaction q'(h) = (x - x_rear)/t gives h - h_c ~ t^-n at any
    point and u ~ (h - h_c)^(1+1/n) ~ t^-(1+n) (Matson & Hogg 2007; model guide,
    'Sources' 7: "deviations decay like t^(-n)"). So the exact model comes to rest only as t -> infinity, and a
    scheme that resolves the body, as MUSCL does, must not stop in finite time: no
    physically justified change makes it (the first-order scheme stops only through its
    numerical diffusion, see the test above). What is checked instead:

    * the median excess thickness median(h)/h_c - 1 of the wet cells, at t = 6, 12, 24,
      48 s, decays with the fitted exponent -n = -1/3 (measured -0.331 here, and -0.316
      from 8 to 96 s at dx = 2 mm); tolerance 0.06, about 20 %, for the inertia and
      pressure-gradient corrections to the similarity law at h - h_c ~ 0.2 h_c;
    * max|u| decays with the exponent -(1 + n) = -4/3 (measured -1.25); tolerance 0.2;
    * the body stays above the arrest depth (measured min 1.115 h_c at 48 s between x = 0.15 m and 0.1 m behind the tip)
      and its front matches ``analytic.deposit_front_profile`` within 0.1 m of the tip:
      relative L1 error measured 9.1 % at dx = 4 mm (the body is not yet at rest, 15 % above
      h_c; first order at dx = 2 mm: 4.7 %); asserted < 12 %;
    * SSP-RK2 with friction per stage: a cell that stops has q = 0 exactly, never the
      geometric remnants q/2, q/4, ... (no |q| below 1e-30; friction inside the second
      stage followed by the plain RK average left 3-9 such cells at each output time,
      and an exponent -0.383); mass conserved to round-off.
    """
    grid = Grid(0.0, 1.2, 300)
    params = ShallowWaterParameters(slope=THETA, rho=RHO, friction=Friction(MATERIAL_A), scheme="muscl",
                                    boundary_left="wall", boundary_right="wall")
    h0 = rectangular_lock(grid, x_gate=0.3, depth=0.012, x_start=0.1)
    times = np.array([6.0, 12.0, 24.0, 48.0])
    result = run(params, grid, h0, t_end=times[-1], output_times=times)
    wet = result.h > 1e-4
    median_excess = np.array([np.median(h[w]) for h, w in zip(result.h, wet)]) / ARREST_DEPTH - 1.0
    fastest = np.max(np.abs(result.u), axis=1)
    thickness_exponent = np.polyfit(np.log(times), np.log(median_excess), 1)[0]
    speed_exponent = np.polyfit(np.log(times), np.log(fastest), 1)[0]
    n = MATERIAL_A.n
    print(f"MUSCL arrest: median excess {median_excess}, exponent {thickness_exponent:.3f}; "
          f"max|u| {fastest}, exponent {speed_exponent:.3f}")
    assert abs(thickness_exponent + n) < 0.06
    assert abs(speed_exponent + 1.0 + n) < 0.2
    assert np.all(np.diff(median_excess) < 0.0) and np.all(median_excess > 0.0)

    final = result.h[-1]
    front = result.front_positions[-1]
    behind = front - result.x
    body = (result.x > 0.15) & (behind > 0.1)  # away from the rear edge and the front
    assert np.all(final[body] > ARREST_DEPTH)
    near_front = (behind > 0.0) & (behind < 0.1) & wet[-1]
    exact = analytic.deposit_front_profile(behind[near_front], slope=THETA, rho=RHO, rheology=MATERIAL_A)
    front_error = np.sum(np.abs(final[near_front] - exact)) / np.sum(exact)
    print(f"MUSCL front-profile L1 rel {front_error:.4f}, body min h/h_c {final[body].min() / ARREST_DEPTH:.3f}")
    assert front_error < 0.12
    moving = result.q != 0.0
    assert not np.any(moving & (np.abs(result.q) < 1e-30))
    assert np.max(np.abs(result.mass_history - result.mass_history[0])) < 1e-15


def test_coussot_friction_also_stops_the_mass():
    """Same release with method="coussot1994": it stops too (all q = 0) and conserves mass."""
    grid = Grid(0.0, 1.2, 300)
    params = ShallowWaterParameters(slope=THETA, rho=RHO, friction=Friction(MATERIAL_A, method="coussot1994"),
                                    scheme="first", boundary_left="wall", boundary_right="wall")
    h0 = rectangular_lock(grid, x_gate=0.3, depth=0.012, x_start=0.1)
    result = run(params, grid, h0, t_end=30.0)
    assert np.all(result.final_q == 0.0)
    assert result.final_h.max() <= ARREST_DEPTH
    assert np.max(np.abs(result.mass_history - result.mass_history[0])) < 1e-15


# ------------------------------------------------------------------ yield criterion
@pytest.mark.parametrize("scheme,scale", [("first", 0.9), ("muscl", 0.8)])
def test_subcritical_deposit_stays_at_rest_and_steep_one_yields(scheme, scale):
    """The yield criterion includes the pressure gradient, discretely.

    A layer shaped like ``scale`` times the exact critical deposit profile (tip at 0.35 m,
    wall upslope, dx = 1 mm) satisfies h (sin(theta) + cos(theta) dh/dx_up) < scale tau_c/(rho g):
    it is below yield everywhere, so it must stay bit-for-bit at rest (q = 0 in every cell,
    h unchanged after 2 s). The margin needed is 10 % at first order; MUSCL needs 20 %
    because its limited slope at the tip cell, where h ~ sqrt(x), overestimates the surface
    gradient (measured: at 0.9 one tip cell yields within 1 ms; at 0.8 none does).

    Conversely, the same profile compressed 3x along the slope, with h <= 0.95 h_c
    everywhere, would stay at rest under a gravity-only criterion rho g h sin(theta) < tau_c,
    but its front is steeper than critical: the pressure gradient must make it yield
    (measured 24-29 moving cells after 1 ms).
    """
    grid = Grid(0.0, 0.4, 400)
    upslope = 0.35 - grid.centres
    params = ShallowWaterParameters(slope=THETA, rho=RHO, friction=Friction(MATERIAL_A), scheme=scheme,
                                    boundary_left="wall", boundary_right="outflow")

    def profile(factor, stretch):
        exact = analytic.deposit_front_profile(np.maximum(stretch * upslope, 0.0), slope=THETA, rho=RHO,
                                               rheology=MATERIAL_A)
        return np.where(upslope > 0.0, factor * exact, 0.0)

    subcritical = profile(scale, 1.0)
    result = run(params, grid, subcritical, t_end=2.0, output_times=[1e-3, 2.0])
    assert np.all(result.q == 0.0)
    assert np.array_equal(result.h[-1], subcritical)

    steep = profile(0.95, 3.0)
    assert np.all(RHO * 9.81 * np.sin(THETA) * steep < MATERIAL_A.tau_c)
    result = run(params, grid, steep, t_end=1e-3)
    assert np.count_nonzero(result.final_q) > 10
