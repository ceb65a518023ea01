"""The flume dam breaks, shared by six cases: reservoirs, model runners, fronts and gauges.

``ritter``, ``ideal-dambreak-slope``, ``viscous-lock``, ``deposit-slope``, ``deposit-slump``
and ``laigle-a`` are one experiment: a reservoir behind a gate at x = 0 in a flume, released
at t = 0, sampled by fronts, gauges and profiles. What they share lives here; each case
module keeps its parameters, its references, its metrics and its tolerances.

Bed-aligned frame: x along the bed (downstream positive, gate at x = 0), y normal to the
bed (bed at y = 0), gravity (g sin(theta), -g cos(theta)).

Reservoirs:

* :class:`WedgeReservoir` (``laigle-a``, ``ideal-dambreak-slope``): the flume behind the
  gate filled up to a horizontal free surface that lies ``vertical_depth`` = H_v above the
  gate's bed point (measured vertically). The gate is normal to the bed, so in the bed
  frame the reservoir is the wedge with vertices (-L, 0), (0, 0), (0, h_g), with
  L = H_v / sin(theta) along the bed and h_g = H_v / cos(theta) the bed-normal depth at
  the gate (Ancey et al. 2008's H = L tan(theta)); area L h_g / 2.
* :class:`RectangularLock` (``ritter``, ``viscous-lock``, ``deposit-*``): a lock ``length``
  long and ``depth`` deep (bed-normal) behind the gate, on a bed at angle ``theta``.

Models:

* sw1d: :func:`run_sw1d_flume` (wall upstream, outflow downstream) on the grid the case
  chooses (:func:`padded_grid`: from 4 cells behind the reservoir), and the volume front of
  its profiles (:func:`sw1d_volume_fronts`);
* SPH: :func:`build_sph_flume` (the wedge), :func:`lock_walls` (the walls of a lock between
  a back wall and the gate: the paper's lines or dummy rows), :func:`damped_start`, and
  :func:`run_release`, which removes the gate
  and samples what the case asks for (:class:`Sampling`: fronts, volume fronts, gauges,
  volume gauges, thickness profiles, particle snapshots) into the long-format tables
  (:func:`add_sph_samples`).
"""
import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .common import GRAVITY

__all__ = ["WedgeReservoir", "wedge_reservoir", "RectangularLock", "padded_grid", "run_sw1d_flume",
           "sw1d_volume_fronts", "build_sph_flume", "bed_rows", "dummy_walls", "lock_walls", "DUMMY_ROWS",
           "damped_start", "Sampling", "run_release", "add_sph_samples"]


@dataclass(frozen=True)
class WedgeReservoir:
    theta: float            # bed angle [rad]
    vertical_depth: float   # H_v [m]
    normal_depth: float     # h_g = H_v / cos(theta) [m]
    length: float           # L = H_v / sin(theta) [m], along the bed
    area: float             # L h_g / 2 [m^2]

    def hydrostatic_pressure(self, x, y, rho, g=GRAVITY):
        """rho g (vertical depth below the horizontal free surface) [Pa] at bed-frame points."""
        height = -np.asarray(x) * math.sin(self.theta) + np.asarray(y) * math.cos(self.theta)
        return rho * g * np.maximum(self.vertical_depth - height, 0.0)

    def initial_depth(self, model, grid):
        """sw1d cell depths of the wedge at rest (:func:`sw1d.sloping_reservoir`)."""
        from sw1d import sloping_reservoir

        return sloping_reservoir(model, grid, x_gate=0.0, gate_depth=self.normal_depth)


@dataclass(frozen=True)
class RectangularLock:
    """A lock ``length`` [m] long and ``depth`` [m] deep behind the gate at x = 0, on a bed
    at ``theta`` [rad]. ``x_start``: where sw1d's lock starts (None: the grid's left end)."""

    length: float
    depth: float
    theta: float = 0.0
    x_start: float | None = None

    @property
    def area(self) -> float:
        return self.length * self.depth

    def initial_depth(self, model, grid):
        """sw1d cell depths: exact cell averages of the lock (:func:`sw1d.rectangular_lock`)."""
        from sw1d import rectangular_lock

        if self.x_start is None:
            return rectangular_lock(grid, x_gate=0.0, depth=self.depth)
        return rectangular_lock(grid, x_gate=0.0, depth=self.depth, x_start=self.x_start)


def wedge_reservoir(slope_percent: float, vertical_depth: float) -> WedgeReservoir:
    theta = math.atan(slope_percent / 100.0)
    length = vertical_depth / math.sin(theta)
    normal_depth = vertical_depth / math.cos(theta)
    return WedgeReservoir(theta, vertical_depth, normal_depth, length, 0.5 * length * normal_depth)


