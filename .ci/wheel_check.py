"""CI step: the built wheel, installed anywhere, runs the cases by itself.

``python .ci/wheel_check.py`` (run by ``.ci/run`` from the checkout, after installing it):

1. builds the wheel of the checkout (``pip wheel --no-deps``) into a temporary folder;
2. checks that the wheel holds every reference data file of ``muddy_data/SHA256SUMS``,
   byte for byte;
3. installs it, with its dependencies, into a fresh virtual environment in that
   temporary folder, outside the checkout;
4. from an empty folder, with ``MUDDY_SHARED_DIR`` and ``PYTHONPATH`` unset: checks that
   the packages imported are the installed ones (``verification.__file__`` ...), runs
   ``python -m muddy_data verify``, ``python -m verification run ritter --ci`` and the
   data-backed ``python -m verification run viscous-lock --ci``, which must pass, and
   ``python -m verification sweep viscous-lock-uncertainty --dry-run`` (the shipped sweep
   specs and their packaged samples);
5. truncates an installed data file and checks that ``viscous-lock`` then stops with one
   line naming the file and how to reinstall, exit status 2.

Any failure prints ``wheel check FAILED: <step>`` with the command, its exit status and
the end of its output, and exits 1. The temporary folder is removed in every case.
"""
import hashlib
import json
import os
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("analytic", "muddy_data", "sph2d", "sw1d", "verification")
DATA_FILE = "muddy_data/birnbaum2021_dambreak_MVI4776/front_position_MVI4776_enkf.csv"
TAIL = 3000


class CheckFailed(Exception):
    """One step of the check failed; the message says which and why."""


def run(step, command, cwd, env=None, expect=0):
    """Run ``command``; return it completed, or raise CheckFailed naming ``step``."""
    started = time.perf_counter()
    completed = subprocess.run([str(c) for c in command], cwd=cwd, env=env, capture_output=True,
                               text=True)
    if completed.returncode != expect:
        output = (completed.stdout + completed.stderr)[-TAIL:]
        raise CheckFailed(f"{step}: `{' '.join(map(str, command))}` (in {cwd}) exited "
                          f"{completed.returncode}, expected {expect}; end of its output:\n{output}")
    print(f"  ok  {step} ({time.perf_counter() - started:.0f} s)", flush=True)
    return completed


def build_wheel(dist: Path) -> Path:
    run("build the wheel", [sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps",
                            "--wheel-dir", dist, ROOT], cwd=ROOT)
    wheels = sorted(dist.glob("muddy_sph-*.whl"))
    if len(wheels) != 1:
        raise CheckFailed(f"build the wheel: expected one muddy_sph wheel in {dist}, found {wheels}")
    return wheels[0]


def checkout_manifest() -> dict:
    """The data manifest of this checkout (``muddy_data.manifest``, installed by .ci/run)."""
    try:
        import muddy_data
    except ImportError:
        raise CheckFailed("wheel contents: muddy_data is not importable; install the checkout first "
                          "(pip install -e .)") from None
    if Path(muddy_data.__file__).resolve().parent != ROOT / "muddy_data":
        raise CheckFailed(f"wheel contents: muddy_data is imported from {muddy_data.__file__}, not from "
                          f"this checkout {ROOT}; install the checkout first (pip install -e .)")
    return muddy_data.manifest()


def check_wheel_data(wheel: Path) -> None:
    """Every file of the data manifest is in the wheel with the digest the manifest records."""
    manifest = {"muddy_data/" + relative: digest for relative, digest in checkout_manifest().items()}
    with zipfile.ZipFile(wheel) as archive:
        names = set(archive.namelist())
        missing = sorted(set(manifest) - names)
        if missing or "muddy_data/SHA256SUMS" not in names:
            raise CheckFailed(f"wheel contents: {wheel.name} lacks {missing or 'muddy_data/SHA256SUMS'}; "
                              f"see [tool.setuptools.package-data] in pyproject.toml")
        changed = [name for name, digest in manifest.items()
                   if hashlib.sha256(archive.read(name)).hexdigest() != digest]
    if changed:
        raise CheckFailed(f"wheel contents: these files differ from SHA256SUMS: {changed}")
    print(f"  ok  wheel holds the {len(manifest)} reference data files of SHA256SUMS", flush=True)


