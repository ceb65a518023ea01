"""laigle-a: does a thicker SPH bed slow the eq. (12) front sheet? (issue 5, bed question)

Runs the case's own SPH set-up (``verification.cases.laigle_a._build_sph``, i.e.
:func:`verification.cases.flume.build_sph_flume`) with a chosen bed (``bed_layers`` rows
at ``bed_layer_spacing`` dp) and the case's sw1d-exact run on the same grid, and prints:

* after the damped start: mean |p - p_hyd| / max p_hyd (the case's relaxed-pressure
  metric), the lowest fluid particle (y / dp) and the signed mean of p - p_hyd;
* while the flow runs: the lowest fluid particle ever seen at an output (y < 0 would
  mean the bed leaks);
* fronts vs sw1d-exact at t = t_end/2 and t_end, three definitions, identical for both
  models where possible: (a) the case's 1-dp thickness front (sw1d: 1 mm depth),
  (b) the volume front x_5% (x beyond which 5 % of the volume lies,
  :func:`sph2d.gauges.volume_front`; sw1d from its cells h dx), (c) a 10 mm thickness
  front (SPH :func:`sph2d.gauges.front_position` with threshold 10 mm, sw1d depth > 10 mm);
  plus the max over t in [t_end/2, t_end] of |x_5%(SPH) - x_5%(sw1d)| / x_5%(sw1d);
* the front sheet (the fluid between x_5% and x_0.5%, i.e. 4.5 % of the volume without
  the spray ahead, and the 25 cm behind x_5%), averaged over the
  outputs in the last 0.1 s: mean speed, mean height of the particles above the bed
  (y / dp), layer thickness h = particle area / window length, and the net retarding
  stress sum m (g sin(theta) - a_x) / window length (method E5 of the findings) against
  the HB uniform-flow bed stress tau_b(U, h) of :mod:`analytic.uniform_flow`.

Usage (dp in m, t_end in s):
    PYTHONPATH=. python benchmarks/laigle_bed_layers.py --dp 0.008 --momentum eq12 \
        --bed-layers 3 --bed-layer-spacing 1.0 [--relax-steps 1000] [--t-end 1.5]
"""
import argparse
import math
import time

import numpy as np


def sheet_statistics(x, y, v, mass, acceleration, eta, shear_rate, g_along, dp, rho, window):
    """Net retarding stress etc. of the fluid in ``window`` = (x_lo, x_hi) [m]; also the
    particles' own SPH shear rate, viscosity and eta * shear rate (the stress the HB law
    gives them), and u / y (the shear rate of a linear profile from the bed line)."""
    inside = (x >= window[0]) & (x < window[1])
    length = window[1] - window[0]
    if np.count_nonzero(inside) == 0:
        return None
    stress = float(np.sum(mass[inside] * (g_along - acceleration[inside, 0])) / length)
    return dict(u=float(v[inside, 0].mean()), height_dp=float(y[inside].mean() / dp),
                h=float(np.count_nonzero(inside) * dp * dp / length), stress=stress,
                a_x=float(acceleration[inside, 0].mean()),
                shear_rate=float(shear_rate[inside].mean()), eta=float(eta[inside].mean()),
                law_stress=float(np.mean(eta[inside] * shear_rate[inside])),
                u_over_y=float(np.mean(v[inside, 0] / y[inside])))


