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

Kernel-gradient correction (Bonet & Lok 1999; a departure from the paper, on by default,
``SPHParameters.gradient_correction``): the sum above differentiates a linear field
v = A x as A M_i with the moment matrix

    M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij = -sum_j V_j F_ij r_ij (x) r_ij

(symmetric), which is I only for a full, infinite lattice and a kernel whose lattice sum
is exact: on a square lattice at h = 1.3 dp, M = 0.974 I (Wendland C2), 1.011 I (cubic
spline); at a wall or free surface it is far from I. The corrected gradient
L_i M_i^-1 is exact for every linear field wherever M_i is invertible. It is used ONLY
for the strain rate, viscosity and (eq. 14) stress of each particle; the momentum sums
stay antisymmetric pair sums, so linear (and for eq. 12 angular) momentum is still
conserved to round-off. Where M_i is near-singular (a particle with most of its support
empty) the eigenvalues of M_i are floored at ``CORRECTION_MIN_EIGENVALUE`` before
inverting, so the correction never amplifies the raw gradient by more than
1 / CORRECTION_MIN_EIGENVALUE in any direction and varies continuously with M_i.
"""
from __future__ import annotations

import math

import numba
import numpy as np
from numba import prange

from analytic import viscosity_scalar

from .neighbours import gather_velocity_gradient, scatter_gradient_pair
from .threads import pair_kernel, twin_kernel

__all__ = [
    "continuity",
    "velocity_gradient",
    "gradient_moment",
    "floored_inverse_moment",
    "floored_symmetric_inverse",
    "correct_velocity_gradient",
    "CORRECTION_MIN_EIGENVALUE",
    "particle_fields",
    "momentum_eq12",
    "momentum_eq14",
]


@numba.njit(cache=True, inline="always")
def _continuity_term(k, first, second, rx, ry, f, v):
    """v_ij . grad_i W_ij of pair k (= v_ji . grad_j W_ji)."""
    i = first[k]
    j = second[k]
    return ((v[i, 0] - v[j, 0]) * rx[k] + (v[i, 1] - v[j, 1]) * ry[k]) * f[k]


@numba.njit(cache=True)
def _continuity_scatter(count, first, second, rx, ry, f, v, mass, drho_dt):
    drho_dt[:] = 0.0
    for k in range(count):
        vdotg = _continuity_term(k, first, second, rx, ry, f, v)
        drho_dt[first[k]] += mass[second[k]] * vdotg
        drho_dt[second[k]] += mass[first[k]] * vdotg


@numba.njit(cache=True, parallel=True)
def _continuity_gather(row_offsets, row_pair, first, second, rx, ry, f, v, mass, drho_dt):
    for p in prange(drho_dt.shape[0]):
        rate = 0.0
        for e in range(row_offsets[p], row_offsets[p + 1]):
            k = row_pair[e]
            vdotg = _continuity_term(k, first, second, rx, ry, f, v)
            rate += (mass[second[k]] if first[k] == p else mass[first[k]]) * vdotg
        drho_dt[p] = rate


continuity = pair_kernel(_continuity_scatter, _continuity_gather, """Eq. (11), ``drho_i/dt = sum_j m_j v_ij . grad_i W_ij`` over fluid-fluid pairs, written into
``drho_dt``: ``continuity(pairs, v, mass, drho_dt)``. Walls take no part in it (dummy
walls add theirs: :func:`sph2d.boundaries.dummy_wall_continuity`).""")


@numba.njit(cache=True)
def _velocity_gradient_scatter(count, first, second, rx, ry, f, v, rho, mass, grad_v):
    grad_v[:, :] = 0.0
    for k in range(count):
        scatter_gradient_pair(f[k], rx[k], ry[k], first[k], second[k], v, rho, mass, grad_v)


velocity_gradient = pair_kernel(_velocity_gradient_scatter, gather_velocity_gradient, """Difference-form velocity
gradient over fluid-fluid pairs, ``velocity_gradient(pairs, v, rho, mass, grad_v)``:
``grad_v[i] = (L_xx, L_xy, L_yx, L_yy)``, L_ab = sum_j V_j (v_j - v_i)_a (grad_i W_ij)_b
(zeroes ``grad_v`` first). The solver uses the same sum fused into the pair search
(:func:`sph2d.neighbours.find_fluid_pairs`); this stand-alone pass is its reference (tests
compare the two) and the Picard corrector's (:mod:`sph2d.implicit`).""")


