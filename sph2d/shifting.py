"""Particle shifting: a departure from the paper, off by default (``SPHParameters.shifting``).

A Lagrangian SPH run carries its particles along the flow; shear and stagnation points
pull them into lines and clumps, and the sums of every equation get noisier on that
disorder. Shifting moves each particle a little, after every step, from where its
neighbours crowd to where they thin out. Fick's law gives the direction (Lind, Xu,
Stansby & Rogers 2012, J. Comput. Phys. 231, 1499), Skillen, Lind, Stansby & Rogers
(2013, Comput. Methods Appl. Mech. Engrg. 265, 163) the size::

    grad C_i = sum_j V_j (1 + R (W_ij / W(dp))^4) grad_i W_ij      (fluid and wall particles)
    delta r_i = -A h |v_i| dt grad C_i

V_j = m_j / rho_j (a wall particle's own volume). C is the particle concentration, and
its gradient is zero on a perfect lattice. The factor ``1 + R (W_ij / W(dp))^4`` (Lind
et al.'s, R = 0.2) pushes apart pairs closer than dp more strongly, against the pairing
of the tensile instability. ``A`` is the dimensionless coefficient (Skillen et al.: 1 to
6; 2 is usual). The shift is a diffusion of the particle positions at the rate
A h |v|: proportional to the distance a particle travels in the step, so zero in fluid at
rest and the same in simulated time whatever dt.

**Free surfaces and walls: not shifted.** Near a free surface grad C points into the
fluid; shifting down it would carry the surface particles out of the fluid and press the
rows below against them. Lind et al. keep the shift along the surface there (the normal
component removed). That was measured here and not kept: on ritter (a thinning dam break,
dp = 10 mm, delta-SPH, A = 2) the body error of the depth rose from 5.55 % without
shifting to 8.8 % with the particles at the surface (smallest eigenvalue of M_i below
0.75), their fluid neighbours and the fluid next to the walls shifted along the surface
only, and to 10.3 % with the surface particles alone so treated: along the surface, grad C
is the slope of the depth, and shifting down it diffuses the depth at the rate A h |v|.
So surface particles and their neighbours are not shifted. A surface particle is one whose
moment matrix M_i (:func:`sph2d.equations.gradient_moment`, walls included) has its
smallest eigenvalue below :data:`SURFACE_EIGENVALUE` (part of its support is empty); its
neighbours are the fluid particles within its support (:func:`near_surface`), about two
rows beneath a flat surface. Next to the paper's walls
(``wall_model = "repulsive"``: one line at dp/beta, the fluid 1.5-1.7 dp away) the line
counts as a sparse row, which the shift would fill by pushing the fluid onto the wall:
fluid particles with a wall particle in their support are not shifted either, and the
wall force of eq. (18) alone sets their distance. Dummy walls (several rows at dp) fill
the support like fluid, and shifting keeps the fluid at the lattice spacing from them.

**What it conserves.** Masses and velocities are untouched: total mass is exact and
linear momentum sum m v is unchanged to the bit. The velocities are not re-interpolated
to the shifted positions (the ALE correction delta r . grad v, which Lind et al. add, is
left out: it would break the exact momentum balance); what that leaves is of the size
delta r . grad v, and delta r is a fraction of the step's travel |v| dt (rms 0.18, at most
0.36 of it on a lattice jittered by 0.05 dp, as in tests/sph2d/test_shifting.py). Angular
momentum sum m x x v changes by sum m delta r x v: not conserved.
"""
from __future__ import annotations

import math

import numba
from numba import prange

from .equations import moment_eigenvalue_circle
from .kernels import kernel_value
from .threads import pair_kernel, twin_kernel

__all__ = ["concentration_gradient", "wall_concentration_gradient", "smallest_eigenvalues", "near_surface",
           "shift_displacements",
           "SURFACE_EIGENVALUE", "TENSILE_FACTOR", "TENSILE_POWER"]

SURFACE_EIGENVALUE = 0.75
"""Smallest eigenvalue of M_i below which a particle is a surface particle (part of its
support empty); dimensionless. Measured on a layer 8 particles deep at h = 1.3 dp, both
kernels, jitter up to 0.2 dp: 0.37-0.56 in the surface rows, 0.71-0.97 in the row beneath
(0.90-0.91 on the perfect lattice), 0.76-1.01 further in (0.974 Wendland C2, 1.011 cubic
spline on the perfect lattice). A threshold near 0.9 would also catch the most disordered
interior particles, the ones shifting is for."""

TENSILE_FACTOR = 0.2
"""R of the tensile factor 1 + R (W_ij / W(dp))^4 (Lind et al. 2012)."""

TENSILE_POWER = 4


@numba.njit(cache=True, inline="always")
def _weighted_gradient(k, rx, ry, f, h, code, w_dp):
    """(1 + R (W_ij / W(dp))^4) grad_i W_ij of pair k."""
    r = math.sqrt(rx[k] * rx[k] + ry[k] * ry[k])
    ratio = kernel_value(r, h, code) / w_dp
    weight = 1.0 + TENSILE_FACTOR * ratio ** TENSILE_POWER
    return weight * f[k] * rx[k], weight * f[k] * ry[k]


