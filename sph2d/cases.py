"""Geometry builders: fluid lattices, wall lines, the Poiseuille channel, the dam-break tank.

All lengths in m. Fluid particles sit on a square lattice of spacing dp; wall particles
on lines at spacing dp / beta (the paper's single-layer walls) unless stated otherwise.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .state import SPHParameters, Wall, validate_positions

__all__ = ["lattice_in_box", "lattice_in_polygon", "wall_segment", "poiseuille_channel",
           "PoiseuilleChannel", "dam_break_tank", "DamBreakTank", "hydrostatic_densities"]


def _spacing(name, value):
    value = float(value)
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"{name} must be finite and > 0, got {value!r}")
    return value


def hydrostatic_densities(positions, params: SPHParameters) -> np.ndarray:
    """Densities (N,) [kg/m^3] of a fluid at rest under the gravity's y component.

    Each particle carries the weight of the fluid above it in its column (particles whose
    x rounds to the same multiple of dp), up to half a spacing above the column's top
    particle: p = rho0 |g_y| (y_top + dp/2 - y), and eq. (15) inverted, rho = rho0 + p / c^2.
    Exact for a lattice layer or column at rest on a bed normal to y. On a slope in the
    bed-aligned frame (gravity (g sin(theta), -g cos(theta))) it is the bed-normal
    hydrostatic pressure of a layer, and the along-bed part is left to the damped steps
    (:meth:`sph2d.Simulation.relax`). Without a downward y component (g_y >= 0) every
    particle gets rho0. The masses are not changed (rho0 dp^2), so a particle's volume m / rho
    is below dp^2 by p / (rho0 c^2), the weakly compressible fluid's own compression.
    """
    x = validate_positions("positions", positions, allow_empty=True)
    rho = np.full(x.shape[0], params.rho0)
    weight = -params.gravity[1]
    if x.shape[0] == 0 or weight <= 0.0:
        return rho
    column = np.rint((x[:, 0] - x[:, 0].min()) / params.dp).astype(np.int64)
    top = np.full(column.max() + 1, -np.inf)
    np.maximum.at(top, column, x[:, 1])
    depth = top[column] + 0.5 * params.dp - x[:, 1]
    return rho + params.rho0 * weight * depth / params.sound_speed ** 2


def lattice_in_box(x0, x1, y0, y1, dp) -> np.ndarray:
    """Cell-centred square lattice filling [x0, x1] x [y0, y1]: centres at x0 + dp/2 + k dp."""
    dp = _spacing("dp", dp)
    nx = int(round((x1 - x0) / dp))
    ny = int(round((y1 - y0) / dp))
    if nx < 1 or ny < 1:
        raise ValueError(f"box {(x0, x1, y0, y1)} holds no particle at dp = {dp}")
    xs = x0 + dp * (np.arange(nx) + 0.5)
    ys = y0 + dp * (np.arange(ny) + 0.5)
    X, Y = np.meshgrid(xs, ys)
    return np.column_stack([X.ravel(), Y.ravel()])


def lattice_in_polygon(polygon, dp) -> np.ndarray:
    """Lattice points (cell-centred, spacing dp) strictly inside a polygon ((K, 2) vertices)."""
    from matplotlib.path import Path

    poly = np.asarray(polygon, dtype=float)
    if poly.ndim != 2 or poly.shape[1] != 2 or len(poly) < 3 or not np.isfinite(poly).all():
        raise ValueError("polygon must be a finite (K >= 3, 2) array of vertices")
    x0, y0 = poly.min(axis=0)
    x1, y1 = poly.max(axis=0)
    pts = lattice_in_box(x0, x0 + dp * math.ceil((x1 - x0) / dp), y0, y0 + dp * math.ceil((y1 - y0) / dp), dp)
    inside = Path(poly).contains_points(pts, radius=-1e-12 * dp)
    return pts[inside]


def wall_segment(p0, p1, spacing, include_end: bool = True) -> np.ndarray:
    """Points from p0 to p1 at (nearly) ``spacing``, both ends included by default."""
    spacing = _spacing("spacing", spacing)
    p0, p1 = np.asarray(p0, dtype=float), np.asarray(p1, dtype=float)
    length = float(np.hypot(*(p1 - p0)))
    n = max(1, int(round(length / spacing)))
    s = np.linspace(0.0, 1.0, n + 1)
    if not include_end:
        s = s[:-1]
    return p0 + s[:, None] * (p1 - p0)


@dataclass
class PoiseuilleChannel:
    """Fluid between walls at y = -b and y = +b, periodic in x over [0, length)."""

    fluid_positions: np.ndarray
    walls: list
    half_width: float
    length: float
    periodic_x: tuple
    domain: tuple


def poiseuille_channel(n_across: int, half_width: float, length_cells: int = 10,
                       wall_layers: int = 3) -> PoiseuilleChannel:
    """Plane channel |y| < b with ``n_across`` fluid particles across (dp = 2 b / n_across),
    periodic in x over ``length_cells * dp``.

    Walls: ``wall_layers`` rows of wall particles at spacing dp behind each wall (at
    y = +-(b + dp/2 + k dp)), mass rho0 dp^2 each, so that the kernel support of the
    near-wall fluid is full, with Morris et al. (1997)'s extrapolated wall velocity
    (``no_slip_surface`` at y = +-b, see :class:`~sph2d.state.Wall`). This departs from the paper's single
    line at dp/beta, which under-resolves the wall shear stress; ``wall_layers=0`` gives
    the paper's single line at y = +-b with spacing dp/3 instead.
    """
    if int(n_across) < 2:
        raise ValueError(f"n_across must be >= 2, got {n_across!r}")
    b = _spacing("half_width", half_width)
    dp = 2.0 * b / int(n_across)
    length = int(length_cells) * dp
    fluid = lattice_in_box(0.0, length, -b, b, dp)
    walls = []
    if wall_layers > 0:
        xs = dp * (np.arange(int(length_cells)) + 0.5)
        for side, sign in (("bottom", -1.0), ("top", 1.0)):
            rows = [np.column_stack([xs, np.full_like(xs, sign * (b + dp * (k + 0.5)))])
                    for k in range(int(wall_layers))]
            walls.append(Wall(side, np.concatenate(rows), particle_volume=dp * dp,
                              no_slip_surface=((0.0, sign * b), (0.0, -sign))))
    else:
        spacing = dp / 3.0
        xs = spacing * np.arange(int(round(length / spacing)))
        for side, sign in (("bottom", -1.0), ("top", 1.0)):
            walls.append(Wall(side, np.column_stack([xs, np.full_like(xs, sign * b)])))
    margin = (wall_layers + 3) * dp
    return PoiseuilleChannel(fluid, walls, b, length, (0.0, length),
                             (0.0, length, -b - margin, b + margin))


@dataclass
class DamBreakTank:
    fluid_positions: np.ndarray
    walls: list
    domain: tuple
    column_height: float


def dam_break_tank(dp: float = 0.03, column_width: float = 1.0, column_height: float = 2.0,
                   tank_width: float = 4.0, tank_height: float = 4.0, beta: float = 3.0) -> DamBreakTank:
    """The classic 2D dam break (PySPH's dam_break_2d layout): a water column of
    column_width x column_height at the left end of a tank_width x tank_height tank.

    Fluid: PySPH's block, ``int(W/dp) + 1`` by ``int(H/dp) + 1`` points spanning the column
    exactly (34 x 67 = 2,278 at dp = 0.03), shifted by dp from the bottom-left corner.
    Walls: single lines at spacing dp / beta (bottom, left, right).
    """
    dp = _spacing("dp", dp)
    nx = int(column_width / dp) + 1
    ny = int(column_height / dp) + 1
    xs = dp + np.linspace(0.0, column_width, nx)
    ys = dp + np.linspace(0.0, column_height, ny)
    X, Y = np.meshgrid(xs, ys)
    fluid = np.column_stack([X.ravel(), Y.ravel()])
    s = dp / beta
    walls = [
        Wall("bottom", wall_segment((0.0, 0.0), (tank_width, 0.0), s)),
        Wall("left", wall_segment((0.0, s), (0.0, tank_height), s)),
        Wall("right", wall_segment((tank_width, s), (tank_width, tank_height), s)),
    ]
    margin = 3.0 * dp
    return DamBreakTank(fluid, walls, (-margin, tank_width + margin, -margin, tank_height + margin),
                        column_height)
