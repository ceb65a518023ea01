"""Case files: a verification case as a TOML file (read with the stdlib ``tomllib``).

Every shipped case can be written out (``python -m verification show CASE > case.toml``),
edited, and run (``python -m verification run case.toml``, ``python -m sph2d run
case.toml --out DIR``, ``python -m sw1d run case.toml --out DIR``). The layout::

    case = "laigle-a"            # which registered case (required)

    [geometry]                   # lengths, slopes, the driving force
    slope_percent = 21.0         # [%] ...
    gate_depth = 0.14            # [m] ...

    [material]
    rho = 1410.0                 # [kg/m3]
    [material.rheology]          # the Herschel-Bulkley law: tau_c, K, n, B
    tau_c = 19.0

    [numerics]                   # resolution, times, solver choices
    dp = 0.008

    [gauges]                     # where and how the results are sampled
    stations = [0.5, 1.0, 2.0]   # the case parameter ``gauges``

    [output]                     # run options, not physics: see OutputOptions
    vtk = false

Each case parameter (its dotted ``--set`` name, e.g. ``rheology.tau_c``) lives in exactly
one section, given by :func:`section_of`; omitted parameters keep the case default.
Everything is validated before anything runs: a TOML syntax error, an unknown section or
key (with a "did you mean"), a key in the wrong section, a wrong type or an out-of-range
value raises :class:`CaseFileError` (a ``ValueError``), one line naming the file, the key,
the value and the allowed range; the command lines print it and exit with status 2.
"""
from __future__ import annotations

import difflib
import tomllib
from dataclasses import dataclass
from pathlib import Path

from .cases import CASES
from .parameters import (ParameterSet, check_value, describe_range, flatten, from_nested_dict,
                         parameter, parameter_fields)

__all__ = ["CaseFileError", "OutputOptions", "CaseFile", "SECTIONS", "section_of", "file_path_of", "load_case_file",
           "case_file_text", "is_case_file"]

SECTIONS = ("geometry", "material", "numerics", "gauges", "output")

_GEOMETRY = {"slope_percent", "gate_depth", "reservoir_length", "flume_length", "half_width",
             "depth", "lock_thickness", "body_force", "sw1d_length"}
_GAUGES = {"gauges", "front_threshold", "front_window", "sample_interval", "sample_times",
           "output_times", "snapshot_times", "compare_from", "sph_compare_from",
           "sph_compare_front_fraction"}
_FILE_NAME = {"gauges": "stations"}       # case parameter -> key in its section


class CaseFileError(ValueError):
    """A case file that cannot be run (syntax, unknown key, wrong type, out of range)."""


@dataclass(frozen=True)
class OutputOptions(ParameterSet):
    """The ``[output]`` section: what a run writes besides its CSVs and metrics."""

    figures: bool = parameter(True, unit="-", doc="write the PNG figures")
    snapshot_interval: float = parameter(
        0.05, unit="s", minimum=0.0, maximum=1e3,
        doc="simulated time between SPH particle snapshots (npz, and vtu with vtk = true); "
            "0 = none. Frames are written at the case's own sampling times, so the choice "
            "never changes the results")
    vtk: bool = parameter(False, unit="-", doc="also write .vtu particle files and a .pvd "
                                               "collection for ParaView")
    checkpoint_minutes: float = parameter(
        10.0, unit="min", minimum=0.0, maximum=1e4, exclusive_minimum=True,
        doc="wall time between SPH checkpoints (also written at the end and on Ctrl-C/SIGTERM)")


@dataclass(frozen=True)
class CaseFile:
    """A validated case file: the case, its resolved parameters and the output options."""

    case_name: str
    parameters: ParameterSet
    output: OutputOptions
    models: tuple | None = None       # top-level ``models = [...]``; None: all of the case's
    path: Path | None = None


def section_of(key: str) -> str:
    """The section of a case parameter, by its dotted name."""
    top = key.split(".", 1)[0]
    if top in ("rho", "rheology"):
        return "material"
    if top in _GEOMETRY:
        return "geometry"
    if top in _GAUGES:
        return "gauges"
    return "numerics"


