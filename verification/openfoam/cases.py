"""Which verification cases the adapter can express, and how: a case's parameters -> FlowSetup.

* ``laigle-a`` (and any wedge reservoir of :mod:`verification.cases.flume`): the flume from
  the reservoir's upstream tip to ``flume_length``, the wedge filled exactly
  (:mod:`~verification.openfoam.fill`), the gate gone at t = 0 (the state at rest is the
  initial condition: interFoam's first pressure solve makes it hydrostatic), air up to 1.5
  gate depths. Sampled every ``sample_interval``.
* ``open-channel-hb``: a periodic strip ``depth`` deep, 4 cells long, with 25 % of the depth
  of air above; sampled at the case's ``sample_times`` and ``t_end``.
* ``poiseuille-hb``: the channel |y| < half_width as the mesh's [0, 2 b] (the table's y = mesh
  y - b), 4 cells along with cyclic ends, the liquid alone (alpha = 1 everywhere) between two
  no-slip walls, driven by rho body_force as a momentum source (g = 0); HerschelBulkley with
  the cap; U sampled at the case's sample_times and t_end (``velocity_profile``: the row means).
* ``ritter`` and ``ideal-dambreak-slope`` (frictionless water dam breaks): the case's SPH
  viscosity as a ``Newtonian`` liquid, nu = sph_viscosity / rho = 1e-6 m^2/s (the cases' own
  "inviscid limit"), on **slip** walls (the cases' beds are frictionless; a no-slip wall would
  add a Stokes layer sqrt(nu t) ~ 0.6 mm that no mesh here resolves). Ritter's rectangle
  (wall at x = -L, flat bed) and the wedge of laigle-a (on 21 %), each filled exactly; their
  fronts where the column thickness falls below dp = the cell (the depth at which the cases'
  2D metrics compare with the exact solutions).
* ``viscous-lock``: Birnbaum's rectangular lock of HB suspension (n = 1.041 > 1: the cap adds
  the power-law part, see :func:`_nu0`) on a no-slip flat bed to t_end = 25 s, with the front
  (front_threshold) every 0.05 s and the largest liquid speed over U every 0.05 s to sph_t_end.
* ``deposit-slump`` and ``deposit-slope``: the rectangular lock (bed-normal lock_thickness) on
  a no-slip 21 % bed to rest (t_end; sph_t_end must equal it), sph_dp = the cell.

Everything else raises :class:`~verification.openfoam.errors.AdapterError` (one line), as does
a mesh with fewer than :data:`MIN_CELLS_ACROSS` cells across the initial depth. Each flume's
mesh runs from its upstream wall to at least ``flume_length``, :data:`AIR_ABOVE_GATE` initial
depths high.
"""
import math
from dataclasses import dataclass

import numpy as np

from .errors import AdapterError
from .fill import cell_fractions
from .settings import OpenFOAMSettings, papanastasiou_plateau
from .setup import FlowSetup

__all__ = ["SUPPORTED", "MIN_CELLS_ACROSS", "Expressed", "express"]

MIN_CELLS_ACROSS = 4
"""Fewest cells across the initial mud depth: below it the VOF layer is a smear, not a flow."""

AIR_ABOVE_GATE = 1.5
"""Flume: the mesh height in gate depths h_g (the mud only falls after the gate opens)."""

LAYER_CELLS_ALONG = 4
"""Periodic layer: cells along x (a uniform flow; more than one so the cyclic pair is ordinary)."""

GRAVITY = 9.81
"""[m/s^2] the cases' g (``verification.cases.common.GRAVITY``, checked in the tests)."""


@dataclass(frozen=True)
class Expressed:
    """A case as interFoam sees it: the ``setup``, the case ``params`` it came from (with dp set
    to the cell size, the resolution the scorer's tolerances read) and the ``kind`` of tables
    the converter writes (``flume``, ``layer`` or ``channel``)."""

    case: str
    params: object
    setup: FlowSetup
    kind: str
    tables: tuple = ("volume_front", "front", "gauges", "profiles", "diagnostics")
    profile_times: tuple = ()
    front_threshold: float = 1e-3
    gauges: tuple = ()
    volume_fraction: float = 0.05
    speed: str | None = None
    """Which speed diagnostic the converter writes: ``max_speed_m_s`` (the largest liquid speed
    over ``setup.velocity_times``), ``max_speed_t_end_m_s`` (at the last of them) or None."""


