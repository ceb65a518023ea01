"""``open-channel-hb``: uniform Herschel-Bulkley flow of a layer down a wide incline.

Exact (``analytic``): ``open_channel_velocity`` (plug of thickness tau_c/(rho g sin(theta))
at the top, sheared layer below) and ``open_channel_discharge``; the regularised steady
profile SPH solves (``regularised_open_channel_velocity``) and its start-up from rest
(``startup_open_channel``, FiPy).

Defaults: a unit-scaled problem (SI), rho = 1 kg/m^3, ``depth`` = 1 m, slope
10.25 % (g sin(theta) = 1.00 m/s^2), tau_c = 0.3 Pa, K = 0.5 Pa s^n, n = 0.5, B = 10 s:
the driving stress profile is that of the ``poiseuille-hb`` case (a free surface is a
symmetry plane of the channel), so both cases exercise the same rheology range with
and without a free surface. (Material A itself is a poor choice for a steady SPH layer:
2 cm of it flows at ~4 m/s while its viscous time step is below 1e-6 s.)

* ``sw1d``: a long channel at uniform depth, started from rest with transmissive ends;
  far from the ends the flow stays uniform and accelerates until the exact HB bed stress
  balances the gravity drive, so the mid-channel discharge at t_end must equal
  ``open_channel_discharge(depth)`` (no spatial error in a uniform state; only the
  friction inversion's convergence and the approach to the terminal velocity).
* ``sph``: a periodic layer ``depth`` thick (``depth / dp`` particles) on a bed of 3 rows of
  wall particles (sph2d's Morris no-slip walls, as in ``sph2d.cases.poiseuille_channel``),
  free surface on top, gravity (g sin(theta), -g cos(theta)), started from rest; row-mean
  velocities vs FiPy during the start-up and vs the steady profiles at t_end, and the
  discharge sum(u_row dp) vs the regularised steady discharge (4.2 % above the exact HB one).

The SPH discretisation: eq. (14), 20 layers, the Wendland C2 kernel at h = 2 dp (``h_factor``,
a departure from the paper's 1.3), on 3 wall rows at dp below the bed, z = 0, periodic over 14
dp. By default the rows are Adami et al.'s (2012) dummy particles (``sph.wall_model =
"dummy"``, a departure from the paper: pressure and velocity extrapolated from the fluid,
no-slip through the mirrored velocity, which here continues a linear shear exactly through the
bed surface: ``sph.dummy_mirror = "linear"``, see ``sph2d.boundaries.dummy_wall_fields``). The
damped start begins at the hydrostatic densities (``sph.initial_density = "hydrostatic"``, a
departure, ``sph2d.cases.hydrostatic_densities``). Measured (relative L2 steady / discharge
against the regularised discharge / start-up, ``python -m verification run open-channel-hb --dp
D``): 7.5 / 7.4 / 5.1 % at 10 layers (the support, 4 dp, is 40 % of the layer), 1.22 / 1.18 /
0.87 % at 20, 1.24 / 1.21 / 0.97 % at 40: steady-profile order 2.6 from 10 to 20, then a
plateau of 1.2 %, an error that does not fall with dp at a fixed h / dp (its cause is not
measured; the kernel's truncation at the free surface and the particle arrangement are
candidates; SPH converges only as h / dp grows too). At h = 1.3 dp (``h_factor = 1.3``): 2.3 /
2.1 / 2.2 %, 1.3 / 1.2 / 3.1 %, 2.2 / 2.2 / 3.3 %, not monotone: the rows slide past each
other, and the kernel sums of a lattice at h = 1.3 dp change with the rows' offset, an error of
~2-3 % fixed in dp (the same layer with a Newtonian fluid runs up to 2.8 % ahead of its
start-up at 10 layers with h = 1.3 dp, within 0.8 % of it with h = 2 dp; steady it is within
0.6 %). The regularised discharge is 4.2 % above the exact HB one (eq. 16 at B = 10 s): a model
difference, not an SPH error. From rho0 (``sph.initial_density = "reference"``, the paper's
start; h = 1.3 dp) the 1000 damped steps cover 0.06 / 0.03 s of pseudo-time at 20 / 40 layers
(the explicit viscous step binds), less than the layer's acoustic period 4 H / c = 0.13 s: the
layer starts under-compressed and breathes at up to 0.06 m/s, its strain rate picks up the
breathing's dw/dz and the regularised viscosity falls, so the start-up error grew with
resolution: 5.4 / 1.9 / 1.3 % steady, -5.6 / -2.0 / -1.6 % discharge, 3.2 / 3.7 / 7.9 %
start-up (the layer 7 % fast at t = 0.5 s at 40 layers). With the cubic spline (``kernel =
"cubic_spline"``, the default until the Wendland kernel was measured better; from rho0 at h =
1.3 dp, and here and below the discharge against the exact HB one): 7.8 / 3.3 / 16.3 %, 5.1 /
1.4 / 12.1 %, 3.9 / 0.19 / 9.2 % (orders 0.60 and 0.39). With the cubic spline and Adami's own
mirror (``sph.dummy_mirror = "adami"``; ``python benchmarks/sph_convergence.py open-channel-hb
--dps 0.1,0.05,0.025 --configs dummy-adami,paper --set kernel=cubic_spline --set h_factor=1.3
--set sph.initial_density=reference``): 8.5 / 3.8 / 16.8 %, 5.5 / 1.6 / 12.4 %, 3.8 / 0.04 /
9.3 % (orders 0.62 and 0.54). With poiseuille-hb's Morris rows and the cubic spline
(``sph.wall_model = "repulsive"``: the rows carry
the Morris no-slip factor, the fluid is held by eq. 18): 16.0 / 12.1 / 21.0 % at 10 layers,
8.3 / 5.0 / 12.6 % at 20, 5.9 / 2.6 / 9.3 % at 40: it converges too, slower (orders ~0.5-1).
The rest of this paragraph is about the Morris rows. SPH is slow everywhere (40
layers, steady: the bed row at 0.46 of the regularised velocity, the layer above at
0.88-0.95; start-up at t = 1-2 s 0.90-0.93 of FiPy). The same layer with a Newtonian
fluid (eta = 3 Pa s) is within 2.95 % of the exact profile at 20 layers, its bed row +12 %
(``test_open_channel_newtonian_layer_has_no_slip_at_the_bed``), so the slow HB layer comes
from the HB law near the wall (steep, shear-thinning bed layer), as in poiseuille-hb at 20
across (3.8 %), here with a free surface. (Until this was found, the bed wall had lost its
no-slip surface, so the rows acted as zero-velocity particles below the bed, the bed row
slid, and that error cancelled most of the slow-layer error: 2.8 / 0.8 / 9.6 % at 20 layers,
not converging.) The paper's
discretisation (eq. 12 and the single wall line at dp/3: ``momentum=eq12
sph_wall_layers=0``) does not converge: 10.1 / 2.3 / 17.8 % at 10 layers, 13.7 / 15.0 /
7.8 % at 20. Two errors of opposite sign: the single line drags the bed row to half the
regularised velocity (an O(dp) effect: it dominates at 10 layers, where every row is
slow), and eq. (12)'s Cleary viscous term under-estimates a shear Laplacian by a factor
~0.81 at h = 1.3 dp that does not shrink with dp (``sph2d`` package doc), so the sheared
rows over-shear and the plug overshoots by 14 % at 20 layers. That failure is a strict
xfail in ``verification/test_cases.py``; eq. (14) on the single line is worse (25 / 21 /
25 % at 10 layers: the single line's wall term, see laigle-a).

Tables: ``velocity_profile`` (``model,t,y,u``, y = z the height above the bed) and
``discharge`` (``model,t,x,q``: sw1d's q at mid-channel at sw1d_t_end). An outside code is
scored like ``sph`` (a code resolving the layer) or like ``sw1d`` (a depth-averaged one).
"""
import math
from dataclasses import dataclass

