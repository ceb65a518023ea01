"""Implicit viscosity: the stiff viscous part of the momentum equation, backward in time.

Why. With B = 10 s a Herschel-Bulkley plug has eta = B tau_c = 190 Pa s, and eq. (19)'s
viscous limit 0.1 rho h^2 / eta is ~30x below the acoustic limit h / c (laigle-a at
dp = 3 mm: 1.1e-5 s against 3.3e-4 s). Integrating the viscous term backward in time
removes that limit; pressure, gravity and the boundary force (eq. 18) stay explicit and
keep the acoustic and boundary limits of eq. (19).

What is implicit (``SPHParameters.viscous_integration = "implicit"``). Every viscous term
of this code that is a *pairwise* exchange of relative velocity,

    a_i += m_j T_ij (v_i - v_j),     a_j -= m_i T_ij (v_i - v_j),      T_ij = T_ji <= 0,

(a symmetric, negative semi-definite 2x2 tensor per pair) is treated implicitly, with the
viscosity frozen at the step's mid-point strain rate (a Picard linearisation), then once
more with eta re-evaluated from the new velocities (``viscous_corrector``, default 1; for
theta < 1 at theta v_{n+1} + (1 - theta) v_n):

* eq. (12): the Cleary/Monaghan term with the harmonic mean (13),
  T_ij = 16 F_ij / (rho_i rho_j (1/eta_i + 1/eta_j) (r^2 + 0.01 h^2)) r_ij r_ij^T;
* eq. (14): Morris et al. (1997)'s compact part of div(eta grad v),
  T_ij = (eta_i + eta_j) / (rho_i rho_j) (r_ij . t_ij) / r^2 I, t_ij the (corrected)
  kernel gradient of :func:`sph2d.equations.momentum_eq14`;
* walls (infinitely heavy, with their prescribed velocity: bed, Morris no-slip rows,
  the moving gate): the same two forms with partner mass m_w, eta_iw as in
  :func:`sph2d.boundaries.wall_forces` and the Morris no-slip factor, so
  a_i += m_w beta_iw T_iw (v_i - v_w).

The rest of eq. (14)'s deviatoric stress divergence stays explicit: with the Morris
split at weight c (``morris_fraction``) the explicit force carries the two-pass sum of
div(eta (grad v)^T) - (2/3) grad(eta div v), minus c times the two-pass div(eta grad v),
and (c - 1) times the compact term (zero at the default c = 1). For a shear flow that
remainder vanishes; for a compression mode with uniform eta it is (1/3) eta grad div v,
a third of the implicit term's eta grad div v, so the semi-implicit update multiplies
that mode by (1 - X/3) / (1 + X), X = dt eta k^2 / rho, which is below 1 in magnitude
for every dt (tests/sph2d/test_implicit_viscosity.py runs a plug at eta = B tau_c and a
yield surface at the acoustic dt).

The step (inside :meth:`sph2d.Simulation._advance`): v* = v_n + dt a_explicit, then

    v_{n+1} = v* + dt L v_{n+1} + dt s        (backward Euler, L the pair operator above,
                                               s = -sum_w m_w beta T_iw v_w the walls)

solved by one of two routes (``implicit_solver``):

1. ``"cg"``: backward Euler on the whole operator (Weiler, Koschier, Brand & Bender
   2018): (I - dt L) is self-adjoint and positive definite in the mass inner product
   <u, v>_M = sum_i m_i u_i . v_i (since m_i m_j T_ij is symmetric and T <= 0), so
   matrix-free conjugate gradients with a 2x2 block-Jacobi preconditioner converge;
   warm-started from v_n + dt a_n (the last step's acceleration); the pair tensors are
   built once per step and reused by every product. Products are gathers per particle
   over the pair list's particle rows (:func:`sph2d.neighbours.particle_rows`), so no two
   writes collide and the sums have a fixed order.
2. ``"pairwise"``: operator splitting (Litvinov, Ellero, Hu & Adams 2010; the pairwise
   damping of SPHinXsys): each pair's two-body backward-Euler exchange
   (I - tau (m_i + m_j) T) u' = u, u = v_i - v_j, solved exactly, applied pair after pair
   in a forward sweep with tau = dt/2 and a backward sweep with tau = dt/2. Each exchange
   conserves m_i v_i + m_j v_j exactly and never raises the kinetic energy, for any dt.
   The half steps matter: two sweeps of dt each would double the viscosity (a factor-2
   mismatch users of one implementation reported). The sweep order is fixed (cells in
   index order, each cell's pairs in pair-list order); the sweep is serial.

Both routes conserve linear momentum of the fluid exactly in exact arithmetic (CG to
its tolerance, the splitting to round-off) when no wall is involved.
"""
from __future__ import annotations

