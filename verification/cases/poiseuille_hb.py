"""``poiseuille-hb``: plane Poiseuille flow of a Herschel-Bulkley fluid started from rest.

Channel |y| < ``half_width`` = b, periodic along x, driven by a body force
``body_force`` (m/s^2, so the pressure-gradient equivalent is G = rho * body_force);
flow only if G b > tau_c. Defaults (those sph2d's convergence study uses, all SI):
rho = 1 kg/m^3, b = 1 m, body force 1 m/s^2 (G = 1 Pa/m), tau_c = 0.3 Pa (plug
half-width 0.3 m), K = 0.5 Pa s^n, n = 0.5, Papanastasiou B = 10 s.

References (``analytic``):

* the exact steady HB profile ``analytic.poiseuille_velocity`` (B -> infinity);
* the steady profile of the regularised law that SPH actually solves
  (``analytic.regularised_poiseuille_velocity``, eq. 16 with the same B): the two differ
  by the slow creep of the plug, a few % for B = 10 s;
* the start-up transient from rest (``analytic.startup_poiseuille``, FiPy, regularised).

``sph``: sph2d's channel builder (``sph2d.cases.poiseuille_channel``: 3 rows of wall
particles per wall behind a no-slip surface, eq. 18's repulsion at K_b = ``wall_stiffness``
u_max^2 (20 dp / 2b), see :func:`wall_repulsion`), the wall particles' velocity and gradient
from a no-slip quadratic fitted to the fluid (``sph.no_slip_extrapolation = "quadratic"``;
``linear`` gives Morris et al.'s mirror),
eq. (14) with the Wendland C4 kernel at h = 1.3 dp, started from rest; velocity profile = mean u_x of
the particles in each lattice row, compared at ``sample_times`` with FiPy and at t_end
with both steady profiles (relative L2 over the rows).

Table: ``velocity_profile`` (``model,t,y,u``): the exact and regularised steady profiles
(``analytic``, ``analytic-regularised``) at t_end, FiPy (``fipy``) at the sample times, and
each model's row profile at the sample times and t_end. An outside code (any 2D or 1D
channel solver) is scored like ``sph``.
"""
import math
from dataclasses import dataclass

import numpy as np

from ..compare import Metric, relative_l2_error
from ..parameters import ParameterSet, RheologyParameters, SPHNumerics, ViscousParameters, parameter
from ..runtime import run_sph
from .base import Case, CaseResult, ConvergenceCheck
from .common import SPH_KERNELS, periodic_channel_cells, startup_error_vs_fipy, timed

__all__ = ["PoiseuilleParameters", "CASE", "run", "simulate", "score", "sph_tolerances", "wall_repulsion"]


def sph_tolerances(params) -> tuple:
    """(steady, start-up) relative L2 bounds at 20 across, each discretisation's own from its
    measured convergence (see the metrics' reasons): the quadratic no-slip fit with the
    Wendland C4 kernel (the defaults) 0.9 % / 0.8 %, the fit with Wendland C2 1.5 % / 1.1 %,
    Morris's linear mirror 3.5 % / 3.5 %."""
    if params.sph.no_slip_extrapolation != "quadratic":
        return 0.035, 0.035
    if params.kernel == "wendland_c4":
        return 0.009, 0.008
    return 0.015, 0.011