import numpy as np

from ..compare import Metric, relative_error, relative_l2_error
from ..parameters import ParameterSet, RheologyParameters, SPHNumerics, ViscousParameters, parameter
from ..runtime import run_sph
from .base import Case, CaseResult, ConvergenceCheck
from .common import GRAVITY, SPH_KERNELS, periodic_channel_cells, startup_error_vs_fipy, timed
from .poiseuille_hb import _row_profile

__all__ = ["OpenChannelParameters", "CASE", "run", "simulate", "score"]


@dataclass(frozen=True)
class OpenChannelParameters(ParameterSet):
    rho: float = parameter(1.0, unit="kg/m3", minimum=0.0, maximum=1e5, exclusive_minimum=True,
                           doc="density")
    rheology: RheologyParameters = parameter(RheologyParameters(tau_c=0.3, K=0.5, n=0.5, B=10.0),
                                             unit="-", doc="HB law and Papanastasiou B")
    slope_percent: float = parameter(10.25, unit="%", minimum=0.0, maximum=100.0,
                                     exclusive_minimum=True, doc="bed slope, tan(theta) * 100")
    depth: float = parameter(1.0, unit="m", minimum=0.0, maximum=1e3, exclusive_minimum=True,
                             doc="layer depth (bed-normal)")
    dp: float = parameter(0.05, unit="m", minimum=0.0, maximum=1.0, exclusive_minimum=True,
                          doc="SPH particle spacing (depth / dp particles across)")
    t_end: float = parameter(8.0, unit="s", minimum=0.0, maximum=1e4, exclusive_minimum=True,
                             doc="end time of the SPH run (steady by then)")
    sample_times: tuple[float, ...] = parameter((0.5, 1.0, 2.0), unit="s", minimum=0.0,
                                                exclusive_minimum=True,
                                                doc="start-up comparison times (later ones dropped)")
    momentum: str = parameter("eq14", unit="-", choices=("eq12", "eq14"), doc="SPH momentum form")
    kernel: str = parameter("wendland_c2", unit="-", choices=SPH_KERNELS,
                            doc="SPH kernel (at h = 1.3 dp the cubic spline: steady 7.8 / 5.1 / 3.9 % at 10 "
                                "/ 20 / 40 layers, against 5.4 / 1.9 / 1.3 %; at h = 2 dp Wendland C4: 5.46 / "
                                "0.45 / 1.55 % against 7.49 / 1.22 / 1.24 %, the rows 1.5 % fast at 40 layers: "
                                "not better where it converges, see docs/model_guide.md)")
    h_factor: float = parameter(2.0, unit="-", minimum=1.0, maximum=3.0,
                                doc="SPH smoothing length h / dp (support 2 h; the paper's 1.3: steady 1.3 / 2.2 %, "
                                    "start-up 3.1 / 3.3 % at 20 / 40 layers, against 1.22 / 1.24 and 0.87 / "
                                    "0.97 %)")
    sph_wall_layers: int = parameter(3, unit="-", minimum=0, maximum=5,
                                     doc="bed: rows of wall particles at dp (Morris), 0 = the "
                                         "paper's single line at dp/3")
    relax_steps: int = parameter(1000, unit="-", minimum=0, maximum=10**6,
                                 doc="SPH damped steps before the start (hydrostatic pressure)")
    sw1d_cells: int = parameter(500, unit="-", minimum=10, maximum=10**6,
                                doc="sw1d cells along the channel")
    sw1d_length: float = parameter(250.0, unit="m", minimum=0.0, exclusive_minimum=True,
                                   doc="sw1d channel length")
    sw1d_t_end: float = parameter(20.0, unit="s", minimum=0.0, exclusive_minimum=True,
                                  doc="sw1d end time (waves from the ends must not reach the middle)")
    sph: SPHNumerics = parameter(SPHNumerics(wall_model="dummy", initial_density="hydrostatic"), unit="-",
                                 doc="SPH walls, density diffusion and damped start. Dummy walls (Adami et al. "
                                     "2012) by default: they converge faster than the Morris rows here (steady "
                                     "profile, cubic spline, 7.8 / 5.1 / 3.9 % at 10 / 20 / 40 layers against "
                                     "16.0 / 8.3 / 5.9 %); sph.wall_model=repulsive gives the Morris rows. The "
                                     "damped start begins at the hydrostatic densities (start-up 2.2 / 3.1 / 3.3 % "
                                     "against 3.2 / 3.7 / 7.9 % from rho0: sph.initial_density=reference)")
    viscous: ViscousParameters = parameter(ViscousParameters(), unit="-",
                                           doc="SPH viscous integration (sph2d.implicit)")

    def check_consistency(self):
        theta = math.atan(self.slope_percent / 100.0)
        drive = self.rho * GRAVITY * math.sin(theta) * self.depth
        if drive <= self.rheology.tau_c:
            raise ValueError(f"no flow: rho g sin(theta) depth = {drive:g} Pa <= tau_c = "
                             f"{self.rheology.tau_c:g} Pa")
        n_across = self.depth / self.dp
        if abs(n_across - round(n_across)) > 1e-9 or round(n_across) < 4:
            raise ValueError(f"dp = {self.dp:g} m must divide depth = {self.depth:g} m into >= 4 layers")
        wave = math.sqrt(GRAVITY * math.cos(theta) * self.depth)
        if 2.0 * wave * self.sw1d_t_end > 0.5 * self.sw1d_length:
            raise ValueError(f"sw1d_length = {self.sw1d_length:g} m is too short: waves from the ends "
                             f"reach the middle before sw1d_t_end = {self.sw1d_t_end:g} s")