import math

import numba
import numpy as np
from numba import prange

from .boundaries import no_slip_factor
from .state import IMPLICIT_SOLVERS, VISCOUS_INTEGRATIONS
from .threads import BLOCK, twin_kernel

__all__ = ["VISCOUS_INTEGRATIONS", "IMPLICIT_SOLVERS", "fluid_viscous_tensors", "wall_viscous_tensors",
           "row_coefficients", "wall_rows", "viscous_operator", "conjugate_gradient", "pairwise_sweeps"]

MORRIS_FORM = 14
CLEARY_FORM = 12


# ---------------------------------------------------------------------------- tensors
@twin_kernel
def fluid_viscous_tensors(count, first, second, rx, ry, f, rho, mass, eta, inverse, h, form, tensor):
    """Pair tensors T_ij (xx, xy, yy) of the implicit viscous operator, see the module
    docstring: ``form`` 14 the Morris compact term of eq. (14) (``inverse`` (N, 3) the
    floored M^-1 of the stress correction, or 0 rows), 12 the Cleary term of eq. (12)."""
    corrected = inverse.shape[0] > 0
    eps2 = 0.01 * h * h
    for k in prange(count):
        i = first[k]
        j = second[k]
        r2 = rx[k] * rx[k] + ry[k] * ry[k]
        if form == MORRIS_FORM:
            gx = f[k] * rx[k]
            gy = f[k] * ry[k]
            if corrected:
                cxx = 0.5 * (inverse[i, 0] + inverse[j, 0])
                cxy = 0.5 * (inverse[i, 1] + inverse[j, 1])
                cyy = 0.5 * (inverse[i, 2] + inverse[j, 2])
                gx, gy = cxx * gx + cxy * gy, cxy * gx + cyy * gy
            radial = (rx[k] * gx + ry[k] * gy) / r2 if r2 > 0.0 else 0.0
            c = (eta[i] + eta[j]) / (rho[i] * rho[j]) * radial
            tensor[k, 0] = c
            tensor[k, 1] = 0.0
            tensor[k, 2] = c
        else:
            inv_sum = 0.0
            if eta[i] > 0.0 and eta[j] > 0.0:
                inv_sum = 1.0 / eta[i] + 1.0 / eta[j]
            c = 16.0 * f[k] / (rho[i] * rho[j] * inv_sum * (r2 + eps2)) if inv_sum > 0.0 else 0.0
            tensor[k, 0] = c * rx[k] * rx[k]
            tensor[k, 1] = c * rx[k] * ry[k]
            tensor[k, 2] = c * ry[k] * ry[k]


