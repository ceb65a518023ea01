"""Sweeps (verification.sweep): the same table serially and on a LocalCluster, restart
after a kill without rerunning finished members, Ctrl-C without orphans or partial
files, a bad member failing alone, and malformed specs refused with exit status 2
(property-tested like the case files).

The members are tiny laigle-a sw1d runs (dp = 2 cm, 0.3-0.6 s): a fraction of a second
each, so the whole module costs about 30-40 s on 2 cores, most of it starting Python
processes and two LocalClusters.
"""
import csv
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hypothesis import example, given, settings, strategies as st

import verification.__main__ as cli
import verification.sweep as sweep
from verification.sweep import (SweepSpecError, load_sweep_spec, parse_sweep_text, run_sweep,
                                shipped_sweeps)

REPO = Path(__file__).resolve().parents[1]

SPEC = """\
name = "tiny"
case = "laigle-a"
models = ["sw1d"]
[set]
dp = 0.02
t_end = 0.3
sample_interval = 0.05
gauges = [0.1, 0.3]
[grid]
"rheology.tau_c" = [10.0, 19.0, -1.0]
"rheology.K" = [2.0, 3.5]
"""
VALID = 4          # tau_c = -1 is out of range: 2 invalid members


def _table(path, drop=("wall_s",)):
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    return [{k: v for k, v in row.items() if k not in drop} for row in rows]


def _spec_file(folder, text=SPEC, name="tiny.toml"):
    path = Path(folder) / name
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def serial_table(tmp_path_factory):
    """The uninterrupted serial sweep: its sweep.csv rows (wall times dropped)."""
    folder = tmp_path_factory.mktemp("serial")
    outcome = run_sweep(load_sweep_spec(_spec_file(folder)), folder / "out", workers=0,
                        progress=False, log=lambda *a: None)
    assert (outcome.ok, outcome.failed, outcome.invalid) == (VALID, 0, 2)
    return _table(folder / "out" / "sweep.csv")


def test_serial_and_local_cluster_tables_are_identical(serial_table, tmp_path):
    outcome = run_sweep(load_sweep_spec(_spec_file(tmp_path)), tmp_path / "out", workers=2,
                        progress=False, log=lambda *a: None)
    assert (outcome.ok, outcome.failed, outcome.invalid) == (VALID, 0, 2)
    assert _table(tmp_path / "out" / "sweep.csv") == serial_table
    columns = list(serial_table[0])
    assert columns[:6] == ["member", "key", "group", "sample", "rheology.tau_c", "rheology.K"]
    assert {"metric:sw1d-exact_volume_balance", "front_t_end:sw1d-exact",
            "arrival:sw1d-exact:gauge1", "derived:sw1d_exact_front_t_end_m"} <= set(columns)
    assert [row["member"] for row in serial_table] == [str(i) for i in range(6)]


def test_an_invalid_member_fails_alone_with_its_message_in_its_row(serial_table):
    by_status = {}
    for row in serial_table:
        by_status.setdefault(row["status"], []).append(row)
    assert len(by_status["ok"]) == VALID and len(by_status["invalid"]) == 2
    for row in by_status["invalid"]:
        assert row["rheology.tau_c"] == "-1.0"
        assert re.fullmatch(r"rheology\.tau_c = -1\.0 Pa is out of range; allowed: 0 <= value <= \S+",
                            row["error"])
    for row in by_status["ok"]:
        assert row["error"] == "" and float(row["front_t_end:sw1d-exact"]) > 0.0


def test_a_member_whose_run_raises_fails_alone(tmp_path, monkeypatch):
    """The error goes to the member's row (and its error.txt); the others finish; the
    failed member is kept (not rerun on restart) until --retry-failed."""
    real = cli.run_case

    def flaky(case, params, *args, **kwargs):
        if params.rheology.tau_c == 10.0 and params.rheology.K == 2.0:
            raise RuntimeError("boom\nsecond line")
        return real(case, params, *args, **kwargs)

    monkeypatch.setattr(cli, "run_case", flaky)
    spec = load_sweep_spec(_spec_file(tmp_path))
    outcome = run_sweep(spec, tmp_path / "out", workers=0, progress=False, log=lambda *a: None)
    assert (outcome.ok, outcome.failed) == (VALID - 1, 1)
    rows = _table(tmp_path / "out" / "sweep.csv")
    failed = [r for r in rows if r["status"] == "failed"]
    assert len(failed) == 1 and failed[0]["error"] == "RuntimeError: boom second line"
    assert "Traceback" in (tmp_path / "out" / "members" / failed[0]["key"] / "error.txt").read_text()
    again = run_sweep(spec, tmp_path / "out", workers=0, progress=False, log=lambda *a: None)
    assert (again.ok, again.failed, again.skipped) == (0, 0, VALID)
    monkeypatch.setattr(cli, "run_case", real)
    retried = run_sweep(spec, tmp_path / "out", workers=0, progress=False, retry_failed=True,
                        log=lambda *a: None)
    assert (retried.ok, retried.failed, retried.skipped) == (1, 0, VALID - 1)


