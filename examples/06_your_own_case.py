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
# # 6. Building your own case from a TOML file
#
# **What you learn.** How to go from a shipped verification case to *your own* simulation
# without writing solver code: print a case as a TOML case file, keep only what you want to
# change, let the program check the file, run it from the command line, and read what the
# run wrote (`metrics.json`, `case.json`, CSV tables, figures).
#
# The example changes the paper's dam break (`laigle-a`) to a stiffer mud (yield stress
# 60 Pa instead of material A's 19 Pa, same slope and reservoir), runs the shallow-water
# model on it and on the original, and compares the two fronts with what example 2
# predicts: the stiffer mud has an arrest depth three times larger, so it must slow down
# and stop much sooner.
#
# **What to look at.** The TOML text (every parameter with its unit and allowed range), the
# one-line error a mistyped key gets, the exit status of the run, and the front and final
# profiles of the two muds.
#
# Commands used: `python -m verification show`, `python -m verification run FILE.toml`
# (also `python -m sw1d run FILE.toml` and `python -m sph2d run FILE.toml` for one model);
# `verification.casefile.load_case_file`. Computing time: about 25 s (two shallow-water runs
# of 2 s of flow, each a fresh `python -m verification` process).

# %%
import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from analytic import HerschelBulkley, arrest_depth, slope_from_percent
from verification.casefile import CaseFileError, load_case_file

HERE = Path(__file__).resolve().parent if "__file__" in globals() else Path.cwd()
OUT = Path(os.environ.get("MUDDY_EXAMPLES_OUT", HERE / "figures"))
OUT.mkdir(parents=True, exist_ok=True)
RUNS = Path("runs")                           # case files and run folders: runs/ of the current folder
RUNS.mkdir(parents=True, exist_ok=True)


def save(fig, name):
    """Write a figure to examples/figures/NAME.png (or $MUDDY_EXAMPLES_OUT)."""
    fig.savefig(OUT / f"{name}.png", dpi=90, bbox_inches="tight")
    print(f"wrote {OUT / name}.png")


def command(*args):
    """Run `python -m ...` as you would in a terminal; print and return (exit status, output)."""
    print("$ python -m " + " ".join(str(a) for a in args))
    done = subprocess.run([sys.executable, "-m", *map(str, args)], capture_output=True, text=True)
    output = (done.stdout + done.stderr).strip()
    print(output)
    return done.returncode, output


# %% [markdown]
# ## The cases, and one of them as a file
#
# `list` names the shipped cases and their models; `show CASE` prints one as a case file.
# The file has a top-level `case = "NAME"` and five sections: `[geometry]`, `[material]`
# (with the Herschel-Bulkley law in `[material.rheology]`), `[numerics]`, `[gauges]` and
# `[output]`. Each line says the unit and the allowed range.

# %%
command("verification", "list")
status, text = command("verification", "show", "laigle-a")
assert status == 0 and text.startswith("# laigle-a")

# %% [markdown]
# ## Your file: only what you change
#
# Omitted keys keep the case's defaults, so a case file can be short. `models` picks the
# models to run: here only `sw1d` (seconds; the SPH model of the same file is
# `python -m sph2d run my_mud.toml --out DIR`, minutes at this dp).

# %%
my_case = RUNS / "my_mud.toml"
my_case.write_text('''\
# A stiffer mud: the paper's dam break, modified.
case = "laigle-a"
models = ["sw1d"]

[geometry]
flume_length = 5.0    # m: long enough that material A stays inside for 2 s

[material.rheology]
tau_c = 60.0          # Pa: about three times material A's yield stress (K, n stay A's)

[numerics]
dp = 0.008            # m: sw1d cells of dp / sw1d_refinement = 2 mm
t_end = 2.0           # s
''')
parsed = load_case_file(my_case)
print(f"valid: case {parsed.case_name}, models {parsed.models}, tau_c = "
      f"{parsed.parameters.rheology.tau_c} Pa, flume {parsed.parameters.flume_length} m")

# %% [markdown]
# ## Mistakes are caught before anything runs
#
# A misspelt key, a value out of range or a key in the wrong section is one line naming the
# file, the key and what is allowed; the command line exits with status 2.

# %%
broken = RUNS / "broken.toml"
broken.write_text(my_case.read_text().replace("tau_c = 60.0", "tau_cc = 60.0"))
try:
    load_case_file(broken)
    raise AssertionError("the typo was not caught")
except CaseFileError as error:
    message = str(error)
    print(message)
assert "did you mean 'rheology.tau_c'" in message
status, _ = command("verification", "run", broken, "--out", RUNS / "broken", "--quiet")
assert status == 2

# %% [markdown]
# ## Run it, and the original for comparison
#
# `run` writes a folder: `case.toml` (the resolved file, every parameter), `case.json`,
# `metrics.json` (each asserted agreement figure with its tolerance), CSV tables and PNG
# figures. `--set key=value` overrides a value of the file on the command line (the dotted
# names of `show`): here it turns the file back into material A for the comparison.
# The exit status is 0 when every metric of the case passed, 1 when one failed (a modified
# case may legitimately fail a tolerance that was set for the original).

