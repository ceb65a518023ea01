"""``deposit-slump``: a short, thick lock of a stiff HB mud slumps down the slope and stops.

The SPH-affordable deposit. It is ``deposit-slope``'s flume, models and measures
(:mod:`verification.cases.deposit_slope`, same parameters and code) with a release that
2D SPH resolves: a mud with material A's K = 3.5 Pa s^n, n = 1/3 and B = 10 s but
tau_c = 60 Pa, so h_c = tau_c / (rho g sin(theta)) = 21.1 mm on 21 % (3.5 particles at
dp = 6 mm, 7 at 3 mm), released from a 60 mm x 252 mm lock (2.8 h_c, 10 particles thick
at 6 mm): its yielded bed layer starts at 39 mm, several smoothing lengths, and the
viscous step B tau_c = 600 Pa s gives 1.4e-5 s at 6 mm, so the run to rest (1.5 s)
takes ~1e5 steps of 420 particles (~35 s).

The release is inertial (sw1d: max |u| 0.76 m/s at 0.5 s, at rest by 3 s): the flow
thins below h_c before it stops (sw1d median 0.78 h_c), so its deposit front is not
Coussot's quasi-static profile (sw1d 14 % off it at dx = 2 mm). ``quasi_static`` =
false makes those two sw1d comparisons informational; asserted:

* sw1d: at rest, and nowhere thicker than h_c (exact for any static shallow layer);
* sph: at rest within the regularised creep bound, and the body of the deposit between
  h_c and h_c + h (``deposit-slope``'s module doc gives the reasons).

The SPH volume front is informational against sw1d: the models differ by the
thickness at which they arrest (SPH above h_c by an under-resolved yielded layer, sw1d
below it by inertia), and for a given volume the deposit length goes as 1 / thickness.
"""
from dataclasses import replace

from ..parameters import RheologyParameters
from .base import Case
from .deposit_slope import DEPOSIT_TABLES, DepositParameters, scales, score as score_deposit, simulate, spec

__all__ = ["CASE", "SLUMP_PARAMETERS", "run", "simulate", "score"]

SLUMP_PARAMETERS = replace(
    DepositParameters(),
    rheology=RheologyParameters(tau_c=60.0, K=3.5, n=1.0 / 3.0, B=10.0),
    lock_thickness=0.06, reservoir_length=0.252, flume_length=1.0, t_end=4.0,
    sph_dp=0.006, sph_t_end=1.5, quasi_static=False)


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
    tables=DEPOSIT_TABLES,
    roles=("sw1d", "sph"),
    references={"sph": ("sw1d",)},
    spec=spec,
    scales=scales,
)


def run(params, models, progress=False):
    """``CASE.run``: simulate the models, then score their tables."""
    return CASE.run(params, models, progress=progress)
