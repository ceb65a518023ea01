"""The interFoam reference of a case: a third, independent 2D model (issue 28).

OpenFOAM's interFoam (VOF, Navier-Stokes, the case's Herschel-Bulkley law with the cap
nu0 = B tau_c / rho) is run once per mesh by :mod:`verification.openfoam` and its tables are
shipped as package data (:mod:`verification.openfoam.references`), so a case compares with
it without OpenFOAM installed. Where SPH and sw1d disagree, it says which of the two errors
is which: SPH against it is SPH's own error as a 2D model, it against sw1d the size of the
shallow-water model difference.

A case loads the stored meshes whose physical parameters (``physics``: dotted keys) equal
the run's and that reach its end time; the finest becomes the model label
:data:`OPENFOAM_REF`, the next coarser :data:`OPENFOAM_REF_COARSE` (for the reference's own
mesh error). Both are references: ``score`` never reads them from a results folder, it loads
them again.
"""
import math

import numpy as np

from ..parameters import flatten

__all__ = ["OPENFOAM_REF", "OPENFOAM_REF_COARSE", "add_openfoam_references", "ensure_openfoam_references",
           "matching_references", "max_deviation_over", "profile_l1_against", "three_way_note"]

OPENFOAM_REF = "openfoam-ref"
"""Label of the finest stored interFoam mesh that matches the run."""

OPENFOAM_REF_COARSE = "openfoam-ref-coarse"
"""Label of the next coarser stored mesh."""


def matching_references(case_name: str, params, physics, t_end: float):
    """(stored references of ``case_name`` whose ``physics`` parameters equal ``params``' and
    that were run to at least ``t_end``, finest first; why the others do not apply)."""
    from ..openfoam.references import available

    wanted = flatten(params)
    used, why = [], []
    for reference in available(case_name):
        stored = flatten(reference.parameters)
        differ = [key for key in physics if not _equal(stored[key], wanted[key])]
        if differ:
            why.append(f"{reference.folder.name}: run at other {', '.join(differ)}")
        elif stored["t_end"] < t_end - 1e-9:
            why.append(f"{reference.folder.name}: run to t = {stored['t_end']:g} s only")
        else:
            used.append(reference)
    return sorted(used, key=lambda reference: reference.cell), why


def _equal(a, b) -> bool:
    if isinstance(a, float) or isinstance(b, float):
        return math.isclose(float(a), float(b), rel_tol=1e-12, abs_tol=0.0)
    return a == b


def add_openfoam_references(result, case_name: str, params, physics, t_end: float) -> list:
    """Merge the matching stored interFoam runs into ``result``'s tables (the finest as
    :data:`OPENFOAM_REF`, the next as :data:`OPENFOAM_REF_COARSE`), keep their provenance in
    ``result.derived`` and return the references used, finest first (a note says why there
    is none)."""
    used, why = matching_references(case_name, params, physics, t_end)
    if not used:
        result.notes.append(f"no stored interFoam reference of {case_name} at these parameters"
                            + (f" ({'; '.join(why)})" if why else ""))
        return []
    for label, reference in zip((OPENFOAM_REF, OPENFOAM_REF_COARSE), used):
        for stem, table in reference.tables().items():
            target = result.table(stem)
            target.rows.extend((label, *row[1:]) for row in table.rows if row[0] == "openfoam")
        provenance = reference.provenance
        result.derived[f"{label}_cell_m"] = reference.cell
        result.derived[f"{label}_provenance"] = {key: provenance[key] for key in
                                                 ("openfoam_version", "cell_m", "nu0_m2_s", "max_courant",
                                                  "wall_time_s", "date", "command")}
    return used[:2]


def max_deviation_over(times, values, reference_times, reference_values, t_from: float, t_to: float) -> float:
    """max over ``times`` in [t_from, t_to] of |values - reference| / |reference|, the reference
    interpolated in time onto ``times``; NaN where no time is in the window."""
    times = np.asarray(times, float)
    window = (times >= t_from - 1e-9) & (times <= t_to + 1e-9)
    if not np.any(window):
        return math.nan
    reference = np.interp(times[window], np.asarray(reference_times, float), np.asarray(reference_values, float))
    return float(np.max(np.abs(np.asarray(values, float)[window] - reference) / np.abs(reference)))


def ensure_openfoam_references(result, case_name: str, params, physics, t_end: float, metric: str) -> bool:
    """Load the stored interFoam runs into ``result`` unless they are there already (a result
    scored twice); True when a reference applies. When none does, each sph-role model's
    ``{label}{metric}`` is declared not applicable here, with the reason."""
    if any(result.has(stem, OPENFOAM_REF) for stem in ("profiles", "volume_front", "front")):
        return True
    if add_openfoam_references(result, case_name, params, physics, t_end):
        return True
    for label in result.labels("sph"):
        result.not_applicable(label, f"{label}{metric}", result.notes[-1])
    return False


def profile_l1_against(result, label: str, reference: str, t: float, x_max: float = math.inf) -> float:
    """Relative L1 difference of ``label``'s profile h(x) at time ``t`` from ``reference``'s, on
    the reference's points at x <= ``x_max`` (:func:`verification.compare.relative_l1_error`);
    NaN where either has no profile at ``t``."""
    from ..compare import relative_l1_error

    if result.matching_time("profiles", label, t) is None or result.matching_time("profiles", reference, t) is None:
        return math.nan
    x, h = result.curve_at("profiles", label, t)
    x_ref, h_ref = result.curve_at("profiles", reference, t)
    keep = x_ref <= x_max
    return relative_l1_error(x, h, x_ref[keep], h_ref[keep])


def three_way_note(result, what: str, differences: dict) -> None:
    """A note naming the pair of models that agree best, from ``differences`` {(a, b): value}
    (e.g. SPH against sw1d, SPH against interFoam, interFoam against sw1d), so that where the
    three disagree a reader sees which two agree."""
    finite = {pair: value for pair, value in differences.items() if math.isfinite(value)}
    if len(finite) < len(differences) or not finite:
        return
    a, b = min(finite, key=finite.get)
    listed = ", ".join(f"{x}-{y} {100 * value:.3g} %" for (x, y), value in finite.items())
    result.notes.append(f"three-way ({what}): {listed}: {a} and {b} agree best")
    result.derived[f"three_way_{what.replace(' ', '_')}"] = {f"{x}-{y}": value for (x, y), value in finite.items()}
