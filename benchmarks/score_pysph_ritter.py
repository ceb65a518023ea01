"""Score an outside code on a shared case: PySPH's own dam-break scheme on ``ritter``.

Demonstration of ``python -m verification score`` (issue 14), not part of CI. PySPH
(``pip install pysph``: it needs cython, compyle, cyarray and mako, and compiles its
kernels with the C compiler on first use) runs the case as ``python -m verification spec
ritter`` states it: a water column h0 = 0.1 m, L = 1 m behind a gate at x = 0 on a dry,
frictionless horizontal bed, released at t = 0, to t_end = 0.4 s. The scheme is the one
of PySPH's ``examples/dam_break_2d.py`` (``WCSPHScheme``: Tait equation of state, gamma 7,
c0 = 10 sqrt(2 g h0), Monaghan artificial viscosity alpha = 0.1, PEC integrator,
Wendland quintic kernel, h = 1.3 dp, 4 layers of dummy boundary particles), started from
rest at rho0 with no damped start (as that example does).

Steps:

1. ``--simulate DIR`` (run by the Python that has PySPH, ``--pysph-python``): the PySPH
   run; its particles at every output time (every 0.02 s) go to ``DIR/particles.npz``.
2. In this project's environment: the particles are turned into the case's tables as the
   spec defines them for a particle code: ``profiles.csv`` (the layer thickness per column,
   :func:`sph2d.gauges.thickness_profile`, at t = 0.1, 0.2, 0.4 s) and ``front.csv`` (the
   edge of the layer one particle thick, :func:`sph2d.gauges.front_position`), model
   ``pysph``.
3. ``python -m verification score ritter DIR --as sph --set dp=DP`` (with ``--reference``
   a run folder of ours at the same dp, for the "ours" column of ``score.md``).

Usage::

    python -m venv /tmp/pysph && /tmp/pysph/bin/pip install numpy cython mako cyarray compyle \\
        && /tmp/pysph/bin/pip install --no-build-isolation pysph
    python benchmarks/score_pysph_ritter.py --pysph-python /tmp/pysph/bin/python --dp 0.005 \\
        --out verification-output/pysph-ritter

Measured (2 shared cores, dp = 5 mm, 4,000 fluid particles): see the closing note of
issue 14 and ``verification-output/pysph-ritter/score/score.md`` of a run.
"""
import argparse
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

G = 9.81


def simulate_with_pysph(out_dir: Path, dp: float, h0: float, length: float, flume: float, t_end: float):
    """The PySPH run (needs pysph): particles at every output time -> out_dir/particles.npz."""
    from pysph.base.kernels import WendlandQuintic
    from pysph.base.utils import get_particle_array
    from pysph.solver.application import Application
    from pysph.sph.integrator import PECIntegrator
    from pysph.sph.scheme import WCSPHScheme
    from pysph.solver.utils import iter_output

    rho0, gamma, alpha, hdx = 1000.0, 7.0, 0.1, 1.3
    c0 = 10.0 * np.sqrt(2.0 * G * h0)
    h = hdx * dp
    layers = 4
    output_times = np.round(np.linspace(0.0, t_end, int(round(t_end / 0.02)) + 1), 12)

    class Ritter(Application):
        def create_scheme(self):
            return WCSPHScheme(["fluid"], ["boundary"], dim=2, rho0=rho0, c0=c0, h0=h, hdx=hdx, gy=-G,
                               alpha=alpha, beta=0.0, gamma=gamma, hg_correction=True, update_h=True)

        def configure_scheme(self):
            self.scheme.configure_solver(kernel=WendlandQuintic(dim=2), integrator_cls=PECIntegrator,
                                         tf=t_end, dt=0.125 * h / c0, adaptive_timestep=True, n_damp=50,
                                         fixed_h=False, pfreq=10 ** 9, output_at_times=output_times[1:])

        def create_particles(self):
            # the lock: a cell-centred lattice of spacing dp in [-L, 0] x [0, h0] (the case's)
            xf, yf = np.meshgrid(-length + (np.arange(int(round(length / dp))) + 0.5) * dp,
                                 (np.arange(int(round(h0 / dp))) + 0.5) * dp)
            # the tank: 4 layers of dummy particles under the bed y = 0 and behind x = -L
            xb_bed, yb_bed = np.meshgrid(np.arange(-length - layers * dp, flume + layers * dp, dp) + 0.5 * dp,
                                         -(np.arange(layers) + 0.5) * dp)
            xb_back, yb_back = np.meshgrid(-length - (np.arange(layers) + 0.5) * dp,
                                           (np.arange(int(round(2 * h0 / dp))) + 0.5) * dp)
            xb = np.concatenate([xb_bed.ravel(), xb_back.ravel()])
            yb = np.concatenate([yb_bed.ravel(), yb_back.ravel()])
            m = dp * dp * rho0
            fluid = get_particle_array(name="fluid", x=xf.ravel(), y=yf.ravel(), h=h, m=m, rho=rho0)
            boundary = get_particle_array(name="boundary", x=xb, y=yb, h=h, m=m, rho=rho0)
            self.scheme.setup_properties([fluid, boundary])
            return [fluid, boundary]

    app = Ritter(fname="ritter_pysph", output_dir=str(out_dir / "pysph_output"))
    start = time.perf_counter()
    app.run(argv=["-q"])
    wall = time.perf_counter() - start
    times, xs, ys = [], [], []
    for solver_data, fluid in iter_output(app.output_files, "fluid"):
        times.append(float(solver_data["t"]))
        xs.append(fluid.get("x").copy())
        ys.append(fluid.get("y").copy())
    np.savez(out_dir / "particles.npz", t=np.array(times), x=np.array(xs, dtype=object),
             y=np.array(ys, dtype=object), dp=dp, wall_s=wall, n_fluid=xs[0].size)
    print(f"PySPH: {xs[0].size} fluid particles, {len(times)} outputs, {wall:.1f} s of wall time")


