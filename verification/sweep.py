"""Parametric sweeps and uncertainty bands: many ordinary case runs as tasks on Dask.

::

    python -m verification sweep SPEC.toml|NAME [--workers N | --scheduler ADDRESS]
                                 [--out DIR] [--retry-failed] [--dry-run] [--quiet]

A sweep is a base case plus parameters to vary. Its spec is a TOML file::

    name = "laigle-a-sw1d-rheology"   # optional; default: the file's stem
    description = "..."               # optional
    case = "laigle-a"                 # a case name, or a case file (path relative to the spec)
    models = ["sw1d"]                 # optional; default: the case file's, else the case's

    [set]                             # fixed for every member (dotted --set names)
    t_end = 3.0
    "rheology.B" = 10.0               # or: rheology = { B = 10.0 }

    [grid]                            # every combination of the listed values
    "rheology.tau_c" = [10.0, 19.0, 30.0]
    "rheology.K" = [2.0, 3.5]

    [samples]                         # one member per CSV row (combined with the grid)
    file = "package:birnbaum2021_dambreak_MVI4776/enkf_posterior_samples_MVI4776.csv"
    columns = { K_Pa_sn = "rheology.K", tauy_Pa = "rheology.tau_c", n = "rheology.n" }
    ignore = ["theta_deg"]            # CSV columns that are not parameters
    subsample = 20                    # optional: that many rows, drawn without replacement
    seed = 0                          #   with numpy's default_rng(seed), kept in file order

    [[group]]                         # optional: member groups, each with its own models,
    name = "sph"                      # fixed values, grid and subsample (the top-level
    models = ["sph"]                  # ones apply to every group)
    subsample = 20
    set = { sph_t_end = 10.0 }
    grid = { dp = [0.002, 0.003] }

    [[plot]]                          # figures drawn from the results (verification.sweep_plots)
    kind = "metric"                   # a column of sweep.csv against a swept parameter
    x = "rheology.tau_c"
    y = ["front_t_end:sw1d-exact"]
    by = "rheology.K"                 # optional: one line per value of another parameter
    group = "..."                     # optional: only this group's members

    [[plot]]
    kind = "band"                     # median and 5-95 % of a member time series
    table = "front"                   # member CSV (model, t, value)
    models = ["sw1d", "sph"]          # optional; default: every model but the reference
    reference = "data"                # optional: a model of the table drawn as measured

``file`` is either ``package:DATASET/FILE`` (a file of the reference data shipped with the
package, :mod:`muddy_data`: read through :mod:`importlib.resources` and checked against its
SHA-256, or from ``$MUDDY_SHARED_DIR`` when set) or a path relative to the spec file. The CSV may start with ``#`` comment lines, then a header; every column
is a dotted parameter name, a key of ``columns`` (renamed to its parameter) or listed in
``ignore``.

Validation, before anything runs (exit status 2, one line with a "did you mean"): TOML
syntax, unknown keys and sections, unknown parameters, empty grids, values of the wrong
type, unreadable or malformed CSV files, bad plots. A value of the right type but out of
range (or breaking a case's cross-field check) makes that *member* invalid: it is
reported in its row of ``sweep.csv`` (status ``invalid``, the message in ``error``) and
the others run.

Members. A member is (case, models, resolved parameters); its key is the first 16 hex
digits of the SHA-256 of their canonical JSON. Each member is one ordinary run
(:func:`verification.__main__.run_case`, no figures unless ``figures = true``) in a
temporary folder of the process that runs it; the process returns the files and a
summary row, and the sweep (the only writer of ``OUT``) stores them as
``OUT/members/KEY/`` by writing ``OUT/members/.KEY.partial/`` and renaming it, so a
member folder is either complete (with its ``row.json``) or absent. A restarted sweep
skips every member that has a folder; a member whose run raised is stored with status
``failed`` and its error (``--retry-failed`` runs it again); a member whose worker
process died is reported failed but not stored, so a restart runs it again.

Execution: ``--workers 0`` runs the members in this process in member order; otherwise
on Dask (``dask.distributed``): an in-process ``LocalCluster`` with ``--workers`` worker
processes (default: the CPUs of this machine) of one thread each, or the scheduler at
``--scheduler ADDRESS`` (its workers need this package installed; they need no shared
file system, as results come back to the client). Ctrl-C (or SIGTERM) cancels the
futures, closes the client and the local cluster (its worker processes end), removes
partial member folders and writes the table of what finished (exit status 130).

Output ``OUT`` (default ``verification-output/sweep-NAME``)::

    spec.toml        copy of the spec
    sweep.csv        one row per member, in member order (see :data:`FIXED_COLUMNS`):
                     member, key, group, sample, the swept parameters (each member's
                     resolved value, also where its group leaves one at the default),
                     status, passed, failed_metrics, error, metric:NAME (each metric's value), derived:NAME
                     (the case's scalar derived quantities), the summary quantities of
                     :func:`summary_quantities` and, last, wall_s (the member's wall time)
    members/KEY/     the member's run folder (case.json, metrics.json, CSVs, row.json)
    *.png, *.json    the figures of the [[plot]] entries (band figures with a JSON summary)
"""
from __future__ import annotations

import copy
import csv
import hashlib
import io
import itertools
import json
import math
import os
import shutil
import sys
import tempfile
import time
import tomllib
import typing
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from .casefile import _did_you_mean, _flatten_section, _set_nested, is_case_file, load_case_file
from .cases import CASES, get_case
from .overrides import _suggest
from .parameters import ParameterSet, flatten, from_nested_dict, parameter_fields, to_nested_dict

__all__ = ["SweepSpecError", "SweepSpec", "Member", "load_sweep_spec", "parse_sweep_text",
           "shipped_sweeps", "run_sweep", "execute_member", "summary_quantities", "read_table",
           "member_key", "FIXED_COLUMNS", "PACKAGE_SCHEME"]

PACKAGE_SCHEME = "package:"
"""Prefix of a packaged reference data file: ``package:DATASET/FILE`` is the file FILE of the
data set DATASET of :mod:`muddy_data` (read with its checksum check)."""

MAX_MEMBERS = 100_000
"""Largest sweep accepted (a typo in a grid should not build billions of members)."""

