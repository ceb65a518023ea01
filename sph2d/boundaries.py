"""Walls: boundary particles at spacing dp / beta, the Monaghan-Kajtar repulsion (eq. 18)
and the viscous (no-slip) interaction through the SPH sums.

Repulsive force, eq. (18) as an acceleration of fluid particle i (Monaghan & Kajtar 2009,
their eq. 3.1 with the shape normalised as in their section 4)::

    a_i = sum_w (K_b / beta) What(q) / |r_iw|^2 * 2 m_w / (m_i + m_w) * r_iw,   q = |r_iw| / h

with the dimensionless 1D Wendland C4 shape What(q) = (1.77/32)(1 + 2.5 q + 2 q^2)(2 - q)^5
for q < 2 (What(0) = 1.77, MK 2009 section 4; TrixiParticles uses the same), K_b [m^2/s^2]
and r [m]: K_b / |r| is an acceleration. The 1/beta compensates the beta-times denser
wall particles. PySPH writes the shape without the 1.77/32 factor (18x stronger; model
guide, 'Sources' 6); we keep Monaghan & Kajtar's own normalisation. This shape is the boundary
force's own and does not change with the SPH kernel.

Viscous interaction: wall particle w carries mass m_w = rho0 V_w, density rho0 and its
wall's velocity; it enters the strain rate (see :mod:`sph2d.equations`) and the
Cleary/Monaghan pair term of eq. (12) with eta_iw = eta_i (the wall has no rheology of
its own; eq. 13 with eta_w = eta_i gives eta_i),

    a_i += m_w 8 eta_i / (rho_i rho0) (v_iw . r_iw) / (|r_iw|^2 + 0.01 h^2) grad_i W_iw,

with eq. (12); with eq. (14) the wall particle carries the fluid particle's deviatoric
stress instead (see :func:`wall_forces`; our choice). Walls take no part in continuity eq. (11) and feel no reaction (their
motion is prescribed).

Time step, eq. (19)'s boundary term: (|r_iw| - dp/beta) / max(|v_i|, sqrt(K_b)). The paper
writes K in the denominator where a velocity is needed: we read it as sqrt(K_b). A
non-positive distance (a fluid particle closer than dp/beta to a wall particle) is
floored at 0.1 dp/beta so the limit stays positive (the run's density/escape checks
catch a real penetration).
"""
from __future__ import annotations

import math

import numba
import numpy as np
from numba import prange

from analytic import viscosity_scalar

from .equations import floored_symmetric_inverse, moment_eigenvalue_circle, morris_split
from .kernels import kernel_value
from .threads import pair_kernel, twin_kernel

__all__ = ["monaghan_kajtar_shape", "no_slip_factor", "wall_velocity_gradient", "wall_gradient_moment",
           "wall_forces", "quadratic_wall_fields", "wall_stress_from_gradient", "dummy_wall_fields",
           "dummy_wall_pressure", "dummy_wall_continuity", "dummy_wall_density_gradient",
           "dummy_wall_density_diffusion", "WallSet"]


@numba.njit(cache=True, inline="always")
def monaghan_kajtar_shape(q):
    """Dimensionless shape of eq. (18): (1.77/32)(1 + 2.5 q + 2 q^2)(2 - q)^5, 0 for q >= 2."""
    if q >= 2.0:
        return 0.0
    b = 2.0 - q
    b2 = b * b
    return (1.77 / 32.0) * (1.0 + 2.5 * q + 2.0 * q * q) * b2 * b2 * b


NO_SLIP_FACTOR_CAP = 4.0


@numba.njit(cache=True, inline="always")
def no_slip_factor(rx, ry, normal_x, normal_y, depth):
    """Morris et al. (1997) factor min(cap, 1 + d_w / d_i) on the relative velocity; 1 when
    the wall has no surface (normal = 0) or the wall particle sits on it (d_w = 0).
    d_i = r_iw . n - d_w is the fluid particle's distance in front of the surface.

    Morris et al. cap the factor at 1.5; we cap at 4 (``NO_SLIP_FACTOR_CAP``): a first
    fluid row at dp/2 sees mirrored wall rows at dp/2 and 3 dp/2 (factors 2 and 4) and
    needs them uncapped to extend a linear velocity profile exactly through the wall
    (with 1.5 the near-wall viscous force is measured 2.4x too large, see the tests);
    the cap only guards against d_i -> 0."""
    if depth <= 0.0:
        return 1.0
    d_fluid = rx * normal_x + ry * normal_y - depth
    if d_fluid <= 0.0:
        return NO_SLIP_FACTOR_CAP
    return min(NO_SLIP_FACTOR_CAP, 1.0 + depth / d_fluid)


@twin_kernel
def wall_velocity_gradient(offsets, first, wall, rx, ry, f, v, wall_v, wall_volume,
                           wall_normal, wall_depth, grad_v):
    """Wall particles in the velocity gradient (no-slip seen by the strain rate):
    ``grad_v[i] += V_w (v_w - v_i) (x) grad_i W_iw``, the relative velocity scaled by the
    Morris factor where the wall has a no-slip surface (see :mod:`sph2d.boundaries`).
    Walls are not in eq. (11)."""
    for i in prange(offsets.shape[0] - 1):
        for k in range(offsets[i], offsets[i + 1]):
            w = wall[k]
            gx = f[k] * rx[k]
            gy = f[k] * ry[k]
            factor = no_slip_factor(rx[k], ry[k], wall_normal[w, 0], wall_normal[w, 1], wall_depth[w])
            dvx = factor * (v[i, 0] - wall_v[w, 0])
            dvy = factor * (v[i, 1] - wall_v[w, 1])
            vol = wall_volume[w]
            grad_v[i, 0] -= vol * dvx * gx
            grad_v[i, 1] -= vol * dvx * gy
            grad_v[i, 2] -= vol * dvy * gx
            grad_v[i, 3] -= vol * dvy * gy