@dataclass(frozen=True)
class PoiseuilleParameters(ParameterSet):
    rho: float = parameter(1.0, unit="kg/m3", minimum=0.0, maximum=1e5, exclusive_minimum=True,
                           doc="density")
    rheology: RheologyParameters = parameter(RheologyParameters(tau_c=0.3, K=0.5, n=0.5, B=10.0),
                                             unit="-", doc="HB law and Papanastasiou B")
    half_width: float = parameter(1.0, unit="m", minimum=0.0, maximum=1e3, exclusive_minimum=True,
                                  doc="channel half-width b")
    body_force: float = parameter(1.0, unit="m/s2", minimum=0.0, maximum=1e4, exclusive_minimum=True,
                                  doc="driving body force along x (G = rho * body_force)")
    dp: float = parameter(0.1, unit="m", minimum=0.0, maximum=1.0, exclusive_minimum=True,
                          doc="SPH particle spacing (2 b / dp particles across)")
    t_end: float = parameter(8.0, unit="s", minimum=0.0, maximum=1e4, exclusive_minimum=True,
                             doc="end time (steady by then)")
    sample_times: tuple[float, ...] = parameter((0.25, 0.5, 1.0, 2.0), unit="s", minimum=0.0,
                                                exclusive_minimum=True,
                                                doc="start-up comparison times (later ones dropped)")
    momentum: str = parameter("eq14", unit="-", choices=("eq12", "eq14"), doc="SPH momentum form")
    kernel: str = parameter("wendland_c4", unit="-", choices=SPH_KERNELS,
                            doc="SPH kernel (steady error at 10 / 20 / 40 across: Wendland C4 4.18 / 0.72 / "
                                "0.40 %, the default since 2026-12-23; Wendland C2 5.78 / 1.16 / 0.42 %; "
                                "the cubic spline 10.5 / 3.8 / 0.51 % with wall_stiffness = 1, its default "
                                "until the Wendland kernel and the weaker repulsion were measured better)")
    h_factor: float = parameter(1.3, unit="-", minimum=1.0, maximum=3.0,
                                doc="SPH smoothing length h / dp (support 2 h); the wall rows and the periodic "
                                    "length grow with the support (h = 2 dp at 20 across, on the linear mirror: "
                                    "steady 7.0 %, start-up 5.0 %, against 2.7 / 2.1 % at 1.3 dp)")
    wall_stiffness: float = parameter(0.25, unit="-", minimum=0.0, maximum=100.0, exclusive_minimum=True,
                                      doc="the Morris rows' eq. (18) repulsion K_b in units of u_max^2 "
                                          "(u_max the exact centreline speed) at 20 across; a stronger one "
                                          "holds the first row further off the wall and lets it slip "
                                          "(Wendland C2, 40 across, a script on sph2d: 0.39 / 2.4 / 11.6 % at "
                                          "0.25 / 1 / 4; docs/model_guide.md)")
    wall_stiffness_scaling: str = parameter("dp", unit="-", choices=("dp", "fixed"),
                                            doc="K_b = wall_stiffness u_max^2 (20 dp / 2b), so that the "
                                                "first row's gap beyond dp/2 shrinks with dp (dp, the "
                                                "default since 2026-12-18), or wall_stiffness u_max^2 at "
                                                "every dp (fixed: a gap of ~0.001 b whatever the dp; "
                                                "see wall_repulsion)")
    fipy_cells: int = parameter(200, unit="-", minimum=10, maximum=10**5,
                                doc="FiPy cells across the half gap")
    sph: SPHNumerics = parameter(SPHNumerics(no_slip_extrapolation="quadratic"), unit="-",
                                 doc="SPH walls and density diffusion; the quadratic no-slip fit by default "
                                     "(measured at 10 / 20 / 40 across with Wendland C4: 4.18 / 0.72 / 0.40 % "
                                     "steady against 6.62 / 2.05 / 0.19 % with Morris's linear mirror, "
                                     "sph.no_slip_extrapolation=linear; with C2 5.78 / 1.16 / 0.42 against "
                                     "8.45 / 2.70 / 0.22 %)")
    viscous: ViscousParameters = parameter(ViscousParameters(), unit="-",
                                           doc="SPH viscous integration (sph2d.implicit)")

    def check_consistency(self):
        G = self.rho * self.body_force
        if G * self.half_width <= self.rheology.tau_c:
            raise ValueError(f"no flow: G b = {G * self.half_width:g} Pa <= tau_c = "
                             f"{self.rheology.tau_c:g} Pa (increase body_force or half_width)")
        n_across = 2.0 * self.half_width / self.dp
        if abs(n_across - round(n_across)) > 1e-9 or round(n_across) < 6:
            raise ValueError(f"dp = {self.dp:g} m must divide 2 half_width = {2 * self.half_width:g} m "
                             "into at least 6 particles")


def _row_profile(y, u, dp):
    """Mean u of the particles of each lattice row (rows dp apart): (row y, row u)."""
    rows = np.round((y - y.min()) / dp).astype(int)
    counts = np.bincount(rows)
    keep = counts > 0
    y_rows = np.bincount(rows, weights=y)[keep] / counts[keep]
    u_rows = np.bincount(rows, weights=u)[keep] / counts[keep]
    return y_rows, u_rows


def _times(params):
    return sorted({t for t in params.sample_times if t < params.t_end})