# %%
status_mine, _ = command("verification", "run", my_case, "--out", RUNS / "my_mud", "--quiet", "--overwrite")
status_a, _ = command("verification", "run", my_case, "--out", RUNS / "material_a", "--quiet", "--overwrite",
                      "--no-figures", "--set", "rheology.tau_c=19")
assert status_mine in (0, 1) and status_a in (0, 1)

for name in ("my_mud", "material_a"):
    metrics = json.loads((RUNS / name / "metrics.json").read_text())
    failed = [m["name"] for m in metrics if m["asserted"] and not m["passed"]]
    print(f"{name}: {len(metrics)} metrics, failed: {failed or 'none'}")
resolved = json.loads((RUNS / "my_mud" / "case.json").read_text())["parameters"]
print("my_mud ran with tau_c =", resolved["rheology.tau_c"], "Pa, K =", resolved["rheology.K"],
      "Pa s^n, slope", resolved["slope_percent"], "%")
assert resolved["rheology.tau_c"] == 60.0 and resolved["flume_length"] == 5.0
assert resolved["rheology.K"] == 3.5 and resolved["slope_percent"] == 21.0     # the defaults

# %% [markdown]
# ## Read the tables
#
# The CSV files are long tables, one row per (model, time, position): `volume_front.csv`
# has `model,t,x_front`, `profiles.csv` has `model,t,x,h`. No pandas needed.

# %%
def read_rows(path, model):
    with open(path) as handle:
        return [{k: float(v) for k, v in row.items() if k != "model"}
                for row in csv.DictReader(handle) if row["model"] == model]


fig, (ax_f, ax_p) = plt.subplots(1, 2, figsize=(11, 4), layout="constrained")
final = {}
for name, label in (("material_a", "material A (tau_c = 19 Pa)"),
                    ("my_mud", "my mud (tau_c = 60 Pa)")):
    fronts = read_rows(RUNS / name / "volume_front.csv", "sw1d-exact")
    t = np.array([r["t"] for r in fronts])
    x_front = np.array([r["x_front"] for r in fronts])
    line, = ax_f.plot(t, x_front, label=label)
    profile = [r for r in read_rows(RUNS / name / "profiles.csv", "sw1d-exact") if abs(r["t"] - 2.0) < 1e-9]
    x = np.array([r["x"] for r in profile])
    h = np.array([r["h"] for r in profile])
    ax_p.plot(x, 1000 * h, color=line.get_color(), label=f"{label}, t = 2 s")
    late = t >= 1.5
    final[name] = dict(front=x_front[-1], speed=np.polyfit(t[late], x_front[late], 1)[0])
ax_f.set(xlabel="t [s]", ylabel="volume front x_5% [m]", title="front: sw1d with exact HB friction")
ax_f.legend(fontsize=8)

mud_a = HerschelBulkley(19.0, 3.5, 1 / 3)
mine = HerschelBulkley(60.0, 3.5, 1 / 3)
h_c = {"material_a": arrest_depth(slope=slope_from_percent(21.0), rho=1410.0, rheology=mud_a),
       "my_mud": arrest_depth(slope=slope_from_percent(21.0), rho=1410.0, rheology=mine)}
for name, color in (("material_a", "tab:blue"), ("my_mud", "tab:orange")):
    ax_p.axhline(1000 * h_c[name], color=color, ls=":", lw=1)
ax_p.set(xlabel="x along the bed [m]", ylabel="h [mm]", xlim=(-0.8, 4.0),
         title="profiles at 2 s; dotted: arrest depths h_c")
ax_p.legend(fontsize=8)
save(fig, "06_two_muds")
for name in final:
    print(f"{name}: h_c = {1000 * h_c[name]:.1f} mm; front at 2 s {final[name]['front']:.3f} m, "
          f"moving at {final[name]['speed']:.2f} m/s over the last 0.5 s")

# %% [markdown]
# The stiffer mud has an arrest depth of 21 mm instead of 6.7 mm. Its front curve bends
# over: the flow is braking, and over the last half second the front moves at about a
# third of material A's speed (0.7 against 1.9 m/s). Much of its layer is already thinner
# than its `h_c`: there only the momentum it gained on the way keeps it moving, and it is
# on its way to a thick, short deposit. That is what the example asserts (a front behind
# A's, moving at less than half A's speed). From here, try your own material, slope or
# reservoir depth, or the SPH model of the same file (`python -m sph2d run my_mud.toml --out
# runs/mine --vtk`, then `python -m verification animate runs/mine` for an animation, or open
# `runs/mine/vtk/sph-eq14.pvd` in ParaView).

# %%
assert h_c["my_mud"] > 2.5 * h_c["material_a"]
assert final["my_mud"]["front"] < final["material_a"]["front"]
assert final["my_mud"]["speed"] < 0.5 * final["material_a"]["speed"]
print("checks passed: the typo is caught (exit 2), the file's values reach the run, the "
      "stiffer mud stops sooner")
