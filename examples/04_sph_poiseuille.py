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
# # 4. SPH: a Poiseuille start-up against FiPy, the kernel, the neighbours, one time step
#
# **What you learn.** How smoothed particle hydrodynamics (SPH) works, on the simplest flow
# with a known answer: a Herschel-Bulkley fluid at rest in a plane channel, set in motion
# at `t = 0` by a body force. Three ingredients, each shown in a picture:
#
# 1. the **kernel** `W(r, h)` that turns particle values into smooth fields (paper eqs. 7-10);
# 2. the **neighbour search**: each particle only interacts with particles closer than the
#    kernel support `2 h`, found with a grid of cells at least `2 h` wide;
# 3. **one time step**: every particle's acceleration from the pair sums of the momentum
#    equation (paper eq. 14), and the time-step rule (eq. 19), whose *viscous* limit
#    `0.1 rho h^2 / eta` is what makes explicit SPH of mud expensive.
#
# Then the start-up itself, compared with a 1D finite-volume solution of the same
# regularised equations (FiPy, `analytic.startup_poiseuille`), and the same run with the
# implicit viscous option (`viscous_integration="implicit"`), which removes the viscous
# limit.
#
# **What to look at.** In the kernel figure, the support `2 h` and the cell grid; in the time
# step figure, the accelerations (the walls drag the fluid back) and the
# large viscosity `~ B tau_c` in the plug; the bar chart of the three time-step limits; and
# the velocity profiles of SPH on top of FiPy's.
#
# Code used: `sph2d.kernels`, `sph2d.neighbours.CellGrid`, `sph2d.cases.poiseuille_channel`,
# `sph2d.SPHParameters`, `sph2d.Simulation` and `analytic.startup_poiseuille`. Computing
# time: about 15 s once numba has compiled sph2d (the first run ever compiles for about
# 40 s more).

# %%
import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from analytic import HerschelBulkley, poiseuille_velocity, startup_poiseuille
from sph2d import SPHParameters, Simulation
from sph2d.cases import poiseuille_channel
from sph2d.kernels import KERNELS
from sph2d.neighbours import CellGrid

HERE = Path(__file__).resolve().parent if "__file__" in globals() else Path.cwd()
OUT = Path(os.environ.get("MUDDY_EXAMPLES_OUT", HERE / "figures"))
OUT.mkdir(parents=True, exist_ok=True)


def save(fig, name):
    """Write a figure to examples/figures/NAME.png (or $MUDDY_EXAMPLES_OUT)."""
    fig.savefig(OUT / f"{name}.png", dpi=90, bbox_inches="tight")
    print(f"wrote {OUT / name}.png")


# %% [markdown]
# ## The case
#
# The `poiseuille-hb` verification case: walls at `y = +-1 m`, density 1 kg/m^3, body
# force 1 m/s^2 (a pressure gradient G = 1 Pa/m), HB fluid `tau_c = 0.3 Pa`,
# `K = 0.5 Pa s^n`, `n = 0.5`, Papanastasiou `B = 10 s`. `poiseuille_channel(20, 1.0)`
# puts 20 particles across (dp = 0.1 m), 10 along a periodic x, and 3 rows of wall
# particles behind each wall.

# %%
law, B, rho, force, b = HerschelBulkley(tau_c=0.3, K=0.5, n=0.5), 10.0, 1.0, 1.0, 1.0
channel = poiseuille_channel(20, b, wall_layers=3)
dp = 2 * b / 20
u_max = float(poiseuille_velocity(0.0, G=rho * force, half_width=b, rheology=law))


def parameters(viscous_integration):
    return SPHParameters(dp=dp, rho0=rho, rheology=law, B=B, sound_speed=10 * u_max,
                         gravity=(force, 0.0), momentum="eq14", kernel="cubic_spline",
                         boundary_stiffness=u_max ** 2, periodic_x=channel.periodic_x,
                         domain=channel.domain, viscous_integration=viscous_integration)


params = parameters("explicit")
h = params.h                                             # smoothing length, h_factor * dp
print(f"{len(channel.fluid_positions)} fluid particles, "
      f"{sum(len(w.positions) for w in channel.walls)} wall particles; dp = {dp} m, h = {h:.3f} m, "
      f"sound speed c = {params.sound_speed:.2f} m/s (10 x the steady centre-line speed)")

