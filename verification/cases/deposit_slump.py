"""``deposit-slump``: a short, thick lock of a stiff HB mud slumps down the slope and stops.

The SPH-affordable deposit. It is ``deposit-slope``'s flume, models and measures
(:mod:`verification.cases.deposit_slope`, same parameters and code) with a release that
2D SPH resolves: a mud with material A's K = 3.5 Pa s^n, n = 1/3 and B = 10 s but
tau_c = 60 Pa, so h_c = tau_c / (rho g sin(theta)) = 21.1 mm on 21 % (3.5 particles at
dp = 6 mm, 5.3 at 4 mm, 7 at 3 mm), released from a 60 mm x 252 mm lock (2.8 h_c, 15
particles thick at the default sph_dp = 4 mm): its yielded bed layer starts at 39 mm,
several smoothing lengths. Implicit viscosity; the run to rest (1.5 s) takes ~27 s at 4 mm.

SPH discretisation: **Adami dummy walls with delta-SPH** (``sph.wall_model = "dummy"``,
``sph.density_diffusion = 0.1``), chosen on the measured table (body / h_c at sph_dp = 6 / 4 / 3
mm; ``benchmarks/sph_convergence.py deposit-slump --dps 0.006,0.004,0.003``): 1.124 / 1.036 /
0.983 (front shape vs Coussot 0.253 / 0.175 / 0.120) since sph2d's wall-moment floor
(2026-12-18; before it 1.104 / 1.009 / 0.972 and 0.24 / 0.17 / 0.12), against, before the
floor, 1.242 / 1.182 / 1.084 (0.43 / 0.30 / 0.22) with the paper's walls and eq. (11), and
1.167 / 1.058 / 1.070 on dummy walls alone.

The release is inertial (sw1d: max |u| 0.76 m/s at 0.5 s, at rest by 3 s): the flow
thins below h_c before it stops (sw1d median 0.78 h_c), so its deposit front is not
Coussot's quasi-static profile (sw1d 14 % off it at dx = 2 mm). ``quasi_static`` =
false makes those two sw1d comparisons informational; asserted:

* sw1d: at rest, and nowhere thicker than h_c (exact for any static shallow layer);
* sph: at rest within the regularised creep bound, and the body of the deposit within 5 % of
  h_c (dummy walls with delta-SPH at sph_dp <= 4 mm; one smoothing length otherwise:
  :func:`~verification.cases.deposit_slope.body_bounds`); the front shape's observed order
  from 6 to 4 mm (CI).

The SPH volume front is informational against sw1d: the models differ by the
thickness at which they arrest (SPH near h_c, sw1d below it by inertia: 0.78 h_c), and for
a given volume the deposit length goes as 1 / thickness (SPH 28-41 % shorter at 6-3 mm).
"""
from dataclasses import replace

from ..parameters import RheologyParameters, SPHNumerics
from .base import Case, ConvergenceCheck
from .deposit_slope import DEPOSIT_TABLES, DepositParameters, scales, score as score_deposit, simulate, spec

__all__ = ["CASE", "SLUMP_PARAMETERS", "run", "simulate", "score"]

SLUMP_PARAMETERS = replace(
    DepositParameters(),
    rheology=RheologyParameters(tau_c=60.0, K=3.5, n=1.0 / 3.0, B=10.0),
    lock_thickness=0.06, reservoir_length=0.252, flume_length=1.0, t_end=4.0,
    sph_dp=0.004, sph_t_end=1.5, quasi_static=False,
    sph=SPHNumerics(wall_model="dummy", density_diffusion=0.1))


def score(params, result):
    return score_deposit(params, result, case_name="deposit-slump")


CASE = Case(
    name="deposit-slump",
    title="stiff HB lock slumping on a 21 % slope to rest: SPH and sw1d deposits vs the arrest depth",
    parameters=SLUMP_PARAMETERS,
    models=("analytic", "sw1d", "sph"),
    simulate=simulate,
    score=score,
    full_overrides=("dp=0.001", "sph_dp=0.003"),
    convergence=(ConvergenceCheck(
        coarse=(("sph_dp=0.006",),), refinement=1.5, metrics=("sph_front_shape",), min_order=0.5,
        justification="measured on dummy walls with delta-SPH: 0.253 -> 0.175 from sph_dp = 6 to 4 mm "
                      "(order 0.91), 0.120 at 3 mm (before sph2d's wall-moment floor 0.240 -> 0.166, "
                      "order 0.91, and 0.122)"),),
    tables=DEPOSIT_TABLES,
    roles=("sw1d", "sph"),
    references={"sph": ("sw1d",)},
    spec=spec,
    scales=scales,
)


def run(params, models, progress=False):
    """``CASE.run``: simulate the models, then score their tables."""
    return CASE.run(params, models, progress=progress)
