"""OpenFOAM's interFoam (VOF, HerschelBulkley viscosity) as a third, independent 2D model.

An adapter, not a solver: it writes an OpenFOAM case from a verification case's own
parameters, runs blockMesh and interFoam, and converts the written fields to the case's
long-format CSVs under the model label ``openfoam``, which ``python -m verification score
CASE DIR --as sph`` judges as an outside 2D code::

    python -m verification.openfoam run laigle-a --cell 0.01 --set t_end=1.5 --out runs/of
    python -m verification score laigle-a runs/of --as sph

Modules: :mod:`.settings` (the numerics), :mod:`.setup` (the bed-aligned mud/air rectangle),
:mod:`.fill` (exact initial fractions), :mod:`.cases` (which cases, how), :mod:`.dictionaries`
(the OpenFOAM files), :mod:`.runner` (the tools), :mod:`.convert` (fields -> tables),
:mod:`.adapter` (the whole chain). Importing any of them needs no OpenFOAM; running needs
interFoam on PATH (Debian: ``apt-get install openfoam``).

Measured (2 shared cores, one used; interFoam v1912 of Debian bookworm; nu0 = B tau_c / rho):

* open-channel-hb to t = 16 s (``python -m verification.openfoam.layer_convergence``): relative
  L2 of u(z) against the exact profile of interFoam's capped law 0.681 / 0.246 / 0.070 % at
  10 / 20 / 40 cells across (orders 1.47, 1.82); against the exact HB profile 3.7 % at every
  mesh (the cap's model difference: the layer's top half, stress < mu0 gamma_c = 0.50 Pa,
  shears at sigma / mu0). Against the case's Papanastasiou-regularised references the SPH
  tolerances fail (steady 2.5 %, FiPy start-up 6 %): two regularisations, not an interFoam error.
* laigle-a to 1.5 s: 10 mm cells 18 s of interFoam (967 steps), 5 mm 137 s (1616 steps). Volume
  front at t_end 2.490 / 2.335 m against sw1d-exact's 2.471 / 2.476 m (+0.8 % / -5.7 %; our SPH
  eq. 14 at dp = 10 / 5 mm: 2.284 / 2.243 m); gauge peaks 26.3 / 20.5 / 18.8 mm at 10 mm and
  26.7 / 21.5 / 24.8 mm at 5 mm (sw1d 26.0 / 20.9 / 19.0 mm; SPH 32.3 / 25.2 / 24.2 mm at 10 mm,
  28.8 / 23.1 / 23.6 mm at 5 mm). Like SPH, interFoam moves away from sw1d as the bed's shear
  layer is resolved: a 2D-vs-shallow-water difference, not yet a converged one.
"""
from .errors import INSTALL_HINT, AdapterError
from .settings import OpenFOAMSettings, papanastasiou_plateau

__all__ = ["AdapterError", "INSTALL_HINT", "OpenFOAMSettings", "papanastasiou_plateau"]
