"""What interFoam is asked to solve: :class:`FlowSetup`, a bed-aligned 2D rectangle of mud and air.

The mesh is one blockMesh block, ``nx`` x ``ny`` square cells of size ``cell`` covering
[x0, x1] x [0, y1] in the case's bed frame (x along the bed, y normal to it, the bed at
y = 0), one cell thick in z. blockMesh numbers the cells of a single block x fastest, so the
cell (i, j) is number i + nx j: the converter reads the fields back in that order. Gravity
is tilted into the frame, g = (g sin(theta), -g cos(theta), 0).

Boundaries: ``flume`` has a bed (y = 0) and upstream wall (x = x0), no-slip or (``walls =
"slip"``, a frictionless case) slip, and the atmosphere (totalPressure, inletOutlet) on top
and at the downstream end; ``periodic`` (a uniform layer) has the no-slip bed, cyclic ends
and the atmosphere on top; ``channel`` (plane Poiseuille, the liquid filling it) has no-slip
walls at y = 0 (``bed``) and y = y1 (``top``) and cyclic ends, no atmosphere.

The liquid is ``HerschelBulkley`` (kinematic tau0, k, n, capped at nu0) or, with ``law =
"Newtonian"``, Newtonian of kinematic viscosity nu0 (tau0 = 0, k = nu0, n = 1 then).
"""
import math
from dataclasses import dataclass

import numpy as np

__all__ = ["FlowSetup", "AIR_DENSITY_RATIO", "AIR_VISCOSITY"]

AIR_DENSITY_RATIO = 1e-3
"""rho_air / rho_mud: a light phase whose inertia and weight are negligible (1.41 kg/m^3 for material A)."""

AIR_VISCOSITY = 1.5e-5
"""[m^2/s] the air's kinematic viscosity (Newtonian)."""


@dataclass(frozen=True)
class FlowSetup:
    """A two-phase (mud, air) interFoam problem on a bed-aligned rectangle (see module doc).

    ``alpha0``: the initial mud fraction, shape (ny, nx); ``sample_times`` [s]: the times at
    which ``fields`` are written (t = 0 is the initial state), every ``sample_step`` [s] (None:
    the largest whole number of microseconds dividing them all) and at t_end;
    ``velocity_times`` [s]: the times at which U is also written (where ``fields`` lacks it:
    every interval of them, up to the last); ``max_delta_t`` [s]: the largest time step (at
    most the sampling interval). ``law``, ``walls``: see the module doc. Material: density ``rho`` [kg/m^3], kinematic
    HB coefficients ``tau0`` = tau_c / rho [m^2/s^2], ``k`` = K / rho [m^2 s^(n-2)], ``n``,
    the cap ``nu0`` [m^2/s].
    """

    boundaries: str
    x0: float
    cell: float
    nx: int
    ny: int
    theta: float
    g: float
    rho: float
    tau0: float
    k: float
    n: float
    nu0: float
    alpha0: np.ndarray
    t_end: float
    sample_times: tuple
    fields: tuple = ("alpha.water",)
    max_courant: float = 0.5
    max_delta_t: float = 0.01
    law: str = "HerschelBulkley"
    walls: str = "noSlip"
    sample_step: float | None = None
    velocity_times: tuple = ()
    body_force: float = 0.0
    """[m/s^2] ``channel``: the drive along x, a momentum source rho body_force (g is then 0)."""

    def __post_init__(self):
        if self.law not in ("HerschelBulkley", "Newtonian"):
            raise ValueError(f"law = {self.law!r} must be 'HerschelBulkley' or 'Newtonian'")
        if self.walls not in ("noSlip", "slip"):
            raise ValueError(f"walls = {self.walls!r} must be 'noSlip' or 'slip'")
        if self.sample_step is not None and not self.sample_step > 0.0:
            raise ValueError(f"sample_step = {self.sample_step!r} s must be positive")
        if not all(0.0 < t <= self.t_end * (1 + 1e-12) for t in self.velocity_times):
            raise ValueError(f"velocity times {self.velocity_times} must lie in (0, t_end = {self.t_end}]")
        if self.boundaries not in ("flume", "periodic", "channel"):
            raise ValueError(f"boundaries = {self.boundaries!r} must be 'flume', 'periodic' or 'channel'")
        if not (self.nx >= 1 and self.ny >= 1 and self.cell > 0.0):
            raise ValueError(f"a mesh needs nx, ny >= 1 and cell > 0, got {self.nx}, {self.ny}, {self.cell}")
        if np.shape(self.alpha0) != (self.ny, self.nx):
            raise ValueError(f"alpha0 has shape {np.shape(self.alpha0)}, the mesh ({self.ny}, {self.nx})")
        if not (self.t_end > 0.0 and all(0.0 <= t <= self.t_end * (1 + 1e-12) for t in self.sample_times)):
            raise ValueError(f"sample times {self.sample_times} must lie in [0, t_end = {self.t_end}]")
        if not all(v > 0.0 for v in (self.rho, self.k, self.nu0, self.n, self.g)) or self.tau0 < 0.0:
            raise ValueError("rho, k, n, nu0 and g must be positive and tau0 >= 0")

    @property
    def x1(self) -> float:
        return self.x0 + self.nx * self.cell

    @property
    def y1(self) -> float:
        return self.ny * self.cell

    @property
    def x_faces(self) -> np.ndarray:
        return self.x0 + self.cell * np.arange(self.nx + 1)

    @property
    def y_faces(self) -> np.ndarray:
        return self.cell * np.arange(self.ny + 1)

    @property
    def x_centres(self) -> np.ndarray:
        return self.x0 + self.cell * (np.arange(self.nx) + 0.5)

    @property
    def y_centres(self) -> np.ndarray:
        return self.cell * (np.arange(self.ny) + 0.5)

    @property
    def gravity(self) -> tuple:
        """(g sin(theta), -g cos(theta), 0) [m/s^2] in the bed frame."""
        return (self.g * math.sin(self.theta), -self.g * math.cos(self.theta), 0.0)

    @property
    def rho_air(self) -> float:
        return AIR_DENSITY_RATIO * self.rho

    @property
    def n_cells(self) -> int:
        return self.nx * self.ny
