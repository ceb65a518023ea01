"""Per-pair SPH physics of the paper: continuity (11), strain rate, viscosity (16),
equation of state (15), momentum (12) with (13), or (14).

All kernels loop over a pair list (see :mod:`sph2d.neighbours`): pair ``k`` joins
particles ``i = first[k] < j = second[k]``, ``r_ij = r_i - r_j`` and
``grad_i W_ij = F r_ij = -grad_j W_ij``; each pair adds to both particles, with opposite
signs where the physics is antisymmetric, so linear momentum is conserved to round-off.

Velocity gradient, difference form (zero-order consistent: a uniform velocity field gives
exactly zero), with V_j = m_j / rho_j::

    (grad v)_i[a, b] = sum_j V_j (v_j - v_i)_a (grad_i W_ij)_b

(the sign follows from sum_j V_j (x_j - x_i) (x) grad_i W_ij = +I). D = (L + L^T) / 2,
shear rate gamma_dot = sqrt(2 tr(D^2)) (paper eq. 4/16), div v = tr L.
"""
from __future__ import annotations

import math

import numba
import numpy as np

from analytic import viscosity_scalar

__all__ = [
    "continuity",
    "velocity_gradient",
    "particle_fields",
    "momentum_eq12",
    "momentum_eq14",
]


@numba.njit(cache=True)
def continuity(count, first, second, rx, ry, f, v, mass, drho_dt):
    """Eq. (11), ``drho_i/dt = sum_j m_j v_ij . grad_i W_ij`` over fluid-fluid pairs
    (zeroes ``drho_dt`` first). Walls take no part in it."""
    drho_dt[:] = 0.0
    for k in range(count):
        i = first[k]
        j = second[k]
        vdotg = ((v[i, 0] - v[j, 0]) * rx[k] + (v[i, 1] - v[j, 1]) * ry[k]) * f[k]
        drho_dt[i] += mass[j] * vdotg
        drho_dt[j] += mass[i] * vdotg          # v_ji . grad_j W_ji = v_ij . grad_i W_ij


@numba.njit(cache=True)
def velocity_gradient(count, first, second, rx, ry, f, v, rho, mass, grad_v):
    """Difference-form velocity gradient over fluid-fluid pairs,
    ``grad_v[i] = (L_xx, L_xy, L_yx, L_yy)``, L_ab = sum_j V_j (v_j - v_i)_a (grad_i W_ij)_b
    (zeroes ``grad_v`` first). The solver uses the same sum fused into the pair search
    (:func:`sph2d.neighbours.find_fluid_pairs`); this stand-alone pass is its reference
    (tests compare the two)."""
    grad_v[:, :] = 0.0
    for k in range(count):
        i = first[k]
        j = second[k]
        gx = f[k] * rx[k]
        gy = f[k] * ry[k]
        dvx = v[i, 0] - v[j, 0]
        dvy = v[i, 1] - v[j, 1]
        vol_j = mass[j] / rho[j]
        vol_i = mass[i] / rho[i]
        # (v_j - v_i) (x) grad_i W_ij for i;  (v_i - v_j) (x) grad_j W_ji = the same for j
        grad_v[i, 0] -= vol_j * dvx * gx
        grad_v[i, 1] -= vol_j * dvx * gy
        grad_v[i, 2] -= vol_j * dvy * gx
        grad_v[i, 3] -= vol_j * dvy * gy
        grad_v[j, 0] -= vol_i * dvx * gx
        grad_v[j, 1] -= vol_i * dvx * gy
        grad_v[j, 2] -= vol_i * dvy * gx
        grad_v[j, 3] -= vol_i * dvy * gy


@numba.njit(cache=True)
def particle_fields(grad_v, rho, rho0, sound_speed, tau_c, K, n, B,
                    p, eta, shear_rate, strain_rate, div_v):
    """Per particle: pressure eq. (15) ``p = c^2 (rho - rho0)``; D = sym(grad v);
    ``gamma_dot = sqrt(2 tr(D^2))``; viscosity eq. (16) from ``analytic.viscosity_scalar``."""
    c2 = sound_speed * sound_speed
    for i in range(rho.shape[0]):
        p[i] = c2 * (rho[i] - rho0)
        dxx = grad_v[i, 0]
        dyy = grad_v[i, 3]
        dxy = 0.5 * (grad_v[i, 1] + grad_v[i, 2])
        strain_rate[i, 0] = dxx
        strain_rate[i, 1] = dxy
        strain_rate[i, 2] = dyy
        div_v[i] = dxx + dyy
        # tr(D^2) = D_xx^2 + 2 D_xy^2 + D_yy^2
        rate = math.sqrt(2.0 * (dxx * dxx + 2.0 * dxy * dxy + dyy * dyy))
        shear_rate[i] = rate
        eta[i] = viscosity_scalar(rate, tau_c, K, n, B)