@numba.njit(cache=True)
def _density_gradient_scatter(count, first, second, rx, ry, f, rho, mass, gradient):
    gradient[:, :] = 0.0
    for k in range(count):
        i = first[k]
        j = second[k]
        difference = rho[j] - rho[i]
        gx = f[k] * rx[k]
        gy = f[k] * ry[k]
        # grad_j W_ji = -grad_i W_ij and rho_i - rho_j = -difference: the same sign for j
        vol_j = mass[j] / rho[j]
        vol_i = mass[i] / rho[i]
        gradient[i, 0] += vol_j * difference * gx
        gradient[i, 1] += vol_j * difference * gy
        gradient[j, 0] += vol_i * difference * gx
        gradient[j, 1] += vol_i * difference * gy


@numba.njit(cache=True, parallel=True)
def _density_gradient_gather(row_offsets, row_pair, first, second, rx, ry, f, rho, mass, gradient):
    for p in prange(gradient.shape[0]):
        gx_sum = 0.0
        gy_sum = 0.0
        for e in range(row_offsets[p], row_offsets[p + 1]):
            k = row_pair[e]
            i = first[k]
            j = second[k]
            difference = rho[j] - rho[i]
            volume = mass[j] / rho[j] if p == i else mass[i] / rho[i]
            gx_sum += volume * difference * (f[k] * rx[k])
            gy_sum += volume * difference * (f[k] * ry[k])
        gradient[p, 0] = gx_sum
        gradient[p, 1] = gy_sum


density_gradient_sum = pair_kernel(_density_gradient_scatter, _density_gradient_gather, """``gradient[i] = sum_j V_j
(rho_j - rho_i) grad_i W_ij`` over fluid-fluid pairs (zeroed first),
``density_gradient_sum(pairs, rho, mass, gradient)``: the raw density gradient, to be
renormalised by the fluid moment matrix (:func:`renormalise`) for :func:`density_diffusion`.""")


@twin_kernel
def renormalise(inverse, vectors):
    """``vectors[i] <- M_i^-1 vectors[i]`` (``inverse`` from :func:`floored_inverse_moment`)."""
    for i in prange(vectors.shape[0]):
        a = vectors[i, 0]
        b = vectors[i, 1]
        vectors[i, 0] = inverse[i, 0] * a + inverse[i, 1] * b
        vectors[i, 1] = inverse[i, 1] * a + inverse[i, 2] * b


@numba.njit(cache=True, inline="always")
def _diffusion_term(k, first, second, rx, ry, f, rho, gradient):
    """psi_ij . grad_i W_ij = -2 (rho_j - rho_i) F - F (G_i + G_j) . r_ij (x_j - x_i = -r_ij)."""
    i = first[k]
    j = second[k]
    return -f[k] * (2.0 * (rho[j] - rho[i]) + (gradient[i, 0] + gradient[j, 0]) * rx[k]
                    + (gradient[i, 1] + gradient[j, 1]) * ry[k])


@numba.njit(cache=True)
def _diffusion_scatter(count, first, second, rx, ry, f, rho, mass, gradient, coefficient, rate):
    rate[:] = 0.0
    for k in range(count):
        i = first[k]
        j = second[k]
        term = _diffusion_term(k, first, second, rx, ry, f, rho, gradient)
        rate[i] += coefficient * mass[j] / rho[j] * term
        rate[j] -= coefficient * mass[i] / rho[i] * term


@numba.njit(cache=True, parallel=True)
def _diffusion_gather(row_offsets, row_pair, first, second, rx, ry, f, rho, mass, gradient, coefficient, rate):
    for p in prange(rate.shape[0]):
        total = 0.0
        for e in range(row_offsets[p], row_offsets[p + 1]):
            k = row_pair[e]
            i = first[k]
            j = second[k]
            term = _diffusion_term(k, first, second, rx, ry, f, rho, gradient)
            if p == i:
                total += coefficient * mass[j] / rho[j] * term
            else:
                total -= coefficient * mass[i] / rho[i] * term
        rate[p] = total


