"""Snapshot round trip (.npz layout of sph2d.io), run() output times, diagnostics."""
import numpy as np

from analytic import newtonian
from sph2d import SPHParameters, Simulation, Wall, io
from sph2d.cases import lattice_in_box, wall_segment


def small_sim():
    p = SPHParameters(dp=0.01, rho0=1000.0, rheology=newtonian(1e-3), sound_speed=5.0,
                      boundary_stiffness=1.0, domain=(-0.05, 0.25, -0.05, 0.3))
    x = lattice_in_box(0.0, 0.1, 0.0, 0.1, 0.01)
    return Simulation(p, x, walls=[Wall("bed", wall_segment((-0.01, -0.005), (0.2, -0.005), 0.01 / 3))])


def test_snapshot_round_trip(tmp_path):
    sim = small_sim()
    sim.run(0.01)
    path = tmp_path / "snap.npz"
    io.save_snapshot(path, sim)
    loaded = io.load_snapshot(path)
    snap = sim.snapshot()
    assert set(io.SNAPSHOT_KEYS) <= set(loaded)
    for key in io.SNAPSHOT_KEYS:
        np.testing.assert_array_equal(loaded[key], snap[key])
    # original particle order: the particle that started at index k is snapshot row k
    assert np.allclose(snap["positions"], sim.fluid.x[np.argsort(sim.fluid.ids)])
    assert snap["positions"].shape == (100, 2) and snap["pressure"].shape == (100,)


def test_run_hits_output_times_exactly():
    sim = small_sim()
    seen = []
    sim.run(0.02, output_times=[0.0, 0.005, 0.013, 0.02], on_output=lambda s: seen.append(s.time))
    assert np.allclose(seen, [0.0, 0.005, 0.013, 0.02], rtol=0, atol=1e-12)
    d = sim.diagnostics
    assert len(d["time"]) == sim.step_count + 1
    assert np.allclose(np.cumsum(d["dt"]), d["time"])
    assert set(d) == {"time", "dt", "kinetic_energy", "total_mass", "momentum_x", "momentum_y",
                      "max_speed", "max_density_deviation"}
