"""Registry of the shared verification cases (one module per case).

``CASES`` maps the case name used on the command line to its
:class:`~verification.cases.base.Case`. Case modules import the solvers lazily, inside
their ``simulate`` and ``score`` functions, so that ``python -m verification list`` is
instant and a case whose model is missing fails only when it is run. A new case: a module
like ``ritter.py`` (parameters, ``simulate``, ``score``, ``spec``, ``scales``, ``CASE``),
named in ``CASE_MODULES``.
"""
import difflib
import importlib

from .base import Case, CaseResult, ConvergenceCheck, MODEL_NAMES, Table

__all__ = ["CASES", "CASE_MODULES", "get_case", "Case", "CaseResult", "ConvergenceCheck", "Table", "MODEL_NAMES",
           "UnknownCaseError"]

CASE_MODULES = (
    "poiseuille_hb",
    "open_channel_hb",
    "ritter",
    "ideal_dambreak_slope",
    "viscous_lock",
    "deposit_slope",
    "deposit_slump",
    "laigle_a",
)


class UnknownCaseError(ValueError):
    """A case name that is not registered."""


def _load() -> dict:
    cases = {}
    for module_name in CASE_MODULES:
        try:
            module = importlib.import_module(f"{__name__}.{module_name}")
        except ModuleNotFoundError as error:
            if error.name == f"{__name__}.{module_name}":
                continue  # case not written yet
            raise
        cases[module.CASE.name] = module.CASE
    return cases


CASES = _load()


def get_case(name: str) -> Case:
    """The registered case ``name``; unknown names raise with a "did you mean"."""
    if name in CASES:
        return CASES[name]
    close = difflib.get_close_matches(name, list(CASES), n=2, cutoff=0.5)
    hint = f"; did you mean {' or '.join(repr(c) for c in close)}?" if close else ""
    raise UnknownCaseError(f"unknown case {name!r}{hint} (known: {', '.join(CASES)})")