SHEAR_THICKENING_RATE = 100.0
"""[1/s] For n > 1 the cap adds K gamma^(n-1) / rho at this rate (above the flows' shear rates):
interFoam's min(nu0, (tau0 + k gamma^n) / gamma) would otherwise cap the power-law part itself
(viscous-lock's K / rho = 0.0112 m^2/s exceeds B tau_c / rho = 7.2e-4 m^2/s)."""


def _nu0(settings, rheology, rho) -> float:
    """The cap: given, else B tau_c / rho (the Papanastasiou plateau), plus, for a shear-thickening
    law, K gamma_max^(n-1) / rho at gamma_max = SHEAR_THICKENING_RATE."""
    if settings.nu0_cap is not None:
        return settings.nu0_cap
    plateau = papanastasiou_plateau(rheology.tau_c, rho, rheology.B)
    if rheology.n > 1.0:
        plateau += rheology.K * SHEAR_THICKENING_RATE ** (rheology.n - 1.0) / rho
    return plateau


def _flume_mesh(cell, x0, x_end, depth):
    """(nx, ny) of the flume from x0 to at least x_end, AIR_ABOVE_GATE depths high."""
    nx = int(math.ceil((x_end - x0) / cell - 1e-9))
    ny = int(math.ceil(AIR_ABOVE_GATE * depth / cell - 1e-9))
    return nx, ny


def _lock_setup(params, settings, *, x0, length, depth, theta, t_end, sample_times, sample_step=None,
                law="HerschelBulkley", walls="noSlip", nu=None, velocity_times=(), max_delta_t=None):
    """A flume FlowSetup: the upstream wall at x0, the lock [-length, 0] x [0, depth] filled exactly."""
    cell = settings.cell
    nx, ny = _flume_mesh(cell, x0, params.flume_length, depth)
    x_faces = x0 + cell * np.arange(nx + 1)
    y_faces = cell * np.arange(ny + 1)
    lock = [(-length, 0.0), (0.0, 0.0), (0.0, depth), (-length, depth)]
    alpha = cell_fractions(lock, x_faces, y_faces)
    if law == "Newtonian":
        tau0, k, n, nu0 = 0.0, nu, 1.0, nu
    else:
        rheology = params.rheology
        tau0, k, n = rheology.tau_c / params.rho, rheology.K / params.rho, rheology.n
        nu0 = _nu0(settings, rheology, params.rho)
    step = sample_step if sample_step is not None else None
    return FlowSetup(boundaries="flume", x0=x0, cell=cell, nx=nx, ny=ny, theta=theta, g=GRAVITY, rho=params.rho,
                     tau0=tau0, k=k, n=n, nu0=nu0, alpha0=alpha, t_end=t_end, sample_times=tuple(sample_times),
                     fields=("alpha.water",), max_courant=settings.max_courant,
                     max_delta_t=max_delta_t if max_delta_t is not None else (step or 0.01),
                     law=law, walls=walls, sample_step=step, velocity_times=tuple(velocity_times))


def _ritter(params, settings: OpenFOAMSettings) -> Expressed:
    """Ritter: water (Newtonian, nu = sph_viscosity / rho, the case's SPH viscosity) on a
    frictionless (slip) horizontal bed and back wall; sampled every 0.01 s (front, gauges),
    profiles at the output times; the front where the column thickness falls below dp (= the
    cell), the depth at which the case's 2D metric compares with Ritter."""
    cell = settings.cell
    _check_across(params.gate_depth / cell, "reservoir depth", cell)
    step = 0.01
    profile_times = tuple(sorted({t for t in params.output_times if t <= params.t_end} | {params.t_end}))
    times = _uniform_times(params.t_end, step, profile_times)
    setup = _lock_setup(params, settings, x0=-params.reservoir_length, length=params.reservoir_length,
                        depth=params.gate_depth, theta=0.0, t_end=params.t_end, sample_times=times,
                        sample_step=step, law="Newtonian", walls="slip", nu=params.sph_viscosity / params.rho)
    return Expressed("ritter", _with_dp(params, cell), setup, "flume", tables=("profiles", "front", "gauges"),
                     profile_times=profile_times, front_threshold=cell, gauges=tuple(params.gauges))


