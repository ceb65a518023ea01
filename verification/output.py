"""The output folder of one case run: case.json, metrics.json, long-format CSVs, PNGs.

Layout of ``DIR`` after ``python -m verification run CASE --out DIR``::

    case.json             case name, models, every resolved parameter {key: value} and
                          {key: unit}, derived quantities, wall time per model, notes
    metrics.json          list of {name, value, tolerance, unit, passed, description,
                          justification}
    profiles.csv          model,t,x,h            (m, s; h bed-normal depth)
    gauges.csv            model,gauge,x,t,h      (gauge = station index, x its position)
    front.csv             model,t,x_front
    velocity_profile.csv  model,t,y,u            (channel cases)
    ...                   the case's other tables (verification.cases.base.TABLES:
                          volume_front, volume_gauges, coarse_profiles, discharge,
                          diagnostics model,quantity,value)
    *.png                 figures, each with a caption line (case, resolution, model)

Floats are written losslessly (the shortest text that reads back to the same double,
:mod:`verification.tables`), so ``python -m verification score CASE DIR`` reproduces
``metrics.json`` from the CSVs bit for bit.

A non-empty folder is never overwritten unless ``overwrite=True``.
"""
import json
import math
from pathlib import Path

from .parameters import flatten, units
from .tables import write_table

__all__ = ["OutputFolderError", "prepare_output_folder", "write_results"]


class OutputFolderError(ValueError):
    """The output folder exists and is not empty (and --overwrite was not given)."""


def prepare_output_folder(path, overwrite: bool = False) -> Path:
    """Create ``path`` (and parents); refuse an existing non-empty folder unless overwrite."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise OutputFolderError(f"output path {str(path)!r} exists and is not a folder")
    if path.is_dir() and any(path.iterdir()) and not overwrite:
        raise OutputFolderError(f"output folder {str(path)!r} is not empty; "
                                "choose another --out or pass --overwrite")
    path.mkdir(parents=True, exist_ok=True)
    return path


def _json_safe(value):
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, dict):
        return {str(k): _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    if hasattr(value, "item"):  # numpy scalar
        return _json_safe(value.item())
    return value


def write_results(folder: Path, case, params, models, result, draw_figures: bool = True) -> list:
    """Write every file of a run into ``folder``; return the paths written."""
    folder = Path(folder)
    written = []
    case_json = {
        "case": case.name,
        "title": case.title,
        "models": list(models),
        "parameters": flatten(params),
        "units": units(params),
        "derived": result.derived,
        "wall_time_s": result.wall_time_s,
        "notes": result.notes,
        "passed": result.passed,
    }
    (folder / "case.json").write_text(json.dumps(_json_safe(case_json), indent=2) + "\n")
    written.append(folder / "case.json")
    metrics = [m.as_dict() for m in result.metrics]
    (folder / "metrics.json").write_text(json.dumps(_json_safe(metrics), indent=2) + "\n")
    written.append(folder / "metrics.json")
    for stem, table in result.tables.items():
        if not table.rows:
            continue
        path = folder / f"{stem}.csv"
        write_table(path, table)
        written.append(path)
    if draw_figures:
        for stem, draw in result.figures.items():
            path = folder / f"{stem}.png"
            draw(path)
            written.append(path)
    return written
