"""Static shape of a Herschel-Bulkley deposit behind its stopped front.

Coussot, Proust & Ancey (1996), "Rheological interpretation of deposits of yield stress
fluids", J. Non-Newtonian Fluid Mech. 66, 55-70 (model guide, 'Sources' 3: the deposit
front profile).

At rest the yield stress alone holds the layer: with x [m] measured *upslope* from the
tip along a bed inclined at theta, and h(x) the bed-normal thickness, the long-wave
momentum balance of a layer just at yield reads::

    rho g h (sin(theta) + cos(theta) dh/dx) = tau_c.                              (D)

In the scalings H = rho g h sin(theta) / tau_c (so H = 1 is the arrest depth
h_c = tau_c/(rho g sin(theta))) and X = rho g x sin^2(theta) / (tau_c cos(theta)), (D)
becomes dH/dX = (1 - H)/H, whose solution with H(0) = 0 is::

    X = -H - ln(1 - H).

Upslope H -> 1 (h -> h_c, the uniform arrested layer); at the tip H ~ sqrt(2 X), i.e.
h ~ sqrt(2 tau_c x / (rho g cos(theta))). On a horizontal bed (theta = 0), (D) integrates
to h = sqrt(2 tau_c x / (rho g)).

Solving for H: put 1 - H = exp(-y), y >= 0; then X = y + expm1(-y) =: E(y), which is
increasing and convex in y. Newton's method from the upper bound y0 = min(X + 1,
sqrt(2X) + X) decreases monotonically to the root; E(y) is summed by its Taylor series for
small y so that the tip (X -> 0) keeps full relative accuracy.
"""
from __future__ import annotations

import math

import numpy as np

from . import validation as check
from .rheology import HerschelBulkley

__all__ = ["deposit_front_profile", "deposit_dimensionless_thickness"]

_SERIES_LIMIT = 0.5  # below it E(y) = y + expm1(-y) is summed as a series
_SERIES_TERMS = 20  # y^20/20! < 1e-24 at y = 0.5: exhausts double precision
_NEWTON_ITERATIONS = 60


def _excess(y):
    """E(y) = y + exp(-y) - 1 = sum_{k>=2} (-y)^k / k!, accurate for all y >= 0."""
    y = np.asarray(y, dtype=float)
    # Horner's rule for y^2 (1/2! - y/3! + y^2/4! - ...)
    polynomial = np.zeros_like(y)
    for k in range(_SERIES_TERMS, 1, -1):
        polynomial = polynomial * (-y) + 1.0 / math.factorial(k)
    series = y * y * polynomial
    direct = y + np.expm1(-y)
    return np.where(y < _SERIES_LIMIT, series, direct)


def deposit_dimensionless_thickness(X):
    """H(X) solving X = -H - ln(1 - H), H in [0, 1), for X >= 0 (vectorised).

    Returns 0 at X = 0 and tends to 1 as X grows; accurate to a few ulps.
    """
    X = check.non_negative_array("X", X)
    y = np.minimum(X + 1.0, np.sqrt(2.0 * X) + X)  # upper bounds of the root
    for _ in range(_NEWTON_ITERATIONS):
        slope = -np.expm1(-y)  # E'(y) = 1 - exp(-y) = H > 0 for y > 0
        step = np.where(y > 0.0, (_excess(y) - X) / np.where(y > 0.0, slope, 1.0), 0.0)
        y = y - step
        if np.all(np.abs(step) <= 1e-15 * y):
            break
    return (-np.expm1(-y))[()]


def deposit_front_profile(x, *, slope, rho, rheology: HerschelBulkley, g=9.81):
    """Thickness h(x) [m] of a stopped HB deposit, x [m] >= 0 measured upslope from the tip.

    Coussot, Proust & Ancey (1996), module docstring: X = -H - ln(1 - H) with
    H = rho g h sin(theta)/tau_c, X = rho g x sin^2(theta)/(tau_c cos(theta)); on a
    horizontal bed (slope = 0) h = sqrt(2 tau_c x / (rho g)). Needs tau_c > 0.
    """
    x = check.non_negative_array("x", x)
    slope = check.bed_angle("slope", slope)
    rho = check.positive("rho", rho)
    g = check.positive("g", g)
    rheology = check.herschel_bulkley("rheology", rheology)
    tau_c = rheology.tau_c
    if tau_c == 0.0:
        raise ValueError("deposit_front_profile needs a yield stress: rheology.tau_c must be > 0, got 0.0")
    if slope == 0.0:
        return np.sqrt(2.0 * tau_c * x / (rho * g))[()]
    sin_theta, cos_theta = math.sin(slope), math.cos(slope)
    X = rho * g * x * sin_theta**2 / (tau_c * cos_theta)
    arrest_depth = tau_c / (rho * g * sin_theta)
    return (arrest_depth * deposit_dimensionless_thickness(X))[()]