@twin_kernel
def wall_viscous_tensors(count, first, wall, rx, ry, f, rho, eta, inverse, wall_eta, wall_mass,
                         wall_normal, wall_depth, rho0, h, stress_form, tensor):
    """Wall-pair tensors m_w beta_iw T_iw (xx, xy, yy), partner mass and Morris no-slip
    factor included: a_i += tensor (v_i - v_w). ``stress_form`` (eq. 14's walls): the
    Morris compact term with eta_i + eta_w and the fluid particle's corrected gradient
    (as :func:`sph2d.boundaries.wall_forces`); otherwise eq. (12)'s Cleary wall term
    with eta_iw = eta_i."""
    corrected = inverse.shape[0] > 0
    eps2 = 0.01 * h * h
    for k in prange(count):
        i = first[k]
        w = wall[k]
        r2 = rx[k] * rx[k] + ry[k] * ry[k]
        factor = no_slip_factor(rx[k], ry[k], wall_normal[w, 0], wall_normal[w, 1], wall_depth[w])
        if stress_form:
            gx = f[k] * rx[k]
            gy = f[k] * ry[k]
            if corrected:
                gx, gy = inverse[i, 0] * gx + inverse[i, 1] * gy, inverse[i, 1] * gx + inverse[i, 2] * gy
            radial = (rx[k] * gx + ry[k] * gy) / r2 if r2 > 0.0 else 0.0
            c = wall_mass[w] * (eta[i] + wall_eta[w]) / (rho[i] * rho0) * radial * factor
            tensor[k, 0] = c
            tensor[k, 1] = 0.0
            tensor[k, 2] = c
        else:
            c = wall_mass[w] * 8.0 * eta[i] * f[k] * factor / (rho[i] * rho0 * (r2 + eps2))
            tensor[k, 0] = c * rx[k] * rx[k]
            tensor[k, 1] = c * rx[k] * ry[k]
            tensor[k, 2] = c * ry[k] * ry[k]


# ---------------------------------------------------------------------------- neighbour rows
@twin_kernel
def wall_rows(offsets, wall_tensor, wall_v):
    """Per fluid particle, the wall part of the operator from its wall pairs
    (``offsets``: particle i's are ``offsets[i]:offsets[i + 1]``): ``diagonal`` (n, 3) =
    sum_w tensor_iw and ``source`` (n, 2) = -sum_w tensor_iw v_w, so that the walls add
    diagonal v_i + source to a_i (``wall_v``: each pair's wall velocity)."""
    n = offsets.shape[0] - 1
    diagonal = np.zeros((n, 3))
    source = np.zeros((n, 2))
    for i in prange(n):
        for k in range(offsets[i], offsets[i + 1]):
            txx = wall_tensor[k, 0]
            txy = wall_tensor[k, 1]
            tyy = wall_tensor[k, 2]
            w_vx = wall_v[k, 0]
            w_vy = wall_v[k, 1]
            diagonal[i, 0] += txx
            diagonal[i, 1] += txy
            diagonal[i, 2] += tyy
            source[i, 0] -= txx * w_vx + txy * w_vy
            source[i, 1] -= txy * w_vx + tyy * w_vy
    return diagonal, source


@twin_kernel
def row_coefficients(offsets, partner, pair, tensor, mass, isotropic):
    """Each row entry's m_j T_ij in row order: (entries, 1) when every tensor is a multiple
    of I (``isotropic``: the Morris form), (entries, 3) as (xx, xy, yy) otherwise. Contiguous
    per row, so that a product reads each row's coefficients in one stream."""
    entries = partner.shape[0]
    width = 1 if isotropic else 3
    coef = np.empty((entries, width))
    for e in prange(entries):
        k = pair[e]
        mj = mass[partner[e]]
        if isotropic:
            coef[e, 0] = mj * tensor[k, 0]
        else:
            coef[e, 0] = mj * tensor[k, 0]
            coef[e, 1] = mj * tensor[k, 1]
            coef[e, 2] = mj * tensor[k, 2]
    return coef


# ---------------------------------------------------------------------------- the operator
@numba.njit(cache=True, inline="always")
def _row_product(i, offsets, partner, coef, diagonal, x):
    """(L x)_i = sum_j m_j T_ij (x_i - x_j) + D_i x_i, summed in row order."""
    xi0 = x[i, 0]
    xi1 = x[i, 1]
    ax = diagonal[i, 0] * xi0 + diagonal[i, 1] * xi1
    ay = diagonal[i, 1] * xi0 + diagonal[i, 2] * xi1
    if coef.shape[1] == 1:
        for e in range(offsets[i], offsets[i + 1]):
            j = partner[e]
            c = coef[e, 0]
            ax += c * (xi0 - x[j, 0])
            ay += c * (xi1 - x[j, 1])
    else:
        for e in range(offsets[i], offsets[i + 1]):
            j = partner[e]
            ux = xi0 - x[j, 0]
            uy = xi1 - x[j, 1]
            ax += coef[e, 0] * ux + coef[e, 1] * uy
            ay += coef[e, 1] * ux + coef[e, 2] * uy
    return ax, ay


