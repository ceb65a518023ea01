"""Herschel-Bulkley bed friction, implicit, that can stop the flow but never reverse it.

Operator splitting: each explicit stage (:mod:`sw1d.solver`) first advances
h and q with the fluxes and the gravity source, giving a predicted discharge q*. Then
friction alone acts, backward Euler in time::

    q_new = q* - dt tau_b(|q_new|/h, h)/rho * sign(q_new)

with tau_b(U, h) >= tau_c the bed stress of uniform flow (``analytic.bed_shear_stress``:
the exact HB inversion, or Coussot's 1994 fit), increasing in U. Written for the
magnitude s = |q_new| with sign(q_new) = sign(q*)::

    phi(s) = s + dt tau_b(s/h, h)/rho - |q*| = 0,     phi increasing.

* If phi(0) = dt tau_c/rho - |q*| >= 0 the cell stops: q_new = 0 exactly. This is the
  yield criterion: q*/dt is the discrete driving force per unit area over rho,
  g h sin(theta) - g cos(theta) h d(h)/dx plus the momentum flux, i.e. the gravity AND
  pressure-gradient terms of the discretisation, so a deposit whose surface slope
  balances gravity to within tau_c/(rho h) stays at rest.
* Otherwise the unique root lies in (0, |q*|): friction reduces |q| but can never
  change its sign. It is found by the Illinois variant of regula falsi to 1e-12
  relative, starting from the bracket [max(0, explicit-friction guess), |q*| - dt tau_c/rho].

A deposit must also not creep through the *mass* numerical diffusion of the Riemann
solver, which would move mass between two cells at rest whose depths differ: with
friction on, faces between two cells with q = 0 exactly use the ``at_rest`` fluxes of
:mod:`sw1d.riemann` (mass diffusion dropped). As soon as a cell yields, its q becomes
nonzero and the full flux applies from the next stage on.

Implicit friction has no time-step restriction: dt is set by the CFL condition alone.
"""
from __future__ import annotations

import math

import numba

from analytic import bed_shear_stress_coussot_scalar, bed_shear_stress_exact_scalar

FRICTION_METHOD_CODES = {"exact": 0, "coussot1994": 1}
_MAX_ITERATIONS = 200
_RELATIVE_TOLERANCE = 1e-12


@numba.njit(cache=True, inline="always")
def bed_stress(method_code, speed, depth, tau_c, K, n):
    """tau_b(U, h) [Pa] for the :data:`FRICTION_METHOD_CODES` code (U >= 0)."""
    if method_code == 0:
        return bed_shear_stress_exact_scalar(speed, depth, tau_c, K, n)
    return bed_shear_stress_coussot_scalar(speed, depth, tau_c, K, n)


@numba.njit(cache=True)
def _residual(discharge_magnitude, predicted_magnitude, depth, dt_over_rho, method_code, tau_c, K, n):
    speed = discharge_magnitude / depth
    return discharge_magnitude + dt_over_rho * bed_stress(method_code, speed, depth, tau_c, K, n) - predicted_magnitude


@numba.njit(cache=True)
def discharge_after_friction(predicted_discharge, depth, dt, rho, method_code, tau_c, K, n):
    """Backward-Euler friction step of one cell (module docstring): q_new from q*."""
    magnitude = abs(predicted_discharge)
    if magnitude == 0.0 or depth <= 0.0:
        return 0.0
    dt_over_rho = dt / rho
    low = 0.0
    residual_low = _residual(low, magnitude, depth, dt_over_rho, method_code, tau_c, K, n)
    if residual_low >= 0.0:
        return 0.0  # below the yield criterion: the cell stops (or stays) at rest
    # tau_b >= tau_c, so the root is at most |q*| - dt tau_c/rho = -phi(0) > 0: the upper end.
    high = -residual_low
    residual_high = _residual(high, magnitude, depth, dt_over_rho, method_code, tau_c, K, n)
    if residual_high <= 0.0:
        return math.copysign(high, predicted_discharge)  # tau_b = tau_c to round-off
    # Explicit-friction guess s1 = |q*| - dt tau_b(high/h)/rho: since tau_b increases with U,
    # phi(s1) = dt (tau_b(s1/h) - tau_b(high/h))/rho <= 0, so s1 > 0 is a valid lower end and
    # the bracket shrinks to width dt (tau_b - tau_c)/rho, where phi is nearly linear.
    explicit_guess = high - residual_high
    if explicit_guess > 0.0:
        residual_guess = _residual(explicit_guess, magnitude, depth, dt_over_rho, method_code, tau_c, K, n)
        if residual_guess == 0.0:
            return math.copysign(explicit_guess, predicted_discharge)
        low, residual_low = explicit_guess, residual_guess
    side = 0
    root = high
    for _ in range(_MAX_ITERATIONS):
        root = (low * residual_high - high * residual_low) / (residual_high - residual_low)
        if not (low < root < high):
            root = 0.5 * (low + high)
        residual = _residual(root, magnitude, depth, dt_over_rho, method_code, tau_c, K, n)
        if residual > 0.0:
            high, residual_high = root, residual
            if side == 1:
                residual_low *= 0.5  # Illinois: halve the retained end's residual
            side = 1
        elif residual < 0.0:
            low, residual_low = root, residual
            if side == -1:
                residual_high *= 0.5
            side = -1
        else:
            break
        if high - low <= _RELATIVE_TOLERANCE * magnitude:
            break
    return math.copysign(root, predicted_discharge)


@numba.njit(cache=True)
def apply_friction(depth, discharge, dt, rho, method_code, tau_c, K, n, dry_depth, first, last):
    """Replace q* by q_new in cells first .. last-1 (in place); dry cells get q = 0."""
    for i in range(first, last):
        if depth[i] <= dry_depth:
            discharge[i] = 0.0
        else:
            discharge[i] = discharge_after_friction(discharge[i], depth[i], dt, rho, method_code, tau_c, K, n)