def _geometry(params):
    law, B, h = params.rheology.law(), params.rheology.B, params.depth
    theta = math.atan(params.slope_percent / 100.0)
    return law, B, h, theta


def simulate(params: OpenChannelParameters, models, progress=False) -> CaseResult:
    from analytic import open_channel_velocity, regularised_open_channel_velocity, startup_open_channel

    result = CaseResult()
    law, B, h, theta = _geometry(params)
    z_ref = np.linspace(0.0, h, 101)
    times = sorted({t for t in params.sample_times if t < params.t_end})
    table = result.table("velocity_profile")
    if "analytic" in models:
        result.add_model("analytic")
        exact = open_channel_velocity(z_ref, depth=h, slope=theta, rho=params.rho, rheology=law, g=GRAVITY)
        regularised = regularised_open_channel_velocity(z_ref, depth=h, slope=theta, rho=params.rho,
                                                        rheology=law, B=B, g=GRAVITY)
        table.extend("analytic", np.full(z_ref.size, params.t_end), z_ref, exact)
        table.extend("analytic-regularised", np.full(z_ref.size, params.t_end), z_ref, regularised)
        if times:
            with timed(result, "fipy"):
                startup = startup_open_channel(z_ref, times, depth=h, slope=theta, rho=params.rho,
                                               rheology=law, B=B, g=GRAVITY, n_cells=200)
            for k, t in enumerate(times):
                table.extend("fipy", np.full(z_ref.size, t), z_ref, startup[k])
    if "sw1d" in models:
        result.add_model("sw1d", "sw1d", "sw1d")
        with timed(result, "sw1d"):
            t_mid, x_mid, q_mid = _run_sw1d(params, theta, law, progress)
        result.table("discharge").add("sw1d", t_mid, x_mid, q_mid)
    if "sph" in models:
        result.add_model("sph", "sph", "sph")
        with timed(result, "sph"):
            profiles = _run_sph(params, times, progress)
        for t, (z, u) in profiles.items():
            table.extend("sph", np.full(z.size, t), z, u)
    return result