density_diffusion = pair_kernel(_diffusion_scatter, _diffusion_gather, """delta-SPH density diffusion (Molteni &
Colagrossi 2009; Antuono et al. 2010), a departure from the paper's eq. (11), written into
``rate`` (``density_diffusion(pairs, rho, mass, gradient, coefficient, rate)``)::

    D_i = delta h c sum_j V_j psi_ij . grad_i W_ij,
    psi_ij = 2 (rho_j - rho_i) (x_j - x_i) / |x_ij|^2 - (G_i + G_j)

with ``coefficient`` = delta h c and G the renormalised density gradients (``gradient``,
:func:`density_gradient_sum` then :func:`renormalise` with the fluid-only moment matrix):
the G terms cancel the diffusion of a linear density field, so a hydrostatic column is left
alone. Fluid-fluid pairs only; sum_i V_i D_i = 0, and each particle's mass is untouched
(the density moves, not the mass).""")


CORRECTION_MIN_EIGENVALUE = 0.5
"""Floor on the eigenvalues of M_i (dimensionless). 0.5 is what a particle on a flat free
surface sees normal to it (half its support empty, M_nn = 0.487 for Wendland C2 at
h = 1.3 dp): the correction there is at most the factor 2 of a half support, and no
larger for a particle with even fewer neighbours (a splash droplet)."""


@numba.njit(cache=True)
def _moment_scatter(count, first, second, rx, ry, f, rho, mass, moment):
    moment[:, :] = 0.0
    for k in range(count):
        i = first[k]
        j = second[k]
        fx = f[k] * rx[k]
        fy = f[k] * ry[k]
        mxx = fx * rx[k]
        mxy = fx * ry[k]
        myy = fy * ry[k]
        vol_j = mass[j] / rho[j]
        vol_i = mass[i] / rho[i]
        moment[i, 0] -= vol_j * mxx
        moment[i, 1] -= vol_j * mxy
        moment[i, 2] -= vol_j * myy
        moment[j, 0] -= vol_i * mxx
        moment[j, 1] -= vol_i * mxy
        moment[j, 2] -= vol_i * myy


@numba.njit(cache=True, parallel=True)
def _moment_gather(row_offsets, row_pair, first, second, rx, ry, f, rho, mass, moment):
    for p in prange(moment.shape[0]):
        m0 = m1 = m2 = 0.0
        for e in range(row_offsets[p], row_offsets[p + 1]):
            k = row_pair[e]
            i = first[k]
            j = second[k]
            fx = f[k] * rx[k]
            fy = f[k] * ry[k]
            volume = mass[j] / rho[j] if p == i else mass[i] / rho[i]
            m0 -= volume * (fx * rx[k])
            m1 -= volume * (fx * ry[k])
            m2 -= volume * (fy * ry[k])
        moment[p, 0] = m0
        moment[p, 1] = m1
        moment[p, 2] = m2


gradient_moment = pair_kernel(_moment_scatter, _moment_gather, """Moment matrix of the fluid neighbours,
``gradient_moment(pairs, rho, mass, moment)``: ``moment[i] = (M_xx, M_xy, M_yy)`` with
M_i = -sum_j V_j F_ij r_ij (x) r_ij (zeroed first; walls add theirs with
:func:`sph2d.boundaries.wall_gradient_moment`). Dimensionless; 1 on a full lattice.""")


@numba.njit(cache=True, inline="always")
def moment_eigenvalue_circle(a, b, c):
    """(mean, radius) of the eigenvalues of the symmetric 2 x 2 matrix ((a, b), (b, c)):
    they are mean + radius and mean - radius."""
    return 0.5 * (a + c), math.sqrt(0.25 * (a - c) * (a - c) + b * b)