def sw1d_volume_fronts(run, fraction=0.05):
    """(t, x_q) of a sw1d run: the volume front of :func:`sph2d.gauges.downstream_volume_front`
    on the cells' volumes h dx at every output time (the SPH front's definition, cell for
    particle)."""
    from sph2d.gauges import downstream_volume_front

    fronts = [downstream_volume_front(run.faces[:-1], run.faces[1:], h * run.dx, fraction) for h in run.h]
    return np.asarray(run.times, float), np.asarray(fronts)


def padded_grid(reservoir, dx, flume_length):
    """sw1d grid of cell size ``dx`` from 4 cells behind the reservoir to at least
    ``flume_length`` (a whole number of cells)."""
    from sw1d import Grid

    x_min = -reservoir.length - 4 * dx
    n_cells = int(math.ceil((flume_length - x_min) / dx))
    return Grid(x_min, x_min + n_cells * dx, n_cells)


def run_sw1d_flume(reservoir, *, dx=None, flume_length=None, grid=None, rho, friction_law,
                   friction_method="exact", t_end, output_times, gauges=(), front_threshold,
                   progress=False, scheme="muscl"):
    """sw1d with the reservoir at rest behind the gate (wall upstream, outflow downstream).

    The grid is ``grid``, or :func:`padded_grid` of ``dx`` and ``flume_length``;
    ``friction_law`` None: frictionless, else the HB bed stress ``friction_method``.
    """
    from sw1d import Friction, ShallowWaterParameters, run

    if grid is None:
        grid = padded_grid(reservoir, dx, flume_length)
    friction = None if friction_law is None else Friction(friction_law, method=friction_method)
    model = ShallowWaterParameters(g=GRAVITY, slope=reservoir.theta, rho=rho, friction=friction,
                                   scheme=scheme, boundary_left="wall", boundary_right="outflow")
    h0 = reservoir.initial_depth(model, grid)
    return run(model, grid, h0, t_end=t_end, output_times=output_times, gauges=list(gauges),
               front_threshold=front_threshold, progress=progress)


def build_sph_flume(reservoir, *, dp, flume_length, rho, law, B, mach, cfl, momentum,
                    boundary_stiffness, artificial_viscosity=0.0, u_ref=None, bed_layers=1,
                    bed_layer_spacing=None, wall_stress_form=False, viscous=None, numerics=None):
    """SPHParameters, fluid lattice and walls (bed, upstream end, gate) of the flume.

    Fluid: square lattice of spacing dp inside the wedge (``sph2d.cases.lattice_in_polygon``),
    at rho0 (first row at y = dp/2). Walls: single lines of boundary particles at dp/3 (the
    paper's boundary, its eq. 18 text): an upstream end wall and the gate ("gate") at x = 0,
    1.25 h_g high; the bed runs from one dp behind the wedge tip to ``flume_length``.
    Sound speed c = U_ref / mach with U_ref = 2 sqrt(g cos(theta) h_g), the frictionless
    front-speed scale (or ``u_ref`` [m/s] when given).

    The bed (see :func:`bed_rows`): ``bed_layers`` = 1 is the paper's single line at y = 0;
    ``bed_layers`` = n > 1 adds rows below it at ``bed_layer_spacing`` [m] (default dp/3),
    so that the wall fills more of the kernel support of the fluid above it, with Morris
    et al. (1997)'s extrapolated no-slip velocity on the surface y = 0 (our departure from
    the paper, for the bed-friction question of issue 5).

    ``viscous``: a :class:`~verification.parameters.ViscousParameters` (``None``: the
    explicit viscous terms of the paper; ``integration = "implicit"``: :mod:`sph2d.implicit`).

    ``numerics``: a :class:`~verification.parameters.SPHNumerics` (``None``: the paper's). With
    ``wall_model = "dummy"`` (a departure: Adami et al. 2012, ``sph2d.SPHParameters.wall_model``)
    every wall is :data:`DUMMY_ROWS` rows of particles at spacing dp behind its surface
    (:func:`dummy_walls`), the fluid's first row dp/2 from it; ``bed_layers`` and eq. (18)'s
    K_b are then not used.
    """
    from sph2d import SPHParameters, Wall
    from sph2d.cases import lattice_in_polygon, wall_segment

    theta = reservoir.theta
    spacing = dp / 3.0
    wedge = np.array([[-reservoir.length, 0.0], [0.0, 0.0], [0.0, reservoir.normal_depth]])
    fluid = lattice_in_polygon(wedge, dp)
    x_back = -reservoir.length - dp
    wall_height = 1.25 * reservoir.normal_depth
    if numerics is not None and numerics.wall_model == "dummy":
        walls = dummy_walls(x_back, flume_length, dp, 0.5 * wall_height, wall_height)
    else:
        walls = [
            bed_rows(x_back, flume_length, dp, bed_layers, bed_layer_spacing),
            Wall("upstream", wall_segment((x_back, spacing), (x_back, 0.5 * wall_height), spacing)),
            Wall("gate", wall_segment((0.0, spacing), (0.0, wall_height), spacing)),
        ]
    if u_ref is None:
        u_ref = 2.0 * math.sqrt(GRAVITY * math.cos(theta) * reservoir.normal_depth)
    margin = 10 * dp
    sph = SPHParameters(
        dp=dp, rho0=rho, rheology=law, B=B, u_ref=u_ref, mach=mach,
        gravity=(GRAVITY * math.sin(theta), -GRAVITY * math.cos(theta)),
        momentum=momentum, cfl=cfl, beta=3.0, boundary_stiffness=boundary_stiffness,
        artificial_viscosity=artificial_viscosity, wall_stress_form=wall_stress_form,
        **({} if viscous is None else viscous.sph_options()), **({} if numerics is None else numerics.sph_options()),
        domain=(x_back - margin, flume_length + margin, -margin,
                reservoir.normal_depth + 0.5 + margin),
    )
    return sph, fluid, walls


