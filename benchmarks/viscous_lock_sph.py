"""viscous-lock SPH: how long it runs, what it costs, and how close its viscous step is
to the integrator's stability limit.

Runs the case's own SPH set-up (``verification.cases.viscous_lock.build_sph``, damped
start, gate removed at t = 0) with any ``--set`` override of the case, and prints

* the run: simulated time reached (or the instability: particle, position, velocity,
  density, fluid and wall neighbours, the last kinetic-energy / max density-deviation
  samples of ``sim.diagnostics``), steps, wall time, steps/s and wall seconds per
  simulated second; the front vs the Birnbaum data with the case metric (max relative
  deviation over [sph_compare_from, t reached]);
* with ``--stability-every S``: every S simulated seconds, the velocity Jacobian
  J = d(acceleration)/d(velocity) of the full force evaluation (finite differences,
  positions and densities frozen) and, for each eigenvalue mu of J, the amplification
  per step of the position-Verlet kick with the predicted mid-point velocity
  (``sph2d.integrator``): with z = -mu dt a viscous mode obeys
  r^2 + (3 z / 2 - 1) r - z / 2 = 0, stable (|r| <= 1) only for 0 <= z <= 1 (real z)
  -- half the range 0 <= z <= 2 of an explicit Euler kick. Printed: max Re(z), max |r|.
  The Jacobian is built with the public API only: one new ``Simulation`` (which
  evaluates the forces of its initial state) per perturbed velocity component, so it
  costs ~2N force evaluations (~5-20 s at N = 462).

Measured (2 shared cores, noisy; dp = 6 mm, N = 462 unless said; see the case docstring):

    # the paper's step with eq. (12): max Re(z) 1.04 / 1.05 at t = 0.2 / 0.4 s, 3-4
    # growing modes, a particle at 2.8 m/s (the slump's maximum is 0.48 m/s)
    .venv/bin/python benchmarks/viscous_lock_sph.py --set momentum=eq12 \
        --set viscous_dt_factor=0.1 --set sph_t_end=0.4 --stability-every 0.2
    # the case's defaults (eq. 14, factor 0.05) to 25 s: completed, 188131 steps, 191 s
    # (984 steps/s, 7.65 s per simulated s), max Re(z) 0.29-0.40 at t = 5, 10, 20, 25 s,
    # front vs data 17.5 % (at t = 0.34 s), front at 25 s 0.5595 m (data 0.5214 m)
    .venv/bin/python benchmarks/viscous_lock_sph.py --set sph_t_end=25 --stability-every 5
    # cost at finer spacing, 0.35 s: dp = 3 mm (N = 1876) 11765 steps, 428 steps/s, 78 s per
    # simulated s (25 s: ~33 min); dp = 4 mm (N = 1050) 672 steps/s, 28 s per simulated s
    .venv/bin/python benchmarks/viscous_lock_sph.py --set dp=0.001 --set sph_t_end=0.35
"""
from __future__ import annotations

import argparse
import json
import time

import numpy as np

from sph2d import Simulation, SimulationUnstable
from sph2d.gauges import front_position
from verification.cases.viscous_lock import CASE, build_sph, load_front_data, sph_output_times
from verification.compare import max_relative_deviation
from verification.overrides import apply_overrides


def verlet_amplification(z):
    """Largest |root| of r^2 + (3z/2 - 1) r - z/2 = 0 (complex z allowed): the growth
    per step of a mode a = -(z/dt) v under sph2d's kick with v_pred = v_n + dt/2 a_prev."""
    z = np.asarray(z, dtype=complex)
    b = 1.5 * z - 1.0
    root = np.sqrt(b * b + 2.0 * z)
    return np.maximum(np.abs(0.5 * (-b + root)), np.abs(0.5 * (-b - root)))


def velocity_jacobian(sim, delta=1e-6):
    """d a / d v (2N x 2N, original particle order, entries [2 i + a, 2 j + b]) at the
    current positions and densities, by forward differences of ``delta`` [m/s]."""
    snap = sim.snapshot()
    walls = list(sim.walls.walls.values())
    x, v, rho, mass = snap["positions"], snap["velocities"], snap["density"], snap["mass"]

    def acceleration(velocities):
        probe = Simulation(sim.params, x, walls=walls, fluid_velocities=velocities,
                           fluid_densities=rho, fluid_masses=mass, record_diagnostics=False)
        out = np.empty_like(velocities)
        out[probe.fluid.ids] = probe.fluid.acceleration
        return out.ravel()

    base = acceleration(v)
    jacobian = np.empty((base.size, base.size))
    for k in range(base.size):
        shifted = v.copy().ravel()
        shifted[k] += delta
        jacobian[:, k] = (acceleration(shifted.reshape(-1, 2)) - base) / delta
    return jacobian, x


