"""``viscous-lock``: the laboratory lock release of Birnbaum et al. (MVI_4776), horizontal bed.

Data: ``muddy_data/birnbaum2021_dambreak_MVI4776/front_position_MVI4776_enkf.csv`` (see
its SOURCE.md; cite the repository JanineBirnbaum18/3-phase-flow @ a53ea95 and the
paper): front distance downstream of the gate over 25 s of a 0.20 m x 0.084 m lock of
particle-laden corn syrup (rho 1391 kg/m^3) on a horizontal bed. Material: the authors'
EnKF fit of a Herschel-Bulkley law to this same curve, K = 15.61 Pa s^n, tau_y = 0.100
Pa, n = 1.041: *effective* values of an inertia-free lubrication model, which absorb
side-wall drag. Nearly Newtonian (Bingham number ~2e-4), Reynolds ~2 at the start.

Exact late-time reference: once the current is long and thin (x_N 3 lock lengths at
``similarity_from`` = 10 s), every model here must approach the similarity solution of a
power-law viscous gravity current (``analytic.viscous_current_front``; Huppert 1982 at
n = 1) with the case's K and n (tau_c left out: ~1 % of the bed stress at 25 s). The data
lie within 1.35 % of it over [10, 25] s (0.28 % at 25 s; derived ``data_vs_similarity``).
Drawn as model ``similarity``; ``sw1d_front_vs_similarity`` is asserted (sw1d converges to
it at first order: 5.73 / 2.85 / 1.51 / 0.85 % at dx = 4 / 2 / 1 / 0.5 mm), and
``sph_front_vs_similarity`` is reported where the SPH run reaches 10 s.

* ``sw1d``: MUSCL/HLL (``sw1d_scheme``; second order in smooth regions, first order at the
  front), exact HB bed stress, cell size dx = dp / sw1d_refinement; front = downstream
  face of the last cell deeper than ``front_threshold`` (0.1 mm by default).
  Compared: max over data times in [1 s, t_end] of |x_front - data| / data. The model
  guide ('Sources' 5) records what a first-order HLL solver with the exact bed stress achieved: the front
  overshoots the data by 5-14 % at dx = 2 mm and 2-7 % at dx = 1 mm, converging towards
  the data, and the threshold (0.1 vs 1 mm) moves it by a few percent. Ours, at dx = 4 / 2 /
  1 / 0.5 mm: MUSCL 5.24 / 2.22 / 2.35 / 2.91 % (bound 5 %), first order 30.1 / 17.0 /
  9.14 / 4.72 % (bound 11.4 % (dx / 1 mm)^0.9, along its measured order).
* ``sph``: the lock released in a tank (bed and back wall, gate removed after the damped
  start), regularised HB with B = ``rheology.B``, dp = 6 mm by default (462 particles),
  momentum eq. (14) and half the paper's viscous time step (``viscous_dt_factor`` =
  0.05): 7.5e3 steps per simulated second, 6-8 s of wall time per simulated second on
  2 shared cores (25 s: 150-190 s; at dp = 4 mm 28 s and at dp = 3 mm 78 s of wall per
  simulated second, measured over 0.35 s; ``benchmarks/viscous_lock_sph.py``). Compared
  with the data over two windows, each with its own metric: the slumping phase
  [``sph_compare_from``, ``sph_early_until``] = [0.3, 1] s (``sph_front_vs_data_early``) and
  [``sph_early_until``, ``sph_t_end``] (``sph_front_vs_data``; default and CI 3 s,
  ``report --full`` 25 s at dp = 6 mm). Their convergence (dp = 12 / 6 / 4 mm, to 3 s), with
  delta-SPH (``sph.density_diffusion = 0.1``, the default here): early 15.0 / 14.2 / 12.1 %,
  late 7.8 / 3.4 / 2.2 % (since sph2d's wall-moment floor, 2026-12-18; before it 14.9 / 14.1 /
  12.1 and 8.0 / 3.7 / 2.2 %); with the paper's eq. (11), before the floor: early 17.2 / 17.5 /
  15.6 / 13.4 % (3 mm too), late 6.8 / 2.4 / 3.0 / 4.4 %. The early lag shrinks only slowly with
  dp: most of it is the data's clock (see below; the SPH clock shifted by 0.08 s: 3.9 %). Measured at 6 mm to 25 s: max deviation 17.5 %
  at t = 0.34 s (the SPH front lags by up to 17.5 % over [0.3, 1] s, is within 2.4 % over
  [1, 3] s and leads by 1.8-4.4 % over [3, 10] s and 3.5-7.3 % over [10, 25] s). The
  early lag is not explained: the data's first sample is already 25 mm past the gate at
  t = 8.6 ms, so its t = 0 is probably not the SPH's instantaneous gate removal (the SPH
  front reaches 25 mm at ~0.085 s).
  Resolution and walls (eq. 14, factor 0.05, front at 3 s; data 0.272 m): the case's
  single-line walls give 0.277 / 0.269 / 0.267 m at dp = 6 / 4 / 3 mm (max deviation
  over [0.3, 3] s 17.5 / 15.6 / 13.4 %, all from the early lag); 3 layers of wall
  particles at dp with the Morris no-slip surface give 0.233 / 0.244 / 0.248 m (21.4 /
  17.2 / 16.9 %). The two wall models still differ by 7 % at 3 mm: the close match of the
  single line at 3 s is not evidence that its wall stress is right.

  Why these two departures. With the paper's set-up (eq. 12, 0.1 rho h^2 / eta, CFL 0.5)
  runs stopped unstable at t = 0.5-1.8 s, wherever the particles had become disordered
  (near the bed, mid-depth, the free surface; t and place change with any setting, even
  the output times). The failing particle oscillates in velocity with period two steps,
  growing ~3-7 % per step at constant density: a viscous time-step instability, not an
  acoustic one. sph2d's kick uses the predicted velocity v_n + dt/2 a_(n-1), which is
  stable for a viscous mode a = -lambda v only for lambda dt <= 1, half the range of
  an explicit Euler kick; the velocity Jacobian of eq. (12) measured along the run has
  max lambda dt = 1.04-1.12 (0.80 on the initial lattice) at the paper's step, 0.49-0.59
  with ``viscous_dt_factor`` = 0.05. Eq. (14) is softer (0.37-0.77 at 0.1, but at
  t = 10 s a complex wall-tip mode, lambda dt = 0.66 - 0.95i, grows 36 % per step;
  and the run to 25 s had one tip particle flung at 1.34 m/s at t = 4.7 s; at 0.05:
  0.29-0.40 at t = 5, 10, 20, 25 s and no particle faster than the slump's 0.48 m/s over
  25 s). Complex tip modes (t = 10 s at 0.1; t = 15 s at 0.05: z = 1.41 - 4.26i) depend
  on the finite-difference step (1e-4 m/s instead of 1e-6: z = 1.50 - 1.92i), so they
  are not linear modes; our reading, not proven: the tip is nearly at rest (max speed
  0.015 m/s at 15 s) where eta(gamma_dot) of eq. (16) with n > 1 is not differentiable
  (d eta / d gamma_dot ~ gamma_dot^(n - 2)). Eq. (14) is also the accurate viscous operator
  (eq. 12 under-estimates the shear Laplacian at h = 1.3 dp, see ``sph2d``): eq. (12)
  overshoots the data by 13.5 % at 3 s and the gap grows, eq. (14) by 1.8 %.
  CFL 0.25 gives the same step as ``viscous_dt_factor`` = 0.05 here (viscous-limited)
  and was stable too (eq. 12, to 1.5 s); Ma = 0.1, 3000 damped steps, gradient
  correction off, K_b x 4 or 3 wall layers with the no-slip surface did not cure eq. (12)
  at the paper's step (K_b / 4 let a particle through the bed).
  Guard: ``sph_max_speed`` asserts that no particle outruns the frictionless (Ritter)
  front speed 2 sqrt(g H) = 1.82 m/s; the unstable modes reached 2.5-9 m/s.

Tables: ``front`` (the data as model ``data``, the similarity front from 1 s as
``similarity``; sw1d at every step, since its metric
interpolates onto the data's times; SPH every 0.05 s), ``profiles`` (sw1d at 1, 5, 10 s and
t_end) and ``diagnostics`` (``max_speed_m_s``: the largest particle speed after the gate
opens, which ``sph_max_speed`` reads). An outside code is scored like ``sph`` or like
``sw1d``.
"""
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import muddy_data

