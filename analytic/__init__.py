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
from .dambreak import (
    ANCEY2008_RELATIVE_PATH,
    AnceyProfile,
    AnceyScales,
    StokerSolution,
    ancey_front_position,
    ancey_scales,
    load_ancey2008_profiles,
    ritter_depth,
    ritter_velocity,
    stoker_depth,
    stoker_solution,
    stoker_velocity,
)
from .deposit import deposit_dimensionless_thickness, deposit_front_profile
from .poiseuille import (
    poiseuille_flux,
    poiseuille_plug_half_width,
    poiseuille_velocity,
    poiseuille_wall_shear_rate,
    poiseuille_wall_shear_stress,
)
from .startup import (
    regularised_open_channel_velocity,
    regularised_poiseuille_velocity,
    regularised_shear_rate,
    startup_open_channel,
    startup_poiseuille,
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
    # dambreak
    "ANCEY2008_RELATIVE_PATH",
    "AnceyProfile",
    "AnceyScales",
    "StokerSolution",
    "ancey_front_position",
    "ancey_scales",
    "load_ancey2008_profiles",
    "ritter_depth",
    "ritter_velocity",
    "stoker_depth",
    "stoker_solution",
    "stoker_velocity",
    # deposit
    "deposit_dimensionless_thickness",
    "deposit_front_profile",
    # poiseuille
    "poiseuille_flux",
    "poiseuille_plug_half_width",
    "poiseuille_velocity",
    "poiseuille_wall_shear_rate",
    "poiseuille_wall_shear_stress",
    # startup (FiPy references)
    "regularised_open_channel_velocity",
    "regularised_poiseuille_velocity",
    "regularised_shear_rate",
    "startup_open_channel",
    "startup_poiseuille",
    # uniform_flow
    "COUSSOT_FLOW_INDEX",
    "arrest_depth",
    "bed_shear_stress",
    "bed_shear_stress_coussot_scalar",
    "bed_shear_stress_exact_scalar",
    "open_channel_discharge",
    "open_channel_velocity",
]
