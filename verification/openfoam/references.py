"""Stored interFoam reference results: :class:`Reference`, :func:`available`, :func:`write_reference`.

Each reference is a folder ``references/<case>/cell_<N>mm/`` of this package (N the cell
size in mm, ``%g``: cell_10mm, cell_5mm, cell_2.5mm) holding

* the case's CSV tables exactly as the adapter writes them (model label ``openfoam``), so
  ``python -m verification score CASE FOLDER --as sph`` scores the folder as it stands;
* ``case.toml``: every case parameter of the run (the case's defaults, with ``dp`` = the cell
  size, the resolution the scorer's tolerances read, and the overrides named in
  ``PROVENANCE.toml``'s ``overrides``);
* ``PROVENANCE.toml``: how it was made (:data:`PROVENANCE_KEYS`: the OpenFOAM version, cell,
  cap or viscosity nu0, Courant limit, cells, steps, interFoam's wall time on ``cores``
  cores, the date and the exact shell ``command`` that regenerates the folder).

The OpenFOAM case itself (mesh, fields, logs) is not kept: a reference is a few hundred kB.

Regenerate one (atomic: the run goes to a hidden sibling folder that replaces the old one
only when complete)::

    python -m verification.openfoam reference laigle-a --cell 0.005

The folders are read from the installed package (``Path(__file__).parent``); a wheel holds
them only where the project's package data names ``verification/openfoam/references/*/*/*``.
"""
import datetime
import json
import os
import re
import shlex
import shutil
from dataclasses import dataclass
from pathlib import Path

__all__ = ["REFERENCES_DIR", "PROVENANCE_KEYS", "Reference", "available", "folder_name", "write_reference",
           "reference_command", "toml_text"]

REFERENCES_DIR = Path(__file__).parent / "references"
"""Where the stored references live (inside the installed package)."""

PROVENANCE_KEYS = ("case", "openfoam_version", "cell_m", "nu0_m2_s", "viscosity_model", "max_courant", "cells",
                   "mesh", "steps", "wall_time_s", "cores", "date", "overrides", "command")
"""The keys every PROVENANCE.toml has."""

_FOLDER = re.compile(r"^cell_([0-9]+(?:\.[0-9]+)?)mm$")


def folder_name(cell: float) -> str:
    """``cell_<N>mm`` with N = the cell size in mm (``%g``, e.g. 0.0025 -> cell_2.5mm)."""
    return f"cell_{round(1e3 * float(cell), 6):g}mm"


@dataclass(frozen=True)
class Reference:
    """One stored reference folder: its ``case``, ``cell`` [m], the case ``parameters`` (the
    case's ParameterSet read from its case.toml), its ``provenance`` (PROVENANCE.toml) and
    ``folder``."""

    case: str
    cell: float
    parameters: object
    provenance: dict
    folder: Path

    def tables(self) -> dict:
        """{stem: Table} of the case's tables in the folder (``verification.tables.read_tables``)."""
        from ..cases import CASES
        from ..tables import read_tables

        return read_tables(self.folder, CASES[self.case].tables)


def _load(case_name: str, folder: Path) -> Reference:
    import tomllib

    from ..casefile import load_case_file

    provenance = tomllib.loads((folder / "PROVENANCE.toml").read_text())
    case_file = load_case_file(folder / "case.toml")
    if case_file.case_name != case_name:
        raise ValueError(f"{folder}/case.toml is case {case_file.case_name!r}, not {case_name!r}")
    return Reference(case_name, float(provenance["cell_m"]), case_file.parameters, provenance, folder)


def available(case_name: str, root=None) -> list:
    """The stored references of ``case_name``, coarse to fine ([] if none)."""
    base = Path(root) if root is not None else REFERENCES_DIR
    folder = base / case_name
    if not folder.is_dir():
        return []
    found = [_load(case_name, child) for child in folder.iterdir()
             if child.is_dir() and _FOLDER.match(child.name) and (child / "PROVENANCE.toml").is_file()]
    return sorted(found, key=lambda reference: -reference.cell)