def write_tables(out_dir: Path, results: Path, dp: float, profile_times):
    """particles.npz -> the case's profiles.csv and front.csv (model pysph), as spec ritter states."""
    from sph2d.gauges import front_position, thickness_profile
    from verification.cases.base import Table
    from verification.tables import write_table

    data = np.load(out_dir / "particles.npz", allow_pickle=True)
    profiles, front = Table(("model", "t", "x", "h")), Table(("model", "t", "x_front"))
    for t, x, y in zip(data["t"], data["x"], data["y"]):
        x, y = np.asarray(x, float), np.asarray(y, float)
        front.add("pysph", float(t), front_position(x, y, dp))
        if any(abs(t - s) < 1e-6 for s in profile_times):
            centres, thickness = thickness_profile(x, y, dp)
            profiles.extend("pysph", np.full(centres.size, float(t)), centres, thickness)
    results.mkdir(parents=True, exist_ok=True)
    write_table(results / "profiles.csv", profiles)
    write_table(results / "front.csv", front)
    return float(data["wall_s"]), int(data["n_fluid"])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--simulate", metavar="DIR", help="(internal) run PySPH into DIR")
    parser.add_argument("--pysph-python", default=sys.executable, help="a Python with pysph installed")
    parser.add_argument("--dp", type=float, default=0.005, help="particle spacing [m] (the case's dp)")
    parser.add_argument("--out", default="verification-output/pysph-ritter")
    parser.add_argument("--ours", help="a run folder of our ritter at the same dp (default: run it here)")
    args = parser.parse_args(argv)
    h0, length, flume, t_end = 0.1, 1.0, 1.5, 0.4
    if args.simulate:
        simulate_with_pysph(Path(args.simulate), args.dp, h0, length, flume, t_end)
        return 0
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    subprocess.run([args.pysph_python, __file__, "--simulate", str(out), "--dp", str(args.dp)], check=True)
    wall, n_fluid = write_tables(out, out / "results", args.dp, (0.1, 0.2, 0.4))
    ours = Path(args.ours) if args.ours else out / "ours"
    if not args.ours:
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "verification", "run", "ritter", "--dp", str(args.dp),
                        "--out", str(ours), "--overwrite", "--quiet", "--no-figures"], check=False)
        print(f"ours: {time.perf_counter() - start:.1f} s of wall time (sw1d and SPH)")
    code = subprocess.run([sys.executable, "-m", "verification", "score", "ritter", str(out / "results"),
                           "--as", "sph", "--set", f"dp={args.dp}", "--reference", str(ours),
                           "--out", str(out / "score"), "--overwrite"]).returncode
    print(f"PySPH wall time {wall:.1f} s ({n_fluid} fluid particles); report: {out / 'score' / 'score.md'}")
    return code


if __name__ == "__main__":
    sys.exit(main())
