"""Exact steady plane Poiseuille profile of the REGULARISED (Papanastasiou, eq. 16) HB law.

SPH solves the regularised model, so its steady channel flow is to be compared with the
regularised exact profile; ``analytic.poiseuille_velocity`` is the B -> infinity limit.
In a channel |y| < b driven by a pressure gradient (or body force) G [Pa/m], the
momentum balance gives the shear stress exactly, tau(y) = G |y|, whatever the law. With
eq. (16), tau = eta_B(gamma_dot) gamma_dot = (tau_c + K gamma_dot^n)(1 - exp(-B gamma_dot)),
which is increasing in gamma_dot, so gamma_dot(y) is found by bracketing root finding,
and u(y) = int_|y|^b gamma_dot(s) ds (no slip at |y| = b) by Gauss-Legendre quadrature.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.integrate import quad
from scipy.optimize import brentq

from analytic import HerschelBulkley

__all__ = ["regularised_shear_rate", "regularised_poiseuille_velocity"]


def regularised_shear_rate(stress: float, rheology: HerschelBulkley, B: float) -> float:
    """gamma_dot >= 0 with (tau_c + K gamma_dot^n)(1 - exp(-B gamma_dot)) = stress."""
    if stress <= 0.0:
        return 0.0

    def residual(rate):
        return (rheology.tau_c + rheology.K * rate ** rheology.n) * (-math.expm1(-B * rate)) - stress

    upper = 1.0
    while residual(upper) < 0.0:
        upper *= 2.0
    return brentq(residual, 0.0, upper, xtol=1e-15, rtol=1e-13)


def regularised_poiseuille_velocity(y, *, G: float, half_width: float, rheology: HerschelBulkley,
                                    B: float) -> np.ndarray:
    """u(y) [m/s] of the regularised law; y in [-b, b]."""
    y = np.abs(np.asarray(y, dtype=float))
    if (y > half_width * (1 + 1e-12)).any():
        raise ValueError("|y| must not exceed half_width")

    def integrand(s):
        return regularised_shear_rate(G * s, rheology, B)

    out = np.empty_like(y)
    for k, yk in np.ndenumerate(y):
        out[k] = quad(integrand, float(yk), half_width, epsabs=1e-13, epsrel=1e-11, limit=200)[0]
    return out
