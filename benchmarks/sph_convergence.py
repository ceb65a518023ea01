"""SPH convergence tables: one case, three (or more) resolutions, several discretisations.

For each discretisation (``--configs``: named sets of case overrides, below) and each
resolution it runs the case's SPH model (plus the models the metrics compare with) and
prints one JSON line with every SPH metric's value; then, per metric and discretisation,
the observed order of convergence (least-squares slope of log(value) against log(dp),
meaningful for error metrics that tend to 0) and, over the last three resolutions when they
share one ratio, Richardson's order and extrapolated limit (for an error that tends to a
model difference; ``verification.cases.ConvergenceCheck``).

Discretisations (``CONFIGS``):

* ``paper``: the paper's walls (eq. 18), no density diffusion and the damped start from rho0,
  whatever the case's defaults;
* ``dummy``: Adami et al. (2012) dummy walls (``sph.wall_model = "dummy"``), no diffusion;
  ``dummy-adami`` the same with Adami's own mirrored velocity (``sph.dummy_mirror = "adami"``)
  where a wall has a no-slip surface (the channels);
* ``dummy-delta``: dummy walls and delta-SPH density diffusion (delta = 0.1);
* ``delta``: the paper's walls with delta-SPH;
* ``shift``, ``delta-shift``, ``dummy-delta-shift``: the same with particle shifting
  (``sph.shifting = 2``, :mod:`sph2d.shifting`); the others have none;
* ``fit``, ``dummy-fit``: the paper's or dummy walls with the quadratic no-slip fit behind a
  no-slip surface (``sph.no_slip_extrapolation = "quadratic"``, the channels); the others
  keep Morris's linear mirror there.

    python benchmarks/sph_convergence.py laigle-a --dps 0.008,0.005,0.003 --configs paper,dummy
    python benchmarks/sph_convergence.py open-channel-hb --dps 0.1,0.05,0.025 --set t_end=4
"""
from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

_LINEAR = "sph.no_slip_extrapolation=linear"
CONFIGS = {
    "paper": ["sph.wall_model=repulsive", "sph.density_diffusion=0", "sph.shifting=0",
              "sph.initial_density=reference", _LINEAR],
    "dummy": ["sph.wall_model=dummy", "sph.density_diffusion=0", "sph.shifting=0", _LINEAR],
    "dummy-adami": ["sph.wall_model=dummy", "sph.dummy_mirror=adami", "sph.density_diffusion=0", "sph.shifting=0",
                    _LINEAR],
    "dummy-delta": ["sph.wall_model=dummy", "sph.density_diffusion=0.1", "sph.shifting=0", _LINEAR],
    "delta": ["sph.wall_model=repulsive", "sph.density_diffusion=0.1", "sph.shifting=0", _LINEAR],
    "delta-shift": ["sph.wall_model=repulsive", "sph.density_diffusion=0.1", "sph.shifting=2", _LINEAR],
    "dummy-delta-shift": ["sph.wall_model=dummy", "sph.density_diffusion=0.1", "sph.shifting=2", _LINEAR],
    "shift": ["sph.wall_model=repulsive", "sph.density_diffusion=0", "sph.shifting=2", _LINEAR],
    "fit": ["sph.wall_model=repulsive", "sph.density_diffusion=0", "sph.shifting=0",
            "sph.no_slip_extrapolation=quadratic"],
    "dummy-fit": ["sph.wall_model=dummy", "sph.density_diffusion=0", "sph.shifting=0",
                  "sph.no_slip_extrapolation=quadratic"],
}

RESOLUTION_KEY = {"deposit-slope": "sph_dp", "deposit-slump": "sph_dp"}


def run(case_name, dp, config, extra, progress, only_models=None):
    from verification.cases import CASES
    from verification.overrides import apply_overrides

    case = CASES[case_name]
    key = RESOLUTION_KEY.get(case_name, "dp")
    params = apply_overrides(case.parameters, [f"{key}={dp}", *CONFIGS[config], *extra])
    models = tuple(m for m in case.models if m in (only_models or ("analytic", "sw1d", "sph")))
    start = time.perf_counter()
    result = case.run(params, models, progress=progress)
    wall = time.perf_counter() - start
    metrics = {m.name: m.value for m in result.metrics if "sph" in m.name}
    return {"case": case_name, "config": config, "dp_m": dp, "wall_s": round(wall, 1),
            "sph_wall_s": round(sum(v for k, v in result.wall_time_s.items() if "sph" in k), 1),
            "metrics": {k: (round(v, 5) if isinstance(v, float) and math.isfinite(v) else v)
                        for k, v in metrics.items()}}


def orders(rows):
    """Observed order per metric: slope of log|value| vs log(dp) over the resolutions."""
    from verification.compare import observed_order

    out = {}
    dps = [r["dp_m"] for r in rows]
    for name in rows[0]["metrics"]:
        values = np.array([abs(r["metrics"].get(name, np.nan)) for r in rows], dtype=float)
        if np.all(np.isfinite(values)) and np.all(values > 0):
            out[name] = round(observed_order(dps, values), 2)
    return out


def richardson(rows):
    """Per metric, over the last three resolutions when they share one refinement ratio:
    (order, extrapolated limit) of e = e_inf + C dp^p, as CI's ``ConvergenceCheck`` reads
    an error that tends to a model difference (None where the error is not monotone)."""
    from verification.compare import richardson_limit

    if len(rows) < 3:
        return {}
    last = rows[-3:]
    ratios = [last[0]["dp_m"] / last[1]["dp_m"], last[1]["dp_m"] / last[2]["dp_m"]]
    if abs(ratios[0] / ratios[1] - 1.0) > 0.01 or ratios[0] <= 1.0:
        return {}
    out = {}
    for name in last[0]["metrics"]:
        values = [r["metrics"].get(name, math.nan) for r in last]
        if not all(isinstance(v, float) for v in values):
            continue
        try:
            order, limit = richardson_limit(values, ratios[0])
        except ValueError:
            out[name] = None
            continue
        out[name] = {"order": round(order, 2), "limit": round(limit, 5)}
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case")
    parser.add_argument("--dps", required=True, help="comma-separated SPH spacings [m], coarse to fine")
    parser.add_argument("--configs", default="paper,dummy,dummy-delta")
    parser.add_argument("--set", action="append", default=[], help="extra case key=value for every run")
    parser.add_argument("--threads", type=int, default=None)
    parser.add_argument("--progress", action="store_true")
    parser.add_argument("--models", default=None,
                        help="comma-separated models to run (default: analytic,sw1d,sph where the case has them; "
                             "drop sw1d where no SPH metric reads it)")
    args = parser.parse_args(argv)
    if args.threads:
        from sph2d.threads import set_threads
        set_threads(args.threads)
    for config in args.configs.split(","):
        rows = []
        for dp in (float(d) for d in args.dps.split(",")):
            try:
                row = run(args.case, dp, config, args.set, args.progress,
                          tuple(args.models.split(",")) if args.models else None)
            except Exception as error:       # an unstable run is a result too
                row = {"case": args.case, "config": config, "dp_m": dp, "error": f"{type(error).__name__}: {error}"}
            print(json.dumps(row), flush=True)
            if "metrics" in row:
                rows.append(row)
        if len(rows) >= 2:
            print(json.dumps({"case": args.case, "config": config, "observed_orders": orders(rows)}), flush=True)
        if len(rows) >= 3:
            print(json.dumps({"case": args.case, "config": config, "richardson_last_three": richardson(rows)}),
                  flush=True)


if __name__ == "__main__":
    main()
