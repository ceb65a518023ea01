"""sph2d.gauges on particle lattices whose thickness, front and deposit are known exactly.

A block of particles on a square lattice of spacing dp, centres at (i + 1/2) dp, has a
free surface exactly at its top edge: layer_thickness must return the block height to
round-off (1e-12 relative), whatever dp and the station; anything else is a bug in the
window or free-surface criterion, not a resolution effect.
"""
import numpy as np
import pytest
from hypothesis import given, strategies as st

from sph2d.gauges import front_position, layer_thickness, thickness_profile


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
