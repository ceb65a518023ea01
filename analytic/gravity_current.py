"""Viscous gravity current of a power-law fluid on a horizontal bed: the similarity solution.

A fixed volume V per unit width [m^2] spreads from a back wall at x = 0 over a horizontal
bed. Once the current is long and thin, inertia and the bed-normal acceleration are
negligible, the pressure is hydrostatic and the flux of a power-law layer
(tau = K gamma_dot^n) of depth h is the lubrication flux::

    q = -n / (2 n + 1) (rho g |h_x| / K)^(1/n) h^((2 n + 1)/n) sign(h_x),
    h_t + q_x = 0,   q(0, t) = 0,   int_0^x_N h dx = V.                          (L)

(L) has a similarity solution (derived here, by the substitution h = H(t) f(x / x_N(t)),
one integration with q = 0 at the wall and h = 0 at the front)::

    x_N(t) = (V / I_n)^((n+2)/(2n+3)) (lambda c (rho g / K)^(1/n) t / beta)^(n/(2n+3)),
    h(x, t) = H(t) (1 - (x / x_N)^(n+1))^(1/(n+2)),   H = V / (I_n x_N),

with beta = n / (2n + 3) (so x_N ~ t^beta), c = n / (2n + 1), lambda = ((n+1)/(n+2))^(1/n)
and I_n = int_0^1 (1 - s^(n+1))^(1/(n+2)) ds = B(1/(n+1), 1 + 1/(n+2)) / (n+1) (B the
Beta function). For a Newtonian fluid (n = 1, K = mu) it is Huppert's (1982, J. Fluid Mech.
121, 43-58) two-dimensional current, x_N = 1.411 (rho g V^3 t / (3 mu))^(1/5) and
h = (3 mu x_N^2 / (rho g t))^(1/3) (3/10)^(1/3) (1 - (x / x_N)^2)^(1/3).

It is the late-time limit of a lock release: the solution forgets the lock's shape (an
intermediate asymptotic), so at finite t it is a reference only once x_N is several lock
lengths and the current thin. A yield stress tau_c is outside (L); it is negligible where
tau_c is small against the bed stress rho g h |h_x| (``viscous-lock``: tau_c = 0.1 Pa
against ~10 Pa at 25 s).
"""
from __future__ import annotations

import numpy as np
from scipy.special import beta as beta_function

from . import validation as check
from .rheology import HerschelBulkley

__all__ = ["viscous_current_front", "viscous_current_depth"]


def _power_law(rheology) -> HerschelBulkley:
    rheology = check.herschel_bulkley("rheology", rheology)
    if rheology.tau_c != 0.0:
        raise ValueError("the viscous-current similarity solution is for a power-law fluid: rheology.tau_c "
                         f"must be 0 (use analytic.power_law(K, n)), got {rheology.tau_c!r}")
    return rheology


def _front_and_depth_scale(t, volume, rho, rheology, g):
    """(x_N(t), H(t)) of the module docstring's similarity solution."""
    n, K = rheology.n, rheology.K
    growth = n / (2.0 * n + 3.0)
    flux_factor = n / (2.0 * n + 1.0)
    shape = ((n + 1.0) / (n + 2.0)) ** (1.0 / n)
    shape_integral = beta_function(1.0 / (n + 1.0), 1.0 + 1.0 / (n + 2.0)) / (n + 1.0)
    mobility = shape * flux_factor * (rho * g / K) ** (1.0 / n) / growth
    front = (volume / shape_integral) ** ((n + 2.0) / (2.0 * n + 3.0)) * (mobility * t) ** growth
    return front, volume / (shape_integral * front)


def viscous_current_front(t, *, volume, rho, rheology: HerschelBulkley, g=9.81):
    """Front position x_N(t) [m] from the back wall of a power-law viscous gravity current
    of ``volume`` [m^2 per unit width] on a horizontal bed, t [s] > 0 (vectorised).

    The similarity solution of the lubrication equation (L) in the module docstring;
    Huppert's (1982) 1.411 (rho g V^3 t / (3 mu))^(1/5) for n = 1. ``rheology``: a power
    law (``analytic.power_law(K, n)``; tau_c must be 0).
    """
    t = check.positive_array("t", t)
    volume = check.positive("volume", volume)
    rho = check.positive("rho", rho)
    g = check.positive("g", g)
    rheology = _power_law(rheology)
    return _front_and_depth_scale(t, volume, rho, rheology, g)[0][()]


def viscous_current_depth(x, t, *, volume, rho, rheology: HerschelBulkley, g=9.81):
    """Depth h(x, t) [m] of the same current at x [m] >= 0 from the back wall (0 beyond
    the front) at one time t [s] > 0: H(t) (1 - (x / x_N)^(n+1))^(1/(n+2))."""
    x = check.non_negative_array("x", x)
    t = check.positive("t", t)
    volume = check.positive("volume", volume)
    rho = check.positive("rho", rho)
    g = check.positive("g", g)
    rheology = _power_law(rheology)
    front, depth_scale = _front_and_depth_scale(t, volume, rho, rheology, g)
    inside = np.clip(1.0 - (x / front) ** (rheology.n + 1.0), 0.0, None)
    return (depth_scale * inside ** (1.0 / (rheology.n + 2.0)))[()]
