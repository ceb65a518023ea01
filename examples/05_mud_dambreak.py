# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 5. The paper's mud dam break at a coarse resolution, and how to read the gauges
#
# **What you learn.** How to set up the reference paper's main case with `sph2d` yourself:
# the laboratory mudflow of Laigle & Coussot (material A, a 21 % flume, 14 cm of mud behind
# a gate), released at once. You will build the geometry particle by particle, do the
# *damped start* that puts the mud at rest under gravity with the gate closed, open the gate,
# and read the flow the way the experiment did: with **gauges** that measure the mud
# thickness at fixed stations downstream of the gate. The shallow-water model `sw1d` runs the
# same release for comparison.
#
# The paper's resolution is dp = 3 mm (5,400 particles, minutes of computing); here dp = 8 mm
# (760 particles), with the viscous terms integrated implicitly
# (`viscous_integration="implicit"`, `sph2d.implicit`, a departure from the paper): the time
# step is then the acoustic one, about 10 times larger than the paper's viscous limit at
# this dp (30 times at dp = 3 mm).
#
# **What to look at.** The pressure before the gate opens (it should be hydrostatic: the
# paper's Fig. 2), the particles coloured by speed at 0.6 s (Figs. 3-4), and the gauge
# records h(t) at 0.5, 1 and 2 m (Fig. 5): when the surge arrives, how high it peaks, how SPH
# and shallow water differ. Each SPH gauge is read in two ways, explained below.
#
# Code used: `sph2d.cases.lattice_in_polygon`, `wall_segment`, `sph2d.Wall`,
# `SPHParameters`, `Simulation.relax`, `remove_wall`, `run`; `sph2d.gauges.layer_thickness`,
# `volume_thickness`, `volume_front`; `sw1d.run` with `Friction(mud, method="exact")`. The
# `laigle-a` verification case (`verification/cases/laigle_a.py`) does the same with all
# options. Computing time: about 25 s once numba has compiled sph2d.

# %%
import dataclasses
import math
import os
import time
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from analytic import HerschelBulkley, slope_from_percent
from sph2d import SPHParameters, Simulation, Wall
from sph2d.cases import lattice_in_polygon, wall_segment
from sph2d.gauges import downstream_volume_front, layer_thickness, volume_front, volume_thickness
from sw1d import Friction, Grid, ShallowWaterParameters, run, sloping_reservoir

HERE = Path(__file__).resolve().parent if "__file__" in globals() else Path.cwd()
OUT = Path(os.environ.get("MUDDY_EXAMPLES_OUT", HERE / "figures"))
OUT.mkdir(parents=True, exist_ok=True)


def save(fig, name):
    """Write a figure to examples/figures/NAME.png (or $MUDDY_EXAMPLES_OUT)."""
    fig.savefig(OUT / f"{name}.png", dpi=90, bbox_inches="tight")
    print(f"wrote {OUT / name}.png")


# %% [markdown]
# ## The flume, in the bed-aligned frame
#
# Everything is computed in a frame tilted with the bed: `x` along the bed (downstream
# positive, the gate at x = 0), `y` normal to it (the bed at y = 0). Gravity then has two
# components, `(g sin(theta), -g cos(theta))`. The mud behind the gate has a horizontal
# free surface 14 cm above the gate's foot, so in this frame the reservoir is a wedge with
# vertices (-L, 0), (0, 0), (0, h_g). (The flume drawing is not published: this geometry is
# the project's stated assumption, see the `laigle-a` case.)

# %%
g, rho, B = 9.81, 1410.0, 10.0
mud = HerschelBulkley(tau_c=19.0, K=3.5, n=1 / 3)             # material A
theta = slope_from_percent(21.0)
H_v = 0.14                                                    # vertical depth at the gate [m]
L, h_g = H_v / math.sin(theta), H_v / math.cos(theta)         # wedge length along the bed, depth at the gate
dp, flume, t_end, gauges = 0.008, 3.0, 1.5, (0.5, 1.0, 2.0)

fluid = lattice_in_polygon(np.array([[-L, 0.0], [0.0, 0.0], [0.0, h_g]]), dp)
spacing = dp / 3                                              # wall particles at dp / beta, beta = 3
x_back, wall_height = -L - dp, 1.25 * h_g
walls = [Wall("bed", wall_segment((x_back, 0.0), (flume, 0.0), spacing)),
         Wall("upstream", wall_segment((x_back, spacing), (x_back, 0.5 * wall_height), spacing)),
         Wall("gate", wall_segment((0.0, spacing), (0.0, wall_height), spacing))]
