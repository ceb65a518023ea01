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

* laigle-a at 2.5 mm (the stored reference; 1920 s of interFoam, 3189 steps, 1873 x 86 cells, nice 5 beside
  other runs): volume front at t_end 2.350 m (7.3 % from sw1d-exact, max over [0.75, 1.5] s; the mesh change
  from 5 mm 2.3 %, from 10 to 5 mm 7.3 %), gauge peaks 27.5 / 22.2 / 20.4 mm (5.3 / 5.9 / 7.3 % from
  sw1d's): every asserted metric of the 2D role passes at all three meshes (laigle-a's own comparison with
  the finest stored mesh, openfoam_vs_openfoam_volume_front, gives 8.3 % for the 10 mm folder, above its 8 %).

The stored references, scored ``--as sph`` at their own case.toml (interFoam wall time on one of 2
shared cores, another interFoam running beside it):

* ritter (water, slip; to 0.4 s), 5 / 2.5 mm (6.8 / 55 s): body L1 vs Ritter 3.56 / 3.34 % (3.77 %
  at 10 mm), front at h = dp 1.60 / 1.75 %. The body error falls slowly towards ~3 %: the same limit
  our SPH extrapolates to (3.0-3.7 %, ritter.py), so that ~3 % is the 2D flow's departure from the
  long-wave solution, not an SPH error.
* ideal-dambreak-slope (water, slip; to 1.2 s), 10 / 5 mm (15 / 144 s): L1 vs Ancey at t/T = 0.2,
  0.4, 0.6, 0.8, 1, 2: 12.2 / 10.3 / 11.0 / 10.9 / 10.6 / 8.4 % and 12.2 / 10.4 / 11.0 / 10.9 / 10.6 /
  8.8 %: mesh-independent to 0.4 %, the 2D-vs-shallow-water difference (SPH's bound 16 % / 22 %);
  front at h = dp 4.2 / 2.7 %.
* viscous-lock (HB n = 1.041, nu0 = (B tau_c + K 100^(n-1)) / rho = 0.0143 m^2/s; to 25 s), 6 / 3 mm
  (10 / 70 s): front vs the data over [0.3, 1] s 6.7 / 5.6 %, over [1, 3] s 7.1 / 5.7 % (the 2D
  bound 5 % fails), over [1, 25] s the same maximum; vs the similarity front over [10, 25] s 6.7 /
  4.7 %. The front (threshold 0.1 mm) runs 3-5 % ahead of the data, converging towards it (0.550 /
  0.538 m at 25 s, data 0.521 m). Max liquid speed 0.47 / 0.49 m/s (0.26 / 0.27 of 2 sqrt(g H)).
* deposit-slump (tau_c = 60 Pa; to 4 s with sph_t_end = 4), 6 / 3 mm (5.8 / 67 s): body 0.667 /
  0.702 h_c (SPH 1.04 h_c at 4 mm; sw1d's median 0.78 h_c: an inertial release thins below h_c),
  at rest 0.12 / 1.74 of gamma* h_max (3 mm: 1.1 cm/s in the body at x = 0.14 m at 4 s, the body's
  thickness still changing by 1.5 mm between 3.9 and 4 s: not at rest), front shape vs Coussot 0.28
  / 0.31 (informational), volume front vs sw1d 22 / 23 % (informational).
* deposit-slope (to 16 s), 2 / 1 mm (21 / 220 s): body 0.976 / 0.770 h_c, front shape vs Coussot
  0.045 / 0.162, volume front vs sw1d 11 / 44 %, at rest 0.23 / 0.20 of gamma* h_max. At 2 mm the
  result does not change with the time step (max Courant 0.2: 0.987 h_c, front shape 0.023); at 1 mm
  the layer goes on flowing to ~10 s at 0.77 h_c. Its fields at 8 s (a scratch run to 8 s): the body
  creeps at the cap's rate (0.2 mm/s at the surface, u(y) monotonic, as (tau / mu0) predicts) but near
  the front patches move at 0.5-1 cm/s with u reversed next to the bed (-7.8 mm/s in the bed cell at
  x = 0.15 m): most likely a numerical artefact of the thin (5-cell), strongly capped layer, not a
  yield. The same in deposit-slump at 3 mm at 4 s (x = 0.10-0.14 m, 5-7 mm/s). Treat the finer
  deposit references as suspect.

Sensitivity to the viscosity's lag (scratch runs with nOuterCorrectors 2, which re-evaluates the HB
viscosity within each step; the stored runs use 1): laigle-a at 10 mm unchanged (volume front at
1.5 s 2.4926 against 2.4896 m, gauge peaks within 1 %); viscous-lock at 6 mm front vs data 8.6 / 8.3 %
against 6.7 / 7.1 % ([0.3, 1] / [1, 3] s); deposit-slump at 3 mm changes completely (body 0.84 against
0.70 h_c, volume front 3.5 % from sw1d against 23 %, but the whole deposit still moving at 1-6 cm/s
at 4 s with u reversed in the bed cells); deposit-slope at 2 mm moves less (body 1.021 against 0.976
h_c, at rest, but front shape 0.121 against 0.045 and volume front 21.5 % from sw1d against 11 %).
The flowing cases' references stand; the deposits' stopping
phase is not time-converged in interFoam at one outer corrector, and not settled at two.
"""
from .errors import INSTALL_HINT, AdapterError
from .settings import OpenFOAMSettings, papanastasiou_plateau

__all__ = ["AdapterError", "INSTALL_HINT", "OpenFOAMSettings", "papanastasiou_plateau"]
