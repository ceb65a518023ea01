"""Exact Herschel-Bulkley physics: rheology, steady flows, deposits, dam-break references.

Everything is SI; ``slope`` is the bed angle in radians (see :func:`slope_from_percent`).
"""
from .rheology import (
    HerschelBulkley,
    bingham,
    newtonian,
    power_law,
    regularisation_factor_scalar,
    slope_from_percent,
    stress_scalar,
    viscosity_scalar,
)

__all__ = [
    "HerschelBulkley",
    "bingham",
    "newtonian",
    "power_law",
    "regularisation_factor_scalar",
    "slope_from_percent",
    "stress_scalar",
    "viscosity_scalar",
]
