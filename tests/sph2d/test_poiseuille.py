"""Plane Poiseuille flow of a Herschel-Bulkley fluid: SPH (eq. 14, cubic spline, walls of
3 particle layers with Morris extrapolation) against exact and FiPy references.

Channel |y| < 1 m periodic in x, rho = 1 kg/m^3, body force 1 m/s^2 (G = 1 Pa/m),
tau_c = 0.3 Pa, K = 0.5 Pa s^n, n = 0.5, Papanastasiou B = 10 s (plug 0.3 m wide).

* Steady: the SPH run starts from the exact regularised profile (the model SPH solves;
  checked here against the analytic package's own implementation) and runs 2 s, two
  viscous times of the sheared layer, so any discrete departure develops. Measured L2
  relative errors: 6.1 % (20 particles across), 4.3 % (30), i.e. order ~0.8; bounds
  8 % and 6 % (measured + ~30 %), and the error must fall with resolution. The
  convergence study (benchmarks/poiseuille_convergence.py) adds 40 across: 5.4 %, i.e.
  the error stalls at 4-6 % (odd-even mode of eq. 14 near the walls); run longer (4 s)
  the eq. (14) channel gets noisy (20/30 across: 6.3/6.8 %) and at 40 across unstable,
  see the sph2d package docstring. These bounds hold for the 2 s runs only.
* Start-up from rest against analytic.startup_poiseuille (FiPy, 100 cells) at four
  times, 20 across; bound 8 % L2 at every time (measured below 7 %).
"""
import numpy as np
import pytest

from analytic import HerschelBulkley
from analytic.poiseuille import poiseuille_velocity
from sph2d import SPHParameters, Simulation
from sph2d.cases import poiseuille_channel
from sph2d.reference import regularised_poiseuille_velocity

LAW = HerschelBulkley(tau_c=0.3, K=0.5, n=0.5)
B, HALF_WIDTH, G = 10.0, 1.0, 1.0


def channel_simulation(n_across, start_from_exact):
    channel = poiseuille_channel(n_across, HALF_WIDTH, wall_layers=3)
    y = channel.fluid_positions[:, 1]
    u_exact = regularised_poiseuille_velocity(y, G=G, half_width=HALF_WIDTH, rheology=LAW, B=B)
    params = SPHParameters(dp=2 * HALF_WIDTH / n_across, rho0=1.0, rheology=LAW, B=B, sound_speed=5.0,
                           gravity=(G, 0.0), momentum="eq14", kernel="cubic_spline",
                           boundary_stiffness=0.25, periodic_x=channel.periodic_x, domain=channel.domain)
    v0 = np.zeros_like(channel.fluid_positions)
    if start_from_exact:
        v0[:, 0] = u_exact
    return Simulation(params, channel.fluid_positions, walls=channel.walls, fluid_velocities=v0)


def l2_relative(u, reference):
    return float(np.sqrt(np.mean((u - reference) ** 2) / np.mean(reference ** 2)))


def test_regularised_reference_matches_analytic_package():
    """Two independent implementations of the regularised steady profile agree; and it
    tends to the unregularised analytic.poiseuille_velocity as B grows."""
    startup = pytest.importorskip("analytic.startup")
    y = np.linspace(-1.0, 1.0, 9)
    ours = regularised_poiseuille_velocity(y, G=G, half_width=HALF_WIDTH, rheology=LAW, B=B)
    theirs = startup.regularised_poiseuille_velocity(y, G=G, half_width=HALF_WIDTH, rheology=LAW, B=B)
    assert np.max(np.abs(ours - theirs)) < 1e-8 * ours.max()
    exact = poiseuille_velocity(y, G=G, half_width=HALF_WIDTH, rheology=LAW)
    gaps = [np.max(np.abs(regularised_poiseuille_velocity(y, G=G, half_width=HALF_WIDTH, rheology=LAW, B=b)
                          - exact)) for b in (10.0, 100.0, 1000.0)]
    assert gaps[0] > gaps[1] > gaps[2] and gaps[2] < 0.01 * exact.max()


@pytest.fixture(scope="module")
def steady_errors():
    errors = {}
    for n_across in (20, 30):
        sim = channel_simulation(n_across, start_from_exact=True)
        sim.run(2.0)
        snap = sim.snapshot()
        y, u = snap["positions"][:, 1], snap["velocities"][:, 0]
        errors[n_across] = l2_relative(u, regularised_poiseuille_velocity(
            y, G=G, half_width=HALF_WIDTH, rheology=LAW, B=B))
        assert np.abs(snap["velocities"][:, 1]).max() < 0.02 * u.max()   # no cross-flow
    return errors


def test_steady_profile_errors(steady_errors):
    assert steady_errors[20] < 0.08
    assert steady_errors[30] < 0.06
    assert steady_errors[30] < steady_errors[20]


def test_startup_against_fipy():
    startup = pytest.importorskip("analytic.startup")
    times = [0.1, 0.3, 0.6, 1.2]
    sim = channel_simulation(20, start_from_exact=False)
    snaps = sim.run(times[-1], output_times=times)
    rows = np.unique(np.round(snaps[0]["positions"][:, 1], 9))
    reference = startup.startup_poiseuille(rows, np.array(times), G=G, half_width=HALF_WIDTH, rho=1.0,
                                           rheology=LAW, B=B, n_cells=100)
    for k, snap in enumerate(snaps):
        y, u = snap["positions"][:, 1], snap["velocities"][:, 0]
        ref = np.interp(y, rows, reference[k])
        assert l2_relative(u, ref) < 0.08, (times[k], l2_relative(u, ref))
