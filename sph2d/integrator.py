"""Symplectic position Verlet (Kajtar & Monaghan 2008), time-step rule eq. (19),
Monaghan (1994) damping, and the per-step health check.

Density is treated as a coordinate: like x it is drifted by the velocities (eq. 11 is
linear in v). One step of size dt, ONE force evaluation (at the mid-point)::

    x_half   = x_n + dt/2 v_n                      (drift)
    rho_half = rho_n + dt/2 (drho/dt)(v_n)         (drift; rate from the end of the last step)
    v_pred   = v_n + dt/2 a_prev                   (velocity seen by the viscous terms)
    a        <- forces at (x_half, v_pred, rho_half)
    v_{n+1}  = v_n + dt a                          (kick)
    x_{n+1}  = x_half + dt/2 v_{n+1}               (drift)
    rho_{n+1} = rho_half + dt/2 (drho/dt)(v_{n+1}) (drift; eq. 11 on the mid-point pairs)

The last line is a cheap pass over the stored pair list, not a force evaluation. This
keeps the (rho, v) acoustic pair a true leapfrog: stable for omega dt < 2. (A first
version predicted rho_half from the previous step's rate, an Adams-Bashforth-like
extrapolation that is unstable for undamped oscillations: the dam break blew up at
CFL 0.5.)

Pair forces that are antisymmetric conserve linear momentum exactly; when they are also
central (eq. 12), sum m x_{n+1} x v_{n+1} = sum m x_n x v_n exactly too, since the
kick is torque-free about x_half.

Damped start (Monaghan 1994): during relaxation the kicked velocity is multiplied by
(1 - damping) each step, which removes the kinetic energy of the settling column
(e-folding in 1/damping steps) while gravity and pressure build the hydrostatic state.
"""
from __future__ import annotations

import math

import numpy as np
from numba import prange

from .threads import BLOCK, twin_kernel

__all__ = ["half_drift", "kick", "health_and_summary", "stable_time_step"]


@twin_kernel
def half_drift(x, v, half_dt, periodic_x, x0, length_x, periodic_y, y0, length_y, out):
    """out = x + half_dt v, wrapped into the periodic intervals."""
    for i in prange(x.shape[0]):
        px = x[i, 0] + half_dt * v[i, 0]
        py = x[i, 1] + half_dt * v[i, 1]
        if periodic_x:
            px = x0 + (px - x0) - length_x * math.floor((px - x0) / length_x)
        if periodic_y:
            py = y0 + (py - y0) - length_y * math.floor((py - y0) / length_y)
        out[i, 0] = px
        out[i, 1] = py


@twin_kernel
def kick(v, acceleration, dt, keep, v_out):
    """v_out = keep (v + dt a) (keep = 1 - damping)."""
    for i in prange(v.shape[0]):
        v_out[i, 0] = keep * (v[i, 0] + dt * acceleration[i, 0])
        v_out[i, 1] = keep * (v[i, 1] + dt * acceleration[i, 1])


@twin_kernel
def predict(v, rho, acceleration, drho_dt, half_dt, v_out, rho_out):
    """Mid-point values v + dt/2 a_prev (prediction) and rho + dt/2 drho/dt (drift)."""
    for i in prange(v.shape[0]):
        v_out[i, 0] = v[i, 0] + half_dt * acceleration[i, 0]
        v_out[i, 1] = v[i, 1] + half_dt * acceleration[i, 1]
        rho_out[i] = rho[i] + half_dt * drho_dt[i]


@twin_kernel
def drift_density(rho, drho_dt, half_dt, rho_out):
    """rho_out = rho + dt/2 drho/dt."""
    for i in prange(rho.shape[0]):
        rho_out[i] = rho[i] + half_dt * drho_dt[i]


@twin_kernel
def health_and_summary(x, v, rho, mass, rho0, max_deviation, xmin, xmax, ymin, ymax):
    """One pass: the first unhealthy particle and why, and the diagnostics.

    Returns (bad_index, reason, kinetic_energy, total_mass, px, py, max_speed,
    max_density_deviation); reason 0 = healthy, 1 = non-finite, 2 = density deviation
    beyond ``max_deviation``, 3 = outside the domain. Sums in blocks of
    :data:`sph2d.threads.BLOCK`, then over the blocks in order (the same bits on any
    number of threads); "first" is the lowest index.
    """
    n = x.shape[0]
    n_blocks = (n + BLOCK - 1) // BLOCK
    sums = np.zeros((n_blocks, 4))          # kinetic energy, mass, px, py
    peaks = np.zeros((n_blocks, 2))         # max speed^2, max density deviation
    first_bad = np.full(n_blocks, -1, np.int64)
    first_reason = np.zeros(n_blocks, np.int64)
    for b in prange(n_blocks):
        kinetic = 0.0
        total_mass = 0.0
        px = 0.0
        py = 0.0
        max_speed2 = 0.0
        max_dev = 0.0
        bad = -1
        reason = 0
        for i in range(b * BLOCK, min(n, (b + 1) * BLOCK)):
            speed2 = v[i, 0] * v[i, 0] + v[i, 1] * v[i, 1]
            dev = abs(rho[i] - rho0) / rho0
            if bad < 0:
                if not (math.isfinite(x[i, 0]) and math.isfinite(x[i, 1]) and math.isfinite(speed2)
                        and math.isfinite(rho[i])):
                    bad, reason = i, 1
                elif dev > max_deviation:
                    bad, reason = i, 2
                elif x[i, 0] < xmin or x[i, 0] > xmax or x[i, 1] < ymin or x[i, 1] > ymax:
                    bad, reason = i, 3
            kinetic += 0.5 * mass[i] * speed2
            total_mass += mass[i]
            px += mass[i] * v[i, 0]
            py += mass[i] * v[i, 1]
            max_speed2 = max(max_speed2, speed2)
            max_dev = max(max_dev, dev)
        sums[b, 0] = kinetic
        sums[b, 1] = total_mass
        sums[b, 2] = px
        sums[b, 3] = py
        peaks[b, 0] = max_speed2
        peaks[b, 1] = max_dev
        first_bad[b] = bad
        first_reason[b] = reason
    kinetic = total_mass = px = py = max_speed2 = max_dev = 0.0
    bad = -1
    reason = 0
    for b in range(n_blocks):
        kinetic += sums[b, 0]
        total_mass += sums[b, 1]
        px += sums[b, 2]
        py += sums[b, 3]
        max_speed2 = max(max_speed2, peaks[b, 0])
        max_dev = max(max_dev, peaks[b, 1])
        if bad < 0 and first_bad[b] >= 0:
            bad, reason = first_bad[b], first_reason[b]
    return bad, reason, kinetic, total_mass, px, py, math.sqrt(max_speed2), max_dev


def stable_time_step(cfl: float, h: float, sound_speed: float, dt_viscous: float,
                     dt_boundary: float) -> float:
    """Eq. (19): CFL * min(h_ij/c_ij, 0.1 rho_ij h_ij^2/eta_ij, boundary limit).

    With one h and one c for all particles the acoustic term is h / c; the viscous and
    boundary minima come from the force kernels (inf when no pair limits them).
    """
    dt = cfl * min(h / sound_speed, dt_viscous, dt_boundary)
    if not (dt > 0.0 and math.isfinite(dt)):
        raise ValueError(f"time step rule eq. (19) gave a non-positive or non-finite dt = {dt!r}")
    return dt
