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
# # 1. The Herschel-Bulkley law, the plug and the Papanastasiou regularisation
#
# **What you learn.** Mud is a *viscoplastic* fluid: below a yield stress `tau_c` it does
# not flow at all, above it the stress grows with the shear rate like a power law. This is
# the Herschel-Bulkley (HB) law, equation (5) of the reference paper (Minatti & Pasculli):
#
#     tau = tau_c + K gamma_dot^n        (where the material flows)
#
# You will see (a) the flow curve tau(gamma_dot) of four classic fluids, (b) why the
# apparent viscosity eta = tau / gamma_dot is infinite at rest, (c) how the Papanastasiou
# regularisation, paper eqs. (16)-(17), makes it finite (eta_max = B tau_c) so that a
# solver can use it, and (d) the *plug*: the region of a channel flow where the stress is
# below `tau_c` and the mud moves as a solid block, of half-width `tau_c / G`.
#
# **What to look at.** The three figures: the flow curves, the regularised viscosity for
# several `B`, and the Poiseuille velocity with its flat plug. The numbers printed at the
# end are what the example asserts.
#
# Code used: `analytic.HerschelBulkley` (eqs. 5, 16, 17) and `analytic.poiseuille_velocity`.
# Run it with `python examples/01_herschel_bulkley.py` (figures go to `examples/figures/`),
# or open it in Jupyter through jupytext. Computing time: about a second.

# %%
import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from analytic import (HerschelBulkley, bingham, newtonian, poiseuille_plug_half_width,
                      poiseuille_velocity, power_law)

HERE = Path(__file__).resolve().parent if "__file__" in globals() else Path.cwd()
OUT = Path(os.environ.get("MUDDY_EXAMPLES_OUT", HERE / "figures"))
OUT.mkdir(parents=True, exist_ok=True)


def save(fig, name):
    """Write a figure to examples/figures/NAME.png (or $MUDDY_EXAMPLES_OUT)."""
    fig.savefig(OUT / f"{name}.png", dpi=90, bbox_inches="tight")
    print(f"wrote {OUT / name}.png")


# %% [markdown]
# ## The flow curve
#
# Material A of the paper (Laigle & Coussot 1997) has `tau_c = 19 Pa`, `K = 3.5 Pa s^n`
# and `n = 1/3`: strongly shear-thinning. Next to it, a Newtonian fluid (tau_c = 0, n = 1),
# a Bingham fluid (n = 1 with a yield stress) and a power-law fluid (tau_c = 0).

# %%
mud = HerschelBulkley(tau_c=19.0, K=3.5, n=1 / 3)           # material A [Pa, Pa s^n, -]
fluids = {
    "Newtonian, mu = 5 Pa s": newtonian(5.0),
    "Bingham, tau_c = 19 Pa, mu_p = 5 Pa s": bingham(19.0, 5.0),
    "power law, K = 3.5, n = 1/3": power_law(3.5, 1 / 3),
    "Herschel-Bulkley (material A)": mud,
}
rate = np.linspace(0.0, 10.0, 400)                          # shear rate gamma_dot [1/s]

fig, ax = plt.subplots(figsize=(6.4, 4.2))
for label, fluid in fluids.items():
    ax.plot(rate, fluid.stress(rate), label=label)
ax.axhline(mud.tau_c, color="grey", ls=":", lw=1)
ax.annotate("yield stress tau_c", (6.0, mud.tau_c), xytext=(6.0, 8.0),
            arrowprops=dict(arrowstyle="->", color="grey"), color="grey")
ax.set(xlabel="shear rate gamma_dot [1/s]", ylabel="shear stress tau [Pa]",
       title="Flow curves (paper eq. 5)", ylim=(0, 60))
ax.legend(fontsize=8)
save(fig, "01_flow_curves")

# %% [markdown]
# A yield-stress fluid starts at `tau_c` at zero shear rate: a stress below `tau_c` makes
# no flow. For a solver this is a problem: the apparent viscosity
# `eta = tau / gamma_dot = tau_c / gamma_dot + K gamma_dot^(n-1)` is infinite at rest.

# %% [markdown]
# ## The Papanastasiou regularisation (paper eqs. 16 and 17)
#
# The paper multiplies the HB viscosity by `1 - exp(-B gamma_dot)`:
#
#     eta_B = (tau_c / gamma_dot + K gamma_dot^(n-1)) (1 - exp(-B gamma_dot))
#
# which tends to `B tau_c` at rest (eq. 17) and to the exact law once `B gamma_dot >> 1`.
# `B` [s] is a numerical parameter: large enough that the regularised fluid creeps only
# very slowly below the yield stress, small enough that the time step of an explicit
# solver (which scales like `1 / eta_max`) stays affordable. The paper takes `B = 10 s`.

