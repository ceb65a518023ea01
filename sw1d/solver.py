"""The finite-volume solver: Godunov update, SSP-RK2, CFL time step, boundaries.

Semi-discrete scheme (Audusse et al. 2004, hydrostatic reconstruction), cell i of size
dx, gravity g_i = g cos(theta_i), faces i-1/2 and i+1/2::

    dh_i/dt = -(F^h_{i+1/2} - F^h_{i-1/2}) / dx
    dq_i/dt = -(P^-_{i+1/2} - P^+_{i-1/2} - S_i) / dx          (then friction, sw1d.friction)

with, at each face, the numerical flux (F^h, F^q) of :mod:`sw1d.riemann` evaluated on
the hydrostatically reconstructed states (h*_l, u_l), (h*_r, u_r) with the face gravity
g_f = (g_l + g_r)/2, and the momentum flux seen by the cell on each side::

    P^-  = F^q + (g_l h_l^2 - g_f h*_l^2)/2,      P^+ = F^q + (g_r h_r^2 - g_f h*_r^2)/2,

the centred source of the second-order scheme S_i = g_i (h_w + h_e)/2 (b_w - b_e)
(zero at first order), h_w, h_e, b_w, b_e the reconstructed west/east face values. With
a constant slope (g_l = g_r = g_f) this is exactly Audusse et al.'s scheme; with a slope
break each cell feels its own bed-normal gravity, so a lake at rest is a discrete steady
state to round-off (P^- of cell i equals g_i h_e^2/2 at rest), while the mass flux is
single-valued: mass is conserved to round-off.

Time stepping: forward Euler (``scheme="first"``) or the two-stage SSP-RK2 of Shu &
Osher (1988) (``"muscl"``). With L the explicit flux/gravity operator and F_tau the
implicit friction step over a time tau (:mod:`sw1d.friction`)::

    first order:  U^{n+1} = F_dt(U^n + dt L(U^n))
    SSP-RK2:      U1 = F_dt(U^n + dt L(U^n)),   U^{n+1} = F_{dt/2}((U^n + U1 + dt L(U1))/2)

i.e. friction acts after each stage over the weight its explicit update carries in the
step (dt, then dt/2). Two properties follow. The discrete yield criterion is the same
in both stages, |dt L_q| <= dt tau_c/rho, so a cell held at rest stays exactly at rest
through the step, and a cell that stops has q = 0 exactly at the end of the step.
(Friction inside E(U1) followed by the plain average (U^n + E(U1))/2 would instead leave
q^n/2, q^n/4, ... in a cell that stops: it would reach 0 only by underflow, ~1000 steps
later, and meanwhile keep the at-rest fluxes of its faces switched off.) And a uniform
flow in friction/gravity balance stays an exact steady state. dt = cfl dx / max(|u|
+ sqrt(g cos h)), shortened to hit output times exactly.

Ghost cells (two on each side): ``"wall"`` mirrors h and b and reverses q (reflective,
zero mass flux); ``"outflow"`` copies h and q and extrapolates b linearly (free outflow:
a uniform flow leaves undisturbed); an :class:`~sw1d.parameters.Inflow` sets the ghost
state (h, q) it prescribes (q copied from the nearest cell when it prescribes only h). Mass that crosses the two end faces is accumulated in
``boundary_outflow`` so that mass_history + boundary_outflow is conserved.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from analytic.validation import positive

from .friction import FRICTION_METHOD_CODES, apply_friction
from .gauges import deposit_summary, depth_at_stations, front_position
from .parameters import Grid, Inflow, ShallowWaterParameters
from .reconstruction import LIMITERS, hydrostatic_face_depths, reconstruct_cells
from .riemann import RIEMANN_SOLVERS, numerical_flux

GHOSTS = 2
_WALL, _OUTFLOW, _INFLOW = 0, 1, 2
#: Negative depths above -NEGATIVE_DEPTH_ROUNDOFF * max(h) are round-off and set to 0.
NEGATIVE_DEPTH_ROUNDOFF = 1e-12


class UnstableRunError(RuntimeError):
    """The run produced NaN or a clearly negative depth; the message says when and where."""


# ------------------------------------------------------------------ numba kernels
@numba.njit(cache=True)
def fill_ghosts(depth, discharge, left_code, left_depth, left_discharge,
                right_code, right_depth, right_discharge):
    """Set the two ghost cells at each end from the boundary codes (module docstring)."""
    n = depth.shape[0]
    for k in range(GHOSTS):
        inner = GHOSTS + k  # mirror partner for a wall, nearest cell otherwise
        ghost = GHOSTS - 1 - k
        if left_code == _WALL:
            depth[ghost], discharge[ghost] = depth[inner], -discharge[inner]
        elif left_code == _OUTFLOW:
            depth[ghost], discharge[ghost] = depth[GHOSTS], discharge[GHOSTS]
        else:
            depth[ghost] = left_depth
            discharge[ghost] = discharge[GHOSTS] if math.isnan(left_discharge) else left_discharge
        inner = n - 1 - GHOSTS - k
        ghost = n - GHOSTS + k
        if right_code == _WALL:
            depth[ghost], discharge[ghost] = depth[inner], -discharge[inner]
        elif right_code == _OUTFLOW:
            depth[ghost], discharge[ghost] = depth[n - 1 - GHOSTS], discharge[n - 1 - GHOSTS]
        else:
            depth[ghost] = right_depth
            discharge[ghost] = discharge[n - 1 - GHOSTS] if math.isnan(right_discharge) else right_discharge


@numba.njit(cache=True)
def max_wave_speed(depth, discharge, gravity, dry_depth):
    """max(|u| + sqrt(g cos h)) over all cells, ghosts included."""
    fastest = 0.0
    for i in range(depth.shape[0]):
        h = depth[i]
        if h > dry_depth:
            fastest = max(fastest, abs(discharge[i] / h) + math.sqrt(gravity[i] * h))
        elif h > 0.0:
            fastest = max(fastest, math.sqrt(gravity[i] * h))
    return fastest


@numba.njit(cache=True)
def euler_stage(depth, discharge, bed, gravity, new_depth, new_discharge, dt, dx, dry_depth,
                second_order, limiter_code, solver_code, rest_preserving,
                velocity, depth_west, depth_east, velocity_west, velocity_east, bed_west, bed_east,
                mass_flux, pressure_left, pressure_right):
    """One explicit flux update of the interior cells (module docstring), friction excluded.

    Face index i lies between cells i and i+1 of the ghost-padded arrays. Returns the
    mass fluxes through the left and right end faces of the domain [m^2/s].
    """
    n = depth.shape[0]
    for i in range(n):
        velocity[i] = discharge[i] / depth[i] if depth[i] > dry_depth else 0.0
    reconstruct_cells(depth, velocity, bed, second_order, limiter_code,
                      depth_west, depth_east, velocity_west, velocity_east, bed_west, bed_east)
    for i in range(1, n - 2):
        j = i + 1
        h_left, h_right = hydrostatic_face_depths(depth_east[i], bed_east[i], depth_west[j], bed_west[j])
        face_gravity = 0.5 * (gravity[i] + gravity[j])
        at_rest = rest_preserving and discharge[i] == 0.0 and discharge[j] == 0.0
        u_left = 0.0 if at_rest else velocity_east[i]
        u_right = 0.0 if at_rest else velocity_west[j]
        flux_h, flux_q = numerical_flux(solver_code, h_left, u_left, h_right, u_right, face_gravity, at_rest)
        mass_flux[i] = flux_h
        pressure_left[i] = flux_q + 0.5 * (gravity[i] * depth_east[i] ** 2 - face_gravity * h_left * h_left)
        pressure_right[i] = flux_q + 0.5 * (gravity[j] * depth_west[j] ** 2 - face_gravity * h_right * h_right)
    ratio = dt / dx
    for i in range(GHOSTS, n - GHOSTS):
        new_depth[i] = depth[i] - ratio * (mass_flux[i] - mass_flux[i - 1])
        centred_source = gravity[i] * 0.5 * (depth_west[i] + depth_east[i]) * (bed_west[i] - bed_east[i])
        new_discharge[i] = discharge[i] - ratio * (pressure_left[i] - pressure_right[i - 1] - centred_source)
    return mass_flux[GHOSTS - 1], mass_flux[n - GHOSTS - 1]


@numba.njit(cache=True)
def first_bad_cell(depth, discharge, negative_tolerance):
    """Index of the first interior cell with NaN/inf or h < -tolerance (else -1); clips round-off negatives."""
    for i in range(GHOSTS, depth.shape[0] - GHOSTS):
        h = depth[i]
        if not (math.isfinite(h) and math.isfinite(discharge[i])) or h < -negative_tolerance:
            return i
        if h < 0.0:
            depth[i] = 0.0
            discharge[i] = 0.0
    return -1


@numba.njit(cache=True)
def zero_dry_discharge(depth, discharge, dry_depth):
    """q = 0 where h <= dry_depth (a film thinner than that carries no momentum)."""
    for i in range(depth.shape[0]):
        if depth[i] <= dry_depth:
            discharge[i] = 0.0


@numba.njit(cache=True)
def average_stages(depth, discharge, stage_depth, stage_discharge):
    """SSP-RK2 second stage: U <- (U + U2)/2 (in place)."""
    for i in range(depth.shape[0]):
        depth[i] = 0.5 * (depth[i] + stage_depth[i])
        discharge[i] = 0.5 * (discharge[i] + stage_discharge[i])


# ------------------------------------------------------------------ result
@dataclass
class SimulationResult:
    """Everything a run returns (SI units). Arrays indexed [output, cell] or [step, gauge].

    ``times``/``h``/``q``/``u``: profiles at the requested output times.
    ``step_times``: t after every step (t = 0 first); ``gauge_depths``, ``front_positions``,
    ``mass_history`` (volume per unit width, m^2) and ``boundary_outflow`` (cumulative
    volume that left through the end faces, m^2) are sampled at those times.
    """

    x: np.ndarray
    faces: np.ndarray
    times: np.ndarray
    h: np.ndarray
    q: np.ndarray
    gauge_positions: np.ndarray
    step_times: np.ndarray
    gauge_depths: np.ndarray
    front_threshold: float
    front_positions: np.ndarray
    mass_history: np.ndarray
    boundary_outflow: np.ndarray
    final_h: np.ndarray
    final_q: np.ndarray
    steps: int

    @property
    def u(self) -> np.ndarray:
        """Velocity profiles q/h [m/s] (0 where h = 0)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(self.h > 0.0, self.q / np.where(self.h > 0.0, self.h, 1.0), 0.0)

    @property
    def gauge_times(self) -> np.ndarray:
        return self.step_times

    @property
    def front_times(self) -> np.ndarray:
        return self.step_times

    @property
    def dx(self) -> float:
        return float(self.faces[1] - self.faces[0])

    def deposit(self, threshold: float | None = None):
        """:class:`~sw1d.gauges.Deposit` of the final profile (rear, front, max thickness, volume)."""
        return deposit_summary(self.faces, self.final_h, self.front_threshold if threshold is None else threshold)


