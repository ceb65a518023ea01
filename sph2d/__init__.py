"""sph2d: 2D weakly-compressible SPH for Herschel-Bulkley mud (the reference paper's model).

Physics (equation numbers of the paper): continuity (11); equation of state (15)
p = c^2 (rho - rho0); strain rate from the difference-form SPH velocity gradient,
gamma_dot = sqrt(2 tr D^2); Papanastasiou-regularised HB viscosity (16) from
``analytic.viscosity_scalar``; momentum (12) with the harmonic mean (13) or (14) (full
stress); Monaghan-Kajtar wall force (18) with no-slip through the SPH sums; symplectic
position Verlet with the time step (19); damped start (Monaghan 1994).

Public API::

    from analytic import HerschelBulkley
    from sph2d import SPHParameters, Simulation, Wall
    params = SPHParameters(dp=0.003, rho0=1410.0, rheology=HerschelBulkley(19.0, 3.5, 1/3),
                           B=10.0, u_ref=2.3, mach=0.2,      # or sound_speed=c
                           gravity=(gx, gy), momentum="eq12" | "eq14",
                           kernel="wendland_c2" | "wendland_c4" | "cubic_spline", h_factor=1.3, cfl=0.5,
                           beta=3.0, boundary_stiffness=K_b,
                           periodic_x=None | (x0, x1), periodic_y=None | (y0, y1),
                           domain=(xmin, xmax, ymin, ymax) | None,
                           gradient_correction="stress" | "strain_rate" | "off",
                           morris_fraction=1.0,                # in [0, 1]; eq. 14 only
                           viscous_integration="explicit" | "implicit",   # sph2d.implicit
                           implicit_solver="cg" | "pairwise", implicit_theta=1.0,
                           viscous_corrector=1, implicit_tolerance=1e-6,
                           wall_model="repulsive" | "dummy",  # sph2d.boundaries
                           dummy_mirror="linear" | "adami",   # dummy walls' mirrored velocity
                           no_slip_extrapolation="linear" | "quadratic",  # behind no-slip surfaces
                           density_diffusion=0.0,             # delta-SPH, sph2d.equations
                           shifting=0.0,                      # particle shifting, sph2d.shifting
                           initial_density="reference" | "hydrostatic")   # where relax() starts
    sim = Simulation(params, fluid_positions,                       # (N, 2) [m]
                     walls=[Wall("bed", positions, velocity=(0.0, 0.0)), ...],
                     fluid_velocities=None)
    sim.relax(n_steps=3000)          # damped start, walls fixed, time stays 0
    sim.remove_wall("gate")
    sim.run(t_end, output_times=[...], on_output=callback, progress=False)
    sim.step()                       # one step of eq. (19)'s dt; sim.advance(n_steps)
    sim.time, sim.step_count, sim.dt_next, sim.dt_limits, sim.binding_limit
    sph2d.threads.set_threads(2)     # all kernels on 2 threads, the same bits as on 1
    sim.fluid.x, .v, .rho, .p, .eta, .shear_rate, .mass, .ids   # cell-sorted order!
    sim.snapshot() -> dict           # original particle order, see sph2d.io
    sim.diagnostics                  # dict of arrays (time, dt, kinetic_energy, ...)
    sph2d.io.save_snapshot(path, sim); sph2d.io.load_snapshot(path)

Geometry builders in :mod:`sph2d.cases`: ``lattice_in_box``, ``lattice_in_polygon(polygon,
dp)``, ``wall_segment(p0, p1, spacing)``, ``poiseuille_channel``, ``dam_break_tank``.

An unstable run raises :class:`SimulationUnstable` (time, step, particle, position) and
keeps the last good state. Bad parameters raise ValueError before any kernel runs.

Modules: kernels, neighbours, equations, boundaries, implicit (the backward-Euler viscous
step), shifting, integrator, state, solver, threads (serial or parallel kernels, the same
bits), io, cases, gauges. (The exact regularised Poiseuille profile lives in
``analytic.regularised_poiseuille_velocity``.)

Choices beyond the paper (each documented where it lives): the density is drifted like
a position in the Verlet step (:mod:`sph2d.integrator`); eq. (18) uses Monaghan &
Kajtar's normalised shape and sqrt(K_b) in eq. (19) (:mod:`sph2d.boundaries`); walls may
carry a no-slip surface for Morris et al. (1997) extrapolation, and with eq. (14) the wall
particles carry their own deviatoric stress; eq. (14) uses -(2/3) eta div(v) I (paper
eq. 6 drops the eta).

Implicit viscosity (a departure, off by default: ``viscous_integration="implicit"``,
:mod:`sph2d.implicit`): the pairwise viscous terms (eq. 12's Cleary term, eq. 14's Morris
compact part, their wall terms) backward in time with a Picard corrector, the rest
explicit; eq. (19)'s viscous limit then no longer applies (laigle-a at dp = 3 mm: 30x
larger steps).

Issue 15's departures, each off by default here (some cases turn them on, on their measured
tables: docs/model_guide.md): Adami et al. (2012) dummy walls (``wall_model="dummy"``; where a
wall has a no-slip surface their mirrored velocity extrapolates each fluid velocity by the
ratio of the distances, exact for a linear shear, ``dummy_mirror="linear"``, or is Adami's own,
``"adami"``), the quadratic no-slip fit (``no_slip_extrapolation="quadratic"``, either wall
model: each wall particle behind a no-slip surface carries the value and gradient at its depth
of a quadratic, zero on the surface, fitted to its fluid neighbours, where Morris et al.'s
mirror continues only a linear shear; :func:`sph2d.boundaries.quadratic_wall_fields`),
delta-SPH density diffusion (``density_diffusion``), particle shifting (``shifting``,
Lind et al. 2012 with Skillen et al. 2013's coefficient, not at free surfaces), and the damped
start from each column's hydrostatic densities (``initial_density="hydrostatic"``,
:func:`sph2d.cases.hydrostatic_densities`: from rho0 a fixed number of damped steps is a
pseudo-time that shrinks with dp, too short at fine dp for the fluid body's acoustic collapse).

Two departures from the paper for accuracy, both on by default and both keeping every
momentum sum antisymmetric (linear momentum conserved to round-off; eq. 12 also angular):

* ``gradient_correction`` (Bonet & Lok 1999, :mod:`sph2d.equations`): the velocity
  gradient is renormalised by the moment matrix M_i (exact for linear fields; M_i's
  eigenvalues floored at 0.5 where the support is mostly empty); with ``"stress"``,
  eq. (14)'s deviatoric stress divergence uses the pair-averaged corrected gradient.
  Why: the plain sums carry a lattice factor M = 0.974 (Wendland C2) / 1.011 (cubic
  spline) at h = 1.3 dp per gradient pass, which does not shrink with dp, and a stress
  bias e becomes ~e/n in an HB velocity.
* ``morris_fraction`` (eq. 14 only): div(eta grad v) from Morris et al. (1997)'s compact
  velocity-difference operator instead of the two-pass sum, which is blind to a
  zig-zag between particle rows (the "odd-even" noise of eq. 14).

Measured (benchmarks/poiseuille_convergence.py; HB channel n = 0.5, 3 wall layers, 2 s
from the exact profile; L2 relative error at 20 / 30 / 40 particles across; K_b the wall
repulsion of eq. 18):

* eq. (14), cubic spline, h = 1.3 dp, K_b = u_max^2: paper's sums 6.1 / 4.3 / 5.4 %
  (earlier measurement); "strain_rate" 5.6 / 3.5 / 4.7 %; "stress" 5.4 / 1.9 / 3.8 %
  (odd-even rows); "stress" + Morris (default)
  2.80 / 1.00 / 0.29 %. With K_b = u_max^2 / 4 (default settings): 3.97 / 2.11 / 1.30 %.
* eq. (14), Wendland C2, h = 1.3 dp, K_b = u_max^2: paper's sums 11.8 / 10.9 / 10.6 %
  (earlier measurement; 11.8 % at 20 across re-measured);
  "strain_rate" 10.1 / 9.0 / 8.6 %; "stress" 5.8 / 4.2 / 2.9 % (odd-even rows); "stress"
  + Morris (default) 1.10 / 0.60 / 1.12 %, the last drifting (u_max +0.9 % at 2 s and
  growing; 30 across at 4 s: 1.4 %). With K_b = u_max^2 / 4 (default settings):
  2.35 / 0.80 / 0.185 %. Known limit: at 40 across the Wendland channel drifts slowly
  (u_max +0.25 % between t = 2 and 4 s with K_b = u_max^2 / 4, 0.24 % L2 at 4 s; about
  4x faster with K_b = u_max^2, which also compresses the near-wall layer, rho +0.2 % vs
  +0.07 %); the cubic spline shows no drift (40 across, K_b = u_max^2, 4 s: 0.26 %).
  Cause not pinned down.
* The zig-zag instability of the paper's eq. (14) (previous measurement: unstable after
  ~3 s at 40 across) is not seen with the defaults: 4 s runs (Wendland 20 / 30 / 40
  across, cubic 40 across) complete, the cubic one with cross-flow below 0.25 % of u_max
  and 0.26 % L2 at 4 s. tests/sph2d/test_odd_even_mode.py shows why: the two-pass sum
  returns exactly 0 for the zig-zag, the Morris part damps it at ~3 nu/dp^2.
* Free-surface flows are sensitive to these options: a 0.1 m x 0.1 m material-A column
  (dp = 5 mm, single-line walls, eq. 14) has its front at t = 0.4 s at 0.584 m (paper's
  sums), 0.551 m ("stress", Morris 0), 0.492 m (defaults): no exact reference decides
  there (the single-line walls are 24-28 % off in the HB channel with every option).
* eq. (12): its Cleary/Monaghan viscous term under-estimates a shear Laplacian on a
  square lattice by a factor (0.56 / 0.76 / 0.81 / 0.89 / 0.96 of it at h/dp = 1.0 / 1.2
  / 1.3 / 1.5 / 2.0, Wendland C2; the x_ij^2 weighting of v_ij . r_ij) that does not
  shrink with dp: eq. (12) cannot converge at fixed h/dp (HB channel 26 % too fast at
  h = 1.3 dp). The gradient correction does not touch this term. Use h = 2 dp with
  eq. (12) where accuracy matters.
"""
from . import cases, io, kernels, threads
from .kernels import KERNELS
from .solver import Simulation, SimulationUnstable
from .state import FluidState, SPHParameters, Wall

__all__ = ["SPHParameters", "Simulation", "SimulationUnstable", "Wall", "FluidState",
           "KERNELS", "cases", "io", "kernels", "threads"]
