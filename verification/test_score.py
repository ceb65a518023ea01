"""``python -m verification score`` and ``spec``: any code's CSVs, scored by the case's own code.

* A known perturbation is reported: a front 5 % ahead of the data (viscous-lock, scored
  like sw1d), a profile 1.03 times Ritter's (ritter, like sw1d; its twice-coarser copy
  1.06 times, an observed order of exactly 1), and laigle-a's sw1d-exact volume front
  copied under an outside name and shifted by 5 % (scored like sph against our sw1d run
  on demand).
* Every mistake a user makes (a missing or an extra column, a front in mm, a time in ms or
  outside the case window, a NaN, a gauge off its station, no table at all, --out on the
  results) is one line on stderr with exit status 2, and the user's files are unchanged.
* ``spec CASE`` works for every case and names every table file it reads.

That scoring our own run's CSVs reproduces its metrics.json exactly is checked for every
case at CI resolution in ``test_cases.py`` (no extra simulation).
"""
import hashlib
import json
import math
from pathlib import Path

import numpy as np
import pytest

from verification.__main__ import main
from verification.cases import CASES, Table
from verification.cases.viscous_lock import load_front_data
from verification.tables import write_table


def run_cli(argv, capsys):
    code = main(argv)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def write(folder: Path, stem: str, columns, rows) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    table = Table(tuple(columns))
    for row in rows:
        table.add(*row)
    write_table(folder / f"{stem}.csv", table)
    return folder / f"{stem}.csv"


def metrics(folder: Path) -> dict:
    return {m["name"]: m for m in json.loads((folder / "metrics.json").read_text())}


def digest(folder: Path) -> dict:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir())}


# ----------------------------------------------------------------------------- perturbations
def test_a_front_five_percent_ahead_of_the_data_is_reported(tmp_path, capsys):
    t, x = load_front_data()
    write(tmp_path / "res", "front", ("model", "t", "x_front"),
          [("exact-copy", float(a), float(b)) for a, b in zip(t, x)]
          + [("ahead", float(a), 1.05 * float(b)) for a, b in zip(t, x)])
    code, out, err = run_cli(["score", "viscous-lock", str(tmp_path / "res"), "--as", "sw1d",
                              "--out", str(tmp_path / "out"), "--no-figures", "--quiet"], capsys)
    assert code in (0, 1), err
    scored = metrics(tmp_path / "out")
    assert scored["exact-copy_front_vs_data"]["value"] == 0.0
    assert scored["ahead_front_vs_data"]["value"] == pytest.approx(0.05, rel=1e-12)
    # and both against the late-time similarity front, x_N less the 0.2 m lock, over [10, 25] s
    from analytic import power_law, viscous_current_front
    late = (t >= 10.0) & (t <= 25.0)
    x_n = viscous_current_front(t[late], volume=0.2 * 0.084, rho=1391.0, rheology=power_law(15.61, 1.041)) - 0.2
    for name, factor in (("exact-copy", 1.0), ("ahead", 1.05)):
        expected = np.max(np.abs(factor * x[late] - x_n) / x_n)
        assert scored[f"{name}_front_vs_similarity"]["value"] == pytest.approx(expected, rel=1e-12)
    assert set(scored) == {"exact-copy_front_vs_data", "ahead_front_vs_data",
                           "exact-copy_front_vs_similarity", "ahead_front_vs_similarity"}


