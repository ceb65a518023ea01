"""Exact Herschel-Bulkley physics: rheology, steady flows, deposits, dam-break references.

Everything is SI; ``slope`` is the bed angle in radians (see :func:`slope_from_percent`).

Modules, one concept each:

* :mod:`analytic.rheology` -- the HB law, eq. (5), and its Papanastasiou regularisation, eq. (16);
* :mod:`analytic.uniform_flow` -- uniform flow down an incline: profile, discharge, arrest
  depth, and the bed shear stress of a depth-averaged model (exact inversion and the
  Coussot 1994 fit), with numba scalars for solvers;
* :mod:`analytic.poiseuille` -- steady plane Poiseuille flow;
* :mod:`analytic.deposit` -- static deposit front (Coussot, Proust & Ancey 1996);
* :mod:`analytic.dambreak` -- Ritter, Stoker and Ancey et al. (2008) dam breaks, and the
  loader of the Ancey profiles;
* :mod:`analytic.gravity_current` -- the similarity solution of a power-law viscous gravity
  current on a horizontal bed (Huppert 1982 for a Newtonian fluid);
* :mod:`analytic.startup` -- FiPy start-up from rest of the regularised flows (imports
  FiPy only when called) and the regularised steady profiles.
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
from .gravity_current import viscous_current_depth, viscous_current_front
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
    mean_velocity_from_bed_stress_scalar,
    mean_velocity_from_excess_stress_scalar,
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
    # gravity_current
    "viscous_current_depth",
    "viscous_current_front",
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
    "mean_velocity_from_bed_stress_scalar",
    "mean_velocity_from_excess_stress_scalar",
    "open_channel_discharge",
    "open_channel_velocity",
]