# %%
rate_log = np.logspace(-4, 2, 400)
fig, ax = plt.subplots(figsize=(6.4, 4.2))
ax.loglog(rate_log, mud.viscosity(rate_log), "k", lw=2, label="exact HB (eq. 5)")
for B in (1.0, 10.0, 100.0):
    line, = ax.loglog(rate_log, mud.viscosity(rate_log, B=B), "--", label=f"Papanastasiou, B = {B:g} s")
    ax.axhline(mud.max_viscosity(B), color=line.get_color(), ls=":", lw=1)
ax.set(xlabel="shear rate gamma_dot [1/s]", ylabel="apparent viscosity eta [Pa s]",
       title="Regularised viscosity (eqs. 16-17): eta(0) = B tau_c (dotted)")
ax.legend(fontsize=8)
save(fig, "01_regularised_viscosity")

# %% [markdown]
# The dotted lines are `B tau_c`: 19, 190 and 1900 Pa s. For `gamma_dot` above a few
# `1/B` the curves join the exact law: the relative difference is `exp(-B gamma_dot)`.

# %%
B = 10.0
eta0 = float(mud.viscosity(0.0, B=B))
gap = abs(mud.viscosity(1.0, B=B) / mud.viscosity(1.0) - 1.0)
print(f"eta_B(0) = {eta0:.3f} Pa s; B tau_c = {mud.max_viscosity(B):.3f} Pa s")
print(f"at gamma_dot = 1/s: regularised / exact - 1 = {gap:.2e}  (exp(-B) = {np.exp(-B):.2e})")
assert abs(eta0 - B * mud.tau_c) < 1e-9 * B * mud.tau_c          # eq. (17)
assert abs(gap - np.exp(-B)) < 1e-12                              # eq. (16) vs (5)

# %% [markdown]
# ## The plug of a channel flow
#
# Push mud through a channel between walls at `y = +-b` with a pressure gradient `G`
# [Pa/m]. The momentum balance of a steady flow gives a shear stress that grows linearly
# from the centre line, `tau(y) = G |y|`, whatever the fluid. Where `G |y| < tau_c` the
# mud does not shear: the centre `|y| < y_p = tau_c / G` moves as a rigid *plug*. Outside
# it the HB law gives the shear rate, and integrating from the wall (no slip) gives the
# exact profile `analytic.poiseuille_velocity`.

# %%
G, b = 300.0, 0.1                                         # [Pa/m], half-width [m]
y = np.linspace(-b, b, 2001)
u = poiseuille_velocity(y, G=G, half_width=b, rheology=mud)
plug = poiseuille_plug_half_width(G=G, half_width=b, rheology=mud)

# where does the mud move with the centre-line velocity (to round-off)? That is the plug.
flat = np.abs(u - u[y.size // 2]) <= 1e-12 * u.max()
measured_plug = 0.5 * (y[flat].max() - y[flat].min())

fig, ax = plt.subplots(figsize=(6.4, 4.2))
ax.plot(u, y, "k")
ax.axhspan(-plug, plug, color="tab:orange", alpha=0.2, label=f"plug |y| < tau_c/G = {plug:.3f} m")
ax.set(xlabel="velocity u [m/s]", ylabel="y [m]",
       title=f"HB Poiseuille flow, G = {G:g} Pa/m (material A)")
ax.legend(loc="lower right", fontsize=8)
save(fig, "01_plug")
print(f"plug half-width: tau_c/G = {mud.tau_c / G:.4f} m, from the flat part of u: {measured_plug:.4f} m")

# %% [markdown]
# The flat part of the velocity profile is the plug, and its width is `2 tau_c / G`
# to within the sampling of `y` (0.1 mm here). Double the yield stress and the plug
# doubles; once `tau_c >= G b` it fills the channel and nothing flows.
#
# A check of the physics behind the formula: outside the plug, the HB stress of the
# profile's own shear rate (`du/dy` by finite differences) must equal the stress that the
# momentum balance asks for, `G |y|`.

# %%
spacing = y[1] - y[0]
assert abs(measured_plug - mud.tau_c / G) <= spacing, (measured_plug, mud.tau_c / G)
du_dy = np.gradient(u, y)
sheared = (np.abs(y) > plug + 0.1 * (b - plug)) & (np.abs(y) < b - 0.05 * (b - plug))
balance = np.abs(mud.stress(du_dy[sheared]) / (G * np.abs(y[sheared])) - 1.0).max()
print(f"sheared zone: max |tau_HB(du/dy) / (G |y|) - 1| = {balance:.1e}")
assert balance < 1e-3
assert abs(plug - mud.tau_c / G) < 1e-15
stiff = HerschelBulkley(tau_c=G * b, K=3.5, n=1 / 3)          # yield stress = wall stress
assert np.all(poiseuille_velocity(y, G=G, half_width=b, rheology=stiff) == 0.0)
print("checks passed: eq. (17) limit, eq. (16) -> (5), plug half-width = tau_c / G, "
      "stress balance, no flow at tau_c = G b")