FIXED_COLUMNS = ("member", "key", "group", "sample")
STATUS_COLUMNS = ("status", "passed", "failed_metrics", "error")
WALL_COLUMN = "wall_s"
SUMMARY_PREFIXES = ("metric:", "derived:", "front_t_end:", "volume_front_t_end:", "arrival:",
                    "peak_h:", "h_t_end:", "h_max_t_end:")

_TOP_KEYS = ("name", "description", "case", "models", "figures", "set", "grid", "samples",
             "group", "plot")
_SAMPLE_KEYS = ("file", "columns", "ignore", "subsample", "seed")
_GROUP_KEYS = ("name", "models", "set", "grid", "subsample", "seed")
_PLOT_KEYS = {"metric": ("kind", "name", "x", "y", "by", "group", "log_x", "log_y", "title"),
              "band": ("kind", "name", "table", "value", "models", "reference", "group",
                       "quantiles", "title", "t_min")}


class SweepSpecError(ValueError):
    """A sweep spec that cannot be run; one line naming the file and what is wrong."""


# ----------------------------------------------------------------------------- spec
@dataclass(frozen=True)
class Member:
    """One run of the sweep: its place in the table and its resolved parameters."""

    index: int
    group: str
    sample: int | None                 # data row of the samples CSV (0-based), or None
    values: dict                       # swept dotted name -> value as given
    models: tuple
    parameters: ParameterSet | None    # None when invalid
    error: str = ""                    # why it is invalid
    key: str = ""


@dataclass(frozen=True)
class Plot:
    kind: str
    name: str
    options: dict


@dataclass(frozen=True)
class SweepSpec:
    name: str
    description: str
    case_name: str
    models: tuple
    members: tuple
    swept: tuple                       # the swept dotted names, in column order
    plots: tuple = ()
    figures: bool = False
    text: str = ""
    where: str = "sweep spec"

    @property
    def valid_members(self) -> list:
        return [m for m in self.members if m.parameters is not None]


def member_key(case_name: str, models, flat_parameters: dict) -> str:
    """Short hash of the canonical JSON of (case, models, resolved parameters)."""
    text = json.dumps({"case": case_name, "models": list(models), "parameters": flat_parameters},
                      sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def shipped_sweeps() -> dict:
    """Name -> resource of the sweep specs shipped in ``verification/sweeps/``."""
    folder = resources.files("verification").joinpath("sweeps")
    return {item.name[:-5]: item for item in sorted(folder.iterdir(), key=lambda i: i.name)
            if item.name.endswith(".toml")}


def load_sweep_spec(argument) -> SweepSpec:
    """A spec file (path) or the name of a shipped sweep; :class:`SweepSpecError` if bad."""
    text_arg = str(argument)
    path = Path(text_arg)
    if path.is_file() or text_arg.endswith(".toml") or "/" in text_arg:
        try:
            text = path.read_text(encoding="utf-8")
        except FileNotFoundError:
            raise SweepSpecError(f"sweep spec {text_arg!r} does not exist") from None
        except (OSError, UnicodeDecodeError) as error:
            raise SweepSpecError(f"sweep spec {text_arg!r} cannot be read: {error}") from None
        return parse_sweep_text(text, where=text_arg, base_dir=path.resolve().parent,
                                default_name=path.stem)
    shipped = shipped_sweeps()
    if text_arg not in shipped:
        raise SweepSpecError(f"no sweep spec file or shipped sweep {text_arg!r}"
                             f"{_did_you_mean(text_arg, shipped)} (shipped: {', '.join(shipped)})")
    resource = shipped[text_arg]
    return parse_sweep_text(resource.read_text(encoding="utf-8"), where=f"sweeps/{resource.name}",
                            base_dir=resource.parent if hasattr(resource, "parent") else None,
                            default_name=text_arg)


def _fail(where, message):
    raise SweepSpecError(f"{where}: {message}")


def _check_keys(where, table, allowed, what):
    if not isinstance(table, dict):
        _fail(where, f"{what} must be a table, got {table!r}")
    for key in table:
        if key not in allowed:
            _fail(where, f"unknown key {key!r} in {what}{_did_you_mean(key, allowed)} "
                         f"(allowed: {', '.join(allowed)})")


def _models(where, case, models, what="models"):
    if not isinstance(models, list) or not models or not all(isinstance(m, str) for m in models):
        _fail(where, f"{what} must be a non-empty list of model names from {list(case.models)}, "
                     f"got {models!r}")
    wrong = [m for m in models if m not in case.models]
    if wrong:
        _fail(where, f"case {case.name} has no model {wrong[0]!r}{_did_you_mean(wrong[0], case.models)} "
                     f"(models: {', '.join(case.models)})")
    return tuple(dict.fromkeys(models))


def _parameter_kind(where, fields, key, what):
    if not isinstance(key, str) or key not in fields:
        _fail(where, f"unknown parameter {key!r} in {what}{_suggest(str(key), fields)} "
                     f"(see `python -m verification show CASE`)")
    return fields[key][0]


def _type_problem(kind, value) -> str:
    """'' when ``value`` has the type of a field of type ``kind`` (range not checked)."""
    if kind in (float, int):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return f"must be a number, got {value!r}"
        if kind is int and math.isfinite(value) and not float(value).is_integer():
            return f"must be an integer, got {value!r}"
        return ""
    if kind is bool:
        return "" if isinstance(value, bool) else f"must be true or false, got {value!r}"
    if kind is str:
        return "" if isinstance(value, str) else f"must be a string, got {value!r}"
    if typing.get_origin(kind) is tuple:
        if not isinstance(value, list) or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                                  for v in value):
            return f"must be a list of numbers, got {value!r}"
        return ""
    return f"cannot be swept (type {kind!r})"


def _check_type(where, kind, key, value, what):
    problem = _type_problem(kind, value)
    if problem:
        _fail(where, f"{what} {key} {problem}")
    return value


def _fixed_values(where, fields, table, what) -> dict:
    if not isinstance(table, dict):
        _fail(where, f"{what} must be a table of parameter = value, got {table!r}")
    out = {}
    for key, value in _flatten_section(table).items():
        kind = _parameter_kind(where, fields, key, what)
        out[key] = _check_type(where, kind, key, value, what)
    return out


