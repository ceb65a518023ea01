"""Cell-linked list with a counting sort, and pair lists built from it.

The cell size is at least the kernel support 2 h, so every neighbour of a particle lies
in its own cell or one of the 8 around it. Each step:

1. :func:`sort_by_cell` -- counting sort of the particles by cell index (two O(N)
   passes): the permutation ``order`` and ``cell_start`` (particles of cell ``c`` are
   ``cell_start[c] : cell_start[c + 1]`` once the arrays are permuted by ``order``).
   The solver permutes the fluid arrays physically, so neighbours sit close in memory.
2. :func:`find_fluid_pairs` -- each fluid-fluid pair once (``i < j``): the own cell and
   half of the 8 neighbour cells (right, upper-left, upper, upper-right). The pair list
   stores ``r_ij = r_i - r_j`` and ``F`` with ``grad_i W_ij = F r_ij`` and is reused by
   every pass of the step (continuity and velocity gradient, then forces).
3. :func:`find_wall_pairs` -- for each fluid particle, the wall particles of the 9 cells
   around it (walls have their own sorted list).

Periodic directions wrap the cell index and take the minimum-image offset
``dx - L round(dx / L)``; nothing is copied (the period must span >= 3 cells, checked by
:class:`~sph2d.state.SPHParameters`).

Pair kernels write into preallocated arrays and return the number of pairs found; when
it exceeds the capacity the caller grows the arrays and calls again.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from .kernels import kernel_gradient_factor

__all__ = ["CellGrid", "sort_by_cell", "find_fluid_pairs", "find_wall_pairs", "PairList"]


@dataclass(frozen=True)
class CellGrid:
    """Uniform grid of cells at least one support radius wide."""

    x0: float
    y0: float
    cell_x: float
    cell_y: float
    nx: int
    ny: int
    periodic_x: bool
    periodic_y: bool
    length_x: float   # period in x [m] (0 if not periodic)
    length_y: float

    @classmethod
    def build(cls, bounds, support, periodic_x=None, periodic_y=None) -> "CellGrid":
        """Grid over ``bounds = (xmin, xmax, ymin, ymax)``; a periodic axis uses its period."""
        xmin, xmax, ymin, ymax = bounds

        def axis(lo, hi, period):
            if period is not None:
                lo, hi = period
                n = int(math.floor((hi - lo) / support))
                return lo, (hi - lo) / n, n, True, hi - lo
            n = max(1, int(math.ceil((hi - lo) / support)))
            return lo, support, n, False, 0.0

        x0, cx, nx, px, lx = axis(xmin, xmax, periodic_x)
        y0, cy, ny, py, ly = axis(ymin, ymax, periodic_y)
        return cls(x0, y0, cx, cy, nx, ny, px, py, lx, ly)

    @property
    def n_cells(self) -> int:
        return self.nx * self.ny


@numba.njit(cache=True)
def cell_coordinates(px, py, x0, y0, cell_x, cell_y, nx, ny):
    """Cell indices (ix, iy) of a point, clamped into the grid."""
    ix = int(math.floor((px - x0) / cell_x))
    iy = int(math.floor((py - y0) / cell_y))
    ix = min(max(ix, 0), nx - 1)
    iy = min(max(iy, 0), ny - 1)
    return ix, iy


@numba.njit(cache=True)
def sort_by_cell(x, x0, y0, cell_x, cell_y, nx, ny):
    """Counting sort by cell: returns ``order`` (new -> old index) and ``cell_start``."""
    n = x.shape[0]
    n_cells = nx * ny
    cell = np.empty(n, np.int64)
    cell_start = np.zeros(n_cells + 1, np.int64)
    for i in range(n):
        ix, iy = cell_coordinates(x[i, 0], x[i, 1], x0, y0, cell_x, cell_y, nx, ny)
        cell[i] = ix + nx * iy
        cell_start[cell[i] + 1] += 1
    for c in range(n_cells):
        cell_start[c + 1] += cell_start[c]
    fill = cell_start[:n_cells].copy()
    order = np.empty(n, np.int64)
    for i in range(n):
        order[fill[cell[i]]] = i
        fill[cell[i]] += 1
    return order, cell_start


@numba.njit(cache=True)
def permute_fluid(order, x, v, rho, mass, ids, acceleration, drho_dt, x_at, v_at, rho_at):
    """All per-particle arrays gathered in cell order, in one pass (new[k] = old[order[k]])."""
    n = order.shape[0]
    xo = np.empty((n, 2)); vo = np.empty((n, 2)); ao = np.empty((n, 2))
    xa = np.empty((n, 2)); va = np.empty((n, 2))
    ro = np.empty(n); mo = np.empty(n); do = np.empty(n); ra = np.empty(n)
    io = np.empty(n, ids.dtype)
    for k in range(n):
        i = order[k]
        xo[k, 0] = x[i, 0]; xo[k, 1] = x[i, 1]
        vo[k, 0] = v[i, 0]; vo[k, 1] = v[i, 1]
        ao[k, 0] = acceleration[i, 0]; ao[k, 1] = acceleration[i, 1]
        xa[k, 0] = x_at[i, 0]; xa[k, 1] = x_at[i, 1]
        va[k, 0] = v_at[i, 0]; va[k, 1] = v_at[i, 1]
        ro[k] = rho[i]; mo[k] = mass[i]; do[k] = drho_dt[i]; ra[k] = rho_at[i]
        io[k] = ids[i]
    return xo, vo, ro, mo, io, ao, do, xa, va, ra


@numba.njit(cache=True, inline="always")
def minimum_image(d, periodic, length):
    if periodic:
        return d - length * math.floor(d / length + 0.5)
    return d


@numba.njit(cache=True)
def find_fluid_pairs(x, cell_start, nx, ny, periodic_x, length_x, periodic_y, length_y,
                     h, kernel_code, support, v, rho, mass, grad_v,
                     pair_i, pair_j, pair_rx, pair_ry, pair_f):
    """Fluid-fluid pairs within the support, each once; returns how many were found.

    ``x`` must be sorted by cell (see :func:`sort_by_cell`). Writes at most
    ``len(pair_i)`` pairs; a larger return value means: grow the arrays, call again.

    While a pair is at hand, it also accumulates the difference-form velocity gradient
    into ``grad_v`` (N, 4) (zeroed here; same formula as
    :func:`sph2d.equations.velocity_gradient`, fused to save a pass over the pairs);
    pass ``grad_v`` with 0 rows to skip it.
    """
    with_gradient = grad_v.shape[0] > 0
    if with_gradient:
        grad_v[:, :] = 0.0
    capacity = pair_i.shape[0]
    support2 = support * support
    count = 0
    for cy in range(ny):
        for cx in range(nx):
            c = cx + nx * cy
            s0 = cell_start[c]
            s1 = cell_start[c + 1]
            if s0 == s1:
                continue
            for k in range(5):
                # half stencil: own cell, right, upper-left, upper, upper-right
                if k == 0:
                    ox, oy = 0, 0
                elif k == 1:
                    ox, oy = 1, 0
                else:
                    ox, oy = k - 3, 1
                ncx = cx + ox
                ncy = cy + oy
                if ncx < 0 or ncx >= nx:
                    if not periodic_x:
                        continue
                    ncx = ncx % nx
                if ncy >= ny:
                    if not periodic_y:
                        continue
                    ncy = ncy % ny
                nc = ncx + nx * ncy
                t1 = cell_start[nc + 1]
                for i in range(s0, s1):
                    t0 = i + 1 if k == 0 else cell_start[nc]
                    xi = x[i, 0]
                    yi = x[i, 1]
                    if with_gradient:
                        vxi = v[i, 0]
                        vyi = v[i, 1]
                        vol_i = mass[i] / rho[i]
                    else:
                        vxi = vyi = vol_i = 0.0
                    l0 = l1 = l2 = l3 = 0.0        # this particle's gradient, summed locally
                    for j in range(t0, t1):
                        dx = minimum_image(xi - x[j, 0], periodic_x, length_x)
                        dy = minimum_image(yi - x[j, 1], periodic_y, length_y)
                        r2 = dx * dx + dy * dy
                        if r2 < support2:
                            fk = kernel_gradient_factor(math.sqrt(r2), h, kernel_code)
                            if count < capacity:
                                pair_i[count] = i
                                pair_j[count] = j
                                pair_rx[count] = dx
                                pair_ry[count] = dy
                                pair_f[count] = fk
                            count += 1
                            if with_gradient:
                                # L_i += V_j (v_j - v_i) (x) grad_i W_ij; L_j gets V_i times the same
                                gx = fk * dx
                                gy = fk * dy
                                dvx = vxi - v[j, 0]
                                dvy = vyi - v[j, 1]
                                vol_j = mass[j] / rho[j]
                                l0 += vol_j * dvx * gx
                                l1 += vol_j * dvx * gy
                                l2 += vol_j * dvy * gx
                                l3 += vol_j * dvy * gy
                                grad_v[j, 0] -= vol_i * dvx * gx
                                grad_v[j, 1] -= vol_i * dvx * gy
                                grad_v[j, 2] -= vol_i * dvy * gx
                                grad_v[j, 3] -= vol_i * dvy * gy
                    if with_gradient:
                        grad_v[i, 0] -= l0
                        grad_v[i, 1] -= l1
                        grad_v[i, 2] -= l2
                        grad_v[i, 3] -= l3
    return count


@numba.njit(cache=True)
def find_wall_pairs(x, wall_x, wall_cell_start, x0, y0, cell_x, cell_y, nx, ny,
                    periodic_x, length_x, periodic_y, length_y, h, kernel_code, support,
                    pair_i, pair_w, pair_rx, pair_ry, pair_f):
    """Fluid-wall pairs within the support (``wall_x`` sorted by cell); returns the count."""
    capacity = pair_i.shape[0]
    support2 = support * support
    count = 0
    for i in range(x.shape[0]):
        xi = x[i, 0]
        yi = x[i, 1]
        ix, iy = cell_coordinates(xi, yi, x0, y0, cell_x, cell_y, nx, ny)
        for oy in range(-1, 2):
            ncy = iy + oy
            if ncy < 0 or ncy >= ny:
                if not periodic_y:
                    continue
                ncy = ncy % ny
            for ox in range(-1, 2):
                ncx = ix + ox
                if ncx < 0 or ncx >= nx:
                    if not periodic_x:
                        continue
                    ncx = ncx % nx
                nc = ncx + nx * ncy
                for w in range(wall_cell_start[nc], wall_cell_start[nc + 1]):
                    dx = minimum_image(xi - wall_x[w, 0], periodic_x, length_x)
                    dy = minimum_image(yi - wall_x[w, 1], periodic_y, length_y)
                    r2 = dx * dx + dy * dy
                    if r2 < support2:
                        if count < capacity:
                            pair_i[count] = i
                            pair_w[count] = w
                            pair_rx[count] = dx
                            pair_ry[count] = dy
                            pair_f[count] = kernel_gradient_factor(math.sqrt(r2), h, kernel_code)
                        count += 1
    return count


class PairList:
    """Growable pair arrays: first index, second index, r_ij (x, y), gradient factor F."""

    def __init__(self, capacity: int):
        self.allocate(max(int(capacity), 16))
        self.count = 0

    def allocate(self, capacity: int) -> None:
        self.first = np.empty(capacity, np.int64)
        self.second = np.empty(capacity, np.int64)
        self.rx = np.empty(capacity)
        self.ry = np.empty(capacity)
        self.f = np.empty(capacity)

    @property
    def capacity(self) -> int:
        return self.first.shape[0]

    def fill(self, finder, *args) -> None:
        """Call ``finder(*args, arrays...)``; grow and retry when the capacity was short."""
        count = finder(*args, self.first, self.second, self.rx, self.ry, self.f)
        if count > self.capacity:
            self.allocate(int(1.3 * count) + 16)
            count = finder(*args, self.first, self.second, self.rx, self.ry, self.f)
        self.count = count