def _ideal(params, settings: OpenFOAMSettings) -> Expressed:
    """ideal-dambreak-slope: the wedge (as laigle-a's) of water (Newtonian, nu = sph_viscosity /
    rho) on a frictionless (slip) 21 % bed; sampled every T / 20 (T Ancey's time scale, so the
    profile times t/T = 0.2, 0.4, ... are samples) and at t_end; the front where the column
    thickness falls below dp (= the cell), the depth at which the case's 2D metric compares."""
    from ..cases.flume import wedge_reservoir
    from ..cases.ideal_dambreak_slope import _references

    cell = settings.cell
    geometry = wedge_reservoir(params.slope_percent, params.gate_depth)
    _check_across(geometry.normal_depth / cell, "depth at the gate", cell)
    _, scales, _, ancey_times = _references(params)
    step = scales.time / 20.0
    profile_times = tuple(t * scales.time for t in ancey_times)
    times = _uniform_times(params.t_end, step)
    n_up = int(math.ceil(geometry.length / cell - 1e-9))
    x0 = -n_up * cell
    nx, ny = _flume_mesh(cell, x0, params.flume_length, geometry.normal_depth)
    wedge = [(-geometry.length, 0.0), (0.0, 0.0), (0.0, geometry.normal_depth)]
    alpha = cell_fractions(wedge, x0 + cell * np.arange(nx + 1), cell * np.arange(ny + 1))
    nu = params.sph_viscosity / params.rho
    setup = FlowSetup(boundaries="flume", x0=x0, cell=cell, nx=nx, ny=ny, theta=geometry.theta, g=GRAVITY,
                      rho=params.rho, tau0=0.0, k=nu, n=1.0, nu0=nu, alpha0=alpha, t_end=params.t_end,
                      sample_times=times, max_courant=settings.max_courant, max_delta_t=step,
                      law="Newtonian", walls="slip", sample_step=step)
    return Expressed("ideal-dambreak-slope", _with_dp(params, cell), setup, "flume", tables=("profiles", "front"),
                     profile_times=profile_times, front_threshold=cell)


def _viscous_lock(params, settings: OpenFOAMSettings) -> Expressed:
    """viscous-lock: the rectangular lock of Birnbaum's HB suspension on a no-slip horizontal bed,
    to t_end (25 s, the data's span); the front (threshold front_threshold) every 0.05 s, the
    largest liquid speed (alpha > 1/2) over the samples of U every 0.05 s to sph_t_end, profiles
    at 0.5, 1, 3, 10 s and t_end. dp = the cell / sph_coarsening (the 2D role's spacing dp x
    sph_coarsening is the cell)."""
    cell = settings.cell
    _check_across(params.gate_depth / cell, "lock depth", cell)
    step = 0.05
    profile_times = tuple(t for t in (0.5, 1.0, params.sph_t_end, 10.0, params.t_end) if t <= params.t_end)
    times = _uniform_times(params.t_end, step, profile_times)
    speed_until = min(params.sph_t_end, params.t_end)
    velocity_times = tuple(t for t in _uniform_times(speed_until, step) if t > 0.0)
    setup = _lock_setup(params, settings, x0=-params.reservoir_length, length=params.reservoir_length,
                        depth=params.gate_depth, theta=0.0, t_end=params.t_end, sample_times=times,
                        sample_step=step, velocity_times=velocity_times)
    return Expressed("viscous-lock", _with_dp(params, cell / params.sph_coarsening), setup, "flume",
                     tables=("front", "profiles", "diagnostics"), profile_times=tuple(sorted(set(profile_times))),
                     front_threshold=params.front_threshold, speed="max_speed_m_s")