def _grid(where, fields, table, what) -> dict:
    if not isinstance(table, dict):
        _fail(where, f"{what} must be a table of parameter = [values], got {table!r}")
    out = {}
    for key, values in _flatten_section(table).items():
        kind = _parameter_kind(where, fields, key, what)
        if not isinstance(values, list):
            _fail(where, f"{what} {key} must be a list of values, got {values!r}")
        if not values:
            _fail(where, f"{what} {key} is an empty list: a grid needs at least one value")
        for value in values:
            _check_type(where, kind, key, value, what)
        out[key] = list(values)
    return out


def _subsample(where, table, what):
    subsample, seed = table.get("subsample"), table.get("seed", 0)
    if subsample is not None and (isinstance(subsample, bool) or not isinstance(subsample, int)
                                  or subsample < 1):
        _fail(where, f"{what} subsample must be a positive integer, got {subsample!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        _fail(where, f"{what} seed must be a non-negative integer, got {seed!r}")
    return subsample, seed


def _read_resource(where, name, base_dir) -> tuple[str, str]:
    """(text, shown name) of a file named in the spec (package: scheme or relative path)."""
    if not isinstance(name, str) or not name.strip():
        _fail(where, f"[samples] file must be a file name, got {name!r}")
    if "\0" in name:
        _fail(where, f"[samples] file {name!r}: not a file name")
    if name.startswith(PACKAGE_SCHEME):
        from muddy_data import DataFileError, manifest, read_text

        relative = name[len(PACKAGE_SCHEME):]
        dataset, _, file_name = relative.partition("/")
        if relative not in manifest():
            _fail(where, f"[samples] file {name!r}: no such file in the packaged reference data "
                         f"(muddy_data){_did_you_mean(relative, manifest())}")
        try:
            return read_text(dataset, file_name), name
        except (DataFileError, UnicodeDecodeError) as error:
            _fail(where, f"[samples] file {name!r}: {' '.join(str(error).split())}")
    path = Path(name)
    if base_dir is None and not path.is_absolute():
        _fail(where, f"[samples] file {name!r}: a relative path needs a spec file")
    target = path if path.is_absolute() else base_dir.joinpath(name)
    try:
        if not target.is_file():
            raise FileNotFoundError
        return target.read_text(encoding="utf-8"), name
    except FileNotFoundError:
        _fail(where, f"[samples] file {name!r} does not exist")
    except (OSError, UnicodeDecodeError, ValueError) as error:
        _fail(where, f"[samples] file {name!r} cannot be read: {error}")


def _parse_cell(kind, text):
    if kind in (float, int):
        value = float(text)
        if kind is int:
            if not (math.isfinite(value) and value.is_integer()):
                raise ValueError("not an integer")
            return int(value)
        return value
    if kind is bool:
        lowered = text.strip().lower()
        if lowered in ("true", "false"):
            return lowered == "true"
        raise ValueError("not true or false")
    if kind is str:
        return text
    raise ValueError("a list parameter cannot come from a CSV cell")


def _samples(where, fields, table, base_dir):
    """(list of (row index, {dotted name: value}), subsample, seed) of the [samples] table."""
    _check_keys(where, table, _SAMPLE_KEYS, "[samples]")
    if "file" not in table:
        _fail(where, "[samples] needs file = \"package:PATH\" or a path relative to the spec")
    columns = table.get("columns", {})
    if not isinstance(columns, dict) or not all(isinstance(v, str) for v in columns.values()):
        _fail(where, f"[samples] columns must be a table CSV_COLUMN = \"dotted.parameter\", got {columns!r}")
    for column, key in columns.items():
        _parameter_kind(where, fields, key, f"[samples] columns.{column}")
    ignore = table.get("ignore", [])
    if not isinstance(ignore, list) or not all(isinstance(v, str) for v in ignore):
        _fail(where, f"[samples] ignore must be a list of CSV column names, got {ignore!r}")
    subsample, seed = _subsample(where, table, "[samples]")
    text, shown = _read_resource(where, table["file"], base_dir)
    lines = [(number, line) for number, line in enumerate(text.splitlines(), start=1)
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        _fail(where, f"{shown}: no header line (only comments or empty)")
    try:
        records = list(csv.reader([line for _, line in lines], strict=True))
    except csv.Error as error:
        _fail(where, f"{shown}: not a valid CSV file: {error}")
    header = [name.strip() for name in records[0]]
    where_csv = f"{where}: {shown}"
    if len(set(header)) != len(header) or any(not name for name in header):
        _fail(where_csv, f"line {lines[0][0]}: the header {header!r} has an empty or repeated column")
    for column in columns:
        if column not in header:
            _fail(where_csv, f"[samples] columns names {column!r}, not a column of the file"
                             f"{_did_you_mean(column, header)} (columns: {', '.join(header)})")
    mapping = {}
    for column in header:
        if column in ignore:
            continue
        key = columns.get(column, column)
        if key not in fields:
            _fail(where_csv, f"column {column!r} is not a parameter of the case"
                             f"{_suggest(column, fields)}; map it with [samples] columns or list "
                             "it in ignore")
        if key in mapping.values():
            _fail(where_csv, f"two columns set the parameter {key!r}")
        mapping[column] = key
    if not mapping:
        _fail(where_csv, "no column sets a parameter (all ignored)")
    rows = []
    for (number, _), record in zip(lines[1:], records[1:]):
        if len(record) != len(header):
            _fail(where_csv, f"line {number}: {len(record)} fields, the header has {len(header)}")
        values = {}
        for column, cell in zip(header, record):
            if column not in mapping:
                continue
            key = mapping[column]
            try:
                values[key] = _parse_cell(fields[key][0], cell.strip())
            except (ValueError, OverflowError) as error:
                _fail(where_csv, f"line {number}, column {column!r}: {cell!r} is not a valid value "
                                 f"of {key} ({error})")
        rows.append((len(rows), values))
    if not rows:
        _fail(where_csv, "no data rows after the header")
    if subsample is not None and subsample > len(rows):
        _fail(where, f"[samples] subsample = {subsample} but the file has only {len(rows)} rows")
    return rows, subsample, seed


def _pick(rows, subsample, seed):
    if subsample is None or subsample >= len(rows):
        return list(rows)
    import numpy as np

    chosen = sorted(np.random.default_rng(seed).choice(len(rows), size=subsample, replace=False).tolist())
    return [rows[i] for i in chosen]


def _combinations(grid: dict) -> list:
    keys = list(grid)
    return [dict(zip(keys, combo)) for combo in itertools.product(*(grid[k] for k in keys))] or [{}]


def _resolve(case, base_nested: dict, values: dict):
    """(parameters, '') or (None, error) of the base with ``values`` set."""
    nested = copy.deepcopy(base_nested)
    for key, value in values.items():
        _set_nested(nested, key, value)
    try:
        return from_nested_dict(type(case.parameters), nested), ""
    except ValueError as error:
        return None, " ".join(str(error).split())


def _plots(where, table_list, swept, groups) -> tuple:
    if not isinstance(table_list, list):
        _fail(where, f"[[plot]] must be an array of tables, got {table_list!r}")
    plots, names = [], set()
    for k, table in enumerate(table_list):
        what = f"[[plot]] #{k + 1}"
        if not isinstance(table, dict):
            _fail(where, f"{what} must be a table, got {table!r}")
        kind = table.get("kind")
        if kind not in _PLOT_KEYS:
            _fail(where, f"{what}: kind must be one of {', '.join(repr(k) for k in _PLOT_KEYS)}, "
                         f"got {kind!r}{_did_you_mean(str(kind), _PLOT_KEYS)}")
        _check_keys(where, table, _PLOT_KEYS[kind], what)
        for text_key in ("name", "title", "group", "table", "value", "reference"):
            if text_key in table and not isinstance(table[text_key], str):
                _fail(where, f"{what}: {text_key} must be a string, got {table[text_key]!r}")
        if "group" in table and table["group"] not in groups:
            _fail(where, f"{what}: unknown group {table['group']!r}{_did_you_mean(table['group'], groups)}")
        options = dict(table)
        if kind == "metric":
            x = table.get("x")
            if x not in swept:
                _fail(where, f"{what}: x must be a swept parameter ({', '.join(swept) or 'none'}), "
                             f"got {x!r}{_did_you_mean(str(x), swept)}")
            by = table.get("by")
            if by is not None and (by not in swept or by == x):
                _fail(where, f"{what}: by must be another swept parameter, got {by!r}"
                             f"{_did_you_mean(str(by), swept)}")
            ys = table.get("y")
            ys = [ys] if isinstance(ys, str) else ys
            if not isinstance(ys, list) or not ys or not all(isinstance(y, str) for y in ys):
                _fail(where, f"{what}: y must be a column name or a non-empty list of them, got {ys!r}")
            for y in ys:
                if not y.startswith(SUMMARY_PREFIXES):
                    _fail(where, f"{what}: y {y!r} is not a result column (they start with "
                                 f"{', '.join(SUMMARY_PREFIXES)})")
            for flag in ("log_x", "log_y"):
                if flag in table and not isinstance(table[flag], bool):
                    _fail(where, f"{what}: {flag} must be true or false, got {table[flag]!r}")
            options["y"] = list(ys)
            default = f"metric_{'_'.join(y.replace(':', '-') for y in ys[:2])}_vs_{x}"
        else:
            models = table.get("models")
            if models is not None and (not isinstance(models, list) or not models
                                       or not all(isinstance(m, str) for m in models)):
                _fail(where, f"{what}: models must be a non-empty list of model labels, got {models!r}")
            quantiles = table.get("quantiles", [0.05, 0.5, 0.95])
            if (not isinstance(quantiles, list) or len(quantiles) != 3
                    or not all(isinstance(q, (int, float)) and not isinstance(q, bool) and 0 <= q <= 1
                               for q in quantiles) or not quantiles[0] < quantiles[1] < quantiles[2]):
                _fail(where, f"{what}: quantiles must be [low, middle, high] in [0, 1], increasing, "
                             f"got {quantiles!r}")
            t_min = table.get("t_min", 0.0)
            if isinstance(t_min, bool) or not isinstance(t_min, (int, float)) or not math.isfinite(t_min):
                _fail(where, f"{what}: t_min must be a number [s], got {t_min!r}")
            options.update(quantiles=[float(q) for q in quantiles], t_min=float(t_min),
                           table=table.get("table", "front"), value=table.get("value", "x_front"))
            default = f"band_{options['table']}"
        name = table.get("name", default)
        if not name or any(c in name for c in "/\\\0") or name.startswith("."):
            _fail(where, f"{what}: name {name!r} must be a plain file stem")
        if name in names:
            _fail(where, f"{what}: two plots are named {name!r}; give each a name")
        names.add(name)
        plots.append(Plot(kind, name, options))
    return tuple(plots)


def parse_sweep_text(text: str, where: str = "sweep spec", base_dir=None,
                     default_name: str = "sweep") -> SweepSpec:
    """Validate a sweep spec (module docstring) and resolve its members."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        _fail(where, f"not valid TOML: {' '.join(str(error).split())}")
    _check_keys(where, data, _TOP_KEYS, "the top level")
    name = data.get("name", default_name)
    if not isinstance(name, str) or not name or any(c in name for c in "/\\\0") or name.startswith("."):
        _fail(where, f"name must be a plain name (used in the output folder), got {name!r}")
    description = data.get("description", "")
    if not isinstance(description, str):
        _fail(where, f"description must be a string, got {description!r}")
    figures = data.get("figures", False)
    if not isinstance(figures, bool):
        _fail(where, f"figures must be true or false, got {figures!r}")
    case_arg = data.get("case")
    if not isinstance(case_arg, str) or not case_arg:
        _fail(where, f"needs case = \"NAME\" (one of {', '.join(CASES)}) or case = \"FILE.toml\"; "
                     f"got {case_arg!r}")
    file_models = None
    if "\0" in case_arg:
        _fail(where, f"case {case_arg!r} is neither a case name nor a file name")
    if case_arg not in CASES and is_case_file(case_arg):
        if base_dir is None and not Path(case_arg).is_absolute():
            _fail(where, f"case file {case_arg!r}: a relative path needs a spec file")
        path = Path(case_arg) if Path(case_arg).is_absolute() else Path(str(base_dir)) / case_arg
        try:
            case_file = load_case_file(path)
        except ValueError as error:
            _fail(where, f"case {case_arg!r}: {error}")
        case, base, file_models = get_case(case_file.case_name), case_file.parameters, case_file.models
    else:
        if case_arg not in CASES:
            _fail(where, f"unknown case {case_arg!r}{_did_you_mean(case_arg, CASES)} "
                         f"(known: {', '.join(CASES)})")
        case = CASES[case_arg]
        base = case.parameters
    fields = parameter_fields(case.parameters)
    models = (_models(where, case, data["models"]) if "models" in data
              else (file_models or case.models_by_default))
    fixed = _fixed_values(where, fields, data.get("set", {}), "[set]")
    grid = _grid(where, fields, data.get("grid", {}), "[grid]")
    sample_rows, subsample, seed = [(None, {})], None, 0
    if "samples" in data:
        sample_rows, subsample, seed = _samples(where, fields, data["samples"], base_dir)
    sampled = {k for _, values in sample_rows for k in values}
    raw_groups = data.get("group", [{}])
    if not isinstance(raw_groups, list) or not raw_groups or not all(isinstance(g, dict) for g in raw_groups):
        _fail(where, f"[[group]] must be a non-empty array of tables, got {raw_groups!r}")
    groups = []
    for k, table in enumerate(raw_groups):
        what = f"[[group]] #{k + 1}"
        _check_keys(where, table, _GROUP_KEYS, what)
        if "group" in data:
            group_name = table.get("name")
            if not isinstance(group_name, str) or not group_name:
                _fail(where, f"{what} needs name = \"...\"")
            if group_name in [g[0] for g in groups]:
                _fail(where, f"{what}: two groups are named {group_name!r}")
        else:
            group_name = ""
        group_models = _models(where, case, table["models"], f"{what} models") if "models" in table else models
        group_fixed = {**fixed, **_fixed_values(where, fields, table.get("set", {}), f"{what} set")}
        group_grid = {**grid, **_grid(where, fields, table.get("grid", {}), f"{what} grid")}
        for key in group_grid:
            group_fixed.pop(key, None)
        for key in sorted(sampled & (set(group_grid) | set(group_fixed))):
            _fail(where, f"{key} is both a [samples] column and in {'a grid' if key in group_grid else 'a set'}"
                         f"{'' if not group_name else f' (group {group_name!r})'}: give it one source")
        count = math.prod(len(v) for v in group_grid.values())
        if count > MAX_MEMBERS:
            _fail(where, f"{what if group_name else '[grid]'} has {count} combinations; at most "
                         f"{MAX_MEMBERS} members per sweep")
        sub, sub_seed = _subsample(where, table, what)
        if "subsample" not in table:
            sub, sub_seed = subsample, seed
        elif "samples" not in data:
            _fail(where, f"{what}: subsample needs a [samples] file")
        elif sub > len(sample_rows):
            _fail(where, f"{what}: subsample = {sub} but the samples file has only {len(sample_rows)} rows")
        groups.append((group_name, group_models, group_fixed, group_grid, _pick(sample_rows, sub, sub_seed)))
    total = sum(math.prod(len(v) for v in g[3].values()) * len(g[4]) for g in groups)
    if total > MAX_MEMBERS:
        _fail(where, f"{total} members; at most {MAX_MEMBERS} per sweep (split it)")
    swept = []
    for key in [k for g in groups for k in g[3]] + [k for g in groups for _, v in g[4] for k in v]:
        if key not in swept:
            swept.append(key)
    for _, _, group_fixed, _, _ in groups:    # set per group: a column where groups differ
        for key, value in group_fixed.items():
            if key not in swept and any(key in g[3] or g[2].get(key) != value for g in groups):
                swept.append(key)
    base_nested = to_nested_dict(base)
    members = []
    for group_name, group_models, group_fixed, group_grid, rows in groups:
        for sample, sample_values in rows:
            for combination in _combinations(group_grid):
                values = {**group_fixed, **sample_values, **combination}
                parameters, error = _resolve(case, base_nested, values)
                flat = flatten(parameters) if parameters is not None else {
                    **flatten(base), **values, "invalid": True}
                key = member_key(case.name, group_models, flat)
                members.append(Member(len(members), group_name, sample,
                                      {k: values[k] for k in swept if k in values}, group_models,
                                      parameters, error, key))
    plots = _plots(where, data.get("plot", []), swept, [g[0] for g in groups if g[0]])
    return SweepSpec(name, description, case.name, models, tuple(members), tuple(swept), plots,
                     figures, text, where)


# ----------------------------------------------------------------------------- one member
def _scalar(value):
    if isinstance(value, bool):
        return value
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):
        try:
            return float(value)     # "nan", "inf" written by output._json_safe
        except ValueError:
            return None
    return None


def read_table(path) -> tuple:
    """(columns, rows) of a member CSV, numbers as floats."""
    with open(path, newline="") as handle:
        reader = csv.reader(handle)
        columns = next(reader, [])
        rows = []
        for record in reader:
            row = []
            for cell in record:
                try:
                    row.append(float(cell))
                except ValueError:
                    row.append(cell)
            rows.append(row)
    return columns, rows


def _series(columns, rows, value_column):
    """model -> (t list, value list) of a long-format table (model, ..., t, value)."""
    im, it, iv = columns.index("model"), columns.index("t"), columns.index(value_column)
    out = {}
    for row in rows:
        t_list, v_list = out.setdefault(row[im], ([], []))
        t_list.append(row[it])
        v_list.append(row[iv])
    return out


def summary_quantities(folder, parameters: dict) -> dict:
    """Case-independent quantities of a run folder, from its long-format CSV tables.

    * ``front_t_end:MODEL``, ``volume_front_t_end:MODEL``: the last sample of front.csv /
      volume_front.csv (the front, or runout, at the end of the run) [m];
    * ``arrival:MODEL:gaugeK`` (K = 1, 2, ...): the first sampled time at which the gauge
      thickness exceeds the case's ``front_threshold`` (1 mm when it has none) [s], nan
      if never; ``peak_h:MODEL:gaugeK`` its largest thickness and ``h_t_end:MODEL:gaugeK``
      the thickness left at the gauge at the end (the deposit, once the flow stopped) [m];
    * ``h_max_t_end:MODEL``: the largest thickness of the last profile of profiles.csv [m].
    """
    folder = Path(folder)
    out = {}
    for stem, prefix in (("front", "front_t_end"), ("volume_front", "volume_front_t_end")):
        path = folder / f"{stem}.csv"
        if path.is_file():
            columns, rows = read_table(path)
            if "x_front" in columns:
                for model, (times, values) in _series(columns, rows, "x_front").items():
                    if times:
                        last = max(range(len(times)), key=lambda i: times[i])
                        out[f"{prefix}:{model}"] = values[last]
    path = folder / "gauges.csv"
    if path.is_file():
        columns, rows = read_table(path)
        threshold = float(parameters.get("front_threshold", 1e-3))
        im, ig, it, ih = (columns.index(c) for c in ("model", "gauge", "t", "h"))
        series = {}
        for row in rows:
            series.setdefault((row[im], int(row[ig])), []).append((row[it], row[ih]))
        for (model, gauge), points in series.items():
            points.sort()
            label = f"{model}:gauge{gauge + 1}"
            out[f"arrival:{label}"] = next((t for t, h in points if h > threshold), math.nan)
            out[f"peak_h:{label}"] = max(h for _, h in points)
            out[f"h_t_end:{label}"] = points[-1][1]
    path = folder / "profiles.csv"
    if path.is_file():
        columns, rows = read_table(path)
        if {"model", "t", "h"} <= set(columns):
            im, it, ih = (columns.index(c) for c in ("model", "t", "h"))
            last = {}
            for row in rows:
                t_last, heights = last.get(row[im], (-math.inf, []))
                if row[it] > t_last:
                    last[row[im]] = (row[it], [row[ih]])
                elif row[it] == t_last:
                    heights.append(row[ih])
            for model, (_, heights) in last.items():
                out[f"h_max_t_end:{model}"] = max(heights)
    return out


def _task(spec: SweepSpec, member: Member) -> dict:
    """What a worker needs to run a member (plain data: picklable, no spec object)."""
    return {"case": spec.case_name, "models": list(member.models), "key": member.key,
            "parameters": to_nested_dict(member.parameters), "figures": spec.figures}


def execute_member(task: dict) -> dict:
    """Run one member (in any process) in a temporary folder; return its row and files.

    Exceptions of the run are caught and returned as a ``failed`` row with the error
    (the traceback in ``error.txt``); KeyboardInterrupt and SystemExit propagate, and
    the temporary folder is removed in every case.
    """
    from .__main__ import run_case

    case = get_case(task["case"])
    parameters = from_nested_dict(type(case.parameters), task["parameters"])
    row = {"key": task["key"], "case": case.name, "models": task["models"],
           "parameters": flatten(parameters), "status": "ok", "error": "", "passed": None,
           "failed_metrics": "", "metrics": {}, "derived": {}, "summary": {}}
    files = {}
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix=f"sweep-{task['key']}-") as folder:
        try:
            import matplotlib
            matplotlib.use("Agg")
            result = run_case(case, parameters, tuple(task["models"]), Path(folder), progress=False,
                              draw_figures=task["figures"], log=lambda *a, **k: None)
        except Exception as error:      # noqa: BLE001 - a failed member must not sink the sweep
            import traceback

            row.update(status="failed", error=f"{type(error).__name__}: {' '.join(str(error).split())}")
            files["error.txt"] = traceback.format_exc().encode()
        else:
            row["passed"] = bool(result.passed)
            row["failed_metrics"] = ";".join(m.name for m in result.failures())
            for metric in result.metrics:
                row["metrics"][metric.name] = _scalar(metric.value)
            for name, value in sorted(result.derived.items()):
                number = _scalar(value)
                if number is not None and not isinstance(number, bool):
                    row["derived"][name] = number
            row["summary"] = summary_quantities(folder, row["parameters"])
        row["wall_s"] = time.perf_counter() - start
        for path in sorted(Path(folder).rglob("*")):
            if path.is_file():
                files[str(path.relative_to(folder))] = path.read_bytes()
    return {"row": row, "files": files}


# ----------------------------------------------------------------------------- storage
def _atomic_write(path: Path, data: bytes) -> None:
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def _members_dir(out: Path) -> Path:
    return Path(out) / "members"


def _store(out: Path, key: str, outcome: dict) -> None:
    """Write a member's folder as ``.KEY.partial`` and rename it to ``KEY`` (atomic)."""
    members = _members_dir(out)
    final, partial = members / key, members / f".{key}.partial"
    if (final / "row.json").is_file():
        return
    shutil.rmtree(partial, ignore_errors=True)
    try:
        partial.mkdir(parents=True)
        for name, data in outcome["files"].items():
            target = partial / name
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
        _atomic_write(partial / "row.json",
                      (json.dumps(outcome["row"], indent=1, sort_keys=True) + "\n").encode())
        if final.exists():              # a folder without row.json: not a result
            shutil.rmtree(final)
        os.replace(partial, final)
    except BaseException:
        shutil.rmtree(partial, ignore_errors=True)
        raise


def _load_rows(out: Path) -> dict:
    rows = {}
    members = _members_dir(out)
    if members.is_dir():
        for folder in members.iterdir():
            path = folder / "row.json"
            if not folder.name.startswith(".") and path.is_file():
                try:
                    rows[folder.name] = json.loads(path.read_text())
                except (OSError, ValueError):
                    continue            # not ours / damaged: run it again
    return rows


def _clean_partials(out: Path) -> None:
    members = _members_dir(out)
    if members.is_dir():
        for folder in members.glob(".*.partial"):
            shutil.rmtree(folder, ignore_errors=True)
        for tmp in Path(out).glob(".*.tmp"):
            tmp.unlink(missing_ok=True)


# ----------------------------------------------------------------------------- table
def _cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, tuple)):
        return ";".join(_cell(v) for v in value)
    return str(value)