def _discharges(params) -> tuple:
    """(exact HB, regularised) steady discharges [m^2/s]: ``open_channel_discharge`` and the
    trapezoidal integral of the regularised profile on 1001 points (error ~1e-6 relative)."""
    from analytic import open_channel_discharge, regularised_open_channel_velocity

    law, B, h, theta = _geometry(params)
    z = np.linspace(0.0, h, 1001)
    regularised = regularised_open_channel_velocity(z, depth=h, slope=theta, rho=params.rho, rheology=law, B=B,
                                                    g=GRAVITY)
    q_exact = float(open_channel_discharge(h, slope=theta, rho=params.rho, rheology=law, g=GRAVITY))
    return q_exact, float(np.trapezoid(regularised, z))


def sph_tolerances(params) -> tuple:
    """(steady profile, discharge, start-up) tolerances of the SPH layer: each
    discretisation's own, from its measured convergence (see the metrics' reasons): dummy
    rows at h = 2 dp 1.6 % / 1.5 % / 1.1 %, at a narrower kernel (measured at h = 1.3 dp)
    2.5 % / 3 % / 4 %, the Morris rows (``sph.wall_model = "repulsive"``, measured at
    h = 1.3 dp with the cubic spline) 12 % / 15 % / 15 %."""
    if params.sph.wall_model != "dummy":
        return 0.12, 0.15, 0.15
    return (0.016, 0.015, 0.011) if params.h_factor >= 2.0 else (0.025, 0.03, 0.04)


