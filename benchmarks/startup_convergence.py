"""Convergence study of the FiPy start-up solver (not a test: run by hand, ~2-4 min).

    python benchmarks/startup_convergence.py

Prints max errors relative to the maximum steady velocity:
1. Newtonian open channel vs the exact Fourier series, refining space (small dt) and
   time (fine grid);
2. material A Poiseuille (Papanastasiou B = 10 s): late time vs the regularised steady
   profile (space refinement) and the transient at t = T by self-refinement in time and space.
"""
import math
import time

import numpy as np

from analytic import HerschelBulkley, newtonian, poiseuille_velocity
from analytic.startup import regularised_poiseuille_velocity, startup_open_channel, startup_poiseuille


def newtonian_layer_series(s, t, *, thickness, forcing, mu, rho, terms=4000):
    """Exact start-up of a Newtonian layer (wall at s = 0, stress-free at s = L), Fourier sine series."""
    steady = forcing / mu * (thickness * s - s * s / 2)
    k = np.arange(terms)[:, None]
    wavenumber = (2 * k + 1) * np.pi / (2 * thickness)
    modes = 2 * forcing / (mu * thickness * wavenumber**3) * np.sin(wavenumber * s) * np.exp(-wavenumber**2 * mu / rho * t)
    return steady - modes.sum(axis=0)


def orders(errors, ratio=2.0):
    return [math.log(a / b, ratio) for a, b in zip(errors[:-1], errors[1:])]


def newtonian_study():
    L, F, mu, rho, g = 0.01, 100.0, 0.1, 1000.0, 9.81
    slope = math.asin(F / (rho * g))
    z = np.linspace(0.0, L, 81)
    times = np.array([0.05, 0.2, 1.0])  # viscous time rho L^2/mu = 1 s
    exact = np.array([newtonian_layer_series(z, t, thickness=L, forcing=F, mu=mu, rho=rho) for t in times])
    scale = F * L * L / (2 * mu)
    print("Newtonian open channel, L = 1 cm, viscous time 1 s; errors at t =", times)
    for label, runs in (("space (dt = 1e-3 s)", [(n, 1e-3) for n in (12, 25, 50, 100)]),
                        ("time (n_cells = 400)", [(400, dt) for dt in (0.04, 0.02, 0.01, 0.005)])):
        errors = []
        for n_cells, dt in runs:
            start = time.perf_counter()
            u = startup_open_channel(z, times, depth=L, slope=slope, rho=rho, rheology=newtonian(mu), B=1.0,
                                     n_cells=n_cells, dt=dt)
            errors.append(np.max(np.abs(u - exact), axis=1) / scale)
            print(f"  {label}: n_cells={n_cells:4d} dt={dt:.4g}  errors {np.array2string(errors[-1], formatter={'float_kind': lambda v: f'{v:.2e}'})}"
                  f"  ({time.perf_counter() - start:.1f} s)")
        errors = np.array(errors)
        for j, t in enumerate(times):
            print(f"    observed orders at t={t}: {np.round(orders(errors[:, j]), 2)}")


def herschel_bulkley_study():
    rheology, rho, b, B = HerschelBulkley(19.0, 3.5, 1.0 / 3.0), 1410.0, 0.02, 10.0
    G = 3.0 * rheology.tau_c / b
    wall_rate = ((G * b - rheology.tau_c) / rheology.K) ** (1 / rheology.n)
    T = rho * b * b * wall_rate / (G * b)  # viscous time with the wall's secant viscosity
    y = np.linspace(-b, b, 81)
    steady = regularised_poiseuille_velocity(y, G=G, half_width=b, rheology=rheology, B=B)
    exact_hb = poiseuille_velocity(y, G=G, half_width=b, rheology=rheology)
    scale = steady.max()
    print(f"Material A Poiseuille, b = 2 cm, G b = 3 tau_c, B = 10 s, T = {T:.3g} s, u_max = {scale:.4g} m/s")
    print(f"  regularised vs exact HB steady profile: {np.max(np.abs(steady - exact_hb)) / scale:.2e}")
    late = []
    for n_cells in (25, 50, 100, 200):
        u = startup_poiseuille(y, 30 * T, G=G, half_width=b, rho=rho, rheology=rheology, B=B, n_cells=n_cells)
        late.append(np.max(np.abs(u - steady)) / scale)
        print(f"  late (t = 30 T) n_cells={n_cells:4d}: vs regularised steady {late[-1]:.2e}")
    print(f"    observed orders: {np.round(orders(late), 2)}")
    reference = startup_poiseuille(y, T, G=G, half_width=b, rho=rho, rheology=rheology, B=B, n_cells=100, dt=T / 320)
    errors = []
    for divisions in (10, 20, 40, 80):
        u = startup_poiseuille(y, T, G=G, half_width=b, rho=rho, rheology=rheology, B=B, n_cells=100, dt=T / divisions)
        errors.append(np.max(np.abs(u - reference)) / scale)
        print(f"  transient t = T, n_cells=100, dt=T/{divisions}: vs dt=T/320 {errors[-1]:.2e}")
    print(f"    observed orders: {np.round(orders(errors), 2)}")
    reference = startup_poiseuille(y, T, G=G, half_width=b, rho=rho, rheology=rheology, B=B, n_cells=400, dt=T / 40)
    errors = []
    for n_cells in (25, 50, 100):
        u = startup_poiseuille(y, T, G=G, half_width=b, rho=rho, rheology=rheology, B=B, n_cells=n_cells, dt=T / 40)
        errors.append(np.max(np.abs(u - reference)) / scale)
        print(f"  transient t = T, dt=T/40, n_cells={n_cells}: vs n_cells=400 {errors[-1]:.2e}")
    print(f"    observed orders: {np.round(orders(errors), 2)}")


if __name__ == "__main__":
    newtonian_study()
    herschel_bulkley_study()