u_ref = 2 * math.sqrt(g * math.cos(theta) * h_g)              # frictionless front-speed scale
margin = 10 * dp
params = SPHParameters(
    dp=dp, rho0=rho, rheology=mud, B=B, u_ref=u_ref, mach=0.2,   # sound speed c = u_ref / 0.2
    gravity=(g * math.sin(theta), -g * math.cos(theta)), momentum="eq14", cfl=0.5, beta=3.0,
    boundary_stiffness=g * H_v,                                  # K_b of eq. (18): g H
    viscous_integration="implicit",
    domain=(x_back - margin, flume + margin, -margin, h_g + 0.5 + margin))
print(f"wedge L = {L:.3f} m, h_g = {h_g:.3f} m; {len(fluid)} fluid particles, "
      f"{sum(len(w.positions) for w in walls)} wall particles; c = {params.sound_speed:.1f} m/s")

# %% [markdown]
# ## The damped start
#
# Particles placed on a lattice at the reference density have no pressure yet: released
# at once they would first fall and bounce. `Simulation.relax(n)` takes `n` steps with the
# velocities damped and the gate closed, until the pressure is (nearly) hydrostatic, then
# zeroes the velocities. The regularised mud is very viscous at rest (`B tau_c` = 190 Pa s),
# which slows this relaxation down; as the `laigle-a` case allows (`relax_B`), we relax with
# `B = 1 s` (19 Pa s) and then continue from the relaxed particles with the material's
# `B = 10 s`. The state at rest does not depend on `B`.

# %%
started = time.perf_counter()
relaxing = Simulation(dataclasses.replace(params, B=1.0), fluid, walls=walls)
relaxing.relax(n_steps=1000)
relaxed = relaxing.snapshot()
sim = Simulation(params, relaxed["positions"], walls=walls, fluid_densities=relaxed["density"],
                 fluid_masses=relaxed["mass"])
x, y = relaxed["positions"].T
height_below_surface = H_v - (-x * math.sin(theta) + y * math.cos(theta))   # vertical depth [m]
p_hydrostatic = rho * g * np.maximum(height_below_surface, 0.0)
p_error = np.mean(np.abs(relaxed["pressure"] - p_hydrostatic)) / p_hydrostatic.max()
print(f"damped start: {time.perf_counter() - started:.1f} s; mean |p - rho g d| = "
      f"{100 * p_error:.1f} % of the largest hydrostatic pressure")

fig, ax = plt.subplots(figsize=(9, 2.8), layout="constrained")
points = ax.scatter(x, y, c=relaxed["pressure"], s=6, cmap="viridis")
ax.scatter(*relaxed["wall_positions"].T, s=1, c="grey")
fig.colorbar(points, ax=ax, label="pressure p [Pa] (eq. 15)")
ax.set(aspect="equal", xlim=(-L - 0.05, 0.3), xlabel="x along the bed [m]", ylabel="y [m]",
       title="before the gate opens: hydrostatic pressure (paper Fig. 2)")
save(fig, "05_pressure_before_opening")

# %% [markdown]
# ## Open the gate and run
#
# `remove_wall("gate")` takes the gate particles away at t = 0; `run` advances to `t_end`
# and calls our function every 0.01 s, where we read the gauges and the front.
#
# **Two readings of an SPH gauge.** A gauge looks down on the flume at a station `x_s`.
# *Layer thickness* (`layer_thickness`): the particles within one dp of the station, stacked
# from the bed up to the first gap; the top of the stack plus half a spacing. It is the
# free surface, but it moves in steps of dp. *Volume thickness* (`volume_thickness`): the
# particles' volume per unit bed length in a window 4 dp wide: what a shallow-water depth
# `h` is, and continuous in time. The front: the x beyond which 5 % of the volume lies
# (`volume_front`), one definition for particles and for shallow-water cells.

# %%
sim.remove_wall("gate")
record = {"t": [], "layer": [], "volume": [], "front": []}
frames = {}


def read_gauges(s):
    snap = s.snapshot()
    px, py = snap["positions"].T
    record["t"].append(s.time)
    record["layer"].append(layer_thickness(px, py, dp, gauges))
    record["volume"].append(volume_thickness(px, dp, gauges))
    record["front"].append(volume_front(px, dp))
    if abs(s.time - 0.6) < 1e-9:
        frames[0.6] = snap


started = time.perf_counter()
sim.run(t_end, output_times=np.round(np.arange(0.0, t_end + 1e-9, 0.01), 10), on_output=read_gauges)
sph_wall_time = time.perf_counter() - started
record = {k: np.array(v) for k, v in record.items()}
print(f"SPH: {sim.step_count} steps to {t_end} s in {sph_wall_time:.1f} s; dt set by the "
      f"{sim.binding_limit} limit ({sim.dt_limits['acoustic']:.1e} s acoustic; the explicit "
      f"viscous limit would be {sim.dt_limits['viscous']:.1e} s)")

