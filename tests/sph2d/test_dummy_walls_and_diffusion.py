"""Two departures from the paper, both off by default: Adami et al. (2012) dummy walls
(``wall_model="dummy"``) and delta-SPH density diffusion (``density_diffusion``).

Dummy walls: a column of viscous mud at rest in a box of dummy rows must settle to the
hydrostatic pressure with its first row dp/2 above the bed surface (no eq. 18 cushion:
with the paper's line the first row floats ~1.6 dp above it), and the extrapolated wall
pressure must continue the hydrostatic field into the wall. delta-SPH: the diffusion
vanishes on a linear density field (Antuono's renormalised gradients; the plain
Molteni-Colagrossi term does not), smooths a perturbation, and conserves sum V_i D_i.
"""
import math

import numpy as np
import pytest

from analytic import HerschelBulkley, newtonian
from sph2d import SPHParameters, Simulation, Wall, boundaries
from sph2d.cases import lattice_in_box

G = 9.81


def dummy_box(width, height, dp, rows=3):
    """Bottom, left and right walls as ``rows`` rows of dummy particles at spacing dp, the
    surfaces at y = 0, x = 0 and x = width."""
    offsets = (np.arange(rows) + 0.5) * dp
    xs = np.arange(-rows, int(round(width / dp)) + rows) * dp + 0.5 * dp
    ys = np.arange(0, int(round(1.5 * height / dp))) * dp + 0.5 * dp
    bottom = np.concatenate([np.column_stack([xs, np.full_like(xs, -d)]) for d in offsets])
    left = np.concatenate([np.column_stack([np.full_like(ys, -d), ys]) for d in offsets])
    right = np.concatenate([np.column_stack([np.full_like(ys, width + d), ys]) for d in offsets])
    return [Wall(name, points, particle_volume=dp * dp)
            for name, points in (("bottom", bottom), ("left", left), ("right", right))]


def test_a_mud_column_settles_hydrostatic_on_dummy_walls():
    """Material A (eta up to B tau_c = 190 Pa s), 0.2 m x 0.2 m, dp = 1 cm, damped start
    (implicit viscosity, 1000 steps). Measured: mean |p - rho g (H - y)| / (rho g H) 0.009,
    first row 0.49 dp above the bed. Bounds: 5 % (laigle-a's bound on its damped start), and
    the first row within 0.15 dp of dp/2."""
    dp, width, height = 0.01, 0.2, 0.2
    fluid = lattice_in_box(0.0, width, 0.0, height, dp)
    params = SPHParameters(dp=dp, rho0=1410.0, rheology=HerschelBulkley(19.0, 3.5, 1 / 3), B=10.0,
                           sound_speed=10.0 * math.sqrt(G * height), gravity=(0.0, -G), momentum="eq14",
                           wall_model="dummy", viscous_integration="implicit")
    sim = Simulation(params, fluid, walls=dummy_box(width, height, dp))
    sim.relax(n_steps=1000)
    snap = sim.snapshot()
    y = snap["positions"][:, 1]
    hydrostatic = 1410.0 * G * (height - y)
    error = float(np.mean(np.abs(snap["pressure"] - hydrostatic)) / (1410.0 * G * height))
    bottom_row = y[y < dp].mean()
    print(f"hydrostatic error {error:.4f}, first row at {bottom_row / dp:.3f} dp")
    assert error < 0.05
    assert abs(bottom_row - 0.5 * dp) < 0.15 * dp


