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
# # 3. A dam break in sw1d against Ritter's solution, and the convergence order
#
# **What you learn.** How to run the 1D shallow-water model `sw1d` (a Godunov finite-volume
# scheme: HLL fluxes, first order or MUSCL + SSP-RK2, hydrostatic reconstruction for wet/dry
# fronts) and how to *verify* a solver: compare it with an exact solution at several grid
# sizes and measure the **observed order of convergence**
#
#     p = log(e(2 dx) / e(dx)) / log 2
#
# from the errors `e` at two grid sizes. The test problem is Ritter's (1892) dam break: a
# column of depth `h0` released at `t = 0` onto a dry, frictionless, horizontal bed. Until
# the wave reflected from the back wall returns, the exact depth is
#
#     h(x, t) = (2 sqrt(g h0) - x / t)^2 / (9 g)     for  -sqrt(g h0) t <= x <= 2 sqrt(g h0) t
#
# **What to look at.** The profiles at two grid sizes against the exact parabola (the
# numerical front lags the exact dry front, which has zero depth); the log-log error plot,
# where both schemes converge at about first order. That is the best any scheme can do in
# L1 here: the exact solution has kinks at both ends of the wave. A higher-order scheme
# (MUSCL) has a smaller error constant, not a higher order.
#
# Code used: `sw1d.Grid`, `sw1d.ShallowWaterParameters`, `sw1d.rectangular_lock`,
# `sw1d.run` and `analytic.ritter_depth`. Computing time: about 10 s (numba compiles the
# solver on the first run, then each run takes well under a second).

# %%
import os
import time
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from analytic import ritter_depth
from sw1d import Grid, ShallowWaterParameters, rectangular_lock, run

HERE = Path(__file__).resolve().parent if "__file__" in globals() else Path.cwd()
OUT = Path(os.environ.get("MUDDY_EXAMPLES_OUT", HERE / "figures"))
OUT.mkdir(parents=True, exist_ok=True)


def save(fig, name):
    """Write a figure to examples/figures/NAME.png (or $MUDDY_EXAMPLES_OUT)."""
    fig.savefig(OUT / f"{name}.png", dpi=90, bbox_inches="tight")
    print(f"wrote {OUT / name}.png")


# %% [markdown]
# ## One run
#
# A 1 m long reservoir of water 10 cm deep (x in [-1, 0]) behind a gate at x = 0, a dry
# bed to x = 1.5 m, no friction (`friction=None`), a wall upstream and a free outflow
# downstream. `run` returns a `SimulationResult` with the profiles at the output times.

# %%
g, h0, L, x_end, t_end = 9.81, 0.1, 1.0, 1.5, 0.4
c0 = np.sqrt(g * h0)
print(f"wave speed sqrt(g h0) = {c0:.3f} m/s; exact front at t_end: 2 c0 t = {2 * c0 * t_end:.3f} m; "
      f"back-wall reflection back at the gate after L / c0 = {L / c0:.2f} s")


def dam_break(dx, scheme):
    """sw1d result of the dam break on cells of size dx [m]."""
    grid = Grid(-L, x_end, int(round((L + x_end) / dx)))
    params = ShallowWaterParameters(g=g, slope=0.0, rho=1000.0, friction=None, scheme=scheme,
                                    boundary_left="wall", boundary_right="outflow")
    h_start = rectangular_lock(grid, x_gate=0.0, depth=h0)
    return run(params, grid, h_start, t_end=t_end, output_times=[0.1, 0.2, t_end], front_threshold=1e-3)


started = time.perf_counter()
result = dam_break(0.01, "muscl")
print(f"first run (includes the numba compilation): {time.perf_counter() - started:.1f} s, "
      f"{result.steps} steps")
volume_change = result.mass_history[-1] + result.boundary_outflow[-1] - result.mass_history[0]
print(f"volume change over the run: {volume_change:.1e} m^2 (finite volumes conserve it to round-off)")
assert abs(volume_change) < 1e-12

# %%
x_exact = np.linspace(-L, x_end, 2001)
fig, ax = plt.subplots(figsize=(7, 4))
for k, t in enumerate(result.times):
    ax.plot(x_exact, ritter_depth(x_exact, t, h0=h0, g=g), "k", lw=1,
            label="Ritter (exact)" if k == 0 else None)
    ax.plot(result.x, result.h[k], "--", label=f"sw1d MUSCL, dx = 1 cm, t = {t:g} s")
coarse = dam_break(0.04, "first")
ax.plot(coarse.x, coarse.h[-1], ":", color="tab:red", label="sw1d first order, dx = 4 cm, t = 0.4 s")
ax.set(xlabel="x [m] (gate at 0)", ylabel="depth h [m]", title="Dam break on a dry bed: sw1d vs Ritter")
ax.legend(fontsize=8)
save(fig, "03_profiles")

# %% [markdown]
# ## Convergence
#
# Halve `dx` four times, for both schemes, and measure the relative L1 error of `h` at
# `t_end` over the whole domain. The observed order between consecutive grids should be
# close to 1 for both.

# %%
def relative_l1_error(res):
    """integral |h - h_exact| dx / integral h_exact dx, at t_end, on the cells."""
    exact = ritter_depth(res.x, t_end, h0=h0, g=g)
    return np.sum(np.abs(res.h[-1] - exact)) / np.sum(exact)


sizes = np.array([0.04, 0.02, 0.01, 0.005])
errors = {scheme: np.array([relative_l1_error(dam_break(dx, scheme)) for dx in sizes])
          for scheme in ("first", "muscl")}
orders = {scheme: np.log(e[:-1] / e[1:]) / np.log(sizes[:-1] / sizes[1:]) for scheme, e in errors.items()}
for scheme in errors:
    print(f"{scheme:5s}: L1 errors {np.array2string(errors[scheme], precision=4)}, "
          f"observed orders {np.array2string(orders[scheme], precision=2)}")

fig, ax = plt.subplots(figsize=(5.5, 4))
for scheme, marker in (("first", "o"), ("muscl", "s")):
    ax.loglog(sizes, errors[scheme], marker + "-", label=f"{scheme} (last order {orders[scheme][-1]:.2f})")
ax.loglog(sizes, errors["first"][0] * sizes / sizes[0], "k:", label="slope 1")
ax.set(xlabel="dx [m]", ylabel="relative L1 error of h at t = 0.4 s", title="observed convergence vs Ritter")
ax.legend(fontsize=8)
save(fig, "03_convergence")

# %% [markdown]
# What the example asserts: the observed order on the finest pair is about 1 for MUSCL
# (between 0.8 and 1.3; measured 1.01) and between 0.5 and 1.1 for the first-order scheme
# (measured 0.68: its numerical diffusion spreads the kinks over more and more cells
# before the asymptotic rate sets in); MUSCL is more accurate at every grid size. The `ritter` verification case
# (`python -m verification run ritter`) asserts the same with its own tolerances, and adds
# SPH to the comparison.

# %%
assert 0.8 <= orders["muscl"][-1] <= 1.3, orders["muscl"]
assert 0.5 <= orders["first"][-1] <= 1.1, orders["first"]
assert np.all(errors["muscl"] < errors["first"])
print("checks passed: volume conserved, observed order ~1, MUSCL more accurate than first order")