from ..compare import Metric, max_relative_deviation
from ..parameters import ParameterSet, RheologyParameters, SPHNumerics, ViscousParameters, parameter
from .base import Case, CaseResult, ConvergenceCheck
from .common import GRAVITY, add_sw1d_run, caption, timed
from .flume import RectangularLock, Sampling, add_sph_samples, lock_walls, run_release, run_sw1d_flume
from .reference2d import OPENFOAM_REF, ensure_openfoam_references

__all__ = ["ViscousLockParameters", "CASE", "run", "simulate", "score", "load_front_data", "build_sph",
           "sph_output_times"]

DATASET = "birnbaum2021_dambreak_MVI4776"
"""The data set: a folder of the ``muddy_data`` package (see its SOURCE.md)."""
FRONT_FILE = "front_position_MVI4776_enkf.csv"

BIRNBAUM_FIT = RheologyParameters(tau_c=0.100, K=15.61, n=1.041, B=10.0)
"""EnKF posterior modes of Birnbaum et al. for MVI_4776 (SOURCE.md)."""


def load_front_data(path=None):
    """(time [s], front downstream of the gate [m]) of the measured MVI_4776 front.

    ``path`` defaults to the copy shipped in the ``muddy_data`` package (DATASET/FRONT_FILE,
    or the same file under ``$MUDDY_SHARED_DIR/data/`` when that variable is set; a
    missing or corrupted file raises ``muddy_data.DataFileError``).
    """
    text = (muddy_data.read_text(DATASET, FRONT_FILE) if path is None
            else Path(path).read_text(encoding="utf-8"))
    rows = muddy_data.csv_rows(text)
    return (np.array([float(r["time_s"]) for r in rows]),
            np.array([float(r["x_front_from_gate_m"]) for r in rows]))


