"""What a verification case is: ``simulate`` writes the tables, ``score`` judges them.

A case module (one per physical problem, in this package) defines

* a frozen :class:`~verification.parameters.ParameterSet` subclass whose defaults are
  the documented case (with their sources in the field docs);
* ``simulate(params, models, progress) -> CaseResult``: builds each model's own
  parameters from the case, runs it through its public API and fills the long-format
  tables (the CSVs of the run folder, :data:`TABLES`), the run's diagnostics and the
  figures that need the models' in-memory state (SPH particles);
* ``score(params, result) -> CaseResult``: the case's metrics, computed from the tables
  alone (exact solutions and data are recomputed from the parameters), plus the figures
  drawn from the tables;
* ``spec(params) -> str``: what an outside code must simulate and write to be scored
  (``python -m verification spec CASE``);
* ``CASE = Case(...)``, registered in :mod:`verification.cases`.

``Case.run`` is ``simulate`` followed by ``score``. ``python -m verification score CASE DIR``
calls the same ``score`` on tables read from CSV files written by any code, so a metric has
one definition for our runs and for everyone else's. Every quantity a metric needs is in a
table: what used to live only in memory (a model's own volume balance, its largest particle
speed) is in ``diagnostics.csv`` (``model,quantity,value``).

The command line and ``pytest verification/`` call the same ``CASE.run``, so what is
tested is exactly what users run. A case's ``ci_overrides`` are the ``--set`` items
that make it CI-sized; the tests apply them and assert every metric passes.
"""
import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..compare import Metric, observed_order, richardson_limit
from ..parameters import ParameterSet

__all__ = ["Case", "CaseResult", "Table", "TableSpec", "TABLES", "MODEL_NAMES", "OUR_LABELS",
           "REFERENCE_LABELS", "ScoreInputError", "profiles_table", "gauges_table", "front_table",
           "velocity_profile_table", "new_table"]

MODEL_NAMES = ("analytic", "sw1d", "sph")
"""Model keys of ``--models``: exact solutions / data references, shallow water, SPH."""

OUR_LABELS = {
    "analytic": "analytic", "analytic-regularised": "analytic", "fipy": "analytic", "data": "analytic",
    "similarity": "analytic", "openfoam-ref": "analytic", "openfoam-ref-coarse": "analytic",
    "sw1d": "sw1d", "sw1d-exact": "sw1d", "sw1d-coussot": "sw1d",
    "sph": "sph", "sph-eq12": "sph", "sph-eq14": "sph",
}
"""The ``model`` column values our models write -> their ``--models`` key (the stored interFoam
references, :mod:`verification.cases.reference2d`, count as references). Any other name
in a results folder is an outside code's."""

REFERENCE_LABELS = tuple(label for label, key in OUR_LABELS.items() if key == "analytic")
"""Rows of exact solutions and data: ``score`` recomputes them, never reads them."""


class ScoreInputError(ValueError):
    """Results that cannot be scored (a missing file or column, a NaN, a wrong unit, a
    time outside the case window): one line for the user, exit status 2."""


@dataclass(frozen=True)
class TableSpec:
    """A long-format table: its CSV stem, columns, their units and kinds, and meaning.

    ``kinds`` drive the checks of ``score``: ``model`` (a name), ``index`` (an integer),
    ``name`` (a text key), ``time`` [s], ``position`` (along the flow, the case's length
    scale), ``depth`` (a thickness, the case's depth scale), ``height`` (across the flow),
    ``speed`` [m/s], ``discharge`` [m^2/s], ``value`` (a number in the unit its row states).
    """

    stem: str
    columns: tuple
    units: tuple
    kinds: tuple
    what: str

    def column_doc(self) -> str:
        return ",".join(self.columns)