def table_rows(spec: SweepSpec, rows: dict) -> tuple[list, list]:
    """(columns, rows as dicts) of sweep.csv: one row per member in member order."""
    out, result_columns = [], set()
    for member in spec.members:
        resolved = flatten(member.parameters) if member.parameters is not None else member.values
        row = {"member": member.index, "key": member.key, "group": member.group,
               "sample": member.sample, **{k: resolved.get(k) for k in spec.swept}}
        stored = rows.get(member.key)
        if member.parameters is None:
            row.update(status="invalid", error=member.error)
        elif stored is None:
            row.update(status="pending")
        else:
            row.update(status=stored["status"], passed=stored.get("passed"),
                       failed_metrics=stored.get("failed_metrics", ""), error=stored.get("error", ""),
                       wall_s=stored.get("wall_s"))
            for prefix, values in (("metric:", stored.get("metrics", {})),
                                   ("derived:", stored.get("derived", {})), ("", stored.get("summary", {}))):
                for name, value in values.items():
                    row[prefix + name] = value
                    result_columns.add(prefix + name)
        out.append(row)

    def order(column):
        prefix = next((i for i, p in enumerate(SUMMARY_PREFIXES) if column.startswith(p)), len(SUMMARY_PREFIXES))
        return prefix, column

    columns = [*FIXED_COLUMNS, *spec.swept, *STATUS_COLUMNS, *sorted(result_columns, key=order), WALL_COLUMN]
    return columns, out