@dataclass(frozen=True)
class ViscousLockParameters(ParameterSet):
    rho: float = parameter(1391.0, unit="kg/m3", minimum=1.0, maximum=1e5,
                           doc="suspension density (Birnbaum et al.)")
    rheology: RheologyParameters = parameter(BIRNBAUM_FIT, unit="-",
                                             doc="EnKF HB fit of Birnbaum et al.")
    reservoir_length: float = parameter(0.20, unit="m", minimum=0.0, maximum=100.0,
                                        exclusive_minimum=True, doc="lock length (rectangle)")
    gate_depth: float = parameter(0.084, unit="m", minimum=0.0, maximum=100.0,
                                  exclusive_minimum=True, doc="lock fill height")
    flume_length: float = parameter(0.8, unit="m", minimum=0.0, maximum=1e3, exclusive_minimum=True,
                                    doc="channel length downstream of the gate")
    t_end: float = parameter(25.0, unit="s", minimum=0.0, maximum=1e4, exclusive_minimum=True,
                             doc="end time of the sw1d run (data: 25 s)")
    dp: float = parameter(0.002, unit="m", minimum=0.0, maximum=0.1, exclusive_minimum=True,
                          doc="resolution: sw1d cell size x sw1d_refinement, SPH spacing x sph_coarsening")
    sw1d_refinement: int = parameter(1, unit="-", minimum=1, maximum=64,
                                     doc="sw1d cells per dp")
    sw1d_scheme: str = parameter("muscl", unit="-", choices=("first", "muscl"),
                                 doc="sw1d reconstruction")
    front_threshold: float = parameter(1e-4, unit="m", minimum=0.0, exclusive_minimum=True,
                                       doc="depth that defines the sw1d front")
    compare_from: float = parameter(1.0, unit="s", minimum=0.0, doc="start of the compared window")
    similarity_from: float = parameter(10.0, unit="s", minimum=0.0, exclusive_minimum=True,
                                       doc="start of the window compared with the lubrication similarity "
                                           "solution (x_N is 3 lock lengths at 10 s)")
    sph_coarsening: int = parameter(3, unit="-", minimum=1, maximum=20,
                                    doc="SPH spacing = dp * sph_coarsening")
    sph_t_end: float = parameter(3.0, unit="s", minimum=0.0, maximum=1e4, exclusive_minimum=True,
                                 doc="end time of the SPH run (~7.5e3 steps per simulated s at 6 mm)")
    sph_compare_from: float = parameter(0.3, unit="s", minimum=0.0,
                                        doc="start of the SPH compared windows")
    sph_early_until: float = parameter(1.0, unit="s", minimum=0.0, exclusive_minimum=True,
                                       doc="end of the SPH early (slumping) window, start of the late one")
    relax_steps: int = parameter(1000, unit="-", minimum=0, maximum=10**6,
                                 doc="SPH damped steps with the gate closed")
    momentum: str = parameter("eq14", unit="-", choices=("eq12", "eq14"),
                              doc="SPH momentum form (eq. 14 default, see module doc)")
    mach: float = parameter(0.2, unit="-", minimum=0.0, maximum=1.0, exclusive_minimum=True,
                            doc="SPH Mach number U_ref / c, U_ref = 2 sqrt(g H)")
    cfl: float = parameter(0.5, unit="-", minimum=0.0, maximum=1.0, exclusive_minimum=True,
                           doc="CFL number of eq. (19)")
    viscous_dt_factor: float = parameter(0.05, unit="-", minimum=0.0, maximum=1.0,
                                         exclusive_minimum=True,
                                         doc="eq. (19)'s viscous limit factor (paper 0.1; see module doc)")
    viscous: ViscousParameters = parameter(ViscousParameters(), unit="-",
                                           doc="SPH viscous integration (sph2d.implicit)")
    sph: SPHNumerics = parameter(SPHNumerics(density_diffusion=0.1), unit="-",
                                 doc="SPH walls and density diffusion. delta = 0.1 by default (measured at "
                                     "dp = 12 / 6 / 4 mm: front vs data over [1, 3] s 7.8 / 3.4 / 2.2 %, "
                                     "[0.3, 1] s 15.0 / 14.2 / 12.1 %; the paper's eq. 11, before the "
                                     "wall-moment floor: 6.8 / 2.4 / 3.0 % and 17.2 / 17.5 / 15.6 %); "
                                     "sph.density_diffusion=0 gives the paper's")

    def check_consistency(self):
        if self.compare_from >= self.t_end:
            raise ValueError(f"compare_from = {self.compare_from:g} s must be before t_end = {self.t_end:g} s")
        if self.similarity_from >= self.t_end:
            raise ValueError(f"similarity_from = {self.similarity_from:g} s must be before t_end = {self.t_end:g} s")
        if self.sph_compare_from >= self.sph_t_end:
            raise ValueError(f"sph_compare_from = {self.sph_compare_from:g} s must be before "
                             f"sph_t_end = {self.sph_t_end:g} s")
        if self.sph_compare_from >= self.sph_early_until:
            raise ValueError(f"sph_compare_from = {self.sph_compare_from:g} s must be before "
                             f"sph_early_until = {self.sph_early_until:g} s")


def simulate(params: ViscousLockParameters, models, progress=False) -> CaseResult:
    result = CaseResult()
    if "analytic" in models:  # the measurement is the reference of this case
        result.add_model("analytic")
        t_data, x_data = load_front_data()
        keep = t_data <= params.t_end
        result.table("front").extend("data", t_data[keep], x_data[keep])
        t_similarity = np.linspace(SIMILARITY_DRAWN_FROM, params.t_end, 200)
        result.table("front").extend("similarity", t_similarity, similarity_front(params, t_similarity))
    if "sw1d" in models:
        result.add_model("sw1d", "sw1d", "sw1d")
        dx = params.dp / params.sw1d_refinement
        with timed(result, "sw1d"):
            sw = _run_sw1d(params, dx, progress)
        add_sw1d_run(result, "sw1d", sw, n_samples=500, front_every_step=True)
    if "sph" in models:
        result.add_model("sph", "sph", "sph")
        with timed(result, "sph"):
            _run_sph(params, result, progress)
    return result