def _file_key(key: str) -> str:
    return _FILE_NAME.get(key, key)


def file_path_of(key: str) -> str:
    """Where a case parameter stands in a case file, as one dotted path: its section, then
    its key there (``viscous.integration`` -> ``numerics.viscous.integration``)."""
    return f"{section_of(key)}.{_file_key(key)}"


def is_case_file(argument: str) -> bool:
    """Whether a command-line CASE argument names a file rather than a registered case."""
    return argument.endswith(".toml") or ("/" in argument) or Path(argument).is_file()


# ----------------------------------------------------------------------------- writing
def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _comment(metadata: dict, value) -> str:
    allowed = "true or false" if isinstance(value, bool) else describe_range(metadata)
    return f"# [{metadata['unit']}] {metadata['doc']}; allowed: {allowed}"


def case_file_text(case, params: ParameterSet | None = None,
                   output: OutputOptions | None = None, models=None) -> str:
    """The TOML text of a case with every parameter, its unit, meaning and allowed range."""
    params = case.parameters if params is None else params
    output = OutputOptions() if output is None else output
    fields = parameter_fields(params)
    values = flatten(params)
    lines = [f"# {case.name}: {case.title}",
             "# Run all models: python -m verification run THIS_FILE --out DIR; one model:",
             "# python -m sph2d run THIS_FILE --out DIR (or sw1d). Omitted keys keep the",
             "# case default; `python -m verification show CASE` prints them all.",
             f'case = "{case.name}"']
    if models is not None:
        lines.append(f"models = {_toml_value(list(models))}    # of {list(case.models)}")
    for section in SECTIONS[:-1]:
        keys = [k for k in values if section_of(k) == section]
        if not keys:
            continue
        tables = {}
        for key in keys:
            table, _, leaf = key.rpartition(".")
            tables.setdefault(table, []).append((leaf, key))
        for table, entries in tables.items():
            lines.append("")
            lines.append(f"[{section}.{table}]" if table else f"[{section}]")
            for leaf, key in entries:
                lines.append(f"{_file_key(leaf) if not table else leaf} = "
                             f"{_toml_value(values[key])}    {_comment(fields[key][1], values[key])}")
    lines.append("")
    lines.append("[output]")
    out_fields = parameter_fields(output)
    for key, value in flatten(output).items():
        lines.append(f"{key} = {_toml_value(value)}    {_comment(out_fields[key][1], value)}")
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------- reading
def _did_you_mean(word: str, candidates) -> str:
    close = difflib.get_close_matches(word, list(candidates), n=2, cutoff=0.5)
    return f"; did you mean {' or '.join(repr(c) for c in close)}?" if close else ""


def _flatten_section(table: dict, prefix: str = "") -> dict:
    out = {}
    for key, value in table.items():
        if isinstance(value, dict):
            out.update(_flatten_section(value, f"{prefix}{key}."))
        else:
            out[prefix + key] = value
    return out


def _set_nested(nested: dict, dotted: str, value) -> None:
    *parents, leaf = dotted.split(".")
    for part in parents:
        nested = nested.setdefault(part, {})
    nested[leaf] = value


