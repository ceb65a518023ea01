"""interFoam's written fields -> the case's long-format tables (model label ``openfoam``).

:func:`read_internal_field` reads the ``internalField`` of an ASCII field file (uniform or
nonuniform, scalar or vector, gzipped or not). On the bed-aligned mesh the bed-normal mud
thickness of column i is exactly h_i = sum_j alpha_ij dy (:func:`column_depths`); from it:

* ``volume_front``: :func:`sph2d.gauges.downstream_volume_front` on the columns (each column's
  h dx spread over its width: the definition our sw1d uses on its cells);
* ``front``: the downstream face of the last column deeper than the case's front_threshold;
* ``gauges``: h linearly interpolated between column centres at the stations;
* ``profiles``: h at the column centres;
* ``velocity_profile`` (a periodic layer): the row means of u_x at the cell centres below
  the layer's surface;
* ``diagnostics``: ``max_x_t_end_m`` (the downstream face of the last column holding more
  than :data:`WET_DEPTH` of mud at t_end) and the mud volumes at 0 and t_end.
"""
import gzip
from pathlib import Path

import numpy as np

from ..cases.base import CaseResult

__all__ = ["MODEL", "WET_DEPTH", "read_internal_field", "time_folders", "column_depths", "flume_tables",
           "layer_tables", "fields_at"]

MODEL = "openfoam"
"""The ``model`` column of every row the adapter writes (an outside code to ``score``)."""

WET_DEPTH = 1e-6
"""[m] A column holding less mud than this is dry for ``max_x_t_end_m`` (MULES leaves ~1e-9 smears)."""


def _text(path: Path) -> str:
    path = Path(path)
    if not path.exists() and path.with_name(path.name + ".gz").exists():
        path = path.with_name(path.name + ".gz")
    if path.suffix == ".gz":
        with gzip.open(path, "rt") as handle:
            return handle.read()
    return path.read_text()


def read_internal_field(path, n_cells: int) -> np.ndarray:
    """The cell values of an ASCII OpenFOAM field: shape (n_cells,) for a scalar, (n_cells, 3)
    for a vector. Raises ValueError on a binary or truncated file."""
    text = _text(path)
    start = text.find("internalField")
    if start < 0:
        raise ValueError(f"{path}: no internalField")
    end = text.find("boundaryField", start)
    entry = text[start + len("internalField"):end if end > 0 else None]
    entry = entry[:entry.rfind(";")] if ";" in entry else entry
    head = entry.split(None, 1)
    if not head:
        raise ValueError(f"{path}: empty internalField")
    vector = "vector" in entry.split("(", 1)[0] or (head[0] == "uniform" and "(" in entry)
    width = 3 if vector else 1
    if head[0] == "uniform":
        values = np.array(entry.split(None, 1)[1].replace("(", " ").replace(")", " ").split(), dtype=float)
        return np.tile(values, (n_cells, 1)) if vector else np.full(n_cells, float(values[0]))
    if head[0] != "nonuniform":
        raise ValueError(f"{path}: internalField is neither uniform nor nonuniform")
    body = entry.split(">", 1)[1]                       # after List<scalar> / List<vector>
    numbers = np.array(body.replace("(", " ").replace(")", " ").split(), dtype=float)
    count = int(numbers[0])
    values = numbers[1:]
    if count != n_cells or values.size != count * width:
        raise ValueError(f"{path}: {count} values of {values.size // max(width, 1)} read, the mesh has {n_cells} "
                         f"cells (is writeFormat ascii?)")
    return values.reshape(count, 3) if vector else values


def time_folders(case_dir) -> dict:
    """{time [s]: folder} of the numbered folders of an OpenFOAM case."""
    out = {}
    for folder in Path(case_dir).iterdir():
        if folder.is_dir():
            try:
                out[float(folder.name)] = folder
            except ValueError:
                continue
    return dict(sorted(out.items()))


def fields_at(case_dir, setup, name: str) -> dict:
    """{sample time: field} of ``name`` at each of setup.sample_times (matched to the written
    times to half the smallest sample interval); a missing time raises ValueError."""
    written = time_folders(case_dir)
    times = np.array(list(written))
    gaps = np.diff(sorted(setup.sample_times))
    tolerance = 0.5 * float(gaps.min()) if gaps.size else 1e-9
    out = {}
    for t in setup.sample_times:
        k = int(np.argmin(np.abs(times - t))) if times.size else -1
        if k < 0 or abs(times[k] - t) > tolerance or not (written[times[k]] / name).exists() and not (
                written[times[k]] / (name + ".gz")).exists():
            raise ValueError(f"{case_dir}: no {name} written at t = {t:g} s")
        out[t] = read_internal_field(written[times[k]] / name, setup.n_cells)
    return out


def column_depths(alpha, setup) -> np.ndarray:
    """h_i = sum_j alpha_ij dy [m]: the bed-normal mud thickness of each column (alpha clipped to [0, 1])."""
    grid = np.clip(np.asarray(alpha, float).reshape(setup.ny, setup.nx), 0.0, 1.0)
    return grid.sum(axis=0) * setup.cell


def _thickness_front(x_faces, h, threshold) -> float:
    wet = np.nonzero(h > threshold)[0]
    return float(x_faces[wet[-1] + 1]) if wet.size else float(x_faces[0])


def flume_tables(expressed, alphas: dict) -> CaseResult:
    """The tables of a flume case (laigle-a) from {time: alpha.water}."""
    from sph2d.gauges import downstream_volume_front

    setup, params = expressed.setup, expressed.params
    result = CaseResult()
    faces, centres = setup.x_faces, setup.x_centres
    profile_times = {t for t in (*params.snapshot_times, params.t_end) if t <= params.t_end}
    stations = list(params.gauges)
    for t, alpha in alphas.items():
        h = column_depths(alpha, setup)
        result.table("volume_front").add(MODEL, float(t), downstream_volume_front(
            faces[:-1], faces[1:], h * setup.cell, params.front_volume_fraction))
        result.table("front").add(MODEL, float(t), _thickness_front(faces, h, params.front_threshold))
        for k, station in enumerate(stations):
            result.table("gauges").add(MODEL, k, float(station), float(t), float(np.interp(station, centres, h)))
        if any(abs(t - s) < 1e-9 for s in profile_times):
            result.table("profiles").extend(MODEL, np.full(centres.size, float(t)), centres, h)
    first, last = min(alphas), max(alphas)
    h_end = column_depths(alphas[last], setup)
    result.add_diagnostic(MODEL, "max_x_t_end_m", _thickness_front(faces, h_end, WET_DEPTH))
    result.add_diagnostic(MODEL, "volume_t0_m2", float(column_depths(alphas[first], setup).sum() * setup.cell))
    result.add_diagnostic(MODEL, "volume_t_end_m2", float(h_end.sum() * setup.cell))
    return result


def layer_tables(expressed, alphas: dict, velocities: dict) -> CaseResult:
    """The velocity_profile table of a periodic layer (open-channel-hb) from {time: alpha}, {time: U}."""
    setup = expressed.setup
    result = CaseResult()
    for t in sorted(t for t in velocities if t > 0.0):   # t = 0: the layer at rest
        surface = float(column_depths(alphas[t], setup).mean())
        ux = np.asarray(velocities[t])[:, 0].reshape(setup.ny, setup.nx).mean(axis=1)
        rows = setup.y_centres < surface
        result.table("velocity_profile").extend(MODEL, np.full(int(rows.sum()), float(t)),
                                                setup.y_centres[rows], ux[rows])
    return result