def test_a_profile_scaled_by_1_03_is_reported_with_its_order(tmp_path, capsys):
    from analytic import ritter_depth

    case = CASES["ritter"]
    params = case.parameters
    x = np.linspace(-params.reservoir_length, params.flume_length, 1201)   # the metric's points
    h = ritter_depth(x, params.t_end, h0=params.gate_depth, g=9.81)
    write(tmp_path / "res", "profiles", ("model", "t", "x", "h"),
          [("fv", params.t_end, float(a), 1.03 * float(b)) for a, b in zip(x, h)])
    write(tmp_path / "res", "coarse_profiles", ("model", "t", "x", "h"),
          [("fv", params.t_end, float(a), 1.06 * float(b)) for a, b in zip(x, h)])
    code, _, err = run_cli(["score", "ritter", str(tmp_path / "res"), "--as", "sw1d", "--out",
                            str(tmp_path / "out"), "--quiet"], capsys)
    assert code in (0, 1), err
    scored = metrics(tmp_path / "out")
    assert scored["fv_l1_h_t_end"]["value"] == pytest.approx(0.03, rel=1e-9)
    assert scored["fv_l1_order"]["value"] == pytest.approx(1.0, rel=1e-9)
    assert "fv_front_t_end" in scored
    assert (tmp_path / "out" / "profiles.png").stat().st_size > 0      # drawn beside the exact one
    report = (tmp_path / "out" / "score.md").read_text()
    assert "fv_l1_h_t_end" in report and "fv (as sw1d)" in report


def test_laigle_volume_front_shifted_5_percent_against_our_sw1d_run_on_demand(tmp_path, capsys):
    """Our sw1d-exact volume front (a CI-sized run) under an outside name, and 5 % ahead:
    scored like sph against sw1d-exact, which score runs itself; the metrics the files
    cannot give (diagnostics) are listed as not scored."""
    case = CASES["laigle-a"]
    from verification.overrides import apply_overrides

    params = apply_overrides(case.parameters, case.ci_overrides)
    ours = case.simulate(params, ("sw1d",))
    t, x = ours.series("volume_front", "sw1d-exact", "t", "x_front")
    write(tmp_path / "res", "volume_front", ("model", "t", "x_front"),
          [("copy", float(a), float(b)) for a, b in zip(t, x)]
          + [("ahead", float(a), float(b) * 1.05) for a, b in zip(t, x)])
    code, out, err = run_cli(["score", "laigle-a", str(tmp_path / "res"), "--ci", "--as", "sph",
                              "--out", str(tmp_path / "out"), "--no-figures"], capsys)
    assert code in (0, 1), err
    assert "running our sw1d model" in out
    scored = metrics(tmp_path / "out")
    assert scored["copy_vs_sw1d_volume_front"]["value"] == 0.0
    assert scored["ahead_vs_sw1d_volume_front"]["value"] == pytest.approx(0.05, rel=1e-12)
    assert not any(name.startswith("sw1d") for name in scored)          # our reference is not scored
    summary = json.loads((tmp_path / "out" / "score.json").read_text())
    assert ["copy", "copy_stays_in_flume", "no diagnostics.csv quantity max_x_t_end_m"] in summary["unscored"]


# ----------------------------------------------------------------------------- mistakes
def _ritter_front(folder, transform=lambda t, x: (t, x), header=("model", "t", "x_front")):
    t = np.linspace(0.0, 0.4, 21)
    rows = [("mine", *transform(float(a), float(b))) for a, b in zip(t, 1.6 * t)]
    path = folder / "front.csv"
    folder.mkdir(parents=True, exist_ok=True)
    lines = [",".join(header)] + [",".join(repr(v) if isinstance(v, float) else str(v) for v in row)
                                  for row in rows]
    path.write_text("\n".join(lines) + "\n")
    # a profile at t_end so that the case has what it needs besides the front
    write(folder, "profiles", ("model", "t", "x", "h"),
          [("mine", 0.4, float(a), 0.05) for a in np.linspace(-1.0, 0.5, 31)])