# %% [markdown]
# ## 1. The kernel and 2. the neighbour search
#
# A field `A` is interpolated as `A(x) ~ sum_j V_j A_j W(|x - x_j|, h)` with the particle
# volumes `V_j = m_j / rho_j` (eq. 8); derivatives act on `W` (eqs. 9-10), so SPH needs
# `W` and `F = (dW/dr) / r`, both with compact support `r < 2 h`. The kernel integrates to
# 1 over the plane, and on a particle lattice the sum `sum_j dp^2 W_ij` is close to 1.
#
# To find the pairs closer than `2 h` without testing all `N^2` pairs, the domain is cut
# into cells at least `2 h` wide: a particle's neighbours are all in its own cell or the 8
# around it. Below, the cells of the channel, one particle (red), the particles of its 3 x 3
# cells (the candidates, light) and those inside its support circle (the neighbours, dark).

# %%
fig, (ax_w, ax_n) = plt.subplots(1, 2, figsize=(11, 4.6), layout="constrained",
                                 gridspec_kw=dict(width_ratios=[1, 1.2]))
r = np.linspace(0.0, 2.2 * h, 300)
for name, kernel in KERNELS.items():
    ax_w.plot(r / h, kernel.value(r, h) * h ** 2, label=f"{name}: W h^2")
    ax_w.plot(r / h, kernel.gradient_factor(r, h) * h ** 4 / 10, "--", label=f"{name}: F h^4 / 10")
ax_w.axvline(2.0, color="grey", ls=":")
ax_w.set(xlabel="q = r / h", title="kernels (eqs. 7-10): W and F = (dW/dr)/r")
ax_w.legend(fontsize=7)

kernel = KERNELS[params.kernel]
radial = np.linspace(0.0, 2 * h, 20001)
integral = np.trapezoid(2 * np.pi * radial * kernel.value(radial, h), radial)
lattice = np.array([(i, j) for i in range(-4, 5) for j in range(-4, 5)], dtype=float) * dp
lattice_sum = float(np.sum(dp ** 2 * kernel.value(np.hypot(lattice[:, 0], lattice[:, 1]), h)))
print(f"integral of W over the plane: {integral:.6f}; lattice sum of dp^2 W: {lattice_sum:.4f}")
assert abs(integral - 1.0) < 1e-6 and abs(lattice_sum - 1.0) < 0.02

wide = poiseuille_channel(20, b, length_cells=30, wall_layers=3)   # a longer copy, for the picture
x = wide.fluid_positions
grid = CellGrid.build(wide.domain, kernel.support_radius(h), periodic_x=wide.periodic_x)
cx = np.floor((x[:, 0] - grid.x0) / grid.cell_x).astype(int) % grid.nx
cy = np.floor((x[:, 1] - grid.y0) / grid.cell_y).astype(int)
i = int(np.argmin(np.hypot(x[:, 0] - 1.45, x[:, 1] + 0.55)))     # one particle
dx = x[:, 0] - x[i, 0]
dx -= grid.length_x * np.round(dx / grid.length_x)               # periodic minimum image
distance = np.hypot(dx, x[:, 1] - x[i, 1])
near_x = np.minimum((cx - cx[i]) % grid.nx, (cx[i] - cx) % grid.nx) <= 1
candidates = near_x & (np.abs(cy - cy[i]) <= 1)
neighbours = candidates & (distance < kernel.support_radius(h)) & (np.arange(len(x)) != i)
brute_force = (distance < kernel.support_radius(h)) & (np.arange(len(x)) != i)
print(f"{grid.nx} x {grid.ny} cells of {grid.cell_x:.3f} x {grid.cell_y:.3f} m; particle {i}: "
      f"{candidates.sum()} candidates in its 3 x 3 cells, {neighbours.sum()} neighbours "
      f"(brute force over all {len(x)} particles: {brute_force.sum()})")
assert np.array_equal(neighbours, brute_force)       # the cells miss no neighbour

walls = np.concatenate([w.positions for w in wide.walls])
ax_n.scatter(walls[:, 0], walls[:, 1], s=8, c="grey", marker="s", label="wall particles")
ax_n.scatter(x[:, 0], x[:, 1], s=8, c="lightsteelblue", label="fluid particles")
ax_n.scatter(x[candidates, 0], x[candidates, 1], s=14, c="cornflowerblue", label="candidates (3 x 3 cells)")
ax_n.scatter(x[neighbours, 0], x[neighbours, 1], s=14, c="navy", label="neighbours (r < 2h)")
ax_n.scatter(*x[i], s=40, c="red", zorder=3)
ax_n.add_patch(plt.Circle(x[i], kernel.support_radius(h), fill=False, color="red"))
for k in range(grid.nx + 1):
    ax_n.axvline(grid.x0 + k * grid.cell_x, color="k", lw=0.5)