def similarity_front(params: ViscousLockParameters, t):
    """Front downstream of the gate [m] of the lubrication similarity solution
    (:func:`analytic.viscous_current_front`) for the lock's volume and the case's K and n;
    the yield stress is left out (tau_c / (rho g h |h_x|) ~ 1 % at 25 s)."""
    from analytic import power_law, viscous_current_front

    law = params.rheology
    volume = params.reservoir_length * params.gate_depth
    return viscous_current_front(t, volume=volume, rho=params.rho, rheology=power_law(law.K, law.n),
                                 g=GRAVITY) - params.reservoir_length


def _similarity_reference(params, t_data):
    """The data's times in [similarity_from, t_end] and the similarity front there."""
    t_reference = t_data[(t_data >= params.similarity_from) & (t_data <= params.t_end)]
    return t_reference, similarity_front(params, t_reference)


def score(params: ViscousLockParameters, result: CaseResult) -> CaseResult:
    t_data, x_data = load_front_data()
    t_similarity, x_similarity = _similarity_reference(params, t_data)
    if t_similarity.size:  # the data against the late-time limit (1.35 %, 0.28 % at 25 s): no model's metric
        result.derived["data_vs_similarity"] = max_relative_deviation(t_data, x_data, t_similarity, x_similarity)
    for label in result.labels("sw1d"):
        dx = params.dp / params.sw1d_refinement
        front_times, front_positions = result.series("front", label, "t", "x_front")
        if front_times.size == 0:
            result.missing(label, f"{label}_front_vs_data", "no front.csv rows")
            continue
        deviation = max_relative_deviation(front_times, front_positions, t_data, x_data,
                                           t_min=params.compare_from, t_max=params.t_end)
        result.derived[f"{label}_front_t_end_m"] = float(front_positions[-1])
        result.add_metric(Metric(
            f"{label}_front_vs_data", deviation, _sw1d_tolerance(params.sw1d_scheme, dx), "-",
            f"max |x_front - data| / data over t in [{params.compare_from:g}, {params.t_end:g}] s, "
            f"dx = {1e3 * dx:g} mm, {params.sw1d_scheme}, threshold {1e3 * params.front_threshold:g} mm",
            "the rheology is the authors' fit to this curve with a lubrication model. Measured "
            "(--models analytic,sw1d --dp 0.004 / 0.002 / 0.001 / 0.0005): MUSCL 5.24 / 2.22 / 2.35 / "
            "2.91 % (the data are not the model's exact solution: the distance stays at 2-3 %), "
            "bound 5 %; first order 30.1 / 17.0 / 9.14 / 4.72 % (order 0.8 / 0.9 / 0.95, the front "
            "ahead), bound 11.4 % (dx / 1 mm)^0.9: the 1 mm value and a quarter, along the measured "
            "order. The first-order HLL of the model guide ('Sources' 5: 5-14 % at 2 mm, 2-7 % at 1 mm) is another solver", bound="regression"),
            model=label)
        if t_similarity.size:
            result.add_metric(Metric(
                f"{label}_front_vs_similarity",
                max_relative_deviation(front_times, front_positions, t_similarity, x_similarity),
                SW1D_SIMILARITY_TOLERANCE, "-",
                f"max |x_front - x_N| / x_N over the data's times in [{params.similarity_from:g}, "
                f"{params.t_end:g}] s, x_N the lubrication similarity front, dx = {1e3 * dx:g} mm",
                SW1D_SIMILARITY_JUSTIFICATION,
                asserted=params.sw1d_scheme == "muscl" and dx <= SW1D_SIMILARITY_MAX_DX, bound="regression"), model=label)
    for label in result.labels("sph"):
        t_sph, x_sph = result.series("front", label, "t", "x_front")
        max_speed = result.diagnostic(label, "max_speed_m_s")
        if max_speed is None:
            result.missing(label, f"{label}_max_speed", "no diagnostics.csv quantity max_speed_m_s", optional=True)
        else:
            result.derived[f"{label}_max_speed_m_s"] = max_speed
            speed = max_speed / (2.0 * math.sqrt(GRAVITY * params.gate_depth))
            result.add_metric(Metric(
                f"{label}_max_speed", speed, 1.0, "-",
                "max particle speed after the gate opens / 2 sqrt(g H) (Ritter's frictionless front "
                "speed, an upper bound for any physical velocity of this dam break)",
                "the viscous period-two instability of eq. (12) at the paper's step threw particles "
                "at 2.5-9 m/s (1.4-5x the bound) before the run stopped; the physical maximum here is "
                "~0.5 m/s"), model=label)
        if t_sph.size == 0:
            result.missing(label, f"{label}_front_vs_data_early", "no front.csv rows")
            if params.sph_t_end > params.sph_early_until:
                result.missing(label, f"{label}_front_vs_data", "no front.csv rows")
            continue
        early_end = min(params.sph_early_until, params.sph_t_end)
        deviation = max_relative_deviation(t_sph, x_sph, t_data, x_data,
                                           t_min=params.sph_compare_from, t_max=early_end)
        result.add_metric(Metric(
            f"{label}_front_vs_data_early", deviation, SPH_EARLY_TOLERANCE, "-",
            f"max |x_front(SPH) - data| / data over t in [{params.sph_compare_from:g}, "
            f"{early_end:g}] s (the slumping phase), dp = {1e3 * params.dp * params.sph_coarsening:g} mm",
            SPH_EARLY_JUSTIFICATION, bound="regression"), model=label)
        reached = t_similarity <= params.sph_t_end
        t_late, x_late = t_similarity[reached], x_similarity[reached]
        if t_late.size:
            result.add_metric(Metric(
                f"{label}_front_vs_similarity", max_relative_deviation(t_sph, x_sph, t_late, x_late),
                SPH_LATE_TOLERANCE, "-",
                f"max |x_front(SPH) - x_N| / x_N over the data's times in [{params.similarity_from:g}, "
                f"{params.sph_t_end:g}] s, x_N the lubrication similarity front, "
                f"dp = {1e3 * params.dp * params.sph_coarsening:g} mm",
                SPH_SIMILARITY_JUSTIFICATION, asserted=False), model=label)
        if params.sph_t_end > params.sph_early_until:
            deviation = max_relative_deviation(t_sph, x_sph, t_data, x_data,
                                               t_min=params.sph_early_until, t_max=params.sph_t_end)
            result.add_metric(Metric(
                f"{label}_front_vs_data", deviation, SPH_LATE_TOLERANCE, "-",
                f"max |x_front(SPH) - data| / data over t in [{params.sph_early_until:g}, "
                f"{params.sph_t_end:g}] s, dp = {1e3 * params.dp * params.sph_coarsening:g} mm",
                SPH_LATE_JUSTIFICATION), model=label)

    if result.labels("sph"):
        _openfoam_metrics(params, result, t_data, x_data, t_similarity, x_similarity)
    text = caption("viscous-lock", params, result.models)

    def draw_front(path):
        from ..plots import plot_front
        plot_front(path, result.table("front"), text,
                   title="viscous lock release (Birnbaum MVI_4776): front downstream of the gate")

    def draw_profiles(path):
        from ..plots import plot_profiles
        plot_profiles(path, result.table("profiles"), text, x_label="x from the gate [m]")

    result.figures.update(front=draw_front, profiles=draw_profiles)
    return result