@twin_kernel
def wall_gradient_moment(offsets, first, wall, rx, ry, f, wall_volume, moment):
    """Wall particles in the moment matrix of the kernel-gradient correction (see
    :mod:`sph2d.equations`): ``moment[i] += -V_w F_iw r_iw (x) r_iw`` as (xx, xy, yy).
    The wall particles' own positions enter: with the Morris factor on the relative
    velocity (:func:`wall_velocity_gradient`), a linear shear through the no-slip
    surface is then differentiated exactly."""
    for i in prange(offsets.shape[0] - 1):
        for k in range(offsets[i], offsets[i + 1]):
            vol = wall_volume[wall[k]]
            fx = f[k] * rx[k]
            fy = f[k] * ry[k]
            moment[i, 0] -= vol * fx * rx[k]
            moment[i, 1] -= vol * fx * ry[k]
            moment[i, 2] -= vol * fy * ry[k]


@numba.njit(cache=True, inline="always")
def _wall_stress_terms(k, first, wall, rx, ry, f, v, rho, mass, wall_v, wall_normal, wall_depth):
    """Pair k's terms of the wall particle's gradient and moment sums (see :func:`wall_stress`)."""
    i = first[k]
    w = wall[k]
    vol = mass[i] / rho[i]
    gx = -f[k] * rx[k]          # grad_w W_wi = -grad_i W_iw
    gy = -f[k] * ry[k]
    beta = no_slip_factor(rx[k], ry[k], wall_normal[w, 0], wall_normal[w, 1], wall_depth[w])
    dvx = beta * (v[i, 0] - wall_v[w, 0])
    dvy = beta * (v[i, 1] - wall_v[w, 1])
    return (vol * dvx * gx, vol * dvx * gy, vol * dvy * gx, vol * dvy * gy,
            vol * rx[k] * gx, vol * rx[k] * gy, vol * ry[k] * gx, vol * ry[k] * gy)


@numba.njit(cache=True)
def _wall_stress_scatter(count, first, wall, rx, ry, f, v, rho, mass, wall_v, wall_normal, wall_depth, sums):
    sums[:, :] = 0.0
    for k in range(count):
        terms = _wall_stress_terms(k, first, wall, rx, ry, f, v, rho, mass, wall_v, wall_normal, wall_depth)
        w = wall[k]
        for a in range(8):
            sums[w, a] += terms[a]


@numba.njit(cache=True, parallel=True)
def _wall_stress_gather(row_offsets, row_pair, first, wall, rx, ry, f, v, rho, mass, wall_v, wall_normal,
                        wall_depth, sums):
    for w in prange(sums.shape[0]):
        s0 = s1 = s2 = s3 = s4 = s5 = s6 = s7 = 0.0
        for e in range(row_offsets[w], row_offsets[w + 1]):
            t = _wall_stress_terms(row_pair[e], first, wall, rx, ry, f, v, rho, mass, wall_v, wall_normal, wall_depth)
            s0 += t[0]
            s1 += t[1]
            s2 += t[2]
            s3 += t[3]
            s4 += t[4]
            s5 += t[5]
            s6 += t[6]
            s7 += t[7]
        sums[w, 0] = s0
        sums[w, 1] = s1
        sums[w, 2] = s2
        sums[w, 3] = s3
        sums[w, 4] = s4
        sums[w, 5] = s5
        sums[w, 6] = s6
        sums[w, 7] = s7


_wall_stress_sums = pair_kernel(_wall_stress_scatter, _wall_stress_gather, by="walls")


def wall_stress(pairs, n_walls, v, rho, mass, wall_v, wall_normal, wall_depth, tau_c, K, n, B,
                wall_tau, wall_eta, wall_grad):
    """Deviatoric stress carried by each wall particle (used with eq. 14).

    The wall particle's velocity gradient is a one-sided SPH sum over its fluid
    neighbours, with the Morris factor beta_iw on the relative velocity, renormalised
    by the one-sided moment matrix (so a linear velocity field through the wall surface
    is differentiated exactly):

        L_w = [sum_i V_i beta_iw (v_i - v_w) (x) grad_w W_wi] M_w^-1,
        M_w = sum_i V_i (x_i - x_w) (x) grad_w W_wi,

    with M_w^-1 taken as (M_w^T M_w)^-1 M_w^T, the eigenvalues of M_w^T M_w floored at
    (WALL_MOMENT_MIN_SINGULAR_RATIO s_max)^2: exact unless M_w is nearly rank one, damping
    the direction a wall particle with one or two fluid neighbours does not see instead of
    amplifying it (a departure of ours; :data:`WALL_MOMENT_MIN_SINGULAR_RATIO`),

    then D_w = sym(L_w), gamma_dot_w, eta_w from eq. (16) and
    tau_w = 2 eta_w D_w - (2/3) eta_w (div v)_w I, stored as (xx, xy, yy); zero for a wall
    particle without fluid neighbours. Also stores eta_w in ``wall_eta`` and L_w in
    ``wall_grad`` (xx, xy, yx, yy) (for the Morris part of eq. 14, see
    :func:`sph2d.equations.momentum_eq14`).
    """
    sums = np.empty((n_walls, 8))         # the gradient (4) and moment (4) sums of each wall particle
    _wall_stress_sums(pairs, v, rho, mass, wall_v, wall_normal, wall_depth, sums)
    _wall_stress_from_sums(sums[:, :4], sums[:, 4:], tau_c, K, n, B, wall_tau, wall_eta, wall_grad)


