"""Steady uniform Herschel-Bulkley flow down a wide incline, and its bed shear stress.

Geometry and notation (SI units): a layer of depth ``h`` [m] on a bed inclined at
``theta`` [rad], ``z`` [m] measured from the bed along the normal, density ``rho``
[kg/m^3], gravity ``g`` [m/s^2]. The momentum balance of uniform flow gives the shear
stress profile (model guide, 'Sources' 2: the uniform-flow formulas)::

    tau(z) = rho g sin(theta) (h - z),     wall (bed) stress S = tau(0) = rho g sin(theta) h.

The material yields where tau > tau_c, i.e. below ``h0 = h - h_p`` with the plug
thickness ``h_p = tau_c / (rho g sin(theta)) = h tau_c / S``; it moves as a rigid plug
above. Integrating tau_c + K (du/dz)^n = tau(z) (paper eq. 5) from the no-slip bed::

    u(z) = n/(n+1) (S/(K h))^(1/n) [h0^(1+1/n) - (h0 - z)^(1+1/n)]     z <= h0
    u(z) = n/(n+1) (S/(K h))^(1/n) h0^(1+1/n)                          z >= h0 (plug)

and the discharge per unit width::

    q(S) = n/((n+1)(2n+1)) (S/(K h))^(1/n) h0^(1+1/n) [(2n+1) h - n h0].

Newtonian check: q = rho g sin(theta) h^3 / (3 mu).

Bed shear stress of a depth-averaged model
------------------------------------------
A shallow-water solver knows the depth ``h`` and the mean velocity ``U = q/h`` of a
cell, and needs the bed stress ``tau_b``. Assuming the velocity profile is the uniform
one, ``tau_b`` is the wall stress ``S`` for which ``q(S)/h = U``: we invert the discharge
law. In dimensionless form, with the excess stress ratio ``r = tau_b/tau_c - 1 >= 0`` and
the dimensionless shear rate ``Gamma = (U/h) (K/tau_c)^(1/n)``, the law above becomes::

    Gamma = c r^(1+1/n) (2n+1 + (n+1) r) / (1+r)^2,       c = n/((n+1)(2n+1))        (*)

(substitute h0/h = r/(1+r) and S/tau_c = 1+r). The right side increases monotonically
from 0 at r = 0 (U = 0 gives tau_b = tau_c, the static threshold) to infinity. It lies
below both of its asymptotes, n/(n+1) r^(1+1/n) (r -> 0) and n/(2n+1) r^(1/n) (r -> inf),
and above a quarter of the relevant one, which brackets the root in ``w = ln r`` within
an interval of width at most ``max(n, n/(n+1)) ln 4``. We solve ``ln(rhs) = ln Gamma`` for
``w`` by Newton's method safeguarded by that bracket: ``ln(rhs)`` is smooth, with a slope
d ln(rhs)/dw between 1/n and 1 + 1/n, so Newton converges in a handful of iterations
from the bracket's lower end, uniformly over all Gamma from 1e-300 to 1e300.

Without yield stress (tau_c = 0) the inversion is closed form:
``tau_b = K ((2n+1) U / (n h))^n`` (power-law fluid).

The empirical fit of Coussot (1994), used by Laigle & Coussot (1997) for n = 1/3::

    tau_b = tau_c (1 + 1.93 G^(-0.9)),      G = (tau_c/K) (h/U)^n,

is ``method="coussot1994"``. It is within ~2 % of the exact inversion for shallow
(h <= 2 cm) material-A flows and 4-12 % low at 5-14 cm (model guide, 'Sources' 2).

The ``*_scalar`` functions are ``numba.njit`` versions for solvers that call them per
cell per step; :func:`bed_shear_stress` is the validated, vectorised public API.
The forward law, U = q(S)/h from the wall stress S, is closed form
(:func:`mean_velocity_from_bed_stress_scalar`, and
:func:`mean_velocity_from_excess_stress_scalar` with dU/dS, taking S - tau_c to stay
accurate at the threshold): a solver whose unknown is the stress needs no inversion.
"""
from __future__ import annotations

import math

import numba
import numpy as np

from . import validation as check
from .rheology import HerschelBulkley