OPENFOAM_PHYSICS = ("rho", "rheology.tau_c", "rheology.K", "rheology.n", "rheology.B", "reservoir_length",
                    "gate_depth")
"""The parameters a stored interFoam run must share with a run to be its reference."""


def _openfoam_metrics(params, result, t_data, x_data, t_similarity, x_similarity):
    """SPH's front against the stored interFoam run over SPH's window, and interFoam's against the
    data over [1 s, t_end] and the similarity front: a 2D Navier-Stokes code on the experiment."""
    if not ensure_openfoam_references(result, "viscous-lock", params, OPENFOAM_PHYSICS, params.t_end,
                                      "_vs_openfoam_front"):
        return
    t_o, x_o = result.series("front", OPENFOAM_REF, "t", "x_front")
    cell = result.derived[f"{OPENFOAM_REF}_cell_m"]
    for label in result.labels("sph"):
        t_s, x_s = result.series("front", label, "t", "x_front")
        value = max_relative_deviation(t_s, x_s, t_o, x_o, t_min=params.sph_early_until,
                                       t_max=params.sph_t_end) if t_s.size else math.nan
        result.add_metric(Metric(
            f"{label}_vs_openfoam_front", value, SPH_LATE_TOLERANCE, "-",
            f"max |x_front(SPH) - x_front(interFoam)| / x_front(interFoam) over t in [{params.sph_early_until:g}, "
            f"{params.sph_t_end:g}] s, interFoam at {1e3 * cell:g} mm cells (stored)",
            "two 2D models of the same flow; the 5 % SPH is held to against the data"), model=label)
    result.add_metric(Metric(
        f"{OPENFOAM_REF}_front_vs_data", max_relative_deviation(t_o, x_o, t_data, x_data, t_min=params.sph_early_until,
                                                                 t_max=params.t_end), 0.065, "-",
        f"max |x_front(interFoam) - data| / data over t in [{params.sph_early_until:g}, {params.t_end:g}] s",
        "a 2D Navier-Stokes code with the authors' HB fit on their experiment: measured 7.08 / 5.72 % at 6 / 3 "
        "mm cells (2026-12-24), first order towards ~4.3 %; SPH at dp = 2 mm 4.21 %, sw1d 2.2 %",
        bound="regression"), model=OPENFOAM_REF)
    if t_similarity.size:
        result.add_metric(Metric(
            f"{OPENFOAM_REF}_front_vs_similarity", max_relative_deviation(t_o, x_o, t_similarity, x_similarity),
            SPH_LATE_TOLERANCE, "-",
            f"max |x_front(interFoam) - x_N| / x_N over the data's times in [{params.similarity_from:g}, "
            f"{params.t_end:g}] s", "the late-time limit every model of the flow must approach (informational)",
            asserted=False), model=OPENFOAM_REF)