def simulate(params: PoiseuilleParameters, models, progress=False) -> CaseResult:
    from analytic import poiseuille_velocity, regularised_poiseuille_velocity, startup_poiseuille

    result = CaseResult()
    law, B, b = params.rheology.law(), params.rheology.B, params.half_width
    G = params.rho * params.body_force
    times = _times(params)
    y_ref = np.linspace(-b, b, 201)
    table = result.table("velocity_profile")
    if "analytic" in models:
        result.add_model("analytic")
        exact = poiseuille_velocity(y_ref, G=G, half_width=b, rheology=law)
        regularised = regularised_poiseuille_velocity(y_ref, G=G, half_width=b, rheology=law, B=B)
        table.extend("analytic", np.full(y_ref.size, params.t_end), y_ref, exact)
        table.extend("analytic-regularised", np.full(y_ref.size, params.t_end), y_ref, regularised)
        with timed(result, "fipy"):
            startup = startup_poiseuille(y_ref, times, G=G, half_width=b, rho=params.rho, rheology=law,
                                         B=B, n_cells=params.fipy_cells)
        for k, t in enumerate(times):
            table.extend("fipy", np.full(y_ref.size, t), y_ref, startup[k])
    if "sph" in models:
        result.add_model("sph", "sph", "sph")
        with timed(result, "sph"):
            snapshots = _run_sph(params, law, B, times, progress)
        for t, (y, u) in snapshots.items():
            table.extend("sph", np.full(y.size, t), y, u)
    return result


def score(params: PoiseuilleParameters, result: CaseResult) -> CaseResult:
    from analytic import poiseuille_velocity, regularised_poiseuille_velocity

    law, B, b = params.rheology.law(), params.rheology.B, params.half_width
    G = params.rho * params.body_force
    times = _times(params)
    y_ref = np.linspace(-b, b, 201)
    exact = poiseuille_velocity(y_ref, G=G, half_width=b, rheology=law)
    regularised = regularised_poiseuille_velocity(y_ref, G=G, half_width=b, rheology=law, B=B)
    result.derived.update(regularised_vs_exact_l2=relative_l2_error(regularised, exact),
                          G_Pa_per_m=G, plug_half_width_m=law.tau_c / G)
    for label in result.labels("sph"):
        y_end, u_end = result.curve_at("velocity_profile", label, params.t_end, "velocity profile")
        reg_rows = regularised_poiseuille_velocity(y_end, G=G, half_width=b, rheology=law, B=B)
        hb_rows = poiseuille_velocity(y_end, G=G, half_width=b, rheology=law)
        n_across = int(round(2 * b / params.dp))
        error_reg = relative_l2_error(u_end, reg_rows)
        steady_tolerance, startup_tolerance = sph_tolerances(params)
        result.add_metric(Metric(
            f"{label}_steady_vs_regularised_l2", error_reg, steady_tolerance, "-",
            f"relative L2 of the SPH row velocities at t_end vs the regularised steady profile, "
            f"{n_across} particles across",
            "measured (python -m verification run poiseuille-hb --dp 0.2 / 0.1 / 0.05) on the Morris "
            "rows with the quadratic no-slip fit, K_b proportional to dp and the Wendland C4 kernel "
            "(the defaults): 4.18 / 0.72 / 0.40 % at 10 / 20 / 40 across (order 2.5 then 0.85: the rows "
            "0.3-0.9 % slow at 20 across, the wall row +0.3 %, all 0.2-0.5 % fast at 40); with Wendland "
            "C2 5.78 / 1.16 / 0.42 % "
            "(with the exact profile carried by the wall particles, a control at fixed K_b: 0.76 / "
            "0.90 % at 20 / 40 across); with Morris's linear mirror (C2) 8.45 / 2.70 / 0.22 %. 0.9 % "
            "at 20 across (CI; 1.5 % with C2, 3.5 % with the linear mirror), the measured value and a "
            "quarter of it for run-to-run changes, the order asserted beside it", bound="regression"), model=label)
        result.add_metric(Metric(
            f"{label}_steady_vs_exact_hb_l2", relative_l2_error(u_end, hb_rows),
            steady_tolerance + result.derived["regularised_vs_exact_l2"], "-",
            "relative L2 of the SPH steady profile vs exact (unregularised) HB",
            f"the SPH tolerance above plus the regularisation's own departure, "
            f"{100 * result.derived['regularised_vs_exact_l2']:.1f} % at B = {B:g} s", bound="regression"), model=label)
        if "analytic" in result.models and times:
            result.add_metric(Metric(
                f"{label}_startup_vs_fipy_l2", startup_error_vs_fipy(result, label, times), startup_tolerance, "-",
                f"max over t in {times} s of the relative L2 of SPH vs the FiPy start-up",
                "same regularised model; the early profiles are thin boundary layers near the walls "
                "(a few dp thick at t = 0.25 s) where SPH's wall treatment matters most. Measured with "
                "the quadratic no-slip fit, K_b proportional to dp and Wendland C4 2.43 / 0.62 / 0.26 % "
                "at 10 / 20 / 40 across (order 2.0 then 1.3); with Wendland C2 3.46 / 0.84 / 0.27 %; with "
                "the linear mirror (C2) 5.60 / 2.06 / 0.55 %. 0.8 % at 20 across (1.1 % with C2, 3.5 % "
                "with the linear mirror), the measured value and a quarter", bound="regression"), model=label)
    text = f"case poiseuille-hb | dp = {params.dp:g} m ({int(round(2 * b / params.dp))} across) | models: " \
        + ", ".join(result.models)

    def draw(path):
        from ..plots import plot_velocity_profiles
        plot_velocity_profiles(path, result.table("velocity_profile"), text,
                               title="HB Poiseuille start-up: SPH vs FiPy, steady vs exact")

    result.figures["velocity_profiles"] = draw
    return result