# ------------------------------------------------------------------ input checks
def _cell_array(name, value, grid, allow_negative):
    if callable(value):
        value = value(grid.centres)
    array = np.array(value, dtype=float)
    if array.ndim == 0:
        array = np.full(grid.n_cells, float(array))
    if array.shape != (grid.n_cells,):
        raise ValueError(f"{name} must have shape ({grid.n_cells},), got {array.shape}")
    bad = np.flatnonzero(~np.isfinite(array))
    if bad.size:
        raise ValueError(f"{name} must be finite, got {array[bad[0]]!r} in cell {bad[0]} (x = {grid.centres[bad[0]]:.6g} m)")
    if not allow_negative:
        bad = np.flatnonzero(array < 0.0)
        if bad.size:
            raise ValueError(f"{name} must be >= 0, got {array[bad[0]]!r} in cell {bad[0]} (x = {grid.centres[bad[0]]:.6g} m)")
    return array


def _boundary_code(boundary):
    if isinstance(boundary, Inflow):
        return _INFLOW, boundary.depth, (math.nan if boundary.discharge is None else boundary.discharge)
    return (_WALL if boundary == "wall" else _OUTFLOW), 0.0, 0.0


def _ghost_padded(params: ShallowWaterParameters, grid: Grid):
    """Bed potential b and g cos(theta) on the padded grid (ghost b per boundary type)."""
    centres = grid.centres
    bed = np.empty(grid.n_cells + 2 * GHOSTS)
    gravity = np.empty_like(bed)
    bed[GHOSTS:-GHOSTS] = params.bed_elevation(centres)
    gravity[GHOSTS:-GHOSTS] = params.normal_gravity(centres)
    n = bed.shape[0]
    for k in range(GHOSTS):
        for boundary, ghost, inner, edge, step in (
            (params.boundary_left, GHOSTS - 1 - k, GHOSTS + k, GHOSTS, -(k + 1)),
            (params.boundary_right, n - GHOSTS + k, n - 1 - GHOSTS - k, n - 1 - GHOSTS, k + 1),
        ):
            gravity[ghost] = gravity[edge]
            if boundary == "wall":
                bed[ghost] = bed[inner]
            else:
                edge_slope = bed[edge] - bed[edge - 1] if step > 0 else bed[edge + 1] - bed[edge]
                if grid.n_cells == 1:
                    edge_slope = 0.0
                bed[ghost] = bed[edge] + step * edge_slope
    return bed, gravity