def write_table(spec: SweepSpec, out: Path, unstored: dict | None = None) -> Path:
    """Write ``OUT/sweep.csv`` atomically from the stored member rows (and ``unstored``:
    key -> row of members that failed without a result, e.g. a worker died); return its path."""
    columns, rows = table_rows(spec, {**(unstored or {}), **_load_rows(out)})
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow([_cell(row.get(c)) for c in columns])
    path = Path(out) / "sweep.csv"
    _atomic_write(path, buffer.getvalue().encode())
    return path


# ----------------------------------------------------------------------------- running
@dataclass
class SweepOutcome:
    ok: int = 0
    failed: int = 0
    invalid: int = 0
    skipped: int = 0
    interrupted: bool = False
    wall_s: float = 0.0
    errors: list = field(default_factory=list)   # (member index, key, error)
    unstored: dict = field(default_factory=dict)  # key -> row of a member lost with its worker
    table: Path | None = None
    figures: list = field(default_factory=list)


class _Progress:
    """One line: members done, failed, running, and the ETA (tqdm)."""

    def __init__(self, name, total, skipped, enabled):
        self.done = self.failed = self.running = 0
        self.skipped = skipped
        self.bar = None
        if enabled and total:
            from tqdm import tqdm

            self.bar = tqdm(total=total, desc=f"sweep {name}", unit="member", file=sys.stderr,
                            mininterval=0.5, dynamic_ncols=True,
                            bar_format="{desc}: {n_fmt}/{total_fmt} |{bar}| "
                                       "[{elapsed}<{remaining}]{postfix}")
            self.refresh()

    def refresh(self):
        if self.bar is not None:
            self.bar.set_postfix_str(f"done {self.done}, failed {self.failed}, running {self.running}"
                                     + (f", skipped {self.skipped}" if self.skipped else ""), refresh=True)

    def finished(self, ok: bool):
        if ok:
            self.done += 1
        else:
            self.failed += 1
        if self.bar is not None:
            self.bar.set_postfix_str(f"done {self.done}, failed {self.failed}, running {self.running}"
                                     + (f", skipped {self.skipped}" if self.skipped else ""), refresh=False)
            self.bar.update(1)

    def close(self):
        if self.bar is not None:
            self.bar.close()