def install(wheel: Path, venv: Path) -> Path:
    """A fresh virtual environment with the wheel and its dependencies; its python."""
    run("create a fresh virtual environment", [sys.executable, "-m", "venv", venv], cwd=venv.parent)
    python = venv / "bin" / "python"
    run("install the wheel and its dependencies", [python, "-m", "pip", "install", "--quiet", wheel],
        cwd=venv.parent)
    return python


def clean_environment() -> dict:
    """The environment without the variables that could lead to the checkout or its data."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("MUDDY_SHARED_DIR", "PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV")}
    return env


def check_imports(python: Path, venv: Path, empty: Path, env: dict) -> Path:
    """The packages come from the fresh environment; returns its site-packages."""
    code = ("import " + ", ".join(PACKAGES) + "\n"
            + "".join(f"print({name}.__file__)\n" for name in PACKAGES))
    completed = run("import the installed packages", [python, "-c", code], cwd=empty, env=env)
    files = [Path(line) for line in completed.stdout.split()]
    for name, file in zip(PACKAGES, files):
        print(f"      {name}.__file__ = {file}")
        if venv not in file.parents or ROOT in file.parents:
            raise CheckFailed(f"import the installed packages: {name} came from {file}, not from "
                              f"the fresh environment {venv}")
    return files[PACKAGES.index("muddy_data")].parents[1]


def check_cases(python: Path, empty: Path, env: dict) -> None:
    run("python -m muddy_data verify", [python, "-m", "muddy_data", "verify"], cwd=empty, env=env)
    for case in ("ritter", "viscous-lock"):
        run(f"python -m verification run {case} --ci", [python, "-m", "verification", "run", case,
                                                       "--ci", "--quiet", "--out", empty / case],
            cwd=empty, env=env)
        if not (empty / case / "metrics.json").is_file():
            raise CheckFailed(f"python -m verification run {case} --ci: no metrics.json in {empty / case}")
        # the stored interFoam references come with the wheel: the case compares with them
        names = {metric["name"] for metric in json.loads((empty / case / "metrics.json").read_text())}
        if "sph_vs_openfoam_" not in " ".join(names):
            raise CheckFailed(f"python -m verification run {case} --ci: no metric against the stored interFoam "
                              f"run (verification/openfoam/references missing from the wheel?)")
    # the shipped sweep specs and their packaged sample file come with the wheel
    completed = run("python -m verification sweep viscous-lock-uncertainty --dry-run",
                    [python, "-m", "verification", "sweep", "viscous-lock-uncertainty", "--dry-run"],
                    cwd=empty, env=env)
    if "320 member(s), 320 valid" not in completed.stdout:
        raise CheckFailed("sweep --dry-run: the shipped viscous-lock sweep did not resolve its 320 members")


def check_corrupted_install(python: Path, site_packages: Path, empty: Path, env: dict) -> None:
    """A truncated installed data file: one line naming it and how to reinstall, exit 2."""
    target = site_packages / DATA_FILE
    target.write_bytes(target.read_bytes()[:500])
    completed = run("a corrupted installed data file exits 2",
                    [python, "-m", "verification", "run", "viscous-lock", "--quiet", "--out",
                     empty / "corrupted"], cwd=empty, env=env, expect=2)
    err = completed.stderr
    if err.count("\n") != 1 or str(target) not in err or "pip install --force-reinstall" not in err:
        raise CheckFailed(f"a corrupted installed data file: expected one line naming {target} and "
                          f"'pip install --force-reinstall', got:\n{err[-TAIL:]}")
    print(f"      {err.strip()}")


def main() -> int:
    started = time.perf_counter()
    print("wheel check: build, install into a fresh environment, run from an empty folder", flush=True)
    with tempfile.TemporaryDirectory(prefix="muddy-wheel-check-") as folder:
        folder = Path(folder).resolve()
        empty, venv = folder / "empty", folder / "venv"
        empty.mkdir()
        try:
            wheel = build_wheel(folder / "dist")
            check_wheel_data(wheel)
            python = install(wheel, venv)
            env = clean_environment()
            site_packages = check_imports(python, venv, empty, env)
            check_cases(python, empty, env)
            check_corrupted_install(python, site_packages, empty, env)
        except CheckFailed as error:
            print(f"wheel check FAILED: {error}", file=sys.stderr)
            return 1
    print(f"wheel check passed in {time.perf_counter() - started:.0f} s", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
