"""The OpenFOAM run's own numerical choices: :class:`OpenFOAMSettings`.

These are not the case's physics (which come from the case's parameters) but how interFoam
discretises it: the cell size, the cap nu0 of the Herschel-Bulkley viscosity, the Courant
limit and the number of MPI processes. Frozen and validated at construction.
"""
import math
from dataclasses import dataclass

__all__ = ["OpenFOAMSettings", "DEFAULT_CAP_TIME", "papanastasiou_plateau"]

DEFAULT_CAP_TIME = 10.0
"""[s] The default cap is nu0 = B tau_c / rho with this B: the SPH's Papanastasiou plateau."""


def papanastasiou_plateau(tau_c: float, rho: float, B: float = DEFAULT_CAP_TIME) -> float:
    """The kinematic viscosity at rest of Papanastasiou's regularisation, B tau_c / rho [m^2/s].

    sph2d regularises tau_c (1 - exp(-B gamma_dot)) / gamma_dot, which tends to B tau_c as
    gamma_dot -> 0; interFoam's HerschelBulkley model instead caps the whole apparent viscosity
    at nu0. Capping at the same plateau makes the two regularisations yield at the same shear
    rate scale 1 / B (for material A and B = 10 s: 190 / 1410 = 0.135 m^2/s).
    """
    if not (tau_c > 0.0 and rho > 0.0 and B > 0.0):
        raise ValueError(f"the plateau B tau_c / rho needs tau_c, rho, B > 0, got {tau_c!r}, {rho!r}, {B!r}")
    return B * tau_c / rho


@dataclass(frozen=True)
class OpenFOAMSettings:
    """interFoam numerics: ``cell`` [m] the square cell size of the bed-aligned mesh;
    ``nu0_cap`` [m^2/s] the HerschelBulkley cap (None: :func:`papanastasiou_plateau` of the
    case's tau_c, rho and rheology.B); ``max_courant`` the limit of the adaptive time step
    (for the flow and for alpha); ``threads`` the MPI processes (1: serial, no decomposePar).

    The viscous term is implicit in interFoam's momentum predictor (on here), so the large
    cap does not limit the time step: its explicit limit dx^2 / (4 nu0) would be 1.9e-4 s at
    10 mm for material A, about 10x below the Courant limit.
    """

    cell: float
    nu0_cap: float | None = None
    max_courant: float = 0.5
    threads: int = 1

    def __post_init__(self):
        if not (isinstance(self.cell, (int, float)) and math.isfinite(self.cell) and 0.0 < self.cell <= 1.0):
            raise ValueError(f"cell = {self.cell!r} m must be a size in (0, 1] m")
        if self.nu0_cap is not None and not (math.isfinite(self.nu0_cap) and self.nu0_cap > 0.0):
            raise ValueError(f"nu0_cap = {self.nu0_cap!r} m^2/s must be positive (or None: B tau_c / rho)")
        if not (math.isfinite(self.max_courant) and 0.0 < self.max_courant <= 1.0):
            raise ValueError(f"max_courant = {self.max_courant!r} must lie in (0, 1] (interFoam's MULES needs <= 1)")
        if not (isinstance(self.threads, int) and not isinstance(self.threads, bool) and 1 <= self.threads <= 256):
            raise ValueError(f"threads = {self.threads!r} must be an integer in [1, 256]")