def _default_workers() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:
        return max(1, os.cpu_count() or 1)


def prepare_sweep_folder(out: Path, spec: SweepSpec) -> None:
    """Create OUT, or accept an existing sweep folder (restart); refuse other folders."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise SweepSpecError(f"output path {str(out)!r} exists and is not a folder")
    if out.is_dir() and any(out.iterdir()) and not (out / "spec.toml").is_file():
        raise SweepSpecError(f"output folder {str(out)!r} is not empty and holds no sweep "
                             "(no spec.toml); choose another --out")
    _members_dir(out).mkdir(parents=True, exist_ok=True)
    _atomic_write(out / "spec.toml", spec.text.encode())


def run_sweep(spec: SweepSpec, out, workers: int | None = None, scheduler: str | None = None,
              progress: bool = True, retry_failed: bool = False, log=print) -> SweepOutcome:
    """Run the members of ``spec`` not yet in ``out`` and write ``out/sweep.csv``.

    ``workers=0``: serially in this process, in member order. Otherwise on Dask: the
    scheduler at ``scheduler``, or a LocalCluster of ``workers`` processes (default: the
    CPUs of this machine) with one thread each.
    """
    out = Path(out)
    start = time.perf_counter()
    prepare_sweep_folder(out, spec)
    _clean_partials(out)
    stored = _load_rows(out)
    if retry_failed:
        for key, row in list(stored.items()):
            if row.get("status") != "ok":
                shutil.rmtree(_members_dir(out) / key, ignore_errors=True)
                del stored[key]
    outcome = SweepOutcome()
    todo, seen = [], set(stored)
    for member in spec.members:
        if member.parameters is None:
            outcome.invalid += 1
            outcome.errors.append((member.index, member.key, "invalid: " + member.error))
        elif member.key not in seen:
            seen.add(member.key)
            todo.append(member)
    outcome.skipped = len({m.key for m in spec.valid_members} & set(stored))
    where = ("serially in this process" if workers == 0 else
             f"on the Dask scheduler at {scheduler}" if scheduler else
             f"on a LocalCluster of {workers or _default_workers()} worker process(es)")
    log(f"sweep {spec.name}: {len(spec.members)} member(s) of {spec.case_name}; "
        f"{outcome.skipped} finished earlier (skipped), {outcome.invalid} invalid, "
        f"{len(todo)} to run {where}; output {out}")
    for index, _, error in outcome.errors[:3]:
        log(f"  member {index} {error}")
    bar = _Progress(spec.name, len(todo), outcome.skipped, progress)

    def finish(member, result):
        row = result["row"]
        if row["status"] == "ok":
            outcome.ok += 1
        else:
            outcome.failed += 1
            outcome.errors.append((member.index, member.key, "failed: " + row["error"]))
        if result.get("store", True):
            _store(out, member.key, result)
        else:
            outcome.unstored[member.key] = row
        bar.finished(row["status"] == "ok")

    local = scheduler is None and workers != 0
    try:
        if workers == 0:
            for member in todo:
                bar.running = 1
                bar.refresh()
                finish(member, execute_member(_task(spec, member)))
            bar.running = 0
        elif todo:
            _run_on_dask(spec, todo, workers, scheduler, bar, finish)
    except KeyboardInterrupt:
        outcome.interrupted = True
    finally:
        bar.close()
        if outcome.interrupted and local or workers == 0:
            _clean_partials(out)    # the local workers are gone: nothing writes any more
        outcome.table = write_table(spec, out, outcome.unstored)
        outcome.wall_s = time.perf_counter() - start
    if not outcome.interrupted and spec.plots:
        from .sweep_plots import draw_plots

        outcome.figures = draw_plots(spec, out, log=log)
    return outcome


def _run_on_dask(spec, todo, workers, scheduler, bar, finish):
    import contextlib
    import logging

    from distributed import Client, LocalCluster

    with contextlib.ExitStack() as stack:
        if scheduler:
            client = stack.enter_context(Client(scheduler))
        else:
            cluster = stack.enter_context(LocalCluster(
                n_workers=workers or _default_workers(), threads_per_worker=1, processes=True,
                dashboard_address=":0", silence_logs=logging.CRITICAL))
            client = stack.enter_context(Client(cluster))
        futures = {}
        for member in todo:
            future = client.submit(execute_member, _task(spec, member), key=f"member-{member.key}",
                                   pure=False)
            futures[future] = member
        pending = list(futures)
        try:
            last_poll = 0.0
            while pending:
                if time.perf_counter() - last_poll > 2.0:
                    threads = sum(client.nthreads().values()) or 1
                    bar.running = min(len(pending), threads)
                    bar.refresh()
                    last_poll = time.perf_counter()
                done = [f for f in pending if f.done()]
                if not done:
                    time.sleep(0.2)
                    continue
                pending = [f for f in pending if f not in set(done)]
                for future in done:
                    member = futures[future]
                    try:
                        result = future.result()
                    except Exception as error:     # noqa: BLE001 - worker died, task lost
                        result = {"row": {"status": "failed", "error": f"{type(error).__name__}: "
                                          f"{' '.join(str(error).split())} (not stored: runs again "
                                          "on restart)"}, "files": {}, "store": False}
                    finish(member, result)
                    future.release()
            bar.running = 0
        except BaseException:
            client.cancel(list(pending), force=True)
            raise


# ----------------------------------------------------------------------------- command line
def add_sweep_arguments(parser) -> None:
    """The arguments of ``python -m verification sweep``."""
    parser.add_argument("spec", help="sweep spec (.toml) or the name of a shipped sweep (" +
                        ", ".join(shipped_sweeps()) + ")")
    parser.add_argument("--workers", type=int, metavar="N",
                        help="LocalCluster worker processes (default: the CPUs of this machine); "
                             "0: run the members serially in this process")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="use the Dask scheduler at ADDRESS (e.g. tcp://host:8786) instead of "
                             "a LocalCluster")
    parser.add_argument("--out", help="output folder (default verification-output/sweep-NAME); "
                                      "an existing sweep folder is continued")
    parser.add_argument("--retry-failed", action="store_true",
                        help="run again the members stored as failed")
    parser.add_argument("--dry-run", action="store_true",
                        help="validate the spec and list its members; run nothing")
    parser.add_argument("--quiet", action="store_true", help="no progress bar, no log lines")


def command_sweep(args) -> int:
    """``python -m verification sweep``: exit 0 when every member ran, 1 when one failed
    or was invalid, 2 for a usage error (nothing runs), 130 when interrupted."""
    import signal

    if args.workers is not None and args.workers < 0:
        raise SweepSpecError(f"--workers must be >= 0, got {args.workers}")
    if args.scheduler and args.workers is not None:
        raise SweepSpecError("--workers sizes the LocalCluster; with --scheduler the cluster's "
                             "workers run the members: drop one of them")
    spec = load_sweep_spec(args.spec)
    log = (lambda *a, **k: None) if args.quiet else print
    if args.dry_run:
        print(f"sweep {spec.name} ({spec.where}): case {spec.case_name}, {len(spec.members)} "
              f"member(s), {len(spec.valid_members)} valid; swept: {', '.join(spec.swept) or 'nothing'}")
        for member in spec.members:
            values = ", ".join(f"{k}={v}" for k, v in member.values.items())
            status = "" if member.parameters is not None else f"  INVALID: {member.error}"
            print(f"  {member.index:4d} {member.key} {member.group or '-'} [{','.join(member.models)}] "
                  f"{values}{status}")
        return 0
    out = Path(args.out) if args.out else Path("verification-output") / f"sweep-{spec.name}"
    previous = signal.signal(signal.SIGTERM, signal.default_int_handler)   # SIGTERM as Ctrl-C
    try:
        outcome = run_sweep(spec, out, workers=args.workers, scheduler=args.scheduler,
                            progress=not args.quiet, retry_failed=args.retry_failed, log=log)
    finally:
        signal.signal(signal.SIGTERM, previous)
    for index, key, error in outcome.errors:
        print(f"member {index} ({key}) {error}", file=sys.stderr)
    if outcome.interrupted:
        print(f"sweep {spec.name} interrupted: {outcome.ok} member(s) finished in this run and kept; "
              f"table of what finished in {outcome.table}. Continue with the same command.",
              file=sys.stderr)
        return 130
    log(f"sweep {spec.name}: {outcome.ok} ok, {outcome.failed} failed, {outcome.invalid} invalid, "
        f"{outcome.skipped} finished earlier; wall time {outcome.wall_s:.1f} s; table {outcome.table}")
    return 1 if outcome.failed or outcome.invalid else 0
