"""Start-up from rest of regularised Herschel-Bulkley flows: 1D references solved with FiPy.

Two flows share one problem, a layer of thickness L with a no-slip wall on one side and
a stress-free side (a free surface, or the symmetry plane of a channel) on the other::

    rho du/dt = d/ds ( eta_B(|du/ds|) du/ds ) + F,     u(s, 0) = 0,
    u = 0 at the wall s = 0,       eta_B du/ds = 0 at s = L,

with s the distance from the wall [m], F the uniform driving force per volume [Pa/m] and
eta_B the Papanastasiou viscosity (paper eq. 16, :meth:`HerschelBulkley.viscosity`).

* plane Poiseuille (:func:`startup_poiseuille`): walls at |y| = b, driving gradient G:
  L = b, s = b - |y|, F = G (the flow is symmetric, so half the gap is solved);
* open channel (:func:`startup_open_channel`): depth h on a slope theta: L = h, s = z
  (height above the bed), F = rho g sin(theta).

Discretisation (FiPy 4, cell-centred finite volumes on a uniform 1D grid):

* space: ``n_cells`` cells; the face shear rate is the two-point difference (one-sided
  over the half cell at the wall), the face viscosity is eta_B of it -- second order;
* time: second-order backward differentiation (BDF2) with variable steps, BDF1 for the
  first step. The step is ``dt`` (default: the last output time / 100); the run starts
  at min(dt, first output time)/2^10 and doubles the step up to dt (resolving the sqrt(t) wall layer of the
  impulsive start), and shortens steps to land exactly on each requested time;
* nonlinearity: sweeps per step (FiPy's Picard-style loop: update the coefficients
  from the latest iterate, solve the linear system, repeat until max|du| <=
  ``picard_tolerance`` * max|u|), started from the linear extrapolation of the last two
  steps. The face stress tau(g) = eta_B(|g|) g is linearised by Newton about the iterate
  g_k, tau ~ eta_t(g_k) g + (eta_B(g_k) - eta_t(g_k)) g_k with the tangent viscosity
  eta_t = d tau/d gamma: the implicit part is a FiPy ``DiffusionTerm`` with coefficient
  eta_t, the rest an explicit source. Plain Picard (coefficient eta_B) converges only
  linearly: for material A (n = 1/3) its relative change was still 5e-6 after 50
  sweeps of the first steps; the Newton form needs about 2 sweeps per step. Linear solves use
  ``LinearLUSolver(tolerance=1e-12)``: FiPy's default tolerance silently stalls
  transient runs (model guide, 'Sources' 4: start-up flows).

Accuracy, measured by benchmarks/startup_convergence.py (errors are max|u - ref|
over the profile divided by the steady maximum velocity):

* Newtonian layer (h = 1 cm, rho h^2/mu = 1 s) against its exact Fourier series: in
  space, dt = 1e-3 s, n_cells 12/25/50/100 give 1.6e-3/3.8e-4/9.8e-5/2.5e-5 at t = 1 s
  (order 2.0); in time, 400 cells, dt 0.04/0.02/0.01/0.005 s give 6.9e-4/1.7e-4/4.3e-5/
  1.1e-5 at t = 1 s (order 2.0); at t = 0.05 s the impulsive start lowers the time order
  to 1.2-1.7 (8.4e-5 at dt = 0.005 s).
* Material A Poiseuille (b = 2 cm, G b = 3 tau_c, B = 10 s; viscous time T = 12.7 s with
  the wall's secant viscosity) at t = 30 T against the independent regularised steady
  profile: n_cells 25/50/100/200 give 4.9e-3/1.3e-3/3.3e-4/5.6e-5 (order 1.9-2.5). The
  transient at t = T: in time (100 cells) dt = T/10 ... T/80 give 8.0e-3/2.8e-3/9.4e-4/
  3.1e-4 against dt = T/320 (order 1.5-1.6: the regularised law's stiff creeping core
  costs BDF2 part of its order); in space (dt = T/40) 25/50/100 cells give 3.8e-3/1.1e-3/
  2.8e-4 against 400 cells (order 1.8-1.9).

So 100 cells (the default) resolve the profile to ~3e-4 of the steady velocity, and the
transient needs dt <= T/40 for ~1e-3: the default dt, the last output time / 100, meets
that only when the last output is within ~2.5 T; pass ``dt`` when asking for early and
very late times in one call. One call takes ~2-10 s here: FiPy rebuilds its matrices in Python at every
solve (~10-20 ms each, about 2 solves per step for HB).

The regularised steady profile differs from the exact HB one: inside the nominal plug the
material creeps with shear rate ~ tau/(B tau_c), and near the yield surface the rate is
lowered by the factor 1 - exp(-B gamma). :func:`regularised_poiseuille_velocity` and
:func:`regularised_open_channel_velocity` give that steady profile.
"""
from __future__ import annotations

