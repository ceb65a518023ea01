"""laigle-a: the damped start by pseudo-time instead of a step count (issue 5, question 3).

The case's damped start (``Simulation.relax``: Monaghan 1994, velocities x (1 - 0.02) each
step, gate closed) runs ``relax_steps`` steps. Its steps run at the viscous limit of eq. (19)
with eta_0 = B tau_c = 190 Pa s (dt ~ 4e-5 s at dp = 8 mm, ~ dp^2), so a fixed step count is
a pseudo-time that shrinks as dp^2. This script relaxes the case's wedge for a given
pseudo-time, measured in units of the reservoir's long-wave crossing time

    T_wave = L / sqrt(g cos(theta) h_g)     (0.58 s for laigle-a: L = 0.681 m, h_g = 0.143 m),

and prints at checkpoints the case's metric mean |p - p_hyd| / max p_hyd, its signed mean,
the kinetic energy and max |v|, optionally with a smaller Papanastasiou B during the damped
start only (``--relax-B``: the rest state of the regularised law does not depend on B, its
viscous time-step limit does, by 1/B).

    PYTHONPATH=. python benchmarks/laigle_relaxation.py --dp 0.008 --waves 0.5 1 2 3 [--relax-B 1]

It calls ``Simulation._advance(damping=0.02)``, the step ``relax()`` takes (a private method:
a benchmark, not an API).
"""
import argparse
import dataclasses
import math
import time

import numpy as np


def main():
    from sph2d import Simulation
    from verification.cases import laigle_a
    from verification.cases.common import GRAVITY
    from verification.overrides import apply_overrides

    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--dp", type=float, default=0.008)
    parser.add_argument("--momentum", default="eq12", choices=("eq12", "eq14"))
    parser.add_argument("--waves", type=float, nargs="+", default=[0.5, 1.0, 2.0, 3.0],
                        help="checkpoints, in units of T_wave")
    parser.add_argument("--relax-B", type=float, default=None,
                        help="Papanastasiou B [s] during the damped start (default: the case's)")
    parser.add_argument("--bed-layers", type=int, default=1)
    parser.add_argument("--bed-layer-spacing", type=float, default=1.0 / 3.0)
    args = parser.parse_args()

    params = apply_overrides(laigle_a.CASE.parameters, [
        f"dp={args.dp}", f"bed_layers={args.bed_layers}", f"bed_layer_spacing={args.bed_layer_spacing}"])
    geometry = laigle_a.reservoir_geometry(params)
    t_wave = geometry.length / math.sqrt(GRAVITY * math.cos(geometry.theta) * geometry.normal_depth)
    sph, fluid, walls = laigle_a._build_sph(params, geometry, args.momentum)
    if args.relax_B is not None:
        sph = dataclasses.replace(sph, B=args.relax_B)
    sim = Simulation(sph, fluid, walls=walls)
    mass = sim.fluid.mass
    print(f"# dp={args.dp:g} {args.momentum} B during relaxation = {sph.B:g} s, bed_layers="
          f"{args.bed_layers}, T_wave = {t_wave:.3f} s, {fluid.shape[0]} particles")
    print("waves  pseudo-time[s]  steps  err    signed  KE[J/m]   max|v|[m/s]  wall[s]")
    start = time.perf_counter()
    pseudo_time, steps = 0.0, 0
    for waves in sorted(args.waves):
        while pseudo_time < waves * t_wave:
            pseudo_time += sim._advance(damping=0.02)
            steps += 1
        snap = sim.snapshot()
        x, y = snap["positions"][:, 0], snap["positions"][:, 1]
        hydrostatic = geometry.hydrostatic_pressure(x, y, params.rho)
        error = snap["pressure"] - hydrostatic
        speed2 = np.sum(snap["velocities"] ** 2, axis=1)
        print(f"{waves:5.2f}  {pseudo_time:14.3f}  {steps:5d}  {np.mean(np.abs(error)) / hydrostatic.max():.3f}  "
              f"{np.mean(error) / hydrostatic.max():+.3f}  {0.5 * np.sum(mass * speed2):.2e}  "
              f"{math.sqrt(speed2.max()):.2e}     {time.perf_counter() - start:.0f}", flush=True)


if __name__ == "__main__":
    main()
