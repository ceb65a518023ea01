"""The exact steady open-channel profile of interFoam's capped Herschel-Bulkley law.

interFoam's ``HerschelBulkley`` viscosity is nu = min(nu0, (tau0 + k gamma^n) / gamma): a
bi-viscous law, Newtonian with mu0 = rho nu0 below the crossover shear rate gamma_c (where
mu0 gamma_c = tau_c + K gamma_c^n) and exactly Herschel-Bulkley above it. Its uniform layer
on a slope (stress sigma(z) = G (H - z), G = rho g sin(theta)) has the closed-form profile

    u(z) = (1/G) * integral from sigma(z) to sigma(0) of gamma(sigma) d sigma,
    gamma(sigma) = sigma / mu0 (sigma <= sigma_c = mu0 gamma_c),  ((sigma - tau_c) / K)^(1/n) above,

which :func:`biviscous_open_channel_velocity` evaluates exactly. It is what interFoam's
discretisation converges to (the mesh-convergence reference of the adapter's test); as
nu0 -> infinity it tends to ``analytic.open_channel_velocity``, the exact HB profile.

The plane channel |y| < b driven by G = rho body_force (poiseuille-hb) is the same problem
twice: the stress is sigma(y) = G |y|, zero on the centre line and G b at the walls, so each
half is the layer above with depth b and the bed at the wall, z = b - |y|:
:func:`biviscous_poiseuille_velocity`, exact too; as nu0 -> infinity it tends to
``analytic.poiseuille_velocity``.
"""
import math

import numpy as np

__all__ = ["crossover_shear_rate", "biviscous_open_channel_velocity", "biviscous_poiseuille_velocity"]


def crossover_shear_rate(mu0: float, tau_c: float, K: float, n: float) -> float:
    """gamma_c [1/s] with mu0 gamma_c = tau_c + K gamma_c^n (bisection; the law's unique crossing
    for n < 1, the largest one otherwise)."""
    if not (mu0 > 0.0 and K > 0.0 and n > 0.0 and tau_c >= 0.0):
        raise ValueError("mu0, K, n must be positive and tau_c >= 0")

    def excess(gamma):
        return mu0 * gamma - tau_c - K * gamma ** n

    high = 1.0
    while excess(high) <= 0.0:
        high *= 2.0
        if high > 1e300:
            raise ValueError(f"mu0 = {mu0} never exceeds the HB viscosity (n >= 1 with K >= mu0?)")
    low = 0.0
    for _ in range(200):
        middle = 0.5 * (low + high)
        if excess(middle) > 0.0:
            high = middle
        else:
            low = middle
    return 0.5 * (low + high)


def _primitive(sigma, mu0, tau_c, K, n, sigma_c):
    """P(sigma) = integral from 0 to sigma of gamma(s) ds [Pa/s]."""
    sigma = np.asarray(sigma, float)
    below = np.minimum(sigma, sigma_c)
    out = below ** 2 / (2.0 * mu0)
    above = sigma > sigma_c
    m = 1.0 / n + 1.0
    hb = K / m * (((sigma - tau_c) / K) ** m - ((sigma_c - tau_c) / K) ** m)
    return out + np.where(above, hb, 0.0)


def biviscous_open_channel_velocity(z, *, depth, slope, rho, tau_c, K, n, nu0, g=9.81):
    """u(z) [m/s] of the steady layer ``depth`` [m] deep on ``slope`` [rad] for interFoam's law
    (kinematic cap ``nu0`` [m^2/s]); z [m] from the bed, clipped to [0, depth]."""
    mu0 = rho * nu0
    gamma_c = crossover_shear_rate(mu0, tau_c, K, n)
    sigma_c = mu0 * gamma_c
    return _wall_layer(z, depth, rho * g * math.sin(slope), mu0, tau_c, K, n, sigma_c)


def _wall_layer(z, depth, G, mu0, tau_c, K, n, sigma_c):
    """u(z) of the stress G (depth - z), no slip at z = 0, z clipped to [0, depth]."""
    z = np.clip(np.asarray(z, float), 0.0, depth)
    sigma = G * (depth - z)
    return (_primitive(G * depth, mu0, tau_c, K, n, sigma_c) - _primitive(sigma, mu0, tau_c, K, n, sigma_c)) / G


def biviscous_poiseuille_velocity(y, *, G, half_width, rho, tau_c, K, n, nu0):
    """u(y) [m/s] of the steady channel |y| < ``half_width`` [m] driven by the pressure-gradient
    equivalent ``G`` = rho body_force [Pa/m] for interFoam's law (kinematic cap ``nu0`` [m^2/s]);
    y [m] from the centre line, |y| clipped to half_width."""
    if not G > 0.0:
        raise ValueError(f"G = {G!r} Pa/m must be positive")
    mu0 = rho * nu0
    sigma_c = mu0 * crossover_shear_rate(mu0, tau_c, K, n)
    z = half_width - np.abs(np.asarray(y, float))
    return _wall_layer(z, half_width, G, mu0, tau_c, K, n, sigma_c)
