"""Conservation on random particle clouds without gravity and walls.

Mass: each particle's mass is constant by construction (checked exactly). Linear momentum: every pair force is antisymmetric, so sum_i m_i v_i changes only by
round-off; we allow 1e-12 of the momentum scale sum_i m_i |v_i| per step (double
precision on sums of O(1e4) terms), about 1e4 times below what a single asymmetric term
would produce. Angular momentum:
eq. (12)'s pair forces are central and the position Verlet kick is torque-free at the
mid-point, so L = sum m x cross v is conserved to round-off in a free cluster.
"""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from analytic import HerschelBulkley
from sph2d import SPHParameters, Simulation
from sph2d.cases import lattice_in_box

rheologies = st.builds(HerschelBulkley, tau_c=st.floats(0.01, 5.0), K=st.floats(0.01, 2.0),
                       n=st.floats(0.3, 1.5)) | st.builds(HerschelBulkley, tau_c=st.just(0.0),
                                                         K=st.floats(0.01, 2.0), n=st.floats(1.0, 1.5))


def random_cloud(seed, n_side, dp, jitter=0.2):
    rng = np.random.default_rng(seed)
    x = lattice_in_box(0.0, n_side * dp, 0.0, n_side * dp, dp)
    x += jitter * dp * rng.uniform(-1, 1, size=x.shape)
    v = rng.normal(0.0, 0.1, size=x.shape)
    rho = 1000.0 * (1.0 + 0.01 * rng.uniform(-1, 1, size=len(x)))
    mass = 1000.0 * dp * dp * (1.0 + 0.3 * rng.uniform(-1, 1, size=len(x)))
    return x, v, rho, mass


def run_and_check_periodic_box(x, v, rho, mass, length, steps, **options):
    """Run the cloud ``steps`` steps in a periodic box (no gravity) with ``options`` of
    SPHParameters, and assert mass (each particle's, exactly; the total to summation order)
    and linear momentum (1e-12 of sum m |v| per step). Returns the simulation."""
    options = {"gravity": (0.0, 0.0), **options}
    params = SPHParameters(dp=0.01, rho0=1000.0, B=10.0, sound_speed=5.0,
                           periodic_x=(0.0, length), periodic_y=(0.0, length), max_density_deviation=1.0,
                           **options)
    sim = Simulation(params, x, fluid_velocities=v, fluid_densities=rho, fluid_masses=mass)
    sim.advance(steps)
    d = sim.diagnostics
    scale = np.sum(mass * np.hypot(v[:, 0], v[:, 1]))
    for key in ("momentum_x", "momentum_y"):
        assert np.max(np.abs(d[key] - d[key][0])) < 1e-12 * scale * steps
    # mass: each particle keeps its mass exactly (arrays are permuted, so compare sorted);
    # the total differs only by summation order (1e-15 relative)
    assert np.array_equal(np.sort(sim.fluid.mass), np.sort(mass))
    assert np.max(np.abs(d["total_mass"] - mass.sum())) < 1e-14 * mass.sum()
    assert np.isfinite(d["kinetic_energy"]).all()
    return sim


VISCOUS_PATHS = [{"viscous_integration": "explicit"},
                 {"viscous_integration": "implicit", "implicit_solver": "cg"},
                 {"viscous_integration": "implicit", "implicit_solver": "pairwise"}]