DUMMY_ROWS = 3
"""Rows of dummy wall particles: 3 dp >= the kernel support 2 h = 2.6 dp of the fluid's first row."""


def dummy_walls(x_back, x_end, dp, upstream_height, gate_height, gate_x=0.0):
    """The flume's walls as dummy particles (Adami et al. 2012): the bed surface y = 0 with
    rows at y = -dp/2, -3 dp/2, ... from x_back - DUMMY_ROWS dp to ``x_end``; the upstream wall
    surface x = x_back + dp (the reservoir's end, x_back being one dp behind it as for the
    paper's walls) and the gate surface ``gate_x`` with columns behind them (upstream of the
    first, downstream of the second) up to their heights. Each particle stands for dp^2.
    The fluid lattice's first row and column lie dp/2 inside these surfaces."""
    from sph2d import Wall

    offsets = (np.arange(DUMMY_ROWS) + 0.5) * dp
    bed_x = np.arange(x_back - DUMMY_ROWS * dp + 0.5 * dp, x_end, dp)
    bed = np.concatenate([np.column_stack([bed_x, np.full_like(bed_x, -d)]) for d in offsets])

    def column(x_surface, height, direction):
        ys = np.arange(0.5 * dp, height, dp)
        return np.concatenate([np.column_stack([np.full_like(ys, x_surface + direction * d), ys]) for d in offsets])

    upstream_surface = x_back + dp
    return [Wall("bed", bed, particle_volume=dp * dp),
            Wall("upstream", column(upstream_surface, upstream_height, -1.0), particle_volume=dp * dp),
            Wall("gate", column(gate_x, gate_height, 1.0), particle_volume=dp * dp)]


def lock_walls(dp, length, depth, flume_length, numerics=None, back_x=None, gate_x=None, height=1.5):
    """The walls of a rectangular lock [-length, 0] x [0, depth] on a flat bed: the paper's
    single lines at dp/3 (bed from ``back_x``, back wall at ``back_x`` and gate at ``gate_x``,
    both ``height`` lock depths high; defaults -length and 0), or with ``numerics.wall_model
    = "dummy"`` :func:`dummy_walls` with their surfaces at x = -length, x = 0 and y = 0 (dp/2
    from the lattice of ``sph2d.cases.lattice_in_box(-length, 0, 0, depth, dp)``)."""
    from sph2d import Wall
    from sph2d.cases import wall_segment

    back_x = -length if back_x is None else back_x
    gate_x = 0.0 if gate_x is None else gate_x
    if numerics is not None and numerics.wall_model == "dummy":
        return dummy_walls(-length - dp, flume_length, dp, height * depth, height * depth, gate_x=0.0)
    spacing = dp / 3.0
    return [Wall("bed", wall_segment((back_x, 0.0), (flume_length, 0.0), spacing)),
            Wall("back", wall_segment((back_x, spacing), (back_x, height * depth), spacing)),
            Wall("gate", wall_segment((gate_x, spacing), (gate_x, height * depth), spacing))]