WALL_MOMENT_MIN_SINGULAR_RATIO = 0.05
"""Floor on the ratio s_min / s_max of the singular values of a wall particle's one-sided
moment M_w (dimensionless; see :func:`wall_stress`): M_w^-1 is taken as (M_w^T M_w)^-1 M_w^T
with the eigenvalues s^2 of M_w^T M_w floored at (0.05 s_max)^2, which is the exact inverse
where s_min >= 0.05 s_max and gives s / (0.05 s_max)^2 < 1 / s below. Measured over the CI runs
(every 50th evaluation): in viscous-lock (dp = 6 mm, to 3 s) 5.0 % of the wall particles with
fluid neighbours have a ratio below 0.05 and 2.8 % below 0.02, down to 0: wall particles at the
tip and the edges of the layer, seeing one or two fluid particles, so that M_w is nearly rank
one. Inverted as they stood (only an exactly singular M_w was refused), those amplified the
velocity gradient, and so eq. (14)'s wall stress, without bound; with implicit viscosity, whose
acoustic step integrates that stress explicitly, a particle there was flung at 4-5 m/s
(viscous-lock at dp = 6 and 4 mm). A well-covered wall keeps its exact inverse: under the flow of
viscous-lock s = 0.17-0.55 (ratio ~0.4), and in open-channel-hb's dummy bed, whose deepest row
sees only a sliver of fluid (s_min = 0.0044), the ratio stays at or above 0.08. An absolute floor
(s >= 0.1) was tried first and would have changed that deep row: open-channel-hb's steady
profile went from 1.22 to 2.06 % at 20 layers."""


@twin_kernel
def _wall_stress_from_sums(grad, moment, tau_c, K, n, B, wall_tau, wall_eta, wall_grad):
    """Each wall particle's L_w, eta_w and tau_w from its sums (see :func:`wall_stress`)."""
    n_walls = grad.shape[0]
    ratio2 = WALL_MOMENT_MIN_SINGULAR_RATIO * WALL_MOMENT_MIN_SINGULAR_RATIO
    for w in prange(n_walls):
        m0, m1, m2, m3 = moment[w, 0], moment[w, 1], moment[w, 2], moment[w, 3]
        if m0 == 0.0 and m1 == 0.0 and m2 == 0.0 and m3 == 0.0:     # no fluid neighbour
            wall_tau[w, 0] = 0.0
            wall_tau[w, 1] = 0.0
            wall_tau[w, 2] = 0.0
            wall_eta[w] = 0.0
            wall_grad[w, 0] = 0.0
            wall_grad[w, 1] = 0.0
            wall_grad[w, 2] = 0.0
            wall_grad[w, 3] = 0.0
            continue
        # M = [[m0, m1], [m2, m3]]; M^-1 = (M^T M)^-1 M^T with the eigenvalues of M^T M
        # floored at (WALL_MOMENT_MIN_SINGULAR_RATIO s_max)^2
        a, b, c = m0 * m0 + m2 * m2, m0 * m1 + m2 * m3, m1 * m1 + m3 * m3
        mean, radius = moment_eigenvalue_circle(a, b, c)
        q0, q1, q2 = floored_symmetric_inverse(a, b, c, ratio2 * (mean + radius))
        i0 = q0 * m0 + q1 * m1
        i1 = q0 * m2 + q1 * m3
        i2 = q1 * m0 + q2 * m1
        i3 = q1 * m2 + q2 * m3
        lxx = grad[w, 0] * i0 + grad[w, 1] * i2
        lxy = grad[w, 0] * i1 + grad[w, 1] * i3
        lyx = grad[w, 2] * i0 + grad[w, 3] * i2
        lyy = grad[w, 2] * i1 + grad[w, 3] * i3
        _store_wall_stress(w, lxx, lxy, lyx, lyy, tau_c, K, n, B, wall_tau, wall_eta, wall_grad)


@numba.njit(cache=True, inline="always")
def _store_wall_stress(w, lxx, lxy, lyx, lyy, tau_c, K, n, B, wall_tau, wall_eta, wall_grad):
    """Wall particle w's L_w, eta_w (eq. 16) and deviatoric tau_w from its velocity gradient."""
    dxy = 0.5 * (lxy + lyx)
    rate = math.sqrt(2.0 * (lxx * lxx + 2.0 * dxy * dxy + lyy * lyy))
    eta = viscosity_scalar(rate, tau_c, K, n, B)
    iso = -(2.0 / 3.0) * eta * (lxx + lyy)
    wall_tau[w, 0] = 2.0 * eta * lxx + iso
    wall_tau[w, 1] = 2.0 * eta * dxy
    wall_tau[w, 2] = 2.0 * eta * lyy + iso
    wall_eta[w] = eta
    wall_grad[w, 0] = lxx
    wall_grad[w, 1] = lxy
    wall_grad[w, 2] = lyx
    wall_grad[w, 3] = lyy


