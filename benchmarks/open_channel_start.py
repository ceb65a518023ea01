"""open-channel-hb: the SPH layer's start-up against FiPy, from rho0 or from the hydrostatic
densities, row by row (the diagnosis behind ``sph.initial_density = "hydrostatic"``).

The case's damped start is 1000 steps. From rho0 they must build the layer's whole pressure,
an over-damped collapse over several acoustic periods 4 H / c (0.13 s here), while 1000 steps
of the binding explicit viscous dt are 0.06 / 0.03 s at 20 / 40 layers: the layer starts
under-compressed and breathes. This script prints, at each time, the relative L2 of the row
velocities against FiPy's start-up, the largest vertical speed (the breathing), and per row:
u / u_FiPy, the SPH strain rate and viscosity against FiPy's |du/dz| and eta_B(|du/dz|).

    PYTHONPATH=. python benchmarks/open_channel_start.py --layers 20 --start reference hydrostatic
    PYTHONPATH=. python benchmarks/open_channel_start.py --layers 10 --newtonian 3 --times 1 1.5 2 2.5 \\
        --h-factor 1.3 2.0

``--newtonian ETA`` replaces the HB law by a Newtonian fluid (eta = ETA Pa s), whose start-up
shows the arrangement error that remains (the rows slide past each other and the kernel
sums of the lattice change with their offset; smaller with ``--h-factor 2``, the case's
``h_factor``). ``--set`` takes the case's overrides (``--set kernel=cubic_spline``).
"""
import argparse
import time

import numpy as np


def main():
    from analytic import startup_open_channel
    from verification.cases import open_channel_hb as case
    from verification.cases.common import GRAVITY
    from verification.overrides import apply_overrides

    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--layers", type=int, default=20, help="particles across the 1 m layer")
    parser.add_argument("--start", nargs="+", default=["reference", "hydrostatic"],
                        choices=("reference", "hydrostatic"), help="sph.initial_density values to run")
    parser.add_argument("--times", type=float, nargs="+", default=[0.25, 0.5, 1.0])
    parser.add_argument("--newtonian", type=float, default=None, help="a Newtonian fluid of this eta [Pa s]")
    parser.add_argument("--h-factor", type=float, nargs="+", default=[1.3])
    parser.add_argument("--rows", type=int, default=10, help="rows printed per time (evenly spread)")
    parser.add_argument("--set", action="append", default=[], help="case override key=value")
    args = parser.parse_args()

    newtonian = [] if args.newtonian is None else ["rheology.tau_c=0", f"rheology.K={args.newtonian!r}",
                                                    "rheology.n=1"]
    params = apply_overrides(case.CASE.parameters, [f"dp={1.0 / args.layers!r}"] + newtonian + args.set)
    law, B, depth, theta = case._geometry(params)
    times = sorted(args.times)
    z_ref = np.linspace(0.0, depth, 801)
    reference = startup_open_channel(z_ref, times, depth=depth, slope=theta, rho=params.rho, rheology=law,
                                     B=B, g=GRAVITY, n_cells=400)
    n, dp = args.layers, params.dp
    shown = sorted(set(np.linspace(0, n - 1, min(args.rows, n)).round().astype(int)))
    for h_factor in args.h_factor:
        for start in args.start:
            run_params = apply_overrides(params, [f"sph.initial_density={start}"])
            began = time.perf_counter()
            sim = case.layer_simulation(apply_overrides(run_params, [f"h_factor={h_factor!r}"]))
            vertical = []
            snapshots = sim.run(times[-1], output_times=times,
                                on_step=lambda s: vertical.append(float(np.abs(s.fluid.v[:, 1]).max())))
            wall = time.perf_counter() - began
            print(f"\n{n} layers, h = {h_factor:g} dp, start {start}: {sim.step_count} steps, "
                  f"{sim.step_count * sim.fluid.n / wall:.3g} particle-steps/s, wall {wall:.1f} s, "
                  f"largest vertical speed {max(vertical):.3g} m/s")
            for t, snap, u_fipy in zip(times, snapshots, reference):
                z, u = snap["positions"][:, 1], snap["velocities"][:, 0]
                row = np.clip(np.floor(z / dp).astype(int), 0, n - 1)
                count = np.bincount(row, minlength=n)

                def mean(values):
                    return np.bincount(row, values, n) / count

                z_row = (np.arange(n) + 0.5) * dp
                u_row, u_ref = mean(u), np.interp(z_row, z_ref, u_fipy)
                rate_ref = np.abs(np.interp(z_row, z_ref, np.gradient(u_fipy, z_ref)))
                eta_ref = law.viscosity(rate_ref, B=B)
                rate, eta = mean(snap["shear_rate"]), mean(snap["viscosity"])
                l2 = np.linalg.norm(u_row - u_ref) / np.linalg.norm(u_ref)
                rms_w = np.sqrt(np.mean(snap["velocities"][:, 1] ** 2))
                print(f"  t = {t:g} s: relative L2 {100 * l2:.2f} %, rms w {rms_w:.2g} m/s")
                for k in shown:
                    print(f"    z = {z_row[k]:.3f} m  u/u_FiPy {u_row[k] / u_ref[k]:.3f}  strain rate {rate[k]:.3f} "
                          f"(FiPy {rate_ref[k]:.3f}) 1/s  eta {eta[k]:.3f} (FiPy {eta_ref[k]:.3f}) Pa s")


if __name__ == "__main__":
    main()