def bed_rows(x_start, x_end, dp, layers=1, layer_spacing=None, beta=3.0):
    """The bed wall ("bed"): ``layers`` rows of boundary particles at spacing dp/beta along x.

    * ``layers`` = 1: the paper's single line on the bed surface y = 0; each particle
      stands for dp^2/beta (one fluid layer of thickness dp, :class:`sph2d.Wall`'s default).
    * ``layers`` = n > 1: rows at y = 0, -s, ..., -(n - 1) s with s = ``layer_spacing`` [m]
      (default dp/beta); each particle stands for (dp/beta) s, so the rows have the fluid's
      density over a band n s deep (with s = dp/3 and n = 3 the same mass per bed length as
      the single line; n s >= 2h fills the kernel support). The no-slip surface is y = 0:
      a row at depth d_w below it sees the relative velocity times min(4, 1 + d_w / d_i)
      (Morris et al. 1997, :func:`sph2d.boundaries.no_slip_factor`); the top row (d_w = 0)
      acts as the single line does.
    """
    from sph2d import Wall
    from sph2d.cases import wall_segment

    if not (isinstance(layers, (int, np.integer)) and layers >= 1):
        raise ValueError(f"bed_layers must be an integer >= 1, got {layers!r}")
    spacing = dp / beta
    line = wall_segment((x_start, 0.0), (x_end, 0.0), spacing)
    if layers == 1:
        return Wall("bed", line)
    row_spacing = spacing if layer_spacing is None else float(layer_spacing)
    if not (math.isfinite(row_spacing) and row_spacing > 0.0):
        raise ValueError(f"bed_layer_spacing must be positive and finite, got {layer_spacing!r}")
    rows = [line - np.array([0.0, k * row_spacing]) for k in range(int(layers))]
    return Wall("bed", np.concatenate(rows), particle_volume=spacing * row_spacing,
                no_slip_surface=((0.0, 0.0), (0.0, 1.0)))


def damped_start(sph, fluid, walls, relax_steps: int, relax_B: float = 0.0):
    """(Simulation at rest with the gate closed, its snapshot, the dt limits of the last
    damped step) after ``relax_steps`` damped steps (Monaghan 1994,
    :meth:`sph2d.Simulation.relax`).

    With ``relax_B`` > 0 [s] the damped steps use that Papanastasiou B instead of the
    material's, and the run continues from the relaxed positions, densities and masses
    with the material's B. The state at rest does not depend on B (the regularised law
    has no yield at rest: eta_0 = B tau_c), but the damped steps do: they run at the viscous
    limit of eq. (19), dt ~ 0.1 rho h^2 / (B tau_c), and with B = 10 s (eta_0 = 190 Pa s)
    the over-pressure of the damped start decays slowly (laigle-a, measured at dp = 8 mm,
    eq12: mean |p - p_hyd| / max p_hyd = 0.15 / 0.085 / 0.059 / 0.047 after 2804 / 7157 /
    14472 / 29131 steps, pseudo-time 0.12 / 0.29 / 0.58 / 1.16 s; with B = 1 s during the
    damped start, 0.044 after 375 steps and 0.043-0.045 up to 4524 steps; with B = 1 s at
    dp = 5 mm 0.033 / 0.030 after 965 / 1931 steps, at dp = 3 mm 0.038 / 0.024 after 2684 /
    5367 steps (pseudo-time 0.145 / 0.29 s): ``benchmarks/laigle_relaxation.py``).
    Proposed rule: relax_B = 1 s for a pseudo-time of half the reservoir's long-wave
    crossing time L / sqrt(g cos(theta) h_g) (0.58 s for laigle-a; not automated:
    ``Simulation.relax`` counts steps).
    """
    from sph2d import Simulation

    relax_sph = sph
    if relax_B > 0.0 and relax_B != sph.B:
        relax_sph = dataclasses.replace(sph, B=relax_B)
    sim = Simulation(relax_sph, fluid, walls=walls)
    sim.relax(n_steps=relax_steps)
    relaxed = sim.snapshot()
    dt_limits = dict(sim.dt_limits)
    if relax_sph is not sph:
        sim = Simulation(sph, relaxed["positions"], walls=walls, fluid_densities=relaxed["density"],
                         fluid_masses=relaxed["mass"])
    return sim, relaxed, dt_limits