QUADRATIC_FIT_MIN_DETERMINANT = 1e-6
"""Below this det / (S2 S4) the distances of a wall particle's fluid neighbours from the
surface are too few to fit a curvature (one row of fluid): the fit is then linear."""


@numba.njit(cache=True, inline="always")
def _fit_terms(k, first, wall, rx, ry, h, kernel_code, v, wall_v, wall_normal, wall_depth):
    """Pair k's terms of wall particle w's no-slip fit (see :func:`quadratic_wall_fields`):
    W s^2, W s^3, W s^4, W s u_x, W s^2 u_x, W s u_y, W s^2 u_y."""
    i = first[k]
    w = wall[k]
    weight = kernel_value(math.sqrt(rx[k] * rx[k] + ry[k] * ry[k]), h, kernel_code)
    s = rx[k] * wall_normal[w, 0] + ry[k] * wall_normal[w, 1] - wall_depth[w]   # r_iw = x_i - x_w
    ux = v[i, 0] - wall_v[w, 0]
    uy = v[i, 1] - wall_v[w, 1]
    ws = weight * s
    ws2 = ws * s
    return ws * s, ws2 * s, ws2 * s * s, ws * ux, ws2 * ux, ws * uy, ws2 * uy


@numba.njit(cache=True)
def _fit_scatter(count, first, wall, rx, ry, f, h, kernel_code, v, wall_v, wall_normal, wall_depth, sums):
    sums[:, :] = 0.0
    for k in range(count):
        terms = _fit_terms(k, first, wall, rx, ry, h, kernel_code, v, wall_v, wall_normal, wall_depth)
        w = wall[k]
        for a in range(7):
            sums[w, a] += terms[a]


@numba.njit(cache=True, parallel=True)
def _fit_gather(row_offsets, row_pair, first, wall, rx, ry, f, h, kernel_code, v, wall_v, wall_normal,
                wall_depth, sums):
    for w in prange(sums.shape[0]):
        for a in range(7):
            sums[w, a] = 0.0
        for e in range(row_offsets[w], row_offsets[w + 1]):      # the scatter's order: same bits
            terms = _fit_terms(row_pair[e], first, wall, rx, ry, h, kernel_code, v, wall_v, wall_normal,
                               wall_depth)
            for a in range(7):
                sums[w, a] += terms[a]


_fit_sums = pair_kernel(_fit_scatter, _fit_gather, by="walls")


def quadratic_wall_fields(pairs, n_walls, h, kernel_code, v, wall_v, wall_normal, wall_depth,
                          wall_v_viscous, wall_fit_grad):
    """No-slip wall particles from a quadratic fit (``SPHParameters.no_slip_extrapolation =
    "quadratic"``, a departure from Morris et al. 1997's linear mirror).

    For each wall particle w behind a no-slip surface (depth d_w > 0 behind it, normal n into
    the fluid), the fluid velocity relative to the wall, u = v - v_wall, is fitted as a
    quadratic in the distance s in front of the surface that vanishes on it (no-slip),

        u(s) = a s + c s^2,   minimising sum_f W_wf |a s_f + c s_f^2 - u_f|^2

    over w's fluid neighbours f (kernel weights W_wf; one 2 x 2 system per velocity
    component, the moments S_k = sum_f W_wf s_f^k). w then carries the fit's value at its own
    depth, ``wall_v_viscous`` = v_wall + u(-d_w), and its gradient there, ``wall_fit_grad``
    L_w = u'(-d_w) (x) n = (a - 2 c d_w) (x) n (xx, xy, yx, yy): a quadratic profile through
    the surface is continued exactly, where the linear mirror continues only a linear one
    (an HB channel's shear rate falls from the wall: the mirror under-estimates the wall
    particles' speed and over-estimates their viscosity). Where w's neighbours lie at fewer
    than two distances (det / (S2 S4) < ``QUADRATIC_FIT_MIN_DETERMINANT``) the fit is linear,
    c = 0; with no fluid neighbour w keeps v_wall and L_w = 0. Wall particles without a no-slip
    surface (d_w = 0) keep v_wall and L_w = 0 (the caller keeps their one-sided stress)."""
    sums = np.empty((n_walls, 7))
    _fit_sums(pairs, h, kernel_code, v, wall_v, wall_normal, wall_depth, sums)
    _fit_from_sums(sums, wall_v, wall_normal, wall_depth, QUADRATIC_FIT_MIN_DETERMINANT, wall_v_viscous,
                   wall_fit_grad)


