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
   every pass of the step (continuity and velocity gradient, then forces). Two passes:
   count the pairs of each cell, then fill each cell's slice; the pairs of a cell stay
   contiguous (``PairList.offsets``), which is what the colour-class loops of
   :mod:`sph2d.threads` run over.
3. :func:`find_wall_pairs` -- for each fluid particle, the wall particles of the 9 cells
   around it (walls have their own sorted list); a particle's wall pairs are contiguous.

Periodic directions wrap the cell index and take the minimum-image offset
``dx - L round(dx / L)``; nothing is copied (the period must span >= 3 cells, checked by
:class:`~sph2d.state.SPHParameters`).

Pair arrays are allocated from the counts (:class:`PairList` grows them when short).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
from numba import prange

from .kernels import kernel_gradient_factor
from .threads import twin_kernel

__all__ = ["CellGrid", "sort_by_cell", "find_fluid_pairs", "find_wall_pairs", "PairList", "count_fluid_pairs",
           "fill_fluid_pairs", "count_wall_pairs", "fill_wall_pairs"]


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
                # a multiple of 3 cells, so that the colour classes of sph2d.threads hold
                # across the periodic seam (the period spans >= 3 support radii)
                n = 3 * int(math.floor((hi - lo) / support / 3.0))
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


@twin_kernel
def permute_fluid(order, x, v, rho, mass, ids, acceleration, drho_dt, x_at, v_at, rho_at):
    """All per-particle arrays gathered in cell order, in one pass (new[k] = old[order[k]])."""
    n = order.shape[0]
    xo = np.empty((n, 2)); vo = np.empty((n, 2)); ao = np.empty((n, 2))
    xa = np.empty((n, 2)); va = np.empty((n, 2))
    ro = np.empty(n); mo = np.empty(n); do = np.empty(n); ra = np.empty(n)
    io = np.empty(n, ids.dtype)
    for k in prange(n):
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


@numba.njit(cache=True, inline="always")
def stencil_cell(cx, cy, k, nx, ny, periodic_x, periodic_y):
    """Cell k of the half stencil of (cx, cy) (own, right, upper-left, upper, upper-right),
    wrapped on periodic axes; -1 outside the grid."""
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
            return -1
        ncx = ncx % nx
    if ncy >= ny:
        if not periodic_y:
            return -1
        ncy = ncy % ny
    return ncx + nx * ncy


@twin_kernel
def count_fluid_pairs(x, cell_start, nx, ny, periodic_x, length_x, periodic_y, length_y, support, counts):
    """``counts[c]``: the number of fluid-fluid pairs within the support whose first
    particle lies in cell c (the half stencil, each pair once), as
    :func:`fill_fluid_pairs` emits them."""
    support2 = support * support
    for c in prange(nx * ny):
        cx = c % nx
        cy = c // nx
        s0 = cell_start[c]
        s1 = cell_start[c + 1]
        found = 0
        for k in range(5):
            nc = stencil_cell(cx, cy, k, nx, ny, periodic_x, periodic_y)
            if nc < 0 or s0 == s1:
                continue
            t1 = cell_start[nc + 1]
            for i in range(s0, s1):
                t0 = i + 1 if k == 0 else cell_start[nc]
                xi = x[i, 0]
                yi = x[i, 1]
                for j in range(t0, t1):
                    dx = minimum_image(xi - x[j, 0], periodic_x, length_x)
                    dy = minimum_image(yi - x[j, 1], periodic_y, length_y)
                    if dx * dx + dy * dy < support2:
                        found += 1
        counts[c] = found


