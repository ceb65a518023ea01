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
   every pass of the step (continuity and velocity gradient, then forces). The cells are
   visited in index order, so a cell's pairs are contiguous (``PairList.offsets``);
   serially in one pass, on threads by counting, then filling each cell's slice
   (:mod:`sph2d.threads`: the same pair list either way).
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
from .threads import threads, twin_kernel

__all__ = ["CellGrid", "sort_by_cell", "find_fluid_pairs", "find_wall_pairs", "PairList", "search_fluid_pairs",
           "count_fluid_pairs", "fill_fluid_pairs", "particle_rows", "second_rows", "gather_velocity_gradient",
           "count_wall_pairs",
           "fill_wall_pairs"]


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
                n = int(math.floor((hi - lo) / support))       # >= 3: the period spans >= 3 supports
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


@numba.njit(cache=True, inline="always")
def _gradient_terms(fk, dx, dy, vxi, vyi, vxj, vyj):
    """(v_j - v_i) (x) grad_i W_ij as (xx, xy, yx, yy) with grad_i W_ij = F r_ij."""
    gx = fk * dx
    gy = fk * dy
    dvx = vxi - vxj
    dvy = vyi - vyj
    return dvx * gx, dvx * gy, dvy * gx, dvy * gy


@numba.njit(cache=True, inline="always")
def scatter_gradient_pair(fk, dx, dy, i, j, v, rho, mass, grad_v):
    """Add pair (i, j)'s terms to the difference-form velocity gradient: L_i += V_j (v_j - v_i)
    (x) grad_i W_ij, and L_j gets V_i times the same ((v_i - v_j) (x) grad_j W_ji)."""
    lxx, lxy, lyx, lyy = _gradient_terms(fk, dx, dy, v[i, 0], v[i, 1], v[j, 0], v[j, 1])
    vol_j = mass[j] / rho[j]
    vol_i = mass[i] / rho[i]
    grad_v[i, 0] -= vol_j * lxx
    grad_v[i, 1] -= vol_j * lxy
    grad_v[i, 2] -= vol_j * lyx
    grad_v[i, 3] -= vol_j * lyy
    grad_v[j, 0] -= vol_i * lxx
    grad_v[j, 1] -= vol_i * lxy
    grad_v[j, 2] -= vol_i * lyx
    grad_v[j, 3] -= vol_i * lyy


@numba.njit(cache=True)
def search_fluid_pairs(x, cell_start, nx, ny, periodic_x, length_x, periodic_y, length_y,
                       h, kernel_code, support, v, rho, mass, grad_v, cell_offsets,
                       pair_i, pair_j, pair_rx, pair_ry, pair_f):
    """Fluid-fluid pairs within the support, each once (``i < j``), in one serial pass over
    the cells in index order; returns how many were found. ``cell_offsets[c]`` receives the
    index of cell c's first pair (its pairs are contiguous; ``cell_offsets[n_cells]`` the
    total). Writes at most ``len(pair_i)`` pairs: a larger return value means grow the
    arrays and call again.

    ``x`` must be sorted by cell (see :func:`sort_by_cell`). While a pair is at hand it also
    accumulates the difference-form velocity gradient into ``grad_v`` (N, 4), zeroed here,
    pair after pair in pair order (the same sum as :func:`sph2d.equations.velocity_gradient`,
    fused to save a pass); pass ``grad_v`` with 0 rows to skip it.
    """
    with_gradient = grad_v.shape[0] > 0
    if with_gradient:
        grad_v[:, :] = 0.0
    capacity = pair_i.shape[0]
    support2 = support * support
    count = 0
    for c in range(nx * ny):
        cell_offsets[c] = count
        cx = c % nx
        cy = c // nx
        s0 = cell_start[c]
        s1 = cell_start[c + 1]
        if s0 == s1:
            continue
        for k in range(5):
            nc = stencil_cell(cx, cy, k, nx, ny, periodic_x, periodic_y)
            if nc < 0:
                continue
            t1 = cell_start[nc + 1]
            for i in range(s0, s1):
                t0 = i + 1 if k == 0 else cell_start[nc]
                xi = x[i, 0]
                yi = x[i, 1]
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
                            scatter_gradient_pair(fk, dx, dy, i, j, v, rho, mass, grad_v)
    cell_offsets[nx * ny] = count
    return count