@twin_kernel
def _fit_from_sums(sums, wall_v, wall_normal, wall_depth, min_determinant, wall_v_viscous, wall_fit_grad):
    """Each wall particle's fitted velocity and gradient from its fit sums (see
    :func:`quadratic_wall_fields`)."""
    for w in prange(sums.shape[0]):
        wall_v_viscous[w, 0] = wall_v[w, 0]
        wall_v_viscous[w, 1] = wall_v[w, 1]
        for a in range(4):
            wall_fit_grad[w, a] = 0.0
        s2, s3, s4 = sums[w, 0], sums[w, 1], sums[w, 2]
        depth = wall_depth[w]
        if depth <= 0.0 or s2 <= 0.0:
            continue
        det = s2 * s4 - s3 * s3
        if det > min_determinant * s2 * s4:
            ax = (sums[w, 3] * s4 - sums[w, 4] * s3) / det
            cx = (s2 * sums[w, 4] - s3 * sums[w, 3]) / det
            ay = (sums[w, 5] * s4 - sums[w, 6] * s3) / det
            cy = (s2 * sums[w, 6] - s3 * sums[w, 5]) / det
        else:
            ax = sums[w, 3] / s2
            ay = sums[w, 5] / s2
            cx = cy = 0.0
        wall_v_viscous[w, 0] += (cx * depth - ax) * depth
        wall_v_viscous[w, 1] += (cy * depth - ay) * depth
        gx = ax - 2.0 * cx * depth           # du/ds at s = -d_w
        gy = ay - 2.0 * cy * depth
        nx, ny = wall_normal[w, 0], wall_normal[w, 1]
        wall_fit_grad[w, 0] = gx * nx
        wall_fit_grad[w, 1] = gx * ny
        wall_fit_grad[w, 2] = gy * nx
        wall_fit_grad[w, 3] = gy * ny


@twin_kernel
def wall_stress_from_gradient(wall_fit_grad, wall_depth, tau_c, K, n, B, wall_tau, wall_eta, wall_grad):
    """Overwrite the stress, eta and gradient of the no-slip wall particles (d_w > 0) with
    those of their fitted gradient (:func:`quadratic_wall_fields`); the others keep theirs."""
    for w in prange(wall_depth.shape[0]):
        if wall_depth[w] > 0.0:
            _store_wall_stress(w, wall_fit_grad[w, 0], wall_fit_grad[w, 1], wall_fit_grad[w, 2],
                               wall_fit_grad[w, 3], tau_c, K, n, B, wall_tau, wall_eta, wall_grad)


@twin_kernel
def wall_forces(offsets, first, wall, rx, ry, f, v, rho, mass, eta, strain_rate, div_v, inverse,
                grad_v, morris_fraction, wall_tau, wall_eta, wall_grad, wall_v, wall_mass, wall_normal, wall_depth, rho0, h, boundary_stiffness, beta, dp,
                viscous_dt_factor, stress_form, implicit_viscosity, repulsive, acceleration):
    """Eq. (18) repulsion plus the no-slip viscous term for fluid-wall pairs.

    ``repulsive`` False (dummy walls, :func:`dummy_wall_fields`): no eq. (18) force and no
    boundary dt limit (the walls push back through the pressure term instead).

    ``stress_form`` False (with eq. 12): the Cleary/Monaghan pair term with eta_iw = eta_i.
    ``stress_form`` True (with eq. 14): eq. (14)'s stress form up to the wall,
    a_i += m_w (tau_i/rho_i^2 + tau_w/rho0^2) . grad_i W_iw, with the wall particle's own
    deviatoric stress tau_w from :func:`wall_stress` (no pressure: the normal wall force
    is eq. 18's); with ``inverse`` (N, 3) given (0 rows: none) the kernel gradient of this
    deviatoric term is corrected by the fluid particle's M_i^-1, as the fluid pairs of
    :func:`sph2d.equations.momentum_eq14` are, and a fraction ``morris_fraction`` of
    div(eta L) is taken from Morris' compact operator as there, with the wall particle's
    eta_w, L_w from :func:`wall_stress` and the Morris factor on v_iw. Mixing eq. (14) in the fluid with the Cleary term at the wall gave a
    wrong force on the second fluid row (measured +0.75 instead of 0 in a steady HB
    channel). Our choice, not the paper's (which does not say).

    ``implicit_viscosity``: the implicit step (:mod:`sph2d.implicit`) integrates the
    pairwise part of the wall's viscous term (the Cleary term; or, in the stress form,
    the whole compact term, so that here it keeps the weight ``morris_fraction - 1``).

    Adds to ``acceleration``; returns (boundary dt limit, viscous dt limit) of eq. (19).
    """
    compact_shift = -1.0 if implicit_viscosity else 0.0
    viscous_weight = 0.0 if implicit_viscosity else 1.0
    eps2 = 0.01 * h * h
    kb_beta = boundary_stiffness / beta
    v_floor = math.sqrt(boundary_stiffness)
    gap_floor = 0.1 * dp / beta
    n = offsets.shape[0] - 1
    particle_boundary = np.full(n, math.inf)
    particle_viscous = np.full(n, math.inf)
    for i in prange(n):
        dt_boundary = math.inf
        dt_viscous = math.inf
        for k in range(offsets[i], offsets[i + 1]):
            w = wall[k]
            r2 = rx[k] * rx[k] + ry[k] * ry[k]
            r = math.sqrt(r2)
            mass_ratio = 2.0 * wall_mass[w] / (mass[i] + wall_mass[w])
            repulsion = kb_beta * monaghan_kajtar_shape(r / h) / r2 * mass_ratio if (repulsive and r > 0.0) else 0.0
            if stress_form:
                ai = 1.0 / (rho[i] * rho[i])
                aw = 1.0 / (rho0 * rho0)
                iso = -(2.0 / 3.0) * eta[i] * div_v[i]
                txx = (2.0 * eta[i] * strain_rate[i, 0] + iso) * ai + wall_tau[w, 0] * aw
                tyy = (2.0 * eta[i] * strain_rate[i, 2] + iso) * ai + wall_tau[w, 2] * aw
                txy = 2.0 * eta[i] * strain_rate[i, 1] * ai + wall_tau[w, 1] * aw
                gx = f[k] * rx[k]
                gy = f[k] * ry[k]
                if inverse.shape[0] > 0:
                    gx, gy = inverse[i, 0] * gx + inverse[i, 1] * gy, inverse[i, 1] * gx + inverse[i, 2] * gy
                ax = txx * gx + txy * gy
                ay = txy * gx + tyy * gy
                if morris_fraction > 0.0 or implicit_viscosity:
                    radial = (rx[k] * gx + ry[k] * gy) / r2 if r2 > 0.0 else 0.0
                    factor = no_slip_factor(rx[k], ry[k], wall_normal[w, 0], wall_normal[w, 1], wall_depth[w])
                    compact = (eta[i] + wall_eta[w]) / (rho[i] * rho0) * radial * factor
                    dvx = v[i, 0] - wall_v[w, 0]
                    dvy = v[i, 1] - wall_v[w, 1]
                    morris_x, morris_y = morris_split(compact, dvx, dvy,
                                                      eta[i] * ai, grad_v, i, wall_eta[w] * aw, wall_grad, w,
                                                      gx, gy)
                    ax += morris_fraction * morris_x + compact_shift * compact * dvx
                    ay += morris_fraction * morris_y + compact_shift * compact * dvy
                acceleration[i, 0] += repulsion * rx[k] + wall_mass[w] * ax
                acceleration[i, 1] += repulsion * ry[k] + wall_mass[w] * ay
            else:
                factor = no_slip_factor(rx[k], ry[k], wall_normal[w, 0], wall_normal[w, 1], wall_depth[w])
                vdotr = factor * ((v[i, 0] - wall_v[w, 0]) * rx[k] + (v[i, 1] - wall_v[w, 1]) * ry[k])
                viscous = viscous_weight * wall_mass[w] * 8.0 * eta[i] / (rho[i] * rho0) * vdotr / (r2 + eps2) * f[k]
                acceleration[i, 0] += (repulsion + viscous) * rx[k]
                acceleration[i, 1] += (repulsion + viscous) * ry[k]
            speed = math.sqrt(v[i, 0] * v[i, 0] + v[i, 1] * v[i, 1])
            denominator = max(speed, v_floor)
            if repulsive and denominator > 0.0:
                limit = max(r - dp / beta, gap_floor) / denominator
                if limit < dt_boundary:
                    dt_boundary = limit
            if eta[i] > 0.0:
                limit = viscous_dt_factor * rho[i] * h * h / eta[i]
                if limit < dt_viscous:
                    dt_viscous = limit
        particle_boundary[i] = dt_boundary
        particle_viscous[i] = dt_viscous
    return particle_boundary.min(), particle_viscous.min()