MISTAKES = {
    "missing column": (dict(header=("model", "t", "position")), "missing column x_front"),
    "extra column": (dict(header=("model", "t", "x_front", "speed"),
                          transform=lambda t, x: (t, x, 1.0)), "unexpected column 'speed'"),
    "front in mm": (dict(transform=lambda t, x: (t, 1000.0 * x + 5000.0)), "did you write mm?"),
    "time in ms": (dict(transform=lambda t, x: (1000.0 * t, x)), "did you write ms?"),
    "time outside the window": (dict(transform=lambda t, x: (2.0 * t, x)), "outside the case window"),
    "a NaN": (dict(transform=lambda t, x: (t, math.nan if t > 0.2 else x)), "NaN"),
    "not a number": (dict(transform=lambda t, x: (t, "far")), "'far' is not a number"),
}


@pytest.mark.parametrize("mistake", sorted(MISTAKES))
def test_each_mistake_is_one_line_with_exit_2_and_the_files_untouched(mistake, tmp_path, capsys):
    options, expected = MISTAKES[mistake]
    results = tmp_path / "res"
    _ritter_front(results, **options)
    before = digest(results)
    code, _, err = run_cli(["score", "ritter", str(results), "--out", str(tmp_path / "out")], capsys)
    assert code == 2, err
    assert expected in err, err
    assert err.startswith("error: ") and err.count("\n") == 1 and "Traceback" not in err
    assert digest(results) == before
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


def test_a_depth_in_mm_and_a_gauge_off_its_station(tmp_path, capsys):
    results = tmp_path / "res"
    write(results, "profiles", ("model", "t", "x", "h"), [("mine", 0.4, 0.1 * k, 50.0) for k in range(5)])
    code, _, err = run_cli(["score", "ritter", str(results), "--out", str(tmp_path / "o1")], capsys)
    assert code == 2 and "h = 50 m" in err and "did you write mm?" in err
    results2 = tmp_path / "res2"
    write(results2, "profiles", ("model", "t", "x", "h"), [("mine", 0.4, 0.1 * k, 0.05) for k in range(5)])
    write(results2, "gauges", ("model", "gauge", "x", "t", "h"), [("mine", 1, 0.7, 0.1, 0.01)])
    code, _, err = run_cli(["score", "ritter", str(results2), "--out", str(tmp_path / "o2")], capsys)
    assert code == 2 and "gauge 1 is at x = 0.7 m but the case's station 1 is at 0.5 m" in err


def test_folders_models_and_roles_that_cannot_be_scored(tmp_path, capsys):
    empty = tmp_path / "empty"
    empty.mkdir()
    (empty / "profile.csv").write_text("model,t,x,h\n")
    code, _, err = run_cli(["score", "ritter", str(empty), "--out", str(tmp_path / "o")], capsys)
    assert code == 2 and "has none of ritter's tables" in err and "did you mean profiles.csv" in err
    results = tmp_path / "res"
    _ritter_front(results)
    code, _, err = run_cli(["score", "ritter", str(results), "--out", str(results)], capsys)
    assert code == 2 and "--out must not be the results folder" in err
    code, _, err = run_cli(["score", "ritter", str(results), "--model", "pysph", "--out", str(tmp_path / "o")],
                           capsys)
    assert code == 2 and "model 'pysph' is in none of the files" in err and "found: mine" in err
    code, _, err = run_cli(["score", "poiseuille-hb", str(results), "--as", "sw1d", "--out", str(tmp_path / "o")],
                           capsys)
    assert code == 2
    code, _, err = run_cli(["score", "ritter", str(tmp_path / "nowhere"), "--out", str(tmp_path / "o")], capsys)
    assert code == 2 and "does not exist" in err


def test_a_case_time_the_files_lack_is_named(tmp_path, capsys):
    results = tmp_path / "res"
    write(results, "profiles", ("model", "t", "x", "h"), [("mine", 0.2, 0.1 * k, 0.05) for k in range(5)])
    code, _, err = run_cli(["score", "ritter", str(results), "--out", str(tmp_path / "o")], capsys)
    assert code == 2 and "has no profile at t = 0.4 s" in err and "its times: 0.2" in err


