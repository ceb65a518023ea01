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

Checkpoints (``.npz``): :meth:`Simulation.state` (fluid arrays in their internal order,
walls, time, next dt, diagnostics) plus an optional ``extra`` byte string (the caller's
own samples) and a ``fingerprint`` string naming the parameters. Every file here is
written atomically: to a temporary file in the same folder, flushed to disk, then
renamed over the target (``os.replace``), so a crash or SIGKILL mid-write leaves the
previous file intact.

ParaView: :func:`write_vtu` writes one snapshot as a VTK unstructured grid of vertices
(meshio) with every field as point data; :func:`write_pvd` writes the ``.pvd`` time
collection (an XML index, built with the standard library's ElementTree) that ParaView
opens as one time series.
"""
from __future__ import annotations

import io
import os
import tempfile
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import numpy as np

__all__ = ["save_snapshot", "load_snapshot", "save_diagnostics", "SNAPSHOT_KEYS",
           "save_checkpoint", "load_checkpoint", "atomic_write", "atomic_write_bytes", "atomic_savez",
           "write_vtu", "write_wall_vtu", "write_pvd"]


def atomic_write(path, write) -> None:
    """Call ``write(temporary_path)``, fsync, then rename onto ``path``: readers see the old
    file or the complete new one, never half of it (the temporary is in the same folder)."""
    path = Path(path)
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(handle)
    try:
        write(temporary)
        with open(temporary, "rb") as stream:
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise


def atomic_write_bytes(path, payload: bytes) -> None:
    """Write ``payload`` to ``path`` atomically (see :func:`atomic_write`)."""
    atomic_write(path, lambda temporary: Path(temporary).write_bytes(payload))


def atomic_savez(path, arrays: dict) -> None:
    """``np.savez`` of ``arrays`` to ``path``, atomically."""
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    atomic_write_bytes(path, buffer.getvalue())


def save_checkpoint(path, sim, extra: bytes = b"", fingerprint: str = "") -> None:
    """Write ``sim.state()`` (+ ``extra`` bytes, + ``fingerprint``) atomically to ``path``."""
    arrays = sim.state()
    arrays["extra"] = np.frombuffer(extra, dtype=np.uint8)
    arrays["fingerprint"] = np.array(fingerprint)
    atomic_savez(path, arrays)


def load_checkpoint(path) -> tuple[dict, bytes, str]:
    """Read a checkpoint: (state for :meth:`Simulation.restore`, extra bytes, fingerprint)."""
    try:
        with np.load(path) as data:
            state = {k: data[k].copy() for k in data.files}
    except (OSError, ValueError) as error:
        raise ValueError(f"{path} is not a readable sph2d checkpoint: {error}") from None
    if "extra" not in state or "fingerprint" not in state:
        raise ValueError(f"{path} is not an sph2d checkpoint (no extra/fingerprint)")
    extra = state.pop("extra").tobytes()
    fingerprint = str(state.pop("fingerprint"))
    return state, extra, fingerprint

SNAPSHOT_KEYS = ("time", "positions", "velocities", "density", "pressure", "viscosity",
                 "shear_rate", "mass", "wall_positions")


def save_snapshot(path, sim) -> None:
    """Write ``sim.snapshot()`` to ``path`` (.npz, layout above), atomically."""
    atomic_savez(path, sim.snapshot())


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


def _write_point_cloud(path, positions, point_data=None) -> None:
    """Positions (N, 2) as a ``.vtu`` of N vertices at (x, y, 0) (meshio), atomically."""
    import meshio

    n = positions.shape[0]
    mesh = meshio.Mesh(np.column_stack([positions, np.zeros(n)]),
                       [("vertex", np.arange(n).reshape(-1, 1))], point_data=point_data or {})
    atomic_write(path, lambda temporary: meshio.write(temporary, mesh, file_format="vtu"))


def write_vtu(path, snapshot: dict) -> None:
    """One snapshot (dict of :data:`SNAPSHOT_KEYS`) as a ``.vtu`` point cloud (meshio).

    Points are (x, y, 0); point data: velocity (3 components), speed, density, pressure,
    viscosity, shear_rate, mass, all SI. Walls are not included (see the ``walls.vtu``
    the runner writes once)."""
    positions = np.asarray(snapshot["positions"], dtype=float)
    velocity = np.column_stack([np.asarray(snapshot["velocities"], dtype=float),
                                np.zeros(positions.shape[0])])
    point_data = {"velocity": velocity, "speed": np.hypot(velocity[:, 0], velocity[:, 1])}
    for key in ("density", "pressure", "viscosity", "shear_rate", "mass"):
        point_data[key] = np.asarray(snapshot[key], dtype=float)
    _write_point_cloud(path, positions, point_data)


def write_wall_vtu(path, wall_positions) -> None:
    """Boundary particles as a ``.vtu`` point cloud (to draw the flume in ParaView)."""
    _write_point_cloud(path, np.asarray(wall_positions, dtype=float))


def write_pvd(path, entries) -> None:
    """The ParaView time collection: ``entries`` = [(time [s], vtu path relative to path)]."""
    root = ElementTree.Element("VTKFile", type="Collection", version="0.1")
    collection = ElementTree.SubElement(root, "Collection")
    for time, file_name in entries:
        ElementTree.SubElement(collection, "DataSet", timestep=repr(float(time)), part="0",
                               file=str(file_name))
    tree = ElementTree.ElementTree(root)
    ElementTree.indent(tree)
    buffer = io.BytesIO()
    tree.write(buffer, encoding="utf-8", xml_declaration=True)
    atomic_write_bytes(path, buffer.getvalue())