@numba.njit(cache=True, inline="always")
def _dummy_terms(k, first, wall, rx, ry, h, kernel_code, v, rho, rho0, c2, gravity_x, gravity_y,
                 wall_v, wall_normal, wall_depth):
    """Pair k's terms of the dummy wall particle's Shepard sums: W, (p_f + g . (x_w - x_f) rho_f) W,
    u_f W, with u_f = v_f (Adami's mirror) or, where the wall has a no-slip surface
    (``wall_depth`` > 0), the fluid velocity seen from the wall, v_wall + (d_w / d_f) (v_f - v_wall)
    (see :func:`dummy_wall_fields`)."""
    i = first[k]
    w = wall[k]
    kernel = kernel_value(math.sqrt(rx[k] * rx[k] + ry[k] * ry[k]), h, kernel_code)
    p_i = c2 * (rho[i] - rho0)
    ux = v[i, 0]
    uy = v[i, 1]
    if wall_depth[w] > 0.0:
        ratio = no_slip_factor(rx[k], ry[k], wall_normal[w, 0], wall_normal[w, 1], wall_depth[w]) - 1.0
        ux = wall_v[w, 0] + ratio * (ux - wall_v[w, 0])
        uy = wall_v[w, 1] + ratio * (uy - wall_v[w, 1])
    # x_w - x_f = -r_fw: g . (x_w - x_f) rho_f W
    return (kernel, (p_i - (gravity_x * rx[k] + gravity_y * ry[k]) * rho[i]) * kernel,
            ux * kernel, uy * kernel)


@numba.njit(cache=True)
def _dummy_scatter(count, first, wall, rx, ry, f, h, kernel_code, v, rho, rho0, c2, gravity_x, gravity_y,
                   wall_v, wall_normal, wall_depth, sums):
    sums[:, :] = 0.0
    for k in range(count):
        terms = _dummy_terms(k, first, wall, rx, ry, h, kernel_code, v, rho, rho0, c2, gravity_x, gravity_y,
                             wall_v, wall_normal, wall_depth)
        w = wall[k]
        for a in range(4):
            sums[w, a] += terms[a]


