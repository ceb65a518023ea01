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
# # 2. Exact Poiseuille and open-channel profiles, and the arrest depth
#
# **What you learn.** Two steady flows of a Herschel-Bulkley (HB) fluid have exact
# solutions, and the whole project uses them as references:
#
# * **plane Poiseuille flow** between walls at `y = +-b`, driven by a pressure gradient `G`;
# * **open-channel flow**: a uniform layer of depth `h` sliding down an incline of angle
#   `theta` (the shallow-water model's bed friction is built on it).
#
# In both the shear stress is known from the momentum balance alone (linear in the
# distance from the centre line or from the free surface), so the HB law gives the shear
# rate and one integration the velocity. From the open-channel solution follows the
# **arrest depth** `h_c = tau_c / (rho g sin(theta))`: a layer thinner than `h_c` cannot
# flow, which is why mud leaves a deposit.
#
# **What to look at.** How the plug grows with the yield stress; the plug on top of an
# open-channel layer, always `h_c` thick; the discharge `q(h)` that vanishes at `h_c`; and
# the creep of the *regularised* law (what the SPH solver actually solves) below `h_c`.
#
# Code used: `analytic.poiseuille_velocity`, `poiseuille_flux`, `open_channel_velocity`,
# `open_channel_discharge`, `arrest_depth`, `bed_shear_stress`,
# `regularised_open_channel_velocity`. Computing time: a few seconds.

# %%
import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from analytic import (HerschelBulkley, arrest_depth, bed_shear_stress, open_channel_discharge,
                      open_channel_velocity, poiseuille_flux, poiseuille_velocity,
                      regularised_open_channel_velocity, slope_from_percent)

HERE = Path(__file__).resolve().parent if "__file__" in globals() else Path.cwd()
OUT = Path(os.environ.get("MUDDY_EXAMPLES_OUT", HERE / "figures"))
OUT.mkdir(parents=True, exist_ok=True)


def save(fig, name):
    """Write a figure to examples/figures/NAME.png (or $MUDDY_EXAMPLES_OUT)."""
    fig.savefig(OUT / f"{name}.png", dpi=90, bbox_inches="tight")
    print(f"wrote {OUT / name}.png")


# %% [markdown]
# ## Plane Poiseuille flow
#
# With the stress `G |y|` and the HB law, the sheared zone `y_p < |y| < b` has
# `K (du/dy)^n = G |y| - tau_c`; integrated from the wall (no slip):
#
#     u(y) = n/(n+1) (G/K)^(1/n) [(b - y_p)^(1+1/n) - (|y| - y_p)^(1+1/n)],   y_p = tau_c / G
#
# and the plug value for `|y| < y_p`. Below: the same channel, `K` and `n`, four yield stresses.

# %%
G, b = 1.0, 1.0                                           # [Pa/m], [m]: the poiseuille-hb case
y = np.linspace(-b, b, 4001)
fig, ax = plt.subplots(figsize=(6.4, 4.2))
for tau_c in (0.0, 0.15, 0.3, 0.6):
    fluid = HerschelBulkley(tau_c=tau_c, K=0.5, n=0.5)
    ax.plot(poiseuille_velocity(y, G=G, half_width=b, rheology=fluid), y,
            label=f"tau_c = {tau_c:g} Pa (plug |y| < {tau_c / G:g} m)")
ax.set(xlabel="u [m/s]", ylabel="y [m]", title="HB Poiseuille flow: K = 0.5 Pa s^n, n = 0.5, G = 1 Pa/m")
ax.legend(fontsize=8)
save(fig, "02_poiseuille")

# %% [markdown]
# The flux `Q = integral of u dy` has a closed form too (`analytic.poiseuille_flux`). A
# first check: integrate the profile numerically and compare.

# %%
fluid = HerschelBulkley(tau_c=0.3, K=0.5, n=0.5)
u = poiseuille_velocity(y, G=G, half_width=b, rheology=fluid)
Q_numeric = np.trapezoid(u, y)
Q_exact = poiseuille_flux(G=G, half_width=b, rheology=fluid)
print(f"Q exact = {Q_exact:.6f} m^2/s, trapezoidal integral of u = {Q_numeric:.6f} m^2/s")
assert abs(Q_numeric / Q_exact - 1.0) < 1e-5

# %% [markdown]
# ## Open-channel flow down an incline, and the arrest depth
#
# A uniform layer of depth `h` on a slope `theta`: the stress at height `z` above the bed is
# the weight of the mud above, `rho g sin(theta) (h - z)`. It falls below `tau_c` in the top
# `h_c = tau_c / (rho g sin(theta))` of the layer: that top layer is a plug riding on a
# sheared layer of thickness `h - h_c`. If `h <= h_c` there is no sheared layer: no flow.
#
# Material A (rho = 1410 kg/m^3) on the paper's 21 % flume:

# %%
mud = HerschelBulkley(tau_c=19.0, K=3.5, n=1 / 3)
rho, theta = 1410.0, slope_from_percent(21.0)
h_c = arrest_depth(slope=theta, rho=rho, rheology=mud)
print(f"slope 21 % = {np.degrees(theta):.2f} deg; arrest depth h_c = {1000 * h_c:.2f} mm")

