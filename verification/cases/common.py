"""Helpers shared by the case modules: timing, filling tables from model results, captions."""
import math
import time
from contextlib import contextmanager

import numpy as np

__all__ = ["timed", "add_sw1d_run", "resample", "caption", "periodic_channel_cells", "startup_error_vs_fipy",
           "GRAVITY", "SPH_KERNELS"]

GRAVITY = 9.81
"""Gravitational acceleration [m/s^2] used by every case and passed to every model."""

SPH_KERNELS = ("wendland_c2", "wendland_c4", "cubic_spline")
"""The names of ``sph2d.kernels.KERNELS``, the choices of a case's ``kernel`` parameter; written
out so that importing the cases does not import sph2d (and numba). A test keeps the two equal."""


def periodic_channel_cells(h_factor: float) -> int:
    """Periodic length, in dp, of the channel cases' SPH box: 10, or for a wider kernel the 3
    support radii (2 h each) that ``sph2d.SPHParameters`` requires, and 2 dp more."""
    return max(10, math.ceil(6.0 * h_factor) + 2)


@contextmanager
def timed(result, model: str):
    """Accumulate the wall time of the enclosed block into ``result.wall_time_s[model]``."""
    start = time.perf_counter()
    try:
        yield
    finally:
        result.wall_time_s[model] = result.wall_time_s.get(model, 0.0) + time.perf_counter() - start


def resample(times, values, n_samples: int):
    """Values (1D or [time, k]) linearly interpolated onto n_samples uniform times."""
    times = np.asarray(times, float)
    values = np.asarray(values, float)
    uniform = np.linspace(times[0], times[-1], n_samples)
    if values.ndim == 1:
        return uniform, np.interp(uniform, times, values)
    return uniform, np.stack([np.interp(uniform, times, values[:, k])
                              for k in range(values.shape[1])], axis=1)


def add_sw1d_run(result, model: str, run, x_offset: float = 0.0, n_samples: int = 400,
                 front_every_step: bool = False) -> None:
    """Copy a ``sw1d.run`` result into the case's long-format tables.

    Profiles at every output time (``model,t,x,h``), gauge series (``model,gauge,x,t,h``)
    and the front (``model,t,x_front``), the time series resampled onto ``n_samples``
    uniform times (sw1d samples every step); with ``front_every_step`` the front is the
    series of every step (for a case whose metric reads the front between samples).
    ``x_offset`` is added to positions.
    """
    profiles = result.table("profiles")
    for t, h in zip(run.times, run.h):
        profiles.extend(model, np.full(run.x.size, float(t)), run.x + x_offset, h)
    if len(run.gauge_positions):
        gauges = result.table("gauges")
        times, depths = resample(run.gauge_times, run.gauge_depths, n_samples)
        for k, station in enumerate(run.gauge_positions):
            gauges.extend(model, np.full(times.size, k), np.full(times.size, station + x_offset),
                          times, depths[:, k])
    positions = np.asarray(run.front_positions, float)
    keep = np.isfinite(positions)
    if front_every_step:
        result.table("front").extend(model, np.asarray(run.front_times, float)[keep], positions[keep] + x_offset)
    elif np.count_nonzero(keep) > 1:
        times, fronts = resample(np.asarray(run.front_times, float)[keep], positions[keep], n_samples)
        result.table("front").extend(model, times, fronts + x_offset)


def startup_error_vs_fipy(result, label: str, times) -> float:
    """max over ``times`` of the relative L2 difference between ``label``'s velocity profile
    and the FiPy start-up reference (interpolated onto the model's heights); NaN propagates."""
    from ..compare import relative_l2_error, worst

    errors = []
    for t in times:
        y, u = result.curve_at("velocity_profile", label, t, "velocity profile")
        y_fipy, u_fipy = result.curve_at("velocity_profile", "fipy", t, "FiPy profile")
        errors.append(relative_l2_error(u, np.interp(y, y_fipy, u_fipy)))
    return worst(errors)


def caption(case_name: str, params, models) -> str:
    """Caption line: case, resolution (dp and sw1d cell size where relevant), models."""
    parts = [f"dp = {1e3 * params.dp:g} mm"]
    if hasattr(params, "sw1d_refinement") and "sw1d" in models:
        parts.append(f"sw1d dx = {1e3 * params.dp / params.sw1d_refinement:g} mm")
    return f"case {case_name} | {', '.join(parts)} | models: {', '.join(models)}"
