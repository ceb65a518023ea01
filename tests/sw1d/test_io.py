"""Output files round-trip: .npz back to the same arrays, CSV rows match the result."""
import csv

import numpy as np

from sw1d import Grid, ShallowWaterParameters, rectangular_lock, run
from sw1d.gauges import deposit_summary
from sw1d.io import load_npz, save_npz, write_front_csv, write_gauges_csv, write_profiles_csv


def test_outputs_round_trip(tmp_path):
    grid = Grid(0.0, 1.0, 40)
    result = run(ShallowWaterParameters(scheme="first"), grid, rectangular_lock(grid, x_gate=0.3, depth=0.1),
                 t_end=0.1, output_times=[0.0, 0.05, 0.1], gauges=[0.2, 0.5])
    loaded = load_npz(save_npz(tmp_path / "run.npz", result))
    for name in ("x", "times", "h", "q", "gauge_depths", "front_positions", "mass_history"):
        assert np.array_equal(getattr(loaded, name), getattr(result, name), equal_nan=True)
    assert loaded.steps == result.steps and loaded.front_threshold == result.front_threshold

    with open(write_profiles_csv(tmp_path / "p.csv", result)) as stream:
        rows = list(csv.DictReader(stream))
    assert len(rows) == 3 * 40 and rows[0]["model"] == "sw1d"
    assert float(rows[-1]["h"]) == result.h[-1][-1] and float(rows[40]["t"]) == 0.05
    with open(write_gauges_csv(tmp_path / "g.csv", result)) as stream:
        rows = list(csv.DictReader(stream))
    assert len(rows) == 2 * result.step_times.size and float(rows[-1]["x"]) == 0.5
    assert float(rows[-1]["h"]) == result.gauge_depths[-1, 1]
    with open(write_front_csv(tmp_path / "f.csv", result)) as stream:
        rows = list(csv.DictReader(stream))
    assert float(rows[0]["x_front"]) == result.front_positions[0] and abs(result.front_positions[0] - 0.3) < 1e-15
    assert len(rows) == result.step_times.size

    deposit = deposit_summary(result.faces, result.final_h, result.front_threshold)
    assert deposit == result.deposit()
    assert abs(deposit.volume - 0.03) < 1e-14  # wall left, nothing reached the outflow yet
    assert deposit.rear == 0.0 and deposit.front == result.front_positions[-1]