# %%
snap = frames[0.6]
speed = np.hypot(*snap["velocities"].T)
fig, ax = plt.subplots(figsize=(11, 3.0), layout="constrained")
points = ax.scatter(*snap["positions"].T, c=speed, s=4, cmap="plasma")
fig.colorbar(points, ax=ax, label="speed [m/s]", shrink=0.8)
ax.set(aspect=4.0, xlim=(-L - 0.05, 1.3), ylim=(-0.005, 0.07), xlabel="x along the bed [m]",
       ylabel="y [m] (4x exaggerated)", title="t = 0.6 s after the gate opened (paper Figs. 3-4)")
save(fig, "05_speed_t0.6s")

# %% [markdown]
# ## The shallow-water model on the same release
#
# `sw1d` solves the depth-averaged equations with the exact HB bed stress of uniform flow
# (example 2's `bed_shear_stress`, implicitly): on cells of dp / 4 = 2 mm, a second of
# computing.

# %%
dx = dp / 4
x_min = -L - 4 * dx
grid = Grid(x_min, x_min + math.ceil((flume - x_min) / dx) * dx, math.ceil((flume - x_min) / dx))
shallow = ShallowWaterParameters(g=g, slope=theta, rho=rho, friction=Friction(mud, method="exact"),
                                 scheme="muscl", boundary_left="wall", boundary_right="outflow")
h_start = sloping_reservoir(shallow, grid, x_gate=0.0, gate_depth=h_g)
sw = run(shallow, grid, h_start, t_end=t_end, output_times=[t_end], gauges=list(gauges), front_threshold=1e-3)
sw_front = downstream_volume_front(sw.faces[:-1], sw.faces[1:], sw.h[-1] * np.diff(sw.faces))

# %%
fig, axes = plt.subplots(1, len(gauges), figsize=(12, 3.4), sharey=True, layout="constrained")
arrival = {}
for k, (ax, station) in enumerate(zip(axes, gauges)):
    ax.step(record["t"], 1000 * record["layer"][:, k], where="mid", color="tab:orange", lw=1,
            label="SPH layer thickness")
    ax.plot(record["t"], 1000 * record["volume"][:, k], color="tab:orange", lw=2, label="SPH volume thickness")
    ax.plot(sw.step_times, 1000 * sw.gauge_depths[:, k], "k--", label="sw1d (exact HB friction)")
    # arrival: the first time the mud is thicker than 5 mm
    arrival[station] = (record["t"][np.argmax(record["volume"][:, k] > 0.005)],
                        sw.step_times[np.argmax(sw.gauge_depths[:, k] > 0.005)])
    ax.set(xlabel="t [s]", title=f"gauge at {station:g} m\narrival: SPH {arrival[station][0]:.2f} s, "
                                 f"sw1d {arrival[station][1]:.2f} s")
axes[0].set_ylabel("thickness normal to the bed [mm]")
axes[0].legend(fontsize=7)
save(fig, "05_gauges")
for station in gauges:
    k = gauges.index(station)
    print(f"gauge {station:g} m: arrival SPH {arrival[station][0]:.2f} s / sw1d {arrival[station][1]:.2f} s; "
          f"peak SPH {1000 * record['volume'][:, k].max():.1f} mm (volume) / sw1d "
          f"{1000 * sw.gauge_depths[:, k].max():.1f} mm")
print(f"volume front at {t_end} s: SPH {record['front'][-1]:.3f} m, sw1d {sw_front:.3f} m "
      f"({100 * (record['front'][-1] / sw_front - 1):+.1f} %)")

# %% [markdown]
# **Reading the record.** The surge reaches the first gauge about 0.3 s after the gate
# opens, peaks at 2.5-3 cm and then drains slowly: a yield-stress fluid thins but never
# empties a sloping flume (it stops where the layer reaches the arrest depth, 6.7 mm
# here, example 2). The SPH layer thickness moves in steps of dp = 8 mm; the volume
# thickness follows it smoothly. SPH arrives 0.02-0.09 s later than the shallow-water
# model and peaks higher, and its volume front trails by about 9 % at 1.5 s (9.6 % at the
# paper's dp = 3 mm, the README's figure); the paper also found its SPH wave slower than
# the experiment. Which model is closer to the
# laboratory cannot be settled: the measured curves are not published.
#
# What the example asserts: the damped start is within 10 % of hydrostatic; mass is
# conserved exactly (SPH particles carry fixed masses); the SPH arrival times are within
# 20 % of sw1d's at every gauge and the volume front within 15 % (the `laigle-a` case's
# tolerance at the paper's resolution).

# %%
assert p_error < 0.10, p_error
mass = sim.diagnostics["total_mass"]
assert np.all(mass == mass[0])
for station, (t_sph, t_sw) in arrival.items():
    assert abs(t_sph / t_sw - 1.0) < 0.20, (station, t_sph, t_sw)
assert abs(record["front"][-1] / sw_front - 1.0) < 0.15
assert record["front"][-1] < flume - 0.5                    # nothing left the flume
print("checks passed: hydrostatic start, mass conserved, arrivals within 20 % and the volume "
      "front within 15 % of sw1d")
