"""Which verification cases the adapter can express, and how: a case's parameters -> FlowSetup.

* ``laigle-a`` (and any wedge reservoir of :mod:`verification.cases.flume`): the flume from
  the reservoir's upstream tip to ``flume_length``, the wedge filled exactly
  (:mod:`~verification.openfoam.fill`), the gate gone at t = 0 (the state at rest is the
  initial condition: interFoam's first pressure solve makes it hydrostatic), air up to 1.5
  gate depths. Sampled every ``sample_interval``.
* ``open-channel-hb``: a periodic strip ``depth`` deep, 4 cells long, with 25 % of the depth
  of air above; sampled at the case's ``sample_times`` and ``t_end``.

Everything else raises :class:`~verification.openfoam.errors.AdapterError` (one line), as does
a mesh with fewer than :data:`MIN_CELLS_ACROSS` cells across the initial depth.
"""
import math
from dataclasses import dataclass

import numpy as np

from .errors import AdapterError
from .fill import cell_fractions
from .settings import OpenFOAMSettings, papanastasiou_plateau
from .setup import FlowSetup

__all__ = ["SUPPORTED", "MIN_CELLS_ACROSS", "Expressed", "express"]

MIN_CELLS_ACROSS = 4
"""Fewest cells across the initial mud depth: below it the VOF layer is a smear, not a flow."""

AIR_ABOVE_GATE = 1.5
"""Flume: the mesh height in gate depths h_g (the mud only falls after the gate opens)."""

LAYER_CELLS_ALONG = 4
"""Periodic layer: cells along x (a uniform flow; more than one so the cyclic pair is ordinary)."""

GRAVITY = 9.81
"""[m/s^2] the cases' g (``verification.cases.common.GRAVITY``, checked in the tests)."""


@dataclass(frozen=True)
class Expressed:
    """A case as interFoam sees it: the ``setup``, the case ``params`` it came from (with dp set
    to the cell size, the resolution the scorer's tolerances read) and the ``kind`` of tables
    the converter writes (``flume`` or ``layer``)."""

    case: str
    params: object
    setup: FlowSetup
    kind: str


def _nu0(settings, rheology, rho) -> float:
    if settings.nu0_cap is not None:
        return settings.nu0_cap
    return papanastasiou_plateau(rheology.tau_c, rho, rheology.B)


def _check_across(cells_across: float, what: str, cell: float) -> None:
    if cells_across < MIN_CELLS_ACROSS - 1e-9:
        raise AdapterError(f"cell = {cell:g} m gives {cells_across:.2g} cells across the initial {what}; "
                           f"the adapter needs at least {MIN_CELLS_ACROSS} (use --cell {what_cell(cells_across, cell)})")


def what_cell(cells_across: float, cell: float) -> str:
    """The largest cell size [m] giving MIN_CELLS_ACROSS cells where ``cell`` gives ``cells_across``."""
    return f"{cells_across * cell / MIN_CELLS_ACROSS:.3g}"


def _with_dp(params, cell):
    from ..overrides import apply_overrides

    return apply_overrides(params, [f"dp={cell!r}"])


def _laigle(params, settings: OpenFOAMSettings) -> Expressed:
    from ..cases.flume import wedge_reservoir

    cell = settings.cell
    geometry = wedge_reservoir(params.slope_percent, params.gate_depth)
    _check_across(geometry.normal_depth / cell, "depth at the gate", cell)
    n_up = int(math.ceil(geometry.length / cell - 1e-9))
    n_down = int(math.ceil(params.flume_length / cell - 1e-9))
    ny = int(math.ceil(AIR_ABOVE_GATE * geometry.normal_depth / cell))
    x0 = -n_up * cell
    x_faces = x0 + cell * np.arange(n_up + n_down + 1)
    y_faces = cell * np.arange(ny + 1)
    wedge = [(-geometry.length, 0.0), (0.0, 0.0), (0.0, geometry.normal_depth)]
    alpha = cell_fractions(wedge, x_faces, y_faces)
    n_samples = int(round(params.t_end / params.sample_interval))
    times = sorted(set(np.round(np.linspace(0.0, params.t_end, n_samples + 1), 10).tolist())
                   | {round(t, 10) for t in params.snapshot_times if t <= params.t_end})
    law = params.rheology
    setup = FlowSetup(boundaries="flume", x0=x0, cell=cell, nx=n_up + n_down, ny=ny, theta=geometry.theta,
                      g=GRAVITY, rho=params.rho, tau0=law.tau_c / params.rho, k=law.K / params.rho, n=law.n,
                      nu0=_nu0(settings, law, params.rho), alpha0=alpha, t_end=params.t_end,
                      sample_times=tuple(times), fields=("alpha.water",), max_courant=settings.max_courant,
                      max_delta_t=params.sample_interval)
    return Expressed("laigle-a", _with_dp(params, cell), setup, "flume")


def _open_channel(params, settings: OpenFOAMSettings) -> Expressed:
    cell = settings.cell
    rows = params.depth / cell
    _check_across(rows, "layer depth", cell)
    if abs(rows - round(rows)) > 1e-9:
        raise AdapterError(f"cell = {cell:g} m must divide the layer depth {params.depth:g} m into whole rows "
                           f"(the case scores rows dp apart)")
    rows = int(round(rows))
    ny = rows + max(2, int(math.ceil(0.25 * rows)))
    alpha = np.zeros((ny, LAYER_CELLS_ALONG))
    alpha[:rows] = 1.0
    times = sorted({round(t, 10) for t in params.sample_times if t < params.t_end} | {0.0, params.t_end})
    law = params.rheology
    setup = FlowSetup(boundaries="periodic", x0=0.0, cell=cell, nx=LAYER_CELLS_ALONG, ny=ny,
                      theta=math.atan(params.slope_percent / 100.0), g=GRAVITY, rho=params.rho,
                      tau0=law.tau_c / params.rho, k=law.K / params.rho, n=law.n,
                      nu0=_nu0(settings, law, params.rho), alpha0=alpha, t_end=params.t_end,
                      sample_times=tuple(times), fields=("alpha.water", "U"),
                      max_courant=settings.max_courant, max_delta_t=min(0.01, params.t_end / 100.0))
    return Expressed("open-channel-hb", _with_dp(params, cell), setup, "layer")


SUPPORTED = {"laigle-a": _laigle, "open-channel-hb": _open_channel}
"""Case name -> its translation (the cases the adapter can express)."""


def express(case_name: str, params, settings: OpenFOAMSettings) -> Expressed:
    """The case ``case_name`` at ``params`` as an interFoam problem, or AdapterError."""
    if case_name not in SUPPORTED:
        raise AdapterError(f"the OpenFOAM adapter cannot express case {case_name!r} yet "
                           f"(it can: {', '.join(SUPPORTED)})")
    return SUPPORTED[case_name](params, settings)