@numba.njit(cache=True, inline="always")
def floored_symmetric_inverse(a, b, c, min_eigenvalue):
    """Inverse (xx, xy, yy) of the symmetric 2 x 2 matrix ((a, b), (b, c)) with its
    eigenvalues floored at ``min_eigenvalue`` > 0 (exact inverse where none is below)."""
    mean, radius = moment_eigenvalue_circle(a, b, c)
    if mean - radius >= min_eigenvalue:
        det = a * c - b * b
        return c / det, -b / det, a / det
    # M = l1 e1 e1^T + l2 e2 e2^T with e1 = (ex, ey) for the larger eigenvalue l1,
    # e2 = (-ey, ex); both eigenvalues floored
    large = max(mean + radius, min_eigenvalue)
    small = min_eigenvalue
    # eigenvector of l1: (l1 - c, b) or (b, l1 - a), whichever is longer (one of them
    # can vanish by round-off, e.g. a = c +- 1 ulp and b = 0); none: M ~ l I
    ax_, ay_ = (mean + radius) - c, b
    bx_, by_ = b, (mean + radius) - a
    norm_a = math.sqrt(ax_ * ax_ + ay_ * ay_)
    norm_b = math.sqrt(bx_ * bx_ + by_ * by_)
    if norm_a >= norm_b and norm_a > 0.0:
        ex, ey = ax_ / norm_a, ay_ / norm_a
    elif norm_b > 0.0:
        ex, ey = bx_ / norm_b, by_ / norm_b
    else:
        ex, ey = 1.0, 0.0
    return (ex * ex / large + ey * ey / small, ex * ey / large - ex * ey / small,
            ey * ey / large + ex * ex / small)


@twin_kernel
def floored_inverse_moment(moment, min_eigenvalue, inverse):
    """``inverse[i] = M_i^-1`` as (xx, xy, yy), with the eigenvalues of the symmetric M_i
    floored at ``min_eigenvalue`` (see the module docstring)."""
    for i in prange(moment.shape[0]):
        inverse[i, 0], inverse[i, 1], inverse[i, 2] = floored_symmetric_inverse(
            moment[i, 0], moment[i, 1], moment[i, 2], min_eigenvalue)


@twin_kernel
def correct_velocity_gradient(inverse, grad_v):
    """Bonet-Lok correction in place: ``L_i <- L_i M_i^-1`` (row a of L is grad v_a),
    ``inverse`` from :func:`floored_inverse_moment`."""
    for i in prange(grad_v.shape[0]):
        ia = inverse[i, 0]
        ib = inverse[i, 1]
        ic = inverse[i, 2]
        lxx = grad_v[i, 0]
        lxy = grad_v[i, 1]
        lyx = grad_v[i, 2]
        lyy = grad_v[i, 3]
        grad_v[i, 0] = lxx * ia + lxy * ib
        grad_v[i, 1] = lxx * ib + lxy * ic
        grad_v[i, 2] = lyx * ia + lyy * ib
        grad_v[i, 3] = lyx * ib + lyy * ic


@twin_kernel
def particle_fields(grad_v, rho, rho0, sound_speed, tau_c, K, n, B,
                    p, eta, shear_rate, strain_rate, div_v):
    """Per particle: pressure eq. (15) ``p = c^2 (rho - rho0)``; D = sym(grad v);
    ``gamma_dot = sqrt(2 tr(D^2))``; viscosity eq. (16) from ``analytic.viscosity_scalar``."""
    c2 = sound_speed * sound_speed
    for i in prange(rho.shape[0]):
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


@numba.njit(cache=True, inline="always")
def _eq12_particle_terms(rho, p, eta, inv_rho, inv_eta, p_over_rho2):
    for i in prange(rho.shape[0]):
        inv_rho[i] = 1.0 / rho[i]
        inv_eta[i] = 1.0 / eta[i] if eta[i] > 0.0 else math.inf
        p_over_rho2[i] = p[i] * inv_rho[i] * inv_rho[i]