def test_the_wall_pressure_continues_the_hydrostatic_field():
    """p_w of Adami's eq. (27) for an exactly hydrostatic fluid: rho g (H - y_w) at the wall
    particles with a full fluid neighbourhood (interior of the bed), to 1 % of rho g H (the
    Shepard average of p_f + rho_f g (y_f - y_w) is exact for a linear p up to the
    variation of rho_f, 0.1 %)."""
    dp, width, height, c = 0.01, 0.3, 0.2, 14.0
    fluid = lattice_in_box(0.0, width, 0.0, height, dp)
    rho = 1000.0 + 1000.0 * G * (height - fluid[:, 1]) / c ** 2
    params = SPHParameters(dp=dp, rho0=1000.0, rheology=newtonian(1.0), sound_speed=c, gravity=(0.0, -G),
                           wall_model="dummy")
    sim = Simulation(params, fluid, walls=dummy_box(width, height, dp), fluid_densities=rho)
    wall_p = sim._dummy_walls[0]
    x_w, y_w = sim.walls.sorted_x[:, 0], sim.walls.sorted_x[:, 1]
    # the rows within a support of the fluid (the third, 2.5 dp deep, has no fluid neighbour
    # at h = 1.3 dp and keeps p = 0)
    interior = (y_w < 0.0) & (y_w > -2.0 * dp) & (x_w > 0.05) & (x_w < width - 0.05)
    exact = 1000.0 * G * (height - y_w[interior])
    assert np.abs(wall_p[interior] - exact).max() < 0.01 * 1000.0 * G * height


def periodic_params(dp, length, delta):
    return SPHParameters(dp=dp, rho0=1000.0, rheology=newtonian(1e-3), sound_speed=10.0, gravity=(0.0, 0.0),
                         density_diffusion=delta, periodic_x=(0.0, length), periodic_y=(0.0, length))


def test_density_diffusion_vanishes_on_a_linear_field_and_smooths_a_wave():
    """dp = 1 cm. (a) A free block (no walls, no periodicity) with rho linear in y, the
    hydrostatic shape. Where the support is full both the plain Molteni-Colagrossi term
    (the density Laplacian) and Antuono's corrected one vanish; in the two rows under the
    free surface the plain term does not (measured 3.0 and 39 kg/m^3/s at the second and top
    rows), and the renormalised gradients cut it by one to two orders (0.47 and 0.51; not
    to zero: the outermost row's moment matrix is floored, so its gradient is not exact).
    Bounds: interior below round-off, the surface rows at most 0.2 of the plain term.
    (b) A periodic box with a sinusoidal perturbation: D is anti-correlated with
    rho - mean (correlation < -0.99), and sum_i V_i D_i = 0 to round-off."""
    from sph2d import equations

    dp, length = 0.01, 0.3
    x = lattice_in_box(0.0, length, 0.0, length, dp)
    linear = 1000.0 * (1.0 + 0.01 * (length - x[:, 1]) / length)
    params = SPHParameters(dp=dp, rho0=1000.0, rheology=newtonian(1e-3), sound_speed=10.0, gravity=(0.0, 0.0),
                           density_diffusion=0.1)
    sim = Simulation(params, x, fluid_densities=linear, fluid_masses=linear * dp * dp)
    f = sim.fluid
    fp = sim.fluid_pairs
    plain = np.empty(f.n)
    equations.density_diffusion(fp, f.rho, f.mass,
                                np.zeros((f.n, 2)), 0.1 * sim.h * 10.0, plain)
    away = (f.x[:, 0] > 0.1) & (f.x[:, 0] < 0.2)
    interior = away & (f.x[:, 1] > 0.1) & (f.x[:, 1] < 0.2)
    surface = away & (f.x[:, 1] > length - 2 * dp)
    scale = 0.1 * sim.h * 10.0 * 0.01 * 1000.0 / (length * dp)   # delta h c |grad rho| / dp
    assert np.abs(sim._diffusion[interior]).max() < 1e-8 * scale
    assert np.abs(plain[interior]).max() < 1e-8 * scale
    assert np.all(np.abs(sim._diffusion[surface]) < 0.2 * np.abs(plain[surface]))

    wave = 1000.0 * (1.0 + 0.01 * np.sin(2 * np.pi * x[:, 0] / length))
    sim = Simulation(periodic_params(dp, length, 0.1), x, fluid_densities=wave, fluid_masses=wave * dp * dp)
    f = sim.fluid
    assert np.corrcoef(sim._diffusion, f.rho - f.rho.mean())[0, 1] < -0.99
    volume_rate = np.sum(f.mass / f.rho * sim._diffusion)
    assert abs(volume_rate) < 1e-12 * np.sum(f.mass / f.rho * np.abs(sim._diffusion))