def _deposit(name):
    def express_deposit(params, settings: OpenFOAMSettings) -> Expressed:
        """deposit-slope / deposit-slump: the rectangular lock (bed-normal lock_thickness) on the
        no-slip 21 % bed to t_end, sampled every t_end / 40; profiles (the column thickness = the
        volume per bed length) at sph_t_end and t_end, max_speed_t_end_m_s (alpha > 1/2) at t_end,
        the volume front (q = 5 %). sph_dp = the cell (the 2D role's resolution; the lock's sides
        must be whole numbers of cells, as the case asks of sph_dp); sph_t_end must be t_end (the
        speed diagnostic is at the run's end): ``--set sph_t_end=T_END`` for deposit-slump."""
        cell = settings.cell
        for what, size in (("lock thickness", params.lock_thickness), ("lock length", params.reservoir_length)):
            if abs(size / cell - round(size / cell)) > 1e-6:
                raise AdapterError(f"cell = {cell:g} m must divide the {what} {size:g} m (the case's sph_dp rule)")
        _check_across(params.lock_thickness / cell, "lock thickness", cell)
        if abs(params.sph_t_end - params.t_end) > 1e-9:
            raise AdapterError(f"{name}: sph_t_end = {params.sph_t_end:g} s must equal t_end = {params.t_end:g} s "
                               f"for interFoam (the speed at rest is read at the run's end): --set "
                               f"sph_t_end={params.t_end:g}")
        step = params.t_end / 40.0
        times = _uniform_times(params.t_end, step)
        setup = _lock_setup(params, settings, x0=-params.reservoir_length, length=params.reservoir_length,
                            depth=params.lock_thickness, theta=math.atan(params.slope_percent / 100.0),
                            t_end=params.t_end, sample_times=times, sample_step=step,
                            velocity_times=(params.t_end,), max_delta_t=min(step, 0.01))
        return Expressed(name, _with_dp(params, cell, "sph_dp"), setup, "flume",
                         tables=("profiles", "volume_front", "front", "diagnostics"),
                         profile_times=(params.t_end,), front_threshold=params.front_threshold,
                         speed="max_speed_t_end_m_s")

    return express_deposit


def _check_across(cells_across: float, what: str, cell: float) -> None:
    if cells_across < MIN_CELLS_ACROSS - 1e-9:
        raise AdapterError(f"cell = {cell:g} m gives {cells_across:.2g} cells across the initial {what}; "
                           f"the adapter needs at least {MIN_CELLS_ACROSS} (use --cell {what_cell(cells_across, cell)})")


def what_cell(cells_across: float, cell: float) -> str:
    """The largest cell size [m] giving MIN_CELLS_ACROSS cells where ``cell`` gives ``cells_across``."""
    return f"{cells_across * cell / MIN_CELLS_ACROSS:.3g}"


def _with_dp(params, cell, key="dp"):
    from ..overrides import apply_overrides

    return apply_overrides(params, [f"{key}={cell!r}"])


def _uniform_times(t_end, step, extra=()):
    """0, step, 2 step, ... <= t_end, then t_end and ``extra`` (<= t_end), rounded to 1e-10 s."""
    n = int(math.floor(t_end / step + 1e-9))
    times = {round(k * step, 10) for k in range(n + 1)} | {round(t_end, 10)}
    return tuple(sorted(times | {round(t, 10) for t in extra if t <= t_end}))


def _laigle(params, settings: OpenFOAMSettings) -> Expressed:
    from ..cases.flume import wedge_reservoir

    cell = settings.cell
    geometry = wedge_reservoir(params.slope_percent, params.gate_depth)
    _check_across(geometry.normal_depth / cell, "depth at the gate", cell)
    n_up = int(math.ceil(geometry.length / cell - 1e-9))
    n_down = int(math.ceil(params.flume_length / cell - 1e-9))
    ny = int(math.ceil(AIR_ABOVE_GATE * geometry.normal_depth / cell))
    x0 = -n_up * cell
    x_faces = x0 + cell * np.arange(n_up + n_down + 1)
    y_faces = cell * np.arange(ny + 1)
    wedge = [(-geometry.length, 0.0), (0.0, 0.0), (0.0, geometry.normal_depth)]
    alpha = cell_fractions(wedge, x_faces, y_faces)
    n_samples = int(round(params.t_end / params.sample_interval))
    times = sorted(set(np.round(np.linspace(0.0, params.t_end, n_samples + 1), 10).tolist())
                   | {round(t, 10) for t in params.snapshot_times if t <= params.t_end})
    law = params.rheology
    setup = FlowSetup(boundaries="flume", x0=x0, cell=cell, nx=n_up + n_down, ny=ny, theta=geometry.theta,
                      g=GRAVITY, rho=params.rho, tau0=law.tau_c / params.rho, k=law.K / params.rho, n=law.n,
                      nu0=_nu0(settings, law, params.rho), alpha0=alpha, t_end=params.t_end,
                      sample_times=tuple(times), fields=("alpha.water",), max_courant=settings.max_courant,
                      max_delta_t=params.sample_interval)
    profile_times = tuple(t for t in (*params.snapshot_times, params.t_end) if t <= params.t_end)
    return Expressed("laigle-a", _with_dp(params, cell), setup, "flume", profile_times=profile_times,
                     front_threshold=params.front_threshold, gauges=tuple(params.gauges),
                     volume_fraction=params.front_volume_fraction)