def _start(argv, folder):
    """The sweep command as a terminal starts it: SIGINT at its default action, even when
    these tests run under ``nohup`` or in a background job of a script (which ignore
    SIGINT, and an ignored signal stays ignored across exec: Python then never raises
    KeyboardInterrupt, and the Ctrl-C test could not pass)."""
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    return subprocess.Popen([sys.executable, "-m", "verification", "sweep", *argv], cwd=folder,
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def _finished(out):
    members = Path(out) / "members"
    return sorted(p.name for p in members.glob("*") if (p / "row.json").is_file()) \
        if members.is_dir() else []


def _wait_for(condition, timeout):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.02)
    return False


SLOW_SPEC = SPEC.replace("t_end = 0.3", "t_end = 0.6").replace(
    '"rheology.K" = [2.0, 3.5]', '"rheology.K" = [2.0, 2.5, 3.0, 3.5]')


def test_a_killed_sweep_restarts_without_rerunning_finished_members(tmp_path):
    """SIGKILL mid-way (serial, in a subprocess), then the same command again: the
    members finished before the kill keep their files untouched, and the final table
    equals that of an uninterrupted sweep."""
    spec_path = _spec_file(tmp_path, SLOW_SPEC)
    out = tmp_path / "out"
    process = _start([str(spec_path), "--workers", "0", "--out", str(out), "--quiet"], tmp_path)
    try:
        assert _wait_for(lambda: len(_finished(out)) >= 2, 120), process.stderr.read()
    finally:
        process.kill()
        process.wait()
    before = {key: (out / "members" / key / "row.json").stat().st_mtime_ns for key in _finished(out)}
    total = 2 * 4
    assert 2 <= len(before) < total, "the sweep finished before it could be killed"
    spec = load_sweep_spec(spec_path)
    outcome = run_sweep(spec, out, workers=0, progress=False, log=lambda *a: None)
    assert outcome.skipped == len(before) and outcome.ok == total - len(before)
    for key, mtime in before.items():
        assert (out / "members" / key / "row.json").stat().st_mtime_ns == mtime
    assert not list((out / "members").glob(".*")) and not list(out.glob(".*"))
    reference = tmp_path / "reference"
    run_sweep(spec, reference, workers=0, progress=False, log=lambda *a: None)
    assert _table(out / "sweep.csv") == _table(reference / "sweep.csv")


def test_ctrl_c_on_a_local_cluster_leaves_no_orphans_and_nothing_half_written(tmp_path):
    psutil = pytest.importorskip("psutil")
    # members at dp = 20 mm finish in about a second, those at 2.5 mm run for several: the
    # sweep is certainly still running when the first member is in
    spec_path = _spec_file(tmp_path, SLOW_SPEC.replace("dp = 0.02\n", "").replace(
        '"rheology.K" = [2.0, 2.5, 3.0, 3.5]', '"rheology.K" = [2.0, 2.5, 3.0]\ndp = [0.02, 0.0025]'))
    out = tmp_path / "out"
    process = _start([str(spec_path), "--workers", "2", "--out", str(out)], tmp_path)
    parent = psutil.Process(process.pid)
    try:
        assert _wait_for(lambda: len(_finished(out)) >= 1, 120), process.stderr.read()
        children = parent.children(recursive=True)
        process.send_signal(signal.SIGINT)
        _, stderr = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 130, stderr
    assert "interrupted" in stderr and "Continue with the same command" in stderr
    gone, alive = psutil.wait_procs(children, timeout=30)
    assert not alive, f"orphan worker processes: {alive}"
    assert children, "no worker process was seen"
    assert not list((out / "members").glob(".*")) and not list(out.glob(".*"))
    rows = _table(out / "sweep.csv")
    finished = set(_finished(out))
    for row in rows:
        if row["key"] in finished:
            assert row["status"] == "ok"
        else:
            assert row["status"] in ("pending", "invalid")


