"""Convergence in the Papanastasiou parameter B (eq. 16), made affordable by implicit viscosity.

The regularised law eta = (tau_c + K gamma^n)(1 - exp(-B gamma))/gamma tends to the true
Herschel-Bulkley law as B -> infinity; the plug viscosity B tau_c grows with it, so an
explicit run's step shrinks like 1/B. With ``viscous.integration = "implicit"`` the step
stays acoustic, and B can be raised until the results stop moving.

For each B it runs, in SPH (eq. 14, implicit, the case's other defaults):

* ``laigle-a`` at ``--dp`` to ``--t-end`` (default the paper's 3 mm, 3 s, 6 m flume): the
  volume front x_5 % at 1, 2, 3 s, and at each gauge the arrival time and the peaks of
  the layer and volume thickness;
* ``deposit-slump`` at ``--slump-dp`` (default 3 mm) to its end (1.5 s): the deposit body
  over h_c, the SPH volume front and the at-rest ratio;

one JSON line per run, then per case the largest relative change of each quantity between
successive B (which B is converged: the change from it to the next is below 1 %).

    python benchmarks/b_convergence.py                                   # B = 10, 100, 1000 s
    python benchmarks/b_convergence.py --B 10,100 --dp 0.008 --t-end 1.5 --cases laigle-a
"""
from __future__ import annotations

import argparse
import json
import time

import numpy as np


def laigle(B, dp, t_end, flume_length, progress):
    from verification.cases import laigle_a
    from verification.compare import arrival_time
    from verification.overrides import apply_overrides

    params = apply_overrides(laigle_a.CASE.parameters, [
        f"dp={dp}", f"t_end={t_end}", f"flume_length={flume_length}", f"rheology.B={B}",
        "viscous.integration=implicit"])
    start = time.perf_counter()
    result = laigle_a.run(params, ("sph",), progress=progress)
    wall = time.perf_counter() - start
    label = f"sph-{params.momentum}"
    front = np.array([(t, x) for m, t, x in result.tables["volume_front"].rows if m == label])
    row = {"case": "laigle-a", "B_s": B, "dp_m": dp, "wall_s": round(wall, 1),
           "steps": result.derived[f"{label}_steps"],
           "relaxed_pressure_error": round(result.derived[f"{label}_relaxed_pressure_error"], 4)}
    for t in (1.0, 2.0, 3.0):
        if t <= t_end + 1e-9:
            row[f"volume_front_{t:g}s_m"] = round(float(np.interp(t, front[:, 0], front[:, 1])), 5)
    for table, name in (("gauges", "layer"), ("volume_gauges", "volume")):
        for k, station in enumerate(params.gauges):
            rows = np.array([(t, h) for m, g, x, t, h in result.tables[table].rows if m == label and g == k])
            row[f"gauge_{station:g}m_{name}_peak_m"] = round(float(rows[:, 1].max()), 5)
            if name == "volume":
                row[f"gauge_{station:g}m_arrival_s"] = round(arrival_time(rows[:, 0], rows[:, 1], 0.5 * dp), 4)
    return row


def slump(B, dp, progress):
    from verification.cases import deposit_slump
    from verification.overrides import apply_overrides

    params = apply_overrides(deposit_slump.CASE.parameters, [
        f"sph_dp={dp}", f"rheology.B={B}", "viscous.integration=implicit"])
    start = time.perf_counter()
    result = deposit_slump.run(params, ("analytic", "sw1d", "sph"), progress=progress)
    wall = time.perf_counter() - start
    metrics = {m.name: m.value for m in result.metrics}
    return {"case": "deposit-slump", "B_s": B, "dp_m": dp, "wall_s": round(wall, 1),
            "steps": result.derived["sph_steps"],
            "body_over_h_c": round(metrics["sph_body_thickness_over_arrest_depth"], 4),
            "at_rest_ratio": round(metrics["sph_at_rest"], 4),
            "volume_front_m": round(result.derived.get("sph_volume_front_m", float("nan")), 5)}


def changes(rows):
    """Largest relative change of each numeric quantity between successive B."""
    keys = [k for k in rows[0] if k not in ("case", "B_s", "dp_m", "wall_s", "steps")]
    out = []
    for a, b in zip(rows, rows[1:]):
        change = {k: round(abs(b[k] / a[k] - 1.0), 4) for k in keys
                  if isinstance(a.get(k), float) and a[k] not in (0.0,) and np.isfinite(a[k])}
        out.append({"case": a["case"], "from_B": a["B_s"], "to_B": b["B_s"], "relative_change": change,
                    "largest": max(change.values()) if change else None})
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--B", default="10,100,1000", help="comma-separated Papanastasiou B values [s]")
    parser.add_argument("--cases", default="laigle-a,deposit-slump")
    parser.add_argument("--dp", type=float, default=0.003)
    parser.add_argument("--t-end", type=float, default=3.0)
    parser.add_argument("--flume-length", type=float, default=6.0)
    parser.add_argument("--slump-dp", type=float, default=0.003)
    parser.add_argument("--threads", type=int, default=None)
    parser.add_argument("--progress", action="store_true")
    args = parser.parse_args(argv)
    if args.threads:
        from sph2d.threads import set_threads
        set_threads(args.threads)
    values = [float(b) for b in args.B.split(",")]
    for case in args.cases.split(","):
        rows = []
        for B in values:
            row = (laigle(B, args.dp, args.t_end, args.flume_length, args.progress) if case == "laigle-a"
                   else slump(B, args.slump_dp, args.progress))
            rows.append(row)
            print(json.dumps(row), flush=True)
        for change in changes(rows):
            print(json.dumps(change), flush=True)


if __name__ == "__main__":
    main()