@numba.njit(cache=True, parallel=True)
def _dummy_gather(row_offsets, row_pair, first, wall, rx, ry, f, h, kernel_code, v, rho, rho0, c2, gravity_x,
                  gravity_y, wall_v, wall_normal, wall_depth, sums):
    for w in prange(sums.shape[0]):
        s0 = s1 = s2 = s3 = 0.0
        for e in range(row_offsets[w], row_offsets[w + 1]):
            t = _dummy_terms(row_pair[e], first, wall, rx, ry, h, kernel_code, v, rho, rho0, c2, gravity_x,
                             gravity_y, wall_v, wall_normal, wall_depth)
            s0 += t[0]
            s1 += t[1]
            s2 += t[2]
            s3 += t[3]
        sums[w, 0] = s0
        sums[w, 1] = s1
        sums[w, 2] = s2
        sums[w, 3] = s3


_dummy_sums = pair_kernel(_dummy_scatter, _dummy_gather, by="walls")


def dummy_wall_fields(pairs, n_walls, h, kernel_code, v, rho, rho0, sound_speed, gravity_x, gravity_y, wall_v,
                      wall_normal, wall_depth, wall_p, wall_rho, wall_v_viscous):
    """Dummy wall particles (Adami, Hu & Adams 2012, J. Comput. Phys. 231: 7057), a
    departure from the paper's eq. (18) walls (``SPHParameters.wall_model = "dummy"``).

    Each wall particle w takes the Shepard average of its fluid neighbours f:

        p_w = [sum_f p_f W_wf + g . sum_f rho_f (x_w - x_f) W_wf] / sum_f W_wf    (Adami eq. 27,
              static or uniformly moving walls: no wall acceleration)
        rho_w = rho0 + p_w / c^2                                             (eq. 15 inverted)
        v_w = 2 v_wall - sum_f u_f W_wf / sum_f W_wf                         (Adami eq. 23)

    p_w and rho_w enter the pressure term and continuity, v_w the viscous terms and the
    strain rate (the mirrored velocity puts the no-slip point on the wall surface, half-way
    between the first fluid and first wall rows). Adami's u_f is the fluid velocity v_f.
    Where the wall has a no-slip surface (``wall_depth`` d_w > 0, the wall particle's depth
    behind it; 0 elsewhere, and everywhere for Adami's mirror, ``SPHParameters.dummy_mirror
    = "adami"``), u_f is the fluid velocity seen from the wall particle,
    u_f = v_wall + (d_w / d_f) (v_f - v_wall), d_f the fluid particle's distance in front of
    the surface (the ratio capped at 3, as :func:`no_slip_factor`'s Morris factor; our
    departure from Adami, after Morris et al. 1997's mirror): v_w then continues any
    linear shear through the surface exactly, whatever the wall particle's neighbours,
    where Adami's mirror gives -<v_f>, the shear at its neighbours' mean depth.
    A wall particle with no fluid neighbour gets p = 0, rho = rho0, v = v_wall. The sums
    over each wall particle's fluid neighbours run as :func:`wall_stress`'s. ``wall_v`` is
    the prescribed wall velocity; the outputs are (n_walls,) / (n_walls, 2) arrays."""
    sums = np.empty((n_walls, 4))        # Shepard weight, pressure, velocity sums
    c2 = sound_speed * sound_speed
    _dummy_sums(pairs, h, kernel_code, v, rho, rho0, c2, gravity_x, gravity_y, wall_v, wall_normal, wall_depth,
                sums)
    _dummy_from_sums(sums, wall_v, rho0, c2, wall_p, wall_rho, wall_v_viscous)


@twin_kernel
def _dummy_from_sums(sums, wall_v, rho0, c2, wall_p, wall_rho, wall_v_viscous):
    """Each dummy wall particle's p, rho and mirrored velocity from its Shepard sums."""
    weight = sums[:, 0]
    pressure = sums[:, 1]
    velocity = sums[:, 2:]
    n_walls = sums.shape[0]
    for w in prange(n_walls):
        if weight[w] > 0.0:
            wall_p[w] = pressure[w] / weight[w]
            wall_v_viscous[w, 0] = 2.0 * wall_v[w, 0] - velocity[w, 0] / weight[w]
            wall_v_viscous[w, 1] = 2.0 * wall_v[w, 1] - velocity[w, 1] / weight[w]
        else:
            wall_p[w] = 0.0
            wall_v_viscous[w, 0] = wall_v[w, 0]
            wall_v_viscous[w, 1] = wall_v[w, 1]
        wall_rho[w] = rho0 + wall_p[w] / c2


@twin_kernel
def dummy_wall_pressure(offsets, wall, rx, ry, f, rho, rho0, sound_speed, wall_p, wall_rho, wall_volume,
                        acceleration):
    """The dummy walls' part of the symmetric pressure term of eq. (12)/(14):
    a_i -= m_w (p_i / rho_i^2 + p_w / rho_w^2) grad_i W_iw, m_w = rho_w V_w (per fluid
    particle over its wall pairs; adds to ``acceleration``)."""
    c2 = sound_speed * sound_speed
    for i in prange(offsets.shape[0] - 1):
        p_over_rho2 = c2 * (rho[i] - rho0) / (rho[i] * rho[i])
        for k in range(offsets[i], offsets[i + 1]):
            w = wall[k]
            coef = wall_volume[w] * wall_rho[w] * (p_over_rho2 + wall_p[w] / (wall_rho[w] * wall_rho[w])) * f[k]
            acceleration[i, 0] -= coef * rx[k]
            acceleration[i, 1] -= coef * ry[k]


