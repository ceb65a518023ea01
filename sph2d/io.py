"""Snapshots and diagnostics on disk.

Snapshot ``.npz`` layout (arrays in original particle order, SI units):

=================  ========  ===========================================
key                shape     meaning
=================  ========  ===========================================
time               ()        simulated time [s]
positions          (N, 2)    fluid particle positions [m]
velocities         (N, 2)    fluid particle velocities [m/s]
density            (N,)      density [kg/m^3]
pressure           (N,)      pressure, eq. (15) [Pa]
viscosity          (N,)      apparent viscosity, eq. (16) [Pa s]
shear_rate         (N,)      gamma_dot = sqrt(2 tr D^2) [1/s]
mass               (N,)      particle mass [kg per m of depth]
wall_positions     (M, 2)    boundary particle positions [m]
=================  ========  ===========================================

viscosity and shear_rate are those of the last force evaluation (the step's mid-point).
Diagnostics ``.npz``: the arrays of :attr:`Simulation.diagnostics` (time, dt,
kinetic_energy [J/m], total_mass [kg/m], momentum_x, momentum_y [kg/s], max_speed
[m/s], max_density_deviation [-]), one entry per step.
"""
from __future__ import annotations

import numpy as np

__all__ = ["save_snapshot", "load_snapshot", "save_diagnostics", "SNAPSHOT_KEYS"]

SNAPSHOT_KEYS = ("time", "positions", "velocities", "density", "pressure", "viscosity",
                 "shear_rate", "mass", "wall_positions")


def save_snapshot(path, sim) -> None:
    """Write ``sim.snapshot()`` to ``path`` (.npz, layout above)."""
    np.savez(path, **sim.snapshot())


def load_snapshot(path) -> dict:
    """Read a snapshot written by :func:`save_snapshot` into a dict of arrays."""
    with np.load(path) as data:
        missing = [k for k in SNAPSHOT_KEYS if k not in data.files]
        if missing:
            raise ValueError(f"{path} is not an sph2d snapshot: missing {missing}")
        return {k: data[k].copy() for k in data.files}


def save_diagnostics(path, sim) -> None:
    """Write the diagnostics time series to ``path`` (.npz)."""
    np.savez(path, **sim.diagnostics)