@numba.njit(cache=True)
def _eq12_scatter(count, first, second, rx, ry, f, v, rho, mass, p, eta, h,
                  sound_speed, alpha, viscous_dt_factor, viscous_weight, acceleration):
    # the pair term is written out here and in _eq12_gather (a shared inline function made
    # such loops up to 3x slower); tests/sph2d/test_threads.py holds the two to the same bits
    eps2 = 0.01 * h * h
    n = rho.shape[0]
    inv_rho, inv_eta, p_over_rho2 = np.empty(n), np.empty(n), np.empty(n)
    _eq12_particle_terms(rho, p, eta, inv_rho, inv_eta, p_over_rho2)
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
        coef = viscous_weight * viscous - (p_over_rho2[i] + p_over_rho2[j])
        if alpha > 0.0 and vdotr < 0.0:
            mu = h * vdotr / (r2 + eps2)
            coef += 2.0 * alpha * sound_speed * mu / (rho[i] + rho[j])
        coef *= f[k]
        # rho_ij / eta_ij = (rho_i + rho_j) / 2 * (1/eta_i + 1/eta_j) / 2
        ratio = 0.25 * (rho[i] + rho[j]) * inv_sum
        mj = mass[j] * coef
        mi = mass[i] * coef
        acceleration[i, 0] += mj * rxk
        acceleration[i, 1] += mj * ryk
        acceleration[j, 0] -= mi * rxk
        acceleration[j, 1] -= mi * ryk
        if ratio < min_ratio:
            min_ratio = ratio
    return viscous_dt_factor * h * h * min_ratio


@numba.njit(cache=True, parallel=True)
def _eq12_gather(row_offsets, row_pair, first, second, rx, ry, f, v, rho, mass, p, eta, h,
                 sound_speed, alpha, viscous_dt_factor, viscous_weight, acceleration):
    eps2 = 0.01 * h * h
    n = rho.shape[0]
    inv_rho, inv_eta, p_over_rho2 = np.empty(n), np.empty(n), np.empty(n)
    _eq12_particle_terms(rho, p, eta, inv_rho, inv_eta, p_over_rho2)
    particle_ratio = np.full(n, math.inf)
    for q in prange(n):
        ax = acceleration[q, 0]
        ay = acceleration[q, 1]
        min_ratio = math.inf
        for e in range(row_offsets[q], row_offsets[q + 1]):
            k = row_pair[e]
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
            coef = viscous_weight * viscous - (p_over_rho2[i] + p_over_rho2[j])
            if alpha > 0.0 and vdotr < 0.0:
                mu = h * vdotr / (r2 + eps2)
                coef += 2.0 * alpha * sound_speed * mu / (rho[i] + rho[j])
            coef *= f[k]
            # rho_ij / eta_ij = (rho_i + rho_j) / 2 * (1/eta_i + 1/eta_j) / 2
            ratio = 0.25 * (rho[i] + rho[j]) * inv_sum
            if i == q:
                mj = mass[j] * coef
                ax += mj * rxk
                ay += mj * ryk
            else:
                mi = mass[i] * coef
                ax -= mi * rxk
                ay -= mi * ryk
            if ratio < min_ratio:
                min_ratio = ratio
        acceleration[q, 0] = ax
        acceleration[q, 1] = ay
        particle_ratio[q] = min_ratio
    return viscous_dt_factor * h * h * particle_ratio.min()


momentum_eq12 = pair_kernel(_eq12_scatter, _eq12_gather, """Eq. (12): symmetric pressure term plus the Cleary/Monaghan viscous term,

        dv_i/dt = - sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij
                  + sum_j m_j 8 eta_ij/(rho_i rho_j) (v_ij . r_ij)/(|r_ij|^2 + 0.01 h^2) grad_i W_ij

    with the harmonic mean eta_ij = 2 eta_i eta_j / (eta_i + eta_j), eq. (13). The
    factor 8 = 2 (d + 2) for d = 2; the 0.01 h^2 keeps the term finite at r -> 0 (standard,
    Monaghan 2005). Optional Monaghan artificial viscosity (``alpha > 0``):
    Pi_ij = -alpha c mu_ij / rho_bar, mu_ij = h v_ij.r_ij / (r^2 + 0.01 h^2) when v_ij.r_ij < 0.

    ``viscous_weight`` multiplies the Cleary term: 1 (explicit), 0 when the implicit
    step (:mod:`sph2d.implicit`) integrates it.

    Adds to ``acceleration`` (not zeroed) and returns the smallest viscous time-step
    limit of eq. (19) over the pairs, ``viscous_dt_factor * rho_ij h^2 / eta_ij``.

``momentum_eq12(pairs, v, rho, mass, p, eta, h, sound_speed, alpha, viscous_dt_factor,
viscous_weight, acceleration)``.""")


