"""Output files: ``.npz`` profiles and long-format CSV (project conventions).

* profiles CSV: columns ``model,t,x,h`` (one row per output time and cell);
* gauges CSV:   ``model,gauge,x,t,h`` (one row per step and station);
* front CSV:    ``model,t,x_front`` (one row per step; empty x_front when no cell is wet);
* ``.npz``: the arrays of :class:`~sw1d.solver.SimulationResult` under their own names.

SI units: t [s], x [m], h [m].
"""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from .solver import SimulationResult

_NPZ_FIELDS = ("x", "faces", "times", "h", "q", "gauge_positions", "step_times", "gauge_depths",
               "front_positions", "mass_history", "boundary_outflow", "final_h", "final_q")


def save_npz(path, result: SimulationResult) -> Path:
    """Write every array of ``result`` (and ``front_threshold``, ``steps``) to ``path``."""
    path = Path(path)
    arrays = {name: getattr(result, name) for name in _NPZ_FIELDS}
    np.savez(path, front_threshold=result.front_threshold, steps=result.steps, **arrays)
    return path


def load_npz(path) -> SimulationResult:
    """Read a file written by :func:`save_npz` back into a :class:`SimulationResult`."""
    with np.load(Path(path)) as data:
        fields = {name: data[name] for name in _NPZ_FIELDS}
        return SimulationResult(front_threshold=float(data["front_threshold"]), steps=int(data["steps"]), **fields)


def _writer(path):
    stream = Path(path).open("w", newline="")
    return stream, csv.writer(stream)


def write_profiles_csv(path, result: SimulationResult, model: str = "sw1d") -> Path:
    """Long-format ``model,t,x,h`` of the profiles at the output times."""
    stream, writer = _writer(path)
    with stream:
        writer.writerow(["model", "t", "x", "h"])
        for t, depth in zip(result.times, result.h):
            for x, h in zip(result.x, depth):
                writer.writerow([model, repr(float(t)), repr(float(x)), repr(float(h))])
    return Path(path)


def write_gauges_csv(path, result: SimulationResult, model: str = "sw1d") -> Path:
    """Long-format ``model,gauge,x,t,h``; gauges are numbered 0, 1, ... in the order given to run."""
    stream, writer = _writer(path)
    with stream:
        writer.writerow(["model", "gauge", "x", "t", "h"])
        for gauge, x in enumerate(result.gauge_positions):
            for t, h in zip(result.step_times, result.gauge_depths[:, gauge]):
                writer.writerow([model, gauge, repr(float(x)), repr(float(t)), repr(float(h))])
    return Path(path)


def write_front_csv(path, result: SimulationResult, model: str = "sw1d") -> Path:
    """Long-format ``model,t,x_front`` (x_front empty where no cell exceeds the threshold)."""
    stream, writer = _writer(path)
    with stream:
        writer.writerow(["model", "t", "x_front"])
        for t, x in zip(result.step_times, result.front_positions):
            writer.writerow([model, repr(float(t)), "" if np.isnan(x) else repr(float(x))])
    return Path(path)