def _open_channel(params, settings: OpenFOAMSettings) -> Expressed:
    cell = settings.cell
    rows = params.depth / cell
    _check_across(rows, "layer depth", cell)
    if abs(rows - round(rows)) > 1e-9:
        raise AdapterError(f"cell = {cell:g} m must divide the layer depth {params.depth:g} m into whole rows "
                           f"(the case scores rows dp apart)")
    rows = int(round(rows))
    ny = rows + max(2, int(math.ceil(0.25 * rows)))
    alpha = np.zeros((ny, LAYER_CELLS_ALONG))
    alpha[:rows] = 1.0
    times = sorted({round(t, 10) for t in params.sample_times if t < params.t_end} | {0.0, params.t_end})
    law = params.rheology
    setup = FlowSetup(boundaries="periodic", x0=0.0, cell=cell, nx=LAYER_CELLS_ALONG, ny=ny,
                      theta=math.atan(params.slope_percent / 100.0), g=GRAVITY, rho=params.rho,
                      tau0=law.tau_c / params.rho, k=law.K / params.rho, n=law.n,
                      nu0=_nu0(settings, law, params.rho), alpha0=alpha, t_end=params.t_end,
                      sample_times=tuple(times), fields=("alpha.water", "U"),
                      max_courant=settings.max_courant, max_delta_t=min(0.01, params.t_end / 100.0))
    return Expressed("open-channel-hb", _with_dp(params, cell), setup, "layer", tables=("velocity_profile",))


def _poiseuille(params, settings: OpenFOAMSettings) -> Expressed:
    cell = settings.cell
    width = 2.0 * params.half_width
    rows = width / cell
    _check_across(rows, "channel width", cell)
    if abs(rows - round(rows)) > 1e-9:
        raise AdapterError(f"cell = {cell:g} m must divide the channel width {width:g} m into whole rows "
                           f"(the case scores rows dp apart)")
    rows = int(round(rows))
    times = sorted({round(t, 10) for t in params.sample_times if t < params.t_end} | {0.0, params.t_end})
    law = params.rheology
    setup = FlowSetup(boundaries="channel", x0=0.0, cell=cell, nx=LAYER_CELLS_ALONG, ny=rows, theta=0.0,
                      g=GRAVITY, rho=params.rho, tau0=law.tau_c / params.rho, k=law.K / params.rho, n=law.n,
                      nu0=_nu0(settings, law, params.rho), alpha0=np.ones((rows, LAYER_CELLS_ALONG)),
                      t_end=params.t_end, sample_times=tuple(times), fields=("alpha.water", "U"),
                      max_courant=settings.max_courant, max_delta_t=min(0.01, params.t_end / 100.0),
                      body_force=params.body_force)
    return Expressed("poiseuille-hb", _with_dp(params, cell), setup, "channel", tables=("velocity_profile",))


SUPPORTED = {"laigle-a": _laigle, "open-channel-hb": _open_channel, "poiseuille-hb": _poiseuille, "ritter": _ritter,
             "ideal-dambreak-slope": _ideal, "viscous-lock": _viscous_lock, "deposit-slump": _deposit("deposit-slump"),
             "deposit-slope": _deposit("deposit-slope")}
"""Case name -> its translation (the cases the adapter can express)."""


def express(case_name: str, params, settings: OpenFOAMSettings) -> Expressed:
    """The case ``case_name`` at ``params`` as an interFoam problem, or AdapterError."""
    if case_name not in SUPPORTED:
        raise AdapterError(f"the OpenFOAM adapter cannot express case {case_name!r} yet "
                           f"(it can: {', '.join(SUPPORTED)})")
    return SUPPORTED[case_name](params, settings)