TABLES = {spec.stem: spec for spec in (
    TableSpec("profiles", ("model", "t", "x", "h"), ("-", "s", "m", "m"),
              ("model", "time", "position", "depth"),
              "depth profiles h(x) at output times; h the bed-normal depth (a particle code: the "
              "thickness of its particle layer)"),
    TableSpec("coarse_profiles", ("model", "t", "x", "h"), ("-", "s", "m", "m"),
              ("model", "time", "position", "depth"),
              "the same model at twice the cell size, for an observed order of convergence"),
    TableSpec("gauges", ("model", "gauge", "x", "t", "h"), ("-", "-", "m", "s", "m"),
              ("model", "index", "position", "time", "depth"),
              "depth time series at the stations (gauge = station index from 0, x its position)"),
    TableSpec("volume_gauges", ("model", "gauge", "x", "t", "h"), ("-", "-", "m", "s", "m"),
              ("model", "index", "position", "time", "depth"),
              "volume per bed length at the stations (a particle code: the particles' volume in a "
              "4 dp window / 4 dp)"),
    TableSpec("front", ("model", "t", "x_front"), ("-", "s", "m"), ("model", "time", "position"),
              "front position against time (the definition is the case's: see spec)"),
    TableSpec("volume_front", ("model", "t", "x_front"), ("-", "s", "m"), ("model", "time", "position"),
              "volume front x_q(t): the x beyond which a fraction q of the volume lies"),
    TableSpec("velocity_profile", ("model", "t", "y", "u"), ("-", "s", "m", "m/s"),
              ("model", "time", "height", "speed"),
              "velocity profiles u(y) across the flow at output times"),
    TableSpec("discharge", ("model", "t", "x", "q"), ("-", "s", "m", "m2/s"),
              ("model", "time", "position", "discharge"),
              "discharge per unit width q at a station"),
    TableSpec("diagnostics", ("model", "quantity", "value"), ("-", "-", "(the quantity's)"),
              ("model", "name", "value"),
              "scalars a model reports about its own run (named in the case's spec, units in the name)"),
)}
"""Every table a case may write or read (``spec`` and the user guide document them)."""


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

    def models(self) -> list:
        """The model names of the rows, in order of first appearance."""
        return list(dict.fromkeys(row[0] for row in self.rows))


def new_table(stem: str) -> Table:
    """An empty table of one of :data:`TABLES`."""
    return Table(TABLES[stem].columns)


def profiles_table() -> Table:
    return new_table("profiles")


def gauges_table() -> Table:
    return new_table("gauges")


def front_table() -> Table:
    return new_table("front")


def velocity_profile_table() -> Table:
    return new_table("velocity_profile")


def _time_tolerance(t: float) -> float:
    """Two output times closer than this are the same time (outside codes round them)."""
    return 1e-6 * max(1.0, abs(t))