# ----------------------------------------------------------------------------- writing
def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)          # a TOML basic string is a JSON string for these texts
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def toml_text(values: dict, comment: str = "") -> str:
    """A flat TOML table (str, bool, int, float and lists of them)."""
    lines = [f"# {line}" for line in comment.splitlines()]
    lines += [f"{key} = {_toml_value(value)}" for key, value in values.items()]
    return "\n".join(lines) + "\n"


def reference_command(case_name: str, cell: float, overrides=()) -> str:
    """The shell command that regenerates the reference folder."""
    words = ["python", "-m", "verification.openfoam", "reference", case_name, "--cell", f"{cell:g}"]
    for item in overrides:
        words += ["--set", item]
    return " ".join(shlex.quote(w) for w in words)


def _openfoam_version(log_path: Path) -> str:
    """'v1912 (Build: OPENFOAM=1912 patch=200626)' from the banner of interFoam's log (the banner's
    Version field is empty in Debian's build; its API number is the release), 'unknown' if none."""
    version, build = None, None
    try:
        for line in log_path.read_text(errors="replace").splitlines()[:40]:
            if version is None and (found := re.search(r"Version:\s*(v[0-9][^\s|]*)", line)):
                version = found.group(1)
            if build is None and line.startswith("Build"):
                build = line.split(":", 1)[1].strip()
    except OSError:
        pass
    if version is None and build and (api := re.search(r"OPENFOAM=([0-9]+)", build)):
        version = f"v{api.group(1)}"
    if version is None:
        return "unknown"
    return f"{version} (Build: {build})" if build else version


def write_reference(case_name: str, cell: float, overrides=(), root=None, max_courant=0.5, progress=True,
                    log=print) -> Path:
    """Run ``case_name`` at its defaults (and ``overrides``) with cells of ``cell`` [m] on one core
    and write its reference folder under ``root`` (default: this package's ``references/``)."""
    from .adapter import run_case

    base = Path(root) if root is not None else REFERENCES_DIR
    final = base / case_name / folder_name(cell)
    final.parent.mkdir(parents=True, exist_ok=True)
    run = final.parent / f".{final.name}.run-{os.getpid()}"
    staged = final.parent / f".{final.name}.partial-{os.getpid()}"
    for path in (run, staged):
        shutil.rmtree(path, ignore_errors=True)
    run_case(case_name, run, overrides=overrides, cell=cell, max_courant=max_courant, threads=1,
             progress=progress, log=log)
    summary = json.loads((run / "openfoam.json").read_text())
    staged.mkdir()
    for path in sorted(run.glob("*.csv")) + [run / "case.toml"]:
        shutil.copy2(path, staged / path.name)
    provenance = {
        "case": case_name,
        "openfoam_version": _openfoam_version(run / "openfoam" / "log.interFoam"),
        "cell_m": float(cell),
        "nu0_m2_s": summary["nu0_m2_s"],
        "viscosity_model": summary.get("viscosity_model", "HerschelBulkley"),
        "max_courant": summary["max_courant"],
        "cells": int(summary["cells"][0] * summary["cells"][1]),
        "mesh": list(summary["cells"]),
        "steps": summary["interFoam_steps"],
        "wall_time_s": summary["interFoam_wall_s"],
        "cores": 1,
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "overrides": list(overrides),
        "command": reference_command(case_name, cell, overrides),
    }
    (staged / "PROVENANCE.toml").write_text(toml_text(
        provenance, f"interFoam reference of {case_name} (verification.openfoam.references); regenerate with "
                    f"the command below, from the repository root"))
    shutil.rmtree(run)
    old = final.parent / f".{final.name}.old-{os.getpid()}"
    if final.exists():
        final.rename(old)
    staged.rename(final)
    shutil.rmtree(old, ignore_errors=True)
    log(f"wrote {final} ({sum(p.stat().st_size for p in final.iterdir()) / 1e3:.0f} kB)")
    return final