@twin_kernel
def fill_fluid_pairs(x, cell_start, nx, ny, periodic_x, length_x, periodic_y, length_y,
                     h, kernel_code, support, cells, colour_start, pair_cell_start, v, rho, mass, grad_v,
                     pair_i, pair_j, pair_rx, pair_ry, pair_f):
    """Fluid-fluid pairs within the support, each once (``i < j``), cell c's pairs at
    ``pair_cell_start[c]:pair_cell_start[c + 1]`` (from :func:`count_fluid_pairs`).

    ``x`` must be sorted by cell (see :func:`sort_by_cell`). While a pair is at hand, it
    also accumulates the difference-form velocity gradient into ``grad_v`` (N, 4)
    (zeroed here; same formula as :func:`sph2d.equations.velocity_gradient`, fused to
    save a pass over the pairs); pass ``grad_v`` with 0 rows to skip it. The cells run in
    colour classes (``cells``, ``colour_start``, see :mod:`sph2d.threads`), so the
    gradient's scatter to both particles is the same on any number of threads.
    """
    with_gradient = grad_v.shape[0] > 0
    if with_gradient:
        for i in prange(grad_v.shape[0]):
            grad_v[i, 0] = 0.0
            grad_v[i, 1] = 0.0
            grad_v[i, 2] = 0.0
            grad_v[i, 3] = 0.0
    support2 = support * support
    for q in range(colour_start.shape[0] - 1):
        for qi in prange(colour_start[q], colour_start[q + 1]):
            c = cells[qi]
            cx = c % nx
            cy = c // nx
            s0 = cell_start[c]
            s1 = cell_start[c + 1]
            count = pair_cell_start[c]
            for k in range(5):
                nc = stencil_cell(cx, cy, k, nx, ny, periodic_x, periodic_y)
                if nc < 0 or s0 == s1:
                    continue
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


@numba.njit(cache=True, inline="always")
def _wall_neighbour_cell(ix, iy, ox, oy, nx, ny, periodic_x, periodic_y):
    """The cell (ix + ox, iy + oy), wrapped on periodic axes; -1 outside the grid."""
    ncy = iy + oy
    if ncy < 0 or ncy >= ny:
        if not periodic_y:
            return -1
        ncy = ncy % ny
    ncx = ix + ox
    if ncx < 0 or ncx >= nx:
        if not periodic_x:
            return -1
        ncx = ncx % nx
    return ncx + nx * ncy


@twin_kernel
def count_wall_pairs(x, wall_x, wall_cell_start, x0, y0, cell_x, cell_y, nx, ny,
                     periodic_x, length_x, periodic_y, length_y, support, counts):
    """``counts[i]``: the wall particles within the support of fluid particle i (the 9
    cells around it; ``wall_x`` sorted by cell)."""
    support2 = support * support
    for i in prange(x.shape[0]):
        xi = x[i, 0]
        yi = x[i, 1]
        ix, iy = cell_coordinates(xi, yi, x0, y0, cell_x, cell_y, nx, ny)
        found = 0
        for oy in range(-1, 2):
            for ox in range(-1, 2):
                nc = _wall_neighbour_cell(ix, iy, ox, oy, nx, ny, periodic_x, periodic_y)
                if nc < 0:
                    continue
                for w in range(wall_cell_start[nc], wall_cell_start[nc + 1]):
                    dx = minimum_image(xi - wall_x[w, 0], periodic_x, length_x)
                    dy = minimum_image(yi - wall_x[w, 1], periodic_y, length_y)
                    if dx * dx + dy * dy < support2:
                        found += 1
        counts[i] = found