def stability_report(sim, delta=1e-6):
    jacobian, x = velocity_jacobian(sim, delta)
    mu, vectors = np.linalg.eig(jacobian)
    z = -mu * sim.dt_next
    growth = verlet_amplification(z)
    worst = int(np.argmax(growth))
    stiff = int(np.argmax(z.real))
    where = int(np.argmax(np.abs(vectors[:, stiff]).reshape(-1, 2).sum(axis=1)))
    return dict(t=round(sim.time, 4), dt=sim.dt_next, max_re_z=float(z.real.max()),
                stiffest_mode_at=[round(float(c), 4) for c in x[where]],
                max_growth_per_step=float(growth[worst]), worst_z=[float(z[worst].real), float(z[worst].imag)],
                unstable_modes=int(np.count_nonzero(growth > 1.0 + 1e-4)))


def describe_particle(sim, particle):
    """Where the unstable particle was in the last good state."""
    f = sim.fluid
    k = int(np.flatnonzero(f.ids == particle)[0])
    support = sim.support
    r_fluid = np.hypot(*(f.x - f.x[k]).T)
    r_wall = np.hypot(*(sim.walls.x - f.x[k]).T)
    return dict(position=f.x[k].tolist(), velocity=f.v[k].tolist(), density=float(f.rho[k]),
                viscosity=float(f.eta[k]), shear_rate=float(f.shear_rate[k]),
                fluid_neighbours=int(np.count_nonzero(r_fluid < support) - 1),
                wall_neighbours=int(np.count_nonzero(r_wall < support)),
                nearest_wall_dp=float(r_wall.min() / sim.params.dp))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override a viscous-lock parameter (as `verification run --set`)")
    parser.add_argument("--stability-every", type=float, default=0.0, metavar="S",
                        help="velocity-Jacobian stability check every S simulated seconds (0: off)")
    parser.add_argument("--stability-delta", type=float, default=1e-6, metavar="DV",
                        help="velocity perturbation of the finite differences [m/s] (default 1e-6)")
    args = parser.parse_args()
    params = apply_overrides(CASE.parameters, args.set)
    sph, fluid, walls = build_sph(params)
    sim = Simulation(sph, fluid, walls=walls)
    start = time.perf_counter()
    sim.relax(n_steps=params.relax_steps)
    relax_s = time.perf_counter() - start
    sim.remove_wall("gate")
    sim.time = 0.0
    first_step, first_sample = sim.step_count, len(sim.diagnostics["time"])
    checks, fronts = [], []
    next_check = [0.0]

    def on_output(s):
        fronts.append((s.time, front_position(s.fluid.x[:, 0], s.fluid.x[:, 1], sph.dp)))
        if args.stability_every > 0 and s.time >= next_check[0] - 1e-9:
            checks.append(stability_report(s, args.stability_delta))
            print(json.dumps({"stability": checks[-1]}), flush=True)
            next_check[0] += args.stability_every

    record = dict(overrides=args.set, dp_m=sph.dp, fluid_particles=int(fluid.shape[0]),
                  momentum=sph.momentum, mach=sph.mach, cfl=sph.cfl,
                  viscous_dt_factor=sph.viscous_dt_factor, relax_s=round(relax_s, 2))
    start = time.perf_counter()
    check_s = 0.0
    try:
        sim.run(params.sph_t_end, sph_output_times(params), on_output)
        record["status"] = "completed"
    except SimulationUnstable as error:
        record["status"] = "unstable"
        record["unstable"] = dict(time=error.time, particle=error.particle,
                                  last_good=describe_particle(sim, error.particle))
        print(error, flush=True)
    wall = time.perf_counter() - start
    steps = sim.step_count - first_step
    d = {k: v[first_sample:] for k, v in sim.diagnostics.items()}
    tail = slice(max(0, len(d["time"]) - 10), None)
    record.update(t_reached=round(sim.time, 5), steps=steps, wall_s=round(wall, 1),
                  steps_per_s=round(steps / wall), wall_s_per_simulated_s=round(wall / max(sim.time, 1e-12), 2),
                  last_steps=dict(time=d["time"][tail].round(6).tolist(),
                                  kinetic_energy=d["kinetic_energy"][tail].round(5).tolist(),
                                  max_density_deviation=d["max_density_deviation"][tail].round(4).tolist(),
                                  max_speed=d["max_speed"][tail].round(3).tolist()),
                  max_speed_after_0_1_s=float(d["max_speed"][d["time"] > 0.1].max()) if sim.time > 0.1 else None)
    if args.stability_every > 0:
        record["stability_max_re_z"] = max(c["max_re_z"] for c in checks)
        record["stability_max_growth"] = max(c["max_growth_per_step"] for c in checks)
    t_front, x_front = np.array(fronts).T
    t_data, x_data = load_front_data()
    t_max = min(params.sph_t_end, t_front[-1])
    if t_max > params.sph_compare_from:
        record["front_vs_data_max_rel_dev"] = round(max_relative_deviation(
            t_front, x_front, t_data, x_data, t_min=params.sph_compare_from, t_max=t_max), 4)
    record["front"] = {f"{t:g}": round(float(np.interp(t, t_front, x_front)), 4)
                       for t in (0.3, 1.0, 2.0, 3.0, 5.0, 10.0, 15.0, 20.0, 25.0) if t <= t_front[-1]}
    record["data"] = {t: round(float(np.interp(float(t), t_data, x_data)), 4) for t in record["front"]}
    print(json.dumps(record))


if __name__ == "__main__":
    main()