SPH_EARLY_TOLERANCE = 0.16
SPH_EARLY_JUSTIFICATION = (
    "measured (benchmarks/sph_convergence.py viscous-lock --set sph_coarsening=1 --models analytic,sph) "
    "with delta = 0.1: 15.0 / 14.2 / 12.1 % at dp = 12 / 6 / 4 mm (14.9 / 14.1 / 12.1 % before sph2d's "
    "wall-moment floor); the paper's eq. 11, before it: 17.2 / 17.5 / 15.6 / 13.4 % at 12 / 6 / 4 / 3 mm. "
    "The SPH front lags throughout [0.3, 0.7] s and the lag shrinks only slowly with dp: most of it is the clock. The data's first sample is already 25 mm past the gate at "
    "t = 8.6 ms, which the SPH front (gate removed at once) reaches at ~0.09 s; with the SPH clock "
    "shifted by 0.08 s this window is within 3.9 % (dp = 6 mm, paper's eq. 11). 16 % at dp = 6 mm (CI)")
SPH_LATE_TOLERANCE = 0.05
SPH_LATE_JUSTIFICATION = (
    "issue 15's target. Measured over [1, 3] s with delta = 0.1: 7.8 / 3.4 / 2.2 % at dp = 12 / 6 / 4 mm "
    "(order 1.2 then 1.1, asserted in CI between 12 and 6 mm; before sph2d's wall-moment floor 8.0 / 3.7 "
    "/ 2.2 %); the paper's eq. 11, before the floor: 6.8 / 2.4 / 3.0 / 4.4 % at 12 / 6 / 4 / 3 mm (not "
    "monotone). The SPH front runs ahead of the data after 1 s, "
    "more and more: at dp = 6 mm to 25 s (report --full) +4.4 / +6.0 / +8.9 % at 5 / 10 / 25 s, so "
    "over [1, 25] s this metric is 8.9 % and fails; at dp = 4 mm +2.4 / +4.0 / +7.4 % (7.4 % over [1, 25] s: "
    "falling, order ~0.45). With implicit viscosity (viscous.integration=implicit, to 25 s): 8.85 / "
    "7.39 / 5.92 % at dp = 6 / 4 / 3 mm (9.01 / 7.46 / 5.98 % before the wall-moment floor, which also "
    "ended a particle flung at 6 and 4 mm) and 4.21 % at 2 mm (4.08 % before it), so the target is met "
    "at 2 mm (1,604 s of wall; the worst there -4.2 % at 2.64 s, +2.2 % at 20 s). The walls decide "
    "its sign: on Adami dummy walls "
    "(a resolved no-slip bed; sph.wall_model=dummy, eq. 11 alone) at dp = 6 mm the front lags instead, "
    "by 3.6-5.2 % from 1.5 to 25 s (6.9 % over [1, 25] s): the late layer, ~5 particles thick, slips "
    "on the paper's wall and is over-braked on 3 dummy rows, and the data lie between the two")


SIMILARITY_DRAWN_FROM = 1.0  # [s] the similarity front is drawn from here (compared from similarity_from)
SW1D_SIMILARITY_TOLERANCE = 0.04
SW1D_SIMILARITY_MAX_DX = 2.0e-3  # [m] asserted for MUSCL at dx up to this
SW1D_SIMILARITY_JUSTIFICATION = (
    "an exact solution of the late-time physics: at small Reynolds number the shallow-water momentum "
    "balance g h h_x = -tau_b / rho with the exact HB bed stress is the lubrication flux of the similarity "
    "solution. Measured with MUSCL over [10, 25] s: 5.73 / 2.85 / 1.51 / 0.85 % at dx = 4 / 2 / 1 / "
    "0.5 mm (first order, the order asserted beside it; the front is always ahead); with tau_c = 0.1 Pa "
    "left out of sw1d too, 3.0 % at 2 mm. First order: 17.4 / 9.5 % at 2 / 1 mm (not asserted). 4 % at "
    "dx <= 2 mm (CI: the measured 2.85 % and a quarter of it), asserted for MUSCL there")
SPH_SIMILARITY_JUSTIFICATION = (
    "informational (the CI run stops at 3 s): issue 15's 5 % target against the exact late-time limit. "
    "Measured to 25 s (--set sph_coarsening=6 / 3 / 2 --set sph_t_end=25): 9.84 / 9.18 / 7.73 % at "
    "dp = 12 / 6 / 4 mm (order 0.4 from 6 to 4 mm; 647 s of wall at 4 mm), the front always ahead, at "
    "6 and 4 mm most at 25 s (at 10 s 9.8 / 7.3 / 5.3 %). The data lie within 1.35 % of x_N, so this is "
    "SPH's error, not the measurement's: the late layer (28 mm deep at the wall at 25 s, 4.6 particles "
    "at 6 mm) slips on the paper's wall and needs a finer dp. With implicit viscosity "
    "(viscous.integration=implicit), with sph2d's wall-moment floor: 9.16 / 7.70 / 6.23 / 3.40 % at dp = "
    "6 / 4 / 3 / 2 mm (order 0.43 / 0.74 / 1.49; before the floor 9.33 / 7.77 / 6.30 / 3.38 %), within "
    "5 % at 2 mm")


FIRST_ORDER_BOUND_AT_1MM = 0.114
"""sw1d first-order front vs the data at dx = 1 mm: the measured 9.14 % and a quarter."""
FIRST_ORDER_ORDER = 0.9
"""The first-order front's measured convergence order (0.8 / 0.9 / 0.95 from 4 to 0.5 mm)."""


