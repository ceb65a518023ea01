"""Helpers shared by the case modules: timing, filling tables from model results, captions."""
import time
from contextlib import contextmanager

import numpy as np

__all__ = ["timed", "add_sw1d_run", "caption", "GRAVITY"]

GRAVITY = 9.81
"""Gravitational acceleration [m/s^2] used by every case and passed to every model."""


@contextmanager
def timed(result, model: str):
    """Accumulate the wall time of the enclosed block into ``result.wall_time_s[model]``."""
    start = time.perf_counter()
    try:
        yield
    finally:
        result.wall_time_s[model] = result.wall_time_s.get(model, 0.0) + time.perf_counter() - start


def add_sw1d_run(result, model: str, run, x_offset: float = 0.0, gauge_stride: int = 1) -> None:
    """Copy a ``sw1d.run`` result into the case's long-format tables.

    Profiles at every output time (``model,t,x,h``), gauge series (``model,gauge,x,t,h``;
    every ``gauge_stride``-th sample) and the front (``model,t,x_front``). ``x_offset`` is
    added to positions (cases put the gate at x = 0).
    """
    profiles = result.table("profiles")
    for t, h in zip(run.times, run.h):
        profiles.extend(model, np.full(run.x.size, float(t)), run.x + x_offset, h)
    if len(run.gauge_positions):
        gauges = result.table("gauges")
        times = np.asarray(run.gauge_times)[::gauge_stride]
        depths = np.asarray(run.gauge_depths)[::gauge_stride]
        for k, station in enumerate(run.gauge_positions):
            gauges.extend(model, np.full(times.size, k), np.full(times.size, station + x_offset),
                          times, depths[:, k])
    front = result.table("front")
    positions = np.asarray(run.front_positions, float)
    keep = np.isfinite(positions)
    front.extend(model, np.asarray(run.front_times, float)[keep], positions[keep] + x_offset)


def caption(case_name: str, params, models) -> str:
    """Caption line: case, resolution (dp and sw1d cell size where relevant), models."""
    parts = [f"dp = {1e3 * params.dp:g} mm"]
    if hasattr(params, "sw1d_refinement") and "sw1d" in models:
        parts.append(f"sw1d dx = {1e3 * params.dp / params.sw1d_refinement:g} mm")
    return f"case {case_name} | {', '.join(parts)} | models: {', '.join(models)}"