__all__ = [
    "open_channel_velocity",
    "open_channel_discharge",
    "bed_shear_stress",
    "arrest_depth",
    "bed_shear_stress_exact_scalar",
    "bed_shear_stress_coussot_scalar",
    "mean_velocity_from_bed_stress_scalar",
    "mean_velocity_from_excess_stress_scalar",
    "COUSSOT_FLOW_INDEX",
]

#: The flow index for which Coussot's (1994) bed-stress fit was established (n = 1/3).
COUSSOT_FLOW_INDEX = 1.0 / 3.0
_COUSSOT_INDEX_TOLERANCE = 1e-6
_LOG_FOUR = math.log(4.0)
_MAX_NEWTON_ITERATIONS = 60
_EXP_OVERFLOW_GUARD = 700.0  # exp(700) ~ 1e304: beyond it r is treated by its asymptote


# ---------------------------------------------------------------- steady profiles
def _driving_stress_gradient(slope, rho, g):
    """rho g sin(theta) [Pa/m], the shear stress gradient of uniform flow."""
    return rho * g * math.sin(slope)


def arrest_depth(*, slope, rho, rheology: HerschelBulkley, g=9.81) -> float:
    """Depth below which a uniform layer cannot flow: h_c = tau_c / (rho g sin(theta)) [m].

    It is also the plug thickness of any flowing uniform layer (model guide, 'Sources' 2);
    ``inf`` on a horizontal bed (theta = 0) when tau_c > 0, and 0 for tau_c = 0.
    """
    slope = check.bed_angle("slope", slope)
    rho = check.positive("rho", rho)
    g = check.positive("g", g)
    rheology = check.herschel_bulkley("rheology", rheology)
    if rheology.tau_c == 0.0:
        return 0.0
    gradient = _driving_stress_gradient(slope, rho, g)
    return math.inf if gradient == 0.0 else rheology.tau_c / gradient


def open_channel_velocity(z, *, depth, slope, rho, rheology: HerschelBulkley, g=9.81):
    """Velocity u(z) [m/s] of steady uniform HB flow of depth ``depth`` down the incline.

    ``z`` [m], scalar or array, is the distance from the bed, 0 <= z <= depth. With
    S = rho g sin(theta) h and h0 = h - tau_c/(rho g sin(theta))::

        u(z) = n/(n+1) (S/(K h))^(1/n) [h0^(1+1/n) - (h0 - min(z, h0))^(1+1/n)]

    (model guide, 'Sources' 2; paper eq. 5 integrated). Zero everywhere when h <= h_c.
    """
    depth = check.positive("depth", depth)
    slope = check.bed_angle("slope", slope)
    rho = check.positive("rho", rho)
    g = check.positive("g", g)
    rheology = check.herschel_bulkley("rheology", rheology)
    z = check.array_within("z", z, 0.0, depth)
    n, K = rheology.n, rheology.K
    gradient = _driving_stress_gradient(slope, rho, g)
    sheared = depth - (rheology.tau_c / gradient if gradient > 0.0 else math.inf)
    if sheared <= 0.0:
        return np.zeros_like(z)[()]
    exponent = 1.0 + 1.0 / n
    prefactor = n / (n + 1.0) * (gradient / K) ** (1.0 / n)
    distance_to_plug = np.maximum(sheared - z, 0.0)
    return (prefactor * (sheared**exponent - distance_to_plug**exponent))[()]


def open_channel_discharge(depth, *, slope, rho, rheology: HerschelBulkley, g=9.81):
    """Discharge per unit width q [m^2/s] of steady uniform HB flow, vectorised over depth.

    ``q = n/((n+1)(2n+1)) (rho g sin(theta)/K)^(1/n) h0^(1+1/n) [(2n+1) h - n h0]``,
    h0 = max(h - h_c, 0) (model guide, 'Sources' 2). Newtonian: rho g sin(theta) h^3/(3 mu).
    """
    depth = check.positive_array("depth", depth)
    slope = check.bed_angle("slope", slope)
    rho = check.positive("rho", rho)
    g = check.positive("g", g)
    rheology = check.herschel_bulkley("rheology", rheology)
    n, K = rheology.n, rheology.K
    gradient = _driving_stress_gradient(slope, rho, g)
    if gradient == 0.0:
        return np.zeros_like(depth)[()]
    sheared = np.maximum(depth - rheology.tau_c / gradient, 0.0)
    prefactor = n / ((n + 1.0) * (2.0 * n + 1.0)) * (gradient / K) ** (1.0 / n)
    return (prefactor * sheared ** (1.0 + 1.0 / n) * ((2.0 * n + 1.0) * depth - n * sheared))[()]