# ----------------------------------------------------------------------------- specs
def test_shipped_sweeps_are_valid():
    shipped = shipped_sweeps()
    assert set(shipped) == {"laigle-a-sw1d-rheology", "laigle-a-sph-convergence",
                            "viscous-lock-uncertainty"}
    counts = {name: len(load_sweep_spec(name).members) for name in shipped}
    assert counts == {"laigle-a-sw1d-rheology": 21, "laigle-a-sph-convergence": 15,
                      "viscous-lock-uncertainty": 320}
    spec = load_sweep_spec("viscous-lock-uncertainty")
    assert all(m.parameters is not None for m in spec.members)
    first = spec.members[0].parameters.rheology       # first row of the packaged CSV
    assert (first.K, first.tau_c, first.n) == (14.066842699004143, 0.08424442924037451,
                                               1.0787825705798948)
    sph = [m for m in spec.members if m.group == "sph"]
    assert len(sph) == 20 and all(m.parameters.sph_t_end == 10.0 for m in sph)
    assert len({m.key for m in spec.members}) == 320     # models are part of the key


def test_package_scheme_and_relative_sample_files(tmp_path):
    csv_path = tmp_path / "samples.csv"
    csv_path.write_text("# comment\nrheology.tau_c,K\n10,2\n20,3\n")
    text = ('case = "laigle-a"\nmodels = ["sw1d"]\n[samples]\nfile = "samples.csv"\n'
            'columns = { K = "rheology.K" }\n')
    spec = load_sweep_spec(_spec_file(tmp_path, text))
    assert [(m.parameters.rheology.tau_c, m.parameters.rheology.K) for m in spec.members] == \
        [(10.0, 2.0), (20.0, 3.0)]
    with pytest.raises(SweepSpecError, match="relative path needs a spec file"):
        parse_sweep_text(text)


def _must_not_run(*args, **kwargs):
    raise AssertionError("a sweep started from an invalid spec")


BASE = 'case = "laigle-a"\nmodels = ["sw1d"]\n'
POSTERIOR = ('[samples]\nfile = "package:birnbaum2021_dambreak_MVI4776/'
             'enkf_posterior_samples_MVI4776.csv"\n')