@numba.njit(cache=True, inline="always")
def morris_split(compact, dvx, dvy, weight_i, grad_i, i, weight_j, grad_j, j, tx, ty):
    """Pair acceleration (per unit partner mass) that swaps eq. (14)'s two-pass
    div(eta grad v) for Morris et al. (1997)'s compact operator:
    ``compact * v_ij - (weight_i grad v_i + weight_j grad v_j) . t``, where
    ``weight = eta / rho^2`` and ``t`` the (corrected) kernel gradient; ``grad_i[i]`` and
    ``grad_j[j]`` are velocity-gradient rows (xx, xy, yx, yy). Used by the fluid-fluid
    and fluid-wall sums alike. Returns (ax, ay)."""
    wxx = weight_i * grad_i[i, 0] + weight_j * grad_j[j, 0]
    wxy = weight_i * grad_i[i, 1] + weight_j * grad_j[j, 1]
    wyx = weight_i * grad_i[i, 2] + weight_j * grad_j[j, 2]
    wyy = weight_i * grad_i[i, 3] + weight_j * grad_j[j, 3]
    return compact * dvx - (wxx * tx + wxy * ty), compact * dvy - (wyx * tx + wyy * ty)


@numba.njit(cache=True)
def _eq14_scatter(count, first, second, rx, ry, f, v, rho, mass, p, eta, strain_rate,
                  div_v, inverse, grad_v, morris_fraction, h, sound_speed, alpha, viscous_dt_factor,
                  compact_shift, acceleration):
    # the pair term is written out here and in _eq14_gather (a shared inline function made
    # this loop 3x slower); tests/sph2d/test_threads.py holds the two to the same bits
    eps2 = 0.01 * h * h
    corrected = inverse.shape[0] > 0
    dt_viscous = math.inf
    for k in range(count):
        i = first[k]
        j = second[k]
        gx = f[k] * rx[k]
        gy = f[k] * ry[k]
        if corrected:
            cxx = 0.5 * (inverse[i, 0] + inverse[j, 0])
            cxy = 0.5 * (inverse[i, 1] + inverse[j, 1])
            cyy = 0.5 * (inverse[i, 2] + inverse[j, 2])
            tx = cxx * gx + cxy * gy
            ty = cxy * gx + cyy * gy
        else:
            tx = gx
            ty = gy
        rho_i = rho[i]
        rho_j = rho[j]
        ai = 1.0 / (rho_i * rho_i)
        aj = 1.0 / (rho_j * rho_j)
        pressure = p[i] * ai + p[j] * aj
        iso_i = -(2.0 / 3.0) * eta[i] * div_v[i]
        iso_j = -(2.0 / 3.0) * eta[j] * div_v[j]
        txx = (iso_i + 2.0 * eta[i] * strain_rate[i, 0]) * ai + (iso_j + 2.0 * eta[j] * strain_rate[j, 0]) * aj
        tyy = (iso_i + 2.0 * eta[i] * strain_rate[i, 2]) * ai + (iso_j + 2.0 * eta[j] * strain_rate[j, 2]) * aj
        txy = 2.0 * eta[i] * strain_rate[i, 1] * ai + 2.0 * eta[j] * strain_rate[j, 1] * aj
        ax = txx * tx + txy * ty - pressure * gx
        ay = txy * tx + tyy * ty - pressure * gy
        if morris_fraction > 0.0 or compact_shift != 0.0:
            r2 = rx[k] * rx[k] + ry[k] * ry[k]
            radial = (rx[k] * tx + ry[k] * ty) / r2 if r2 > 0.0 else 0.0
            compact = (eta[i] + eta[j]) / (rho_i * rho_j) * radial
            dvx = v[i, 0] - v[j, 0]
            dvy = v[i, 1] - v[j, 1]
            morris_x, morris_y = morris_split(compact, dvx, dvy, eta[i] * ai, grad_v, i, eta[j] * aj, grad_v, j, tx, ty)
            ax += morris_fraction * morris_x + compact_shift * compact * dvx
            ay += morris_fraction * morris_y + compact_shift * compact * dvy
        if alpha > 0.0:
            vdotr = (v[i, 0] - v[j, 0]) * rx[k] + (v[i, 1] - v[j, 1]) * ry[k]
            if vdotr < 0.0:
                r2 = rx[k] * rx[k] + ry[k] * ry[k]
                mu = h * vdotr / (r2 + eps2)
                coef = 2.0 * alpha * sound_speed * mu / (rho_i + rho_j)
                ax += coef * gx
                ay += coef * gy
        limit = math.inf
        eta_sum = eta[i] + eta[j]
        if eta_sum > 0.0:
            eta_ij = 2.0 * eta[i] * eta[j] / eta_sum
            if eta_ij > 0.0:
                limit = viscous_dt_factor * 0.5 * (rho_i + rho_j) * h * h / eta_ij
        acceleration[i, 0] += mass[j] * ax
        acceleration[i, 1] += mass[j] * ay
        acceleration[j, 0] -= mass[i] * ax
        acceleration[j, 1] -= mass[i] * ay
        if limit < dt_viscous:
            dt_viscous = limit
    return dt_viscous