@twin_kernel
def dummy_wall_continuity(offsets, wall, rx, ry, f, v, wall_v, wall_rho, wall_volume, drho_dt):
    """The dummy walls in continuity eq. (11): drho_i/dt += m_w (v_i - v_wall) . grad_i W_iw,
    m_w = rho_w V_w, with the wall's prescribed velocity (adds to ``drho_dt``)."""
    for i in prange(offsets.shape[0] - 1):
        for k in range(offsets[i], offsets[i + 1]):
            w = wall[k]
            vdotg = ((v[i, 0] - wall_v[w, 0]) * rx[k] + (v[i, 1] - wall_v[w, 1]) * ry[k]) * f[k]
            drho_dt[i] += wall_volume[w] * wall_rho[w] * vdotg


@twin_kernel
def dummy_wall_density_gradient(offsets, wall, rx, ry, f, rho, wall_rho, wall_volume, gradient):
    """The dummy walls in the raw density gradient of delta-SPH:
    gradient_i += V_w (rho_w - rho_i) grad_i W_iw (their extrapolated density continues a
    hydrostatic field into the wall; :func:`sph2d.equations.density_gradient_sum`)."""
    for i in prange(offsets.shape[0] - 1):
        for k in range(offsets[i], offsets[i + 1]):
            w = wall[k]
            weight = wall_volume[w] * (wall_rho[w] - rho[i]) * f[k]
            gradient[i, 0] += weight * rx[k]
            gradient[i, 1] += weight * ry[k]


@twin_kernel
def dummy_wall_density_diffusion(offsets, wall, rx, ry, f, rho, wall_rho, wall_volume, gradient, coefficient,
                                 rate):
    """The dummy walls in delta-SPH's diffusion (:func:`sph2d.equations.density_diffusion`),
    the wall particle's renormalised gradient taken as the fluid particle's:
    D_i += delta h c V_w (-F) (2 (rho_w - rho_i) + 2 G_i . r_iw) (adds to ``rate``)."""
    for i in prange(offsets.shape[0] - 1):
        for k in range(offsets[i], offsets[i + 1]):
            w = wall[k]
            term = -f[k] * (2.0 * (wall_rho[w] - rho[i]) + 2.0 * (gradient[i, 0] * rx[k] + gradient[i, 1] * ry[k]))
            rate[i] += coefficient * wall_volume[w] * term


class WallSet:
    """All walls concatenated into flat arrays (rebuilt when a wall is removed)."""

    def __init__(self, walls, rho0: float, dp: float, beta: float):
        self.walls = {}
        self.rho0, self.dp, self.beta = rho0, dp, beta
        for wall in walls:
            self.add(wall, rebuild=False)
        self.rebuild()

    def add(self, wall, rebuild: bool = True) -> None:
        """Add a copy of ``wall`` (a moving wall's positions change during the run; the
        caller's Wall is left as it was, so it can build another simulation)."""
        if wall.name in self.walls:
            raise ValueError(f"two walls are named {wall.name!r}")
        self.walls[wall.name] = wall.translated((0.0, 0.0))
        if rebuild:
            self.rebuild()

    def remove(self, name: str) -> None:
        if name not in self.walls:
            raise ValueError(f"no wall named {name!r}; walls: {sorted(self.walls)}")
        del self.walls[name]
        self.rebuild()

    def rebuild(self) -> None:
        default_volume = self.dp * self.dp / self.beta
        xs, vs, ms = [np.empty((0, 2))], [np.empty((0, 2))], [np.empty(0)]
        normals, depths = [np.empty((0, 2))], [np.empty(0)]
        for wall in self.walls.values():
            m = len(wall.positions)
            volume = wall.particle_volume if wall.particle_volume is not None else default_volume
            xs.append(wall.positions)
            vs.append(np.tile(np.asarray(wall.velocity, dtype=float), (m, 1)))
            ms.append(np.full(m, self.rho0 * volume))
            if wall.no_slip_surface is None:
                normals.append(np.zeros((m, 2)))
                depths.append(np.zeros(m))
            else:
                point, normal = (np.asarray(a) for a in wall.no_slip_surface)
                normals.append(np.tile(normal, (m, 1)))
                depths.append(np.maximum(-(wall.positions - point) @ normal, 0.0))
        self.x = np.ascontiguousarray(np.concatenate(xs))
        self.v = np.ascontiguousarray(np.concatenate(vs))
        self.mass = np.concatenate(ms)
        self.normal = np.ascontiguousarray(np.concatenate(normals))
        self.depth = np.concatenate(depths)
        self.volume = self.mass / self.rho0
        self.moving = any(w.velocity != (0.0, 0.0) for w in self.walls.values())
        self.sorted_for = None      # grid the sorted copy was made for

    @property
    def n(self) -> int:
        return self.x.shape[0]

    def advance(self, dt: float) -> None:
        """Move every wall rigidly with its velocity."""
        if not self.moving:
            return
        for wall in self.walls.values():
            if wall.velocity != (0.0, 0.0):
                wall.positions = wall.positions + dt * np.asarray(wall.velocity)
        self.rebuild()
