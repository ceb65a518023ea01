"""Herschel-Bulkley friction: uniform flow, arrest and deposit shape, no creep, mass.

Material A of Laigle & Coussot (NOTES.md section 1): rho = 1410 kg/m^3, tau_c = 19 Pa,
K = 3.5 Pa s^n, n = 1/3, slope 21 % (theta = 11.86 deg); arrest depth
h_c = tau_c/(rho g sin(theta)) = 6.68 mm, deposit length scale 31.8 mm.
"""
import numpy as np
import pytest

import analytic
from sw1d import Friction, Grid, Inflow, ShallowWaterParameters, rectangular_lock, run
from sw1d.friction import discharge_after_friction, FRICTION_METHOD_CODES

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

    First order on purpose: the exact approach to arrest is slow (the tail drains like
    U ~ (h - h_c)^(1+1/n), NOTES.md: deviations decay like t^-n). With MUSCL the same
    release is still moving at 96 s (max|u| 1.4e-4 m/s, tail at 1.10 h_c, 135 cells with
    q != 0; measured once, 48 s of CPU), so first order stops sooner partly through its
    numerical diffusion, which spreads the tail below h_c. The front shape of the stopped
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