@twin_kernel
def viscous_operator(offsets, partner, coef, diagonal, x, out):
    """out = L x, the implicit viscous acceleration of the velocity field x (walls at
    rest; their velocity enters through ``source``)."""
    for i in prange(x.shape[0]):
        ax, ay = _row_product(i, offsets, partner, coef, diagonal, x)
        out[i, 0] = ax
        out[i, 1] = ay


@numba.njit(cache=True, inline="always")
def _dot(mass, a, b):
    """<a, b>_M = sum_i m_i a_i . b_i in a fixed order: blocks of BLOCK summed in order,
    then the block sums in order (sph2d.threads)."""
    n = a.shape[0]
    n_blocks = (n + BLOCK - 1) // BLOCK
    partial = np.empty(n_blocks)
    for block in prange(n_blocks):
        total = 0.0
        for i in range(block * BLOCK, min(n, (block + 1) * BLOCK)):
            total += mass[i] * (a[i, 0] * b[i, 0] + a[i, 1] * b[i, 1])
        partial[block] = total
    total = 0.0
    for block in range(n_blocks):
        total += partial[block]
    return total


@numba.njit(cache=True, inline="always")
def _block_jacobi(offsets, coef, diagonal, dt):
    """The inverse of each particle's 2x2 diagonal block of (I - dt L), as (xx, xy, yy)."""
    n = diagonal.shape[0]
    block = np.empty((n, 3))
    for i in prange(n):
        dxx = diagonal[i, 0]
        dxy = diagonal[i, 1]
        dyy = diagonal[i, 2]
        if coef.shape[1] == 1:
            for e in range(offsets[i], offsets[i + 1]):
                dxx += coef[e, 0]
                dyy += coef[e, 0]
        else:
            for e in range(offsets[i], offsets[i + 1]):
                dxx += coef[e, 0]
                dxy += coef[e, 1]
                dyy += coef[e, 2]
        a = 1.0 - dt * dxx
        b = -dt * dxy
        c = 1.0 - dt * dyy
        det = a * c - b * b
        block[i, 0] = c / det
        block[i, 1] = -b / det
        block[i, 2] = a / det
    return block


@numba.njit(cache=True, inline="always")
def _residual(offsets, partner, coef, diagonal, rhs, dt, x, residual):
    """residual = rhs - (I - dt L) x."""
    for i in prange(x.shape[0]):
        ax, ay = _row_product(i, offsets, partner, coef, diagonal, x)
        residual[i, 0] = rhs[i, 0] - (x[i, 0] - dt * ax)
        residual[i, 1] = rhs[i, 1] - (x[i, 1] - dt * ay)


@numba.njit(cache=True, inline="always")
def _remove_residual_momentum(offsets, partner, coef, mass, diagonal, rhs, dt, x, residual):
    """x += the mass-weighted mean of the true residual rhs - (I - dt L) x (see
    :func:`conjugate_gradient`); ``residual`` is work space."""
    n = x.shape[0]
    _residual(offsets, partner, coef, diagonal, rhs, dt, x, residual)
    n_blocks = (n + BLOCK - 1) // BLOCK
    partial = np.empty((n_blocks, 3))
    for b in prange(n_blocks):
        block_mass = 0.0
        block_x = 0.0
        block_y = 0.0
        for i in range(b * BLOCK, min(n, (b + 1) * BLOCK)):
            block_mass += mass[i]
            block_x += mass[i] * residual[i, 0]
            block_y += mass[i] * residual[i, 1]
        partial[b, 0] = block_mass
        partial[b, 1] = block_x
        partial[b, 2] = block_y
    total_mass = 0.0
    mean_x = 0.0
    mean_y = 0.0
    for b in range(n_blocks):
        total_mass += partial[b, 0]
        mean_x += partial[b, 1]
        mean_y += partial[b, 2]
    mean_x /= total_mass
    mean_y /= total_mass
    for i in prange(n):
        x[i, 0] += mean_x
        x[i, 1] += mean_y


