"""Parameters (frozen, validated dataclasses) and particle state (structure of arrays).

Units are SI throughout: lengths in m, velocities in m/s, densities in kg/m^3, a 2D
"mass" in kg per metre of depth (``rho0 * dp^2``), pressures in Pa.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from analytic import HerschelBulkley
from analytic.validation import positive, real_number

from .kernels import get_kernel

__all__ = ["SPHParameters", "Wall", "FluidState", "MOMENTUM_FORMS", "GRADIENT_CORRECTIONS",
           "VISCOUS_INTEGRATIONS", "IMPLICIT_SOLVERS", "WALL_MODELS", "DUMMY_MIRRORS", "INITIAL_DENSITIES",
           "NO_SLIP_EXTRAPOLATIONS",
           "validate_positions"]

MOMENTUM_FORMS = ("eq12", "eq14")
GRADIENT_CORRECTIONS = ("off", "strain_rate", "stress")
VISCOUS_INTEGRATIONS = ("explicit", "implicit")
WALL_MODELS = ("repulsive", "dummy")
DUMMY_MIRRORS = ("linear", "adami")
INITIAL_DENSITIES = ("reference", "hydrostatic")
NO_SLIP_EXTRAPOLATIONS = ("linear", "quadratic")
IMPLICIT_SOLVERS = ("cg", "pairwise")


def _pair(name: str, value) -> tuple[float, float]:
    try:
        a, b = value
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a pair (x0, x1), got {value!r}") from None
    a, b = real_number(f"{name}[0]", a), real_number(f"{name}[1]", b)
    if not b > a:
        raise ValueError(f"{name} must satisfy x0 < x1, got {value!r}")
    return (a, b)


@dataclass(frozen=True)
class SPHParameters:
    """Everything the solver needs, validated at construction (ValueError naming the field).

    Fields
    ------
    dp : fluid particle spacing [m].
    rho0 : reference density of eq. (15) [kg/m^3].
    rheology : :class:`analytic.HerschelBulkley` law (Newtonian water: ``newtonian(1e-3)``).
    B : Papanastasiou parameter of eq. (16) [s] (paper: 10 s).
    sound_speed : artificial sound speed c of eq. (15) [m/s]; or give ``u_ref`` and
        ``mach`` and c = u_ref / mach (paper: Ma = 0.2).
    gravity : body force per unit mass (gx, gy) [m/s^2]; on a slope use the bed-aligned
        frame, e.g. ``(g sin(theta), -g cos(theta))``.
    momentum : ``"eq12"`` (symmetric pressure + Cleary/Monaghan viscous term with eq. 13)
        or ``"eq14"`` (divergence of the full stress tensor).
    kernel : name in :data:`sph2d.kernels.KERNELS` (default ``"wendland_c2"``).
    h_factor : smoothing length h = h_factor * dp (default 1.3); support radius 2 h.
    cfl : the CFL number of eq. (19), in (0, 1] (paper: 0.5).
    beta : ratio of fluid to boundary-particle spacing (paper: 3).
    boundary_stiffness : K_b of eq. (18) [m^2/s^2] (paper: g H_g).
    periodic_x, periodic_y : ``None`` or the periodic interval (x0, x1) [m].
    domain : (xmin, xmax, ymin, ymax) [m]; a particle leaving it stops the run. ``None``:
        the bounding box of the initial particles grown by 20 h on each side.
    viscous_dt_factor : the 0.1 of eq. (19)'s viscous limit (exposed so that a test can
        run above the limit and see the instability; keep 0.1 otherwise).
    artificial_viscosity : Monaghan's alpha (default 0 = the paper); only for
        Newtonian benchmarks that need it.
    max_density_deviation : a run stops when max |rho - rho0| / rho0 exceeds it.
    gradient_correction : Bonet & Lok (1999) kernel-gradient correction, a departure from
        the paper (see :mod:`sph2d.equations`): ``"off"`` (the paper's plain sums);
        ``"strain_rate"``: the velocity gradient (strain rate, viscosity, eq. 14's stress)
        is corrected, exact for linear fields; ``"stress"`` (default): that, and with
        eq. (14) the divergence of the deviatoric stress uses the pair-averaged corrected
        kernel gradient (still antisymmetric: momentum conserved to round-off). With
        eq. (12) ``"stress"`` is the same as ``"strain_rate"``.
    morris_fraction : with eq. (14), the fraction in [0, 1] of div(eta grad v) taken from
        Morris et al. (1997)'s compact velocity-difference operator instead of eq. (14)'s
        two-pass sum (0 = the paper); damps the particle-row zig-zag that the two-pass sum
        cannot see (see :func:`sph2d.equations.momentum_eq14`). Ignored by eq. (12).
    wall_stress_form : with eq. (12), take the fluid-wall viscous term in eq. (14)'s
        stress form (the wall particle's own stress, :func:`sph2d.boundaries.wall_stress`)
        instead of eq. (12)'s Cleary form (default False = the paper). A departure, for
        thin layers over a single boundary line: a particle floating where eq. (18)'s
        repulsion balances its weight (~1.6 dp above the line) receives only 0.08-0.18 of
        the wall shear stress eta u / d through the Cleary form (laigle-a, dp = 3-8 mm).
        Always the stress form with eq. (14).
    viscous_integration : ``"explicit"`` (default, the paper: the whole momentum equation
        in the Verlet kick, time step limited by eq. 19's viscous term) or ``"implicit"``
        (a departure, :mod:`sph2d.implicit`): the pairwise viscous terms backward in time,
        the rest explicit; eq. (19)'s viscous limit no longer applies, the acoustic and
        boundary limits do.
    implicit_solver : with ``"implicit"``, ``"cg"`` (backward Euler on the whole pair
        operator by conjugate gradients) or ``"pairwise"`` (Litvinov et al. 2010 pair
        splitting, forward and backward sweep).
    viscous_corrector : Picard corrector passes of the implicit step (default 1): after
        a solve, the viscosity is re-evaluated from the new velocities and the solve
        repeated (measured on laigle-a at dp = 8 mm from one relaxed state: the gauge peak
        at 0.5 m 3.7 % from the explicit run without it, 0.6 % with it; +41 % cost per step).
    implicit_theta : the theta of the implicit viscous step, in [0.5, 1]: 1 (default) is
        backward Euler (first order in time, L-stable: the stiff plug modes are damped in one
        step); 0.5 is Crank-Nicolson (second order: an HB channel start-up at 46x the explicit
        limit within 0.03 % of the explicit run, against 2.9 % for backward Euler; but the
        stiff plug modes are only neutrally damped: a jittered material-A box at rest keeps
        2-3x backward Euler's residual kinetic energy, growing 1-2 % over 1500 steps at
        B = 100-1000 s; see :mod:`sph2d.implicit`).
    implicit_tolerance : conjugate gradients stop at ||r||_M <= tolerance ||b||_M
        (mass-weighted norms; default 1e-6).
    implicit_max_iterations : conjugate-gradient iterations before the step fails
        (default 2000).
    wall_model : ``"repulsive"`` (default, the paper: eq. 18's Monaghan-Kajtar force, walls
        as lines at dp/beta or rows with a Morris no-slip surface) or ``"dummy"`` (a
        departure: Adami, Hu & Adams 2012 dummy particles, several rows at spacing dp behind
        the wall surface, with the fluid's pressure and mirrored velocity extrapolated onto
        them; no eq. 18 force, ``boundary_stiffness`` and the boundary dt limit unused;
        :func:`sph2d.boundaries.dummy_wall_fields`).
    dummy_mirror : the dummy walls' mirrored velocity: ``"linear"`` (default; where a wall
        has a no-slip surface, each fluid velocity is extrapolated through it by the ratio of
        the distances, so that a linear shear is continued exactly; Adami's elsewhere) or
        ``"adami"`` (Adami et al.'s 2 v_wall - <v_f> everywhere).
    no_slip_extrapolation : the velocity that the wall particles behind a no-slip surface
        carry into the viscous terms: ``"linear"`` (default; repulsive walls: Morris et al.
        1997, each fluid velocity mirrored through the surface by the ratio of the distances,
        pair by pair, and the wall's stress from a one-sided sum; dummy walls: as
        ``dummy_mirror``) or ``"quadratic"`` (a departure, both wall models: each wall particle
        takes the value at its depth, and the gradient there, of a quadratic in the distance
        from the surface, zero on it, fitted to its fluid neighbours;
        :func:`sph2d.boundaries.quadratic_wall_fields`). Wall particles without a no-slip
        surface are not touched.
    density_diffusion : delta of the delta-SPH density diffusion in continuity (Molteni &
        Colagrossi 2009 with Antuono et al. 2010's renormalised density gradients; default 0
        = the paper's eq. 11; 0.1 is the usual value; :func:`sph2d.equations.density_diffusion`).
    shifting : coefficient A of particle shifting after each step (Lind et al. 2012 with
        Skillen et al. 2013's delta r = -A h |v| dt grad C, a departure; default 0 = none, the
        paper's; 2 is usual, at most 10; :mod:`sph2d.shifting`).
    initial_density : where :meth:`sph2d.Simulation.relax` starts its damped steps from:
        ``"reference"`` (default, the paper: the fluid as built, at rho0 unless densities
        were given) or ``"hydrostatic"`` (a departure: each particle at the density of
        eq. 15 for the weight of the fluid above it in its column,
        :func:`sph2d.cases.hydrostatic_densities`). Damping alone needs a pseudo-time of
        several acoustic periods of the fluid body, independent of dp, so a fixed number of
        damped steps relaxes less at finer dp.
    """

    dp: float
    rho0: float
    rheology: HerschelBulkley
    B: float = 10.0
    sound_speed: float | None = None
    u_ref: float | None = None
    mach: float = 0.2
    gravity: tuple[float, float] = (0.0, -9.81)
    momentum: str = "eq12"
    kernel: str = "wendland_c2"
    h_factor: float = 1.3
    cfl: float = 0.5
    beta: float = 3.0
    boundary_stiffness: float = 0.0
    periodic_x: tuple[float, float] | None = None
    periodic_y: tuple[float, float] | None = None
    domain: tuple[float, float, float, float] | None = None
    viscous_dt_factor: float = 0.1
    artificial_viscosity: float = 0.0
    max_density_deviation: float = 0.2
    gradient_correction: str = "stress"
    morris_fraction: float = 1.0
    wall_stress_form: bool = False
    viscous_integration: str = "explicit"
    implicit_solver: str = "cg"
    viscous_corrector: int = 1
    implicit_theta: float = 1.0
    implicit_tolerance: float = 1e-6
    implicit_max_iterations: int = 2000
    wall_model: str = "repulsive"
    dummy_mirror: str = "linear"
    no_slip_extrapolation: str = "linear"
    density_diffusion: float = 0.0
    shifting: float = 0.0
    initial_density: str = "reference"

    def __post_init__(self) -> None:
        s = object.__setattr__
        s(self, "dp", positive("dp (particle spacing, m)", self.dp))
        s(self, "rho0", positive("rho0 (reference density, kg/m^3)", self.rho0))
        if not isinstance(self.rheology, HerschelBulkley):
            raise ValueError(f"rheology must be an analytic.HerschelBulkley, got {self.rheology!r}")
        if self.rheology.tau_c == 0.0 and self.rheology.n < 1.0:
            raise ValueError(f"rheology {self.rheology!r}: a power law with n < 1 and no yield stress has "
                             "infinite viscosity at rest (eq. 16 regularises only tau_c); give tau_c > 0 or n >= 1")
        s(self, "B", positive("B (Papanastasiou parameter, s)", self.B))
        if self.sound_speed is not None:
            s(self, "sound_speed", positive("sound_speed (m/s)", self.sound_speed))
        else:
            if self.u_ref is None:
                raise ValueError("give sound_speed, or u_ref and mach (c = u_ref / mach)")
            s(self, "u_ref", positive("u_ref (reference velocity, m/s)", self.u_ref))
            s(self, "mach", positive("mach", self.mach))
            s(self, "sound_speed", self.u_ref / self.mach)
        try:
            gx, gy = self.gravity
        except (TypeError, ValueError):
            raise ValueError(f"gravity must be a pair (gx, gy) in m/s^2, got {self.gravity!r}") from None
        g = (real_number("gravity[0] (m/s^2)", gx), real_number("gravity[1] (m/s^2)", gy))
        s(self, "gravity", g)
        if self.momentum not in MOMENTUM_FORMS:
            raise ValueError(f"momentum must be one of {MOMENTUM_FORMS}, got {self.momentum!r}")
        get_kernel(self.kernel)
        s(self, "h_factor", positive("h_factor", self.h_factor))
        cfl = real_number("cfl", self.cfl)
        if not 0.0 < cfl <= 1.0:
            raise ValueError(f"cfl must lie in (0, 1], got {self.cfl!r}")
        s(self, "cfl", cfl)
        s(self, "beta", positive("beta (fluid/boundary spacing ratio)", self.beta))
        kb = real_number("boundary_stiffness (K_b, m^2/s^2)", self.boundary_stiffness)
        if kb < 0.0:
            raise ValueError(f"boundary_stiffness (K_b, m^2/s^2) must be >= 0, got {kb!r}")
        s(self, "boundary_stiffness", kb)
        for name in ("periodic_x", "periodic_y"):
            value = getattr(self, name)
            if value is not None:
                value = _pair(name, value)
                if value[1] - value[0] < 3.0 * self.support_radius:
                    raise ValueError(f"{name} length must be >= 3 support radii "
                                     f"({3 * self.support_radius:g} m), got {value!r}")
                s(self, name, value)
        if self.domain is not None:
            try:
                x0, x1, y0, y1 = self.domain
            except (TypeError, ValueError):
                raise ValueError(f"domain must be (xmin, xmax, ymin, ymax), got {self.domain!r}") from None
            _pair("domain x", (x0, x1))
            _pair("domain y", (y0, y1))
            s(self, "domain", tuple(float(c) for c in self.domain))
        s(self, "viscous_dt_factor", positive("viscous_dt_factor", self.viscous_dt_factor))
        alpha = real_number("artificial_viscosity", self.artificial_viscosity)
        if alpha < 0.0:
            raise ValueError(f"artificial_viscosity must be >= 0, got {alpha!r}")
        s(self, "artificial_viscosity", alpha)
        s(self, "max_density_deviation", positive("max_density_deviation", self.max_density_deviation))
        fraction = real_number("morris_fraction", self.morris_fraction)
        if not 0.0 <= fraction <= 1.0:
            raise ValueError(f"morris_fraction must lie in [0, 1], got {self.morris_fraction!r}")
        s(self, "morris_fraction", fraction)
        if not isinstance(self.wall_stress_form, bool):
            raise ValueError(f"wall_stress_form must be True or False, got {self.wall_stress_form!r}")
        if self.viscous_integration not in VISCOUS_INTEGRATIONS:
            raise ValueError(f"viscous_integration must be one of {VISCOUS_INTEGRATIONS}, "
                             f"got {self.viscous_integration!r}")
        if self.implicit_solver not in IMPLICIT_SOLVERS:
            raise ValueError(f"implicit_solver must be one of {IMPLICIT_SOLVERS}, got {self.implicit_solver!r}")
        for name in ("viscous_corrector", "implicit_max_iterations"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
                raise ValueError(f"{name} must be an integer >= 0, got {value!r}")
            s(self, name, int(value))
        if self.implicit_max_iterations < 1:
            raise ValueError(f"implicit_max_iterations must be >= 1, got {self.implicit_max_iterations!r}")
        theta = real_number("implicit_theta", self.implicit_theta)
        if not 0.5 <= theta <= 1.0:
            raise ValueError(f"implicit_theta must lie in [0.5, 1], got {self.implicit_theta!r}")
        s(self, "implicit_theta", theta)
        if self.implicit_solver == "pairwise" and theta != 1.0:
            raise ValueError("implicit_theta != 1 needs implicit_solver = 'cg' (the pairwise "
                             "splitting is backward Euler per pair)")
        tolerance = positive("implicit_tolerance", self.implicit_tolerance)
        if not tolerance < 1.0:
            raise ValueError(f"implicit_tolerance must lie in (0, 1), got {self.implicit_tolerance!r}")
        s(self, "implicit_tolerance", tolerance)
        if self.wall_model not in WALL_MODELS:
            raise ValueError(f"wall_model must be one of {WALL_MODELS}, got {self.wall_model!r}")
        if self.dummy_mirror not in DUMMY_MIRRORS:
            raise ValueError(f"dummy_mirror must be one of {DUMMY_MIRRORS}, got {self.dummy_mirror!r}")
        if self.no_slip_extrapolation not in NO_SLIP_EXTRAPOLATIONS:
            raise ValueError(f"no_slip_extrapolation must be one of {NO_SLIP_EXTRAPOLATIONS}, "
                             f"got {self.no_slip_extrapolation!r}")
        delta = real_number("density_diffusion", self.density_diffusion)
        if not 0.0 <= delta <= 1.0:
            raise ValueError(f"density_diffusion (delta) must lie in [0, 1], got {self.density_diffusion!r}")
        s(self, "density_diffusion", delta)
        shifting = real_number("shifting", self.shifting)
        if not 0.0 <= shifting <= 10.0:
            raise ValueError(f"shifting (coefficient A) must lie in [0, 10], got {self.shifting!r}")
        s(self, "shifting", shifting)
        if self.initial_density not in INITIAL_DENSITIES:
            raise ValueError(f"initial_density must be one of {INITIAL_DENSITIES}, got {self.initial_density!r}")
        if self.gradient_correction not in GRADIENT_CORRECTIONS:
            raise ValueError(f"gradient_correction must be one of {GRADIENT_CORRECTIONS}, "
                             f"got {self.gradient_correction!r}")

    @property
    def h(self) -> float:
        """Smoothing length h = h_factor * dp [m]."""
        return self.h_factor * self.dp

    @property
    def support_radius(self) -> float:
        return get_kernel(self.kernel).support_radius(self.h)

    @property
    def particle_mass(self) -> float:
        """Default fluid particle mass rho0 dp^2 [kg/m]."""
        return self.rho0 * self.dp * self.dp


def validate_positions(name: str, positions, allow_empty: bool = False) -> np.ndarray:
    """(N, 2) float array, finite, or a ValueError naming ``name``."""
    x = np.array(positions, dtype=float, copy=True)
    if x.ndim != 2 or x.shape[1] != 2:
        raise ValueError(f"{name} must have shape (N, 2), got {x.shape}")
    if x.shape[0] == 0 and not allow_empty:
        raise ValueError(f"{name} is empty: at least one particle is needed")
    bad = np.flatnonzero(~np.isfinite(x).all(axis=1))
    if bad.size:
        raise ValueError(f"{name} has non-finite values at particle {bad[0]}: {x[bad[0]]}")
    return x


@dataclass
class Wall:
    """A set of boundary particles with one rigid velocity (movable, removable: the gate).

    ``positions`` (M, 2) [m], ``velocity`` (vx, vy) [m/s] (the particles move with it),
    ``particle_volume`` [m^2] the area each wall particle stands for in the SPH sums
    (mass = rho0 * volume, density rho0). ``None``: ``dp * dp / beta`` -- a single line
    at spacing dp/beta representing one fluid layer of thickness dp.

    ``no_slip_surface``: ``None`` (the paper: the wall particles' own velocity enters the
    viscous sums), or ``(point, normal)`` of the straight wall surface, the normal
    pointing into the fluid. Then, for a wall particle at distance d_w behind the surface
    and a fluid particle at d_i in front of it, the relative velocity in the viscous
    terms is multiplied by min(1.5, 1 + d_w / d_i) -- Morris, Fox & Zhu (1997)'s
    extrapolated wall velocity, which puts the no-slip point on the surface. A departure
    from the paper, useful with several layers of wall particles (it does nothing for a
    single line on the surface, d_w = 0).
    """

    name: str
    positions: np.ndarray
    velocity: tuple[float, float] = (0.0, 0.0)
    particle_volume: float | None = None
    no_slip_surface: tuple | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"Wall name must be a non-empty string, got {self.name!r}")
        self.positions = validate_positions(f"Wall {self.name!r} positions", self.positions)
        v = np.asarray(self.velocity, dtype=float)
        if v.shape != (2,) or not np.isfinite(v).all():
            raise ValueError(f"Wall {self.name!r} velocity must be a finite pair, got {self.velocity!r}")
        self.velocity = (float(v[0]), float(v[1]))
        if self.particle_volume is not None:
            self.particle_volume = positive(f"Wall {self.name!r} particle_volume (m^2)", self.particle_volume)
        if self.no_slip_surface is not None:
            try:
                point, normal = self.no_slip_surface
                point = np.asarray(point, dtype=float).reshape(2)
                normal = np.asarray(normal, dtype=float).reshape(2)
            except (TypeError, ValueError):
                raise ValueError(f"Wall {self.name!r} no_slip_surface must be (point, normal), "
                                 f"got {self.no_slip_surface!r}") from None
            length = float(np.hypot(*normal))
            if not (np.isfinite(point).all() and np.isfinite(normal).all() and length > 0.0):
                raise ValueError(f"Wall {self.name!r} no_slip_surface needs a finite point and a "
                                 f"non-zero normal, got {self.no_slip_surface!r}")
            self.no_slip_surface = (tuple(point), tuple(normal / length))

    def translated(self, offset, name: str | None = None) -> "Wall":
        """A copy moved rigidly by ``offset`` (dx, dy) [m]: positions and the no-slip
        surface's point move together; velocity and particle volume are kept."""
        offset = np.asarray(offset, dtype=float).reshape(2)
        surface = self.no_slip_surface
        if surface is not None:
            surface = (tuple(np.asarray(surface[0]) + offset), surface[1])
        return Wall(self.name if name is None else name, self.positions + offset, self.velocity,
                    self.particle_volume, surface)


@dataclass
class FluidState:
    """Fluid particles as a structure of arrays.

    The arrays are kept sorted by cell (for memory locality) and so permuted each step;
    ``ids`` holds each particle's original index (``Simulation.snapshot()`` returns the
    arrays in original order). Derived fields (p, eta, shear_rate, div_v) are those of
    the last force evaluation.
    """

    x: np.ndarray            # (N, 2) positions [m]
    v: np.ndarray            # (N, 2) velocities [m/s]
    rho: np.ndarray          # (N,) density [kg/m^3]
    mass: np.ndarray         # (N,) mass [kg/m]
    ids: np.ndarray          # (N,) original index
    drho_dt: np.ndarray = field(default=None)       # (N,) last continuity rate [kg/m^3/s]
    acceleration: np.ndarray = field(default=None)  # (N, 2) last acceleration [m/s^2]
    p: np.ndarray = field(default=None)             # (N,) pressure eq. (15) [Pa]
    eta: np.ndarray = field(default=None)           # (N,) viscosity eq. (16) [Pa s]
    shear_rate: np.ndarray = field(default=None)    # (N,) gamma_dot [1/s]
    strain_rate: np.ndarray = field(default=None)   # (N, 3) D_xx, D_xy, D_yy [1/s]
    div_v: np.ndarray = field(default=None)         # (N,) velocity divergence [1/s]

    @property
    def n(self) -> int:
        return self.x.shape[0]
