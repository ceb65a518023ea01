"""sph2d.gauges on particle lattices whose thickness, front and deposit are known exactly.

A block of particles on a square lattice of spacing dp, centres at (i + 1/2) dp, has a
free surface exactly at its top edge: layer_thickness must return the block height to
round-off (1e-12 relative), whatever dp and the station; anything else is a bug in the
window or free-surface criterion, not a resolution effect.

The volume front x_q (x beyond which a fraction q of the volume lies, each particle's
volume spread over its cell) is exact for a block: its volume is uniform over [x0, x0 + L],
so x_q = x0 + (1 - q) L to round-off; for a wedge-shaped profile the particle and the cell
versions agree with the exact L (1 - sqrt(q)) to the resolution (one cell).

The volume thickness (volume per bed length on bins, same convention) of a block is its
height on every bin that lies inside the block, to round-off, and the bins hold the
total volume exactly whatever the bin width and the particles' disorder.
"""
import numpy as np
import pytest
from hypothesis import given, strategies as st

from sph2d.gauges import (downstream_volume_front, front_position, layer_thickness,
                          thickness_profile, volume_front, volume_thickness_profile)


def block(x0, length, height, dp):
    nx, ny = int(round(length / dp)), int(round(height / dp))
    gx, gy = np.meshgrid(x0 + (np.arange(nx) + 0.5) * dp, (np.arange(ny) + 0.5) * dp)
    return gx.ravel(), gy.ravel()


@given(dp=st.floats(1e-3, 2e-2), layers=st.integers(1, 40), columns=st.integers(8, 60),
       where=st.floats(0.2, 0.8))
def test_block_thickness_is_its_height(dp, layers, columns, where):
    x, y = block(0.0, columns * dp, layers * dp, dp)
    station = where * columns * dp
    assert layer_thickness(x, y, dp, [station])[0] == pytest.approx(layers * dp, rel=1e-12)


@given(dp=st.floats(1e-3, 2e-2), layers=st.integers(1, 20), lift=st.floats(2.5, 10.0))
def test_spray_above_a_gap_is_not_layer(dp, layers, lift):
    x, y = block(0.0, 20 * dp, layers * dp, dp)
    # a droplet more than gap_factor * dp above the top particle
    x = np.append(x, 10 * dp)
    y = np.append(y, (layers - 0.5) * dp + lift * dp)
    assert layer_thickness(x, y, dp, [10 * dp])[0] == pytest.approx(layers * dp, rel=1e-12)


@given(dp=st.floats(1e-3, 2e-2), layers=st.integers(1, 30), lift=st.floats(0.0, 1.5))
def test_wall_gap_under_the_layer_is_not_counted(dp, layers, lift):
    """A block floating ``lift * dp`` above the bed line (the wall force's stand-off)."""
    x, y = block(0.0, 20 * dp, layers * dp, dp)
    assert layer_thickness(x, y + lift * dp, dp, [10 * dp])[0] == pytest.approx(layers * dp, rel=1e-12)


def test_detached_from_bed_is_dry_and_empty_window_is_zero():
    dp = 0.01
    x, y = block(0.0, 0.2, 0.05, dp)
    assert layer_thickness(x, y + 0.1, dp, [0.1])[0] == 0.0
    assert layer_thickness(x, y, dp, [0.5])[0] == 0.0


@given(dp=st.floats(1e-3, 2e-2), columns=st.integers(5, 50), droplet_gap=st.integers(4, 20))
def test_front_is_block_edge_and_ignores_droplets_ahead(dp, columns, droplet_gap):
    x, y = block(0.0, columns * dp, 3 * dp, dp)
    x = np.append(x, columns * dp + droplet_gap * dp)
    y = np.append(y, 0.5 * dp)
    assert front_position(x, y, dp) == pytest.approx(columns * dp, rel=1e-9)


