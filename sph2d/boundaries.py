"""Walls: boundary particles at spacing dp / beta, the Monaghan-Kajtar repulsion (eq. 18)
and the viscous (no-slip) interaction through the SPH sums.

Repulsive force, eq. (18) as an acceleration of fluid particle i (Monaghan & Kajtar 2009,
their eq. 3.1 with the shape normalised as in their section 4)::

    a_i = sum_w (K_b / beta) What(q) / |r_iw|^2 * 2 m_w / (m_i + m_w) * r_iw,   q = |r_iw| / h

with the dimensionless 1D Wendland C4 shape What(q) = (1.77/32)(1 + 2.5 q + 2 q^2)(2 - q)^5
for q < 2 (What(0) = 1.77, MK 2009 section 4; TrixiParticles uses the same), K_b [m^2/s^2]
and r [m]: K_b / |r| is an acceleration. The 1/beta compensates the beta-times denser
wall particles. NOTES.md quotes PySPH's shape without the 1.77/32 factor (18x
stronger); we keep Monaghan & Kajtar's own normalisation. This shape is the boundary
force's own and does not change with the SPH kernel.

Viscous interaction: wall particle w carries mass m_w = rho0 V_w, density rho0 and its
wall's velocity; it enters the strain rate (see :mod:`sph2d.equations`) and the
Cleary/Monaghan pair term of eq. (12) with eta_iw = eta_i (the wall has no rheology of
its own; eq. 13 with eta_w = eta_i gives eta_i),

    a_i += m_w 8 eta_i / (rho_i rho0) (v_iw . r_iw) / (|r_iw|^2 + 0.01 h^2) grad_i W_iw,

for both momentum forms (with eq. 14 the walls have no stress tensor of their own; this
choice is ours). Walls take no part in continuity eq. (11) and feel no reaction (their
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

__all__ = ["monaghan_kajtar_shape", "no_slip_factor", "wall_velocity_gradient", "wall_forces", "WallSet"]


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


@numba.njit(cache=True)
def wall_velocity_gradient(count, first, wall, rx, ry, f, v, wall_v, wall_volume,
                           wall_normal, wall_depth, grad_v):
    """Wall particles in the velocity gradient (no-slip seen by the strain rate):
    ``grad_v[i] += V_w (v_w - v_i) (x) grad_i W_iw``, the relative velocity scaled by the
    Morris factor where the wall has a no-slip surface (see :mod:`sph2d.boundaries`).
    Walls are not in eq. (11)."""
    for k in range(count):
        i = first[k]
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


@numba.njit(cache=True)
def wall_forces(count, first, wall, rx, ry, f, v, rho, mass, eta, wall_v, wall_mass,
                wall_normal, wall_depth,
                rho0, h, boundary_stiffness, beta, dp, viscous_dt_factor, acceleration):
    """Eq. (18) repulsion plus the no-slip viscous term for fluid-wall pairs.

    Adds to ``acceleration``; returns (boundary dt limit, viscous dt limit) of eq. (19).
    """
    eps2 = 0.01 * h * h
    kb_beta = boundary_stiffness / beta
    v_floor = math.sqrt(boundary_stiffness)
    gap_floor = 0.1 * dp / beta
    dt_boundary = math.inf
    dt_viscous = math.inf
    for k in range(count):
        i = first[k]
        w = wall[k]
        r2 = rx[k] * rx[k] + ry[k] * ry[k]
        r = math.sqrt(r2)
        mass_ratio = 2.0 * wall_mass[w] / (mass[i] + wall_mass[w])
        repulsion = kb_beta * monaghan_kajtar_shape(r / h) / r2 * mass_ratio if r > 0.0 else 0.0
        factor = no_slip_factor(rx[k], ry[k], wall_normal[w, 0], wall_normal[w, 1], wall_depth[w])
        vdotr = factor * ((v[i, 0] - wall_v[w, 0]) * rx[k] + (v[i, 1] - wall_v[w, 1]) * ry[k])
        viscous = wall_mass[w] * 8.0 * eta[i] / (rho[i] * rho0) * vdotr / (r2 + eps2) * f[k]
        acceleration[i, 0] += (repulsion + viscous) * rx[k]
        acceleration[i, 1] += (repulsion + viscous) * ry[k]
        speed = math.sqrt(v[i, 0] * v[i, 0] + v[i, 1] * v[i, 1])
        denominator = max(speed, v_floor)
        if denominator > 0.0:
            limit = max(r - dp / beta, gap_floor) / denominator
            if limit < dt_boundary:
                dt_boundary = limit
        if eta[i] > 0.0:
            limit = viscous_dt_factor * rho[i] * h * h / eta[i]
            if limit < dt_viscous:
                dt_viscous = limit
    return dt_boundary, dt_viscous


class WallSet:
    """All walls concatenated into flat arrays (rebuilt when a wall is removed)."""

    def __init__(self, walls, rho0: float, dp: float, beta: float):
        self.walls = {}
        self.rho0, self.dp, self.beta = rho0, dp, beta
        for wall in walls:
            self.add(wall, rebuild=False)
        self.rebuild()

    def add(self, wall, rebuild: bool = True) -> None:
        if wall.name in self.walls:
            raise ValueError(f"two walls are named {wall.name!r}")
        self.walls[wall.name] = wall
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