import math
import warnings

import numpy as np
from scipy import integrate, optimize

from . import validation as check
from .rheology import HerschelBulkley

__all__ = [
    "startup_poiseuille",
    "startup_open_channel",
    "regularised_poiseuille_velocity",
    "regularised_open_channel_velocity",
    "regularised_shear_rate",
]

_GRADED_START_STEPS = 10


# --------------------------------------------------- steady regularised reference
def regularised_shear_rate(stress, *, rheology: HerschelBulkley, B):
    """Shear rate gamma >= 0 [1/s] at which the Papanastasiou law carries ``stress`` [Pa].

    Solves (tau_c + K gamma^n)(1 - exp(-B gamma)) = stress (eq. 16 times gamma) with
    brentq, vectorised over ``stress`` >= 0. For tau_c = 0 it is (stress/K)^(1/n).
    """
    rheology = check.herschel_bulkley("rheology", rheology)
    B = check.positive("B", B)
    stress = check.non_negative_array("stress", stress)
    tau_c, K, n = rheology.tau_c, rheology.K, rheology.n
    if tau_c == 0.0:
        return ((stress / K) ** (1.0 / n))[()]

    def carried_minus_target(rate, target):
        return (tau_c + K * rate**n) * -math.expm1(-B * rate) - target

    rates = np.zeros(stress.shape)
    for index, target in np.ndenumerate(stress):
        if target == 0.0:
            continue
        # the law carries at most tau_c + K gamma^n and at least B gamma tau_c e^{-1} for
        # B gamma <= 1: start from the larger of the two estimates and double
        high = max((target / K) ** (1.0 / n), target / (B * tau_c), 1.0 / B)
        while carried_minus_target(high, target) < 0.0:
            high *= 2.0
        rates[index] = optimize.brentq(carried_minus_target, 0.0, high, args=(target,), xtol=1e-300, rtol=1e-15)
    return rates[()]


def _regularised_layer_velocity(distance, *, thickness, forcing, rheology, B):
    """u(s) = integral_0^s gamma(F (L - s')) ds' for the steady layer (module docstring)."""
    def rate_at(s):
        return float(regularised_shear_rate(forcing * (thickness - s), rheology=rheology, B=B))

    yield_distance = thickness - rheology.tau_c / forcing  # nominal yield surface
    breaks = [yield_distance] if 0.0 < yield_distance < thickness else []
    velocity = np.empty(distance.shape)
    for index, s in np.ndenumerate(distance):
        points = [p for p in breaks if p < s] or None
        velocity[index], _ = integrate.quad(rate_at, 0.0, s, points=points, epsabs=0.0, epsrel=1e-12, limit=200)
    return velocity


def regularised_poiseuille_velocity(y, *, G, half_width, rheology: HerschelBulkley, B):
    """Steady Papanastasiou-regularised Poiseuille velocity [m/s], walls at |y| = half_width.

    The steady stress is G|y| whatever the law, so u(y) = integral_{|y|}^{b} gamma(G y') dy'
    with gamma from :func:`regularised_shear_rate` (adaptive quadrature, 1e-12 relative).
    """
    G = check.positive("G", G)
    half_width = check.positive("half_width", half_width)
    rheology = check.herschel_bulkley("rheology", rheology)
    B = check.positive("B", B)
    y = check.array_within("y", y, -half_width, half_width)
    distance = half_width - np.abs(y)
    return _regularised_layer_velocity(distance, thickness=half_width, forcing=G, rheology=rheology, B=B)[()]