def test_front_ignores_a_thin_residue_left_behind():
    """A reservoir residue (one layer, upstream) cut off by a dry gap from the main body."""
    dp = 0.01
    residue_x, residue_y = block(-0.5, 0.1, dp, dp)          # 10 particles
    body_x, body_y = block(0.2, 0.5, 0.05, dp)               # 250 particles, ends at 0.7 m
    x = np.concatenate([residue_x, body_x])
    y = np.concatenate([residue_y, body_y])
    assert front_position(x, y, dp) == pytest.approx(0.7, rel=1e-9)


def test_front_of_two_large_parts_is_the_downstream_one():
    dp = 0.01
    a_x, a_y = block(0.0, 0.3, 0.03, dp)
    b_x, b_y = block(0.5, 0.3, 0.03, dp)
    assert front_position(np.concatenate([a_x, b_x]), np.concatenate([a_y, b_y]), dp) == \
        pytest.approx(0.8, rel=1e-9)


def test_deposit_profile_of_a_staircase():
    dp = 0.005
    xs, ys = [], []
    for step in range(5):  # columns 4 dp wide, 1..5 layers high
        x, y = block(step * 4 * dp, 4 * dp, (step + 1) * dp, dp)
        xs.append(x)
        ys.append(y)
    centres, thickness = thickness_profile(np.concatenate(xs), np.concatenate(ys), dp)
    expected = np.repeat(np.arange(1, 6) * dp, 4)
    assert centres.size == expected.size
    np.testing.assert_allclose(thickness, expected, rtol=1e-12)


def test_bad_input_is_a_clear_error():
    with pytest.raises(ValueError, match="dp"):
        layer_thickness([0.0], [0.0], -1.0, [0.0])
    with pytest.raises(ValueError, match="non-finite"):
        layer_thickness([np.nan], [0.0], 0.01, [0.0])


@given(dp=st.floats(1e-3, 2e-2), layers=st.integers(1, 10), columns=st.integers(2, 200),
       fraction=st.floats(0.001, 0.5), x0=st.floats(-2.0, 2.0))
def test_volume_front_of_a_block_is_exact(dp, layers, columns, fraction, x0):
    x, _ = block(x0, columns * dp, layers * dp, dp)
    expected = x0 + (1.0 - fraction) * columns * dp
    assert volume_front(x, dp, fraction) == pytest.approx(expected, rel=1e-12, abs=1e-12)


def _wedge_cells(cells, length=1.0, height=0.1):
    """Faces and mean depths of h(x) = H (1 - x / L) on [0, L] in ``cells`` cells."""
    faces = np.linspace(0.0, length, cells + 1)
    return faces, height * (1.0 - 0.5 * (faces[:-1] + faces[1:]) / length)


@given(cells=st.integers(20, 400), fraction=st.floats(0.01, 0.5))
def test_volume_front_of_a_wedge_profile_cells_and_particles_agree_with_exact(cells, fraction):
    """h(x) = H (1 - x / L) on [0, L]: the volume beyond x is (1 - x/L)^2 of the total,
    so x_q = L (1 - sqrt(q)). Cells of width dx with their mean depth (what a finite-volume
    profile holds) give D(x) exactly at the faces and linear in between: error < dx. One
    particle per column carrying the column's volume h dx is the same thing: equal to the
    cells' result to round-off."""
    faces, mean_depth = _wedge_cells(cells)
    dx = faces[1] - faces[0]
    exact = 1.0 - np.sqrt(fraction)
    x_cells = downstream_volume_front(faces[:-1], faces[1:], mean_depth * dx, fraction)
    assert abs(x_cells - exact) < dx
    centres = 0.5 * (faces[:-1] + faces[1:])
    assert volume_front(centres, dx, fraction, volume=mean_depth * dx) == \
        pytest.approx(x_cells, rel=1e-12, abs=1e-12)


