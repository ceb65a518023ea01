"""The time loop, read like the paper's algorithm.

Each step: find neighbours -> strain rate & viscosity -> forces -> time step -> advance
(see :meth:`Simulation.step` and :mod:`sph2d.integrator` for the position-Verlet detail).
"""
from __future__ import annotations

import logging
import math
import time

import numpy as np

from . import boundaries, equations, implicit, integrator, neighbours, shifting
from .boundaries import WallSet
from .cases import hydrostatic_densities
from .kernels import get_kernel, kernel_value
from .state import FluidState, SPHParameters, Wall, validate_positions

__all__ = ["Simulation", "SimulationUnstable"]

_REASONS = {1: "a non-finite value", 2: "a density deviation beyond max_density_deviation",
            3: "a particle leaving the domain"}


LOGGER = logging.getLogger("sph2d")
"""What a run decides (relaxation, walls removed) at INFO level; silent unless configured
(the command lines send it to ``run.log``)."""

_STATE_FIELDS = ("x", "v", "rho", "mass", "ids", "drho_dt", "acceleration", "p", "eta",
                 "shear_rate", "strain_rate", "div_v")
_DT_LIMITS = ("acoustic", "viscous", "boundary")


WALL_OVERLAP_FRACTION = 0.25
"""A fluid particle closer than this fraction of dp to a wall particle is an input error
(lattices start dp/2 or more from the walls; the boundary force eq. (18) would blow up)."""


def _check_fluid_clear_of_walls(fluid_x, walls, dp) -> None:
    """Refuse a set-up whose fluid overlaps a wall (periodic images are not considered)."""
    if walls.n == 0 or fluid_x.shape[0] == 0:
        return
    from scipy.spatial import cKDTree

    distance, nearest = cKDTree(walls.x).query(fluid_x)
    k = int(np.argmin(distance))
    if distance[k] < WALL_OVERLAP_FRACTION * dp:
        sizes = np.cumsum([len(w.positions) for w in walls.walls.values()])
        name = list(walls.walls)[int(np.searchsorted(sizes, nearest[k], side="right"))]
        raise ValueError(f"fluid particle {k} at {fluid_x[k]} lies {distance[k]:.3g} m from a "
                         f"particle of wall {name!r} at {walls.x[nearest[k]]}, closer than "
                         f"dp/4 = {WALL_OVERLAP_FRACTION * dp:.3g} m: the fluid overlaps the wall "
                         "(move the fluid or the wall)")


class _ProgressBar:
    """tqdm bar in simulated seconds, with dt, steps/s and the ETA tqdm computes."""

    def __init__(self, sim, t_end):
        from tqdm import tqdm
        self.sim, self.start_step, self.start = sim, sim.step_count, time.perf_counter()
        self.bar = tqdm(total=t_end - sim.time, unit="s", desc="sph2d", unit_scale=False,
                        bar_format="{l_bar}{bar}| {n:.4g}/{total:.4g} s [{elapsed}<{remaining}{postfix}]")
        self.last_postfix = 0.0

    def update(self, dt):
        self.bar.update(dt)
        now = time.perf_counter()
        if now - self.last_postfix > 0.5:
            rate = (self.sim.step_count - self.start_step) / max(now - self.start, 1e-9)
            self.bar.set_postfix_str(f"dt={dt:.2e} s ({self.sim.binding_limit}), {rate:.0f} steps/s",
                                     refresh=False)
            self.last_postfix = now

    def close(self):
        self.bar.close()


class SimulationUnstable(RuntimeError):
    """Raised when a step produces NaN, too large a density deviation or an escaped
    particle. Attributes ``time``, ``step``, ``particle`` (original index), ``position``;
    the simulation keeps the last good state."""

    def __init__(self, message, time, step, particle, position):
        super().__init__(message)
        self.time, self.step, self.particle, self.position = time, step, particle, position