@numba.njit(cache=True)
def _concentration_scatter(count, first, second, rx, ry, f, rho, mass, h, code, w_dp, gradient):
    gradient[:, :] = 0.0
    for k in range(count):
        i = first[k]
        j = second[k]
        gx, gy = _weighted_gradient(k, rx, ry, f, h, code, w_dp)
        vol_j = mass[j] / rho[j]
        vol_i = mass[i] / rho[i]
        # grad_j W_ji = -grad_i W_ij
        gradient[i, 0] += vol_j * gx
        gradient[i, 1] += vol_j * gy
        gradient[j, 0] -= vol_i * gx
        gradient[j, 1] -= vol_i * gy


@numba.njit(cache=True, parallel=True)
def _concentration_gather(row_offsets, row_pair, first, second, rx, ry, f, rho, mass, h, code, w_dp, gradient):
    for p in prange(gradient.shape[0]):
        gx_sum = 0.0
        gy_sum = 0.0
        for e in range(row_offsets[p], row_offsets[p + 1]):
            k = row_pair[e]
            i = first[k]
            j = second[k]
            gx, gy = _weighted_gradient(k, rx, ry, f, h, code, w_dp)
            if p == i:
                volume = mass[j] / rho[j]
                gx_sum += volume * gx
                gy_sum += volume * gy
            else:
                volume = mass[i] / rho[i]
                gx_sum -= volume * gx
                gy_sum -= volume * gy
        gradient[p, 0] = gx_sum
        gradient[p, 1] = gy_sum


concentration_gradient = pair_kernel(_concentration_scatter, _concentration_gather, """Lind et al.'s
weighted concentration gradient over fluid-fluid pairs (zeroed first),
``concentration_gradient(pairs, rho, mass, h, code, w_dp, gradient)``: ``gradient[i] = sum_j
V_j (1 + R (W_ij / W(dp))^4) grad_i W_ij`` [1/m], with ``w_dp`` = W(dp, h) of the kernel
``code``. Walls add theirs with :func:`wall_concentration_gradient`.""")


@twin_kernel
def wall_concentration_gradient(offsets, first, wall, rx, ry, f, wall_volume, h, code, w_dp, gradient):
    """``gradient[i] += sum_w V_w (1 + R (W_iw / W(dp))^4) grad_i W_iw`` over each fluid
    particle's wall pairs (``offsets`` by fluid particle, as the wall pair list)."""
    for i in prange(offsets.shape[0] - 1):
        for k in range(offsets[i], offsets[i + 1]):
            gx, gy = _weighted_gradient(k, rx, ry, f, h, code, w_dp)
            volume = wall_volume[wall[k]]
            gradient[i, 0] += volume * gx
            gradient[i, 1] += volume * gy


@twin_kernel
def smallest_eigenvalues(moment, out):
    """``out[i]`` = the smallest eigenvalue of the symmetric 2 x 2 ``moment[i]`` (xx, xy, yy)."""
    for i in prange(moment.shape[0]):
        mean, radius = moment_eigenvalue_circle(moment[i, 0], moment[i, 1], moment[i, 2])
        out[i] = mean - radius


@numba.njit(cache=True)
def _near_surface_scatter(count, first, second, rx, ry, f, smallest, near):
    near[:] = False
    for k in range(count):
        i = first[k]
        j = second[k]
        if smallest[j] < SURFACE_EIGENVALUE:
            near[i] = True
        if smallest[i] < SURFACE_EIGENVALUE:
            near[j] = True


@numba.njit(cache=True, parallel=True)
def _near_surface_gather(row_offsets, row_pair, first, second, rx, ry, f, smallest, near):
    for p in prange(near.shape[0]):
        found = False
        for e in range(row_offsets[p], row_offsets[p + 1]):
            k = row_pair[e]
            other = second[k] if first[k] == p else first[k]
            if smallest[other] < SURFACE_EIGENVALUE:
                found = True
        near[p] = found


near_surface = pair_kernel(_near_surface_scatter, _near_surface_gather, """``near[i]`` = whether a fluid
neighbour of i is a surface particle (``smallest[j]``, the smallest eigenvalue of its M_j,
below :data:`SURFACE_EIGENVALUE`), ``near_surface(pairs, smallest, near)``.""")


@twin_kernel
def shift_displacements(gradient, shifted, v, coefficient, dt, displacement):
    """``displacement[i] = -coefficient |v_i| dt grad C_i`` (coefficient = A h, m) where
    ``shifted[i]``, else 0."""
    for i in prange(gradient.shape[0]):
        if shifted[i]:
            step = -coefficient * math.sqrt(v[i, 0] * v[i, 0] + v[i, 1] * v[i, 1]) * dt
            displacement[i, 0] = step * gradient[i, 0]
            displacement[i, 1] = step * gradient[i, 1]
        else:
            displacement[i, 0] = 0.0
            displacement[i, 1] = 0.0
