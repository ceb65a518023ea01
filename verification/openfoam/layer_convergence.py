"""Mesh convergence of interFoam's HB layer (open-channel-hb) and channel (poiseuille-hb)
against exact steady profiles.

``python -m verification.openfoam.layer_convergence [--cells 0.1,0.05,0.025] [--t-end 16]``
runs the periodic layer at each cell size (one after the other, one core) and prints the
relative L2 error of u(z) at t_end against

* the exact steady profile of interFoam's own capped law
  (:func:`~verification.openfoam.biviscous.biviscous_open_channel_velocity`): the
  discretisation error, which must fall with the cell size;
* the exact Herschel-Bulkley profile (``analytic.open_channel_velocity``): that error plus
  the cap's model difference (3.6 % at nu0 = B tau_c / rho = 3 m^2/s),

and the observed order between successive meshes. The test's tolerances come from it.

``python -m verification.openfoam.layer_convergence --case poiseuille-hb [--cells 0.2,0.1,0.05]
[--t-end 16]`` does the same for the plane channel (10 / 20 / 40 cells across 2 b) against
:func:`~verification.openfoam.biviscous.biviscous_poiseuille_velocity` and the exact HB
``analytic.poiseuille_velocity`` (:func:`channel_errors`).
"""
import argparse
import math
import sys
import tempfile
from pathlib import Path

import numpy as np

__all__ = ["layer_errors", "channel_errors", "main"]


def _profile_at(folder, t):
    """(case parameters, nu0, t, heights, u) of an adapter results folder's velocity profile at
    ``t`` (default: its last time)."""
    import json

    from ..casefile import load_case_file
    from ..tables import read_table

    folder = Path(folder)
    params = load_case_file(folder / "case.toml").parameters
    nu0 = json.loads((folder / "openfoam.json").read_text())["nu0_m2_s"]
    rows = read_table(folder / "velocity_profile.csv").rows
    t = max(r[1] for r in rows) if t is None else t
    heights = np.array([r[2] for r in rows if r[1] == t])
    u = np.array([r[3] for r in rows if r[1] == t])
    return params, nu0, t, heights, u


def _errors(u, capped, exact, t) -> dict:
    from ..compare import relative_l2_error

    return {"biviscous": relative_l2_error(u, capped), "exact": relative_l2_error(u, exact), "t": t,
            "cells_across": u.size}


def layer_errors(folder, t=None) -> dict:
    """{"biviscous", "exact", "t", "cells_across"} of an open-channel-hb results folder of the adapter."""
    from analytic import open_channel_velocity

    from .biviscous import biviscous_open_channel_velocity

    params, nu0, t, z, u = _profile_at(folder, t)
    law, theta = params.rheology.law(), math.atan(params.slope_percent / 100.0)
    capped = biviscous_open_channel_velocity(z, depth=params.depth, slope=theta, rho=params.rho, tau_c=law.tau_c,
                                             K=law.K, n=law.n, nu0=nu0)
    exact = open_channel_velocity(z, depth=params.depth, slope=theta, rho=params.rho, rheology=law)
    return _errors(u, capped, exact, t)


def channel_errors(folder, t=None) -> dict:
    """{"biviscous", "exact", "t", "cells_across"} of a poiseuille-hb results folder of the adapter."""
    from analytic import poiseuille_velocity

    from .biviscous import biviscous_poiseuille_velocity

    params, nu0, t, y, u = _profile_at(folder, t)
    law, G, b = params.rheology.law(), params.rho * params.body_force, params.half_width
    capped = biviscous_poiseuille_velocity(y, G=G, half_width=b, rho=params.rho, tau_c=law.tau_c, K=law.K,
                                           n=law.n, nu0=nu0)
    exact = poiseuille_velocity(y, G=G, half_width=b, rheology=law)
    return _errors(u, capped, exact, t)


_DEFAULT_CELLS = {"open-channel-hb": "0.1,0.05,0.025", "poiseuille-hb": "0.2,0.1,0.05"}


def main(argv=None) -> int:
    from .adapter import run_case
    from .errors import AdapterError

    parser = argparse.ArgumentParser(prog="python -m verification.openfoam.layer_convergence")
    parser.add_argument("--case", default="open-channel-hb", choices=tuple(_DEFAULT_CELLS))
    parser.add_argument("--cells", help="cell sizes [m], coarsest first (default: 10 / 20 / 40 cells across)")
    parser.add_argument("--t-end", type=float, default=16.0, help="end time [s] (steady to ~0.1 %% by 16 s)")
    args = parser.parse_args(argv)
    cells = [float(c) for c in (args.cells or _DEFAULT_CELLS[args.case]).split(",")]
    errors_of = layer_errors if args.case == "open-channel-hb" else channel_errors
    previous = None
    print("cell [m]  cells across  L2 vs capped-HB exact  L2 vs HB exact  order")
    with tempfile.TemporaryDirectory() as work:
        for cell in cells:
            try:
                folder = run_case(args.case, Path(work) / f"c{cell:g}", overrides=[f"t_end={args.t_end!r}"],
                                  cell=cell, progress=False, log=lambda *a, **k: None)
            except AdapterError as error:
                print(f"error: {error}", file=sys.stderr)
                return 2
            e = errors_of(folder)
            order = "" if previous is None else f"{math.log(previous[1] / e['biviscous']) / math.log(previous[0] / cell):.2f}"
            print(f"{cell:<9g} {e['cells_across']:<13d} {e['biviscous']:<22.4%} {e['exact']:<15.4%} {order}")
            previous = (cell, e["biviscous"])
    return 0


if __name__ == "__main__":
    sys.exit(main())