@numba.njit(cache=True, parallel=True)
def _eq14_gather(row_offsets, row_pair, first, second, rx, ry, f, v, rho, mass, p, eta, strain_rate,
                 div_v, inverse, grad_v, morris_fraction, h, sound_speed, alpha, viscous_dt_factor,
                 compact_shift, acceleration):
    eps2 = 0.01 * h * h
    corrected = inverse.shape[0] > 0
    n = rho.shape[0]
    particle_limit = np.full(n, math.inf)
    for q in prange(n):
        sum_x = acceleration[q, 0]
        sum_y = acceleration[q, 1]
        dt_viscous = math.inf
        for e in range(row_offsets[q], row_offsets[q + 1]):
            k = row_pair[e]
            i = first[k]
            j = second[k]
            gx = f[k] * rx[k]
            gy = f[k] * ry[k]
            if corrected:
                cxx = 0.5 * (inverse[i, 0] + inverse[j, 0])
                cxy = 0.5 * (inverse[i, 1] + inverse[j, 1])
                cyy = 0.5 * (inverse[i, 2] + inverse[j, 2])
                tx = cxx * gx + cxy * gy
                ty = cxy * gx + cyy * gy
            else:
                tx = gx
                ty = gy
            rho_i = rho[i]
            rho_j = rho[j]
            ai = 1.0 / (rho_i * rho_i)
            aj = 1.0 / (rho_j * rho_j)
            pressure = p[i] * ai + p[j] * aj
            iso_i = -(2.0 / 3.0) * eta[i] * div_v[i]
            iso_j = -(2.0 / 3.0) * eta[j] * div_v[j]
            txx = (iso_i + 2.0 * eta[i] * strain_rate[i, 0]) * ai + (iso_j + 2.0 * eta[j] * strain_rate[j, 0]) * aj
            tyy = (iso_i + 2.0 * eta[i] * strain_rate[i, 2]) * ai + (iso_j + 2.0 * eta[j] * strain_rate[j, 2]) * aj
            txy = 2.0 * eta[i] * strain_rate[i, 1] * ai + 2.0 * eta[j] * strain_rate[j, 1] * aj
            ax = txx * tx + txy * ty - pressure * gx
            ay = txy * tx + tyy * ty - pressure * gy
            if morris_fraction > 0.0 or compact_shift != 0.0:
                r2 = rx[k] * rx[k] + ry[k] * ry[k]
                radial = (rx[k] * tx + ry[k] * ty) / r2 if r2 > 0.0 else 0.0
                compact = (eta[i] + eta[j]) / (rho_i * rho_j) * radial
                dvx = v[i, 0] - v[j, 0]
                dvy = v[i, 1] - v[j, 1]
                morris_x, morris_y = morris_split(compact, dvx, dvy, eta[i] * ai, grad_v, i, eta[j] * aj, grad_v, j, tx, ty)
                ax += morris_fraction * morris_x + compact_shift * compact * dvx
                ay += morris_fraction * morris_y + compact_shift * compact * dvy
            if alpha > 0.0:
                vdotr = (v[i, 0] - v[j, 0]) * rx[k] + (v[i, 1] - v[j, 1]) * ry[k]
                if vdotr < 0.0:
                    r2 = rx[k] * rx[k] + ry[k] * ry[k]
                    mu = h * vdotr / (r2 + eps2)
                    coef = 2.0 * alpha * sound_speed * mu / (rho_i + rho_j)
                    ax += coef * gx
                    ay += coef * gy
            limit = math.inf
            eta_sum = eta[i] + eta[j]
            if eta_sum > 0.0:
                eta_ij = 2.0 * eta[i] * eta[j] / eta_sum
                if eta_ij > 0.0:
                    limit = viscous_dt_factor * 0.5 * (rho_i + rho_j) * h * h / eta_ij
            if first[k] == q:
                sum_x += mass[j] * ax
                sum_y += mass[j] * ay
            else:
                sum_x -= mass[i] * ax
                sum_y -= mass[i] * ay
            if limit < dt_viscous:
                dt_viscous = limit
        acceleration[q, 0] = sum_x
        acceleration[q, 1] = sum_y
        particle_limit[q] = dt_viscous
    return particle_limit.min()