@twin_kernel
def fill_wall_pairs(x, wall_x, wall_cell_start, x0, y0, cell_x, cell_y, nx, ny,
                    periodic_x, length_x, periodic_y, length_y, h, kernel_code, support, pair_start,
                    pair_i, pair_w, pair_rx, pair_ry, pair_f):
    """Fluid-wall pairs within the support, fluid particle i's at
    ``pair_start[i]:pair_start[i + 1]`` (from :func:`count_wall_pairs`)."""
    support2 = support * support
    for i in prange(x.shape[0]):
        xi = x[i, 0]
        yi = x[i, 1]
        ix, iy = cell_coordinates(xi, yi, x0, y0, cell_x, cell_y, nx, ny)
        count = pair_start[i]
        for oy in range(-1, 2):
            for ox in range(-1, 2):
                nc = _wall_neighbour_cell(ix, iy, ox, oy, nx, ny, periodic_x, periodic_y)
                if nc < 0:
                    continue
                for w in range(wall_cell_start[nc], wall_cell_start[nc + 1]):
                    dx = minimum_image(xi - wall_x[w, 0], periodic_x, length_x)
                    dy = minimum_image(yi - wall_x[w, 1], periodic_y, length_y)
                    r2 = dx * dx + dy * dy
                    if r2 < support2:
                        pair_i[count] = i
                        pair_w[count] = w
                        pair_rx[count] = dx
                        pair_ry[count] = dy
                        pair_f[count] = kernel_gradient_factor(math.sqrt(r2), h, kernel_code)
                        count += 1


def _offsets(counts) -> np.ndarray:
    offsets = np.zeros(counts.shape[0] + 1, np.int64)
    np.cumsum(counts, out=offsets[1:])
    return offsets


class PairList:
    """Growable pair arrays: first index, second index, r_ij (x, y), gradient factor F;
    ``count`` pairs in use and ``offsets``: the pairs of block b (a cell for fluid pairs,
    a fluid particle for wall pairs) are ``offsets[b]:offsets[b + 1]``."""

    def __init__(self, capacity: int):
        self.allocate(max(int(capacity), 16))
        self.count = 0
        self.offsets = np.zeros(1, np.int64)

    def allocate(self, capacity: int) -> None:
        self.first = np.empty(capacity, np.int64)
        self.second = np.empty(capacity, np.int64)
        self.rx = np.empty(capacity)
        self.ry = np.empty(capacity)
        self.f = np.empty(capacity)

    @property
    def capacity(self) -> int:
        return self.first.shape[0]

    def reserve(self, counts) -> None:
        """Offsets from the per-block ``counts``; grow the arrays when they are short."""
        self.offsets = _offsets(counts)
        self.count = int(self.offsets[-1])
        if self.count > self.capacity:
            self.allocate(int(1.3 * self.count) + 16)

    @property
    def arrays(self) -> tuple:
        return self.first, self.second, self.rx, self.ry, self.f


def find_fluid_pairs(pairs: PairList, grid: CellGrid, x, cell_start, h, kernel_code, support, cells,
                     colour_start, v, rho, mass, grad_v) -> None:
    """Fill ``pairs`` with the fluid-fluid pairs (and ``grad_v`` with the fluid part of the
    velocity gradient, unless it has 0 rows): count per cell, then fill cell by cell."""
    g = grid
    counts = np.empty(g.n_cells, np.int64)
    count_fluid_pairs(x, cell_start, g.nx, g.ny, g.periodic_x, g.length_x, g.periodic_y, g.length_y, support,
                      counts)
    pairs.reserve(counts)
    fill_fluid_pairs(x, cell_start, g.nx, g.ny, g.periodic_x, g.length_x, g.periodic_y, g.length_y, h,
                     kernel_code, support, cells, colour_start, pairs.offsets, v, rho, mass, grad_v, *pairs.arrays)


def find_wall_pairs(pairs: PairList, grid: CellGrid, x, wall_x, wall_cell_start, h, kernel_code, support) -> None:
    """Fill ``pairs`` with the fluid-wall pairs, grouped by fluid particle."""
    g = grid
    counts = np.empty(x.shape[0], np.int64)
    grid_args = (g.x0, g.y0, g.cell_x, g.cell_y, g.nx, g.ny, g.periodic_x, g.length_x, g.periodic_y, g.length_y)
    count_wall_pairs(x, wall_x, wall_cell_start, *grid_args, support, counts)
    pairs.reserve(counts)
    fill_wall_pairs(x, wall_x, wall_cell_start, *grid_args, h, kernel_code, support, pairs.offsets, *pairs.arrays)