def score(params: OpenChannelParameters, result: CaseResult) -> CaseResult:
    from analytic import regularised_open_channel_velocity

    law, B, h, theta = _geometry(params)
    q_exact, q_regularised = _discharges(params)
    result.derived.update(theta_rad=theta, exact_discharge_m2_s=q_exact, regularised_discharge_m2_s=q_regularised,
                          plug_thickness_m=law.tau_c / (params.rho * GRAVITY * math.sin(theta)))
    times = sorted({t for t in params.sample_times if t < params.t_end})
    for label in result.labels("sw1d"):
        rows = result.rows("discharge", model=label)
        if not rows:
            result.missing(label, f"{label}_uniform_discharge", "no discharge.csv row")
            continue
        # the row nearest to mid-channel at the latest time
        t_last = max(r[1] for r in rows)
        row = min((r for r in rows if r[1] == t_last), key=lambda r: abs(r[2] - 0.5 * params.sw1d_length))
        q_mid = float(row[3])
        result.derived[f"{label}_mid_discharge_m2_s"] = q_mid
        result.add_metric(Metric(
            f"{label}_uniform_discharge", relative_error(q_mid, q_exact), 1e-6, "-",
            "|q(mid-channel, sw1d_t_end) - open_channel_discharge(depth)| / exact",
            "a uniform state has no spatial discretisation error and the bed-stress inversion "
            "converges to ~1e-12 relative; the terminal velocity is approached exponentially, "
            "measured 2.8 % / 0.11 % short at 4 / 8 s (rate ~0.8 1/s), so ~1e-7 at 20 s: 1e-6"),
            model=label)
    steady_tolerance, discharge_tolerance, startup_tolerance = sph_tolerances(params)
    for label in result.labels("sph"):
        z_end, u_end = result.curve_at("velocity_profile", label, params.t_end, "velocity profile")
        reg_rows = regularised_open_channel_velocity(z_end, depth=h, slope=theta, rho=params.rho,
                                                     rheology=law, B=B, g=GRAVITY)
        n_layers = int(round(h / params.dp))
        result.add_metric(Metric(
            f"{label}_steady_vs_regularised_l2", relative_l2_error(u_end, reg_rows), steady_tolerance, "-",
            f"relative L2 of the SPH row velocities at t_end vs the regularised profile, {n_layers} layers",
            "from this case's own convergence (eq. 14, Wendland C2 at h = 2 dp, 3 dummy wall rows, the "
            "linear mirror, the hydrostatic damped start, a free surface where the kernel is "
            "truncated): 7.5 / 1.22 / 1.24 % at 10 / 20 / 40 layers, order 2.6 from 10 to 20 "
            "(test_cases asserts >= 0.4), then a plateau fixed in h / dp: 1.6 %, the 20-layer value "
            "and a quarter of it, above the 40-layer one (h = 1.3 dp: 2.3 / 1.3 / 2.2 %, not monotone, "
            "the sliding rows' lattice sums: 2.5 %; from rho0 5.4 / 1.9 / 1.3 %; the cubic spline 7.8 / 5.1 / "
            "3.9 %; the Morris rows: cubic, 16.0 / 8.3 / 5.9 %, need sph.wall_model=repulsive and "
            "12 %)", bound="regression"), model=label)
        q_sph = float(np.sum(u_end) * params.dp)
        result.derived[f"{label}_discharge_m2_s"] = q_sph
        result.add_metric(Metric(
            f"{label}_discharge_vs_regularised", relative_error(q_sph, q_regularised), discharge_tolerance, "-",
            "|sum(u_row dp) - q_B| / q_B, q_B the discharge of the regularised steady profile SPH solves",
            "dummy rows at h = 2 dp: -7.4 / -1.18 / +1.21 % at 10 / 20 / 40 layers: 1.5 %, the 20-layer "
            "value and a quarter of it, above the 40-layer one (h = 1.3 dp: -2.1 / +1.2 / +2.2 %: 3 %). "
            "Against the exact HB discharge SPH tends to "
            "the regularised discharge, "
            f"{100 * relative_error(q_regularised, q_exact):.1f} % above the exact one at B = {B:g} s, a model "
            "difference of eq. (16), not an SPH error (the exact discharge is open_channel_discharge; "
            "sw1d's is held to it). From rho0: -5.6 / -2.0 / -1.6 %; the cubic spline -7.2 / -5.3 / "
            "-4.2 %; the Morris rows (cubic, from rho0) 8.9 % at 20 layers: 15 %", bound="regression"),
            model=label)
        if "analytic" in result.models and times:
            result.add_metric(Metric(
                f"{label}_startup_vs_fipy_l2", startup_error_vs_fipy(result, label, times), startup_tolerance, "-",
                f"max over t in {times} s of the relative L2 of SPH vs the FiPy start-up",
                "same regularised model (FiPy within 0.05 % of an explicit finite-difference solution at "
                "100 and 200 cells). Dummy rows, h = 2 dp, hydrostatic damped start: 5.1 / 0.87 / 0.97 % "
                "at 10 / 20 / 40 layers: 1.1 %, the 20-layer value and a quarter of it, above the "
                "40-layer one. At h = 1.3 dp 2.2 / 3.1 / 3.3 %, largest at t = 1 s, where the sliding "
                "rows' lattice-sum error is largest: 4 %. From rho0 (h = 1.3 dp) the damped start is "
                "unfinished and the layer breathes (3.2 / 3.7 / 7.9 %, growing with 1/dp; "
                "sph2d.Simulation.relax). The cubic spline 16.3 / 12.1 / 9.2 %; Morris rows (cubic, "
                "from rho0) 21.0 / 12.6 / 9.3 %: 15 %", bound="regression"),
                model=label)
    text = f"case open-channel-hb | dp = {params.dp:g} m | models: {', '.join(result.models)}"

    def draw(path):
        from ..plots import plot_velocity_profiles
        plot_velocity_profiles(path, result.table("velocity_profile"), text, y_label="z above the bed [m]",
                               title="HB open-channel layer: SPH vs FiPy start-up and steady profiles")

    result.figures["velocity_profiles"] = draw
    return result


