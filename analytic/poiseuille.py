"""Steady plane Poiseuille flow of a Herschel-Bulkley fluid between two fixed walls.

Geometry (SI units): walls at y = -b and y = +b (``half_width`` b [m]), the flow along x
driven by a uniform body force or pressure gradient ``G`` = -dp/dx [Pa/m] (for a
body-force-driven SPH channel, G = rho * acceleration). The momentum balance gives the
shear stress, linear across the gap::

    tau_xy(y) = -G y,        |tau| = G |y|,        wall stress |tau(b)| = G b.

Where |tau| <= tau_c the material is rigid: a central plug |y| < y_p = tau_c / G. Outside,
tau_c + K |du/dy|^n = G |y| (paper eq. 5), integrated from the no-slip walls
(model guide, 'Sources' 2: the plane Poiseuille formulas)::

    u(y) = n/(n+1) (G/K)^(1/n) [(b - y_p)^(1+1/n) - (|y| - y_p)^(1+1/n)]   y_p <= |y| <= b
    u(y) = n/(n+1) (G/K)^(1/n) (b - y_p)^(1+1/n)                           |y| < y_p

Flow requires G b > tau_c. The flux per unit width (both halves)::

    Q = 2 n/(n+1) (G/K)^(1/n) (b - y_p)^(1+1/n) [y_p + (n+1)/(2n+1) (b - y_p)]

Newtonian check: u = G (b^2 - y^2) / (2 mu), Q = 2 G b^3 / (3 mu).
"""
from __future__ import annotations

import numpy as np

from . import validation as check
from .rheology import HerschelBulkley

__all__ = [
    "poiseuille_velocity",
    "poiseuille_flux",
    "poiseuille_plug_half_width",
    "poiseuille_wall_shear_rate",
    "poiseuille_wall_shear_stress",
]


def _checked(G, half_width, rheology):
    return (
        check.positive("G", G),
        check.positive("half_width", half_width),
        check.herschel_bulkley("rheology", rheology),
    )


def poiseuille_plug_half_width(*, G, half_width, rheology: HerschelBulkley) -> float:
    """Half-width of the rigid central plug, y_p = min(tau_c / G, b) [m]; b means no flow."""
    G, half_width, rheology = _checked(G, half_width, rheology)
    return min(rheology.tau_c / G, half_width)


def poiseuille_velocity(y, *, G, half_width, rheology: HerschelBulkley):
    """Steady HB Poiseuille velocity u(y) [m/s], walls at |y| = half_width (module docstring).

    ``y`` [m], scalar or array, must satisfy |y| <= half_width. Zero when G b <= tau_c.
    """
    G, half_width, rheology = _checked(G, half_width, rheology)
    y = check.array_within("y", y, -half_width, half_width)
    n, K = rheology.n, rheology.K
    plug = min(rheology.tau_c / G, half_width)
    exponent = 1.0 + 1.0 / n
    prefactor = n / (n + 1.0) * (G / K) ** (1.0 / n)
    distance_beyond_plug = np.maximum(np.abs(y) - plug, 0.0)
    return (prefactor * ((half_width - plug) ** exponent - distance_beyond_plug**exponent))[()]


def poiseuille_flux(*, G, half_width, rheology: HerschelBulkley) -> float:
    """Volume flux per unit width through the whole gap, Q = integral of u over [-b, b] [m^2/s]."""
    G, half_width, rheology = _checked(G, half_width, rheology)
    n, K = rheology.n, rheology.K
    plug = min(rheology.tau_c / G, half_width)
    sheared = half_width - plug
    prefactor = n / (n + 1.0) * (G / K) ** (1.0 / n)
    return 2.0 * prefactor * sheared ** (1.0 + 1.0 / n) * (plug + (n + 1.0) / (2.0 * n + 1.0) * sheared)


def poiseuille_wall_shear_rate(*, G, half_width, rheology: HerschelBulkley) -> float:
    """|du/dy| at the walls [1/s]: ((G b - tau_c)/K)^(1/n), zero when G b <= tau_c."""
    G, half_width, rheology = _checked(G, half_width, rheology)
    excess = max(G * half_width - rheology.tau_c, 0.0)
    return (excess / rheology.K) ** (1.0 / rheology.n)


def poiseuille_wall_shear_stress(*, G, half_width, rheology: HerschelBulkley) -> float:
    """Wall shear stress [Pa] from the rheology at the wall shear rate, tau_c + K gamma_w^n.

    The force balance of the whole gap demands G b; the tests check the two agree. When
    the material does not yield (G b <= tau_c) the wall carries the sub-yield stress G b.
    """
    G, half_width, rheology = _checked(G, half_width, rheology)
    if G * half_width <= rheology.tau_c:
        return G * half_width
    rate = poiseuille_wall_shear_rate(G=G, half_width=half_width, rheology=rheology)
    return float(rheology.stress(rate))
