"""The implicit viscous step (sph2d.implicit) against the explicit one and exact solutions.

1. Identity: the implicit operator L v + s is exactly the pairwise viscous part that the
   explicit kernels drop on the implicit path (eq. 12 and eq. 14, Morris wall rows, a
   moving wall): compared to round-off.
2. Calibration as dt -> 0: both solvers (CG, pairwise splitting) change v* by dt (L v* + s)
   to first order; a splitting that applied dt in each sweep would double it.
3. Newtonian start-up Poiseuille (exact series): the implicit run converges in dt to the
   explicit run (first order for backward Euler) and at >= 20x the explicit viscous limit
   stays in the explicit run's error band against the exact solution.
4. Herschel-Bulkley start-up Poiseuille against FiPy at the acoustic dt.
5. Stability of eq. (14)'s explicit remainder at the acoustic dt: a plug at
   eta = B tau_c (B = 10 and 1000 s) and the yield surfaces of a steady HB channel.
6. Determinism: two identical runs give identical bits; state/restore continues bit for bit.
(Linear momentum and the kinetic energy of the viscous sub-step: test_conservation.py.)
"""
import dataclasses
import math

import numpy as np
import pytest

from analytic import HerschelBulkley, newtonian, regularised_poiseuille_velocity
from sph2d import SPHParameters, Simulation, implicit
from sph2d.cases import lattice_in_box, poiseuille_channel

HALF_WIDTH, G = 1.0, 1.0
HB_LAW, HB_B = HerschelBulkley(tau_c=0.3, K=0.5, n=0.5), 10.0
U_MAX = 0.5


def channel(n_across, law, B=HB_B, wall_velocity=(0.0, 0.0), **options):
    """The Poiseuille channel of tests/sph2d/test_poiseuille.py (3 Morris wall rows);
    ``wall_velocity`` moves the top wall."""
    ch = poiseuille_channel(n_across, HALF_WIDTH, wall_layers=3)
    walls = [w if w.name != "top" else dataclasses.replace(w, velocity=wall_velocity) for w in ch.walls]
    params = SPHParameters(dp=2 * HALF_WIDTH / n_across, rho0=1.0, rheology=law, B=B, sound_speed=10 * U_MAX,
                           gravity=(G, 0.0), momentum=options.pop("momentum", "eq14"),
                           boundary_stiffness=0.25 * U_MAX ** 2, periodic_x=ch.periodic_x, domain=ch.domain,
                           **options)
    return params, ch.fluid_positions, walls


def l2_relative(u, reference):
    return float(np.sqrt(np.mean((u - reference) ** 2) / np.mean(reference ** 2)))


# ----------------------------------------------------------------------------- 1, 2
def sheared_state(momentum, wall_stress_form=False, seed=3):
    """An HB channel with a moving top wall, jittered positions and random velocities."""
    params, x, walls = channel(12, HB_LAW, wall_velocity=(0.3, 0.0), momentum=momentum,
                               wall_stress_form=wall_stress_form)
    rng = np.random.default_rng(seed)
    x = x + rng.uniform(-0.1, 0.1, size=x.shape) * params.dp
    v = np.column_stack([0.3 * (x[:, 1] + HALF_WIDTH) / (2 * HALF_WIDTH), np.zeros(len(x))])
    v += rng.normal(0.0, 0.02, size=x.shape)
    return params, x, walls, v


FORMS = [("eq14", False), ("eq12", False), ("eq12", True)]


@pytest.mark.parametrize("momentum, wall_stress_form", FORMS)
def test_the_implicit_operator_is_the_dropped_viscous_term(momentum, wall_stress_form):
    params, x, walls, v = sheared_state(momentum, wall_stress_form)
    explicit = Simulation(params, x, walls=walls, fluid_velocities=v)
    implicit_sim = Simulation(dataclasses.replace(params, viscous_integration="implicit"), x, walls=walls,
                              fluid_velocities=v)
    f = implicit_sim.fluid
    assert np.array_equal(f.ids, explicit.fluid.ids)           # same sort, same pairs
    system = implicit_sim._viscous_system
    offsets, partner, coef = system["rows"]
    lv = np.empty_like(f.v)
    implicit.viscous_operator(offsets, partner, coef, system["diagonal"], f.v, lv)
    dropped = explicit.fluid.acceleration - f.acceleration
    scale = np.abs(dropped).max()
    assert scale > 1e-3 * np.abs(explicit.fluid.acceleration).max()      # a real viscous term
    assert np.abs(lv + system["source"] - dropped).max() < 1e-11 * scale