@numba.njit(cache=True)
def momentum_eq12(count, first, second, rx, ry, f, v, rho, mass, p, eta, h,
                  sound_speed, alpha, viscous_dt_factor, acceleration):
    """Eq. (12): symmetric pressure term plus the Cleary/Monaghan viscous term,

        dv_i/dt = - sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij
                  + sum_j m_j 8 eta_ij/(rho_i rho_j) (v_ij . r_ij)/(|r_ij|^2 + 0.01 h^2) grad_i W_ij

    with the harmonic mean eta_ij = 2 eta_i eta_j / (eta_i + eta_j), eq. (13). The
    factor 8 = 2 (d + 2) for d = 2; the 0.01 h^2 keeps the term finite at r -> 0 (standard,
    Monaghan 2005). Optional Monaghan artificial viscosity (``alpha > 0``):
    Pi_ij = -alpha c mu_ij / rho_bar, mu_ij = h v_ij.r_ij / (r^2 + 0.01 h^2) when v_ij.r_ij < 0.

    Adds to ``acceleration`` (not zeroed) and returns the smallest viscous time-step
    limit of eq. (19) over the pairs, ``viscous_dt_factor * rho_ij h^2 / eta_ij``.
    """
    eps2 = 0.01 * h * h
    n_particles = rho.shape[0]
    inv_rho = np.empty(n_particles)
    inv_eta = np.empty(n_particles)
    p_over_rho2 = np.empty(n_particles)
    for i in range(n_particles):
        inv_rho[i] = 1.0 / rho[i]
        inv_eta[i] = 1.0 / eta[i] if eta[i] > 0.0 else math.inf
        p_over_rho2[i] = p[i] * inv_rho[i] * inv_rho[i]
    min_ratio = math.inf            # min over pairs of rho_ij / eta_ij
    for k in range(count):
        i = first[k]
        j = second[k]
        rxk = rx[k]
        ryk = ry[k]
        r2 = rxk * rxk + ryk * ryk
        vdotr = (v[i, 0] - v[j, 0]) * rxk + (v[i, 1] - v[j, 1]) * ryk
        # eq. (13): eta_ij = 2 eta_i eta_j / (eta_i + eta_j) = 2 / (1/eta_i + 1/eta_j)
        inv_sum = inv_eta[i] + inv_eta[j]
        # 8 eta_ij / (rho_i rho_j) (v.r) / (r^2 + eps^2), one division
        viscous = 16.0 * inv_rho[i] * inv_rho[j] * vdotr / (inv_sum * (r2 + eps2))
        coef = viscous - (p_over_rho2[i] + p_over_rho2[j])
        if alpha > 0.0 and vdotr < 0.0:
            mu = h * vdotr / (r2 + eps2)
            coef += 2.0 * alpha * sound_speed * mu / (rho[i] + rho[j])
        coef *= f[k]
        mj = mass[j] * coef
        mi = mass[i] * coef
        acceleration[i, 0] += mj * rxk
        acceleration[i, 1] += mj * ryk
        acceleration[j, 0] -= mi * rxk
        acceleration[j, 1] -= mi * ryk
        # rho_ij / eta_ij = (rho_i + rho_j) / 2 * (1/eta_i + 1/eta_j) / 2
        ratio = 0.25 * (rho[i] + rho[j]) * inv_sum
        if ratio < min_ratio:
            min_ratio = ratio
    dt_viscous = viscous_dt_factor * h * h * min_ratio
    return dt_viscous


@numba.njit(cache=True)
def momentum_eq14(count, first, second, rx, ry, f, v, rho, mass, p, eta, strain_rate,
                  div_v, h, sound_speed, alpha, viscous_dt_factor, acceleration):
    """Eq. (14): divergence of the full stress, dv_i/dt = sum_j m_j (sigma_i/rho_i^2 +
    sigma_j/rho_j^2) . grad_i W_ij, with sigma = -p I + 2 eta D - (2/3) eta (div v) I
    (paper eq. 6/10 with the eta that the printed eq. 6 drops on the last term).

    Same artificial viscosity option and return value as :func:`momentum_eq12`
    (the viscous limit uses eq. 13's eta_ij here too).
    """
    eps2 = 0.01 * h * h
    dt_viscous = math.inf
    for k in range(count):
        i = first[k]
        j = second[k]
        gx = f[k] * rx[k]
        gy = f[k] * ry[k]
        rho_i = rho[i]
        rho_j = rho[j]
        ai = 1.0 / (rho_i * rho_i)
        aj = 1.0 / (rho_j * rho_j)
        iso_i = -p[i] - (2.0 / 3.0) * eta[i] * div_v[i]
        iso_j = -p[j] - (2.0 / 3.0) * eta[j] * div_v[j]
        sxx = (iso_i + 2.0 * eta[i] * strain_rate[i, 0]) * ai + (iso_j + 2.0 * eta[j] * strain_rate[j, 0]) * aj
        syy = (iso_i + 2.0 * eta[i] * strain_rate[i, 2]) * ai + (iso_j + 2.0 * eta[j] * strain_rate[j, 2]) * aj
        sxy = 2.0 * eta[i] * strain_rate[i, 1] * ai + 2.0 * eta[j] * strain_rate[j, 1] * aj
        ax = sxx * gx + sxy * gy
        ay = sxy * gx + syy * gy
        if alpha > 0.0:
            vdotr = (v[i, 0] - v[j, 0]) * rx[k] + (v[i, 1] - v[j, 1]) * ry[k]
            if vdotr < 0.0:
                r2 = rx[k] * rx[k] + ry[k] * ry[k]
                mu = h * vdotr / (r2 + eps2)
                coef = 2.0 * alpha * sound_speed * mu / (rho_i + rho_j)
                ax += coef * gx
                ay += coef * gy
        acceleration[i, 0] += mass[j] * ax
        acceleration[i, 1] += mass[j] * ay
        acceleration[j, 0] -= mass[i] * ax
        acceleration[j, 1] -= mass[i] * ay
        eta_sum = eta[i] + eta[j]
        if eta_sum > 0.0:
            eta_ij = 2.0 * eta[i] * eta[j] / eta_sum
            if eta_ij > 0.0:
                limit = viscous_dt_factor * 0.5 * (rho_i + rho_j) * h * h / eta_ij
                if limit < dt_viscous:
                    dt_viscous = limit
    return dt_viscous
