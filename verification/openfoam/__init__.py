"""OpenFOAM's interFoam (VOF, HerschelBulkley viscosity) as a third, independent 2D model.

An adapter, not a solver: it writes an OpenFOAM case from a verification case's own
parameters, runs blockMesh and interFoam, and converts the written fields to the case's
long-format CSVs under the model label ``openfoam``, which ``python -m verification score
CASE DIR --as sph`` judges as an outside 2D code::

    python -m verification.openfoam run laigle-a --cell 0.01 --set t_end=1.5 --out runs/of
    python -m verification score laigle-a runs/of --as sph

Cases: laigle-a, open-channel-hb, poiseuille-hb, ritter, ideal-dambreak-slope, viscous-lock, deposit-slump,
deposit-slope (:mod:`.cases` says how each is expressed: ritter and ideal-dambreak-slope as
Newtonian water, nu = the case's sph_viscosity / rho = 1e-6 m^2/s, on slip walls; the others
Herschel-Bulkley on no-slip walls; poiseuille-hb the liquid alone in a closed periodic channel,
driven by a momentum source).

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

Sensitivity runs
----------------
"Air trapped under a no-slip nose" on laigle-a, 10 mm cells (469 x 22), t_end = 1.5 s, one core.
The standard run (``python -m verification.openfoam run laigle-a --cell 0.01 --set t_end=1.5``,
the stored-reference settings: nu_air = 1.5e-5 m^2/s, max Co 0.5; its volume front equals the
stored cell_10mm's exactly) has volume front 2.4896 m at 1.5 s, gauge peaks 26.27 / 20.48 /
18.76 mm at x = 0.5 / 1 / 2 m (967 steps, 17.6 s). A slip bed for the air alone is not possible
in VOF (one velocity field), so instead:

* (a) air viscosity x 100 (nu_air = 1.5e-3 m^2/s: ``AIR_VISCOSITY`` patched in
  ``verification.openfoam.dictionaries`` before ``adapter.run_case("laigle-a", out,
  ["t_end=1.5"], cell=0.01)``): front 2.4841 m at 1.5 s, max deviation over [0.75, 1.5] s
  5.6 mm (0.22 %, at 1.5 s); peaks 26.27 / 20.47 / 18.74 mm (896 steps, 18.2 s).
* (b) max Co 0.25 (``... run laigle-a --cell 0.01 --set t_end=1.5 --max-courant 0.25``): front
  2.4966 m, max deviation 8.4 mm (0.54 %, at 1.0 s); peaks 26.35 / 20.53 / 19.22 mm (1890
  steps, 32.0 s).

Both move the front by less than 0.6 %, an order below the 10 mm run's mesh error (its front is
0.140 m ahead of the stored 2.5 mm reference's at 1.5 s, up to 8.3 % from it over [0.75, 1.5] s), and the far
gauge's peak by 2.5 % at most (Co): at this mesh the artefact is not what sets the front.
"""
from .errors import INSTALL_HINT, AdapterError
from .settings import OpenFOAMSettings, papanastasiou_plateau

__all__ = ["AdapterError", "INSTALL_HINT", "OpenFOAMSettings", "papanastasiou_plateau"]
