"""laigle-a in SPH with explicit and implicit viscosity, side by side, in one run.

For each viscous integration (``explicit``: the paper's, eq. 19's viscous dt limit;
``implicit``: :mod:`sph2d.implicit`) it runs the whole SPH part of the case (damped start
with the gate closed, gate removal, the run to ``t_end``) and prints, one JSON line per
run: wall time, steps, fluid-particle-steps per second, the dt limit that bound the steps
(share), the last implicit iteration count. Then the accuracy of each implicit run
against the explicit one: the largest relative difference of the SPH volume fronts over
[t_end/2, t_end] (the case's own front metric window), and at each gauge the relative
difference of the peak thickness and of the arrival time (first time above the case's
arrival threshold), the same quantities the case compares with sw1d, and of the peak of
the volume thickness in a 4 dp window (``volume_gauges.csv``: it does not step in dp).

    python benchmarks/implicit_viscosity.py                          # dp 8 mm to 1 s
    python benchmarks/implicit_viscosity.py --dp 0.003 --t-end 3 --flume-length 6
    python benchmarks/implicit_viscosity.py --integrations explicit,implicit,implicit-pairwise
    python benchmarks/implicit_viscosity.py --integrations explicit,implicit+viscous.theta=0.6,explicit+cfl=0.25

(a run is ``explicit`` or ``implicit[-SOLVER]``, then ``+key=value`` laigle-a overrides of its own; the
first plain ``explicit`` is the reference of the accuracy lines).

``--threads N`` runs sph2d's kernels on N threads (sph2d.threads; the same bits).
"""
from __future__ import annotations

import argparse
import json
import time
from collections import Counter

import numpy as np


def run_sph(dp, t_end, flume_length, integration, overrides, progress):
    from verification.cases import laigle_a
    from verification.overrides import apply_overrides

    name, *extra = integration.split("+")
    solver = "cg"
    if name.startswith("implicit-"):
        name, solver = "implicit", name.split("-", 1)[1]
    items = [f"dp={dp}", f"t_end={t_end}", f"flume_length={flume_length}",
             f"viscous.integration={name}", f"viscous.solver={solver}", *overrides,
             *extra]
    params = apply_overrides(laigle_a.CASE.parameters, items)
    binding = Counter()
    original_step = None
    from sph2d import Simulation

    original_step = Simulation.step

    def counting_step(self, dt=None):
        out = original_step(self, dt)
        binding[self.binding_limit] += 1
        return out

    Simulation.step = counting_step
    try:
        start = time.perf_counter()
        result = laigle_a.run(params, ("sph",), progress=progress)
        wall = time.perf_counter() - start
    finally:
        Simulation.step = original_step
    label = f"sph-{params.momentum}"
    return params, result, wall, binding, label


def series(result, label, params):
    from verification.compare import arrival_time

    vf = np.array([(t, x) for model, t, x in result.tables["volume_front"].rows if model == label])
    gauges = {}
    for k, station in enumerate(params.gauges):
        rows = np.array([(t, h) for model, g, x, t, h in result.tables["gauges"].rows
                         if model == label and g == k])
        volume = np.array([(t, h) for model, g, x, t, h in result.tables["volume_gauges"].rows
                           if model == label and g == k])
        gauges[station] = {"peak_m": float(rows[:, 1].max()),
                           "arrival_s": arrival_time(rows[:, 0], rows[:, 1], 0.5 * params.dp),
                           "volume_peak_m": float(volume[:, 1].max())}
    return vf, gauges


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dp", type=float, default=0.008)
    parser.add_argument("--t-end", type=float, default=1.0)
    parser.add_argument("--flume-length", type=float, default=4.0)
    parser.add_argument("--integrations", default="explicit,implicit")
    parser.add_argument("--set", action="append", default=[], help="extra laigle-a key=value")
    parser.add_argument("--threads", type=int, default=None)
    parser.add_argument("--progress", action="store_true")
    args = parser.parse_args(argv)
    if args.threads:
        from sph2d.threads import set_threads
        set_threads(args.threads)
    runs = {}
    for integration in args.integrations.split(","):
        params, result, wall, binding, label = run_sph(args.dp, args.t_end, args.flume_length, integration,
                                                       args.set, args.progress)
        steps = int(result.derived[f"{label}_steps"])
        n = int(result.derived[f"{label}_fluid_particles"])
        runs[integration] = (params, result, label, wall)
        total = sum(binding.values()) or 1
        print(json.dumps({
            "integration": integration, "dp_m": args.dp, "t_end_s": args.t_end, "fluid_particles": n,
            "sph_wall_s": round(result.wall_time_s.get(label, wall), 2), "steps": steps,
            "fluid_particle_steps_per_s": round(n * steps / result.wall_time_s.get(label, wall)),
            "binding_limit": {k: round(v / total, 4) for k, v in binding.most_common()},
            "relaxed_pressure_error": round(result.derived[f"{label}_relaxed_pressure_error"], 4),
        }), flush=True)
    if "explicit" not in runs:
        return
    params, reference, label, wall_ref = runs["explicit"]
    vf_ref, gauges_ref = series(reference, label, params)
    for integration, (params, result, label, wall) in runs.items():
        if integration == "explicit":
            continue
        vf, gauges = series(result, label, params)
        late = vf_ref[:, 0] >= 0.5 * params.t_end - 1e-9
        x_ref = vf_ref[late, 1]
        x = np.interp(vf_ref[late, 0], vf[:, 0], vf[:, 1])
        out = {"integration": integration, "vs": "explicit",
               "speed_up": round(reference.wall_time_s[label] / result.wall_time_s[label], 2),
               "volume_front_max_rel_diff": round(float(np.max(np.abs(x - x_ref) / x_ref)), 4)}
        for station in params.gauges:
            for quantity in ("peak_m", "arrival_s", "volume_peak_m"):
                name = f"gauge_{station:g}m_{quantity.rsplit('_', 1)[0]}_rel_diff"
                out[name] = _relative_difference(gauges[station][quantity], gauges_ref[station][quantity])
        print(json.dumps(out), flush=True)


def _relative_difference(value, reference):
    """value / reference - 1, or None where the reference gauge stayed dry (0 or inf)."""
    if not np.isfinite(reference) or reference == 0.0:
        return None
    return round(float(value / reference - 1.0), 4)


if __name__ == "__main__":
    main()