# ------------------------------------------------------------------ driver
def run(params: ShallowWaterParameters, grid: Grid, h0, q0=None, *, t_end: float,
        output_times=None, gauges=(), front_threshold: float = 1e-3,
        progress: bool = False) -> SimulationResult:
    """Integrate from (h0, q0) to ``t_end`` [s]; see the package docstring for the outputs.

    ``h0``/``q0``: cell averages [m], [m^2/s] (arrays of n_cells, scalars, or functions
    of the cell centres); q0 defaults to rest. ``output_times`` (default [t_end]) must
    lie in [0, t_end]. ``gauges``: station positions [m] inside the grid.
    Raises ValueError for bad input and :class:`UnstableRunError` if the run blows up.
    """
    if not isinstance(params, ShallowWaterParameters):
        raise ValueError(f"params must be a ShallowWaterParameters, got {params!r}")
    if not isinstance(grid, Grid):
        raise ValueError(f"grid must be a sw1d.Grid, got {grid!r}")
    depth0 = _cell_array("h0", h0, grid, allow_negative=False)
    discharge0 = np.zeros(grid.n_cells) if q0 is None else _cell_array("q0", q0, grid, allow_negative=True)
    t_end = positive("t_end", t_end)
    front_threshold = positive("front_threshold", front_threshold)
    outputs = np.array([t_end] if output_times is None else output_times, dtype=float).ravel()
    if outputs.size == 0 or not np.all(np.isfinite(outputs)) or np.any(outputs < 0.0) or np.any(outputs > t_end):
        raise ValueError(f"output_times must be finite and lie in [0, t_end={t_end}], got {outputs!r}")
    if np.any(np.diff(outputs) <= 0.0):
        raise ValueError(f"output_times must be strictly increasing, got {outputs!r}")
    stations = np.array(gauges, dtype=float).ravel()
    if not np.all(np.isfinite(stations)) or np.any(stations < grid.x_min) or np.any(stations > grid.x_max):
        raise ValueError(f"gauges must lie in [{grid.x_min}, {grid.x_max}], got {stations!r}")
    if grid.n_cells < 3:
        raise ValueError(f"grid.n_cells must be >= 3 for the solver, got {grid.n_cells}")

    # ---- state on the padded grid
    bed, gravity = _ghost_padded(params, grid)
    size = grid.n_cells + 2 * GHOSTS
    depth = np.zeros(size)
    discharge = np.zeros(size)
    depth[GHOSTS:-GHOSTS] = depth0
    discharge[GHOSTS:-GHOSTS] = discharge0
    stage_depth, stage_discharge = depth.copy(), discharge.copy()
    second_depth, second_discharge = depth.copy(), discharge.copy()
    work = [np.zeros(size) for _ in range(10)]
    # warm start of the friction solves: tau_b - tau_c, U/h and d(U/h)/d(tau_b) of each cell's last one
    excess_stress, shear_rate, shear_rate_slope = np.zeros(size), np.zeros(size), np.zeros(size)
    left_code, left_h, left_q = _boundary_code(params.boundary_left)
    right_code, right_h, right_q = _boundary_code(params.boundary_right)
    second_order = params.scheme == "muscl"
    limiter_code = LIMITERS[params.limiter]
    solver_code = RIEMANN_SOLVERS[params.riemann]
    friction = params.friction
    if friction is not None:
        method_code = FRICTION_METHOD_CODES[friction.method]
        tau_c, K, n = friction.rheology.tau_c, friction.rheology.K, friction.rheology.n
    dx = grid.dx
    dry = params.dry_depth
    first, last = GHOSTS, size - GHOSTS
    negative_tolerance = NEGATIVE_DEPTH_ROUNDOFF * max(float(depth0.max()), dry, left_h, right_h)
    centres, faces = grid.centres, grid.faces
    zero_dry_discharge(depth, discharge, dry)

    def stage(source_depth, source_discharge, target_depth, target_discharge, dt, t, friction_dt):
        fill_ghosts(source_depth, source_discharge, left_code, left_h, left_q, right_code, right_h, right_q)
        inflow, outflow = euler_stage(
            source_depth, source_discharge, bed, gravity, target_depth, target_discharge, dt, dx, dry,
            second_order, limiter_code, solver_code, friction is not None, *work)
        bad = first_bad_cell(target_depth, target_discharge, negative_tolerance)
        if bad >= 0:
            raise UnstableRunError(
                f"unstable run at t = {t:.6g} s (step {steps + 1}, dt = {dt:.3g} s): cell {bad - GHOSTS} "
                f"(x = {centres[bad - GHOSTS]:.6g} m) has h = {target_depth[bad]!r}, q = {target_discharge[bad]!r}; "
                "reduce cfl or refine the grid")
        finish_stage(target_depth, target_discharge, friction_dt)
        return (outflow - inflow) * dt

    def finish_stage(target_depth, target_discharge, friction_dt):
        """Implicit friction over friction_dt (or, frictionless / friction_dt = 0, q = 0 on dry cells)."""
        if friction is None or friction_dt == 0.0:
            zero_dry_discharge(target_depth, target_discharge, dry)
        else:
            apply_friction(target_depth, target_discharge, excess_stress, shear_rate, shear_rate_slope, friction_dt, params.rho, method_code,
                           tau_c, K, n, dry, first, last)

    # ---- recorders
    step_times, gauge_rows, fronts, masses, outflows = [], [], [], [], []
    profile_h, profile_q = [], []
    cumulative_outflow = 0.0

    def record(t):
        interior = depth[first:last]
        step_times.append(t)
        gauge_rows.append(depth_at_stations(centres, interior, stations))
        fronts.append(front_position(faces, interior, front_threshold))
        masses.append(float(np.sum(interior)) * dx)
        outflows.append(cumulative_outflow)

    t, steps, next_output = 0.0, 0, 0
    record(t)
    while next_output < outputs.size and outputs[next_output] <= 0.0:
        profile_h.append(depth[first:last].copy())
        profile_q.append(discharge[first:last].copy())
        next_output += 1
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=t_end, unit="s", desc="sw1d")
    while t < t_end and next_output < outputs.size:
        if steps >= params.max_steps:
            raise UnstableRunError(f"max_steps = {params.max_steps} reached at t = {t:.6g} s before t_end = {t_end}")
        fill_ghosts(depth, discharge, left_code, left_h, left_q, right_code, right_h, right_q)
        speed = max_wave_speed(depth, discharge, gravity, dry)
        stop = outputs[next_output]
        dt = stop - t if speed == 0.0 else min(params.cfl * dx / speed, stop - t)
        if second_order:
            # Shu-Osher SSP-RK2 with friction after each stage over the weight of that
            # stage's explicit update: dt for U1, dt/2 for (U^n + U1 + dt L(U1))/2
            crossed = stage(depth, discharge, stage_depth, stage_discharge, dt, t, dt)
            crossed += stage(stage_depth, stage_discharge, second_depth, second_discharge, dt, t, 0.0)
            average_stages(depth, discharge, second_depth, second_discharge)
            finish_stage(depth, discharge, 0.5 * dt)
            cumulative_outflow += 0.5 * crossed
        else:
            cumulative_outflow += stage(depth, discharge, stage_depth, stage_discharge, dt, t, dt)
            depth[first:last] = stage_depth[first:last]
            discharge[first:last] = stage_discharge[first:last]
        t = stop if stop - t <= dt else t + dt
        steps += 1
        record(t)
        if bar is not None:
            bar.update(dt)
            if steps % 500 == 0:
                rate = steps / max(bar.format_dict["elapsed"], 1e-9)
                bar.set_postfix_str(f"dt={dt:.2e} s, {rate:.0f} steps/s", refresh=False)
        while next_output < outputs.size and outputs[next_output] <= t:
            profile_h.append(depth[first:last].copy())
            profile_q.append(discharge[first:last].copy())
            next_output += 1
    if bar is not None:
        bar.close()

    return SimulationResult(
        x=centres,
        faces=faces,
        times=outputs,
        h=np.array(profile_h),
        q=np.array(profile_q),
        gauge_positions=stations,
        step_times=np.array(step_times),
        gauge_depths=np.array(gauge_rows).reshape(len(step_times), stations.size),
        front_threshold=front_threshold,
        front_positions=np.array(fronts),
        mass_history=np.array(masses),
        boundary_outflow=np.array(outflows),
        final_h=depth[first:last].copy(),
        final_q=discharge[first:last].copy(),
        steps=steps,
    )