@given(cells=st.integers(20, 400), fraction=st.floats(0.01, 0.5))
def test_volume_front_of_a_wedge_of_equal_particles(cells, fraction):
    """The wedge (L = 1 m, H = 0.1 m) filled with equal particles, columns dx apart, rows
    dx/10 apart (rint(10 h / dx) per column). Rounding each column's depth by <= dx/20
    changes the volume beyond x_q by <= (L - x_q) dx^2 / (20 dx) = sqrt(q) L dx / 20, and
    the line density there is h(x_q) = H sqrt(q): x_q moves by <= L dx / (20 H) = dx / 2,
    on top of the cells' error < dx. Tolerance 2 dx (measured worst 0.51 dx)."""
    faces, mean_depth = _wedge_cells(cells)
    dx = faces[1] - faces[0]
    per_column = np.rint(10.0 * mean_depth / dx).astype(int)
    x_particles = np.repeat(0.5 * (faces[:-1] + faces[1:]), per_column)
    assert abs(volume_front(x_particles, dx, fraction) - (1.0 - np.sqrt(fraction))) < 2.0 * dx


@given(dp=st.floats(1e-3, 2e-2), columns=st.integers(20, 100), which=st.integers(0, 10**6),
       shift=st.floats(0.0, 5.0))
def test_volume_front_moves_little_and_never_backwards_when_one_particle_runs_ahead(
        dp, columns, which, shift):
    """A particle leaving a one-layer sheet (the sheet breaking up) moves downstream by
    ``shift`` m: x_q never decreases, and moves by at most dp (the particle's share of the
    fraction spread over one column of the sheet: 1 particle / 1 particle per dp), unlike the
    tip front, which jumps with it."""
    x, _ = block(0.0, columns * dp, dp, dp)
    before = volume_front(x, dp, 0.1)
    moved = x.copy()
    moved[which % x.size] += shift
    after = volume_front(moved, dp, 0.1)
    assert after >= before - 1e-12
    assert after - before <= dp * (1.0 + 1e-9)


def test_volume_front_bad_input_is_a_clear_error():
    with pytest.raises(ValueError, match="fraction"):
        volume_front([0.0, 1.0], 0.01, 1.5)
    with pytest.raises(ValueError, match="dp"):
        volume_front([0.0], 0.0)
    with pytest.raises(ValueError, match="upper > lower"):
        downstream_volume_front([0.0], [0.0], [1.0])
    with pytest.raises(ValueError, match=">= 0"):
        downstream_volume_front([0.0], [1.0], [-1.0])
    assert np.isnan(volume_front([], 0.01))


@given(dp=st.floats(1e-3, 2e-2), layers=st.integers(1, 20), columns=st.integers(12, 200),
       bins_per_dp=st.sampled_from([1.0, 2.0, 3.0]), x0=st.floats(-2.0, 2.0))
def test_volume_thickness_of_a_block_is_its_height(dp, layers, columns, bins_per_dp, x0):
    x, _ = block(x0, columns * dp, layers * dp, dp)
    centres, h = volume_thickness_profile(x, dp, width=bins_per_dp * dp)
    interior = (centres - 0.5 * bins_per_dp * dp >= x0 - 1e-12) & \
               (centres + 0.5 * bins_per_dp * dp <= x0 + columns * dp + 1e-12)
    assert interior.sum() >= 1
    np.testing.assert_allclose(h[interior], layers * dp, rtol=1e-9)


@given(n=st.integers(1, 300), width_dp=st.floats(0.3, 6.0), seed=st.integers(0, 2**31 - 1))
def test_volume_thickness_holds_the_total_volume(n, width_dp, seed):
    rng = np.random.default_rng(seed)
    dp = 0.01
    x = rng.uniform(-0.5, 0.5, n)
    volume = rng.uniform(0.5, 1.5, n) * dp * dp
    centres, h = volume_thickness_profile(x, dp, width=width_dp * dp, volume=volume)
    assert np.all(h >= 0.0)
    assert h.sum() * width_dp * dp == pytest.approx(volume.sum(), rel=1e-12)


def test_volume_thickness_bad_input_is_a_clear_error():
    with pytest.raises(ValueError, match="width"):
        volume_thickness_profile([0.0], 0.01, width=0.0)
    with pytest.raises(ValueError, match="finite"):
        volume_thickness_profile([np.nan], 0.01)
    with pytest.raises(ValueError, match="shape"):
        volume_thickness_profile([0.0, 1.0], 0.01, volume=[1.0])
    assert volume_thickness_profile([], 0.01)[1].size == 0
