"""The reference data shipped in ``muddy_data``: complete, intact, identical to their source.

* every packaged file is listed in ``SHA256SUMS`` with its digest, and every listed file is
  there (this is also how a corrupted installation is detected at read time);
* the packaged copy is byte-identical to the project's shared reference data when that
  folder is reachable (``$MUDDY_SHARED_DIR/data``, or ``shared/data`` next to the checkout);
  skipped otherwise: nothing else reads it;
* a corrupted, truncated or missing file is one ``DataFileError`` line naming the file and
  how to restore it, and ``python -m verification run`` turns it into exit status 2;
* ``MUDDY_SHARED_DIR`` is an explicit override: its files are read as they are, and a file
  missing there is an error naming the variable;
* the case parameters of ``viscous-lock`` are the data set's metadata and EnKF modes.
"""
import hashlib
import math
import os
import shutil
from pathlib import Path

import pytest

import muddy_data
from muddy_data import DataFileError
from muddy_data.__main__ import main as muddy_data_main

PACKAGE = Path(muddy_data.__file__).parent
FRONT = ("birnbaum2021_dambreak_MVI4776", "front_position_MVI4776_enkf.csv")


@pytest.fixture(autouse=True)
def packaged_data(monkeypatch):
    """Every test here reads the packaged copy unless it sets the override itself."""
    monkeypatch.delenv(muddy_data.OVERRIDE_VARIABLE, raising=False)


@pytest.fixture
def data_copy(tmp_path, monkeypatch):
    """A copy of the packaged data that the package reads instead (an "installation" to break)."""
    copy = tmp_path / "site-packages" / "muddy_data"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    monkeypatch.setattr(muddy_data, "_package_root", lambda: copy)
    return copy


def packaged_files() -> set[str]:
    """Every data file in the package folder, as "<data set>/<file>"."""
    return {path.relative_to(PACKAGE).as_posix() for path in PACKAGE.rglob("*")
            if path.is_file() and path.suffix not in (".py", ".pyc") and "__pycache__" not in path.parts
            and path.name != muddy_data.MANIFEST_NAME}


def test_manifest_lists_every_packaged_file_with_its_digest():
    listed = muddy_data.manifest()
    assert set(listed) == packaged_files()
    for relative, digest in listed.items():
        assert hashlib.sha256((PACKAGE / relative).read_bytes()).hexdigest() == digest, relative
    assert muddy_data.verify() == []
    datasets = {relative.split("/")[0] for relative in listed}
    assert datasets == {"ancey2008_ideal_dambreak_slope", "birnbaum2021_dambreak_MVI4776"}
    for dataset in datasets:  # each data set carries its provenance and citation
        assert f"{dataset}/SOURCE.md" in listed


def _shared_data_folder():
    """The project's shared reference data, where reachable: $MUDDY_SHARED_DIR/data, or the
    folder ``shared/data`` beside the checkout (a developer's machine, CI). None elsewhere."""
    override = os.environ.get(muddy_data.OVERRIDE_VARIABLE)
    candidates = [Path(override) / "data"] if override else []
    candidates.append(Path(__file__).resolve().parents[2].parent / "shared" / "data")
    return next((folder for folder in candidates if folder.is_dir()), None)


SHARED_DATA = _shared_data_folder()


@pytest.mark.skipif(SHARED_DATA is None, reason="no shared reference data reachable to compare with "
                    "(set MUDDY_SHARED_DIR to the folder holding data/)")
@pytest.mark.parametrize("dataset", sorted({r.split("/")[0] for r in muddy_data.manifest()}))
def test_packaged_copy_is_byte_identical_to_the_shared_data(dataset):
    source = SHARED_DATA / dataset
    assert source.is_dir(), f"{source} missing: the packaged {dataset} has no source to compare with"
    source_files = {p.relative_to(source).as_posix() for p in source.rglob("*") if p.is_file()}
    packaged = {r.split("/", 1)[1] for r in muddy_data.manifest() if r.startswith(dataset + "/")}
    assert packaged == source_files
    for name in sorted(source_files):
        assert (PACKAGE / dataset / name).read_bytes() == (source / name).read_bytes(), name


def test_a_truncated_file_is_one_line_naming_it_and_how_to_reinstall(data_copy):
    target = data_copy / FRONT[0] / FRONT[1]
    target.write_bytes(target.read_bytes()[:1000])
    with pytest.raises(DataFileError) as raised:
        muddy_data.read_text(*FRONT)
    message = str(raised.value)
    assert str(target) in message and "corrupted" in message
    assert "pip install --force-reinstall" in message and "\n" not in message
    assert muddy_data.verify() == [message]