@dataclass
class CaseResult:
    """Everything a run produced: metrics, long-format tables, figures, notes, wall times.

    ``figures`` maps a file stem to a callable ``draw(path)`` writing a PNG, so a test
    can run a case without paying for matplotlib. ``roles`` maps each model label of the
    tables that ``score`` judges (ours and outside codes') to the role it is scored in,
    "sw1d" (depth-averaged) or "sph" (a 2D resolved flow); ``models`` names the model keys
    whose tables are present (``"analytic"``: the exact solutions and data). ``metric_models``
    names the model label each metric judges; ``unscored`` lists (label, metric, why) for
    the metrics an outside code's files did not allow.
    """

    metrics: list = field(default_factory=list)
    tables: dict = field(default_factory=dict)      # csv stem -> Table
    figures: dict = field(default_factory=dict)     # png stem -> draw(path)
    notes: list = field(default_factory=list)
    wall_time_s: dict = field(default_factory=dict)  # model -> seconds
    derived: dict = field(default_factory=dict)     # derived quantities for case.json
    roles: dict = field(default_factory=dict)       # model label -> "sw1d" | "sph"
    models: list = field(default_factory=list)      # model keys simulated (analytic, sw1d, sph)
    metric_models: dict = field(default_factory=dict)  # metric name -> model label
    unscored: list = field(default_factory=list)    # (label, metric, reason)

    def table(self, name: str) -> Table:
        if name not in self.tables:
            self.tables[name] = new_table(name)
        return self.tables[name]

    def add_metric(self, metric: Metric, model: str | None = None) -> None:
        self.metrics.append(metric)
        if model is not None:
            self.metric_models[metric.name] = model

    def missing(self, model: str, metric: str, reason: str, optional: bool = False,
                asserted: bool = True) -> None:
        """A metric that cannot be computed for ``model`` from its tables (a missing table or
        row, a dry gauge, a front that never formed): a failure, value NaN, with ``reason``.

        ``optional``: the case's spec lets an outside code leave this input out (a quantity
        only some codes have); for such a code the metric is listed as not scored instead.
        Our own models always write every input, so for them it fails all the same.
        ``asserted=False``: an informational metric, shown as not computed."""
        if optional and model not in OUR_LABELS:
            self.unscored.append((model, metric, reason))
            return
        self.add_metric(Metric(metric, math.nan, math.nan, "-", f"not computed: {reason}",
                               "an asserted metric whose inputs are missing fails; it is never skipped",
                               asserted=asserted), model=model)

    def not_applicable(self, model: str, metric: str, reason: str) -> None:
        """A metric the case declares undefined at these parameters (not a missing input):
        listed with its reason, for every model alike."""
        self.unscored.append((model, metric, f"not applicable here: {reason}"))

    def labels(self, role: str) -> list:
        """The model labels scored in ``role``, in the order they were added."""
        return [label for label, r in self.roles.items() if r == role]

    def add_model(self, key: str, label: str | None = None, role: str | None = None) -> None:
        """Record that model ``key`` ran (and its ``label`` is scored as ``role``)."""
        if key not in self.models:
            self.models.append(key)
        if label is not None:
            self.roles[label] = role or key

    # ---- reading the tables back (the only way ``score`` sees a model)
    def has(self, stem: str, model: str) -> bool:
        return stem in self.tables and any(row[0] == model for row in self.tables[stem].rows)

    def rows(self, stem: str, **equal) -> list:
        return self.tables[stem].select(**equal) if stem in self.tables else []

    def series(self, stem: str, model: str, *columns, **equal):
        """Arrays of the named columns over the rows of ``model`` (file order)."""
        table = self.tables.get(stem)
        if table is None:
            return tuple(np.array([], float) for _ in columns)
        rows = table.select(model=model, **equal)
        index = [table.columns.index(c) for c in columns]
        return tuple(np.array([row[k] for row in rows], dtype=float) for k in index)

    def times(self, stem: str, model: str) -> list:
        """The distinct output times of ``model`` in a table with a ``t`` column, file order."""
        table = self.tables.get(stem)
        if table is None:
            return []
        k = table.columns.index("t")
        return list(dict.fromkeys(row[k] for row in table.rows if row[0] == model))

    def matching_time(self, stem: str, model: str, t: float):
        """The output time of ``model`` in ``stem`` equal to ``t`` (to rounding), or None."""
        candidates = [s for s in self.times(stem, model) if abs(s - t) <= _time_tolerance(t)]
        return min(candidates, key=lambda s: abs(s - t)) if candidates else None

    def curve_at(self, stem: str, model: str, t: float, what: str = "profile"):
        """(a, b) of ``model``'s curve at output time ``t`` (the table's last two columns,
        sorted by a: h(x) or u(y)); raises :class:`ScoreInputError` when the files have no
        curve at that time."""
        match = self.matching_time(stem, model, t)
        if match is None:
            have = ", ".join(f"{s:g}" for s in self.times(stem, model)) or "none"
            raise ScoreInputError(f"{stem}.csv: model {model!r} has no {what} at t = {t:g} s "
                                  f"(the case needs it; its times: {have})")
        table = self.tables[stem]
        k = table.columns.index("t")
        rows = [row for row in table.rows if row[0] == model and row[k] == match]
        a = np.array([row[-2] for row in rows], dtype=float)
        b = np.array([row[-1] for row in rows], dtype=float)
        order = np.argsort(a, kind="stable")
        return a[order], b[order]

    def diagnostic(self, model: str, quantity: str):
        """A value of ``diagnostics.csv`` (None when the model did not report it)."""
        for row in self.rows("diagnostics", model=model, quantity=quantity):
            return float(row[2])
        return None

    def add_diagnostic(self, model: str, quantity: str, value) -> None:
        self.table("diagnostics").add(model, quantity, float(value))

    @property
    def passed(self) -> bool:
        return all(m.passed for m in self.metrics if m.asserted)

    def failures(self) -> list:
        return [m for m in self.metrics if m.asserted and not m.passed]


def _no_spec(params) -> str:
    return ""


def _no_scales(params) -> dict:
    return {}


