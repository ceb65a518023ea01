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
"""
from .errors import INSTALL_HINT, AdapterError
from .settings import OpenFOAMSettings, papanastasiou_plateau

__all__ = ["AdapterError", "INSTALL_HINT", "OpenFOAMSettings", "papanastasiou_plateau"]
