"""What a verification case is, and what running one returns.

A case module (one per physical problem, in this package) defines

* a frozen :class:`~verification.parameters.ParameterSet` subclass whose defaults are
  the documented case (with their sources in the field docs);
* ``run(params, models, progress) -> CaseResult``, which builds each model's own
  parameters from the case, runs it through its public API, and compares;
* ``CASE = Case(...)``, registered in :mod:`verification.cases`.

The command line and ``pytest verification/`` call the same ``CASE.run``, so what is
tested is exactly what users run. A case's ``ci_overrides`` are the ``--set`` items
that make it CI-sized; the tests apply them and assert every metric passes.
"""
from dataclasses import dataclass, field
from typing import Callable

from ..compare import Metric
from ..parameters import ParameterSet

__all__ = ["Case", "CaseResult", "Table", "MODEL_NAMES"]

MODEL_NAMES = ("analytic", "sw1d", "sph")
"""Model keys of ``--models``: exact solutions / data references, shallow water, SPH."""


@dataclass
class Table:
    """A long-format table (list of rows) with fixed column names."""

    columns: tuple
    rows: list = field(default_factory=list)

    def add(self, *row) -> None:
        if len(row) != len(self.columns):
            raise ValueError(f"row {row!r} does not match columns {self.columns!r}")
        self.rows.append(row)

    def extend(self, model: str, *columns_values) -> None:
        """Append rows ``(model, a[k], b[k], ...)`` for equal-length sequences a, b, ..."""
        for values in zip(*columns_values):
            self.add(model, *values)

    def select(self, **equal) -> list:
        """Rows whose named columns equal the given values."""
        index = {name: self.columns.index(name) for name in equal}
        return [row for row in self.rows
                if all(row[index[name]] == value for name, value in equal.items())]


def profiles_table() -> Table:
    return Table(("model", "t", "x", "h"))


def gauges_table() -> Table:
    return Table(("model", "gauge", "x", "t", "h"))


def front_table() -> Table:
    return Table(("model", "t", "x_front"))


def velocity_profile_table() -> Table:
    return Table(("model", "t", "y", "u"))


@dataclass
class CaseResult:
    """Everything a run produced: metrics, long-format tables, figures, notes, wall times.

    ``figures`` maps a file stem to a callable ``draw(path)`` writing a PNG, so a test
    can run a case without paying for matplotlib.
    """

    metrics: list = field(default_factory=list)
    tables: dict = field(default_factory=dict)      # csv stem -> Table
    figures: dict = field(default_factory=dict)     # png stem -> draw(path)
    notes: list = field(default_factory=list)
    wall_time_s: dict = field(default_factory=dict)  # model -> seconds
    derived: dict = field(default_factory=dict)     # derived quantities for case.json

    def table(self, name: str) -> Table:
        if name not in self.tables:
            self.tables[name] = {"profiles": profiles_table, "gauges": gauges_table,
                                 "front": front_table,
                                 "velocity_profile": velocity_profile_table}[name]()
        return self.tables[name]

    def add_metric(self, metric: Metric) -> None:
        self.metrics.append(metric)

    @property
    def passed(self) -> bool:
        return all(m.passed for m in self.metrics if m.asserted)

    def failures(self) -> list:
        return [m for m in self.metrics if m.asserted and not m.passed]


@dataclass(frozen=True)
class Case:
    """A registered verification case."""

    name: str
    title: str
    parameters: ParameterSet
    models: tuple
    run: Callable
    description: str = ""
    ci_overrides: tuple = ()
    full_overrides: tuple = ()
    default_models: tuple = ()
    """Models run when none are named (``run``, ``report``, CI); empty: all ``models``.
    A model left out here can still be asked for with ``--models``."""
    full_models: tuple = ()
    """Models ``report --full`` runs; empty: ``models_by_default``."""

    @property
    def models_by_default(self) -> tuple:
        return tuple(self.default_models) or tuple(self.models)

    @property
    def models_in_full(self) -> tuple:
        return tuple(self.full_models) or self.models_by_default

    def __post_init__(self):
        unknown = set(self.models) - set(MODEL_NAMES)
        if unknown:
            raise ValueError(f"case {self.name}: unknown models {sorted(unknown)}")
        if not set(self.default_models) <= set(self.models):
            raise ValueError(f"case {self.name}: default_models must be among its models")
        if not set(self.full_models) <= set(self.models):
            raise ValueError(f"case {self.name}: full_models must be among its models")