@dataclass(frozen=True)
class ConvergenceCheck:
    """The second assertion of a case's SPH error: how it falls with resolution.

    CI runs the case at its ``ci_overrides`` and again with each entry of ``coarse`` on top
    (tuples of ``--set`` items, coarsest first, each a spacing ``refinement`` times coarser
    than the next; the CI run is the finest). For each named error metric e:

    * one coarse level: the observed order p = log(e_coarse / e_ci) / log(refinement), for
      an error that tends to 0 (a reference of the same physics);
    * two coarse levels: Richardson's reading of e(dp) = e_inf + C dp^p, for an error that
      tends to a model difference e_inf (a reference of other physics: shallow water against
      a 2D flow). With e_0, e_1, e_2 coarsest to finest, p = log((e_0 - e_1) / (e_1 - e_2)) /
      log(refinement) and e_inf = e_2 - (e_1 - e_2) / (refinement^p - 1); both differences
      must be positive (the error falls monotonically).

    p must be >= ``min_order``, and e_inf <= ``max_limit``. ``models``: those of every level's
    run, the CI one included (default: the case's default models, so that CI's own run of the
    case is the finest level). A tolerance at one resolution
    alone passes a discretisation that has stopped converging; this does not.
    ``justification``: the measured table it is set from (``benchmarks/sph_convergence.py``).
    """

    coarse: tuple
    refinement: float
    metrics: tuple
    min_order: float
    justification: str
    max_limit: float = float("inf")
    models: tuple = ()

    def __post_init__(self):
        if not self.refinement > 1.0:
            raise ValueError(f"refinement = {self.refinement} must be > 1 (the coarse runs are coarser)")
        if not self.metrics:
            raise ValueError("a convergence check needs at least one metric")
        if len(self.coarse) not in (1, 2) or not all(isinstance(level, tuple) for level in self.coarse):
            raise ValueError("coarse must hold one or two tuples of overrides, coarsest first")

    def assess(self, values):
        """(order, extrapolated limit or None, problem or None) of one metric's values, coarsest
        first and the CI run last."""
        if len(values) != len(self.coarse) + 1 or not all(math.isfinite(v) for v in values):
            return math.nan, None, f"values {values} are not one finite value per level"
        if len(values) == 2:
            if not (values[0] > 0 and values[1] > 0):
                return math.nan, None, f"values {values} must be positive"
            return observed_order([self.refinement, 1.0], values), None, None
        try:
            order, limit = richardson_limit(values, self.refinement)
        except ValueError as error:
            return math.nan, None, str(error)
        return order, limit, None


@dataclass(frozen=True)
class Case:
    """A registered verification case.

    ``roles``: how an outside code can be scored on this case ("sph": like our 2D SPH model,
    "sw1d": like our shallow-water model); ``references``: for each role, the model keys
    of ours whose runs its metrics compare with (run on demand by ``score``, or read with
    ``--reference DIR``); the exact solutions and data ("analytic") are always recomputed.
    ``tables``: the CSV stems the case writes and reads. ``scales(params)``: magnitudes the
    unit checks of ``score`` compare with (``length``, ``depth``, ``height``, ``speed``,
    ``t_max``).
    """

    name: str
    title: str
    parameters: ParameterSet
    models: tuple
    simulate: Callable
    score: Callable
    description: str = ""
    ci_overrides: tuple = ()
    full_overrides: tuple = ()
    default_models: tuple = ()
    """Models run when none are named (``run``, ``report``, CI); empty: all ``models``.
    A model left out here can still be asked for with ``--models``."""
    full_models: tuple = ()
    """Models ``report --full`` runs; empty: ``models_by_default``."""
    tables: tuple = ("profiles", "front")
    roles: tuple = ("sph",)
    references: dict = field(default_factory=dict)
    spec: Callable = _no_spec
    scales: Callable = _no_scales
    convergence: tuple = ()
    """:class:`ConvergenceCheck` entries that CI asserts beside the tolerances."""

    def run(self, params, models, progress=False) -> CaseResult:
        """Simulate the models, then score their tables (the figures of the models'
        in-memory state come after those drawn from the tables)."""
        result = self.simulate(params, models, progress=progress)
        state_figures, result.figures = result.figures, {}
        self.score(params, result)
        result.figures.update(state_figures)
        return result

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
        unknown_tables = set(self.tables) - set(TABLES)
        if unknown_tables:
            raise ValueError(f"case {self.name}: unknown tables {sorted(unknown_tables)}")
        if not set(self.roles) <= {"sw1d", "sph"} or not set(self.roles) <= set(self.models):
            raise ValueError(f"case {self.name}: roles must be among sw1d, sph and its models")

