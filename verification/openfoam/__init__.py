"""OpenFOAM's interFoam (VOF, HerschelBulkley viscosity) as a third, independent 2D model.

An adapter, not a solver: it writes an OpenFOAM case from a verification case's own
parameters, runs blockMesh and interFoam, and converts the written fields to the case's
long-format CSVs under the model label ``openfoam``, which ``python -m verification score
CASE DIR --as sph`` judges as an outside 2D code::

    python -m verification.openfoam run laigle-a --cell 0.01 --set t_end=1.5 --out runs/of
    python -m verification score laigle-a runs/of --as sph

Cases: laigle-a, open-channel-hb, ritter, ideal-dambreak-slope, viscous-lock, deposit-slump,
deposit-slope (:mod:`.cases` says how each is expressed: ritter and ideal-dambreak-slope as
Newtonian water, nu = the case's sph_viscosity / rho = 1e-6 m^2/s, on slip walls; the others
Herschel-Bulkley on no-slip walls).

Stored references (:mod:`.references`): ``references/<case>/cell_<N>mm/`` holds a run at the
case's defaults (the tables, case.toml, PROVENANCE.toml with the command that regenerates it:
``python -m verification.openfoam reference CASE --cell SIZE``), read by ``available(case)``.

Modules: :mod:`.settings` (the numerics), :mod:`.setup` (the bed-aligned mud/air rectangle),
:mod:`.fill` (exact initial fractions), :mod:`.cases` (which cases, how), :mod:`.dictionaries`
(the OpenFOAM files), :mod:`.runner` (the tools), :mod:`.convert` (fields -> tables),
:mod:`.adapter` (the whole chain), :mod:`.references` (the stored runs). Importing any of them
needs no OpenFOAM; running needs interFoam on PATH (Debian: ``apt-get install openfoam``).

What the stored runs measure, case by case, and the three-way comparison with SPH and sw1d:
the model guide, section 6.
"""
from .errors import INSTALL_HINT, AdapterError
from .settings import OpenFOAMSettings, papanastasiou_plateau

__all__ = ["AdapterError", "INSTALL_HINT", "OpenFOAMSettings", "papanastasiou_plateau"]