@twin_kernel
def conjugate_gradient(offsets, partner, coef, mass, diagonal, rhs, dt, tolerance, max_iterations, x):
    """Solve (I - dt L) x = rhs by preconditioned conjugate gradients in the mass inner
    product; ``x`` holds the initial guess and receives the solution.

    Preconditioner: the inverse of each particle's 2x2 block of (I - dt L). Stops when
    ||r||_M <= tolerance ||rhs||_M (or the right-hand side is zero). Then the mass-weighted
    mean of the true residual is added to x: without walls a uniform velocity is an exact
    eigenvector of (I - dt L) (eigenvalue 1), so this removes the residual's momentum and
    sum_i m_i x_i = sum_i m_i rhs_i holds to round-off, not just to the tolerance.
    Returns (iterations, relative residual); iterations = -1 when ``max_iterations`` was
    reached.
    """
    n = x.shape[0]
    block = _block_jacobi(offsets, coef, diagonal, dt)
    rhs_norm = math.sqrt(_dot(mass, rhs, rhs))
    if rhs_norm == 0.0:
        rhs_norm = 1.0
    residual = np.empty((n, 2))
    _residual(offsets, partner, coef, diagonal, rhs, dt, x, residual)
    r_norm = math.sqrt(_dot(mass, residual, residual))
    if r_norm <= tolerance * rhs_norm:
        _remove_residual_momentum(offsets, partner, coef, mass, diagonal, rhs, dt, x, residual)
        return 0, r_norm / rhs_norm
    z = np.empty((n, 2))
    direction = np.empty((n, 2))
    for i in prange(n):
        z[i, 0] = block[i, 0] * residual[i, 0] + block[i, 1] * residual[i, 1]
        z[i, 1] = block[i, 1] * residual[i, 0] + block[i, 2] * residual[i, 1]
        direction[i, 0] = z[i, 0]
        direction[i, 1] = z[i, 1]
    product = np.empty((n, 2))
    rz = _dot(mass, residual, z)
    for iteration in range(1, max_iterations + 1):
        for i in prange(n):
            ax, ay = _row_product(i, offsets, partner, coef, diagonal, direction)
            product[i, 0] = direction[i, 0] - dt * ax
            product[i, 1] = direction[i, 1] - dt * ay
        curvature = _dot(mass, direction, product)
        if not curvature > 0.0:
            return -1, r_norm / rhs_norm
        alpha = rz / curvature
        for i in prange(n):
            x[i, 0] += alpha * direction[i, 0]
            x[i, 1] += alpha * direction[i, 1]
            residual[i, 0] -= alpha * product[i, 0]
            residual[i, 1] -= alpha * product[i, 1]
        r_norm = math.sqrt(_dot(mass, residual, residual))
        if r_norm <= tolerance * rhs_norm:
            _remove_residual_momentum(offsets, partner, coef, mass, diagonal, rhs, dt, x, residual)
            return iteration, r_norm / rhs_norm
        for i in prange(n):
            z[i, 0] = block[i, 0] * residual[i, 0] + block[i, 1] * residual[i, 1]
            z[i, 1] = block[i, 1] * residual[i, 0] + block[i, 2] * residual[i, 1]
        rz_new = _dot(mass, residual, z)
        beta = rz_new / rz
        rz = rz_new
        for i in prange(n):
            direction[i, 0] = z[i, 0] + beta * direction[i, 0]
            direction[i, 1] = z[i, 1] + beta * direction[i, 1]
    return -1, r_norm / rhs_norm