for k in range(grid.ny + 1):
    ax_n.axhline(grid.y0 + k * grid.cell_y, color="k", lw=0.5)
ax_n.set(aspect="equal", xlim=(grid.x0, grid.x0 + grid.nx * grid.cell_x), ylim=(-1.45, 0.1),
         xlabel="x [m] (periodic)", ylabel="y [m]", title="cell-linked neighbour search (lower half)")
ax_n.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.18), ncol=2)
save(fig, "04_kernel_and_neighbours")

# %% [markdown]
# ## 3. One time step
#
# Each step of `sph2d` is a symplectic position Verlet step (model guide, section 2):
# drift the positions and densities half a step, evaluate the accelerations from the pair
# sums (pressure from the equation of state, eq. 15; the deviatoric stress from the
# regularised viscosity, eq. 16; the wall force, eq. 18), kick the velocities a full step,
# drift again. The step size is the smallest of three limits (eq. 19):
#
#     dt = CFL min( h / c,   0.1 rho h^2 / eta_max,   boundary limit )
#            acoustic        viscous                   walls
#
# We run to `t = 0.25 s`, then take one step by hand and look at it.

# %%
sim = Simulation(params, channel.fluid_positions, walls=channel.walls)
profiles = {}


def row_profile(s):
    """Mean u_x of the particles of each lattice row: (row y, row u)."""
    snap = s.snapshot()
    y, u = snap["positions"][:, 1], snap["velocities"][:, 0]
    rows = np.round((y - y.min()) / dp).astype(int)
    count = np.bincount(rows)
    return np.bincount(rows, weights=y) / count, np.bincount(rows, weights=u) / count


def record(s):
    profiles[round(s.time, 9)] = row_profile(s)


sim.run(0.25, output_times=[0.25], on_output=record)
before = sim.snapshot()
dt = sim.step()
after = sim.snapshot()
acceleration = (after["velocities"] - before["velocities"]) / dt
limits = dict(sim.dt_limits)
print(f"step {sim.step_count} at t = {before['time']:.4f} s: dt = {dt:.3e} s, set by the "
      f"{sim.binding_limit} limit; limits (before CFL): " +
      ", ".join(f"{k} {v:.2e} s" for k, v in limits.items()))

fig, (ax_p, ax_a, ax_dt) = plt.subplots(1, 3, figsize=(12, 4.3), layout="constrained",
                                        gridspec_kw=dict(width_ratios=[0.8, 1, 1]))
xs = before["positions"]
walls = np.concatenate([w.positions for w in channel.walls])
points = ax_p.scatter(xs[:, 0], xs[:, 1], c=before["viscosity"], s=22, cmap="viridis")
ax_p.scatter(walls[:, 0], walls[:, 1], s=8, c="grey", marker="s")
fig.colorbar(points, ax=ax_p, label="viscosity eta [Pa s] (eq. 16)")
ax_p.set(aspect="equal", xlabel="x [m]", ylabel="y [m]", title="particles at t = 0.25 s")

rows = np.round((xs[:, 1] - xs[:, 1].min()) / dp).astype(int)
count = np.bincount(rows)
y_rows = np.bincount(rows, weights=xs[:, 1]) / count
ax_a.plot(np.bincount(rows, weights=before["velocities"][:, 0]) / count, y_rows, "o-", ms=4,
          label="u_x before the step [m/s]")
ax_a.plot(np.bincount(rows, weights=acceleration[:, 0]) / count, y_rows, "s-", ms=4, color="tab:red",
          label="du_x/dt over the step [m/s^2]")
ax_a.axvline(force, color="tab:red", ls=":", lw=1, label="body force alone [m/s^2]")
ax_a.set(xlabel="row average", ylabel="y [m]", title=f"one step: dt = {dt:.2e} s")
ax_a.legend(fontsize=7, loc="lower center")

names = list(limits)
ax_dt.bar(names, [limits[k] for k in names],
          color=["tab:red" if k == sim.binding_limit else "tab:grey" for k in names])
for k, name in enumerate(names):
    ax_dt.annotate(f"{limits[name]:.1e} s", (k, limits[name]), ha="center", va="bottom", fontsize=8)
ax_dt.set(yscale="log", ylabel="time-step limit [s]", title="eq. (19): the smallest limit sets dt")
save(fig, "04_one_time_step")