@pytest.mark.parametrize("solver", ["cg", "pairwise"])
@pytest.mark.parametrize("momentum, wall_stress_form", FORMS)
def test_the_solvers_are_calibrated_as_dt_goes_to_zero(solver, momentum, wall_stress_form):
    """(v' - v*) / dt -> L v* + s with an O(dt lambda) error: measured ratios of the
    error at dt and dt/10 of ~10 (first order); a factor-2 mismatch would leave 100 %."""
    params, x, walls, v = sheared_state(momentum, wall_stress_form)
    sim = Simulation(dataclasses.replace(params, viscous_integration="implicit", implicit_solver=solver,
                                         implicit_tolerance=1e-13), x, walls=walls, fluid_velocities=v)
    f, system = sim.fluid, sim._viscous_system
    rows = sim.fluid_pairs.rows(f.n)
    coef = implicit.row_coefficients(*rows, system["tensor"], f.mass, momentum == "eq14")
    exact_rate = np.empty_like(f.v)
    implicit.viscous_operator(rows[0], rows[1], coef, system["diagonal"], f.v, exact_rate)
    exact_rate += system["source"]
    viscous_limit = sim.dt_limits["viscous"] / params.viscous_dt_factor      # rho h^2 / eta_max
    errors = []
    for dt in (1e-3 * viscous_limit, 1e-4 * viscous_limit):
        v_new = sim._implicit_solve(f.v, f.v, f.v, dt, f.mass)
        errors.append(np.abs((v_new - f.v) / dt - exact_rate).max() / np.abs(exact_rate).max())
    assert errors[1] < 2e-3, errors
    assert errors[0] / errors[1] > 5.0, errors                              # first order in dt


