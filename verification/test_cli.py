"""Command line and --set validation: clear one-line errors with exit status 2, never a
traceback, never a run that starts; refusal to overwrite a non-empty output folder.

These tests call ``verification.__main__.main(argv)`` in-process (a subprocess per
hypothesis example would cost ~1 s of imports each) and one real subprocess to check
``python -m verification list`` end to end.
"""
import json
import math
import subprocess
import sys

import pytest
from hypothesis import given, strategies as st

from verification.__main__ import main
from verification.cases import CASES, get_case
from verification.overrides import OverrideError, apply_overrides
from verification.parameters import flatten, from_nested_dict, parameter_fields, to_nested_dict

CASE_NAMES = sorted(CASES)


def run_cli(argv, capsys):
    code = main(argv)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_list_names_every_case_in_a_subprocess():
    completed = subprocess.run([sys.executable, "-m", "verification", "list"], capture_output=True,
                               text=True, timeout=120)
    assert completed.returncode == 0, completed.stderr
    for name in CASES:
        assert name in completed.stdout


@pytest.mark.parametrize("name", CASE_NAMES)
def test_show_prints_a_case_file_that_rebuilds_the_case(name, capsys):
    """``show CASE > case.toml`` is valid TOML, names every parameter with its unit, and
    reads back (``verification.casefile``) to exactly the case's parameters."""
    from verification.casefile import parse_case_text

    code, out, _ = run_cli(["show", name, "--set", "rho=1234.5"], capsys)
    assert code == 0
    parsed = parse_case_text(out)
    assert parsed.case_name == name
    assert parsed.parameters == apply_overrides(CASES[name].parameters, ["rho=1234.5"])
    for key in flatten(CASES[name].parameters):
        leaf = key.rsplit(".", 1)[-1]
        assert f"\n{'stations' if leaf == 'gauges' else leaf} = " in out


def test_unknown_key_suggests_the_close_one(capsys):
    code, _, err = run_cli(["run", "ritter", "--set", "gate_dept=0.2", "--out", "unused"], capsys)
    assert code == 2
    assert "unknown parameter 'gate_dept'" in err and "did you mean 'gate_depth'" in err
    assert "Traceback" not in err


def test_unknown_case_and_model_are_usage_errors(capsys):
    code, _, err = run_cli(["run", "riter"], capsys)
    assert code == 2 and "did you mean 'ritter'" in err
    code, _, err = run_cli(["run", "ritter", "--models", "sw1d,lbm"], capsys)
    assert code == 2 and "unknown model 'lbm'" in err


def test_out_of_range_value_names_key_value_and_range(capsys):
    code, _, err = run_cli(["run", "ritter", "--set", "gate_depth=-1"], capsys)
    assert code == 2
    assert "gate_depth" in err and "-1" in err and "allowed: 0 < value" in err


@pytest.mark.parametrize("name", CASE_NAMES)
@given(data=st.data())
def test_malformed_values_never_traceback(name, data, capsys, tmp_path_factory):
    """Random keys of the case with random junk values: exit 2 or a valid override."""
    case = CASES[name]
    fields = parameter_fields(case.parameters)
    key = data.draw(st.sampled_from(sorted(fields)))
    junk = data.draw(st.one_of(
        st.text(max_size=12),
        st.sampled_from(["nan", "inf", "-inf", "1e999", "-1", "0", "1,,2", "[]", "[1,", "true",
                         "1e-30", "1e30", "eq13", "", "  ", "0x10", "None"]),
        st.floats(allow_nan=True, allow_infinity=True).map(repr),
    ))
    out_dir = tmp_path_factory.mktemp("never-used")
    (out_dir / "keep.txt").write_text("not empty: a run that starts would be refused anyway")
    try:
        params = apply_overrides(case.parameters, [f"{key}={junk}"])
    except OverrideError as error:
        message = str(error)
        assert key.rsplit(".", 1)[-1] in message
        code, _, err = run_cli(["run", name, "--set", f"{key}={junk}", "--out", str(out_dir)], capsys)
        assert code == 2 and err.startswith("error: ") and "Traceback" not in err
        return
    # accepted: the value must be valid, finite, and the case still consistent
    for value in flatten(params).values():
        if isinstance(value, float):
            assert math.isfinite(value)


@given(st.text(max_size=20).filter(lambda s: "=" not in s))
def test_set_without_equals_is_rejected(text):
    with pytest.raises(OverrideError, match="key=value"):
        apply_overrides(get_case("ritter").parameters, [text])


def test_overrides_parse_types_and_nest():
    params = apply_overrides(get_case("ritter").parameters,
                             ["gauges=[0.1, 0.3]", "sw1d_refinement=4", "sw1d_scheme=first",
                              "t_end=0.3"])
    assert params.gauges == (0.1, 0.3) and params.sw1d_refinement == 4
    assert params.sw1d_scheme == "first" and params.t_end == 0.3
    with pytest.raises(OverrideError, match="sw1d_refinement"):
        apply_overrides(params, ["sw1d_refinement=2.5"])
    with pytest.raises(OverrideError, match="sw1d_scheme"):
        apply_overrides(params, ["sw1d_scheme=weno"])


@pytest.mark.parametrize("name", CASE_NAMES)
def test_parameters_round_trip_through_nested_dicts(name):
    """What case.json / a TOML file holds rebuilds the same frozen parameters."""
    params = CASES[name].parameters
    assert from_nested_dict(type(params), to_nested_dict(params)) == params
    with pytest.raises(ValueError, match="unknown parameter"):
        from_nested_dict(type(params), {**to_nested_dict(params), "bogus": 1})


def test_refuses_non_empty_output_folder(tmp_path, capsys):
    (tmp_path / "old.txt").write_text("previous results")
    code, _, err = run_cli(["run", "ritter", "--out", str(tmp_path), "--quiet"], capsys)
    assert code == 2 and "not empty" in err and "--overwrite" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.txt"]


def test_run_writes_case_metrics_and_csv(tmp_path, capsys):
    """A small ritter run through the CLI writes every documented file."""
    out = tmp_path / "ritter"
    code, _, err = run_cli(["run", "ritter", "--models", "analytic,sw1d", "--dp", "0.02",
                            "--set", "sw1d_refinement=4", "--out", str(out), "--quiet"], capsys)
    assert code in (0, 1), err
    case_json = json.loads((out / "case.json").read_text())
    assert case_json["parameters"]["dp"] == 0.02 and case_json["units"]["dp"] == "m"
    metrics = json.loads((out / "metrics.json").read_text())
    assert {"name", "value", "tolerance", "passed", "justification"} <= set(metrics[0])
    header = (out / "profiles.csv").read_text().splitlines()[0]
    assert header == "model,t,x,h"
    assert (out / "front.csv").read_text().startswith("model,t,x_front")
    assert (out / "profiles.png").stat().st_size > 0


def test_report_writes_markdown_with_every_metric(tmp_path):
    """``report`` machinery on one fast case: a folder per case and report.md listing metrics."""
    from verification.report import write_report

    ok = write_report(tmp_path, progress=False, log=lambda *a, **k: None, case_names=["deposit-slope"])
    text = (tmp_path / "report.md").read_text()
    assert ok and "## deposit-slope" in text and "sw1d_front_shape" in text
    assert (tmp_path / "deposit-slope" / "metrics.json").is_file()