REFERENCE_ACROSS = 20
"""The resolution at which ``wall_stiffness`` is K_b / u_max^2 (the CI resolution)."""


def wall_repulsion(params, u_max: float) -> float:
    """Eq. (18)'s K_b [m^2/s^2] of the Morris rows: ``wall_stiffness`` u_max^2, scaled by
    REFERENCE_ACROSS dp / 2b with ``wall_stiffness_scaling = "dp"``.

    Why the scaling (measured 2026-12-18, quadratic fit, Wendland C2 at h = 1.3 dp, first fluid row's mean
    distance d_1 from the no-slip surface at t = 8 s). The periodic channel is closed, so
    the repulsion can hold the first rows off the walls only by compressing the fluid until
    its pressure c^2 (rho - rho0) balances it: the gap d_1 - dp/2 costs a density rise
    ~ (d_1 - dp/2) / b, while the repulsion it must balance, K_b / |r| over the same lattice
    sums, grows as 1 / dp. At a fixed K_b = u_max^2 / 4 the gap is therefore a fixed length,
    (d_1 - dp/2) / dp = 0.0051 / 0.0104 / 0.0200 at 10 / 20 / 40 across, 0.001 b each time,
    and the first row runs fast over it: at 40 across by 4.7 %, the whole profile by 0.7-0.9 %
    (steady error 0.83 % against 1.16 % at 20 across). With K_b proportional to dp
    the gap shrinks with dp (0.0089 / 0.0104 / 0.0131 dp, still growing at 40 across) and
    the steady error falls at every step: 5.78 / 1.16 / 0.42 % (start-up 3.46 / 0.84 / 0.27 %)
    against 6.38 / 1.16 / 0.83 % (3.80 / 0.84 / 0.29 %) at fixed K_b. The gap builds up over
    the run whatever the start (a start relaxed without the body force reaches the same d_1
    and error), so it is the equilibrium, not a transient."""
    scale = 1.0
    if params.wall_stiffness_scaling == "dp":
        scale = REFERENCE_ACROSS * params.dp / (2.0 * params.half_width)
    return params.wall_stiffness * scale * u_max ** 2


def _run_sph(params, law, B, times, progress):
    from sph2d import SPHParameters, Simulation
    from sph2d.cases import poiseuille_channel

    b = params.half_width
    n_across = int(round(2 * b / params.dp))
    channel = poiseuille_channel(n_across, b, length_cells=periodic_channel_cells(params.h_factor),
                                 wall_layers=max(3, math.ceil(2.0 * params.h_factor)))
    u_max = scales(params)["speed"]                 # the exact centreline speed
    sph = SPHParameters(dp=params.dp, rho0=params.rho, rheology=law, B=B, sound_speed=10.0 * u_max,
                        gravity=(params.body_force, 0.0), momentum=params.momentum,
                        kernel=params.kernel, h_factor=params.h_factor,
                        boundary_stiffness=wall_repulsion(params, u_max),
                        periodic_x=channel.periodic_x, domain=channel.domain,
                        **params.viscous.sph_options(), **params.sph.sph_options())
    sim = Simulation(sph, channel.fluid_positions, walls=channel.walls)
    snapshots = {}

    def on_output(s):
        snap = s.snapshot()
        snapshots[s.time] = _row_profile(snap["positions"][:, 1], snap["velocities"][:, 0], params.dp)

    run_sph("sph", sim, params.t_end, times + [params.t_end], on_output, {"snapshots": snapshots},
            progress=progress)
    # key the profiles by the requested times (the run reaches them to round-off)
    return {t: snapshots[min(snapshots, key=lambda k: abs(k - t))] for t in times + [params.t_end]}


