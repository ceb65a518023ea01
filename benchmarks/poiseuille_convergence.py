"""Convergence study: steady plane Poiseuille flow of a Herschel-Bulkley fluid in SPH.

Channel |y| < b = 1 m, periodic in x, body force G = 1 m/s^2 (rho = 1 kg/m^3, so the
driving gradient is 1 Pa/m); HB law tau_c = 0.3 Pa, K = 0.5 Pa s^n, n = 0.5
(plug half-width 0.3 m), Papanastasiou B = 10 s. Walls: 3 layers of wall particles with
Morris extrapolation (see sph2d.cases.poiseuille_channel). The SPH run starts from the
exact regularised profile and runs for ``--t-end`` (two viscous times of the sheared
layer), so that any discrete departure has developed; it prints one JSON line per
(resolution, form, kernel) with the L2 relative errors against the regularised exact
profile (the model SPH solves) and against analytic.poiseuille_velocity (B -> inf).

    .venv/bin/python benchmarks/poiseuille_convergence.py --n 20 30 40 --form eq14 --kernel cubic_spline

``--gradient-correction off|strain_rate|stress`` and ``--morris-fraction c`` select the
departures from the paper (see sph2d.SPHParameters; defaults stress and 1);
``--stiffness-factor`` the wall repulsion K_b in units of u_max^2. Measured (L2 vs the
regularised profile at 20 / 30 / 40 across, 2 s):

    eq14 cubic_spline  off, 0, K_b 1:    6.1 / 4.3 / 5.4 %     stress, 1, K_b 1:     2.80 / 1.00 / 0.29 %
    eq14 wendland_c2   off, 0, K_b 1:   11.8 / 10.9 / 10.6 %   stress, 1, K_b 1:     1.10 / 0.60 / 1.12 % (drifts)
    eq14 cubic_spline  stress, 1, K_b 0.25:  3.97 / 2.11 / 1.30 %
    eq14 wendland_c2   stress, 1, K_b 0.25:  2.35 / 0.80 / 0.185 %
    eq12 wendland_c2   stress, 1, K_b 1:    38.1 / 38.5 / 38.5 %   (Cleary term's lattice factor)
"""
from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

from analytic import HerschelBulkley, poiseuille_velocity, regularised_poiseuille_velocity
from sph2d import SPHParameters, Simulation
from sph2d.cases import poiseuille_channel

LAW = HerschelBulkley(tau_c=0.3, K=0.5, n=0.5)
HALF_WIDTH = 1.0
G = 1.0


def run_case(n_across, form, kernel, B=10.0, t_end=2.0, start="exact", h_factor=1.3,
             gradient_correction="stress", morris_fraction=1.0, stiffness_factor=1.0):
    # the period must span >= 3 support radii (6 h); walls must fill the support (2 h)
    channel = poiseuille_channel(n_across, HALF_WIDTH, length_cells=max(10, math.ceil(6 * h_factor) + 1),
                                 wall_layers=max(3, math.ceil(2 * h_factor)))
    dp = 2.0 * HALF_WIDTH / n_across
    y0 = channel.fluid_positions[:, 1]
    u_exact0 = regularised_poiseuille_velocity(y0, G=G, half_width=HALF_WIDTH, rheology=LAW, B=B)
    u_ref = float(u_exact0.max())
    params = SPHParameters(dp=dp, rho0=1.0, rheology=LAW, B=B, sound_speed=10.0 * u_ref,
                           gravity=(G, 0.0), momentum=form, kernel=kernel, h_factor=h_factor,
                           boundary_stiffness=stiffness_factor * u_ref ** 2, periodic_x=channel.periodic_x,
                           domain=channel.domain, gradient_correction=gradient_correction,
                           morris_fraction=morris_fraction)
    v0 = np.zeros_like(channel.fluid_positions)
    if start == "exact":
        v0[:, 0] = u_exact0
    sim = Simulation(params, channel.fluid_positions, walls=channel.walls, fluid_velocities=v0)
    t0 = time.perf_counter()
    sim.run(t_end)
    wall = time.perf_counter() - t0
    snap = sim.snapshot()
    y, u = snap["positions"][:, 1], snap["velocities"][:, 0]
    u_reg = regularised_poiseuille_velocity(y, G=G, half_width=HALF_WIDTH, rheology=LAW, B=B)
    u_hb = poiseuille_velocity(y, G=G, half_width=HALF_WIDTH, rheology=LAW)
    return {
        "n_across": n_across, "dp": dp, "form": form, "kernel": kernel, "h_factor": h_factor,
        "gradient_correction": gradient_correction, "morris_fraction": morris_fraction,
        "boundary_stiffness": stiffness_factor * u_ref ** 2, "B": B, "t_end": t_end,
        "steps": sim.step_count, "wall_s": round(wall, 2),
        "l2_rel_error_regularised": float(np.sqrt(np.mean((u - u_reg) ** 2) / np.mean(u_reg ** 2))),
        "l2_rel_error_unregularised": float(np.sqrt(np.mean((u - u_hb) ** 2) / np.mean(u_hb ** 2))),
        "max_u_sph": float(u.max()), "max_u_regularised": float(u_reg.max()),
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, nargs="+", default=[20, 30, 40])
    parser.add_argument("--form", default="eq14", choices=["eq12", "eq14"])
    parser.add_argument("--kernel", default="cubic_spline")
    parser.add_argument("--B", type=float, default=10.0)
    parser.add_argument("--t-end", type=float, default=2.0)
    parser.add_argument("--h-factor", type=float, default=1.3)
    parser.add_argument("--gradient-correction", choices=["off", "strain_rate", "stress"], default="stress",
                        help="Bonet-Lok kernel-gradient correction (see SPHParameters; default stress)")
    parser.add_argument("--morris-fraction", type=float, default=1.0,
                        help="eq. 14: share of div(eta grad v) from Morris' compact operator (0 = paper)")
    parser.add_argument("--stiffness-factor", type=float, default=1.0,
                        help="wall repulsion K_b of eq. 18 in units of u_max^2 (default 1)")
    args = parser.parse_args(argv)
    rows = []
    for n in args.n:
        row = run_case(n, args.form, args.kernel, args.B, args.t_end, h_factor=args.h_factor,
                       gradient_correction=args.gradient_correction, morris_fraction=args.morris_fraction,
                       stiffness_factor=args.stiffness_factor)
        rows.append(row)
        print(json.dumps(row), flush=True)
    for a, b in zip(rows, rows[1:]):
        e1, e2 = a["l2_rel_error_regularised"], b["l2_rel_error_regularised"]
        order = math.log(e1 / e2) / math.log(b["n_across"] / a["n_across"])
        print(json.dumps({"observed_order": order, "between": [a["n_across"], b["n_across"]]}))


if __name__ == "__main__":
    main()
