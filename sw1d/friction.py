"""Herschel-Bulkley bed friction, implicit, that can stop the flow but never reverse it.

Operator splitting: each explicit stage (:mod:`sw1d.solver`) first advances
h and q with the fluxes and the gravity source, giving a predicted discharge q*. Then
friction alone acts, backward Euler over the time dt that the stage's explicit update
carries in the step (dt; dt/2 for the final combination of SSP-RK2)::

    q_new = q* - dt tau_b(|q_new|/h, h)/rho * sign(q_new)

with tau_b(U, h) >= tau_c the bed stress of uniform flow (``analytic.bed_shear_stress``:
the exact HB law, or Coussot's 1994 fit), increasing in U. Written for the
magnitude s = |q_new| with sign(q_new) = sign(q*)::

    phi(s) = s + dt tau_b(s/h, h)/rho - |q*| = 0,     phi increasing.

* If phi(0) = dt tau_c/rho - |q*| >= 0 the cell stops: q_new = 0 exactly. This is the
  yield criterion: q*/dt is the discrete driving force per unit area over rho,
  g h sin(theta) - g cos(theta) h d(h)/dx plus the momentum flux, i.e. the gravity AND
  pressure-gradient terms of the discretisation, so a deposit whose surface slope
  balances gravity to within tau_c/(rho h) stays at rest.
* Otherwise the unique root lies in (0, |q*|): friction reduces |q| but can never
  change its sign.

How the root is found: in the unknown stress rather than the discharge. Both laws
give, at a fixed excess stress x = tau_b - tau_c > 0, a mean velocity proportional to
the depth, U = h g(x),
with g in closed form: the exact law's forward direction
(``analytic.mean_velocity_from_excess_stress_scalar``), or Coussot's fit solved for U,
g = (x/k)^(1/(0.9 n)), k = 1.93 tau_c^0.1 K^0.9. The step reads::

    h^2 g(x) + dt x/rho = |q*| - dt tau_c/rho = "available" > 0,

monotone in x, both terms power laws asymptotically. No nested iteration: each Newton
iteration costs one power. It starts from the cell's previous solve (x, g, g'), which
makes the first Newton step free (warm start), else from the asymptotic inverse of
the law, with a bracket and a log-variable safeguard (:func:`excess_stress_after_friction`).
q_new = h^2 g(x), so the bed-stress law and the momentum balance hold together: for the
exact law the measured backward-Euler residual |q_new + dt tau_b(q_new/h)/rho - |q*|| is
<= 7e-15 |q*| over 20000 random cases spanning tau_c, K in [1e-3, 1e3], n in [0.15, 3],
h in [1e-5, 10] m, dt in [1e-7, 1] s.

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

from analytic import mean_velocity_from_excess_stress_scalar

FRICTION_METHOD_CODES = {"exact": 0, "coussot1994": 1}
_MAX_ITERATIONS = 200
_COUSSOT_EXPONENT = 0.9  # tau_b - tau_c = k (U/h)^(0.9 n) (Coussot 1994)
_CONVERGED_BEFORE_LAST_STEP = 1e-8  # Newton: relative residual after which one last step suffices
_WARM_ITERATIONS = 4  # plain Newton from the previous solve; the bracketed solve takes over after
_LOG_FOUR = math.log(4.0)
_LOG_TWO = math.log(2.0)


@numba.njit(cache=True)
def coussot_coefficient(tau_c, K):
    """k [Pa s^(0.9 n)] of Coussot's fit written tau_b - tau_c = k (U/h)^(0.9 n): 1.93 tau_c^0.1 K^0.9."""
    return 1.93 * tau_c**0.1 * K**0.9


@numba.njit(cache=True, inline="always")
def shear_rate_from_excess_stress(method_code, excess, tau_c, K, n, coefficient):
    """g = U/h [1/s] and dg/dx of the bed-stress law at excess stress x = tau_b - tau_c [Pa].

    Both laws give U proportional to h at given stress: U = h g(x).
    exact: ``analytic.mean_velocity_from_excess_stress_scalar`` at unit depth;
    coussot1994: the fit inverted, g = (x/k)^(1/(0.9 n)), k = :func:`coussot_coefficient`.
    """
    if method_code == 0:
        return mean_velocity_from_excess_stress_scalar(excess, 1.0, tau_c, K, n)
    if not excess > 0.0:
        return 0.0, 0.0
    exponent = 1.0 / (_COUSSOT_EXPONENT * n)
    ratio = excess / coefficient
    rate_over_ratio = ratio ** (exponent - 1.0)
    return rate_over_ratio * ratio, exponent * rate_over_ratio / coefficient


