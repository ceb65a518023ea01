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
  the layer's surface; (a channel, :func:`channel_tables`) the row means of every row, at
  y = the row centre - half the channel width (the case's frame, |y| < b);
* ``diagnostics``: ``max_x_t_end_m`` (the downstream face of the last column holding more
  than :data:`WET_DEPTH` of mud at t_end) and the mud volumes at 0 and t_end; with a speed
  diagnostic (``Expressed.speed``) the largest |U| over the cells with alpha > 1/2
  (:func:`max_liquid_speed`) at the velocity samples: ``max_speed_m_s`` (their maximum; sampled,
  so at most the true maximum) or ``max_speed_t_end_m_s`` (at the last).

Which tables, the profile times, the front threshold, the gauges and the volume fraction
come from the case's :class:`~verification.openfoam.cases.Expressed`.
"""
import gzip
from pathlib import Path

import numpy as np

from ..cases.base import CaseResult

__all__ = ["MODEL", "WET_DEPTH", "read_internal_field", "time_folders", "column_depths", "flume_tables",
           "max_liquid_speed",
           "layer_tables", "channel_tables", "fields_at"]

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


def fields_at(case_dir, setup, name: str, times=None) -> dict:
    """{sample time: field} of ``name`` at each of ``times`` (default setup.sample_times; matched to
    the written times to half the smallest sample interval); a missing time raises ValueError."""
    wanted = setup.sample_times if times is None else tuple(times)
    written = time_folders(case_dir)
    times = np.array(list(written))
    gaps = np.diff(sorted(wanted))
    tolerance = 0.5 * float(gaps.min()) if gaps.size else 1e-9
    out = {}
    for t in wanted:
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


def max_liquid_speed(alpha, velocity, setup, liquid=0.5) -> float:
    """The largest |U| [m/s] over the cells with alpha > ``liquid`` (the liquid, not the air)."""
    speed = np.linalg.norm(np.asarray(velocity, float)[:, :2], axis=1)
    inside = np.asarray(alpha, float).ravel() > liquid
    return float(speed[inside].max()) if inside.any() else 0.0


def flume_tables(expressed, alphas: dict, velocities: dict | None = None) -> CaseResult:
    """The tables of a flume case (laigle-a, ritter, ...) from {time: alpha.water} (and, for a speed
    diagnostic, {time: U} at setup.velocity_times); only the stems in ``expressed.tables``."""
    from sph2d.gauges import downstream_volume_front

    setup = expressed.setup
    wanted = set(expressed.tables)
    result = CaseResult()
    faces, centres = setup.x_faces, setup.x_centres
    profile_times = list(expressed.profile_times)
    for t, alpha in alphas.items():
        h = column_depths(alpha, setup)
        if "volume_front" in wanted:
            result.table("volume_front").add(MODEL, float(t), downstream_volume_front(
                faces[:-1], faces[1:], h * setup.cell, expressed.volume_fraction))
        if "front" in wanted:
            result.table("front").add(MODEL, float(t), _thickness_front(faces, h, expressed.front_threshold))
        if "gauges" in wanted:
            for k, station in enumerate(expressed.gauges):
                result.table("gauges").add(MODEL, k, float(station), float(t), float(np.interp(station, centres, h)))
        matches = [s for s in profile_times if abs(t - s) < 1e-6]
        if "profiles" in wanted and matches:
            result.table("profiles").extend(MODEL, np.full(centres.size, float(matches[0])), centres, h)
    if "diagnostics" in wanted:
        first, last = min(alphas), max(alphas)
        h_end = column_depths(alphas[last], setup)
        result.add_diagnostic(MODEL, "max_x_t_end_m", _thickness_front(faces, h_end, WET_DEPTH))
        result.add_diagnostic(MODEL, "volume_t0_m2", float(column_depths(alphas[first], setup).sum() * setup.cell))
        result.add_diagnostic(MODEL, "volume_t_end_m2", float(h_end.sum() * setup.cell))
        if expressed.speed is not None:
            if not velocities:
                raise ValueError(f"{expressed.case}: no U written for {expressed.speed}")
            speeds = {t: max_liquid_speed(alphas[_nearest(alphas, t)], u, setup) for t, u in velocities.items()}
            value = speeds[max(speeds)] if expressed.speed == "max_speed_t_end_m_s" else max(speeds.values())
            result.add_diagnostic(MODEL, expressed.speed, float(value))
    return result


def _nearest(fields: dict, t: float) -> float:
    times = np.array(list(fields))
    return float(times[int(np.argmin(np.abs(times - t)))])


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


def channel_tables(expressed, velocities: dict) -> CaseResult:
    """The velocity_profile table of a channel (poiseuille-hb) from {time: U}: the row means of u_x
    at y = the row centres - y1 / 2 (the channel's centre line at y = 0)."""
    setup = expressed.setup
    result = CaseResult()
    y = setup.y_centres - 0.5 * setup.y1
    for t in sorted(t for t in velocities if t > 0.0):   # t = 0: the channel at rest
        ux = np.asarray(velocities[t])[:, 0].reshape(setup.ny, setup.nx).mean(axis=1)
        result.table("velocity_profile").extend(MODEL, np.full(setup.ny, float(t)), y, ux)
    return result