@pytest.mark.parametrize("text, expected", [
    (BASE + '[grid]\n"rheology.tau_cc" = [1.0]\n', r"unknown parameter 'rheology.tau_cc' in \[grid\]; did you mean 'rheology.tau_c'"),
    (BASE + '[grid]\ntau_c = [1.0]\n', r"unknown parameter 'tau_c'.*did you mean 'rheology.tau_c'"),
    (BASE + '[grid]\ndp = []\n', r"\[grid\] dp is an empty list"),
    (BASE + '[grid]\ndp = 0.01\n', r"\[grid\] dp must be a list of values"),
    (BASE + '[grid]\ndp = ["fine"]\n', r"\[grid\] dp must be a number"),
    (BASE + '[grid]\nrelax_steps = [10.5]\n', r"relax_steps must be an integer"),
    (BASE + '[set]\nmomentum = 14\n', r"\[set\] momentum must be a string"),
    (BASE + '[gird]\ndp = [0.01]\n', r"unknown key 'gird' in the top level; did you mean 'grid'"),
    ('case = "laigle"\n', r"unknown case 'laigle'; did you mean 'laigle-a'"),
    ('models = ["sw1d"]\n', r"needs case = "),
    (BASE.replace('["sw1d"]', '["lbm"]'), r"has no model 'lbm'"),
    ('case = "viscous-lock"\n' + POSTERIOR, r"column 'K_Pa_sn' is not a parameter of the case"),
    ('case = "viscous-lock"\n' + POSTERIOR + 'columns = { K_Pa_s = "rheology.K" }\n',
     r"columns names 'K_Pa_s', not a column of the file; did you mean 'K_Pa_sn'"),
    ('case = "viscous-lock"\n' + POSTERIOR + 'subsample = 301\ncolumns = { K_Pa_sn = "rheology.K", '
     'tauy_Pa = "rheology.tau_c", n = "rheology.n" }\nignore = ["theta_deg"]\n', r"only 300 rows"),
    ('case = "viscous-lock"\n' + POSTERIOR + 'columns = { K_Pa_sn = "rheology.K", tauy_Pa = '
     '"rheology.tau_c", n = "rheology.n" }\nignore = ["theta_deg"]\n[grid]\n"rheology.K" = [1.0]\n',
     r"rheology.K is both a \[samples\] column and in a grid"),
    (BASE + '[grid]\ndp = [0.01, 0.02]\nrelax_steps = ' + str(list(range(100))) + '\nt_end = '
     + str([float(t) for t in range(1, 1001)]) + '\n', r"\[grid\] has 200000 combinations; at most 100000"),
    (BASE + '[samples]\nfile = "package:nothing/here.csv"\n', r"no such file in the packaged reference data"),
    (BASE + '[samples]\nfile = "package:../verification/sweep.py"\n', r"no such file in the packaged"),
    (BASE + '[samples]\nfile = "package:birnbaum2021_dambreak_MVI4776/enkf_posterior_samples.csv"\n',
     r"did you mean 'birnbaum2021_dambreak_MVI4776/enkf_posterior_samples_MVI4776.csv'"),
    (BASE + '[samples]\nfile = "missing.csv"\n', r"relative path needs a spec file"),
    (BASE + '[samples]\nfil = "x.csv"\n', r"unknown key 'fil' in \[samples\]; did you mean 'file'"),
    (BASE + '[[plot]]\nkind = "metric"\nx = "dp"\ny = "front_t_end:sw1d-exact"\n', r"x must be a swept parameter"),
    (BASE + '[grid]\ndp = [0.01]\n[[plot]]\nkind = "metrik"\n', r"kind must be one of.*did you mean 'metric'"),
    (BASE + '[grid]\ndp = [0.01]\n[[plot]]\nkind = "metric"\nx = "dp"\ny = "runout"\n', r"is not a result column"),
    (BASE + '[[group]]\nmodels = ["sw1d"]\n', r"\[\[group\]\] #1 needs name"),
    (BASE + '[[group]]\nname = "a"\nsubsample = 2\n', r"subsample needs a \[samples\] file"),
    (BASE + '[numerics\n', r"not valid TOML"),
])
def test_each_spec_mistake_gives_one_clear_message(text, expected):
    with pytest.raises(SweepSpecError, match=expected) as error:
        parse_sweep_text(text, where="spec.toml")
    message = str(error.value)
    assert message.startswith("spec.toml: ") and "\n" not in message