def spec(params: PoiseuilleParameters) -> str:
    b, law = params.half_width, params.rheology
    G = params.rho * params.body_force
    times = ", ".join(f"{t:g}" for t in _times(params))
    return f"""\
## What to simulate

* Geometry: a plane channel |y| < b = {b:g} m between two no-slip walls, periodic (or
  infinitely long) along x.
* Material: rho = {params.rho:g} kg/m^3, Herschel-Bulkley tau_c = {law.tau_c:g} Pa,
  K = {law.K:g} Pa s^n, n = {law.n:g}; our SPH and FiPy regularise it (Papanastasiou,
  B = {law.B:g} s).
* Driving: a body force {params.body_force:g} m/s^2 along x (pressure-gradient equivalent
  G = {G:g} Pa/m); the flow starts from rest at t = 0 and is steady by t_end = {params.t_end:g} s.

## What to write

* `velocity_profile.csv`: u(y) across the channel at t = {times} s (the start-up) and at
  t_end = {params.t_end:g} s (ours: the mean u of the particles of each lattice row).

## How it is scored (MODEL = your model name; `--as sph`)

* `MODEL_steady_vs_regularised_l2` = sqrt(sum (u - u_reg)^2 / sum u_reg^2) at t_end over
  your points y, u_reg the steady profile of the regularised law
  (`analytic.regularised_poiseuille_velocity`); must be <= {sph_tolerances(params)[0]:g}.
* `MODEL_steady_vs_exact_hb_l2`: the same against the exact HB profile
  (`analytic.poiseuille_velocity`); must be <= {sph_tolerances(params)[0]:g} + the regularisation's own departure.
* `MODEL_startup_vs_fipy_l2`: the max over the sample times of the same norm against FiPy's
  regularised start-up (`analytic.startup_poiseuille`, {params.fipy_cells} cells), interpolated
  onto your y; must be <= {sph_tolerances(params)[1]:g}.
"""


def scales(params: PoiseuilleParameters) -> dict:
    """Height, speed and time scales: b, the exact (unregularised) centreline speed u_max, t_end."""
    from analytic import poiseuille_velocity

    u_max = float(poiseuille_velocity(0.0, G=params.rho * params.body_force, half_width=params.half_width,
                                      rheology=params.rheology.law()))
    return dict(height=params.half_width, speed=u_max, t_max=params.t_end)


CASE = Case(
    name="poiseuille-hb",
    title="HB plane Poiseuille start-up: SPH vs exact steady profile and FiPy transient",
    parameters=PoiseuilleParameters(),
    models=("analytic", "sph"),
    simulate=simulate,
    score=score,
    full_overrides=("dp=0.05",),
    convergence=(ConvergenceCheck(
        coarse=(("dp=0.2",),), refinement=2.0,
        metrics=("sph_steady_vs_regularised_l2", "sph_startup_vs_fipy_l2"), min_order=1.0,
        justification="measured with the defaults (the quadratic no-slip fit, K_b proportional to dp, "
                      "Wendland C4) 4.18 -> 0.72 % (steady) and 2.43 -> 0.62 % (start-up) from 10 to 20 "
                      "across: orders 2.5 and 2.0 (0.85 and 1.3 from 20 to 40 across, where the rows turn "
                      "0.2-0.5 % fast); with Wendland C2 2.3 and 2.0; with the linear mirror 1.6 and 1.4; "
                      "at least first order"),),
    tables=("velocity_profile",),
    roles=("sph",),
    spec=spec,
    scales=scales,
)


def run(params: PoiseuilleParameters, models, progress=False) -> CaseResult:
    """``CASE.run``: simulate the models, then score their tables."""
    return CASE.run(params, models, progress=progress)
