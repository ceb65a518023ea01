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
from .uniform_flow import (
    COUSSOT_FLOW_INDEX,
    arrest_depth,
    bed_shear_stress,
    bed_shear_stress_coussot_scalar,
    bed_shear_stress_exact_scalar,
    open_channel_discharge,
    open_channel_velocity,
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
    # uniform_flow
    "COUSSOT_FLOW_INDEX",
    "arrest_depth",
    "bed_shear_stress",
    "bed_shear_stress_coussot_scalar",
    "bed_shear_stress_exact_scalar",
    "open_channel_discharge",
    "open_channel_velocity",
]