@dataclass(frozen=True)
class Sampling:
    """What :func:`run_release` samples at each output time of an SPH release.

    ``dp`` [m] the particle spacing of the sampling windows; ``rho`` [kg/m^3] turns masses
    into volumes. ``front``: :func:`sph2d.gauges.front_position` (the edge of the layer one
    particle thick); ``volume_front``: the fraction q of :func:`sph2d.gauges.volume_front`
    (None: not sampled); ``gauges``: stations [m] of :func:`sph2d.gauges.layer_thickness`
    and, with ``volume_gauges``, :func:`sph2d.gauges.volume_thickness`; ``profile_times``:
    :func:`sph2d.gauges.thickness_profile` at those times; ``snapshot_times``: particle
    snapshots (for figures); ``final_time``: positions, volumes and the largest speed then.
    """

    dp: float
    rho: float = 1.0
    front: bool = False
    volume_front: float | None = None
    gauges: tuple = ()
    volume_gauges: bool = False
    profile_times: tuple = ()
    snapshot_times: tuple = ()
    final_time: float | None = None


def run_release(label, sim, t_end, output_times, sampling: Sampling, progress=False, snapshots=None):
    """Open the gate (the clock restarts at t = 0), run to ``t_end`` and sample.

    Returns the samples: lists ``t``, ``front``, ``volume_front``, ``h`` (per output, per
    station), ``h_volume``, ``profiles`` [(t, centres, thickness)] and ``final``; particle
    snapshots go into ``snapshots`` (a dict, keyed by the requested time). Checkpoints and
    resume (:func:`verification.runtime.run_sph`) keep both.
    """
    from sph2d.gauges import front_position, layer_thickness, thickness_profile, volume_front, volume_thickness

    from ..runtime import LOGGER, run_sph

    sim.remove_wall("gate")
    sim.time = 0.0
    LOGGER.info("%s: gate removed at once; the clock restarts at t = 0 s", label)
    samples = {"t": [], "front": [], "volume_front": [], "h": [], "h_volume": [], "profiles": [],
               "final": {}}
    snapshots = {} if snapshots is None else snapshots
    dp, stations = sampling.dp, list(sampling.gauges)

    def on_output(s):
        x = s.fluid.x
        samples["t"].append(s.time)
        if stations:
            samples["h"].append(layer_thickness(x[:, 0], x[:, 1], dp, stations))
            if sampling.volume_gauges:
                samples["h_volume"].append(volume_thickness(x[:, 0], dp, stations,
                                                            volume=s.fluid.mass / sampling.rho))
        if sampling.front:
            samples["front"].append(front_position(x[:, 0], x[:, 1], dp))
        if sampling.volume_front is not None:
            samples["volume_front"].append(volume_front(x[:, 0], dp, sampling.volume_front,
                                                        volume=s.fluid.mass / sampling.rho))
        if any(abs(s.time - t) < 1e-9 for t in sampling.profile_times) and not any(
                abs(s.time - p[0]) < 1e-9 for p in samples["profiles"]):
            centres, thickness = thickness_profile(x[:, 0], x[:, 1], dp)
            samples["profiles"].append((s.time, centres, thickness))
        for t in sampling.snapshot_times:
            if abs(s.time - t) < 1e-9 and t not in snapshots:
                snapshots[t] = s.snapshot()
        if sampling.final_time is not None and abs(s.time - sampling.final_time) < 1e-9:
            v = s.fluid.v
            samples["final"].update(x=x.copy(), volume=s.fluid.mass / sampling.rho,
                                    max_speed=float(np.max(np.hypot(v[:, 0], v[:, 1]))))

    run_sph(label, sim, t_end, output_times, on_output, {"samples": samples, "snapshots": snapshots},
            progress=progress)
    return samples


def add_sph_samples(result, label, samples, stations=()):
    """Copy :func:`run_release`'s samples into the long-format tables: gauges.csv and
    volume_gauges.csv (``model,gauge,x,t,h``), front.csv and volume_front.csv
    (``model,t,x_front``), profiles.csv (``model,t,x,h``)."""
    t = np.asarray(samples["t"])
    if samples["h"]:
        h = np.asarray(samples["h"])
        h_volume = np.asarray(samples["h_volume"]) if samples["h_volume"] else None
        for k, station in enumerate(stations):
            result.table("gauges").extend(label, np.full(t.size, k), np.full(t.size, station), t, h[:, k])
            if h_volume is not None:
                result.table("volume_gauges").extend(label, np.full(t.size, k), np.full(t.size, station), t,
                                                     h_volume[:, k])
    if samples["front"]:
        result.table("front").extend(label, t, np.asarray(samples["front"]))
    if samples["volume_front"]:
        result.table("volume_front").extend(label, t, np.asarray(samples["volume_front"]))
    for time_, centres, thickness in samples["profiles"]:
        result.table("profiles").extend(label, np.full(centres.size, time_), centres, thickness)
