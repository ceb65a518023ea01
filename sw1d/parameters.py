"""Parameters of the shallow-water model: grid, slope profile, friction, boundaries.

All dataclasses are frozen and validated at construction; bad input raises a
:class:`ValueError` naming the field and its value, before any numba kernel runs.

Frame choice for a piecewise-constant slope
-------------------------------------------
x is the distance along the bed (downstream positive). On each segment of constant
angle theta the model is the bed-aligned Saint-Venant system; segments are glued at the
breaks with a continuous depth. The gravity terms are written with a continuous,
piecewise-linear bed elevation::

    b(x) = -int_{x_min}^{x} tan(theta(s)) ds,      g cos(theta) h (h + b)_x
         = g cos(theta) h h_x - g h sin(theta)

so that on each segment the momentum equation is exactly
q_t + (q^2/h + g cos(theta) h^2/2)_x = g h sin(theta) - tau_b/rho, and at rest
h + b = const: the free surface is horizontal on every segment (bed-normal depth grows
like tan(theta) downstream). The curvature of the bed at a break is neglected (a
standard shallow-water simplification). ``b`` is a potential, not a geometric height:
``g cos(theta) b`` is the gravity potential per unit mass in the local bed frame.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from analytic import HerschelBulkley
from analytic.validation import positive, real_number

SCHEMES = ("first", "muscl")
LIMITERS = ("minmod", "mc")
BOUNDARY_TYPES = ("wall", "outflow")
FRICTION_METHODS = ("exact", "coussot1994")






def _bed_angle(name: str, value) -> float:
    value = real_number(name, value)
    if not -0.5 * math.pi < value < 0.5 * math.pi:
        raise ValueError(f"{name} (bed angle, rad) must lie in (-pi/2, pi/2), got {value!r}")
    return value


@dataclass(frozen=True)
class Grid:
    """Uniform grid of ``n_cells`` cells on [x_min, x_max] (x along the bed, m)."""

    x_min: float
    x_max: float
    n_cells: int

    def __post_init__(self) -> None:
        object.__setattr__(self, "x_min", real_number("x_min", self.x_min))
        object.__setattr__(self, "x_max", real_number("x_max", self.x_max))
        if isinstance(self.n_cells, bool) or not isinstance(self.n_cells, (int, np.integer)):
            raise ValueError(f"n_cells must be an integer, got {self.n_cells!r}")
        if self.n_cells <= 0:
            raise ValueError(f"n_cells must be > 0, got {self.n_cells!r}")
        object.__setattr__(self, "n_cells", int(self.n_cells))
        if not self.x_max > self.x_min:
            raise ValueError(f"x_max must be > x_min, got x_min={self.x_min!r}, x_max={self.x_max!r}")

    @property
    def dx(self) -> float:
        """Cell size [m]."""
        return (self.x_max - self.x_min) / self.n_cells

    @property
    def faces(self) -> np.ndarray:
        """The n_cells + 1 cell faces [m]."""
        return np.linspace(self.x_min, self.x_max, self.n_cells + 1)

    @property
    def centres(self) -> np.ndarray:
        """The n_cells cell centres [m]."""
        return self.x_min + (np.arange(self.n_cells) + 0.5) * self.dx


@dataclass(frozen=True)
class SlopeProfile:
    """Piecewise-constant bed angle: ``angles[k]`` [rad] between ``breaks[k-1]`` and ``breaks[k]``.

    ``SlopeProfile(angles=(0.2, 0.0), breaks=(3.0,))`` is a flume inclined at 0.2 rad
    up to x = 3 m that runs out onto a horizontal plane.
    """

    angles: tuple
    breaks: tuple = ()

    def __post_init__(self) -> None:
        angles = tuple(_bed_angle(f"angles[{k}]", a) for k, a in enumerate(np.atleast_1d(self.angles)))
        breaks = tuple(real_number(f"breaks[{k}]", b) for k, b in enumerate(np.atleast_1d(self.breaks)))
        if len(angles) != len(breaks) + 1:
            raise ValueError(
                f"SlopeProfile needs len(angles) == len(breaks) + 1, got {len(angles)} angles "
                f"and {len(breaks)} breaks"
            )
        if any(b2 <= b1 for b1, b2 in zip(breaks, breaks[1:])):
            raise ValueError(f"breaks must be strictly increasing, got {breaks!r}")
        object.__setattr__(self, "angles", angles)
        object.__setattr__(self, "breaks", breaks)

    def angle(self, x) -> np.ndarray:
        """Bed angle theta(x) [rad]; at a break the downstream angle applies."""
        index = np.searchsorted(np.asarray(self.breaks), np.asarray(x, dtype=float), side="right")
        return np.asarray(self.angles)[index]

    def bed_elevation(self, x, x_ref: float = 0.0) -> np.ndarray:
        """b(x) = -int_{x_ref}^{x} tan(theta) ds [m], continuous and piecewise linear."""
        x = np.asarray(x, dtype=float)
        nodes = np.unique(np.concatenate(([x_ref], self.breaks, [np.min(x), np.max(x)])))
        tangents = np.tan(self.angle(0.5 * (nodes[:-1] + nodes[1:])))
        elevation_at_nodes = np.concatenate(([0.0], -np.cumsum(tangents * np.diff(nodes))))
        elevation_at_nodes -= np.interp(x_ref, nodes, elevation_at_nodes)
        return np.interp(x, nodes, elevation_at_nodes)


@dataclass(frozen=True)
class Friction:
    """Herschel-Bulkley bed friction tau_b(U, h) of uniform flow (``analytic.bed_shear_stress``).

    ``method="exact"`` inverts the exact uniform-flow discharge law (any n);
    ``"coussot1994"`` is Coussot's (1994) fit used by Laigle & Coussot (1997), n = 1/3 only.
    """

    rheology: HerschelBulkley
    method: str = "exact"

    def __post_init__(self) -> None:
        if not isinstance(self.rheology, HerschelBulkley):
            raise ValueError(f"rheology must be an analytic.HerschelBulkley, got {self.rheology!r}")
        if self.method not in FRICTION_METHODS:
            raise ValueError(f"method must be one of {FRICTION_METHODS}, got {self.method!r}")
        if self.method == "coussot1994":
            if abs(self.rheology.n - 1.0 / 3.0) > 1e-6:
                raise ValueError(
                    f"method='coussot1994' is valid for n = 1/3 only, got rheology.n = {self.rheology.n!r}"
                )
            if self.rheology.tau_c == 0.0:
                raise ValueError("method='coussot1994' needs a yield stress, got rheology.tau_c = 0.0")


@dataclass(frozen=True)
class Inflow:
    """Boundary that feeds the domain through a ghost state of depth ``depth`` [m].

    ``discharge`` [m^2/s] is prescribed too when given; with ``discharge=None`` the ghost
    takes the discharge of the nearest interior cell, so the flow itself decides how
    much it carries (a channel fed at a given depth).
    """

    depth: float
    discharge: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "depth", positive("Inflow.depth", self.depth))
        if self.discharge is not None:
            object.__setattr__(self, "discharge", real_number("Inflow.discharge", self.discharge))


def _check_boundary(name: str, value):
    if isinstance(value, Inflow) or value in BOUNDARY_TYPES:
        return value
    raise ValueError(f"{name} must be one of {BOUNDARY_TYPES} or an Inflow, got {value!r}")


@dataclass(frozen=True)
class ShallowWaterParameters:
    """Physical and numerical parameters of a run (SI units).

    ``slope``: bed angle [rad] (float) or a :class:`SlopeProfile`. ``rho`` [kg/m^3] only
    enters through the friction tau_b/rho. ``dry_depth`` [m]: cells thinner than this
    have zero velocity. ``cfl`` in (0, 1]: dt = cfl dx / max(|u| + sqrt(g cos h)).
    """

    g: float = 9.81
    slope: float | SlopeProfile = 0.0
    rho: float = 1000.0
    friction: Friction | None = None
    scheme: str = "muscl"
    limiter: str = "minmod"
    riemann: str = "hll"
    cfl: float = 0.45
    boundary_left: str | Inflow = "wall"
    boundary_right: str | Inflow = "outflow"
    dry_depth: float = 1e-6
    max_steps: int = 10_000_000
    slope_profile: SlopeProfile = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        from .riemann import RIEMANN_SOLVERS

        object.__setattr__(self, "g", positive("g", self.g))
        object.__setattr__(self, "rho", positive("rho", self.rho))
        if isinstance(self.slope, SlopeProfile):
            profile = self.slope
        else:
            profile = SlopeProfile(angles=(_bed_angle("slope", self.slope),))
        object.__setattr__(self, "slope_profile", profile)
        if self.friction is not None and not isinstance(self.friction, Friction):
            raise ValueError(f"friction must be None or a sw1d.Friction, got {self.friction!r}")
        if self.scheme not in SCHEMES:
            raise ValueError(f"scheme must be one of {SCHEMES}, got {self.scheme!r}")
        if self.limiter not in LIMITERS:
            raise ValueError(f"limiter must be one of {LIMITERS}, got {self.limiter!r}")
        if self.riemann not in RIEMANN_SOLVERS:
            raise ValueError(f"riemann must be one of {tuple(RIEMANN_SOLVERS)}, got {self.riemann!r}")
        cfl = real_number("cfl", self.cfl)
        if not 0.0 < cfl <= 1.0:
            raise ValueError(f"cfl must lie in (0, 1], got {self.cfl!r}")
        object.__setattr__(self, "cfl", cfl)
        _check_boundary("boundary_left", self.boundary_left)
        _check_boundary("boundary_right", self.boundary_right)
        object.__setattr__(self, "dry_depth", positive("dry_depth", self.dry_depth))
        if isinstance(self.max_steps, bool) or not isinstance(self.max_steps, (int, np.integer)) or self.max_steps <= 0:
            raise ValueError(f"max_steps must be a positive integer, got {self.max_steps!r}")

    def bed_elevation(self, x) -> np.ndarray:
        """Bed elevation potential b(x) [m] (module docstring), zero at x = 0."""
        return self.slope_profile.bed_elevation(x)

    def normal_gravity(self, x) -> np.ndarray:
        """g cos(theta(x)) [m/s^2], the bed-normal gravity of the local bed frame."""
        return self.g * np.cos(self.slope_profile.angle(x))