@pytest.mark.parametrize("viscous", VISCOUS_PATHS, ids=["explicit", "implicit-cg", "implicit-pairwise"])
@pytest.mark.parametrize("momentum", ["eq12", "eq14"])
@pytest.mark.parametrize("gradient_correction, morris_fraction", [("off", 0.0), ("stress", 1.0)])
@settings(max_examples=settings.default.max_examples // 4)  # a share of the profile's budget
@given(seed=st.integers(0, 2**20), law=rheologies)
def test_linear_momentum_and_mass_periodic_box(viscous, momentum, gradient_correction, morris_fraction, seed, law):
    """Both the paper's sums and the default corrected / Morris-split ones (whose pair
    terms are antisymmetric by construction, see sph2d.equations), with explicit and
    implicit viscosity (sph2d.implicit: the pair exchanges conserve momentum exactly;
    conjugate gradients do so after removing the residual's mass-weighted mean)."""
    dp, n_side = 0.01, 12
    x, v, rho, mass = random_cloud(seed, n_side, dp)
    run_and_check_periodic_box(x, v, rho, mass, n_side * dp, 40, rheology=law, momentum=momentum,
                               gradient_correction=gradient_correction, morris_fraction=morris_fraction, **viscous)


def test_the_momentum_check_catches_a_net_force_far_below_one_pair_term():
    """Control: the same check fails when a net force acts. A body force of 1e-8 m/s^2 (1e-9 g)
    on the 144-particle cloud gives an impulse sum m g t about 100x the check's round-off
    allowance over 40 steps, while one pair force of this cloud is ~1e4x that allowance (the
    module docstring): a single term that broke antisymmetry would be caught with room."""
    dp, n_side = 0.01, 12
    x, v, rho, mass = random_cloud(3, n_side, dp)
    law = HerschelBulkley(1.0, 1.0, 1.0)
    run_and_check_periodic_box(x, v, rho, mass, n_side * dp, 40, rheology=law)   # passes without
    with pytest.raises(AssertionError):
        run_and_check_periodic_box(x, v, rho, mass, n_side * dp, 40, rheology=law, gravity=(1e-8, 0.0))


@settings(max_examples=settings.default.max_examples // 5)  # a share of the profile's budget
@given(seed=st.integers(0, 2**20), law=rheologies, coefficient=st.floats(0.5, 6.0),
       delta=st.sampled_from([0.0, 0.1]), momentum=st.sampled_from(["eq12", "eq14"]))
def test_particle_shifting_keeps_mass_and_linear_momentum(seed, law, coefficient, delta, momentum):
    """Particle shifting (sph2d.shifting) moves positions only: on a random cloud, 30 steps
    with and without it, each particle keeps its mass and sum m v changes only by round-off
    in both, and the shifted positions do differ from the unshifted run's (the shift acted)."""
    dp, n_side = 0.01, 10
    x, v, rho, mass = random_cloud(seed, n_side, dp)
    L = n_side * dp
    final = []
    for a in (0.0, coefficient):
        sim = run_and_check_periodic_box(x, v, rho, mass, L, 30, rheology=law, momentum=momentum,
                                         density_diffusion=delta, shifting=a)
        final.append(sim.fluid.x[np.argsort(sim.fluid.ids)])
    moved = np.abs(final[1] - final[0]) % L
    assert np.max(np.minimum(moved, L - moved)) > 1e-4 * dp


@settings(max_examples=settings.default.max_examples // 4)  # a share of the profile's budget
@given(seed=st.integers(0, 2**20), law=rheologies)
def test_angular_momentum_free_cluster_eq12(seed, law):
    dp, n_side, steps = 0.01, 10, 40
    x, v, rho, mass = random_cloud(seed, n_side, dp)
    centre = x.mean(axis=0)
    v += 0.5 * np.column_stack([-(x[:, 1] - centre[1]), x[:, 0] - centre[0]]) / (n_side * dp)  # spin
    params = SPHParameters(dp=dp, rho0=1000.0, rheology=law, B=10.0, sound_speed=5.0, gravity=(0.0, 0.0),
                           momentum="eq12", max_density_deviation=1.0)
    sim = Simulation(params, x, fluid_velocities=v, fluid_densities=rho, fluid_masses=mass)

    def angular(s):
        f = s.fluid
        return np.sum(f.mass * (f.x[:, 0] * f.v[:, 1] - f.x[:, 1] * f.v[:, 0]))

    L0 = angular(sim)
    scale = np.sum(mass * np.hypot(x[:, 0], x[:, 1]) * np.hypot(v[:, 0], v[:, 1]))
    sim.advance(steps)
    assert abs(angular(sim) - L0) < 1e-12 * scale * steps
    assert np.array_equal(np.sort(sim.fluid.mass), np.sort(mass))


def test_eq14_does_not_conserve_angular_momentum_exactly():
    """Control: the same check fails for eq. (14) (non-central viscous pair forces), which
    shows the angular-momentum test can fail."""
    dp, n_side = 0.01, 10
    x, v, rho, mass = random_cloud(7, n_side, dp)
    law = HerschelBulkley(1.0, 1.0, 1.0)
    params = SPHParameters(dp=dp, rho0=1000.0, rheology=law, sound_speed=5.0, gravity=(0.0, 0.0),
                           momentum="eq14", max_density_deviation=1.0)
    sim = Simulation(params, x, fluid_velocities=v, fluid_densities=rho, fluid_masses=mass)
    f = sim.fluid
    L0 = np.sum(f.mass * (f.x[:, 0] * f.v[:, 1] - f.x[:, 1] * f.v[:, 0]))
    sim.advance(40)
    f = sim.fluid
    L1 = np.sum(f.mass * (f.x[:, 0] * f.v[:, 1] - f.x[:, 1] * f.v[:, 0]))
    scale = np.sum(mass * np.hypot(x[:, 0], x[:, 1]) * np.hypot(v[:, 0], v[:, 1]))
    assert abs(L1 - L0) > 1e-9 * scale


@pytest.mark.parametrize("solver", ["cg", "pairwise"])
@pytest.mark.parametrize("momentum", ["eq12", "eq14"])
@settings(max_examples=3 * settings.default.max_examples // 8)  # a share of the profile's budget
@given(seed=st.integers(0, 2**20), law=rheologies, log_stiffness=st.floats(-3.0, 4.0),
       with_walls=st.booleans())
def test_the_implicit_viscous_step_never_raises_the_kinetic_energy(solver, momentum, seed, law, log_stiffness,
                                                                 with_walls):
    """The viscous sub-step alone (sph2d.implicit), on a random cloud, optionally between
    walls at rest, at dt = X rho h^2 / eta_max with the governing number X drawn over
    1e-3 .. 1e4 (explicit eq. 19: X <= 0.1): kinetic energy never rises (CG solved to
    1e-12, so the bound is 1e-10 relative; each pairwise exchange is exactly dissipative:
    round-off only). Without walls, momentum is unchanged to round-off."""
    from sph2d import Wall

    dp, n_side = 0.01, 10
    x, v, rho, mass = random_cloud(seed, n_side, dp)
    L = n_side * dp
    walls = []
    if with_walls:
        line = np.column_stack([np.arange(3 * n_side) * dp / 3, np.zeros(3 * n_side)])
        walls = [Wall("bottom", line - [0.0, 0.5 * dp]), Wall("top", line + [0.0, L + 0.5 * dp])]
    params = SPHParameters(dp=dp, rho0=1000.0, rheology=law, B=10.0, sound_speed=5.0, gravity=(0.0, 0.0),
                           momentum=momentum, periodic_x=(0.0, L), periodic_y=None if with_walls else (0.0, L),
                           max_density_deviation=1.0, viscous_integration="implicit", implicit_solver=solver,
                           implicit_tolerance=1e-12)
    sim = Simulation(params, x, walls=walls, fluid_velocities=v, fluid_densities=rho, fluid_masses=mass)
    f = sim.fluid
    eta_max = float(f.eta.max())
    if not eta_max > 0.0:
        return
    dt = 10.0 ** log_stiffness * params.rho0 * params.h ** 2 / eta_max
    v_star = f.v.copy()
    v_new = sim._implicit_solve(v_star, v_star, v_star, dt, f.mass)
    before = 0.5 * np.sum(f.mass * (v_star ** 2).sum(axis=1))
    after = 0.5 * np.sum(f.mass * (v_new ** 2).sum(axis=1))
    assert after <= before * (1.0 + (1e-10 if solver == "cg" else 1e-13))
    if not with_walls:
        scale = np.sum(f.mass * np.hypot(v_star[:, 0], v_star[:, 1]))
        assert np.abs((f.mass[:, None] * (v_new - v_star)).sum(axis=0)).max() < 1e-12 * scale