@pytest.mark.parametrize("content, expected", [
    ("", r"no header line"),
    ("# only a comment\n", r"no header line"),
    ("rheology.K\n", r"no data rows"),
    ("rheology.K,rheology.n\n3.5\n", r"line 2: 1 fields, the header has 2"),
    ("rheology.K\nabc\n", r"line 2, column 'rheology.K': 'abc' is not a valid value"),
    ("rheology.K,rheology.K\n1,2\n", r"empty or repeated column"),
    ("rheology.KK\n1\n", r"column 'rheology.KK' is not a parameter.*did you mean 'rheology.K'"),
    ("relax_steps\n1.5\n", r"not a valid value of relax_steps"),
    ('rheology.K\n"1\n', r"not a valid CSV file|is not a valid value"),
])
def test_bad_sample_files_are_refused_with_exit_status_2(content, expected, tmp_path, capsys, monkeypatch):
    (tmp_path / "s.csv").write_text(content)
    spec = _spec_file(tmp_path, BASE + '[samples]\nfile = "s.csv"\n')
    with pytest.raises(SweepSpecError, match=expected):
        load_sweep_spec(spec)
    monkeypatch.setattr(sweep, "run_sweep", _must_not_run)
    assert cli.main(["sweep", str(spec), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_the_command_line_refuses_a_bad_spec_before_anything_runs(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(sweep, "run_sweep", _must_not_run)
    spec = _spec_file(tmp_path, BASE + "[grid]\ndp = []\n")
    assert cli.main(["sweep", str(spec), "--out", str(tmp_path / "out")]) == 2
    assert "is an empty list" in capsys.readouterr().err
    assert cli.main(["sweep", "viscous-lock-uncertanty"]) == 2
    assert "did you mean 'viscous-lock-uncertainty'" in capsys.readouterr().err
    assert cli.main(["sweep", str(tmp_path / "missing.toml")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert cli.main(["sweep", "laigle-a-sw1d-rheology", "--workers", "-1"]) == 2
    assert not (tmp_path / "out").exists()
    (tmp_path / "busy").mkdir()
    (tmp_path / "busy" / "other.txt").write_text("x")
    spec = _spec_file(tmp_path, SPEC)
    monkeypatch.undo()
    assert cli.main(["sweep", str(spec), "--out", str(tmp_path / "busy")]) == 2
    assert "holds no sweep" in capsys.readouterr().err


def test_dry_run_lists_the_members(capsys):
    assert cli.main(["sweep", "laigle-a-sph-convergence", "--dry-run"]) == 0
    out = capsys.readouterr().out
    assert "15 member(s), 15 valid" in out and "rheology.B=40.0" in out


_ASSIGNMENT = re.compile(r"^([A-Za-z_\"\.]+) = (.*)$")
_JUNK_VALUES = ["-1", "0", "1e999", "nan", "inf", '"text"', "true", "[]", "[1, \"a\"]", "{a = 1}",
                "1979-05-27", "[[1]]", '"eq12"', "1e30", "0.5", "3", "[0.5, 1.0]", '"package:x.csv"',
                '["sw1d"]', '"laigle-a"', '"data"', '"metric"', '"band"']
_SPEC_TEXTS = sorted(shipped_sweeps())


def _lines_of(name):
    return shipped_sweeps()[name].read_text().splitlines()


@st.composite
def malformed_specs(draw):
    """A shipped spec with one to three random edits: a value replaced by junk, a line
    inserted (unknown key, section header), a line deleted, or the file cut short."""
    lines = _lines_of(draw(st.sampled_from(_SPEC_TEXTS)))
    for _ in range(draw(st.integers(1, 3))):
        if not lines:
            lines = [""]
        edit = draw(st.sampled_from(["value", "insert", "delete", "truncate"]))
        k = draw(st.integers(0, len(lines) - 1))
        if edit == "value":
            match = _ASSIGNMENT.match(lines[k])
            if match:
                junk = draw(st.one_of(st.sampled_from(_JUNK_VALUES), st.text(max_size=8)))
                lines[k] = f"{match.group(1)} = {junk}"
        elif edit == "insert":
            key = draw(st.one_of(st.sampled_from(["dp", "tau_c", '"rheology.K"', "models", "case",
                                                  "file", "subsample", "x", "y", "kind", "name"]),
                                 st.from_regex(r"[a-z_]{1,10}", fullmatch=True)))
            line = draw(st.sampled_from([f"{key} = 1.0", f"[{key}]", f"[[{key}]]", f'{key} = "x"',
                                         f"{key} = [1, 2]", f"{key} = []", "[grid]", "[[plot]]",
                                         "[[group]]", "[samples]", "[set]"]))
            lines.insert(k, line)
        elif edit == "delete":
            del lines[k]
        else:
            text = "\n".join(lines)
            lines = text[:draw(st.integers(0, len(text)))].splitlines() or [""]
    return "\n".join(lines) + "\n"


@settings(max_examples=15 * settings.default.max_examples // 4)  # cheap: several times the profile's budget
@given(text=malformed_specs())
@example(text='case = "laigle-a"\n[grid]\ndp = [1e999]\n')
@example(text="\x00")
@example(text="")
def test_malformed_specs_never_traceback_and_never_run(text, tmp_path_factory, monkeypatch):
    """Either the spec is valid (each member resolved or invalid with a one-line
    message), or the command line prints one line ``error: ...`` and exits 2 without
    starting anything."""
    folder = tmp_path_factory.mktemp("malformed")
    path = folder / "spec.toml"
    path.write_text(text)
    try:
        spec = parse_sweep_text(text, base_dir=folder)
    except SweepSpecError as error:
        assert "\n" not in str(error)
        monkeypatch.setattr(sweep, "run_sweep", _must_not_run)
        assert cli.main(["sweep", str(path), "--out", str(folder / "out"), "--quiet"]) == 2
        assert not (folder / "out").exists()
        return
    assert spec.members
    for member in spec.members:
        assert (member.parameters is None) == bool(member.error)
        assert "\n" not in member.error