def _parameters_from_sections(where: str, case, data: dict) -> ParameterSet:
    fields = parameter_fields(case.parameters)
    by_file_key = {}
    for key in fields:
        section = section_of(key)
        by_file_key[(section, _file_key(key))] = key
    every_key = [f"[{s}] {k}" for s, k in by_file_key]
    nested: dict = {}
    for section in SECTIONS[:-1]:
        table = data.get(section, {})
        if not isinstance(table, dict):
            raise CaseFileError(f"{where}: [{section}] must be a table, got {table!r}")
        for file_key, value in _flatten_section(table).items():
            key = by_file_key.get((section, file_key))
            if key is None:
                owner = [s for (s, k) in by_file_key if k == file_key]
                if owner:
                    raise CaseFileError(f"{where}: {file_key!r} belongs in [{owner[0]}], "
                                        f"not [{section}]")
                candidates = [k for (s, k) in by_file_key if s == section]
                hint = _did_you_mean(file_key, candidates) or _did_you_mean(
                    f"[{section}] {file_key}", every_key)
                raise CaseFileError(f"{where}: unknown key {file_key!r} in [{section}] for case "
                                    f"{case.name}{hint}")
            kind, metadata = fields[key]
            try:
                checked = check_value(key, value, kind, metadata)
            except ValueError as error:
                raise CaseFileError(f"{where}: [{section}] {error}") from None
            _set_nested(nested, key, list(checked) if isinstance(checked, tuple) else checked)
    base = flatten(case.parameters)
    merged: dict = {}
    for key, value in base.items():
        _set_nested(merged, key, value)
    for key, value in _flatten_section(nested).items():
        _set_nested(merged, key, value)
    try:
        return from_nested_dict(type(case.parameters), merged)
    except ValueError as error:   # a cross-field check (e.g. a gauge outside the flume)
        raise CaseFileError(f"{where}: {error}") from None


def _output_from_section(where: str, table) -> OutputOptions:
    if not isinstance(table, dict):
        raise CaseFileError(f"{where}: [output] must be a table, got {table!r}")
    fields = parameter_fields(OutputOptions)
    kwargs = {}
    for key, value in table.items():
        if key not in fields:
            raise CaseFileError(f"{where}: unknown key {key!r} in [output]"
                                f"{_did_you_mean(key, fields)} (known: {', '.join(fields)})")
        kind, metadata = fields[key]
        try:
            kwargs[key] = check_value(f"output.{key}", value, kind, metadata)
        except ValueError as error:
            raise CaseFileError(f"{where}: {error}") from None
    return OutputOptions(**kwargs)


def parse_case_text(text: str, where: str = "case file") -> CaseFile:
    """Validate the TOML text of a case file (see the module docstring for the layout)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise CaseFileError(f"{where}: not valid TOML: {error}") from None
    unknown = sorted(set(data) - {"case", "models", *SECTIONS})
    if unknown:
        raise CaseFileError(f"{where}: unknown top-level key or section {unknown[0]!r}"
                            f"{_did_you_mean(unknown[0], ['case', 'models', *SECTIONS])} "
                            f"(top level: case, models; sections: {', '.join(SECTIONS)})")
    name = data.get("case")
    if not isinstance(name, str):
        raise CaseFileError(f"{where}: needs a top-level case = \"NAME\" naming one of "
                            f"{', '.join(CASES)}; got {name!r}")
    if name not in CASES:
        raise CaseFileError(f"{where}: unknown case {name!r}{_did_you_mean(name, CASES)} "
                            f"(known: {', '.join(CASES)})")
    case = CASES[name]
    params = _parameters_from_sections(where, case, data)
    output = _output_from_section(where, data.get("output", {}))
    return CaseFile(name, params, output, _models(where, case, data.get("models")))


def _models(where: str, case, models):
    if models is None:
        return None
    if not isinstance(models, list) or not models or not all(isinstance(m, str) for m in models):
        raise CaseFileError(f"{where}: models must be a non-empty list of names from "
                            f"{list(case.models)}, got {models!r}")
    wrong = [m for m in models if m not in case.models]
    if wrong:
        raise CaseFileError(f"{where}: case {case.name} has no model {wrong[0]!r}"
                            f"{_did_you_mean(wrong[0], case.models)} (models: {', '.join(case.models)})")
    return tuple(dict.fromkeys(models))


def load_case_file(path) -> CaseFile:
    """Read and validate a case file; :class:`CaseFileError` names what is wrong."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise CaseFileError(f"case file {str(path)!r} does not exist") from None
    except (OSError, UnicodeDecodeError) as error:
        raise CaseFileError(f"case file {str(path)!r} cannot be read: {error}") from None
    parsed = parse_case_text(text, where=str(path))
    return CaseFile(parsed.case_name, parsed.parameters, parsed.output, parsed.models, path)