def _layer_forcing(depth, slope, rho, g):
    """Validated layer depth [m] and its driving stress gradient rho g sin(theta) [Pa/m]."""
    depth = check.positive("depth", depth)
    slope = check.bed_angle("slope", slope)
    rho = check.positive("rho", rho)
    g = check.positive("g", g)
    if slope == 0.0:
        raise ValueError("slope must be > 0: a horizontal layer has no driving force, got 0.0")
    return depth, rho * g * math.sin(slope)


def regularised_open_channel_velocity(z, *, depth, slope, rho, rheology: HerschelBulkley, B, g=9.81):
    """Steady Papanastasiou-regularised open-channel velocity [m/s], z from the bed.

    The steady stress is rho g sin(theta)(h - z), so u(z) = integral_0^z gamma(rho g
    sin(theta)(h - z')) dz'. Unlike the exact HB law, a regularised layer creeps even
    below the arrest depth.
    """
    depth, forcing = _layer_forcing(depth, slope, rho, g)
    rheology = check.herschel_bulkley("rheology", rheology)
    B = check.positive("B", B)
    z = check.array_within("z", z, 0.0, depth)
    return _regularised_layer_velocity(z, thickness=depth, forcing=forcing, rheology=rheology, B=B)[()]


# ----------------------------------------------------------- FiPy transient core
def _time_steps(output_times, dt):
    """Step sizes and, per sorted output time, the number of steps taken to reach it.

    Steps start at min(dt, first output time)/2^10 and at most double from one to the next (variable-step BDF2
    is zero-stable for step ratios below 1 + sqrt(2)), up to ``dt``; the last two steps
    before an output are made equal when needed so that each output is hit exactly.
    """
    steps, output_step = [], []
    positive = [t for t in output_times if t > 0.0]
    first_scale = min(dt, positive[0]) if positive else dt
    now, last = 0.0, first_scale * 2.0 ** (-_GRADED_START_STEPS) / 2.0
    for target in output_times:
        while target - now > 1e-12 * target:
            step = min(dt, 2.0 * last)
            remaining = target - now
            if remaining <= step:
                step = remaining
            elif remaining < 2.0 * step:
                step = 0.5 * remaining
            steps.append(step)
            now, last = now + step, step
        now = target
        output_step.append(len(steps))
    return steps, output_step


def _face_velocity_gradient(velocity, spacing):
    """du/ds on the n+1 faces: wall face (u = 0) over half a cell, stress-free face 0."""
    gradient = np.empty(velocity.size + 1)
    gradient[0] = velocity[0] / (0.5 * spacing)
    gradient[1:-1] = np.diff(velocity) / spacing
    gradient[-1] = 0.0
    return gradient


def _tangent_viscosity(shear_rate, rheology, B):
    """d tau / d gamma of the law used (eq. 16 times gamma), finite at gamma = 0 [Pa s].

    tau_B = (tau_c + K gamma^n) phi_B gamma with phi_B = (1 - exp(-B gamma))/gamma, so
    d tau_B/d gamma = n K gamma^n phi_B + (tau_c + K gamma^n) B exp(-B gamma); B tau_c at
    rest. Without yield stress (no regularisation): n K gamma^(n-1).
    """
    rate = np.abs(shear_rate)
    K, n = rheology.K, rheology.n
    if rheology.tau_c == 0.0:
        if n == 1.0:
            return np.full(rate.shape, K)
        return n * K * rate ** (n - 1.0)  # n > 1 here: 0 at rest
    safe_rate = np.where(rate > 0.0, rate, 1.0)
    phi = np.where(rate > 0.0, -np.expm1(-B * rate) / safe_rate, B)
    power = K * rate**n
    return n * power * phi + (rheology.tau_c + power) * B * np.exp(-B * rate)