@numba.njit(cache=True)
def _log_excess_bounds_of_inverse(method_code, log_speed, depth, tau_c, K, n, coefficient):
    """Bounds on ln x, x = tau_b(U, h) - tau_c the excess bed stress at mean speed U.

    exact, from the asymptotes of the discharge law (``analytic.uniform_flow``): with
    Gamma = (U/h)(K/tau_c)^(1/n) and r = x/tau_c,
    max(w_small, w_large) <= ln r <= max(w_small + n/(n+1) ln 4, w_large + n ln 4);
    without yield stress x = K ((2n+1) U/(n h))^n exactly. coussot1994: explicit,
    x = k (U/h)^(0.9 n). Where exact, both bounds are equal.
    """
    if method_code == 1:
        exact = math.log(coefficient) + _COUSSOT_EXPONENT * n * (log_speed - math.log(depth))
        return exact, exact
    if tau_c == 0.0:
        exact = n * (log_speed - math.log(depth) + math.log((2.0 * n + 1.0) / n)) + math.log(K)
        return exact, exact
    log_tau_c = math.log(tau_c)
    log_gamma = log_speed - math.log(depth) + (math.log(K) - log_tau_c) / n
    w_small = n / (n + 1.0) * (log_gamma + math.log((n + 1.0) / n))
    w_large = n * (log_gamma + math.log((2.0 * n + 1.0) / n))
    low = max(w_small, w_large) + log_tau_c
    high = max(w_small + n / (n + 1.0) * _LOG_FOUR, w_large + n * _LOG_FOUR) + log_tau_c
    return low, high


@numba.njit(cache=True)
def _excess_stress_from_guess(available, depth, dt_over_rho, method_code, tau_c, K, n, coefficient,
                              guess, guess_rate, guess_rate_slope):
    """Plain Newton on F(x) = h^2 g(x) + (dt/rho) x - available from a previous solve.

    g(x) = U(tau_c + x)/h (the forward law per unit depth: U is proportional to h), so
    the previous solve's (x, g, g') give the first Newton step for the new (available,
    h, dt) exactly, without evaluating the law; each further iteration costs one power.
    Returns (x, q_new, g, g', converged); gives up (converged False) after a few
    iterations or if x leaves x > 0, and the caller then runs the bracketed solve.
    """
    excess, rate, rate_slope = guess, guess_rate, guess_rate_slope
    depth_squared = depth * depth
    for iteration in range(_WARM_ITERATIONS):
        if iteration > 0:
            rate, rate_slope = shear_rate_from_excess_stress(method_code, excess, tau_c, K, n, coefficient)
        residual = depth_squared * rate + dt_over_rho * excess - available
        step = -residual / (depth_squared * rate_slope + dt_over_rho)
        excess += step
        if not excess > 0.0:
            break
        if abs(residual) <= _CONVERGED_BEFORE_LAST_STEP * available:
            rate += rate_slope * step  # the law linearised at the last evaluated x
            return excess, depth_squared * rate, rate, rate_slope, True
    return excess, 0.0, 0.0, 0.0, False


