"""Case files (TOML): round trip of every shipped case, clear errors, and a hypothesis
property test that random malformed files never give a traceback and never start a run.
"""
import math
import re

import pytest
from hypothesis import example, given, settings, strategies as st

import verification.__main__ as cli
from verification.casefile import (SECTIONS, CaseFileError, OutputOptions, case_file_text,
                                   file_path_of, load_case_file, parse_case_text, section_of)
from verification.cases import CASES
from verification.parameters import flatten

CASE_NAMES = sorted(CASES)
LAIGLE = case_file_text(CASES["laigle-a"])


@pytest.mark.parametrize("name", CASE_NAMES)
def test_every_shipped_case_round_trips_through_its_file(name, tmp_path):
    path = tmp_path / "case.toml"
    path.write_text(case_file_text(CASES[name], models=CASES[name].models[:1]))
    loaded = load_case_file(path)
    assert loaded.case_name == name and loaded.parameters == CASES[name].parameters
    assert loaded.output == OutputOptions() and loaded.models == CASES[name].models[:1]
    for key in flatten(CASES[name].parameters):
        assert section_of(key) in SECTIONS[:-1]


@pytest.mark.parametrize("name", CASE_NAMES)
def test_every_key_show_writes_is_a_set_key(name):
    """`show` writes ``[numerics.viscous] integration = ...``: ``--set
    numerics.viscous.integration=...`` (the path a user reads there) sets the same parameter as
    ``--set viscous.integration=...``, for every parameter of every case, with its value
    changed to prove it was applied."""
    from verification.overrides import apply_overrides

    case = CASES[name]
    text = case_file_text(case)
    section, paths = None, []
    for line in text.splitlines():
        header = re.fullmatch(r"\[([\w.]+)\]", line.strip())
        if header:
            section = header.group(1)
        elif section and section != "output" and re.match(r"\w+ = ", line):
            paths.append(f"{section}.{line.split(' = ', 1)[0]}")
    values = flatten(case.parameters)
    assert sorted(paths) == sorted(file_path_of(key) for key in values)
    for key, value in values.items():
        if isinstance(value, (bool, str, list, tuple)):
            written = str(value).lower() if isinstance(value, bool) else (
                ",".join(repr(float(v)) for v in value) if isinstance(value, (list, tuple)) else value)
            assert flatten(apply_overrides(case.parameters, [f"{file_path_of(key)}={written}"])) == values
            continue
        changed = type(value)(value * 0.9) if value != 0 else type(value)(1)
        try:
            by_key = flatten(apply_overrides(case.parameters, [f"{key}={changed}"]))
        except ValueError:
            continue            # a value the case's range or cross-field checks refuse
        assert by_key != values
        assert flatten(apply_overrides(case.parameters, [f"{file_path_of(key)}={changed}"])) == by_key, key


def test_omitted_keys_keep_the_defaults_and_sections_override():
    text = 'case = "laigle-a"\n[material.rheology]\ntau_c = 40\n[gauges]\nstations = [0.5, 1.5]\n'
    parsed = parse_case_text(text)
    assert parsed.parameters.rheology.tau_c == 40.0 and parsed.parameters.gauges == (0.5, 1.5)
    assert parsed.parameters.dp == CASES["laigle-a"].parameters.dp


@pytest.mark.parametrize("text, expected", [
    ('case = "laigle-a"\n[numerics]\ndpp = 0.01\n', r"unknown key 'dpp' in \[numerics\].*did you mean 'dp'"),
    ('case = "laigle-a"\n[geometry]\ndp = 0.01\n', r"'dp' belongs in \[numerics\], not \[geometry\]"),
    ('case = "laigle-a"\n[numerics]\ndp = -0.01\n', r"dp = -0.01 m is out of range; allowed: 0 < value <= 0.1"),
    ('case = "laigle-a"\n[numerics]\ndp = "fine"\n', r"dp must be a number"),
    ('case = "laigle-a"\n[numerics]\ncfl = 1.5\n', r"cfl = 1.5 - is out of range; allowed: 0 < value <= 1"),
    ('case = "laigle-a"\n[numerics]\nmach = 0\n', r"mach = 0.0 - is out of range"),
    ('case = "laigle-a"\n[material.rheology]\nn = 7\n', r"n = 7.0 - is out of range; allowed: 0.05 <= value <= 2"),
    ('case = "laigle-a"\n[numerics]\nt_end = nan\n', r"t_end must be finite"),
    ('case = "laigle-a"\n[gauges]\nstations = [0.5, 9.0]\n', r"gauges .* must lie inside the flume"),
    ('case = "laigle-a"\n[numerics]\nrelax_steps = 10.5\n', r"relax_steps must be an integer"),
    ('case = "laigle-a"\n[numerics]\nmomentum = "eq13"\n', r"momentum = 'eq13' is not allowed; allowed: one of"),
    ('case = "laigle"\n', r"unknown case 'laigle'.*did you mean 'laigle-a'"),
    ('[numerics]\ndp = 0.01\n', r"needs a top-level case"),
    ('case = "laigle-a"\n[numerix]\ndp = 0.01\n', r"unknown top-level key or section 'numerix'.*did you mean 'numerics'"),
    ('case = "laigle-a"\nmodels = ["sph", "lbm"]\n', r"has no model 'lbm'"),
    ('case = "laigle-a"\n[output]\nvtk = "yes"\n', r"output.vtk must be true or false"),
    ('case = "laigle-a"\n[output]\ncheckpoint_minute = 5\n', r"did you mean 'checkpoint_minutes'"),
    ('case = "laigle-a"\n[numerics\n', r"not valid TOML"),
    ('case = "ritter"\n[geometry]\nflume_length = 0.5\n', r"flume_length = 0.5 m is shorter than the exact front"),
])
def test_each_mistake_gives_one_clear_message(text, expected):
    with pytest.raises(CaseFileError, match=expected) as error:
        parse_case_text(text, where="case.toml")
    message = str(error.value)
    assert message.startswith("case.toml: ") and "\n" not in message