# ---------------------------------------------------------------------------- splitting
@numba.njit(cache=True, inline="always")
def _exchange(v, i, j, mi, mj, txx, txy, tyy, tau):
    """Backward Euler for the two-body exchange over tau: (I - tau (m_i + m_j) T) u' = u."""
    s = tau * (mi + mj)
    a = 1.0 - s * txx
    b = -s * txy
    c = 1.0 - s * tyy
    det = a * c - b * b
    ux = v[i, 0] - v[j, 0]
    uy = v[i, 1] - v[j, 1]
    dux = (c * ux - b * uy) / det - ux
    duy = (a * uy - b * ux) / det - uy
    wi = mj / (mi + mj)
    wj = mi / (mi + mj)
    v[i, 0] += wi * dux
    v[i, 1] += wi * duy
    v[j, 0] -= wj * dux
    v[j, 1] -= wj * duy


@numba.njit(cache=True, inline="always")
def _wall_exchange(v, i, txx, txy, tyy, wvx, wvy, tau):
    """The same with an infinitely heavy wall particle of velocity (wvx, wvy); the
    tensor already carries the wall mass: (I - tau T_w) u' = u, v_i = v_w + u'."""
    a = 1.0 - tau * txx
    b = -tau * txy
    c = 1.0 - tau * tyy
    det = a * c - b * b
    ux = v[i, 0] - wvx
    uy = v[i, 1] - wvy
    v[i, 0] = wvx + (c * ux - b * uy) / det
    v[i, 1] = wvy + (a * uy - b * ux) / det


@numba.njit(cache=True, inline="always")
def _sweep_cell(c, forward, cell_start, pair_offsets, first, second, tensor, mass,
                wall_offsets, wall_first, wall_tensor, wall_v, v, tau):
    """One cell's exchanges: its fluid pairs, then the wall pairs of its particles
    (reversed order when not ``forward``)."""
    p0 = pair_offsets[c]
    p1 = pair_offsets[c + 1]
    w0 = wall_offsets[cell_start[c]]
    w1 = wall_offsets[cell_start[c + 1]]
    if forward:
        for k in range(p0, p1):
            i = first[k]
            j = second[k]
            _exchange(v, i, j, mass[i], mass[j], tensor[k, 0], tensor[k, 1], tensor[k, 2], tau)
        for k in range(w0, w1):
            _wall_exchange(v, wall_first[k], wall_tensor[k, 0], wall_tensor[k, 1], wall_tensor[k, 2],
                           wall_v[k, 0], wall_v[k, 1], tau)
    else:
        for k in range(w1 - 1, w0 - 1, -1):
            _wall_exchange(v, wall_first[k], wall_tensor[k, 0], wall_tensor[k, 1], wall_tensor[k, 2],
                           wall_v[k, 0], wall_v[k, 1], tau)
        for k in range(p1 - 1, p0 - 1, -1):
            i = first[k]
            j = second[k]
            _exchange(v, i, j, mass[i], mass[j], tensor[k, 0], tensor[k, 1], tensor[k, 2], tau)


@numba.njit(cache=True)
def pairwise_sweeps(n_cells, cell_start, pair_offsets, first, second, tensor, mass,
                    wall_offsets, wall_first, wall_tensor, wall_v, dt, v):
    """Litvinov et al. (2010) splitting in place on ``v``: a forward sweep over the cells in
    index order with tau = dt/2, then the exact reverse sweep with tau = dt/2. A sweep is a
    chain of exchanges, each on the last one's result, so it runs serially (on any number
    of threads: the same bits; the conjugate-gradient route is the threaded one)."""
    tau = 0.5 * dt
    for c in range(n_cells):
        _sweep_cell(c, True, cell_start, pair_offsets, first, second, tensor, mass,
                    wall_offsets, wall_first, wall_tensor, wall_v, v, tau)
    for c in range(n_cells - 1, -1, -1):
        _sweep_cell(c, False, cell_start, pair_offsets, first, second, tensor, mass,
                    wall_offsets, wall_first, wall_tensor, wall_v, v, tau)
