"""Face values from cell averages: first order, MUSCL, and hydrostatic reconstruction.

MUSCL (van Leer 1979), as in Audusse et al. (2004, section 3): in each cell the depth h,
the free-surface potential eta = h + b and the velocity u are reconstructed linearly
with limited slopes; the bed at the faces follows as b = eta - h. Limiting h keeps the
face depths inside the range of the neighbouring averages, so they stay >= 0. Limiting
eta (not b) makes a lake at rest reconstruct a flat eta, the first half of well-balancing.

Limiters, of the one-sided differences a = w_i - w_{i-1} and b = w_{i+1} - w_i:

* ``minmod``: minmod(a, b), the most diffusive TVD limiter;
* ``mc``: monotonised central, minmod(2a, 2b, (a + b)/2) (van Leer 1977).

Hydrostatic reconstruction (Audusse, Bouchut, Bristeau, Klein & Perthame 2004, eq. 2.8):
at a face with left/right states (h_l, b_l), (h_r, b_r)::

    b* = max(b_l, b_r),   h*_l = max(0, h_l + b_l - b*),   h*_r = max(0, h_r + b_r - b*)

The Riemann solver sees (h*_l, u_l), (h*_r, u_r); the cells get the pressure correction
g (h^2 - h*^2)/2 (see :mod:`sw1d.solver`). A lake at rest has h*_l = h*_r at every face,
wet or dry, which is the second half of well-balancing; h* >= 0 always (positivity).
"""
from __future__ import annotations

import numba

LIMITERS = {"minmod": 0, "mc": 1}


@numba.njit(cache=True, inline="always")
def minmod(a, b):
    """The smaller of a and b in magnitude if they share a sign, else 0."""
    if a * b <= 0.0:
        return 0.0
    return a if abs(a) < abs(b) else b


@numba.njit(cache=True, inline="always")
def monotonised_central(a, b):
    """MC limiter: minmod(2a, 2b, (a + b)/2)."""
    if a * b <= 0.0:
        return 0.0
    centred = 0.5 * (a + b)
    bound = 2.0 * min(abs(a), abs(b))
    magnitude = min(abs(centred), bound)
    return magnitude if a > 0.0 else -magnitude


@numba.njit(cache=True, inline="always")
def limited_slope(limiter_code, backward_difference, forward_difference):
    """Limited cell increment (slope times dx) for the :data:`LIMITERS` code."""
    if limiter_code == 0:
        return minmod(backward_difference, forward_difference)
    return monotonised_central(backward_difference, forward_difference)


@numba.njit(cache=True)
def reconstruct_cells(depth, velocity, bed, second_order, limiter_code,
                      depth_west, depth_east, velocity_west, velocity_east, bed_west, bed_east):
    """Fill the west/east face values of cells 1 .. len-2 of the ghost-padded arrays.

    First order: face values are the cell values. MUSCL: limited linear profiles of
    h, eta = h + b and u (module docstring). Cells 0 and len-1 are ghosts whose own
    face values are not needed.
    """
    n = depth.shape[0]
    for i in range(1, n - 1):
        h = depth[i]
        u = velocity[i]
        eta = h + bed[i]
        half_dh = 0.0
        half_du = 0.0
        half_deta = 0.0
        if second_order:
            half_dh = 0.5 * limited_slope(limiter_code, h - depth[i - 1], depth[i + 1] - h)
            half_deta = 0.5 * limited_slope(
                limiter_code, eta - depth[i - 1] - bed[i - 1], depth[i + 1] + bed[i + 1] - eta
            )
            half_du = 0.5 * limited_slope(limiter_code, u - velocity[i - 1], velocity[i + 1] - u)
        depth_west[i] = h - half_dh
        depth_east[i] = h + half_dh
        bed_west[i] = eta - half_deta - depth_west[i]
        bed_east[i] = eta + half_deta - depth_east[i]
        velocity_west[i] = u - half_du
        velocity_east[i] = u + half_du


@numba.njit(cache=True, inline="always")
def hydrostatic_face_depths(depth_left, bed_left, depth_right, bed_right):
    """Audusse et al. (2004) eq. (2.8): (h*_l, h*_r) at a face, both >= 0."""
    bed_star = max(bed_left, bed_right)
    return (max(0.0, depth_left + bed_left - bed_star), max(0.0, depth_right + bed_right - bed_star))