# ----------------------------------------------------------------------------- 3, 4
def newtonian_exact(y, t, mu, rho=1.0):
    """Start-up of plane Poiseuille flow from rest, walls at |y| = b (Fourier series)."""
    b = HALF_WIDTH
    u = G / (2 * mu) * (b * b - y * y)
    for k in range(1, 400, 2):
        lam = k * math.pi / (2 * b)
        u -= (16 * G * b * b / (mu * math.pi ** 3 * k ** 3)) * (-1) ** ((k - 1) // 2) * np.cos(lam * y) \
            * math.exp(-lam * lam * mu * t / rho)
    return u


TIMES = [0.1, 0.3, 0.6, 1.2]


def startup(law, B=HB_B, **options):
    params, x, walls = channel(20, law, B, **options)
    sim = Simulation(params, x, walls=walls)
    snaps = sim.run(TIMES[-1], output_times=TIMES)
    return sim, snaps


def test_newtonian_startup_converges_in_dt_to_the_explicit_run():
    """mu = 3 Pa s (rho = 1): the explicit viscous limit is 46x below the acoustic one.

    Measured, max relative L2 vs the explicit run over t = 0.1 / 0.3 / 0.6 / 1.2 s (at
    t = 0.1 s): backward Euler at CFL 0.5 / 0.25 / 0.125 (46x / 23x / 11.5x the explicit
    limit) 3.01 / 1.56 / 0.79 %, halving with dt (first order). Against the exact series
    the explicit run is within 0.61 %, the implicit one at 23x within 1.40 %. Bounds:
    each halving of dt at least 1.6x smaller; against the exact solution both within the
    explicit band of the 20-across channel, 3 % (test_poiseuille.py)."""
    law = newtonian(3.0)
    explicit_sim, explicit = startup(law)
    ratio = explicit_sim.dt_limits["acoustic"] / explicit_sim.dt_limits["viscous"]
    assert ratio > 40
    versus_explicit = {}
    for cfl in (0.5, 0.25, 0.125):
        sim, snaps = startup(law, viscous_integration="implicit", cfl=cfl)
        assert sim.binding_limit == "acoustic"
        versus_explicit[cfl] = max(l2_relative(s["velocities"][:, 0], r["velocities"][:, 0])
                                   for s, r in zip(snaps, explicit))
        if cfl == 0.25:      # 21x the explicit viscous limit
            assert sim.dt_next > 20 * explicit_sim.dt_next
            implicit_at_20x = snaps
    assert versus_explicit[0.5] > 1.6 * versus_explicit[0.25] > 1.6 ** 2 * versus_explicit[0.125], versus_explicit

    def exact_errors(snaps):
        return [l2_relative(s["velocities"][:, 0], newtonian_exact(s["positions"][:, 1], t, law.K))
                for s, t in zip(snaps, TIMES)]

    assert max(exact_errors(explicit)) < 0.03
    assert max(exact_errors(implicit_at_20x)) < 0.03, exact_errors(implicit_at_20x)


def test_hb_startup_against_fipy_at_the_acoustic_dt():
    """The HB channel of test_poiseuille.py (tau_c 0.3 Pa, K 0.5, n 0.5, B = 10 s; explicit
    viscous limit 46x below the acoustic one) from rest, at the acoustic dt.

    Measured L2 vs FiPy at t = 0.1 / 0.3 / 0.6 / 1.2 s: explicit 0.14 / 0.73 / 1.24 / 1.57 %;
    implicit, backward Euler with one Picard corrector (the default) 2.94 / 2.03 / 2.05 /
    2.03 % (without the corrector 3.48 / 2.91 / 2.83 / 2.58 %: backward Euler's first-order
    lag of the start-up transient, 8 steps in at t = 0.1 s); theta = 0.5 (Crank-Nicolson,
    the corrector at the mid-step velocity) 0.12 / 0.72 / 1.24 / 1.57 %, within 0.03 % of the
    explicit run (second order in time). Bounds: the explicit run's bound, 3 %
    (test_poiseuille.py), for both; Crank-Nicolson within 0.2 % of the explicit run."""
    from analytic import startup_poiseuille

    explicit_sim, explicit = startup(HB_LAW)
    rows = np.unique(np.round(explicit[0]["positions"][:, 1], 9))
    reference = startup_poiseuille(rows, np.array(TIMES), G=G, half_width=HALF_WIDTH, rho=1.0, rheology=HB_LAW,
                                   B=HB_B, n_cells=100)

    def errors(snaps):
        return [l2_relative(s["velocities"][:, 0], np.interp(s["positions"][:, 1], rows, reference[k]))
                for k, s in enumerate(snaps)]

    assert max(errors(explicit)) < 0.03
    for theta in (1.0, 0.5):
        sim, snaps = startup(HB_LAW, viscous_integration="implicit", implicit_theta=theta)
        assert sim.binding_limit == "acoustic" and sim.dt_next > 40 * explicit_sim.dt_next
        assert max(errors(snaps)) < 0.03, (theta, errors(snaps), errors(explicit))
        if theta == 0.5:
            assert max(l2_relative(s["velocities"][:, 0], r["velocities"][:, 0])
                       for s, r in zip(snaps, explicit)) < 0.002


# ----------------------------------------------------------------------------- 5
@pytest.mark.parametrize("B", [10.0, 1000.0])
@pytest.mark.parametrize("momentum", ["eq14", "eq12"])
def test_a_plug_is_stable_at_the_acoustic_dt(B, momentum):
    """Material A at rest (eta = B tau_c = 190 / 19,000 Pa s), a jittered periodic box with
    random velocities, 1000 steps at the acoustic dt (15x / 1400x the explicit viscous
    limit). eq. (14)'s explicit remainder must not grow: kinetic energy never above its
    start, and after the first steps it stays at the acoustic floor (measured 7.7e-5 of
    the initial value after 1000 steps for every case)."""
    dp, n_side = 0.003, 16
    length = n_side * dp
    rng = np.random.default_rng(2)
    x = (lattice_in_box(0, length, 0, length, dp) + rng.uniform(-0.3, 0.3, size=(n_side ** 2, 2)) * dp) % length
    v = rng.normal(0.0, 0.01, size=x.shape)
    params = SPHParameters(dp=dp, rho0=1410.0, rheology=HerschelBulkley(19.0, 3.5, 1 / 3), B=B, sound_speed=11.7,
                           gravity=(0.0, 0.0), momentum=momentum, periodic_x=(0, length), periodic_y=(0, length),
                           viscous_integration="implicit")
    sim = Simulation(params, x, fluid_velocities=v)
    plug_limit = params.cfl * params.viscous_dt_factor * params.rho0 * params.h ** 2 / (B * 19.0)   # eq. (19)
    assert sim.dt_next > 10 * plug_limit
    sim.advance(1000)
    ke = sim.diagnostics["kinetic_energy"]
    assert ke.max() <= ke[0]
    assert ke[-1] < 2e-4 * ke[0]
    assert ke[500:].max() <= 1.001 * ke[500]


@pytest.mark.parametrize("momentum", ["eq14", "eq12"])
def test_the_yield_surface_is_stable_at_the_acoustic_dt(momentum):
    """The steady HB channel (plug |y| < 0.3 m, two yield surfaces) started from its exact
    profile and run 2 s at the acoustic dt (46x the explicit viscous limit): it stays
    steady. Measured relative L2 against the exact profile after 2 s: eq. (14) 2.33 %
    (explicit 2.35 %, test_poiseuille.py); eq. (12) 36.3 % (explicit 36.5 %: its Cleary
    term's lattice factor at h = 1.3 dp, see the sph2d docstring); cross-flow below
    0.4 % of u_max. Bound: the explicit run's error + 1 %, cross-flow < 1 % u_max."""
    errors = {}
    for integration in ("explicit", "implicit"):
        params, x, walls = channel(20, HB_LAW, momentum=momentum, viscous_integration=integration)
        v0 = np.zeros_like(x)
        exact = regularised_poiseuille_velocity(x[:, 1], G=G, half_width=HALF_WIDTH, rheology=HB_LAW, B=HB_B)
        v0[:, 0] = exact
        sim = Simulation(params, x, walls=walls, fluid_velocities=v0)
        sim.run(2.0)
        snap = sim.snapshot()
        y, u = snap["positions"][:, 1], snap["velocities"][:, 0]
        assert np.abs(snap["velocities"][:, 1]).max() < 0.01 * U_MAX
        errors[integration] = l2_relative(u, regularised_poiseuille_velocity(y, G=G, half_width=HALF_WIDTH,
                                                                             rheology=HB_LAW, B=HB_B))
    assert errors["implicit"] < errors["explicit"] + 0.01, errors


# ----------------------------------------------------------------------------- 6
@pytest.mark.parametrize("solver", ["cg", "pairwise"])
def test_identical_runs_give_identical_bits_and_restore_continues_bit_for_bit(solver):
    params, x, walls, v = sheared_state("eq14")
    params = dataclasses.replace(params, viscous_integration="implicit", implicit_solver=solver)
    a = Simulation(params, x, walls=walls, fluid_velocities=v)
    a.advance(10)
    saved = a.state()
    a.advance(10)
    b = Simulation(params, x, walls=walls, fluid_velocities=v)
    b.advance(20)
    c = Simulation(params, x, walls=walls, fluid_velocities=v)
    c.restore(saved)
    c.advance(10)
    for name in ("x", "v", "rho", "acceleration", "eta"):
        assert np.array_equal(getattr(a.fluid, name), getattr(b.fluid, name)), name
        assert np.array_equal(getattr(a.fluid, name), getattr(c.fluid, name)), name
    assert a.binding_limit == c.binding_limit == "acoustic"