# ------------------------------------------ forward law: numba scalar, closed form
@numba.njit(cache=True)
def mean_velocity_from_excess_stress_scalar(excess_stress, depth, tau_c, K, n):
    """Mean velocity U [m/s] of uniform HB flow and dU/dS [m/(s Pa)], from x = S - tau_c.

    The forward law of the bed-stress relation (module docstring): with the wall stress
    S = tau_c + x [Pa], the plug fraction tau_c/S = h_p/h and h0 = h x/S, the discharge
    q(S) divided by h reads, in a form that needs a single power and no cancellation
    near the threshold (x -> 0)::

        U = c h (x/K)^(1/n) x P / S^2,            P = (n+1) S + n tau_c,
        dU/dx = c h (x/K)^(1/n) [(1+1/n) P + x ((n+1) - 2 P/S)] / S^2,

    c = n/((n+1)(2n+1)). Taking ``x`` rather than S as the argument keeps U accurate to
    round-off even when S - tau_c is far below the resolution of S. x <= 0 (at or below
    the yield stress) returns (0, 0): no flow. Newtonian check (tau_c = 0, n = 1):
    U = S h/(3 mu). Preconditions as for :func:`bed_shear_stress_exact_scalar`
    (tau_c >= 0, K > 0, n > 0, depth >= 0; the caller checks).
    """
    if not excess_stress > 0.0:
        return 0.0, 0.0
    wall_stress = tau_c + excess_stress
    sheared_factor = n / ((n + 1.0) * (2.0 * n + 1.0)) * depth * (excess_stress / K) ** (1.0 / n)
    weight = (n + 1.0) * wall_stress + n * tau_c
    inverse_square = 1.0 / (wall_stress * wall_stress)
    velocity = sheared_factor * excess_stress * weight * inverse_square
    slope = sheared_factor * inverse_square * (
        (1.0 + 1.0 / n) * weight + excess_stress * ((n + 1.0) - 2.0 * weight / wall_stress))
    return velocity, slope


@numba.njit(cache=True)
def mean_velocity_from_bed_stress_scalar(bed_stress, depth, tau_c, K, n):
    """Mean velocity U = q(S)/h [m/s] of uniform HB flow with wall stress S = ``bed_stress``.

    The closed-form inverse of :func:`bed_shear_stress_exact_scalar` (module docstring,
    the discharge law q(S) divided by h): 0 for S <= tau_c (the material does not
    yield), otherwise ``mean_velocity_from_excess_stress_scalar(S - tau_c, ...)[0]``.
    With S = rho g sin(theta) h it is ``open_channel_discharge(h)/h``.
    """
    return mean_velocity_from_excess_stress_scalar(bed_stress - tau_c, depth, tau_c, K, n)[0]


# ---------------------------------------------------- inversion: numba scalar core
@numba.njit(cache=True)
def _log_velocity_residual(log_excess, log_gamma, n):
    """Residual of (*) in log form, ln(rhs(r)) - ln(Gamma), and its derivative in w = ln r.

    ``log_excess`` is w = ln r. For w > 0 the terms are rewritten with 1/r so that
    nothing overflows even when r itself would.
    """
    a = 2.0 * n + 1.0
    b = n + 1.0
    if log_excess <= 0.0:
        r = math.exp(log_excess)
        tail = math.log((a + b * r) / ((1.0 + r) * (1.0 + r)))
        tail_slope = b * r / (a + b * r) - 2.0 * r / (1.0 + r)
    else:
        inverse = math.exp(-log_excess)
        tail = math.log((a * inverse + b) / ((1.0 + inverse) * (1.0 + inverse))) - log_excess
        tail_slope = b / (a * inverse + b) - 2.0 / (1.0 + inverse)
    log_c = math.log(n / (b * a))
    residual = log_c + (1.0 + 1.0 / n) * log_excess + tail - log_gamma
    return residual, 1.0 + 1.0 / n + tail_slope


