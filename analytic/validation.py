"""Argument checks shared by the analytic modules and by the solvers (sph2d, sw1d).

Every public function validates its inputs here *before* any numerical work, so that a
bad value surfaces as a :class:`ValueError` naming the argument and the value, never as
a NaN or a traceback from inside a numba kernel.
"""
from __future__ import annotations

import math

import numpy as np


def real_number(name: str, value) -> float:
    """``value`` as a finite float, or ValueError naming ``name``."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(number):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return number


def positive(name: str, value) -> float:
    number = real_number(name, value)
    if number <= 0.0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return number


def non_negative(name: str, value) -> float:
    number = real_number(name, value)
    if number < 0.0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return number


def bed_angle(name: str, value) -> float:
    """A bed angle in radians, 0 <= theta < pi/2 (use slope_from_percent for percent)."""
    theta = real_number(name, value)
    if not 0.0 <= theta < 0.5 * math.pi:
        raise ValueError(
            f"{name} (bed angle, rad) must satisfy 0 <= {name} < pi/2, got {value!r}"
            " (use slope_from_percent for a slope in percent)"
        )
    return theta


def herschel_bulkley(name: str, value):
    """``value`` if it is an :class:`analytic.HerschelBulkley`, else ValueError naming ``name``."""
    from .rheology import HerschelBulkley  # here, not at the top: rheology imports this module

    if not isinstance(value, HerschelBulkley):
        raise ValueError(f"{name} must be a HerschelBulkley instance, got {value!r}")
    return value


def finite_array(name: str, value) -> np.ndarray:
    """``value`` as a float array with only finite entries, or ValueError naming ``name``."""
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number or array of them, got {value!r}") from None
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite everywhere, got {value!r}")
    return array


def positive_array(name: str, value) -> np.ndarray:
    array = finite_array(name, value)
    if np.any(array <= 0.0):
        raise ValueError(f"{name} must be > 0 everywhere, got {value!r}")
    return array


def non_negative_array(name: str, value) -> np.ndarray:
    array = finite_array(name, value)
    if np.any(array < 0.0):
        raise ValueError(f"{name} must be >= 0 everywhere, got {value!r}")
    return array


def array_within(name: str, value, low: float, high: float) -> np.ndarray:
    array = finite_array(name, value)
    if np.any(array < low) or np.any(array > high):
        raise ValueError(f"{name} must lie in [{low!r}, {high!r}], got {value!r}")
    return array
