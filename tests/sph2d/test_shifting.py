"""Particle shifting (sph2d.shifting, ``SPHParameters.shifting``): zero on a perfect
lattice and at rest, back towards the lattice on a disordered one, never at a free
surface nor next to the paper's walls. (Mass and linear momentum under shifting:
tests/sph2d/test_conservation.py.)"""
import numpy as np
import pytest

from analytic import HerschelBulkley
from sph2d import SPHParameters, Simulation, Wall, equations, shifting
from sph2d.cases import lattice_in_box

DP = 0.01
LAW = HerschelBulkley(0.5, 0.5, 1.0)


def params(length_x, length_y=None, **options):
    """Water-like box without gravity, periodic in x (and in y when ``length_y`` is given)."""
    return SPHParameters(dp=DP, rho0=1000.0, rheology=LAW, B=10.0, sound_speed=5.0, gravity=(0.0, 0.0),
                         momentum="eq14", periodic_x=(0.0, length_x),
                         periodic_y=None if length_y is None else (0.0, length_y),
                         domain=None if length_y is not None else (0.0, length_x, -1.0, 1.0),
                         max_density_deviation=1.0, **options)


def displacements(sim, v, dt):
    """The shift the solver would apply after a step of dt with end velocities v (sorted order)."""
    out = np.empty_like(v)
    shifting.shift_displacements(sim._shift_gradient, sim._shifted, v, sim.params.shifting * sim.h, dt, out)
    return out


@pytest.mark.parametrize("value", [-0.5, 10.5, float("nan")])
def test_a_shifting_coefficient_outside_0_to_10_is_refused(value):
    with pytest.raises(ValueError, match="shifting"):
        params(0.1, 0.1, shifting=value)


def test_no_shift_on_a_perfect_lattice_nor_at_rest():
    """A periodic lattice translating at 0.1 m/s: grad C is zero by symmetry, so 40 shifted
    steps leave the particles where the unshifted run puts them (to round-off). A jittered
    cloud at rest is not shifted either (the shift scales with |v|)."""
    n_side = 12
    length = n_side * DP
    x = lattice_in_box(0.0, length, 0.0, length, DP)
    v = np.tile([0.1, 0.0], (len(x), 1))
    runs = []
    for coefficient in (0.0, 2.0):
        sim = Simulation(params(length, length, shifting=coefficient), x, fluid_velocities=v)
        sim.advance(40)
        order = np.argsort(sim.fluid.ids)
        runs.append(sim.fluid.x[order])
    assert np.max(np.abs(runs[1] - runs[0])) < 1e-12 * DP
    rng = np.random.default_rng(3)
    jittered = (x + 0.2 * DP * rng.uniform(-1, 1, x.shape)) % length
    sim = Simulation(params(length, length, shifting=2.0), jittered)
    assert np.abs(sim._shift_gradient).max() > 1.0 / length       # a real gradient ...
    assert np.all(displacements(sim, sim.fluid.v, 1e-3) == 0.0)   # ... and no shift at rest


def test_the_shift_moves_particles_back_towards_their_lattice_sites():
    """Periodic lattice, each particle displaced by a small random offset e (0.05 dp): the
    shift points back, against e (correlation < -0.7 over all components: measured -0.82,
    not -1 since each shift answers the neighbours' offsets too; a random direction gives
    0), and one step in which the particles travel dp/10 leaves the cloud closer to the
    lattice (rms offset 0.69 of the initial, measured; asserted < 0.8)."""
    n_side = 12
    length = n_side * DP
    sites = lattice_in_box(0.0, length, 0.0, length, DP)
    rng = np.random.default_rng(11)
    offset = 0.05 * DP * rng.uniform(-1, 1, sites.shape)
    sim = Simulation(params(length, length, shifting=2.0), sites + offset)
    ids = sim.fluid.ids
    v = np.tile([1.0, 0.0], (len(sites), 1))
    shift = displacements(sim, v, 0.1 * DP)          # the particles travel dp/10 in the step
    assert np.corrcoef(shift.ravel(), offset[ids].ravel())[0, 1] < -0.7
    remaining = offset[ids] + shift
    assert np.sqrt(np.mean(remaining ** 2)) < 0.8 * np.sqrt(np.mean(offset ** 2))