class Simulation:
    """A weakly-compressible SPH run of one fluid with walls.

    ``Simulation(params, fluid_positions, walls=[...], fluid_velocities=None,
    fluid_densities=None, fluid_masses=None)``; the fluid starts at rho0 (or the given
    densities) with mass rho0 dp^2 (or the given masses).
    """

    def __init__(self, params: SPHParameters, fluid_positions, walls=(), fluid_velocities=None,
                 fluid_densities=None, fluid_masses=None, record_diagnostics: bool = True):
        if not isinstance(params, SPHParameters):
            raise ValueError(f"params must be an SPHParameters, got {type(params).__name__}")
        self.params = params
        x = validate_positions("fluid_positions", fluid_positions)
        n = x.shape[0]
        v = np.zeros((n, 2)) if fluid_velocities is None else validate_positions("fluid_velocities", fluid_velocities)
        if v.shape != x.shape:
            raise ValueError(f"fluid_velocities must have shape {x.shape}, got {v.shape}")
        rho = np.full(n, params.rho0) if fluid_densities is None else np.array(fluid_densities, dtype=float)
        if rho.shape != (n,) or not np.isfinite(rho).all() or (rho <= 0.0).any():
            raise ValueError("fluid_densities must be N finite positive values (kg/m^3)")
        mass = np.full(n, params.particle_mass) if fluid_masses is None else np.array(fluid_masses, dtype=float)
        if mass.shape != (n,) or not np.isfinite(mass).all() or (mass <= 0.0).any():
            raise ValueError("fluid_masses must be N finite positive values (kg/m)")
        walls = list(walls)
        for wall in walls:
            if not isinstance(wall, Wall):
                raise ValueError(f"walls must be Wall objects, got {type(wall).__name__}")
        if params.no_slip_extrapolation == "quadratic" and not any(w.no_slip_surface for w in walls):
            raise ValueError("no_slip_extrapolation = 'quadratic' fits the velocity behind a wall's "
                             "no_slip_surface, and no wall here has one: it would change nothing "
                             "(give the walls a no_slip_surface, or use 'linear')")
        self.walls = WallSet(walls, params.rho0, params.dp, params.beta)

        self.kernel = get_kernel(params.kernel)
        self.h = params.h
        self.support = self.kernel.support_radius(self.h)
        self._kernel_at_dp = kernel_value(params.dp, self.h, self.kernel.code)   # W(dp), shifting's tensile term
        all_x = np.concatenate([x, self.walls.x])
        if params.domain is None:
            margin = 20.0 * self.h
            self.domain = (all_x[:, 0].min() - margin, all_x[:, 0].max() + margin,
                           all_x[:, 1].min() - margin, all_x[:, 1].max() + margin)
        else:
            self.domain = params.domain
        xmin, xmax, ymin, ymax = self.domain
        if params.periodic_x is not None:
            xmin, xmax = params.periodic_x
        if params.periodic_y is not None:
            ymin, ymax = params.periodic_y
        self.bounds = (xmin, xmax, ymin, ymax)
        for label, pts in (("fluid particle", x), ("wall particle", self.walls.x)):
            outside = np.flatnonzero((pts[:, 0] < xmin) | (pts[:, 0] > xmax) |
                                     (pts[:, 1] < ymin) | (pts[:, 1] > ymax))
            if outside.size:
                k = outside[0]
                raise ValueError(f"{label} {k} at {pts[k]} lies outside the domain "
                                 f"(xmin, xmax, ymin, ymax) = {self.bounds}")
        _check_fluid_clear_of_walls(x, self.walls, params.dp)
        self.grid = neighbours.CellGrid.build(self.bounds, self.support, params.periodic_x, params.periodic_y)
        g = self.grid
        self._periodic = (g.periodic_x, g.x0, g.length_x, g.periodic_y, g.y0, g.length_y)

        self.implicit = params.viscous_integration == "implicit"
        self._diffusion = None          # delta-SPH rate of the last evaluation (density_diffusion > 0)
        self._shift_gradient = None     # particle shifting's grad C of the last evaluation (shifting > 0)
        self.implicit_iterations = 0     # of the last implicit viscous solve (1 for the pairwise sweeps)
        self.fluid = FluidState(x=x, v=v, rho=rho, mass=mass, ids=np.arange(n))
        self.fluid_pairs = neighbours.PairList(30 * n)
        self.wall_pairs = neighbours.PairList(10 * n)
        self.time = 0.0
        self.step_count = 0
        self._relax_step = 0
        self.record_diagnostics = record_diagnostics
        self._diagnostics = {k: [] for k in ("time", "dt", "kinetic_energy", "total_mass",
                                             "momentum_x", "momentum_y", "max_speed",
                                             "max_density_deviation")}
        self._evaluate_state()
        self._record(0.0)

    # ------------------------------------------------------------------ physics
    def _evaluate_state(self):
        """Force evaluation at the current state: rates for the first mid-point prediction,
        fields for output, and the next time step."""
        fluid = self._sorted(self.fluid.x, self.fluid)
        self._evaluate(fluid, fluid.x, fluid.v, fluid.rho)
        fluid.drho_dt = self._continuity(fluid.v, fluid.mass)
        self.fluid = fluid

    def _sorted(self, x_at, fluid):
        """Counting sort by the cells of positions ``x_at``: a permuted copy of ``fluid``."""
        g = self.grid
        order, self._cell_start = neighbours.sort_by_cell(x_at, g.x0, g.y0, g.cell_x, g.cell_y, g.nx, g.ny)
        self._order = order
        return FluidState(x=fluid.x[order], v=fluid.v[order], rho=fluid.rho[order],
                          mass=fluid.mass[order], ids=fluid.ids[order],
                          drho_dt=None if fluid.drho_dt is None else fluid.drho_dt[order],
                          acceleration=None if fluid.acceleration is None else fluid.acceleration[order])

    def _wall_cells(self):
        g = self.grid
        walls = self.walls
        if walls.sorted_for is not g:
            order, walls.cell_start = neighbours.sort_by_cell(walls.x, g.x0, g.y0, g.cell_x, g.cell_y, g.nx, g.ny)
            walls.sorted_x = np.ascontiguousarray(walls.x[order])
            walls.sorted_v = np.ascontiguousarray(walls.v[order])
            walls.sorted_mass = walls.mass[order]
            walls.sorted_volume = walls.volume[order]
            walls.sorted_normal = np.ascontiguousarray(walls.normal[order])
            walls.sorted_depth = walls.depth[order]
            walls.sorted_for = g
        return walls

    def _evaluate(self, fluid, x, v, rho):
        """Neighbours -> strain rate & viscosity -> forces -> time-step limits, at (x, v, rho)
        (arrays in the sorted order of ``fluid``); stores rates and fields on ``fluid``."""
        P, g = self.params, self.grid
        n = x.shape[0]
        h, code, support = self.h, self.kernel.code, self.support
        # 1. neighbours, and (fused into the same pass) the fluid part of the velocity gradient
        grad_v = np.empty((n, 4))
        neighbours.find_fluid_pairs(self.fluid_pairs, g, x, self._cell_start, h, code, support, v, rho, fluid.mass,
                                    grad_v)
        fp = self.fluid_pairs
        walls = self._wall_cells()
        wp = self.wall_pairs
        if walls.n:
            neighbours.find_wall_pairs(wp, g, x, walls.sorted_x, walls.cell_start, h, code, support)
        else:
            wp.reserve(np.zeros(n, np.int64))
        # dummy walls (Adami et al. 2012): pressure, density and mirrored velocity from the fluid
        wall_v, wall_depth = self._wall_fields(x, v, rho)
        # 2. the strain rate (walls added), then eq. (15) and (16) per particle
        if wp.count:
            boundaries.wall_velocity_gradient(wp.offsets, wp.first, wp.second, wp.rx, wp.ry, wp.f, v,
                                             wall_v, walls.sorted_volume, walls.sorted_normal,
                                             wall_depth, grad_v)
        inverse = np.empty((0, 3))       # Bonet-Lok M_i^-1 (none: the paper's plain sums)
        if P.gradient_correction != "off" or P.density_diffusion > 0.0 or P.shifting > 0.0:
            moment = np.empty((n, 3))
            equations.gradient_moment(fp, rho, fluid.mass, moment)
            fluid_moment = moment.copy()
            if wp.count:
                boundaries.wall_gradient_moment(wp.offsets, wp.first, wp.second, wp.rx, wp.ry, wp.f,
                                                walls.sorted_volume, moment)
            # delta-SPH: dummy walls (a density of their own) take part, eq. (18) walls do not
            self._density_diffusion_rate(fluid, rho, moment if P.wall_model == "dummy" else fluid_moment)
            self._concentration_gradient(fluid, rho, moment)
        if P.gradient_correction != "off":
            inverse = np.empty((n, 3))
            equations.floored_inverse_moment(moment, equations.CORRECTION_MIN_EIGENVALUE, inverse)
            equations.correct_velocity_gradient(inverse, grad_v)      # L_i <- L_i M_i^-1
        self._inverse = inverse
        stress_inverse = inverse if P.gradient_correction == "stress" else np.empty((0, 3))
        fluid.p, fluid.eta, fluid.shear_rate = np.empty(n), np.empty(n), np.empty(n)
        fluid.strain_rate, fluid.div_v = np.empty((n, 3)), np.empty(n)
        law = P.rheology
        equations.particle_fields(grad_v, rho, P.rho0, P.sound_speed, law.tau_c, law.K, law.n, P.B,
                                  fluid.p, fluid.eta, fluid.shear_rate, fluid.strain_rate, fluid.div_v)
        # 3. forces: body force, momentum eq. (12) or (14), walls eq. (18) + no-slip
        acceleration = np.empty((n, 2))
        acceleration[:, 0] = P.gravity[0]
        acceleration[:, 1] = P.gravity[1]
        implicit_step = self.implicit
        if P.momentum == "eq12":
            dt_viscous = equations.momentum_eq12(fp, v, rho, fluid.mass, fluid.p, fluid.eta, h, P.sound_speed,
                                                 P.artificial_viscosity, P.viscous_dt_factor,
                                                 0.0 if implicit_step else 1.0, acceleration)
        else:
            dt_viscous = equations.momentum_eq14(fp, v, rho, fluid.mass, fluid.p, fluid.eta, fluid.strain_rate,
                                                 fluid.div_v, stress_inverse, grad_v, P.morris_fraction, h,
                                                 P.sound_speed, P.artificial_viscosity,
                                                 P.viscous_dt_factor, -1.0 if implicit_step else 0.0,
                                                 acceleration)
        dt_boundary = math.inf
        stress_form_walls = P.momentum == "eq14" or P.wall_stress_form
        wall_eta = np.zeros(walls.n)
        if wp.count:
            wall_tau, wall_grad = np.zeros((walls.n, 3)), np.zeros((walls.n, 4))
            if stress_form_walls:
                self._wall_stress(v, rho, fluid.mass, wall_v, wall_depth, wall_tau, wall_eta, wall_grad)
            dt_boundary, dt_wall_viscous = boundaries.wall_forces(
                wp.offsets, wp.first, wp.second, wp.rx, wp.ry, wp.f, v, rho, fluid.mass, fluid.eta,
                fluid.strain_rate, fluid.div_v, stress_inverse, grad_v, P.morris_fraction, wall_tau, wall_eta,
                wall_grad, wall_v, walls.sorted_mass, walls.sorted_normal,
                wall_depth, P.rho0, h, P.boundary_stiffness, P.beta, P.dp,
                P.viscous_dt_factor, stress_form_walls, implicit_step, P.wall_model == "repulsive", acceleration)
            dt_viscous = min(dt_viscous, dt_wall_viscous)
            if P.wall_model == "dummy":
                wall_p, wall_rho = self._dummy_walls
                boundaries.dummy_wall_pressure(wp.offsets, wp.second, wp.rx, wp.ry, wp.f, rho, P.rho0, P.sound_speed,
                                               wall_p, wall_rho, walls.sorted_volume, acceleration)
        fluid.acceleration = acceleration
        if implicit_step:      # the pair tensors of the backward-Euler viscous step (sph2d.implicit)
            self._viscous_system = self._implicit_system(fluid, rho, stress_inverse, wall_eta,
                                                         stress_form_walls)
        # 4. time step eq. (19) for the next step (the implicit path drops the viscous limit)
        self.dt_limits = {"acoustic": h / P.sound_speed, "viscous": dt_viscous, "boundary": dt_boundary}
        applied = dict(self.dt_limits)
        if implicit_step:
            applied["viscous"] = math.inf
        self.binding_limit = min(applied, key=applied.get)
        self.dt_next = integrator.stable_time_step(P.cfl, h, P.sound_speed, applied["viscous"], dt_boundary)

    def _wall_stress(self, v, rho, mass, wall_v, wall_depth, wall_tau, wall_eta, wall_grad):
        """Each wall particle's deviatoric stress, eta and gradient for eq. (14)'s wall terms:
        the one-sided estimate of :func:`sph2d.boundaries.wall_stress`, and for the no-slip
        wall particles of a quadratic fit (see :meth:`_wall_fields`) the fit's gradient."""
        P, walls, law = self.params, self.walls, self.params.rheology
        fitted = self._wall_fit_grad is not None
        if not (fitted and np.all(walls.sorted_depth > 0.0)):    # some wall particle needs its own sum
            boundaries.wall_stress(self.wall_pairs, walls.n, v, rho, mass, wall_v, walls.sorted_normal,
                                   wall_depth, law.tau_c, law.K, law.n, P.B, wall_tau, wall_eta, wall_grad)
        if fitted:
            boundaries.wall_stress_from_gradient(self._wall_fit_grad, walls.sorted_depth, law.tau_c, law.K,
                                                 law.n, P.B, wall_tau, wall_eta, wall_grad)

    def _implicit_system(self, fluid, rho, stress_inverse, wall_eta, stress_form_walls):
        """Pair tensors, neighbour rows and wall terms of the implicit viscous operator at
        the current viscosity (:mod:`sph2d.implicit`); the rows are the pair list's own
        (built once per search)."""
        P, fp, wp, walls = self.params, self.fluid_pairs, self.wall_pairs, self.walls
        n = fluid.mass.shape[0]
        form = implicit.CLEARY_FORM if P.momentum == "eq12" else implicit.MORRIS_FORM
        tensor = np.empty((fp.count, 3))
        implicit.fluid_viscous_tensors(fp.count, fp.first, fp.second, fp.rx, fp.ry, fp.f, rho, fluid.mass,
                                       fluid.eta, stress_inverse, self.h, form, tensor)
        wall_tensor = np.empty((wp.count, 3))
        wall_v = np.empty((wp.count, 2))
        if wp.count:
            implicit.wall_viscous_tensors(wp.count, wp.first, wp.second, wp.rx, wp.ry, wp.f, rho, fluid.eta,
                                          stress_inverse, wall_eta, walls.sorted_mass, walls.sorted_normal,
                                          self._wall_depth, P.rho0, self.h, stress_form_walls, wall_tensor)
            wall_v[:] = self._wall_viscous_velocity[wp.second[:wp.count]]
        diagonal, source = implicit.wall_rows(wp.offsets, wall_tensor, wall_v)
        system = {"tensor": tensor, "wall_tensor": wall_tensor, "wall_v": wall_v, "diagonal": diagonal,
                  "source": source}
        if P.implicit_solver == "cg":
            offsets, partner, pair = fp.rows(n)
            coef = implicit.row_coefficients(offsets, partner, pair, tensor, fluid.mass, form == implicit.MORRIS_FORM)
            system["rows"] = (offsets, partner, coef)
        return system

    def _correct_viscosity(self, fluid, x, v, rho):
        """Picard corrector: the viscosity re-evaluated from the velocities ``v`` (positions and
        densities of the step's mid-point, same pairs), and the implicit system rebuilt."""
        P, fp, wp, walls = self.params, self.fluid_pairs, self.wall_pairs, self.walls
        n = v.shape[0]
        grad_v = np.empty((n, 4))
        equations.velocity_gradient(fp, v, rho, fluid.mass, grad_v)
        wall_v, wall_depth = self._wall_fields(x, v, rho)
        if wp.count:
            boundaries.wall_velocity_gradient(wp.offsets, wp.first, wp.second, wp.rx, wp.ry, wp.f, v,
                                             wall_v, walls.sorted_volume, walls.sorted_normal,
                                             wall_depth, grad_v)
        if self._inverse.shape[0]:
            equations.correct_velocity_gradient(self._inverse, grad_v)
        law = P.rheology
        fields = [np.empty(n), np.empty(n), np.empty(n), np.empty((n, 3)), np.empty(n)]
        equations.particle_fields(grad_v, rho, P.rho0, P.sound_speed, law.tau_c, law.K, law.n, P.B, *fields)
        corrected = FluidState(x=x, v=v, rho=rho, mass=fluid.mass, ids=fluid.ids, eta=fields[1])
        stress_form_walls = P.momentum == "eq14" or P.wall_stress_form
        wall_eta = np.zeros(walls.n)
        if wp.count and stress_form_walls:
            self._wall_stress(v, rho, fluid.mass, wall_v, wall_depth, np.zeros((walls.n, 3)), wall_eta,
                              np.zeros((walls.n, 4)))
        stress_inverse = self._inverse if P.gradient_correction == "stress" else np.empty((0, 3))
        self._viscous_system = self._implicit_system(corrected, rho, stress_inverse, wall_eta, stress_form_walls)

    def _implicit_kick(self, fluid, previous_acceleration, dt, x_half, rho_half):
        """v_{n+1} of the implicit path: the explicit kick v* = v_n + dt a_explicit, then the
        implicit viscous step (warm-started from v_n + dt a_n), then the Picard corrector
        passes (viscosity re-evaluated at theta v_{n+1} + (1 - theta) v_n, solve repeated)."""
        n = fluid.n
        v_star, guess = np.empty((n, 2)), np.empty((n, 2))
        integrator.kick(fluid.v, fluid.acceleration, dt, 1.0, v_star)
        integrator.kick(fluid.v, previous_acceleration, dt, 1.0, guess)
        v_solved = self._implicit_solve(v_star, fluid.v, guess, dt, fluid.mass)
        theta = self.params.implicit_theta
        for _ in range(self.params.viscous_corrector):
            # the viscosity where the theta scheme evaluates the viscous term: at v_{n+1} for
            # backward Euler, at the mid-step velocity for Crank-Nicolson
            v_theta = v_solved if theta == 1.0 else theta * v_solved + (1.0 - theta) * fluid.v
            self._correct_viscosity(fluid, x_half, v_theta, rho_half)
            v_solved = self._implicit_solve(v_star, fluid.v, v_solved, dt, fluid.mass)
        return v_solved

    def _implicit_solve(self, v_star, v_old, guess, dt, mass):
        """The implicit viscous step from v* = v_n + dt a_explicit (v_old = v_n, used by
        theta < 1), starting the iterations from ``guess``."""
        P, system = self.params, self._viscous_system
        if P.implicit_solver == "pairwise":
            v = v_star.copy()
            wp, fp = self.wall_pairs, self.fluid_pairs
            implicit.pairwise_sweeps(self.grid.n_cells, self._cell_start, fp.offsets, fp.first,
                                     fp.second, system["tensor"], mass, wp.offsets, wp.first,
                                     system["wall_tensor"], system["wall_v"], dt, v)
            self.implicit_iterations = 1
            return v
        offsets, partner, coef = system["rows"]
        v = guess.copy()
        theta = P.implicit_theta
        rhs = v_star + dt * system["source"]
        if theta != 1.0:
            lv = np.empty_like(v_star)
            implicit.viscous_operator(offsets, partner, coef, system["diagonal"], v_old, lv)
            rhs += (1 - theta) * dt * lv
        iterations, residual = implicit.conjugate_gradient(
            offsets, partner, coef, mass, system["diagonal"], rhs, theta * dt,
            P.implicit_tolerance, P.implicit_max_iterations, v)
        if iterations < 0:
            raise SimulationUnstable(
                f"SPH run failed at t = {self.time:.6g} s (step {self.step_count + 1}): the implicit viscous "
                f"step's conjugate gradients did not reach the tolerance {P.implicit_tolerance:g} in "
                f"{P.implicit_max_iterations} iterations (relative residual {residual:.3g}, dt = {dt:.3g} s); "
                "raise implicit_max_iterations or use implicit_solver = 'pairwise'. The last good state "
                f"(t = {self.time:.6g} s) is kept.", self.time, self.step_count + 1, -1, None)
        self.implicit_iterations = iterations
        return v

    def _continuity(self, v, mass):
        """Eq. (11) on the current pair list with velocities v, plus the dummy walls and the
        density diffusion of the last evaluation (when enabled)."""
        fp, wp, walls = self.fluid_pairs, self.wall_pairs, self.walls
        drho_dt = np.empty(v.shape[0])
        equations.continuity(fp, v, mass, drho_dt)
        if self.params.wall_model == "dummy" and wp.count:
            boundaries.dummy_wall_continuity(wp.offsets, wp.second, wp.rx, wp.ry, wp.f, v, walls.sorted_v,
                                             self._dummy_walls[1], walls.sorted_volume, drho_dt)
        if self._diffusion is not None:
            drho_dt += self._diffusion
        return drho_dt

    def _wall_fields(self, x, v, rho):
        """(the wall velocities the viscous terms see, the Morris depths): the prescribed
        velocities and depths, or for dummy walls the mirrored velocities of
        :func:`sph2d.boundaries.dummy_wall_fields` (depth 0: no Morris factor), or with
        ``no_slip_extrapolation = "quadratic"`` the fitted velocities of
        :func:`sph2d.boundaries.quadratic_wall_fields` (depth 0 too; their gradients are kept
        for :meth:`_wall_stress`); also stores the dummy walls' pressure and density for the
        pressure term and continuity."""
        P, walls, wp = self.params, self.walls, self.wall_pairs
        no_slip = walls.sorted_depth > 0.0
        fitted = P.no_slip_extrapolation == "quadratic" and bool(np.any(no_slip))
        self._wall_fit_grad = None
        if fitted:
            fit_v, self._wall_fit_grad = np.empty((walls.n, 2)), np.empty((walls.n, 4))
            boundaries.quadratic_wall_fields(wp, walls.n, self.h, self.kernel.code, v, walls.sorted_v,
                                             walls.sorted_normal, walls.sorted_depth, fit_v, self._wall_fit_grad)
        if P.wall_model != "dummy":
            if fitted:   # the fitted velocities already continue the profile: no Morris factor on top
                self._wall_viscous_velocity, self._wall_depth = fit_v, np.zeros(walls.n)
                return fit_v, self._wall_depth
            self._wall_viscous_velocity, self._wall_depth = walls.sorted_v, walls.sorted_depth
            return walls.sorted_v, walls.sorted_depth
        wall_p, wall_rho, wall_v = np.empty(walls.n), np.empty(walls.n), np.empty((walls.n, 2))
        mirror_depth = walls.sorted_depth if P.dummy_mirror == "linear" else np.zeros(walls.n)
        boundaries.dummy_wall_fields(wp, walls.n, self.h, self.kernel.code, v, rho, P.rho0, P.sound_speed,
                                     P.gravity[0], P.gravity[1], walls.sorted_v, walls.sorted_normal, mirror_depth,
                                     wall_p, wall_rho, wall_v)
        if fitted:       # behind a no-slip surface the fit replaces the mirror; Adami's elsewhere
            wall_v[no_slip] = fit_v[no_slip]
        self._dummy_walls = (wall_p, wall_rho)
        self._wall_viscous_velocity, self._wall_depth = wall_v, np.zeros(walls.n)
        return wall_v, self._wall_depth

    def _concentration_gradient(self, fluid, rho, moment):
        """Particle shifting's grad C at the evaluation's positions and densities, fluid and
        wall particles (``self._shift_gradient``; None without shifting), and which particles
        are shifted (``self._shifted``: not at a free surface, found from the moment matrix
        with walls ``moment``, nor next to one or to the paper's walls)."""
        P, fp, wp, walls = self.params, self.fluid_pairs, self.wall_pairs, self.walls
        if P.shifting <= 0.0:
            self._shift_gradient = None
            return
        h, code, w_dp = self.h, self.kernel.code, self._kernel_at_dp
        gradient = np.empty((rho.shape[0], 2))
        shifting.concentration_gradient(fp, rho, fluid.mass, h, code, w_dp, gradient)
        if wp.count:
            shifting.wall_concentration_gradient(wp.offsets, wp.first, wp.second, wp.rx, wp.ry, wp.f,
                                                 walls.sorted_volume, h, code, w_dp, gradient)
        smallest = np.empty(rho.shape[0])
        shifting.smallest_eigenvalues(moment, smallest)
        near = np.empty(rho.shape[0], np.bool_)
        shifting.near_surface(fp, smallest, near)
        shifted = (smallest >= shifting.SURFACE_EIGENVALUE) & ~near   # not at a free surface, nor next to it
        if P.wall_model == "repulsive" and wp.count:
            shifted &= np.diff(wp.offsets) == 0                    # nor next to the paper's walls
        self._shift_gradient, self._shifted = gradient, shifted

    def _density_diffusion_rate(self, fluid, rho, fluid_moment):
        """delta-SPH's diffusion term at the evaluation's densities (``self._diffusion``, added
        by :meth:`_continuity`), from the fluid-only moment matrix ``fluid_moment``."""
        P, fp = self.params, self.fluid_pairs
        if P.density_diffusion <= 0.0:
            self._diffusion = None
            return
        n = rho.shape[0]
        inverse = np.empty((n, 3))
        equations.floored_inverse_moment(fluid_moment, equations.CORRECTION_MIN_EIGENVALUE, inverse)
        gradient = np.empty((n, 2))
        equations.density_gradient_sum(fp, rho, fluid.mass, gradient)
        wp, walls = self.wall_pairs, self.walls
        dummy = P.wall_model == "dummy" and wp.count > 0
        if dummy:
            wall_rho = self._dummy_walls[1]
            boundaries.dummy_wall_density_gradient(wp.offsets, wp.second, wp.rx, wp.ry, wp.f, rho, wall_rho,
                                                   walls.sorted_volume, gradient)
        equations.renormalise(inverse, gradient)
        self._diffusion = np.empty(n)
        coefficient = P.density_diffusion * self.h * P.sound_speed
        equations.density_diffusion(fp, rho, fluid.mass, gradient, coefficient, self._diffusion)
        if dummy:
            boundaries.dummy_wall_density_diffusion(wp.offsets, wp.second, wp.rx, wp.ry, wp.f, rho, wall_rho,
                                                    walls.sorted_volume, gradient, coefficient, self._diffusion)

    # ------------------------------------------------------------------ stepping
    def step(self, dt: float | None = None) -> float:
        """One position-Verlet step of ``dt`` (default: eq. 19's); advances the time,
        records diagnostics and returns dt."""
        dt = self._advance(dt)
        self.time += dt
        self.step_count += 1
        self._record(dt)
        return dt

    def _advance(self, dt: float | None = None, damping: float = 0.0) -> float:
        """The physics of one step (time not advanced). ``damping`` > 0 multiplies the
        new velocities by (1 - damping) (relaxation)."""
        dt = self.dt_next if dt is None else float(dt)
        if not (dt > 0.0 and math.isfinite(dt)):
            raise ValueError(f"dt must be finite and > 0, got {dt!r}")
        old = self.fluid
        n = old.n
        # advance: drift to the mid-point, predict v and rho there
        x_half = np.empty((n, 2))
        integrator.half_drift(old.x, old.v, 0.5 * dt, *self._periodic, x_half)
        v_pred, rho_half = np.empty((n, 2)), np.empty(n)
        integrator.predict(old.v, old.rho, old.acceleration, old.drho_dt, 0.5 * dt, v_pred, rho_half)
        self.walls.advance(0.5 * dt)
        # neighbours (sorted by cell at the mid-point) -> strain rate & viscosity -> forces -> dt
        g = self.grid
        order, self._cell_start = neighbours.sort_by_cell(x_half, g.x0, g.y0, g.cell_x, g.cell_y, g.nx, g.ny)
        x, v, rho, mass, ids, acc, drho, x_half, v_pred, rho_half = neighbours.permute_fluid(
            order, old.x, old.v, old.rho, old.mass, old.ids, old.acceleration, old.drho_dt,
            x_half, v_pred, rho_half)
        new = FluidState(x=x, v=v, rho=rho, mass=mass, ids=ids, drho_dt=drho, acceleration=acc)
        previous_acceleration = acc
        self._evaluate(new, x_half, v_pred, rho_half)
        # kick (with the implicit path: explicit kick, then the backward-Euler viscous step),
        # second drift of positions and density
        v_new = np.empty((n, 2))
        if self.implicit:
            v_solved = self._implicit_kick(new, previous_acceleration, dt, x_half, rho_half)
            new.acceleration = (v_solved - new.v) / dt     # the step's whole acceleration
            v_new = (1.0 - damping) * v_solved
        else:
            integrator.kick(new.v, new.acceleration, dt, 1.0 - damping, v_new)
        x_new = np.empty((n, 2))
        integrator.half_drift(x_half, v_new, 0.5 * dt, *self._periodic, x_new)
        if self._shift_gradient is not None:       # particle shifting (sph2d.shifting), off by default
            displacement = np.empty((n, 2))
            coefficient = self.params.shifting * self.h
            shifting.shift_displacements(self._shift_gradient, self._shifted, v_new, coefficient, dt, displacement)
            # x_new + displacement, wrapped into the periodic intervals
            integrator.half_drift(x_new.copy(), displacement, 1.0, *self._periodic, x_new)
        new.drho_dt = self._continuity(v_new, new.mass)
        rho_new = np.empty(n)
        integrator.drift_density(rho_half, new.drho_dt, 0.5 * dt, rho_new)
        self.walls.advance(0.5 * dt)
        new.x, new.v, new.rho = x_new, v_new, rho_new
        self._accept(new, dt, old)
        return dt

    def _accept(self, new, dt, old):
        P = self.params
        xmin, xmax, ymin, ymax = self.bounds
        bad, reason, *summary = integrator.health_and_summary(new.x, new.v, new.rho, new.mass, P.rho0,
                                                              P.max_density_deviation, xmin, xmax, ymin, ymax)
        if bad >= 0:
            when = self.time + dt
            phase = f" (relaxation step {self._relax_step})" if self._relax_step else ""
            message = (f"SPH run unstable at t = {when:.6g} s (step {self.step_count + 1}){phase}: "
                       f"{_REASONS[reason]} at fluid particle {new.ids[bad]} (position {new.x[bad]}, "
                       f"velocity {new.v[bad]}, density {new.rho[bad]:.6g}); dt = {dt:.3g} s, "
                       f"limits {self.dt_limits}. The last good state (t = {self.time:.6g} s) is kept.")
            self.fluid = old
            raise SimulationUnstable(message, when, self.step_count + 1, int(new.ids[bad]), new.x[bad].copy())
        self.fluid = new
        self._last_summary = summary
        self._last_dt = dt

    def _record(self, dt):
        if not self.record_diagnostics:
            return
        f, P = self.fluid, self.params
        if dt == 0.0:
            xmin, xmax, ymin, ymax = self.bounds
            _, _, *summary = integrator.health_and_summary(f.x, f.v, f.rho, f.mass, P.rho0, math.inf,
                                                           -math.inf, math.inf, -math.inf, math.inf)
        else:
            summary = self._last_summary
        d = self._diagnostics
        d["time"].append(self.time)
        d["dt"].append(dt)
        for key, value in zip(("kinetic_energy", "total_mass", "momentum_x", "momentum_y",
                               "max_speed", "max_density_deviation"), summary):
            d[key].append(value)

    def relax(self, n_steps: int = 3000, damping: float = 0.02) -> None:
        """Damped start (Monaghan 1994): ``n_steps`` steps with velocity damping, walls
        fixed, time not advanced, so that the hydrostatic pressure builds up. Velocities
        are zero at the end.

        With ``params.initial_density = "hydrostatic"`` the fluid first takes the densities
        of its columns at rest (:func:`sph2d.cases.hydrostatic_densities`), and the damped
        steps only remove what that estimate misses (the free surface's truncated kernel,
        the walls, a slope). From rho0 the damped steps must build the whole pressure: a
        damped collapse whose pseudo-time, several acoustic periods of the fluid body, does
        not shrink with dp while the step does (open-channel-hb, 1 m layer, 1000 steps:
        the layer still breathes at 0.06 m/s after the start)."""
        n_steps = int(n_steps)
        if n_steps < 0:
            raise ValueError(f"n_steps must be >= 0, got {n_steps}")
        if not 0.0 < damping < 1.0:
            raise ValueError(f"damping must lie in (0, 1), got {damping!r}")
        if self.params.initial_density == "hydrostatic":
            self.fluid.rho[:] = hydrostatic_densities(self.fluid.x, self.params)
            self._evaluate_state()
        moving = self.walls.moving
        self.walls.moving = False
        try:
            for k in range(n_steps):
                self._relax_step = k + 1
                self._advance(damping=damping)
        finally:
            self.walls.moving = moving
            self._relax_step = 0
        speed = float(np.sqrt((self.fluid.v ** 2).sum(axis=1)).max())
        self.fluid.v[:] = 0.0
        self.fluid.acceleration[:] = 0.0
        LOGGER.info("relaxation: %d damped steps (damping %g), max |v| %.3g m/s before zeroing, "
                    "dt limits %s, binding: %s", n_steps, damping, speed,
                    {k: float(f"{v:.3g}") for k, v in self.dt_limits.items()}, self.binding_limit)

    def run(self, t_end: float, output_times=None, on_output=None, progress: bool = False,
            on_step=None, emit_initial: bool = True):
        """Advance to ``t_end`` [s]. At each of ``output_times`` (reached exactly, by
        shortening the step) call ``on_output(sim)``; without a callback the snapshots
        are collected and returned as a list of dicts.

        ``on_step(sim)``, when given, is called after every step and its outputs (a safe
        point to write a checkpoint). ``emit_initial=False`` skips the output times at or
        before the current time: a run resumed from a checkpoint has emitted them already.
        ``progress`` shows a tqdm bar in simulated seconds with dt and steps/s."""
        t_end = float(t_end)
        if not (math.isfinite(t_end) and t_end >= self.time):
            raise ValueError(f"t_end must be finite and >= the current time {self.time}, got {t_end!r}")
        outputs = sorted(float(t) for t in (() if output_times is None else np.ravel(output_times)))
        if any(not math.isfinite(t) for t in outputs):
            raise ValueError("output_times must be finite")
        outputs = [t for t in outputs if t >= self.time - 1e-12 and t <= t_end + 1e-12]
        collected = []

        def emit():
            if on_output is not None:
                on_output(self)
            else:
                collected.append(self.snapshot())

        bar = _ProgressBar(self, t_end) if progress else None
        k = 0
        while k < len(outputs) and outputs[k] <= self.time + 1e-12:
            if emit_initial:
                emit()
            k += 1
        tolerance = 1e-9 * max(t_end, 1.0)
        while self.time < t_end - tolerance:
            target = outputs[k] if k < len(outputs) else t_end
            dt = min(self.dt_next, target - self.time)
            if target - self.time - dt < 0.01 * self.dt_next:
                dt = target - self.time       # do not leave a sliver before the target
            self.step(dt)
            if abs(self.time - target) <= tolerance:
                self.time = target
            if bar is not None:
                bar.update(dt)
            while k < len(outputs) and outputs[k] <= self.time + tolerance:
                emit()
                k += 1
            if on_step is not None:
                on_step(self)
        if bar is not None:
            bar.close()
        return collected

    def advance(self, n_steps: int) -> None:
        """Take ``n_steps`` steps of eq. (19)'s dt (used by benchmarks and tests)."""
        for _ in range(int(n_steps)):
            self.step()

    # ------------------------------------------------------------------ checkpoints
    def state(self) -> dict:
        """Everything that determines the rest of the run, as arrays (a checkpoint's body).

        The fluid arrays are kept in their current (cell-sorted) order and the wall list
        as it is now (e.g. without the gate), so that :meth:`restore` on a simulation
        built with the same parameters continues bit for bit (see :mod:`sph2d.io`)."""
        f = self.fluid
        state = {name: np.array(getattr(f, name)) for name in _STATE_FIELDS
                 if getattr(f, name) is not None}
        state.update(
            time=np.float64(self.time), step_count=np.int64(self.step_count),
            dt_next=np.float64(self.dt_next),
            dt_limits=np.array([self.dt_limits[k] for k in _DT_LIMITS]),
            wall_names=np.array(list(self.walls.walls), dtype=str),
        )
        for name, wall in self.walls.walls.items():
            state[f"wall_positions:{name}"] = np.array(wall.positions)
        for key, values in self._diagnostics.items():
            state[f"diagnostics:{key}"] = np.asarray(values, dtype=float)
        return state

    def restore(self, state: dict) -> None:
        """Continue from :meth:`state` of a simulation with the same parameters and walls."""
        missing = [k for k in ("x", "v", "rho", "mass", "ids", "time", "dt_next") if k not in state]
        if missing:
            raise ValueError(f"not an sph2d state: missing {missing}")
        if state["x"].shape != self.fluid.x.shape:
            raise ValueError(f"the state has {state['x'].shape[0]} fluid particles, this "
                             f"simulation {self.fluid.n}: not the same case")
        names = [str(n) for n in state["wall_names"]]
        unknown = [n for n in names if n not in self.walls.walls]
        if unknown:
            raise ValueError(f"the state has walls {unknown} that this simulation lacks")
        for name in [n for n in self.walls.walls if n not in names]:
            del self.walls.walls[name]
        for name in names:
            self.walls.walls[name].positions = np.array(state[f"wall_positions:{name}"])
        self.walls.rebuild()
        self.fluid = FluidState(**{name: np.array(state[name]) for name in _STATE_FIELDS
                                   if name in state})
        self.time = float(state["time"])
        self.step_count = int(state["step_count"])
        self.dt_next = float(state["dt_next"])
        self.dt_limits = dict(zip(_DT_LIMITS, (float(v) for v in state["dt_limits"])))
        applied = {k: (math.inf if self.implicit and k == "viscous" else v) for k, v in self.dt_limits.items()}
        self.binding_limit = min(applied, key=applied.get)
        self._diagnostics = {key: [float(v) for v in state[f"diagnostics:{key}"]]
                             for key in self._diagnostics}

    # ------------------------------------------------------------------ access
    def remove_wall(self, name: str) -> None:
        """Remove a wall (e.g. open the gate)."""
        self.walls.remove(name)
        LOGGER.info("wall %r removed at t = %.6g s (step %d)", name, self.time, self.step_count)

    def snapshot(self) -> dict:
        """Current fields in ORIGINAL particle order (see :mod:`sph2d.io` for the layout)."""
        f = self.fluid
        back = np.argsort(f.ids)
        return {
            "time": np.float64(self.time),
            "positions": f.x[back].copy(),
            "velocities": f.v[back].copy(),
            "density": f.rho[back].copy(),
            "pressure": (self.params.sound_speed ** 2 * (f.rho - self.params.rho0))[back],
            "viscosity": f.eta[back].copy(),
            "shear_rate": f.shear_rate[back].copy(),
            "mass": f.mass[back].copy(),
            "wall_positions": self.walls.x.copy(),
        }

    @property
    def diagnostics(self) -> dict:
        """Time series as numpy arrays: time, dt, kinetic_energy, total_mass, momentum_x,
        momentum_y, max_speed, max_density_deviation (one entry per step, plus t = 0)."""
        return {k: np.asarray(v) for k, v in self._diagnostics.items()}
