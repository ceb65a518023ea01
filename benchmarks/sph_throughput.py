"""Serial throughput of sph2d on two cases; one JSON line per case.

* ``dam_break``: PySPH's dam_break_2d (water column 1 m x 2 m at the left of a 4 m x 4 m
  tank, dx = 0.03 m, 2,278 fluid particles, Wendland C2, h = 1.3 dx,
  c0 = 10 sqrt(2 g H)), Newtonian water (mu = 1e-3 Pa s), no artificial viscosity,
  walls as single lines at dx/3 with K_b = g H, simulated to t = 0.25 s (eq. 19 time step,
  CFL 0.5).
* ``hb_reservoir``: the paper's material A (rho 1410, tau_c 19 Pa, K 3.5 Pa s^n, n = 1/3,
  B = 10 s) at rest in a 0.30 m x 0.14 m reservoir behind a gate on a 21 % slope
  (bed-aligned frame), dx = 3 mm, c = 2.32 m/s / 0.2, K_b = g H; its step is
  viscous-limited (eq. 19), so it runs a fixed number of steps (``--steps``, default 400).

Fields: case, fluid_particles, particles (walls included), steps, sim_time [s],
wall_s (excluding numba compilation: a warm-up run comes first), ms_per_step,
fluid_particle_steps_per_s, particle_steps_per_s.

    .venv/bin/python benchmarks/sph_throughput.py                # both cases
    .venv/bin/python benchmarks/sph_throughput.py --case dam_break --t-end 0.25 --dx 0.03
    .venv/bin/python benchmarks/sph_throughput.py --threads 1,2        # the same runs on 1 and 2 threads
    .venv/bin/python benchmarks/sph_throughput.py --case hb_reservoir --viscous implicit
"""
from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

from analytic import HerschelBulkley, newtonian, slope_from_percent
from sph2d import SPHParameters, Simulation, Wall, threads
from sph2d.cases import dam_break_tank, lattice_in_box, wall_segment

G = 9.81


def dam_break(dx):
    tank = dam_break_tank(dp=dx)
    params = SPHParameters(dp=dx, rho0=1000.0, rheology=newtonian(1e-3),
                           sound_speed=10.0 * math.sqrt(2.0 * G * tank.column_height),
                           gravity=(0.0, -G), boundary_stiffness=G * tank.column_height,
                           domain=tank.domain)
    return Simulation(params, tank.fluid_positions, walls=tank.walls, record_diagnostics=False)


def hb_reservoir(dx, length=0.30, height=0.14, viscous="explicit"):
    theta = slope_from_percent(21.0)
    s = dx / 3.0
    fluid = lattice_in_box(0.0, length, 0.0, height, dx)
    walls = [Wall("bed", wall_segment((-dx / 2, -dx / 2), (1.0, -dx / 2), s)),
             Wall("back", wall_segment((-dx / 2, -dx / 2 + s), (-dx / 2, 2 * height), s)),
             Wall("gate", wall_segment((length + dx / 2, -dx / 2 + s), (length + dx / 2, 2 * height), s))]
    params = SPHParameters(dp=dx, rho0=1410.0, rheology=HerschelBulkley(19.0, 3.5, 1.0 / 3.0), B=10.0,
                           u_ref=2.32, mach=0.2, gravity=(G * math.sin(theta), -G * math.cos(theta)),
                           momentum="eq14", boundary_stiffness=G * height, viscous_integration=viscous,
                           domain=(-0.05, 1.05, -0.05, 0.4))
    return Simulation(params, fluid, walls=walls, record_diagnostics=False)


def measure(name, sim, t_end=None, steps=None):
    t0 = time.perf_counter()
    if steps is not None:
        sim.advance(steps)
    else:
        sim.run(t_end)
    wall = time.perf_counter() - t0
    n_fluid, n_all = sim.fluid.n, sim.fluid.n + sim.walls.n
    return {"case": name, "fluid_particles": n_fluid, "particles": n_all, "steps": sim.step_count,
            "sim_time": sim.time, "wall_s": round(wall, 3), "ms_per_step": round(1e3 * wall / sim.step_count, 4),
            "fluid_particle_steps_per_s": round(n_fluid * sim.step_count / wall),
            "particle_steps_per_s": round(n_all * sim.step_count / wall)}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", choices=["dam_break", "hb_reservoir", "all"], default="all")
    parser.add_argument("--dx", type=float, default=None, help="particle spacing [m]")
    parser.add_argument("--t-end", type=float, default=0.25, help="dam break end time [s]")
    parser.add_argument("--steps", type=int, default=None, help="fixed number of steps instead of --t-end")
    parser.add_argument("--threads", default="1", help="comma-separated thread counts, e.g. 1,2 "
                                                       "(sph2d.threads: the same bits on each)")
    parser.add_argument("--viscous", choices=["explicit", "implicit"], default="explicit",
                        help="viscous integration of hb_reservoir (sph2d.implicit)")
    args = parser.parse_args(argv)
    cases = ["dam_break", "hb_reservoir"] if args.case == "all" else [args.case]
    for count in (int(c) for c in args.threads.split(",")):
        threads.set_threads(count)
        for name in cases:
            build = dam_break if name == "dam_break" else (lambda dx: hb_reservoir(dx, viscous=args.viscous))
            dx = args.dx or (0.03 if name == "dam_break" else 0.003)
            build(dx).advance(3)                      # warm-up: loads/compiles every kernel
            sim = build(dx)
            if name == "dam_break" and args.steps is None:
                row = measure(name, sim, t_end=args.t_end)
            else:
                row = measure(name, sim, steps=args.steps or 400)
            row["threads"] = count
            if name == "hb_reservoir":
                row["viscous"] = args.viscous
            print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