def test_neither_a_free_surface_nor_its_neighbours_are_shifted():
    """A jittered layer 8 particles deep, periodic in x, free above and below. The surface
    rows are surface particles (their M_i's smallest eigenvalue below SURFACE_EIGENVALUE),
    nothing else is (the measured ranges in sph2d.shifting); the surface particles and the
    particles within their support (two rows beneath each surface) are not shifted; the
    middle rows, 3 dp from either surface (beyond the 2.6 dp support), are, by the full
    -A h |v| dt grad C."""
    length = 12 * DP
    rng = np.random.default_rng(2)
    x = lattice_in_box(0.0, length, 0.0, 8 * DP, DP) + 0.1 * DP * rng.uniform(-1, 1, (96, 2))
    sim = Simulation(params(length, shifting=2.0), x)
    v = np.tile([1.0, 0.0], (len(x), 1))
    dt = 0.5 * DP
    shift = displacements(sim, v, dt)
    moment = np.empty((len(x), 3))
    equations.gradient_moment(sim.fluid_pairs, sim.fluid.rho, sim.fluid.mass, moment)
    matrices = np.stack([np.stack([moment[:, 0], moment[:, 1]], -1), np.stack([moment[:, 1], moment[:, 2]], -1)], -2)
    surface = np.linalg.eigvalsh(matrices)[:, 0] < shifting.SURFACE_EIGENVALUE
    rows = np.round((sim.fluid.x[:, 1] - 0.5 * DP) / DP)
    assert np.array_equal(surface, (rows == 0) | (rows == 7))
    assert np.array_equal(sim._shifted, (rows == 3) | (rows == 4))
    full = -2.0 * sim.h * 1.0 * dt * sim._shift_gradient
    np.testing.assert_allclose(shift[sim._shifted], full[sim._shifted], rtol=1e-12, atol=0.0)
    assert np.all(shift[~sim._shifted] == 0.0)
    assert np.all(np.linalg.norm(full[~sim._shifted], axis=1) > 0.0)     # a shift was there to withhold


@pytest.mark.parametrize("wall_model", ["repulsive", "dummy"])
def test_next_to_the_papers_walls_the_wall_force_alone_sets_the_distance(wall_model):
    """A layer on a bed, periodic in x: on the paper's single line (eq. 18) the fluid with
    a wall particle in its support is not shifted; on three dummy rows (a full support
    through the wall) the bed row is shifted like the interior."""
    length = 12 * DP
    rng = np.random.default_rng(8)
    x = lattice_in_box(0.0, length, 0.0, 8 * DP, DP) + 0.1 * DP * rng.uniform(-1, 1, (96, 2))
    if wall_model == "repulsive":
        bed = Wall("bed", np.column_stack([np.arange(36) * DP / 3, np.full(36, -DP)]))
    else:
        xs = (np.arange(12) + 0.5) * DP
        bed = Wall("bed", np.concatenate([np.column_stack([xs, np.full(12, -(k + 0.5) * DP)]) for k in range(3)]),
                   particle_volume=DP * DP)
    sim = Simulation(params(length, shifting=2.0, wall_model=wall_model, boundary_stiffness=0.1), x, walls=[bed])
    near_wall = np.diff(sim.wall_pairs.offsets) > 0
    assert near_wall.sum() >= 24                              # the two bed rows at least
    if wall_model == "repulsive":
        assert not np.any(sim._shifted[near_wall])
    else:
        bed_row = np.round((sim.fluid.x[:, 1] - 0.5 * DP) / DP) == 0
        assert np.mean(sim._shifted[bed_row]) > 0.8