momentum_eq14 = pair_kernel(_eq14_scatter, _eq14_gather, """Eq. (14): divergence of the full stress, dv_i/dt = sum_j m_j (sigma_i/rho_i^2 +
    sigma_j/rho_j^2) . grad_i W_ij, with sigma = -p I + tau, tau = 2 eta D - (2/3) eta (div v) I
    (paper eq. 6/10 with the eta that the printed eq. 6 drops on the last term).

    ``inverse`` (N, 3): the floored M_i^-1 of :func:`floored_inverse_moment`, or 0 rows.
    Given, the deviatoric part tau uses the pair-averaged corrected gradient
    (M_i^-1 + M_j^-1)/2 grad_i W_ij: the average is the same for (i, j) and (j, i), so
    the pair force is one equal-and-opposite pair (linear momentum conserved to round-off,
    as for every term here: each pair value is added to i and subtracted from j), and it
    makes the divergence of a linear stress
    exact on a uniform lattice (the plain sum returns M tau', M = 0.974 I for Wendland C2 at
    h = 1.3 dp: a 2.6 % bias in the stress, amplified ~1/n in an HB velocity). The
    pressure keeps the plain kernel gradient (the paper's; no amplification at a free
    surface). A departure from the paper (``SPHParameters.gradient_correction="stress"``).

    ``morris_fraction`` c in [0, 1] (``SPHParameters.morris_fraction``; 0 = the paper):
    the viscous stress divergence div(eta (L + L^T)) is split into div(eta L) and
    div(eta L^T); a fraction c of div(eta L) is taken from Morris, Fox & Zhu (1997)'s
    compact velocity-difference operator instead of the two-pass sum,

        + c sum_j m_j [ (eta_i + eta_j)/(rho_i rho_j) (r_ij . g_ij)/|r_ij|^2 v_ij
                        - (eta_i L_i/rho_i^2 + eta_j L_j/rho_j^2) . g_ij ],

    g_ij the (corrected, if given) kernel gradient, L = ``grad_v`` (N, 4). Both terms
    approximate the same div(eta L), so the continuum equation is unchanged; but the
    two-pass sum is blind to a velocity zig-zag between particle rows (its gradient at
    each particle vanishes), which the compact operator damps. Both terms are
    antisymmetric in (i, j): linear momentum stays conserved. (r . g)/r^2 = F (r . M^-1 r)/r^2
    is finite as r -> 0, so no 0.01 h^2 is needed.

    ``compact_shift``: 0 (explicit), or -1 when the implicit step (:mod:`sph2d.implicit`)
    integrates the whole compact term: the explicit force then carries the compact term
    with weight ``morris_fraction - 1`` (0 by default) and the two-pass remainder.

    Same artificial viscosity option and return value as :func:`momentum_eq12`
    (the viscous limit uses eq. 13's eta_ij here too).

``momentum_eq14(pairs, v, rho, mass, p, eta, strain_rate, div_v, inverse, grad_v,
morris_fraction, h, sound_speed, alpha, viscous_dt_factor, compact_shift, acceleration)``.""")