def _run_sw1d(params, theta, law, progress):
    from sw1d import Friction, Grid, ShallowWaterParameters, run as run_sw1d

    grid = Grid(0.0, params.sw1d_length, params.sw1d_cells)
    model = ShallowWaterParameters(g=GRAVITY, slope=theta, rho=params.rho,
                                   friction=Friction(law, method="exact"), scheme="muscl",
                                   boundary_left="outflow", boundary_right="outflow")
    run_ = run_sw1d(model, grid, params.depth, t_end=params.sw1d_t_end, progress=progress)
    middle = params.sw1d_cells // 2
    return float(run_.times[-1]), float(grid.centres[middle]), float(run_.q[-1][middle])


def layer_simulation(params: OpenChannelParameters):
    """The case's SPH layer after its damped start (at rest, t = 0): a ``sph2d.Simulation``
    (also run by ``benchmarks/open_channel_start.py``), periodic over
    ``periodic_channel_cells(h_factor)`` dp."""
    from sph2d import SPHParameters, Simulation
    from sph2d.cases import poiseuille_channel

    law, B, h, theta = _geometry(params)
    dp = params.dp
    n_layers = int(round(h / dp))
    # the lower half of a channel of half-width h: fluid in [0, h], bed wall rows below 0
    channel = poiseuille_channel(2 * n_layers, h, length_cells=periodic_channel_cells(params.h_factor),
                                 wall_layers=params.sph_wall_layers)
    fluid = channel.fluid_positions[channel.fluid_positions[:, 1] < 0.0] + np.array([0.0, h])
    bottom = next(w for w in channel.walls if w.name == "bottom")
    bed = bottom.translated((0.0, h), name="bed")  # with its no-slip surface, now at z = 0
    g_along, g_normal = GRAVITY * math.sin(theta), GRAVITY * math.cos(theta)
    from analytic import open_channel_velocity
    u_max = float(open_channel_velocity(h, depth=h, slope=theta, rho=params.rho, rheology=law, g=GRAVITY))
    speed = max(u_max, math.sqrt(g_normal * h))
    x0, x1 = channel.periodic_x
    sph = SPHParameters(dp=dp, rho0=params.rho, rheology=law, B=B, sound_speed=10.0 * speed,
                        gravity=(g_along, -g_normal), momentum=params.momentum, kernel=params.kernel,
                        h_factor=params.h_factor,
                        boundary_stiffness=speed ** 2, beta=1.0 if params.sph_wall_layers else 3.0,
                        periodic_x=(x0, x1), **params.viscous.sph_options(), **params.sph.sph_options(),
                        domain=(x0, x1, -6 * dp, 2.0 * h))
    sim = Simulation(sph, fluid, walls=[bed])
    sim.relax(n_steps=params.relax_steps)  # hydrostatic pressure first; velocities zeroed after
    return sim


def _run_sph(params, times, progress):
    dp = params.dp
    sim = layer_simulation(params)
    profiles = {}

    def on_output(s):
        snap = s.snapshot()
        profiles[s.time] = _row_profile(snap["positions"][:, 1], snap["velocities"][:, 0], dp)

    run_sph("sph", sim, params.t_end, times + [params.t_end], on_output, {"profiles": profiles},
            progress=progress)
    return {t: profiles[min(profiles, key=lambda k: abs(k - t))] for t in times + [params.t_end]}