def main():
    from analytic.uniform_flow import bed_shear_stress_exact_scalar
    from sph2d.gauges import downstream_volume_front, front_position, volume_front
    from sw1d.gauges import front_position as sw1d_front
    from verification.cases import laigle_a
    from verification.cases.common import GRAVITY
    from verification.overrides import apply_overrides

    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--dp", type=float, default=0.008)
    parser.add_argument("--momentum", default="eq12", choices=("eq12", "eq14"))
    parser.add_argument("--bed-layers", type=int, default=1)
    parser.add_argument("--bed-layer-spacing", type=float, default=1.0 / 3.0, help="in dp")
    parser.add_argument("--relax-steps", type=int, default=1000)
    parser.add_argument("--t-end", type=float, default=1.5)
    parser.add_argument("--relax-B", type=float, default=0.0,
                        help="Papanastasiou B [s] of the damped start (0: the material's)")
    parser.add_argument("--boundary-stiffness-factor", type=float, default=1.0,
                        help="K_b = factor * g H_v")
    args = parser.parse_args()

    case = laigle_a.CASE
    params = apply_overrides(case.parameters, [
        f"dp={args.dp}", f"t_end={args.t_end}", f"relax_steps={args.relax_steps}",
        f"bed_layers={args.bed_layers}", f"bed_layer_spacing={args.bed_layer_spacing}",
        f"momentum={args.momentum}", f"relax_B={args.relax_B}"])
    geometry = laigle_a.reservoir_geometry(params)
    dp, rho = params.dp, params.rho
    law = params.rheology.law()
    g_along = GRAVITY * math.sin(geometry.theta)
    times = np.round(np.arange(0.0, params.t_end + 1e-9, params.sample_interval), 10)

    start = time.perf_counter()
    sw = laigle_a.run_sw1d_flume(geometry, dx=dp / params.sw1d_refinement,
                                 flume_length=params.flume_length, rho=rho, friction_law=law,
                                 friction_method="exact", t_end=params.t_end, output_times=times,
                                 gauges=params.gauges, front_threshold=params.front_threshold)
    dx = sw.dx
    sw_fronts = {
        "a": np.array([sw1d_front(sw.faces, h, params.front_threshold) for h in sw.h]),
        "b": np.array([downstream_volume_front(sw.faces[:-1], sw.faces[1:], h * dx,
                                               params.front_volume_fraction) for h in sw.h]),
        "c": np.array([sw1d_front(sw.faces, h, 0.010) for h in sw.h]),
    }
    wall_sw1d = time.perf_counter() - start

    sph, fluid, walls = laigle_a._build_sph(params, geometry, args.momentum)
    if args.boundary_stiffness_factor != 1.0:
        import dataclasses
        sph = dataclasses.replace(sph, boundary_stiffness=args.boundary_stiffness_factor
                                  * sph.boundary_stiffness)
    sim, relaxed, _ = laigle_a._damped_start(params, sph, fluid, walls)
    x, y = relaxed["positions"][:, 0], relaxed["positions"][:, 1]
    hydrostatic = geometry.hydrostatic_pressure(x, y, rho)
    pressure_error = float(np.mean(np.abs(relaxed["pressure"] - hydrostatic)) / hydrostatic.max())
    pressure_signed = float(np.mean(relaxed["pressure"] - hydrostatic) / hydrostatic.max())
    y_min_relaxed = float(y.min() / dp)
    bottom_row = y < y.min() + 0.5 * dp
    sim.remove_wall("gate")
    sim.time = 0.0

    series = {"t": [], "a": [], "b": [], "c": [], "y_min": []}
    sheets = {"tip": [], "behind": []}

    def on_output(s):
        px, pv = s.fluid.x, s.fluid.v
        series["t"].append(s.time)
        series["a"].append(front_position(px[:, 0], px[:, 1], dp))
        series["b"].append(volume_front(px[:, 0], dp, params.front_volume_fraction,
                                        volume=s.fluid.mass / rho))
        series["c"].append(front_position(px[:, 0], px[:, 1], dp, threshold=0.010))
        series["y_min"].append(float(px[:, 1].min()))
        if s.time >= params.t_end - 0.1 - 1e-9 and s.fluid.acceleration is not None:
            volume = s.fluid.mass / rho
            x_5 = volume_front(px[:, 0], dp, 0.05, volume=volume)
            x_05 = volume_front(px[:, 0], dp, 0.005, volume=volume)
            for key, window in (("tip", (x_5, x_05)), ("behind", (x_5 - 0.25, x_5))):
                stats = sheet_statistics(px[:, 0], px[:, 1], pv, s.fluid.mass, s.fluid.acceleration,
                                         s.fluid.eta, s.fluid.shear_rate, g_along, dp, rho, window)
                if stats is not None:
                    sheets[key].append(stats)

    sim.run(params.t_end, output_times=times, on_output=on_output)
    wall_sph = time.perf_counter() - start - wall_sw1d
    t = np.asarray(series["t"])

    print(f"# dp={dp:g} m {args.momentum} bed_layers={args.bed_layers} "
          f"spacing={args.bed_layer_spacing:.3g} dp relax={params.relax_steps} (B {args.relax_B:g}) t_end={params.t_end:g} "
          f"K_b x{args.boundary_stiffness_factor:g}: {fluid.shape[0]} fluid, "
          f"{sum(len(w.positions) for w in walls)} wall particles, {sim.step_count} steps, "
          f"wall {wall_sph:.0f} s SPH + {wall_sw1d:.0f} s sw1d")
    print(f"relaxed: pressure error {pressure_error:.3f} (signed {pressure_signed:+.3f}), "
          f"lowest fluid y = {y_min_relaxed:.2f} dp; bottom row mean y = {y[bottom_row].mean() / dp:.2f} dp")
    print(f"running: lowest fluid y over outputs = {min(series['y_min']) / dp:.2f} dp; "
          f"max x at t_end = {sim.fluid.x[:, 0].max():.3f} m")
    names = {"a": "1-dp thickness (sw1d 1 mm)", "b": f"volume x_{100 * params.front_volume_fraction:g}%",
             "c": "10 mm thickness"}
    for key in ("a", "b", "c"):
        x_s = np.asarray(series[key])
        x_w = np.interp(t, times, sw_fronts[key])
        cells = []
        for t_probe in (0.5 * params.t_end, params.t_end):
            k = int(np.argmin(np.abs(t - t_probe)))
            cells.append(f"t={t[k]:.2f}: SPH {x_s[k]:.3f} sw1d {x_w[k]:.3f} ({100 * (x_s[k] / x_w[k] - 1):+.1f} %)")
        late = t >= 0.5 * params.t_end - 1e-9
        worst = float(np.nanmax(np.abs(x_s[late] - x_w[late]) / x_w[late]))
        jumps = float(np.nanmax(np.abs(np.diff(x_s[late]))))
        print(f"front {names[key]:28s} " + " | ".join(cells)
              + f" | max rel over [t_end/2, t_end] {100 * worst:.1f} % | largest jump {jumps:.3f} m")
    for key, label in (("tip", "[x_5%, x_0.5%]"), ("behind", "[x_5% - 25 cm, x_5%]")):
        if not sheets[key]:
            continue
        mean = {k: float(np.mean([s[k] for s in sheets[key]])) for k in sheets[key][0]}
        tau_b = bed_shear_stress_exact_scalar(mean["u"], mean["h"], law.tau_c, law.K, law.n)
        print(f"sheet {label:20s}: <u> {mean['u']:.2f} m/s, <y> {mean['height_dp']:.2f} dp, "
              f"h {1e3 * mean['h']:.1f} mm, net resistance {mean['stress']:.1f} Pa vs HB tau_b "
              f"{tau_b:.1f} Pa (rho g sin h = {rho * g_along * mean['h']:.1f} Pa), <a_x> {mean['a_x']:.2f} "
              f"(g sin = {g_along:.2f}) [{len(sheets[key])} outputs]; SPH shear rate "
              f"{mean['shear_rate']:.0f} 1/s (u/y {mean['u_over_y']:.0f}), eta {mean['eta']:.3f} Pa s, "
              f"eta * shear rate {mean['law_stress']:.1f} Pa")


if __name__ == "__main__":
    main()