fig, (ax, ax_q) = plt.subplots(1, 2, figsize=(10, 4.2))
for h in (0.009, 0.012, 0.015):
    z = np.linspace(0.0, h, 400)
    line, = ax.plot(open_channel_velocity(z, depth=h, slope=theta, rho=rho, rheology=mud), 1000 * z,
                    label=f"h = {1000 * h:g} mm")
    ax.axhline(1000 * (h - h_c), color=line.get_color(), ls=":", lw=1)
ax.set(xlabel="u [m/s]", ylabel="z above the bed [mm]",
       title=f"uniform layers of material A on 21 %\n(dotted: base of the plug, h - h_c)")
ax.legend(fontsize=8)

depths = np.linspace(0.001, 0.02, 500)
q = open_channel_discharge(depths, slope=theta, rho=rho, rheology=mud)
ax_q.plot(1000 * depths, q, "k")
ax_q.axvline(1000 * h_c, color="tab:red", ls="--", label=f"arrest depth h_c = {1000 * h_c:.2f} mm")
ax_q.set(xlabel="depth h [mm]", ylabel="discharge q [m^2/s]", title="discharge per unit width")
ax_q.legend(fontsize=8)
save(fig, "02_open_channel")

# %% [markdown]
# Note how strongly the flow depends on the depth: with `n = 1/3` the velocity grows like
# `(h - h_c)^(1 + 1/n) = (h - h_c)^4`. A few millimetres more mud make a much faster flow.

# %% [markdown]
# Checks of what the figure shows: the velocity is constant (the plug) over exactly the top
# `h_c` of a layer; `q = 0` at and below `h_c` and positive just above; and the bed stress of
# the flowing layer balances its weight, `tau_b = rho g sin(theta) h`. `bed_shear_stress`
# inverts the discharge law for `tau_b` given the mean velocity `U = q / h`: this is the bed
# friction of the shallow-water model `sw1d` (example 3 and 5).

# %%
h = 0.012
z = np.linspace(0.0, h, 20001)
u = open_channel_velocity(z, depth=h, slope=theta, rho=rho, rheology=mud)
in_plug = np.abs(u - u[-1]) <= 1e-12 * u[-1]
plug_thickness = h - z[in_plug].min()
print(f"plug thickness at h = 12 mm: {1000 * plug_thickness:.3f} mm (h_c = {1000 * h_c:.3f} mm)")
# the sheared layer joins the plug very smoothly (u differs from the plug value by a
# distance^(1 + 1/n) = distance^4 law), so "equal to round-off" finds a slightly thicker plug
assert abs(plug_thickness / h_c - 1.0) < 0.01

q_c = open_channel_discharge(np.array([0.5 * h_c, h_c, 1.01 * h_c]), slope=theta, rho=rho, rheology=mud)
assert q_c[0] == 0.0 and q_c[1] == 0.0 and q_c[2] > 0.0

q_h = open_channel_discharge(h, slope=theta, rho=rho, rheology=mud)
assert abs(np.trapezoid(u, z) / q_h - 1.0) < 1e-6                 # q = integral of u dz
tau_b = bed_shear_stress(q_h / h, h, rheology=mud)
weight = rho * 9.81 * np.sin(theta) * h
print(f"bed stress from U = q/h: {tau_b:.4f} Pa; weight rho g sin(theta) h = {weight:.4f} Pa")
assert abs(tau_b / weight - 1.0) < 1e-8
assert abs(h_c - 19.0 / (rho * 9.81 * np.sin(theta))) < 1e-15

# %% [markdown]
# ## The regularised law creeps
#
# The SPH solver uses the Papanastasiou law (example 1), which has no true yield: a
# regularised layer thinner than `h_c` still creeps, slowly. `regularised_open_channel_velocity`
# is its exact steady profile. With `B = 10 s` the surface speed of a layer at `h_c / 2` is
# tiny compared with a flowing layer, and it shrinks as `B` grows: keep this in mind when an
# SPH deposit never quite stops (the `deposit-slump` case checks a creep bound).

# %%
fig, ax = plt.subplots(figsize=(6.4, 4.2))
creep = {}
for B in (1.0, 10.0, 100.0):
    z_half = np.linspace(0.0, 0.5 * h_c, 200)
    u_reg = regularised_open_channel_velocity(z_half, depth=0.5 * h_c, slope=theta, rho=rho,
                                              rheology=mud, B=B)
    creep[B] = u_reg[-1]
    ax.semilogx(np.maximum(u_reg, 1e-12), 1000 * z_half, label=f"B = {B:g} s: surface {u_reg[-1]:.1e} m/s")
ax.set(xlabel="u [m/s]", ylabel="z [mm]", title="creep of a regularised layer at h = h_c / 2 (exact law: u = 0)",
       xlim=(1e-9, 1e-2))
ax.legend(fontsize=8)
save(fig, "02_creep")
u_flowing = open_channel_velocity(h, depth=h, slope=theta, rho=rho, rheology=mud)
print(f"surface speed of the 12 mm layer: {u_flowing:.3f} m/s; creep at h_c/2 with B = 10 s: {creep[10.0]:.2e} m/s")
assert creep[100.0] < creep[10.0] < creep[1.0] and creep[10.0] < 1e-3 * u_flowing
print("checks passed: flux, plug thickness = h_c, q(h_c) = 0, tau_b = rho g sin(theta) h, creep falls with B")