def _sw1d_tolerance(scheme, dx):
    """Bound on sw1d's front vs the data: 5 % with MUSCL (2.2-2.9 % at dx <= 2 mm); first order
    FIRST_ORDER_BOUND_AT_1MM (dx / 1 mm)^FIRST_ORDER_ORDER (measured 30.1 / 17.0 / 9.14 /
    4.72 % at 4 / 2 / 1 / 0.5 mm against bounds 39.7 / 21.3 / 11.4 / 6.1 %)."""
    if scheme == "muscl":
        return 0.05
    return FIRST_ORDER_BOUND_AT_1MM * (dx / 1e-3) ** FIRST_ORDER_ORDER


def _run_sw1d(params, dx, progress):
    from sw1d import Grid

    x_min = -params.reservoir_length
    n_cells = int(round((params.flume_length - x_min) / dx))
    times = [t for t in (1.0, 5.0, 10.0, params.t_end) if t <= params.t_end]
    lock = RectangularLock(params.reservoir_length, params.gate_depth)
    return run_sw1d_flume(lock, grid=Grid(x_min, params.flume_length, n_cells), rho=params.rho,
                          friction_law=params.rheology.law(), friction_method="exact",
                          scheme=params.sw1d_scheme, t_end=params.t_end, output_times=sorted(set(times)),
                          front_threshold=params.front_threshold, progress=progress)


def build_sph(params: ViscousLockParameters):
    """(SPHParameters, fluid positions, walls) of the lock in its tank, gate closed.

    Fluid: cell-centred lattice of spacing dp = params.dp * sph_coarsening filling the
    lock [-L, 0] x [0, H]. Walls: single lines of boundary particles at dp/3 (the paper's):
    the bed (y = 0, from the back wall to the channel end), the back wall and the gate
    (x = -L - dp/2 and x = dp/2, 1.5 H high; :func:`~verification.cases.flume.lock_walls`).
    Sound speed c = U_ref / mach with U_ref = 2 sqrt(g H); K_b = g H (eq. 18).
    """
    from sph2d import SPHParameters
    from sph2d.cases import lattice_in_box

    dp = params.dp * params.sph_coarsening
    length, depth = params.reservoir_length, params.gate_depth
    fluid = lattice_in_box(-length, 0.0, 0.0, depth, dp)
    walls = lock_walls(dp, length, depth, params.flume_length, params.sph, back_x=-length - dp / 2, gate_x=dp / 2)
    margin = 10 * dp
    sph = SPHParameters(dp=dp, rho0=params.rho, rheology=params.rheology.law(), B=params.rheology.B,
                        u_ref=2.0 * math.sqrt(GRAVITY * depth), mach=params.mach,
                        gravity=(0.0, -GRAVITY), momentum=params.momentum, cfl=params.cfl,
                        viscous_dt_factor=params.viscous_dt_factor,
                        boundary_stiffness=GRAVITY * depth, **params.viscous.sph_options(),
                        **params.sph.sph_options(),
                        domain=(-length - margin, params.flume_length + margin, -margin,
                                2 * depth + margin))
    return sph, fluid, walls


def sph_output_times(params: ViscousLockParameters):
    """Front sampling times [s]: every 0.05 s (at least 51 samples) from 0 to sph_t_end."""
    n = max(51, int(round(params.sph_t_end / 0.05)) + 1)
    return np.linspace(0.0, params.sph_t_end, n).tolist()


def _run_sph(params, result, progress):
    from .flume import damped_start

    sph, fluid, walls = build_sph(params)
    sim, _, _ = damped_start(sph, fluid, walls, params.relax_steps)
    samples = run_release("sph", sim, params.sph_t_end, sph_output_times(params),
                          Sampling(sph.dp, front=True), progress=progress)
    add_sph_samples(result, "sph", samples)
    max_speed = float(sim.diagnostics["max_speed"].max())
    result.add_diagnostic("sph", "max_speed_m_s", max_speed)
    result.derived.update(sph_dp_m=sph.dp, sph_fluid_particles=int(fluid.shape[0]),
                          sph_steps=int(sim.step_count), sph_max_speed_m_s=max_speed)


