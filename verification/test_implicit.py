"""laigle-a at the CI resolution: implicit viscosity against the explicit, paper-faithful run.

Both runs start from one relaxed reservoir (the damped start of the implicit path, whose
over-pressure is 4.4 % against 24 % for the explicit path's 1000 damped steps at this
resolution: the comparison is then about the time integration of the flow, not about two
different initial states) and run to t = 1 s after the gate opens (dp = 8 mm, eq. 14).

Compared, as the issue asks: the volume front x_5 % (the case's SPH front) over
[0.5, 1] s, the gauge peak at 0.5 m (the only gauge that peaks before 1 s: the surge
reaches 1 m at ~0.6 s and is still rising at 1 s) and the arrival times at 0.5 and 1 m.
The peak is read on the volume thickness (sph2d.gauges.volume_thickness, 4 dp window):
the layer thickness steps in dp, and at this resolution its peak moves by up to 14 %
between two explicit runs that differ only in their CFL number (measured:
benchmarks/implicit_viscosity.py, explicit CFL 0.5 vs 0.25), while the volume thickness
moved by 0.2 %.

Measured (backward Euler with one Picard corrector, the default): volume front 0.17 %,
peak at 0.5 m -0.95 %, arrivals 0.10 / -0.01 %, in 2300 steps against 18,759 (without the
corrector: 0.3 %, +3.7 %, -0.6 / +1.6 %; the peak then converges at first order in dt:
+1.7 % at CFL 0.25, +0.5 % at 0.125). Bounds: 2 % for all three (the issue's target).
"""
import dataclasses

import numpy as np

from verification.cases import CASES
from verification.cases.flume import damped_start
from verification.cases.laigle_a import _build_sph, reservoir_geometry
from verification.compare import arrival_time
from verification.overrides import apply_overrides


def flow(params, sph, relaxed, walls, t_end):
    from sph2d import Simulation
    from sph2d.gauges import volume_front, volume_thickness

    sim = Simulation(sph, relaxed["positions"], walls=walls, fluid_densities=relaxed["density"],
                     fluid_masses=relaxed["mass"])
    sim.remove_wall("gate")
    times = np.linspace(0.0, t_end, int(round(t_end / 0.01)) + 1)
    fronts, gauges = [], []

    def sample(s):
        x, volume = s.fluid.x[:, 0], s.fluid.mass / params.rho
        fronts.append(volume_front(x, params.dp, volume=volume))
        gauges.append(volume_thickness(x, params.dp, params.gauges, volume=volume))

    sim.run(t_end, output_times=times, on_output=sample)
    return times, np.asarray(fronts), np.asarray(gauges), sim


def test_laigle_implicit_agrees_with_explicit_at_ci_resolution():
    case = CASES["laigle-a"]
    params = apply_overrides(case.parameters, list(case.ci_overrides) + ["viscous.integration=implicit"])
    geometry = reservoir_geometry(params)
    sph, fluid, walls = _build_sph(params, geometry, "eq14")
    _, relaxed, _ = damped_start(sph, fluid, walls, params.relax_steps, params.relax_B)
    runs = {}
    for integration in ("explicit", "implicit"):
        runs[integration] = flow(params, dataclasses.replace(sph, viscous_integration=integration), relaxed, walls,
                                 params.t_end)
    t, front_e, gauge_e, sim_e = runs["explicit"]
    _, front_i, gauge_i, sim_i = runs["implicit"]
    assert sim_e.binding_limit == "viscous" and sim_i.binding_limit == "acoustic"
    assert sim_i.step_count * 5 < sim_e.step_count
    late = t >= 0.5 * params.t_end - 1e-9
    front = float(np.max(np.abs(front_i[late] - front_e[late]) / front_e[late]))
    peak = float(gauge_i[:, 0].max() / gauge_e[:, 0].max() - 1.0)
    arrivals = [arrival_time(t, gauge_i[:, k], 0.5 * params.dp) / arrival_time(t, gauge_e[:, k], 0.5 * params.dp) - 1.0
                for k in range(2)]
    print(f"implicit vs explicit: volume front {front:.4f}, peak at 0.5 m {peak:+.4f}, arrivals {arrivals}, "
          f"steps {sim_i.step_count} vs {sim_e.step_count}")
    assert front < 0.02
    assert abs(peak) < 0.02
    assert np.all(np.abs(arrivals) < 0.02), arrivals     # NaN (a gauge never reached) fails
