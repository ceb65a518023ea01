"""Approximate Riemann solvers: pure numerical-flux functions (as PyClaw keeps them).

Each solver is a ``numba.njit`` scalar function of the left and right states at a face,
``(h_left, u_left, h_right, u_right, gravity, at_rest)``, returning the numerical flux
``(mass_flux, momentum_flux)`` of the homogeneous system

    U = (h, h u),    F(U) = (h u, h u^2 + gravity h^2 / 2),

with ``gravity = g cos(theta)`` [m/s^2]. Both are consistent (F(U, U) = F(U)), so a lake
at rest, whose hydrostatically reconstructed face states are equal, feels exactly the
hydrostatic pressure ``gravity h^2/2``; both keep h >= 0 under the CFL condition
(Audusse et al. 2004 need exactly these two properties).

``at_rest`` (True only when friction is on and both neighbouring cells have q = 0
exactly): the mass part of the numerical diffusion, proportional to h_right - h_left,
is dropped, so two cells held at rest by the yield stress exchange no mass (no creep of
a deposit through numerical diffusion). The momentum flux, which carries the pressure
that decides whether the material yields, is unchanged. See :mod:`sw1d.friction`.

Registry :data:`RIEMANN_SOLVERS` maps the public names to integer codes used by
:func:`numerical_flux`, so tests can run over every entry.

* ``"hll"``: Harten-Lax-van Leer with Einfeldt/Davis wave-speed estimates and the
  dry-bed speeds u - 2c, u + 2c (Toro 2001, *Shock-capturing methods for free-surface
  shallow flows*, ch. 10). In 1D without passive scalars HLLC reduces to HLL.
* ``"rusanov"``: local Lax-Friedrichs, the most diffusive, simplest robust flux.
"""
from __future__ import annotations

import math

import numba

RIEMANN_SOLVERS = {"hll": 0, "rusanov": 1}


@numba.njit(cache=True, inline="always")
def physical_flux(depth, velocity, gravity):
    """Exact flux (h u, h u^2 + gravity h^2/2) of the homogeneous shallow-water system."""
    discharge = depth * velocity
    return discharge, discharge * velocity + 0.5 * gravity * depth * depth


@numba.njit(cache=True)
def hll_flux(h_left, u_left, h_right, u_right, gravity, at_rest):
    """HLL numerical flux (Harten, Lax & van Leer 1983; Toro 2001 eq. 10.21)."""
    if h_left <= 0.0 and h_right <= 0.0:
        return 0.0, 0.0
    c_left = math.sqrt(gravity * h_left)
    c_right = math.sqrt(gravity * h_right)
    if h_left <= 0.0:  # dry left: the rarefaction head moves at u - 2c
        speed_left = u_right - 2.0 * c_right
        speed_right = u_right + c_right
    elif h_right <= 0.0:  # dry right: the front moves at u + 2c
        speed_left = u_left - c_left
        speed_right = u_left + 2.0 * c_left
    else:
        speed_left = min(u_left - c_left, u_right - c_right)
        speed_right = max(u_left + c_left, u_right + c_right)
    mass_left, momentum_left = physical_flux(h_left, u_left, gravity)
    mass_right, momentum_right = physical_flux(h_right, u_right, gravity)
    if speed_left >= 0.0:
        return mass_left, momentum_left
    if speed_right <= 0.0:
        return mass_right, momentum_right
    inverse_width = 1.0 / (speed_right - speed_left)
    product = speed_left * speed_right
    mass_jump = 0.0 if at_rest else h_right - h_left
    mass = (speed_right * mass_left - speed_left * mass_right + product * mass_jump) * inverse_width
    momentum = (
        speed_right * momentum_left
        - speed_left * momentum_right
        + product * (h_right * u_right - h_left * u_left)
    ) * inverse_width
    return mass, momentum


@numba.njit(cache=True)
def rusanov_flux(h_left, u_left, h_right, u_right, gravity, at_rest):
    """Rusanov (local Lax-Friedrichs) flux: centred flux minus s_max/2 times the jump."""
    if h_left <= 0.0 and h_right <= 0.0:
        return 0.0, 0.0
    speed = max(abs(u_left) + math.sqrt(gravity * h_left), abs(u_right) + math.sqrt(gravity * h_right))
    mass_left, momentum_left = physical_flux(h_left, u_left, gravity)
    mass_right, momentum_right = physical_flux(h_right, u_right, gravity)
    mass_jump = 0.0 if at_rest else h_right - h_left
    mass = 0.5 * (mass_left + mass_right) - 0.5 * speed * mass_jump
    momentum = 0.5 * (momentum_left + momentum_right) - 0.5 * speed * (h_right * u_right - h_left * u_left)
    return mass, momentum


@numba.njit(cache=True)
def numerical_flux(solver_code, h_left, u_left, h_right, u_right, gravity, at_rest):
    """Dispatch on the :data:`RIEMANN_SOLVERS` code."""
    if solver_code == 0:
        return hll_flux(h_left, u_left, h_right, u_right, gravity, at_rest)
    return rusanov_flux(h_left, u_left, h_right, u_right, gravity, at_rest)