@numba.njit(cache=True)
def _solve_log_excess(log_gamma, n):
    """w = ln(tau_b/tau_c - 1) solving (*) for ln(Gamma), bracketed Newton."""
    w_small = n / (n + 1.0) * (log_gamma + math.log((n + 1.0) / n))
    w_large = n * (log_gamma + math.log((2.0 * n + 1.0) / n))
    w_low = max(w_small, w_large)
    w_high = max(w_small + n / (n + 1.0) * _LOG_FOUR, w_large + n * _LOG_FOUR)
    w = w_low
    for _ in range(_MAX_NEWTON_ITERATIONS):
        residual, slope = _log_velocity_residual(w, log_gamma, n)
        if residual == 0.0:
            return w
        if residual > 0.0:
            w_high = w
        else:
            w_low = w
        step = residual / slope
        if abs(step) <= 1e-13 * (1.0 + abs(w)):
            return w - step
        w_next = w - step
        if not (w_low < w_next < w_high):
            w_next = 0.5 * (w_low + w_high)  # Newton left the bracket: bisect instead
        w = w_next
    return w


@numba.njit(cache=True)
def bed_shear_stress_exact_scalar(U, depth, tau_c, K, n):
    """Exact HB bed shear stress [Pa] of uniform flow with mean speed |U| and depth h.

    Inverts q(tau_b)/h = U (module docstring, relation (*)) for tau_b; numba scalar for
    per-cell use. Preconditions (checked by the caller, see :func:`bed_shear_stress`):
    tau_c >= 0, K > 0, n > 0 finite. Limits: U = 0 gives tau_c (static threshold);
    depth <= 0 with U != 0 gives +inf; tau_c = 0 uses the power-law closed form
    K ((2n+1) |U|/(n h))^n. Relative accuracy ~1e-13, never NaN for finite inputs.
    """
    speed = abs(U)
    if speed == 0.0:
        return tau_c
    if not depth > 0.0:
        return math.inf
    if tau_c == 0.0:
        return K * ((2.0 * n + 1.0) * speed / (n * depth)) ** n
    log_gamma = math.log(speed) - math.log(depth) + (math.log(K) - math.log(tau_c)) / n
    log_excess = _solve_log_excess(log_gamma, n)
    if log_excess > _EXP_OVERFLOW_GUARD:
        return math.inf
    return tau_c * (1.0 + math.exp(log_excess))


@numba.njit(cache=True)
def bed_shear_stress_coussot_scalar(U, depth, tau_c, K, n):
    """Coussot (1994) fit tau_b = tau_c (1 + 1.93 G^-0.9), G = (tau_c/K)(h/|U|)^n [Pa].

    Valid for n = 1/3 only (the caller checks; see :func:`bed_shear_stress`). Written as
    ``tau_c + 1.93 tau_c^0.1 (K (|U|/h)^n)^0.9`` so that U = 0 gives tau_c exactly and
    tau_c = 0 gives 0 (the fit carries no information without yield stress); depth <= 0
    with U != 0 gives +inf.
    """
    speed = abs(U)
    if speed == 0.0:
        return tau_c
    if not depth > 0.0:
        return math.inf
    return tau_c + 1.93 * tau_c**0.1 * (K * (speed / depth) ** n) ** 0.9