def test_a_missing_file_is_one_line_naming_it(data_copy):
    target = data_copy / "ancey2008_ideal_dambreak_slope" / "original" / "ex1.txt"
    target.unlink()
    with pytest.raises(DataFileError, match="missing from the installation") as raised:
        muddy_data.read_bytes("ancey2008_ideal_dambreak_slope", "original/ex1.txt")
    assert str(target) in str(raised.value) and "\n" not in str(raised.value)


def test_a_file_that_is_not_packaged_is_refused():
    with pytest.raises(DataFileError, match="not a file of the packaged reference data"):
        muddy_data.read_bytes("birnbaum2021_dambreak_MVI4776", "nothing.csv")


def test_in_a_checkout_the_hint_is_git():
    assert (PACKAGE.parent / "pyproject.toml").is_file()  # tests run from a checkout
    assert muddy_data._restore_hint().startswith(f"restore it: git -C {PACKAGE.parent} checkout")


def test_verification_run_reports_a_corrupted_file_as_exit_2(data_copy, tmp_path, capsys):
    from verification.__main__ import main

    target = data_copy / FRONT[0] / FRONT[1]
    target.write_bytes(target.read_bytes().replace(b"0.0", b"9.9", 1))
    code = main(["run", "viscous-lock", "--models", "analytic", "--quiet", "--out", str(tmp_path / "run")])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("error: reference data file ")
    assert str(target) in err and "pip install --force-reinstall" in err and "Traceback" not in err


def test_muddy_data_verify_command(data_copy, capsys):
    assert muddy_data_main(["verify"]) == 0
    assert f"{len(muddy_data.manifest())} reference data files intact" in capsys.readouterr().out
    (data_copy / "birnbaum2021_dambreak_MVI4776" / "SOURCE.md").write_text("edited")
    assert muddy_data_main(["verify"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "SOURCE.md is corrupted" in err


def test_override_reads_its_own_files_and_names_the_variable_when_one_is_missing(tmp_path, monkeypatch):
    monkeypatch.setenv(muddy_data.OVERRIDE_VARIABLE, str(tmp_path))
    with pytest.raises(DataFileError, match=f"MUDDY_SHARED_DIR={tmp_path} is set") as raised:
        muddy_data.read_text(*FRONT)
    assert str(tmp_path / "data" / FRONT[0] / FRONT[1]) in str(raised.value)
    own = tmp_path / "data" / FRONT[0] / FRONT[1]
    own.parent.mkdir(parents=True)
    own.write_text("# a newer version, say\ntime_s,x_front_from_gate_m\n1.0,0.5\n")
    assert muddy_data.read_csv(*FRONT) == [{"time_s": "1.0", "x_front_from_gate_m": "0.5"}]


def test_viscous_lock_parameters_are_the_data_sets_metadata():
    """rho, the lock and the HB law of the case are the experiment's metadata and the EnKF
    posterior modes (to the digits the case quotes); the 300 posterior samples bracket them."""
    from verification.cases.viscous_lock import BIRNBAUM_FIT, CASE

    meta = {row["key"]: row["value"] for row in muddy_data.read_csv(FRONT[0], "metadata_MVI4776.csv")
            if row["file"] == "enkf"}
    params = CASE.parameters
    assert (params.rho, params.reservoir_length, params.gate_depth) == (
        float(meta["Rho"]), float(meta["L"]), float(meta["H"]))
    for ours, key, digits in ((BIRNBAUM_FIT.K, "K", 2), (BIRNBAUM_FIT.tau_c, "tauy", 3),
                              (BIRNBAUM_FIT.n, "n", 3)):
        assert ours == round(float(meta[f"{key}_post"]), digits)
        assert float(meta[f"{key}_Q05"]) < ours < float(meta[f"{key}_Q95"])
    samples = muddy_data.read_csv(FRONT[0], "enkf_posterior_samples_MVI4776.csv")
    assert len(samples) == 300
    for ours, column in ((BIRNBAUM_FIT.K, "K_Pa_sn"), (BIRNBAUM_FIT.tau_c, "tauy_Pa"), (BIRNBAUM_FIT.n, "n")):
        values = [float(row[column]) for row in samples]
        assert min(values) < ours < max(values) and all(math.isfinite(v) for v in values)