@numba.njit(cache=True, parallel=True)
def count_fluid_pairs(x, cell_start, nx, ny, periodic_x, length_x, periodic_y, length_y, support, counts):
    """``counts[c]``: the pairs :func:`search_fluid_pairs` finds for cell c (threaded)."""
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
                for j in range(t0, t1):
                    dx = minimum_image(x[i, 0] - x[j, 0], periodic_x, length_x)
                    dy = minimum_image(x[i, 1] - x[j, 1], periodic_y, length_y)
                    if dx * dx + dy * dy < support2:
                        found += 1
        counts[c] = found


@numba.njit(cache=True, parallel=True)
def fill_fluid_pairs(x, cell_start, nx, ny, periodic_x, length_x, periodic_y, length_y, h, kernel_code,
                     support, cell_offsets, pair_i, pair_j, pair_rx, pair_ry, pair_f):
    """The pairs of :func:`search_fluid_pairs`, in the same order, each cell writing its
    slice ``cell_offsets[c]:cell_offsets[c + 1]`` (threaded; from :func:`count_fluid_pairs`)."""
    support2 = support * support
    for c in prange(nx * ny):
        cx = c % nx
        cy = c // nx
        s0 = cell_start[c]
        s1 = cell_start[c + 1]
        count = cell_offsets[c]
        for k in range(5):
            nc = stencil_cell(cx, cy, k, nx, ny, periodic_x, periodic_y)
            if nc < 0 or s0 == s1:
                continue
            t1 = cell_start[nc + 1]
            for i in range(s0, s1):
                t0 = i + 1 if k == 0 else cell_start[nc]
                for j in range(t0, t1):
                    dx = minimum_image(x[i, 0] - x[j, 0], periodic_x, length_x)
                    dy = minimum_image(x[i, 1] - x[j, 1], periodic_y, length_y)
                    r2 = dx * dx + dy * dy
                    if r2 < support2:
                        pair_i[count] = i
                        pair_j[count] = j
                        pair_rx[count] = dx
                        pair_ry[count] = dy
                        pair_f[count] = kernel_gradient_factor(math.sqrt(r2), h, kernel_code)
                        count += 1


@numba.njit(cache=True)
def particle_rows(count, first, second, n):
    """Each particle's pairs in pair order (compressed rows: ``offsets`` (n + 1), ``partner``,
    ``pair``): particle p's entries are the pairs it belongs to, in increasing pair index,
    each with the other particle. A gather over p's row visits p's pairs in exactly the
    order in which a serial pass over the pair list adds to p (sph2d.threads)."""
    offsets = np.zeros(n + 1, np.int64)
    for k in range(count):
        offsets[first[k] + 1] += 1
        offsets[second[k] + 1] += 1
    for i in range(n):
        offsets[i + 1] += offsets[i]
    fill = offsets[:n].copy()
    partner = np.empty(2 * count, np.int64)
    pair = np.empty(2 * count, np.int64)
    for k in range(count):
        i = first[k]
        j = second[k]
        partner[fill[i]] = j
        pair[fill[i]] = k
        fill[i] += 1
        partner[fill[j]] = i
        pair[fill[j]] = k
        fill[j] += 1
    return offsets, partner, pair


@numba.njit(cache=True)
def second_rows(count, second, n):
    """(offsets, pair): for each of the n second-index particles (the wall particles of a
    fluid-wall pair list), its pairs in increasing pair index."""
    offsets = np.zeros(n + 1, np.int64)
    for k in range(count):
        offsets[second[k] + 1] += 1
    for w in range(n):
        offsets[w + 1] += offsets[w]
    fill = offsets[:n].copy()
    pair = np.empty(count, np.int64)
    for k in range(count):
        pair[fill[second[k]]] = k
        fill[second[k]] += 1
    return offsets, pair


