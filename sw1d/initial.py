"""Initial depth profiles (cell averages of the bed-normal depth h [m])."""
from __future__ import annotations

import math

import numpy as np

from analytic.validation import positive, real_number

from .parameters import Grid, ShallowWaterParameters


def rectangular_lock(grid: Grid, *, x_gate: float, depth: float, x_start: float | None = None) -> np.ndarray:
    """Uniform depth ``depth`` on [x_start, x_gate], dry elsewhere, as exact cell averages.

    ``x_start`` defaults to the left end of the grid. A cell cut by the gate gets the
    covered fraction of ``depth``, so the volume per unit width is exactly
    depth (x_gate - x_start).
    """
    depth = positive("depth", depth)
    x_gate = real_number("x_gate", x_gate)
    x_start = grid.x_min if x_start is None else real_number("x_start", x_start)
    if not x_gate > x_start:
        raise ValueError(f"x_gate must be > x_start, got x_gate={x_gate!r}, x_start={x_start!r}")
    faces = grid.faces
    covered = np.clip(np.minimum(faces[1:], x_gate) - np.maximum(faces[:-1], x_start), 0.0, None)
    return depth * covered / grid.dx


def lake_at_rest(params: ShallowWaterParameters, grid: Grid, *, level: float,
                 x_end: float | None = None) -> np.ndarray:
    """h = max(0, level - b(x)) at the cell centres (upstream of ``x_end`` if given).

    ``b`` is the bed potential of :mod:`sw1d.parameters`; this is the exact discrete
    lake at rest of the well-balanced scheme (horizontal free surface on every segment).
    """
    level = real_number("level", level)
    depth = np.maximum(0.0, level - params.bed_elevation(grid.centres))
    if x_end is not None:
        depth[grid.centres >= real_number("x_end", x_end)] = 0.0
    return depth


def sloping_reservoir(params: ShallowWaterParameters, grid: Grid, *, x_gate: float,
                      gate_depth: float) -> np.ndarray:
    """Reservoir behind a gate at ``x_gate`` with a horizontal free surface at rest.

    ``gate_depth`` [m] is the bed-normal depth at the gate; upstream the depth decreases
    like tan(theta) per metre (h = gate_depth - (x_gate - x) tan(theta) on a constant
    slope: a wedge), and it is dry downstream of the gate. Below a horizontal free
    surface the bed-normal depth is the vertical depth divided by cos(theta), so the
    vertical depth at the gate is gate_depth * cos(theta) (14 cm vertical at 21 % is
    gate_depth = 0.14 / cos(theta) = 0.143 m).
    """
    gate_depth = positive("gate_depth", gate_depth)
    x_gate = real_number("x_gate", x_gate)
    if not grid.x_min < x_gate <= grid.x_max:
        raise ValueError(f"x_gate must lie in ({grid.x_min}, {grid.x_max}], got {x_gate!r}")
    level = gate_depth + float(params.bed_elevation(np.array([x_gate]))[0])
    depth = lake_at_rest(params, grid, level=level, x_end=x_gate)
    if not math.isfinite(depth.sum()) or depth.sum() == 0.0:
        raise ValueError("sloping_reservoir: the reservoir holds no cell centre; refine the grid")
    return depth