def spec(params: ViscousLockParameters) -> str:
    law = params.rheology
    return f"""\
## What to simulate

* Geometry: a horizontal bed; a rectangular lock x in [-{params.reservoir_length:g}, 0] m, y in
  [0, {params.gate_depth:g}] m behind a gate at x = 0 (a wall at x = -{params.reservoir_length:g} m), a dry
  channel {params.flume_length:g} m long downstream (open end); gravity (0, -{GRAVITY:g}) m/s^2.
* Material: rho = {params.rho:g} kg/m^3, Herschel-Bulkley tau_c = {law.tau_c:g} Pa, K = {law.K:g} Pa s^n,
  n = {law.n:g} (Birnbaum et al.'s EnKF fit; our SPH regularises it with B = {law.B:g} s).
* Initial state: the lock at rest; the gate disappears at t = 0.
* Run to t_end = {params.t_end:g} s (a depth-averaged code) or sph_t_end = {params.sph_t_end:g} s
  (a 2D code; the data go to 25 s).

## What to write

* `front.csv`: x_front(t), the distance of the front downstream of the gate, densely enough
  to be linearly interpolated onto the data's times (ours: sw1d every step, SPH every 0.05 s).
  Sph-like: the edge of the layer one particle thick; sw1d-like: the downstream face of
  the last cell deeper than front_threshold = {1e3 * params.front_threshold:g} mm.
* `diagnostics.csv` (sph-like, optional): `max_speed_m_s`, the largest particle (or
  cell) speed at any time after the gate opens.
* `profiles.csv` (optional, drawn only).

## How it is scored (MODEL = your model name)

The data: the measured front of MVI_4776 (`muddy_data/birnbaum2021_dambreak_MVI4776`),
749 samples over 25 s.

`--as sph` (particle spacing dp = dp x sph_coarsening = {1e3 * params.dp * params.sph_coarsening:g} mm):
* `MODEL_max_speed` = max_speed_m_s / (2 sqrt(g H)); must be <= 1.
* `MODEL_front_vs_data_early` = max over the data times in [{params.sph_compare_from:g},
  {min(params.sph_early_until, params.sph_t_end):g}] s of |x_front(t) - data| / data (your front linearly
  interpolated); must be <= {SPH_EARLY_TOLERANCE:g}.
* `MODEL_front_vs_data`: the same over [{params.sph_early_until:g}, {params.sph_t_end:g}] s (only where
  sph_t_end > {params.sph_early_until:g} s); must be <= {SPH_LATE_TOLERANCE:g}.
* `MODEL_vs_openfoam_front`: the same window against the stored interFoam run's front (a 2D
  Navier-Stokes reference shipped with the package, where one was run at these physical
  parameters); must be <= {SPH_LATE_TOLERANCE:g}. The reference's own, against the data over
  [{params.sph_early_until:g}, {params.t_end:g}] s and the similarity front: `MODEL_front_vs_data` and
  `MODEL_front_vs_similarity` for MODEL = openfoam-ref.

* `MODEL_front_vs_similarity` (informational): max over the data's times in
  [{params.similarity_from:g}, sph_t_end] s of |x_front(t) - x_N(t)| / x_N(t), x_N the
  lubrication similarity front (below); only where sph_t_end >= {params.similarity_from:g} s.

`--as sw1d` (cell size dx = dp / sw1d_refinement = {1e3 * params.dp / params.sw1d_refinement:g} mm):
* `MODEL_front_vs_data`: the same over [{params.compare_from:g}, {params.t_end:g}] s; must be <= 0.05
  (sw1d_scheme = muscl; first order: {FIRST_ORDER_BOUND_AT_1MM:g} (dx / 1 mm)^{FIRST_ORDER_ORDER:g}).
* `MODEL_front_vs_similarity`: max over the data's times in [{params.similarity_from:g}, {params.t_end:g}] s
  of |x_front(t) - x_N(t)| / x_N(t); must be <= {SW1D_SIMILARITY_TOLERANCE:g} (asserted for MUSCL at
  dx <= {1e3 * SW1D_SIMILARITY_MAX_DX:g} mm).

x_N(t): the similarity solution of a power-law viscous gravity current (lubrication, no
inertia) of volume {params.reservoir_length:g} x {params.gate_depth:g} m^2 with K = {params.rheology.K:g} Pa s^n,
n = {params.rheology.n:g}, tau_c left out (`analytic.viscous_current_front`, Huppert 1982 at n = 1),
less the lock length {params.reservoir_length:g} m: the late-time limit of the physics. Drawn as
model `similarity`; the data lie within 1.35 % of it over [10, 25] s (case.json's derived
`data_vs_similarity`).
"""


def scales(params: ViscousLockParameters) -> dict:
    return dict(length=params.reservoir_length + params.flume_length, depth=params.gate_depth,
                speed=2.0 * math.sqrt(GRAVITY * params.gate_depth), t_max=max(params.t_end, params.sph_t_end))


CASE = Case(
    name="viscous-lock",
    title="laboratory lock release of particle-laden syrup (Birnbaum MVI_4776) vs sw1d and SPH",
    parameters=ViscousLockParameters(),
    models=("analytic", "sw1d", "sph"),
    simulate=simulate,
    score=score,
    convergence=(ConvergenceCheck(
        coarse=(("sph_coarsening=6",),), refinement=2.0, metrics=("sph_front_vs_data",), min_order=0.5,
        justification="measured with delta = 0.1 over [1, 3] s: 7.8 -> 3.4 % from dp = 12 to 6 mm (order "
                      "1.2; 8.0 -> 3.7 %, order 1.1, before sph2d's wall-moment floor), 2.2 % at 4 mm"),
        ConvergenceCheck(
            coarse=(("dp=0.004",),), refinement=2.0, metrics=("sw1d_front_vs_similarity",), min_order=0.8,
            models=("analytic", "sw1d"),
            justification="measured (MUSCL, [10, 25] s): 5.73 / 2.85 / 1.51 / 0.85 % at dx = 4 / 2 / 1 / 0.5 mm "
                          "(order 1.0, 0.9, 0.8: first order at the front)")),
    full_overrides=("dp=0.001", "sph_coarsening=6", "sph_t_end=25.0"),
    tables=("front", "profiles", "diagnostics"),
    roles=("sph", "sw1d"),
    spec=spec,
    scales=scales,
)


def run(params: ViscousLockParameters, models, progress=False) -> CaseResult:
    """``CASE.run``: simulate the models, then score their tables."""
    return CASE.run(params, models, progress=progress)
