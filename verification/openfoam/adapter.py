"""One OpenFOAM run of a verification case, from its parameters to a scorable results folder.

:func:`run_case` resolves the case's parameters (defaults, then ``--set`` through
:func:`verification.overrides.apply_overrides`), expresses the case for interFoam
(:mod:`~verification.openfoam.cases`), writes and runs the OpenFOAM case, converts its
fields to the case's CSVs (:mod:`~verification.openfoam.convert`) and writes ``case.toml``
(with ``dp`` = the cell size, the resolution the scorer's tolerances read) and
``openfoam.json`` (the settings, cap, mesh and timings). Everything is written into a
hidden sibling folder that is renamed to the results folder only when complete; a failed
run leaves ``DIR.failed`` (the OpenFOAM case and its logs) and raises AdapterError.
The folder then holds what ``python -m verification score CASE DIR --as sph`` reads.
"""
import json
import os
import shutil
import time
from pathlib import Path

from .cases import express
from .convert import MODEL, channel_tables, fields_at, flume_tables, layer_tables
from .dictionaries import write_case
from .errors import AdapterError
from .runner import openfoam_environment, run_openfoam
from .settings import OpenFOAMSettings

__all__ = ["resolve", "run_case", "FIELDS_KEPT"]

FIELDS_KEPT = ("system", "constant", "0")
"""What of the OpenFOAM case folder stays in the results (the sampled time folders are removed
unless asked for: 150 ASCII fields of a 5 mm laigle-a are ~100 MB)."""


def resolve(case_name: str, overrides=(), cell=None, nu0_cap=None, max_courant=0.5, threads=1):
    """(case, params, settings, expressed) or AdapterError (unknown case, bad --set, bad settings)."""
    from ..cases import CASES
    from ..overrides import apply_overrides

    if case_name not in CASES:
        raise AdapterError(f"unknown case {case_name!r} (known: {', '.join(CASES)})")
    case = CASES[case_name]
    try:
        params = apply_overrides(case.parameters, list(overrides))
        settings = OpenFOAMSettings(cell=float(params.dp if cell is None else cell), nu0_cap=nu0_cap,
                                    max_courant=max_courant, threads=threads)
    except ValueError as error:
        raise AdapterError(str(error)) from None
    return case, params, settings, express(case_name, params, settings)


def _nu0_rule(setup, nu0_cap) -> str:
    if setup.law == "Newtonian":
        return "Newtonian nu = the case's sph_viscosity / rho"
    if nu0_cap is not None:
        return "given"
    if setup.n > 1.0:
        return "B tau_c / rho + K gamma^(n-1) / rho at gamma = 100 1/s (shear-thickening)"
    return "B tau_c / rho (Papanastasiou plateau)"


def _tables(expressed, case_dir):
    setup = expressed.setup
    try:
        if expressed.kind == "channel":
            return channel_tables(expressed, fields_at(case_dir, setup, "U"))
        alphas = fields_at(case_dir, setup, "alpha.water")
        if expressed.kind == "layer":
            return layer_tables(expressed, alphas, fields_at(case_dir, setup, "U"))
        velocities = fields_at(case_dir, setup, "U", setup.velocity_times) if setup.velocity_times else None
        return flume_tables(expressed, alphas, velocities)
    except ValueError as error:
        raise AdapterError(f"cannot read interFoam's results: {error}") from None


def run_case(case_name: str, out, overrides=(), cell=None, nu0_cap=None, max_courant=0.5, threads=1,
             overwrite=False, keep_fields=False, progress=True, log=print) -> Path:
    """Run the case in interFoam and write its results folder ``out`` (see the module doc)."""
    from ..casefile import case_file_text
    from ..tables import write_table

    case, params, settings, expressed = resolve(case_name, overrides, cell, nu0_cap, max_courant, threads)
    openfoam_environment(threads)      # fails early, before anything is written
    out = Path(out)
    if out.exists() and (not out.is_dir() or any(out.iterdir())) and not overwrite:
        raise AdapterError(f"{out} exists and is not empty (use --overwrite)")
    setup = expressed.setup
    log(f"{case.name} in interFoam: {setup.nx} x {setup.ny} cells of {1e3 * settings.cell:g} mm, "
        f"nu0 = {setup.nu0:.4g} m^2/s, to t = {setup.t_end:g} s on {threads} process(es)")
    partial = out.parent / f".{out.name}.partial-{os.getpid()}"
    shutil.rmtree(partial, ignore_errors=True)
    case_dir = partial / "openfoam"
    write_case(case_dir, setup, threads)
    try:
        timing = run_openfoam(case_dir, setup.t_end, threads, progress=progress)
        started = time.monotonic()
        result = _tables(expressed, case_dir)
    except (AdapterError, KeyboardInterrupt):
        failed = out.parent / f"{out.name}.failed"
        shutil.rmtree(failed, ignore_errors=True)
        partial.rename(failed)
        raise
    for stem, table in result.tables.items():
        write_table(partial / f"{stem}.csv", table)
    (partial / "case.toml").write_text(case_file_text(case, expressed.params))
    summary = {"case": case.name, "model": MODEL, "cell_m": settings.cell, "nu0_m2_s": setup.nu0,
               "viscosity_model": setup.law, "walls": setup.walls,
               "nu0_rule": _nu0_rule(setup, nu0_cap),
               "max_courant": settings.max_courant, "threads": threads, "cells": [setup.nx, setup.ny],
               "interFoam_steps": timing["steps"], "interFoam_wall_s": round(timing["wall_s"], 2),
               "convert_wall_s": round(time.monotonic() - started, 2)}
    (partial / "openfoam.json").write_text(json.dumps(summary, indent=2) + "\n")
    if not keep_fields:
        for child in case_dir.iterdir():
            if child.is_dir() and child.name not in FIELDS_KEPT:
                shutil.rmtree(child)
    if out.exists():
        shutil.rmtree(out)
    partial.rename(out)
    log(f"wrote {out} ({', '.join(sorted(f'{s}.csv' for s in result.tables))}, case.toml); interFoam "
        f"{timing['wall_s']:.1f} s, {timing['steps']} steps; score it with: python -m verification score "
        f"{case.name} {out} --as sph")
    return out