# %% [markdown]
# The centre of the channel has the largest viscosity: its shear rate is small (this is the
# plug, still forming), and the regularised viscosity is close to `B tau_c = 3 Pa s` there
# (3.3 Pa s: for `n < 1` eq. (16) rises a little above `B tau_c` at small shear rates). Near
# the walls the fluid is sheared and the viscosity drops to about 1.4 Pa s. Every particle
# accelerates downstream, but at well under the body force of 1 m/s^2: the viscous stress
# carries the drag of the no-slip walls into the whole channel, and the nearly rigid
# centre is held back as one block.
#
# The viscous limit is about 50 times smaller than the acoustic one: explicit SPH of a
# yield-stress fluid spends most of its steps resolving the stiff viscous diffusion of the
# nearly rigid plug, not the flow.

# %%
assert sim.binding_limit == "viscous" and limits["viscous"] < limits["acoustic"] / 10
centre = np.abs(xs[:, 1]) < 0.2
near_wall = np.abs(xs[:, 1]) > b - dp
assert abs(before["viscosity"][centre].mean() / (B * law.tau_c) - 1.0) < 0.15
assert before["viscosity"][centre].mean() > 2 * before["viscosity"][near_wall].mean()
assert acceleration[centre, 0].mean() > acceleration[near_wall, 0].mean()

# %% [markdown]
# ## The start-up against FiPy
#
# Continue the explicit run to 2 s, sampling the row-averaged velocity, and solve the same
# start-up, `rho u_t = (eta_B(u_y) u_y)_y + rho f`, with FiPy (finite volumes in y only).
# Then the same SPH run with `viscous_integration="implicit"` (`sph2d.implicit`: the viscous
# pair terms backward in time, a departure from the paper) at the acoustic time step.

# %%
times = [0.25, 0.5, 1.0, 2.0]
sim.run(2.0, output_times=times[1:], on_output=record)
explicit_steps = sim.step_count
explicit = dict(profiles)

profiles.clear()
implicit_sim = Simulation(parameters("implicit"), channel.fluid_positions, walls=channel.walls)
implicit_sim.run(2.0, output_times=times, on_output=record)
implicit = dict(profiles)
print(f"steps to 2 s: explicit {explicit_steps}, implicit {implicit_sim.step_count} "
      f"(binding limit: {implicit_sim.binding_limit})")

y_ref = np.linspace(-b, b, 201)
fipy = startup_poiseuille(y_ref, times, G=rho * force, half_width=b, rho=rho, rheology=law, B=B,
                          n_cells=100)


def relative_l2(y, u, k):
    reference = np.interp(y, y_ref, fipy[k])
    return float(np.sqrt(np.sum((u - reference) ** 2) / np.sum(reference ** 2)))


fig, ax = plt.subplots(figsize=(7, 4.5))
errors = {"explicit": [], "implicit": []}
for k, t in enumerate(times):
    line, = ax.plot(fipy[k], y_ref, lw=1, label=f"FiPy, t = {t:g} s")
    for label, runs, marker in (("explicit", explicit, "o"), ("implicit", implicit, "x")):
        y_rows, u_rows = runs[t]
        errors[label].append(relative_l2(y_rows, u_rows, k))
        ax.plot(u_rows, y_rows, marker, ms=4, color=line.get_color(), mfc="none",
                label=f"SPH {label}" if k == 0 else None)
ax.set(xlabel="u [m/s]", ylabel="y [m]", title="HB Poiseuille start-up: SPH (20 across) vs FiPy")
ax.legend(fontsize=7)
save(fig, "04_startup_vs_fipy")
for label in errors:
    print(f"SPH {label}: relative L2 vs FiPy at t = {times} s: " +
          ", ".join(f"{100 * e:.1f} %" for e in errors[label]))

# %% [markdown]
# With 20 particles across, SPH follows the FiPy start-up to within a few percent at every
# time (the `poiseuille-hb` case asserts 5 %); the implicit run takes about 50 times fewer
# steps for a similar accuracy. Try 40 particles across (`poiseuille_channel(40, 1.0)`,
# `dp = 0.05`): the error shrinks, and the explicit run costs about 16 times more (4 times
# the particles, and 4 times the steps, since the viscous limit scales like `h^2`), the
# implicit one about 8 times (its acoustic limit scales like `h`).

# %%
assert max(errors["explicit"]) < 0.05, errors["explicit"]
assert max(errors["implicit"]) < 0.05, errors["implicit"]
assert implicit_sim.binding_limit == "acoustic" and implicit_sim.step_count * 20 < explicit_steps
print("checks passed: kernel normalised, cells find every neighbour, viscous limit binds, "
      "SPH within 5 % of FiPy (explicit and implicit)")
