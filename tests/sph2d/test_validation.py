"""Bad input raises a clear ValueError naming the field, before any kernel runs; an
unstable run stops with a message saying when and where and keeps the last good state."""
import math

import numpy as np
import pytest

from analytic import HerschelBulkley, newtonian
from sph2d import SPHParameters, Simulation, SimulationUnstable, Wall
from sph2d.cases import lattice_in_box, wall_segment

WATER = newtonian(1e-3)


def params(**kw):
    base = dict(dp=0.01, rho0=1000.0, rheology=WATER, sound_speed=10.0)
    base.update(kw)
    return SPHParameters(**base)


@pytest.mark.parametrize("field, value, words", [
    ("dp", 0.0, "dp"), ("dp", -1.0, "dp"), ("dp", math.nan, "dp"),
    ("rho0", -1000.0, "rho0"), ("cfl", 0.0, "cfl"), ("cfl", 1.5, "cfl"),
    ("B", 0.0, "B"), ("sound_speed", -1.0, "sound_speed"), ("h_factor", 0.0, "h_factor"),
    ("kernel", "gaussian", "kernel"), ("momentum", "eq13", "momentum"),
    ("gravity", (0.0, math.inf), "gravity"), ("gravity", 9.81, "gravity"),
    ("boundary_stiffness", -1.0, "boundary_stiffness"), ("beta", 0.0, "beta"),
    ("periodic_x", (0.0, 0.01), "periodic_x"), ("periodic_x", (1.0, 0.0), "periodic_x"),
    ("rheology", "water", "rheology"), ("domain", (0, 1, 1, 0), "domain"),
    ("rheology", HerschelBulkley(0.0, 1.0, 0.5), "infinite viscosity at rest"),
    ("wall_stress_form", "yes", "wall_stress_form"),
    ("wall_model", "ghost", "wall_model"), ("dummy_mirror", "quadratic", "dummy_mirror"),
    ("initial_density", "lithostatic", "initial_density"),
])
def test_bad_parameters(field, value, words):
    with pytest.raises(ValueError, match=words):
        params(**{field: value})


def test_sound_speed_from_mach():
    p = SPHParameters(dp=0.01, rho0=1000.0, rheology=WATER, u_ref=2.0, mach=0.2)
    assert p.sound_speed == pytest.approx(10.0)
    with pytest.raises(ValueError, match="u_ref"):
        SPHParameters(dp=0.01, rho0=1000.0, rheology=WATER)


def test_bad_particles():
    p = params(domain=(0.0, 1.0, 0.0, 1.0))
    x = lattice_in_box(0.1, 0.2, 0.1, 0.2, 0.01)
    with pytest.raises(ValueError, match="empty"):
        Simulation(p, np.empty((0, 2)))
    bad = x.copy(); bad[3, 0] = np.nan
    with pytest.raises(ValueError, match="non-finite.*particle 3"):
        Simulation(p, bad)
    out = x.copy(); out[5] = (2.0, 0.5)
    with pytest.raises(ValueError, match="fluid particle 5.*outside the domain"):
        Simulation(p, out)
    with pytest.raises(ValueError, match="fluid_densities"):
        Simulation(p, x, fluid_densities=-np.ones(len(x)))
    with pytest.raises(ValueError, match="shape"):
        Simulation(p, x, fluid_velocities=np.zeros((len(x) + 1, 2)))
    with pytest.raises(ValueError, match="Wall 'bed' velocity"):
        Wall("bed", wall_segment((0, 0), (1, 0), 0.003), velocity=(math.nan, 0.0))
    with pytest.raises(ValueError, match="wall particle"):
        Simulation(p, x, walls=[Wall("bed", wall_segment((0, -1), (1, -1), 0.003))])


def test_fluid_overlapping_a_wall_is_refused():
    """A wall line through the fluid block: refused, naming the wall; dp/2 clearance is fine."""
    p = params(domain=(-0.1, 1.0, -0.1, 1.0))
    fluid = lattice_in_box(0.1, 0.2, 0.1, 0.2, 0.01)          # rows at y = 0.105 ... 0.195
    with pytest.raises(ValueError, match="wall 'gate'.*overlaps the wall"):
        Simulation(p, fluid, walls=[Wall("bed", wall_segment((0, 0.1), (1, 0.1), 0.003)),
                                    Wall("gate", wall_segment((0.125, 0.0), (0.125, 0.3), 0.003))])
    Simulation(p, fluid, walls=[Wall("bed", wall_segment((0, 0.1), (1, 0.1), 0.0025))])


def test_remove_unknown_wall():
    p = params(domain=(-0.1, 1.0, -0.1, 1.0))
    sim = Simulation(p, lattice_in_box(0.1, 0.2, 0.1, 0.2, 0.01),
                     walls=[Wall("bed", wall_segment((0, 0), (1, 0), 0.003))])
    with pytest.raises(ValueError, match="no wall named 'gate'"):
        sim.remove_wall("gate")
    sim.remove_wall("bed")
    assert sim.walls.n == 0


def test_unstable_run_reports_when_and_where_and_keeps_last_good_state():
    """Two particles shot at each other at 5x the sound speed: the density bound trips."""
    p = params(gravity=(0.0, 0.0), max_density_deviation=0.05, cfl=1.0)
    x = lattice_in_box(0.0, 0.1, 0.0, 0.1, 0.01)
    v = np.zeros_like(x)
    v[:, 0] = np.where(x[:, 0] < 0.05, 50.0, -50.0)
    sim = Simulation(p, x, fluid_velocities=v)
    with pytest.raises(SimulationUnstable, match=r"t = .* s \(step \d+\).*fluid particle \d+") as info:
        sim.run(1.0)
    err = info.value
    assert err.step >= 1 and err.time > 0.0 and 0 <= err.particle < len(x)
    # last good state kept: finite and within the bound
    assert sim.time < err.time
    assert np.all(np.abs(sim.fluid.rho - 1000.0) / 1000.0 <= 0.05)
    assert np.isfinite(sim.fluid.x).all()


def test_translated_wall_keeps_its_no_slip_surface():
    rows = np.array([[0.0, -0.5], [1.0, -0.5], [0.0, -1.5]])
    wall = Wall("bottom", rows, velocity=(0.1, 0.0), particle_volume=1.0,
                no_slip_surface=((0.0, 0.0), (0.0, 2.0)))
    moved = wall.translated((0.5, 3.0), name="bed")
    assert moved.name == "bed" and wall.name == "bottom"
    np.testing.assert_allclose(moved.positions, rows + [0.5, 3.0])
    assert moved.no_slip_surface == ((0.5, 3.0), (0.0, 1.0))
    assert moved.velocity == wall.velocity and moved.particle_volume == wall.particle_volume
    assert Wall("line", rows).translated((0.0, 1.0)).no_slip_surface is None