def test_the_command_line_exits_2_before_anything_runs(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(cli, "run_case", _must_not_run)
    path = tmp_path / "bad.toml"
    path.write_text('case = "laigle-a"\n[numerics]\ncfl = 2\n')
    for main, argv in ((cli.main, ["run", str(path), "--out", str(tmp_path / "out")]),
                       (lambda a: cli.main_single_model("sph", a), ["run", str(path)]),
                       (lambda a: cli.main_single_model("sw1d", a), ["run", str(path)])):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err.startswith("error: ") and "cfl" in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()
    assert cli.main(["run", str(tmp_path / "missing.toml")]) == 2
    assert "does not exist" in capsys.readouterr().err


def _must_not_run(*args, **kwargs):
    raise AssertionError("a run started from an invalid case file")


_ASSIGNMENT = re.compile(r"^([A-Za-z_]+) = (.*?)(    #.*)?$")
_JUNK_VALUES = ["-1", "0", "1e999", "nan", "inf", "-inf", '"text"', "true", "[]", "[1, \"a\"]",
                "{a = 1}", "1979-05-27", "[[1]]", '"eq12"', "1e-30", "1e30", "0.5", "3", "[0.5, 1.0]"]


def _lines_of(name):
    return case_file_text(CASES[name]).splitlines()


@st.composite
def malformed_case_files(draw):
    """A shipped case file with one to three random edits: a value replaced by junk, a
    line inserted (unknown key, wrong section, bad header), a line deleted, or the file
    cut short."""
    lines = _lines_of(draw(st.sampled_from(CASE_NAMES)))
    for _ in range(draw(st.integers(1, 3))):
        if not lines:                      # an earlier edit emptied the file
            lines = [""]
        edit = draw(st.sampled_from(["value", "insert", "delete", "truncate"]))
        k = draw(st.integers(0, len(lines) - 1))
        if edit == "value":
            match = _ASSIGNMENT.match(lines[k])
            if match:
                junk = draw(st.one_of(st.sampled_from(_JUNK_VALUES), st.text(max_size=8)))
                lines[k] = f"{match.group(1)} = {junk}"
        elif edit == "insert":
            key = draw(st.one_of(st.sampled_from(["dp", "tau_c", "rho", "stations", "gauges", "vtk",
                                                  "case", "slope_percent", "t_end"]),
                                 st.from_regex(r"[a-z_]{1,10}", fullmatch=True)))
            line = draw(st.sampled_from([f"{key} = 1.0", f"[{key}]", f"[numerics.{key}]",
                                         f'{key} = "x"', f"{key} = [1, 2]"]))
            lines.insert(k, line)
        elif edit == "delete":
            del lines[k]
        else:
            text = "\n".join(lines)
            lines = text[:draw(st.integers(0, len(text)))].splitlines() or [""]
    return "\n".join(lines) + "\n"


@settings(max_examples=15 * settings.default.max_examples // 4)  # cheap: several times the profile's budget
@given(text=malformed_case_files())
@example(text='case = "laigle-a"\n[numerics]\ndp = 1e999\n')
@example(text='case = "laigle-a"\n[output]\nsnapshot_interval = -1\n')
@example(text="\x00")
@example(text="")
def test_malformed_case_files_never_traceback_and_never_run(text, tmp_path_factory, monkeypatch):
    """Either the file is valid (every value finite and in range: it may run), or the
    command line prints one line ``error: ...`` and exits 2 without starting a run."""
    try:
        parsed = parse_case_text(text)
    except CaseFileError as error:
        assert "\n" not in str(error)
        folder = tmp_path_factory.mktemp("malformed")
        path = folder / "case.toml"
        path.write_text(text)
        monkeypatch.setattr(cli, "run_case", _must_not_run)
        assert cli.main(["run", str(path), "--out", str(folder / "out"), "--quiet"]) == 2
        assert not (folder / "out").exists()
        return
    for value in flatten(parsed.parameters).values():
        if isinstance(value, float):
            assert math.isfinite(value)