@pytest.mark.parametrize("delta", [0.0, 0.1])
def test_density_diffusion_keeps_mass_and_momentum(delta):
    """A random cloud with random velocities, 40 steps: each particle's mass unchanged,
    linear momentum to round-off (the diffusion moves density, not momentum)."""
    dp, n_side = 0.01, 12
    length = n_side * dp
    rng = np.random.default_rng(5)
    x = (lattice_in_box(0.0, length, 0.0, length, dp) + 0.2 * dp * rng.uniform(-1, 1, (n_side ** 2, 2))) % length
    v = rng.normal(0.0, 0.1, size=x.shape)
    rho = 1000.0 * (1.0 + 0.01 * rng.uniform(-1, 1, size=len(x)))
    sim = Simulation(periodic_params(dp, length, delta), x, fluid_velocities=v, fluid_densities=rho)
    mass = sim.fluid.mass.copy()
    sim.advance(40)
    d = sim.diagnostics
    scale = np.sum(mass * np.hypot(v[:, 0], v[:, 1]))
    assert np.array_equal(np.sort(sim.fluid.mass), np.sort(mass))
    for key in ("momentum_x", "momentum_y"):
        assert np.max(np.abs(d[key] - d[key][0])) < 1e-12 * scale * 40


@pytest.mark.parametrize("mirror", ["linear", "adami"])
def test_the_mirrored_velocity_continues_a_linear_shear_through_a_no_slip_surface(mirror):
    """Dummy rows under a periodic channel's fluid in the linear shear u = a (y + b), zero on
    the bottom wall's no-slip surface y = -b (the top wall, at rest under a moving fluid, is
    not read). The exact continuation is u_w = a (y_w + b) = -a d_w. The linear mirror (the
    default) extrapolates each fluid velocity by the ratio of the distances: exact to
    round-off in every wall row with fluid neighbours. Adami's 2 v_wall - <v_f> gives
    -a <d_f>, the shear at the neighbours' mean depth: measured here 1.08 / 0.33 of the exact
    value in the first / second row (d_w = dp/2 and 3 dp/2), so the 5 % bound must fail."""
    from sph2d.cases import poiseuille_channel

    n_across, b, a = 20, 1.0, 0.7
    channel = poiseuille_channel(n_across, b, wall_layers=3)
    dp = 2.0 * b / n_across
    fluid = channel.fluid_positions
    velocities = np.column_stack([a * (fluid[:, 1] + b), np.zeros(len(fluid))])
    params = SPHParameters(dp=dp, rho0=1.0, rheology=newtonian(1.0), sound_speed=10.0, gravity=(0.0, 0.0),
                           momentum="eq14", kernel="cubic_spline", wall_model="dummy", dummy_mirror=mirror,
                           periodic_x=channel.periodic_x, domain=channel.domain)
    sim = Simulation(params, fluid, walls=channel.walls, fluid_velocities=velocities)
    y_w = sim.walls.sorted_x[:, 1]
    u_w = sim._wall_viscous_velocity[:, 0]
    exact = a * (y_w + b)
    for depth in (0.5 * dp, 1.5 * dp):            # the third row has no fluid neighbour
        row = np.isclose(y_w, -b - depth)
        assert row.sum() == 10
        error = np.abs(u_w[row] - exact[row]).max() / (a * depth)
        print(f"{mirror}: row at d_w = {depth / dp:.1f} dp, u_w / exact = {u_w[row].mean() / exact[row].mean():.3f}")
        if mirror == "linear":
            assert error < 1e-12
        else:
            assert error > 0.05