# ----------------------------------------------------------------------------- spec
@pytest.mark.parametrize("name", sorted(CASES))
def test_spec_states_what_to_write_for_every_case(name, capsys):
    code, out, err = run_cli(["spec", name], capsys)
    assert code == 0, err
    case = CASES[name]
    assert out.startswith(f"# {name}: ")
    for heading in ("## What to simulate", "## What to write", "## How it is scored", "## File formats",
                    "## Parameters"):
        assert heading in out
    for stem in case.tables:
        assert f"`{stem}.csv`" in out
    assert f"score {name} RESULTS_DIR" in out


def test_scoring_the_folder_of_a_sw1d_run_reproduces_its_metrics_json_byte_for_byte(tmp_path, capsys):
    """The command lines end to end on the fast ideal-dambreak-slope sw1d run (its SPH at CI
    resolution is covered in test_cases): run writes the folder (with case.toml, which score
    reads the parameters from), score writes metrics.json, and the two files are equal."""
    run_dir, score_dir = tmp_path / "run", tmp_path / "score"
    code, _, err = run_cli(["run", "ideal-dambreak-slope", "--models", "analytic,sw1d", "--ci",
                            "--out", str(run_dir), "--quiet", "--no-figures"], capsys)
    assert code == 0, err
    before = digest(run_dir)
    code, _, err = run_cli(["score", "ideal-dambreak-slope", str(run_dir), "--out", str(score_dir),
                            "--quiet", "--no-figures"], capsys)
    assert code == 0, err
    assert (score_dir / "metrics.json").read_bytes() == (run_dir / "metrics.json").read_bytes()
    assert digest(run_dir) == before
    assert "parameters from" in (score_dir / "score.md").read_text()


# ----------------------------------------------------------------------------- missing inputs fail
_COARSE_LAIGLE = ["dp=0.02", "t_end=0.6", "relax_steps=300", "gauges=[0.3, 0.5]"]
_SET = [item for override in _COARSE_LAIGLE for item in ("--set", override)]


@pytest.fixture(scope="module")
def coarse_laigle_run(tmp_path_factory):
    """A coarse laigle-a run (dp = 2 cm to 0.6 s, SPH and sw1d) written as `run` writes it."""
    from verification.output import write_results
    from verification.overrides import apply_overrides

    case = CASES["laigle-a"]
    params = apply_overrides(case.parameters, _COARSE_LAIGLE)
    result = case.run(params, ("sw1d", "sph"), progress=False)
    folder = tmp_path_factory.mktemp("laigle-coarse")
    write_results(folder, case, params, ("sw1d", "sph"), result, draw_figures=False)
    return params, result, folder


def _edit_csv(source: Path, target: Path, keep_row):
    """Copy a run folder's CSVs into ``target``, keeping only the data rows ``keep_row`` accepts
    (called with the file stem and the row's fields)."""
    target.mkdir()
    for path in source.iterdir():
        if path.suffix != ".csv":
            continue
        lines = path.read_text().splitlines()
        lines = lines[:1] + [line for line in lines[1:] if keep_row(path.stem, line.split(","))]
        (target / path.name).write_text("\n".join(lines) + "\n")


