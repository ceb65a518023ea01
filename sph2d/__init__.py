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
                           kernel="wendland_c2" | "cubic_spline", h_factor=1.3, cfl=0.5,
                           beta=3.0, boundary_stiffness=K_b,
                           periodic_x=None | (x0, x1), periodic_y=None | (y0, y1),
                           domain=(xmin, xmax, ymin, ymax) | None)
    sim = Simulation(params, fluid_positions,                       # (N, 2) [m]
                     walls=[Wall("bed", positions, velocity=(0.0, 0.0)), ...],
                     fluid_velocities=None)
    sim.relax(n_steps=3000)          # damped start, walls fixed, time stays 0
    sim.remove_wall("gate")
    sim.run(t_end, output_times=[...], on_output=callback, progress=False)
    sim.step()                       # one step of eq. (19)'s dt; sim.advance(n_steps)
    sim.time, sim.step_count, sim.dt_next, sim.dt_limits
    sim.fluid.x, .v, .rho, .p, .eta, .shear_rate, .mass, .ids   # cell-sorted order!
    sim.snapshot() -> dict           # original particle order, see sph2d.io
    sim.diagnostics                  # dict of arrays (time, dt, kinetic_energy, ...)
    sph2d.io.save_snapshot(path, sim); sph2d.io.load_snapshot(path)

Geometry builders in :mod:`sph2d.cases`: ``lattice_in_box``, ``lattice_in_polygon(polygon,
dp)``, ``wall_segment(p0, p1, spacing)``, ``poiseuille_channel``, ``dam_break_tank``.

An unstable run raises :class:`SimulationUnstable` (time, step, particle, position) and
keeps the last good state. Bad parameters raise ValueError before any kernel runs.

Modules: kernels, neighbours, equations, boundaries, integrator, state, solver, io, cases,
reference (exact steady Poiseuille profile of the regularised law, for verification).

Choices beyond the paper (each documented where it lives): the density is drifted like
a position in the Verlet step (:mod:`sph2d.integrator`); eq. (18) uses Monaghan &
Kajtar's normalised shape and sqrt(K_b) in eq. (19) (:mod:`sph2d.boundaries`); walls may
carry a no-slip surface for Morris et al. (1997) extrapolation, and with eq. (14) the wall
particles carry their own deviatoric stress; eq. (14) uses -(2/3) eta div(v) I (paper
eq. 6 drops the eta).

Known accuracy limits (measured, see benchmarks/poiseuille_convergence.py and the tests):
on a square lattice at h = 1.3 dp the Cleary/Monaghan viscous term of eq. (12)
under-estimates a shear Laplacian by 20 % (Wendland C2) / 13 % (cubic spline), an error
that does not shrink with dp at fixed h/dp: in the HB channel (n = 0.5) eq. (12) flows
26 % too fast at t = 2 s and is still accelerating at 4 s (35 %). Eq. (14) with the cubic
spline is within 4-6 % of the exact HB channel profile at 20-40 particles across up to
t = 2 s, limited by an odd-even mode that its two-pass (gradient, then divergence)
operator does not damp; on longer runs the cross-stream velocity noise of eq. (14) grows
(independently of dt: halving the CFL changes nothing) and at 40 across the channel run
goes unstable after ~3 s (~60,000 steps). Eq. (12) stays quiet.
"""
from . import cases, io, kernels
from .kernels import KERNELS
from .solver import Simulation, SimulationUnstable
from .state import FluidState, SPHParameters, Wall

__all__ = ["SPHParameters", "Simulation", "SimulationUnstable", "Wall", "FluidState",
           "KERNELS", "cases", "io", "kernels"]