def spec(params: OpenChannelParameters) -> str:
    law, B, h, theta = _geometry(params)
    steady, discharge, startup = sph_tolerances(params)
    q_exact, q_regularised = _discharges(params)
    times = ", ".join(f"{t:g}" for t in sorted({t for t in params.sample_times if t < params.t_end}))
    return f"""\
## What to simulate

* Geometry: a uniform layer of depth H = {h:g} m (bed-normal) on a wide incline of slope
  {params.slope_percent:g} % (theta = {theta:.6g} rad); no-slip bed at z = 0, free surface at z = H,
  periodic (or infinitely long) along the slope. Gravity (g sin(theta), -g cos(theta)) in
  the bed frame, g = {GRAVITY:g} m/s^2.
* Material: rho = {params.rho:g} kg/m^3, Herschel-Bulkley tau_c = {law.tau_c:g} Pa, K = {law.K:g} Pa s^n,
  n = {law.n:g} (our SPH and FiPy regularise it with B = {B:g} s).
* The flow starts from rest at t = 0. A 2D code runs to t_end = {params.t_end:g} s; a
  depth-averaged code runs a channel {params.sw1d_length:g} m long at uniform depth H with
  transmissive ends to sw1d_t_end = {params.sw1d_t_end:g} s.

## What to write

* `velocity_profile.csv` (sph-like): u(z) at t = {times} s and at t_end (column y = z,
  the height above the bed).
* `discharge.csv` (sw1d-like): q [m^2/s] at mid-channel (x = {0.5 * params.sw1d_length:g} m) at
  sw1d_t_end.

## How it is scored (MODEL = your model name)

`--as sph` (particle spacing dp = {params.dp:g} m: `--set dp=...`):
* `MODEL_steady_vs_regularised_l2`: relative L2 of u at t_end against the regularised steady
  profile (`analytic.regularised_open_channel_velocity`) at your z; must be <= {steady:g}.
* `MODEL_discharge_vs_regularised` = |sum(u) dp - q_B| / q_B, q_B the discharge of the regularised
  steady profile (your profile on rows dp apart); must be <= {discharge:g}. (The exact HB
  discharge, `analytic.open_channel_discharge`, is {100 * (1 - q_exact / q_regularised):.1f} % lower at B = {B:g} s.)
* `MODEL_startup_vs_fipy_l2`: max over the sample times of the relative L2 against FiPy's start-up;
  must be <= {startup:g}.

`--as sw1d`:
* `MODEL_uniform_discharge` = |q - q_exact| / q_exact; must be <= 1e-6.
"""


def scales(params: OpenChannelParameters) -> dict:
    from analytic import open_channel_velocity

    law, B, h, theta = _geometry(params)
    u = float(open_channel_velocity(h, depth=h, slope=theta, rho=params.rho, rheology=law, g=GRAVITY))
    return dict(length=params.sw1d_length, height=h, depth=h, speed=u,
                t_max=max(params.t_end, params.sw1d_t_end))


CASE = Case(
    name="open-channel-hb",
    title="uniform HB layer down an incline: sw1d discharge and SPH periodic layer vs exact",
    parameters=OpenChannelParameters(),
    models=("analytic", "sw1d", "sph"),
    simulate=simulate,
    score=score,
    full_overrides=("dp=0.025",),
    convergence=(ConvergenceCheck(
        coarse=(("dp=0.1",),), refinement=2.0, metrics=("sph_steady_vs_regularised_l2",), min_order=0.4,
        models=("analytic", "sph"),
        justification="measured on the dummy rows at h = 2 dp 7.5 -> 1.22 % from 10 to 20 layers (order 2.6; "
                      "1.24 % at 40, a plateau fixed in h / dp): a discretisation that stopped converging "
                      "(the paper's eq. 12 on its single line: 10.1 -> 13.7 %) fails, though its 20-layer "
                      "error alone might pass"),),
    tables=("velocity_profile", "discharge"),
    roles=("sph", "sw1d"),
    spec=spec,
    scales=scales,
)


def run(params: OpenChannelParameters, models, progress=False) -> CaseResult:
    """``CASE.run``: simulate the models, then score their tables."""
    return CASE.run(params, models, progress=progress)