def test_a_deleted_gauge_fails_run_and_score_with_its_reason(coarse_laigle_run, tmp_path, capsys):
    """Issue 27: SPH's rows of gauge 0 deleted. In memory (what `run` asserts) and from the CSVs
    (`score`), its peak and arrival metrics fail, value NaN, 'not computed: no gauges.csv rows of
    gauge 0', instead of vanishing; score exits 1."""
    params, result, folder = coarse_laigle_run
    case = CASES["laigle-a"]
    label = "sph-eq14"
    assert result.table("gauges").select(model="sw1d-exact", gauge=0)[-1][4] > params.front_threshold
    expected = {f"{label}_vs_sw1d_peak_gauge1", f"{label}_vs_sw1d_arrival_gauge1"}
    before = {m.name: m.value for m in result.metrics if m.asserted}
    assert all(math.isfinite(before[name]) for name in expected)                 # computed before

    from copy import deepcopy
    edited = deepcopy(result)
    gauges = edited.table("gauges")
    gauges.rows = [row for row in gauges.rows if not (row[0] == label and row[1] == 0)]
    edited.metrics, edited.metric_models, edited.unscored = [], {}, []
    case.score(params, edited)
    failed = {m.name: m for m in edited.failures()}
    assert expected <= set(failed)
    for name in expected:
        assert math.isnan(failed[name].value)
        assert failed[name].description == "not computed: no gauges.csv rows of gauge 0"

    _edit_csv(folder, tmp_path / "res", lambda stem, row: not (stem == "gauges" and row[:2] == [label, "0"]))
    code, out, err = run_cli(["score", "laigle-a", str(tmp_path / "res"), "--out", str(tmp_path / "out"),
                              "--no-figures", "--quiet", *_SET], capsys)
    assert code == 1, (out, err)
    scored = metrics(tmp_path / "out")
    for name in expected:
        assert scored[name]["passed"] is False and scored[name]["value"] == "nan"


def test_a_nan_front_fails_run_and_score(coarse_laigle_run, tmp_path, capsys):
    """Issue 27: NaN written into SPH's front. In memory the front metrics fail (NaN is never a
    pass); in a CSV it is refused with one line and exit status 2."""
    params, result, folder = coarse_laigle_run
    case = CASES["laigle-a"]
    label = "sph-eq14"
    from copy import deepcopy
    edited = deepcopy(result)
    front = edited.table("front")
    front.rows = [(*row[:2], math.nan) if row[0] == label else row for row in front.rows]
    edited.metrics, edited.metric_models, edited.unscored = [], {}, []
    case.score(params, edited)
    failed = {m.name for m in edited.failures()}
    assert f"{label}_vs_sw1d_front_max_over_time" in failed

    _edit_csv(folder, tmp_path / "res", lambda stem, row: True)
    path = tmp_path / "res" / "front.csv"
    lines = path.read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith(label + ","))
    lines[k] = ",".join(lines[k].split(",")[:2] + ["nan"])
    path.write_text("\n".join(lines) + "\n")
    code, out, err = run_cli(["score", "laigle-a", str(tmp_path / "res"), "--out", str(tmp_path / "out"),
                              "--quiet", *_SET], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1 and "nan" in err.lower(), err


def test_a_gauge_an_outside_code_leaves_out_fails(coarse_laigle_run, tmp_path, capsys):
    """An outside code's gauges.csv without its first station: that gauge's metrics fail (they
    used to be skipped, and the rest passed); its optional diagnostics are listed as not scored."""
    params, result, folder = coarse_laigle_run
    label = "sph-eq14"
    _edit_csv(folder, tmp_path / "res",
              lambda stem, row: row[0] == "mine" or (row[0] == label and not (stem == "gauges" and row[1] == "0")))
    for path in (tmp_path / "res").glob("*.csv"):
        lines = path.read_text().splitlines()
        path.write_text("\n".join(lines[:1] + [line.replace(label + ",", "mine,", 1) for line in lines[1:]]) + "\n")
    (tmp_path / "res" / "diagnostics.csv").unlink()
    code, out, err = run_cli(["score", "laigle-a", str(tmp_path / "res"), "--as", "sph", "--out",
                              str(tmp_path / "out"), "--no-figures", "--quiet", *_SET], capsys)
    assert code == 1, (out, err)
    scored = metrics(tmp_path / "out")
    assert scored["mine_vs_sw1d_peak_gauge1"]["passed"] is False
    assert scored["mine_vs_sw1d_peak_gauge2"]["passed"] is True
    summary = json.loads((tmp_path / "out" / "score.json").read_text())
    assert ["mine", "mine_stays_in_flume", "no diagnostics.csv quantity max_x_t_end_m"] in summary["unscored"]