def _solve_layer_startup(distance, times, *, thickness, forcing, rho, rheology, B, n_cells, dt,
                         picard_tolerance, max_picard_sweeps):
    """u(s, t) of the wall/stress-free layer (module docstring), shape (len(times), len(distance))."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)  # FiPy's numpy warning on import
        from fipy import CellVariable, DiffusionTerm, FaceVariable, Grid1D, ImplicitSourceTerm
        from fipy.solvers import LinearLUSolver

    spacing = thickness / n_cells
    mesh = Grid1D(nx=n_cells, dx=spacing)
    velocity = CellVariable(mesh=mesh, value=0.0)
    velocity.constrain(0.0, mesh.facesLeft)  # no slip at the wall s = 0; s = L is stress-free
    tangent_viscosity = FaceVariable(mesh=mesh, value=0.0)
    flux_correction = CellVariable(mesh=mesh, value=0.0)  # explicit part of the linearised flux
    history = CellVariable(mesh=mesh, value=0.0)  # rho * (BDF history terms) / dt
    inertia = CellVariable(mesh=mesh, value=0.0)  # rho * a0 / dt
    equation = (DiffusionTerm(coeff=tangent_viscosity) - ImplicitSourceTerm(coeff=inertia)
                + history + flux_correction + forcing == 0)
    solver = LinearLUSolver(tolerance=1e-12)

    linear = rheology.tau_c == 0.0 and rheology.n == 1.0  # Newtonian: one solve per step
    order = np.argsort(times)
    sorted_times = np.asarray(times)[order]
    steps, output_step = _time_steps(sorted_times, dt)
    nodes = np.concatenate([[0.0], mesh.cellCenters.value[0], [thickness]])
    profiles = np.zeros((len(times), distance.size))

    current = np.zeros(n_cells)
    previous = np.zeros(n_cells)
    previous_step = None
    next_output = 0
    while next_output < len(sorted_times) and output_step[next_output] == 0:
        next_output += 1  # t = 0: the layer is at rest
    for index, step in enumerate(steps, start=1):
        if previous_step is None:  # BDF1
            a0, a1, a2 = 1.0, -1.0, 0.0
            guess = current
        else:  # variable-step BDF2, ratio w = dt_n / dt_{n-1}
            w = step / previous_step
            a0, a1, a2 = (1.0 + 2.0 * w) / (1.0 + w), -(1.0 + w), w * w / (1.0 + w)
            guess = current + w * (current - previous)
        inertia.value = rho * a0 / step
        history.value = -rho * (a1 * current + a2 * previous) / step
        velocity.value = guess
        sweeps = 1 if linear else max_picard_sweeps
        for _ in range(sweeps):
            iterate = velocity.value.copy()
            # Newton linearisation of the face stress eta(|g|) g about the iterate g_k:
            # tau(g) ~ eta_t(g_k) g + (eta(g_k) - eta_t(g_k)) g_k, eta_t = d tau/d gamma
            gradient = _face_velocity_gradient(iterate, spacing)
            secant = rheology.viscosity(gradient, B=B)
            tangent = _tangent_viscosity(gradient, rheology, B)
            # FiPy fails on an all-zero diffusion coefficient (shear-thickening fluid at
            # rest): floor eta_t at a viscosity that diffuses 1e-6 of a cell per step
            tangent_viscosity.value = np.maximum(tangent, 1e-12 * rho * spacing**2 / step)
            flux_correction.value = np.diff((secant - tangent) * gradient) / spacing
            equation.solve(var=velocity, solver=solver)
            change = np.max(np.abs(velocity.value - iterate))
            if linear or change <= picard_tolerance * max(np.max(np.abs(velocity.value)), 1e-300):
                break
        else:
            raise RuntimeError(
                f"Picard sweeps did not converge within max_picard_sweeps={max_picard_sweeps} at "
                f"t = {sum(steps[:index]):.6g} s (last relative change {change / np.max(np.abs(velocity.value)):.3g}); "
                "reduce dt or raise max_picard_sweeps"
            )
        previous, current = current, velocity.value.copy()
        previous_step = step
        while next_output < len(sorted_times) and output_step[next_output] == index:
            # wall value 0, stress-free value = adjacent cell + O(spacing^2) (zero gradient)
            values = np.concatenate([[0.0], current, [current[-1]]])
            profiles[order[next_output]] = np.interp(distance, nodes, values)
            next_output += 1
    return profiles


def _startup_numerics(rheology, B, times, n_cells, dt, picard_tolerance, max_picard_sweeps):
    rheology = check.herschel_bulkley("rheology", rheology)
    B = check.positive("B", B)
    if rheology.tau_c == 0.0 and rheology.n < 1.0:
        raise ValueError(
            f"a power-law fluid with n = {rheology.n!r} < 1 and tau_c = 0 has unbounded viscosity at rest; "
            "the start-up from rest needs tau_c > 0 (Papanastasiou regularisation) or n >= 1"
        )
    times = np.atleast_1d(check.non_negative_array("t", times))
    if times.ndim != 1:
        raise ValueError(f"t must be a scalar or a 1D array of times, got shape {times.shape}")
    if isinstance(n_cells, bool) or not isinstance(n_cells, (int, np.integer)) or n_cells < 4:
        raise ValueError(f"n_cells must be an integer >= 4, got {n_cells!r}")
    t_max = float(np.max(times))
    if dt is None:
        dt = t_max / 100.0 if t_max > 0.0 else 1.0
    dt = check.positive("dt", dt)
    picard_tolerance = check.positive("picard_tolerance", picard_tolerance)
    if isinstance(max_picard_sweeps, bool) or not isinstance(max_picard_sweeps, (int, np.integer)) or max_picard_sweeps < 1:
        raise ValueError(f"max_picard_sweeps must be an integer >= 1, got {max_picard_sweeps!r}")
    return rheology, B, times, int(n_cells), dt, picard_tolerance, int(max_picard_sweeps)


def startup_poiseuille(y, t, *, G, half_width, rho, rheology: HerschelBulkley, B, n_cells=100, dt=None,
                       picard_tolerance=1e-8, max_picard_sweeps=50):
    """Velocity u(y, t) [m/s] of plane Poiseuille flow started from rest at t = 0.

    rho du/dt = d/dy(eta_B(|du/dy|) du/dy) + G between no-slip walls at |y| = half_width
    (module docstring for the scheme). ``y`` [m] positions, ``t`` [s] times (any order,
    t = 0 allowed). Returns an array of shape (len(t), len(y)) (scalars squeezed).

    ``n_cells`` cells across the half gap, ``dt`` the step [s] (default last time/100),
    ``picard_tolerance`` relative change that ends the sweeps of a step. With
    tau_c = 0 ``B`` is not used (Newtonian or power law). Late times tend to
    :func:`regularised_poiseuille_velocity`.
    """
    G = check.positive("G", G)
    half_width = check.positive("half_width", half_width)
    rho = check.positive("rho", rho)
    rheology, B, times, n_cells, dt, picard_tolerance, max_picard_sweeps = _startup_numerics(
        rheology, B, t, n_cells, dt, picard_tolerance, max_picard_sweeps)
    y = check.array_within("y", y, -half_width, half_width)
    distance = np.atleast_1d(half_width - np.abs(y))
    profiles = _solve_layer_startup(
        distance, times, thickness=half_width, forcing=G, rho=rho, rheology=rheology, B=B, n_cells=n_cells,
        dt=dt, picard_tolerance=picard_tolerance, max_picard_sweeps=max_picard_sweeps)
    return _shaped(profiles, y, t)


def startup_open_channel(z, t, *, depth, slope, rho, rheology: HerschelBulkley, B, g=9.81, n_cells=100, dt=None,
                         picard_tolerance=1e-8, max_picard_sweeps=50):
    """Velocity u(z, t) [m/s] of a layer of depth h on a slope, started from rest at t = 0.

    rho du/dt = d/dz(eta_B(|du/dz|) du/dz) + rho g sin(theta), no slip at the bed z = 0,
    stress-free surface z = h (module docstring). Arguments as :func:`startup_poiseuille`;
    late times tend to :func:`regularised_open_channel_velocity`.
    """
    depth, forcing = _layer_forcing(depth, slope, rho, g)
    rheology, B, times, n_cells, dt, picard_tolerance, max_picard_sweeps = _startup_numerics(
        rheology, B, t, n_cells, dt, picard_tolerance, max_picard_sweeps)
    z = check.array_within("z", z, 0.0, depth)
    profiles = _solve_layer_startup(
        np.atleast_1d(z), times, thickness=depth, forcing=forcing, rho=rho, rheology=rheology,
        B=B, n_cells=n_cells, dt=dt, picard_tolerance=picard_tolerance, max_picard_sweeps=max_picard_sweeps)
    return _shaped(profiles, z, t)


def _shaped(profiles, positions, times):
    """(len(t), len(y)) array, with the axes of scalar arguments removed."""
    shape = np.shape(times) + np.shape(positions)
    return profiles.reshape(shape)[()]
