"""Throughput of the sw1d solver: cells x steps per second, compile excluded.

Runs a dam break (a lock over half of the domain, wall left, outflow right) on
``--cells`` cells for ``--steps`` steps after a short warm-up run that compiles every
kernel, and prints one JSON line per configuration:
``{"cells", "steps", "scheme", "friction", "method", "wall_s", "cell_steps_per_s"}``.
With ``--friction``: material A of Laigle & Coussot on a 21 % slope, the bed stress by
the exact HB law (``--method exact``, default) or Coussot's 1994 fit.

    .venv/bin/python benchmarks/sw1d_throughput.py               # 10^4 cells x 10^4 steps, MUSCL, no friction
    .venv/bin/python benchmarks/sw1d_throughput.py --friction --scheme first
    .venv/bin/python benchmarks/sw1d_throughput.py --friction --method coussot1994
"""
from __future__ import annotations

import argparse
import json
import time

import numpy as np

import analytic
from sw1d import Friction, Grid, ShallowWaterParameters, rectangular_lock, run


def _params(scheme, friction, method):
    if friction:
        material = Friction(analytic.HerschelBulkley(19.0, 3.5, 1.0 / 3.0), method=method)
        return ShallowWaterParameters(slope=analytic.slope_from_percent(21.0), rho=1410.0, friction=material,
                                      scheme=scheme, max_steps=10**9)
    return ShallowWaterParameters(scheme=scheme, max_steps=10**9)


def measure(cells, steps, scheme, friction, method="exact"):
    params = _params(scheme, friction, method)
    grid = Grid(0.0, 10.0, cells)
    h0 = rectangular_lock(grid, x_gate=5.0, depth=0.1)
    warm_grid = Grid(0.0, 10.0, 64)  # warm-up: compiles (or loads) every kernel of this configuration
    run(params, warm_grid, rectangular_lock(warm_grid, x_gate=5.0, depth=0.1), t_end=0.05)
    # the timed run ends after exactly `steps` steps, through max_steps
    limited = ShallowWaterParameters(g=params.g, slope=params.slope, rho=params.rho, friction=params.friction,
                                     scheme=scheme, max_steps=steps)
    start = time.perf_counter()
    try:
        run(limited, grid, h0, t_end=1e6)
    except RuntimeError as stop:  # max_steps reached: the intended end of the benchmark
        if "max_steps" not in str(stop):
            raise
    wall = time.perf_counter() - start
    return {"cells": cells, "steps": steps, "scheme": scheme, "friction": friction,
            "method": method if friction else None, "wall_s": round(wall, 3), "cell_steps_per_s": round(cells * steps / wall)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cells", type=int, default=10_000)
    parser.add_argument("--steps", type=int, default=10_000)
    parser.add_argument("--scheme", choices=["first", "muscl"], default="muscl")
    parser.add_argument("--friction", action="store_true", help="material A on a 21 %% slope")
    parser.add_argument("--method", choices=["exact", "coussot1994"], default="exact",
                        help="bed stress law with --friction")
    args = parser.parse_args()
    print(json.dumps(measure(args.cells, args.steps, args.scheme, args.friction, args.method)))


if __name__ == "__main__":
    main()