# ---------------------------------------------------- inversion: vectorised numpy
def _exact_bed_shear_stress_array(speed, depth, rheology):
    """Vectorised numpy version of the bracketed Newton solve of (*) (independent of numba)."""
    tau_c, K, n = rheology.tau_c, rheology.K, rheology.n
    stress = np.full(speed.shape, tau_c, dtype=float)
    moving = speed > 0.0
    if not np.any(moving):
        return stress
    rate = speed[moving] / depth[moving]
    if tau_c == 0.0:
        stress[moving] = K * ((2.0 * n + 1.0) * rate / n) ** n
        return stress
    log_gamma = np.log(rate) + (math.log(K) - math.log(tau_c)) / n
    a, b = 2.0 * n + 1.0, n + 1.0
    w_small = n / b * (log_gamma + math.log(b / n))
    w_large = n * (log_gamma + math.log(a / n))
    w_low = np.maximum(w_small, w_large)
    w_high = np.maximum(w_small + n / b * _LOG_FOUR, w_large + n * _LOG_FOUR)
    w = w_low.copy()
    log_c = math.log(n / (a * b))
    for _ in range(_MAX_NEWTON_ITERATIONS):
        # ln(a + b r) - 2 ln(1 + r) and its w-derivative, overflow-free on both sides of r = 1
        r_or_inverse = np.exp(-np.abs(w))
        below = w <= 0.0
        tail = np.where(
            below,
            np.log((a + b * r_or_inverse) / (1.0 + r_or_inverse) ** 2),
            np.log((a * r_or_inverse + b) / (1.0 + r_or_inverse) ** 2) - w,
        )
        tail_slope = np.where(
            below,
            b * r_or_inverse / (a + b * r_or_inverse) - 2.0 * r_or_inverse / (1.0 + r_or_inverse),
            b / (a * r_or_inverse + b) - 2.0 / (1.0 + r_or_inverse),
        )
        residual = log_c + (1.0 + 1.0 / n) * w + tail - log_gamma
        w_high = np.where(residual > 0.0, w, w_high)
        w_low = np.where(residual < 0.0, w, w_low)
        step = residual / (1.0 + 1.0 / n + tail_slope)
        small_step = np.abs(step) <= 1e-13 * (1.0 + np.abs(w))
        w_next = w - step
        outside = ~((w_low < w_next) & (w_next < w_high)) & ~small_step
        w = np.where(outside, 0.5 * (w_low + w_high), w_next)  # bisect where Newton left the bracket
        if np.all(small_step):
            break
    with np.errstate(over="ignore"):
        stress[moving] = tau_c * (1.0 + np.exp(np.minimum(w, 1e3)))
    return stress


def _check_coussot_applicable(rheology):
    if abs(rheology.n - COUSSOT_FLOW_INDEX) > _COUSSOT_INDEX_TOLERANCE:
        raise ValueError(
            "method='coussot1994' is Coussot's (1994) fit for flow index n = 1/3 only; "
            f"got rheology.n = {rheology.n!r}. Use method='exact' for any n."
        )


def bed_shear_stress(U, depth, *, rheology: HerschelBulkley, method="exact"):
    """Bed shear stress tau_b [Pa] of uniform wide-channel HB flow, mean speed U, depth h.

    Vectorised (U and depth broadcast); the sign of U is ignored (the magnitude of the
    stress is returned). ``method``:

    * ``"exact"``: inverts q(tau_b)/h = |U| with the uniform-flow discharge law
      (module docstring, relation (*)); tau_b = tau_c at U = 0, and the round trip
      ``bed_shear_stress(open_channel_discharge(h)/h, h)`` returns rho g sin(theta) h.
    * ``"coussot1994"``: tau_c (1 + 1.93 G^-0.9), G = (tau_c/K)(h/|U|)^n (Coussot 1994;
      Laigle & Coussot 1997), only for n = 1/3 (ValueError otherwise) and tau_c > 0.
    """
    rheology = check.herschel_bulkley("rheology", rheology)
    speed = np.abs(check.finite_array("U", U))
    depth = check.positive_array("depth", depth)
    speed, depth = np.broadcast_arrays(speed, depth)
    if method == "exact":
        return _exact_bed_shear_stress_array(speed, depth, rheology)[()]
    if method == "coussot1994":
        _check_coussot_applicable(rheology)
        if rheology.tau_c == 0.0:
            raise ValueError("method='coussot1994' needs a yield stress; got rheology.tau_c = 0.0")
        tau_c, K, n = rheology.tau_c, rheology.K, rheology.n
        return (tau_c + 1.93 * tau_c**0.1 * (K * (speed / depth) ** n) ** 0.9)[()]
    raise ValueError(f"method must be 'exact' or 'coussot1994', got {method!r}")
