"""Plane Poiseuille flow of a Herschel-Bulkley fluid: SPH eq. (14) with the default
kernel-gradient correction (``gradient_correction="stress"``) and Morris split
(``morris_fraction=1``), walls of 3 particle layers with Morris extrapolation, against
the exact regularised profile and the FiPy start-up reference.

Channel |y| < 1 m periodic in x, rho = 1 kg/m^3, body force 1 m/s^2 (G = 1 Pa/m),
tau_c = 0.3 Pa, K = 0.5 Pa s^n, n = 0.5, Papanastasiou B = 10 s (plug 0.3 m wide);
c = 10 u_max, K_b = u_max^2 / 4 (benchmarks/poiseuille_convergence.py
--stiffness-factor 0.25 gives these numbers).

* Steady: start from the exact regularised profile (``analytic.regularised_poiseuille_velocity``,
  the model SPH solves), run 2 s (two viscous times of the sheared layer), L2 relative
  error over all particles. Wall repulsion K_b = u_max^2 / 4 (eq. 18): it only has to
  stop penetration, the 3 wall layers already fill the kernel support. Measured (2 s),
  20 / 30 / 40 across: cubic spline 3.97 / 2.11 / 1.30 % (observed order 1.6, 1.7);
  Wendland C2 2.35 / 0.80 / 0.185 % (order 2.7, 5.1). The paper's plain sums
  (K_b = u_max^2) gave 6.1 / 4.3 / 5.4 % (cubic) and 11.8 / 10.9 / 10.6 % (Wendland): a
  lattice bias that did not converge. Bound: first-order convergence from a 20-across
  bound, e(N) <= e_20 * 20 / N (the wall treatment is at least first order), with
  e_20 = 5 % (cubic) / 3 % (Wendland), ~1.3x the measured 20-across error; and at 40
  across below 2 % (the issue: a few percent or better). The Wendland channel drifts
  slowly at 40 across (u_max +0.25 % from 2 s to 4 s; ~4x faster with K_b = u_max^2,
  where 40 across gives 1.12 % at 2 s; see the sph2d package docstring); these bounds
  are for 2 s runs. The cubic spline with K_b = u_max^2 gives 2.80 / 1.00 / 0.29 %.
* Start-up from rest against analytic.startup_poiseuille (FiPy, 100 cells, ~3e-4 of
  u_max) at four times, 20 across, Wendland C2.
"""
import numpy as np
import pytest

from analytic import HerschelBulkley, regularised_poiseuille_velocity
from sph2d import SPHParameters, Simulation
from sph2d.cases import poiseuille_channel

LAW = HerschelBulkley(tau_c=0.3, K=0.5, n=0.5)
B, HALF_WIDTH, G = 10.0, 1.0, 1.0
U_MAX = 0.5          # m/s, the exact centre-line velocity (0.501) rounded


def exact(y):
    return regularised_poiseuille_velocity(y, G=G, half_width=HALF_WIDTH, rheology=LAW, B=B)


def channel_simulation(n_across, kernel, start_from_exact):
    channel = poiseuille_channel(n_across, HALF_WIDTH, wall_layers=3)
    params = SPHParameters(dp=2 * HALF_WIDTH / n_across, rho0=1.0, rheology=LAW, B=B, sound_speed=10 * U_MAX,
                           gravity=(G, 0.0), momentum="eq14", kernel=kernel,
                           boundary_stiffness=0.25 * U_MAX ** 2, periodic_x=channel.periodic_x, domain=channel.domain)
    v0 = np.zeros_like(channel.fluid_positions)
    if start_from_exact:
        v0[:, 0] = exact(channel.fluid_positions[:, 1])
    return Simulation(params, channel.fluid_positions, walls=channel.walls, fluid_velocities=v0)


def l2_relative(u, reference):
    return float(np.sqrt(np.mean((u - reference) ** 2) / np.mean(reference ** 2)))


def steady_error(n_across, kernel):
    sim = channel_simulation(n_across, kernel, start_from_exact=True)
    sim.run(2.0)
    snap = sim.snapshot()
    y, u = snap["positions"][:, 1], snap["velocities"][:, 0]
    assert np.abs(snap["velocities"][:, 1]).max() < 0.01 * U_MAX      # no cross-flow (measured < 0.5 %)
    return l2_relative(u, exact(y))


ERROR_AT_20 = {"cubic_spline": 0.05, "wendland_c2": 0.03}


@pytest.mark.parametrize("kernel", sorted(ERROR_AT_20))
def test_steady_profile_converges(kernel):
    errors = {n: steady_error(n, kernel) for n in (20, 30, 40)}
    for n, error in errors.items():
        assert error < ERROR_AT_20[kernel] * 20 / n, (kernel, errors)
    assert errors[40] < 0.02, errors      # the issue: a few percent or better at >= 40 across


def test_startup_against_fipy():
    """L2 error at t = 0.1 / 0.3 / 0.6 / 1.2 s measured 0.14 / 0.73 / 1.24 / 1.57 % (the
    paper's plain sums, K_b = u_max^2: up to 7 %), tending to the steady 20-across error
    (2.35 %). Bound: the 20-across steady bound, 3 % at every time (the FiPy reference's
    own error, ~3e-4 u_max, is negligible)."""
    from analytic import startup_poiseuille
    times = [0.1, 0.3, 0.6, 1.2]
    sim = channel_simulation(20, "wendland_c2", start_from_exact=False)
    snaps = sim.run(times[-1], output_times=times)
    rows = np.unique(np.round(snaps[0]["positions"][:, 1], 9))
    reference = startup_poiseuille(rows, np.array(times), G=G, half_width=HALF_WIDTH, rho=1.0,
                                   rheology=LAW, B=B, n_cells=100)
    errors = []
    for k, snap in enumerate(snaps):
        y, u = snap["positions"][:, 1], snap["velocities"][:, 0]
        errors.append(l2_relative(u, np.interp(y, rows, reference[k])))
    assert max(errors) < ERROR_AT_20["wendland_c2"], errors