@numba.njit(cache=True)
def excess_stress_after_friction(available, depth, dt_over_rho, method_code, tau_c, K, n,
                                 guess, guess_rate, guess_rate_slope):
    """x = tau_b - tau_c > 0 [Pa] with h U(tau_c + x) + (dt/rho) x = ``available`` > 0.

    The friction step in the unknown stress (module docstring), with the closed-form
    law U = h g(x) of :func:`shear_rate_from_excess_stress`. Returns (x, q_new, g(x), g'(x)) with q_new = h U(x) in [0, available];
    g and g' [1/s, 1/(s Pa)] are the warm start of the next solve in this cell.

    Convergence: Newton converges quadratically, so once a residual is below 1e-8 of
    ``available`` the next iterate x_k+1 = x_k + d is good to ~1e-16 (times
    F'' available/F'^2 = O(1) for power laws). It is returned without a new evaluation,
    with q_new = h^2 (g(x_k) + g'(x_k) d), the linearised law, accurate relative to q_new
    itself (also near arrest, where q_new << available and available - (dt/rho) x would
    be round-off).

    ``guess`` > 0 with its ``guess_rate`` = g(guess), ``guess_rate_slope`` = g'(guess)
    (the previous solve in this cell) starts plain Newton on x. Without one, or if that
    does not converge at once: safeguarded Newton on w = ln x for
    G(w) = ln(h U + (dt/rho) x) - ln(available). Both terms are power laws of x
    asymptotically, so dG/dw lies between min(1, 1/n) and 1 + 1/n and G is nearly linear
    in w; a bisection step replaces Newton whenever it would leave the bracket.
    """
    coefficient = coussot_coefficient(tau_c, K) if method_code == 1 else 0.0
    if guess > 0.0:
        excess, discharge, rate, rate_slope, converged = _excess_stress_from_guess(
            available, depth, dt_over_rho, method_code, tau_c, K, n, coefficient, guess, guess_rate, guess_rate_slope)
        if converged:
            return excess, min(max(discharge, 0.0), available), rate, rate_slope
    # Bracket. Both terms are >= 0, so each is <= available: x <= available/(dt/rho) and
    # x <= tau_b(available/h) - tau_c. At the root one of them is >= available/2.
    log_available = math.log(available)
    log_speed = log_available - math.log(depth)
    inverse_low, inverse_high = _log_excess_bounds_of_inverse(method_code, log_speed, depth, tau_c, K, n, coefficient)
    w_high = inverse_high
    # halving U lowers both asymptotic bounds by at most n ln 2: a lower bound of the
    # excess stress at speed available/(2h)
    w_low = inverse_low - n * _LOG_TWO
    if dt_over_rho > 0.0:
        log_friction_limit = log_available - math.log(dt_over_rho)
        w_high = min(w_high, log_friction_limit)
        w_low = min(w_low, log_friction_limit - _LOG_TWO)
    # cold start: the root when the friction impulse is negligible (the usual case,
    # dt tau_b/rho << |q|), by the lower asymptotic bound of tau_b, clipped to the bracket
    w = min(max(inverse_low, w_low), w_high)
    depth_squared = depth * depth
    excess = math.exp(w)
    rate, rate_slope = 0.0, 0.0
    for _ in range(_MAX_ITERATIONS):
        excess = math.exp(w)
        rate, rate_slope = shear_rate_from_excess_stress(method_code, excess, tau_c, K, n, coefficient)
        total = depth_squared * rate + dt_over_rho * excess
        residual = math.log(total) - log_available  # ~ relative residual F/available
        if residual > 0.0:
            w_high = w
        else:
            w_low = w
        w_next = w - residual * total / (excess * (depth_squared * rate_slope + dt_over_rho))
        if abs(residual) <= _CONVERGED_BEFORE_LAST_STEP and w_low <= w_next <= w_high:
            next_excess = math.exp(w_next)
            rate += rate_slope * (next_excess - excess)  # the law linearised at the last evaluated x
            excess = next_excess
            break
        if w_high - w_low <= 1e-15 * (1.0 + abs(w)):
            break
        if not (w_low < w_next < w_high):
            w_next = 0.5 * (w_low + w_high)  # Newton left the bracket: bisect instead
        w = w_next
    return excess, min(max(depth_squared * rate, 0.0), available), rate, rate_slope


@numba.njit(cache=True)
def friction_step(predicted_discharge, depth, dt, rho, method_code, tau_c, K, n,
                  guess, guess_rate, guess_rate_slope):
    """Backward-Euler friction step of one cell (module docstring).

    Returns (q_new, x, g, g'): x = tau_b - tau_c [Pa] with g = U/h, g' = dg/dx there,
    the warm start of the next solve (all 0 when the cell stops). ``guess`` = 0: cold start.
    """
    magnitude = abs(predicted_discharge)
    if magnitude == 0.0 or depth <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    dt_over_rho = dt / rho
    available = magnitude - dt_over_rho * tau_c  # = -phi(0)
    if available <= 0.0:
        return 0.0, 0.0, 0.0, 0.0  # below the yield criterion: the cell stops (or stays) at rest
    excess, discharge, rate, rate_slope = excess_stress_after_friction(
        available, depth, dt_over_rho, method_code, tau_c, K, n, guess, guess_rate, guess_rate_slope)
    return math.copysign(discharge, predicted_discharge), excess, rate, rate_slope


@numba.njit(cache=True)
def discharge_after_friction(predicted_discharge, depth, dt, rho, method_code, tau_c, K, n):
    """Backward-Euler friction step of one cell (module docstring): q_new from q* (cold start)."""
    return friction_step(predicted_discharge, depth, dt, rho, method_code, tau_c, K, n, 0.0, 0.0, 0.0)[0]


@numba.njit(cache=True)
def apply_friction(depth, discharge, excess_stress, rate, rate_slope, dt, rho, method_code, tau_c, K, n,
                   dry_depth, first, last):
    """Replace q* by q_new in cells first .. last-1 (in place); dry cells get q = 0.

    ``excess_stress`` [Pa], ``rate`` and ``rate_slope`` hold x = tau_b - tau_c, g = U/h and
    dg/dx of each cell's last exact solve; they warm-start the next one (a convergence
    aid only: the root does not depend on them) and are updated in place.
    """
    for i in range(first, last):
        if depth[i] <= dry_depth:
            discharge[i] = 0.0
            excess_stress[i] = 0.0
        else:
            discharge[i], excess_stress[i], rate[i], rate_slope[i] = friction_step(
                discharge[i], depth[i], dt, rho, method_code, tau_c, K, n,
                excess_stress[i], rate[i], rate_slope[i])