@numba.njit(cache=True, parallel=True)
def gather_velocity_gradient(row_offsets, row_pair, first, second, rx, ry, f, v, rho, mass, grad_v):
    """The fused gradient of :func:`search_fluid_pairs`, per particle over its row (threaded,
    the same bits)."""
    for p in prange(grad_v.shape[0]):
        g0 = g1 = g2 = g3 = 0.0
        for e in range(row_offsets[p], row_offsets[p + 1]):
            k = row_pair[e]
            i = first[k]
            j = second[k]
            lxx, lxy, lyx, lyy = _gradient_terms(f[k], rx[k], ry[k], v[i, 0], v[i, 1], v[j, 0], v[j, 1])
            volume = mass[j] / rho[j] if p == i else mass[i] / rho[i]
            g0 -= volume * lxx
            g1 -= volume * lxy
            g2 -= volume * lyx
            g3 -= volume * lyy
        grad_v[p, 0] = g0
        grad_v[p, 1] = g1
        grad_v[p, 2] = g2
        grad_v[p, 3] = g3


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
    ``count`` pairs in use; ``offsets``: the pairs of group g (cell g for fluid pairs, fluid
    particle g for wall pairs) are ``offsets[g]:offsets[g + 1]``; :meth:`rows` the
    particle rows (:func:`particle_rows`), built on demand once per search."""

    def __init__(self, capacity: int):
        self.allocate(max(int(capacity), 16))
        self.count = 0
        self.offsets = np.zeros(1, np.int64)
        self.n_particles = 0      # fluid particles of the last search (the rows' length)
        self.n_walls = 0          # wall particles of the last wall-pair search
        self._rows = None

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
        """Offsets from the per-group ``counts``; grow the arrays when they are short."""
        self.offsets = _offsets(counts)
        self.count = int(self.offsets[-1])
        self._rows = None
        if self.count > self.capacity:
            self.allocate(int(1.3 * self.count) + 16)

    @property
    def arrays(self) -> tuple:
        return self.first, self.second, self.rx, self.ry, self.f

    def rows(self, n: int) -> tuple:
        """(offsets, partner, pair) of :func:`particle_rows`: each of the n fluid particles'
        pairs, both sides, in pair order."""
        if self._rows is None:
            self._rows = particle_rows(self.count, self.first, self.second, n)
        return self._rows

    def wall_rows(self) -> tuple:
        """(offsets, pair): each wall particle's pairs (fluid-wall pairs) in pair order."""
        if self._rows is None:
            self._rows = second_rows(self.count, self.second, self.n_walls)
        return self._rows


def find_fluid_pairs(pairs: PairList, grid: CellGrid, x, cell_start, h, kernel_code, support,
                     v, rho, mass, grad_v) -> None:
    """Fill ``pairs`` with the fluid-fluid pairs (cell by cell in index order) and ``grad_v``
    with the fluid part of the velocity gradient (unless it has 0 rows). Serially one pass
    (:func:`search_fluid_pairs`, retried with larger arrays when they were short); on
    threads count, fill and gather (:func:`count_fluid_pairs`, :func:`fill_fluid_pairs`,
    :func:`gather_velocity_gradient`), with the same pairs in the same order and the same
    gradient bits."""
    g = grid
    geometry = (g.nx, g.ny, g.periodic_x, g.length_x, g.periodic_y, g.length_y)
    pairs.n_particles = x.shape[0]
    if threads() == 1:
        cell_offsets = np.empty(g.n_cells + 1, np.int64)
        count = search_fluid_pairs(x, cell_start, *geometry, h, kernel_code, support, v, rho, mass, grad_v,
                                   cell_offsets, *pairs.arrays)
        if count > pairs.capacity:
            pairs.allocate(int(1.3 * count) + 16)
            count = search_fluid_pairs(x, cell_start, *geometry, h, kernel_code, support, v, rho, mass, grad_v,
                                       cell_offsets, *pairs.arrays)
        pairs.offsets, pairs.count, pairs._rows = cell_offsets, count, None
        return
    counts = np.empty(g.n_cells, np.int64)
    count_fluid_pairs(x, cell_start, *geometry, support, counts)
    pairs.reserve(counts)
    fill_fluid_pairs(x, cell_start, *geometry, h, kernel_code, support, pairs.offsets, *pairs.arrays)
    if grad_v.shape[0] > 0:
        offsets, _, pair = pairs.rows(x.shape[0])
        gather_velocity_gradient(offsets, pair, pairs.first, pairs.second, pairs.rx, pairs.ry, pairs.f, v, rho,
                                 mass, grad_v)


def find_wall_pairs(pairs: PairList, grid: CellGrid, x, wall_x, wall_cell_start, h, kernel_code, support) -> None:
    """Fill ``pairs`` with the fluid-wall pairs, grouped by fluid particle."""
    g = grid
    pairs.n_particles, pairs.n_walls = x.shape[0], wall_x.shape[0]
    counts = np.empty(x.shape[0], np.int64)
    grid_args = (g.x0, g.y0, g.cell_x, g.cell_y, g.nx, g.ny, g.periodic_x, g.length_x, g.periodic_y, g.length_y)
    count_wall_pairs(x, wall_x, wall_cell_start, *grid_args, support, counts)
    pairs.reserve(counts)
    fill_wall_pairs(x, wall_x, wall_cell_start, *grid_args, h, kernel_code, support, pairs.offsets, *pairs.arrays)
