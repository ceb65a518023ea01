"""Case parameters: small frozen dataclasses whose fields carry unit, range and meaning.

Every verification case describes its physical problem with a frozen dataclass built
from the pieces below. A field is declared with :func:`parameter`, which records in the
field metadata

* ``unit``     the SI unit ("m", "Pa", "s", "-", ...), written next to the value in
  ``case.json``;
* ``minimum`` / ``maximum`` and whether each bound is exclusive (the allowed range,
  quoted in every error message);
* ``choices``  for string fields (e.g. ``momentum`` = "eq12" or "eq14");
* ``doc``      one line saying what the field is.

:class:`ParameterSet` validates every field in ``__post_init__``, so an invalid case
can never be constructed: a bad value raises :class:`ValueError` naming the dotted key,
the value and the allowed range, before any model runs.

Field types are restricted to what a TOML file can hold (float, int, bool, str, a
tuple of floats, and nested parameter sets = TOML tables), so a case can later be
written to and read from TOML (stdlib ``tomllib``) with :func:`to_nested_dict` /
:func:`from_nested_dict`.
"""
import dataclasses
import math
import typing
from dataclasses import dataclass, field
from typing import Any

from analytic import HerschelBulkley

__all__ = [
    "ParameterSet",
    "RheologyParameters",
    "ViscousParameters",
    "SPHNumerics",
    "parameter",
    "parameter_fields",
    "flatten",
    "units",
    "to_nested_dict",
    "from_nested_dict",
    "describe_range",
]


def parameter(default, *, unit: str, doc: str, minimum=None, maximum=None,
              exclusive_minimum: bool = False, exclusive_maximum: bool = False,
              choices: tuple = ()):
    """A dataclass field with its unit, allowed range and one-line description."""
    metadata = dict(unit=unit, doc=doc, minimum=minimum, maximum=maximum,
                    exclusive_minimum=exclusive_minimum,
                    exclusive_maximum=exclusive_maximum, choices=tuple(choices))
    if isinstance(default, ParameterSet):
        return field(default_factory=lambda: default, metadata=metadata)
    return field(default=default, metadata=metadata)


def describe_range(metadata: dict) -> str:
    """Human-readable allowed range of a field, e.g. ``0 < value <= 1``."""
    if metadata.get("choices"):
        return "one of " + ", ".join(repr(c) for c in metadata["choices"])
    low, high = metadata.get("minimum"), metadata.get("maximum")
    lower = "" if low is None else f"{low:g} {'<' if metadata['exclusive_minimum'] else '<='} "
    upper = "" if high is None else f" {'<' if metadata['exclusive_maximum'] else '<='} {high:g}"
    if not lower and not upper:
        return "any finite value"
    return f"{lower}value{upper}"


def _in_range(value: float, metadata: dict) -> bool:
    low, high = metadata.get("minimum"), metadata.get("maximum")
    if low is not None and (value < low or (metadata["exclusive_minimum"] and value == low)):
        return False
    if high is not None and (value > high or (metadata["exclusive_maximum"] and value == high)):
        return False
    return True


def _field_types(cls) -> dict:
    return typing.get_type_hints(cls)


def _check_number(key: str, value: Any, kind: type, metadata: dict):
    unit = metadata.get("unit", "")
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{key} must be a number ({kind.__name__}, {unit}), got {value!r}; "
                         f"allowed: {describe_range(metadata)}")
    if kind is int and not float(value).is_integer():
        raise ValueError(f"{key} must be an integer, got {value!r}; allowed: {describe_range(metadata)}")
    value = kind(value)
    if not math.isfinite(value):
        raise ValueError(f"{key} must be finite, got {value!r}; allowed: {describe_range(metadata)}")
    if not _in_range(value, metadata):
        raise ValueError(f"{key} = {value!r} {unit} is out of range; allowed: {describe_range(metadata)}")
    return value


def check_value(key: str, value: Any, kind, metadata: dict):
    """Validate and normalise one field value; raise ValueError naming key, value, range."""
    if kind in (float, int):
        return _check_number(key, value, kind, metadata)
    if kind is bool:
        if not isinstance(value, bool):
            raise ValueError(f"{key} must be true or false, got {value!r}")
        return value
    if kind is str:
        if not isinstance(value, str):
            raise ValueError(f"{key} must be a string, got {value!r}")
        if metadata.get("choices") and value not in metadata["choices"]:
            raise ValueError(f"{key} = {value!r} is not allowed; allowed: {describe_range(metadata)}")
        return value
    if typing.get_origin(kind) is tuple:
        if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__"):
            raise ValueError(f"{key} must be a list of numbers, got {value!r}")
        items = tuple(_check_number(f"{key}[{i}]", item, float, metadata)
                      for i, item in enumerate(value))
        if not items:
            raise ValueError(f"{key} must not be empty")
        return items
    if isinstance(kind, type) and issubclass(kind, ParameterSet):
        if not isinstance(value, kind):
            raise ValueError(f"{key} must be a {kind.__name__} table, got {value!r}")
        return value
    raise TypeError(f"unsupported parameter type {kind!r} for {key}")  # programming error


@dataclass(frozen=True)
class ParameterSet:
    """Base of all case parameter dataclasses: validates every field at construction."""

    def __post_init__(self):
        hints = _field_types(type(self))
        for f in dataclasses.fields(self):
            value = check_value(f.name, getattr(self, f.name), hints[f.name], f.metadata)
            object.__setattr__(self, f.name, value)
        self.check_consistency()

    def check_consistency(self) -> None:
        """Cross-field checks (override); raise ValueError naming the fields."""


def parameter_fields(cls_or_obj, prefix: str = "") -> dict:
    """Map every dotted key of a parameter set (nested tables included) to (type, metadata)."""
    cls = cls_or_obj if isinstance(cls_or_obj, type) else type(cls_or_obj)
    hints = _field_types(cls)
    out = {}
    for f in dataclasses.fields(cls):
        kind = hints[f.name]
        key = prefix + f.name
        if isinstance(kind, type) and issubclass(kind, ParameterSet):
            out.update(parameter_fields(kind, key + "."))
        else:
            out[key] = (kind, dict(f.metadata))
    return out


def flatten(params: ParameterSet, prefix: str = "") -> dict:
    """Dotted key -> value (tuples as lists), e.g. ``{"rheology.tau_c": 19.0, ...}``."""
    out = {}
    for f in dataclasses.fields(params):
        value = getattr(params, f.name)
        if isinstance(value, ParameterSet):
            out.update(flatten(value, prefix + f.name + "."))
        else:
            out[prefix + f.name] = list(value) if isinstance(value, tuple) else value
    return out


def units(params_or_cls) -> dict:
    """Dotted key -> unit string."""
    return {key: meta["unit"] for key, (_, meta) in parameter_fields(params_or_cls).items()}


def to_nested_dict(params: ParameterSet) -> dict:
    """Nested plain dict (TOML tables for nested parameter sets)."""
    out = {}
    for f in dataclasses.fields(params):
        value = getattr(params, f.name)
        if isinstance(value, ParameterSet):
            out[f.name] = to_nested_dict(value)
        else:
            out[f.name] = list(value) if isinstance(value, tuple) else value
    return out


def from_nested_dict(cls, data: dict, prefix: str = ""):
    """Build a parameter set from a nested dict (e.g. parsed TOML); unknown keys are errors."""
    hints = _field_types(cls)
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - names)
    if unknown:
        raise ValueError(f"unknown parameter {prefix + unknown[0]!r}; known: "
                         + ", ".join(prefix + n for n in sorted(names)))
    kwargs = {}
    for name, value in data.items():
        kind = hints[name]
        if isinstance(kind, type) and issubclass(kind, ParameterSet):
            if not isinstance(value, dict):
                raise ValueError(f"{prefix + name} must be a table, got {value!r}")
            kwargs[name] = from_nested_dict(kind, value, prefix + name + ".")
        else:
            kwargs[name] = value
    try:
        return cls(**kwargs)
    except ValueError as error:
        raise ValueError(f"{prefix}{error}" if prefix else str(error)) from None


@dataclass(frozen=True)
class RheologyParameters(ParameterSet):
    """Herschel-Bulkley material (paper eq. 5) and its Papanastasiou parameter (eq. 16)."""

    tau_c: float = parameter(19.0, unit="Pa", minimum=0.0, maximum=1e5,
                             doc="yield stress")
    K: float = parameter(3.5, unit="Pa s^n", minimum=0.0, maximum=1e5, exclusive_minimum=True,
                         doc="consistency")
    n: float = parameter(1.0 / 3.0, unit="-", minimum=0.05, maximum=2.0,
                         doc="flow index")
    B: float = parameter(10.0, unit="s", minimum=0.0, maximum=1e6, exclusive_minimum=True,
                         doc="Papanastasiou regularisation parameter (SPH only)")

    def law(self) -> HerschelBulkley:
        """The analytic.HerschelBulkley law of these parameters."""
        return HerschelBulkley(tau_c=self.tau_c, K=self.K, n=self.n)


MATERIAL_A = RheologyParameters(tau_c=19.0, K=3.5, n=1.0 / 3.0, B=10.0)
"""Laigle & Coussot material A (model guide, 'Sources' 1): rho 1410 kg/m3, B = 10 s (paper)."""


@dataclass(frozen=True)
class ViscousParameters(ParameterSet):
    """How sph2d integrates the viscous terms (``sph2d.SPHParameters`` fields of the same
    meaning; :mod:`sph2d.implicit`). A case file's ``[viscous]`` table, ``--set
    viscous.integration=implicit`` on the command line."""

    integration: str = parameter("explicit", unit="-", choices=("explicit", "implicit"),
                                 doc="explicit (the paper: eq. 19's viscous dt limit) or implicit "
                                     "(pairwise viscous terms backward in time, acoustic dt)")
    solver: str = parameter("cg", unit="-", choices=("cg", "pairwise"),
                            doc="implicit solve: conjugate gradients on the whole pair operator, or "
                                "Litvinov et al. (2010) pairwise splitting")
    theta: float = parameter(1.0, unit="-", minimum=0.5, maximum=1.0,
                             doc="implicit theta: 1 backward Euler (L-stable), 0.5 Crank-Nicolson")
    corrector: int = parameter(1, unit="-", minimum=0, maximum=10,
                               doc="Picard corrector passes (viscosity re-evaluated from the new velocities)")
    tolerance: float = parameter(1e-6, unit="-", minimum=0.0, maximum=1.0, exclusive_minimum=True,
                                 exclusive_maximum=True,
                                 doc="conjugate-gradient relative residual (mass-weighted norm)")

    def check_consistency(self) -> None:
        if self.solver == "pairwise" and self.theta != 1.0:
            raise ValueError("viscous.theta != 1 needs viscous.solver = 'cg' (the pairwise splitting "
                             "is backward Euler per pair)")

    def sph_options(self) -> dict:
        """The matching keyword arguments of ``sph2d.SPHParameters``."""
        return dict(viscous_integration=self.integration, implicit_solver=self.solver,
                    implicit_theta=self.theta, viscous_corrector=self.corrector,
                    implicit_tolerance=self.tolerance)


@dataclass(frozen=True)
class SPHNumerics(ParameterSet):
    """sph2d's departures from the paper that change its discretisation (``[sph]`` table of a
    case file, ``--set sph.wall_model=dummy``): the walls, the density diffusion, the particle
    shifting and the initial density of the damped start (``sph2d.SPHParameters`` fields of the
    same names). The defaults are the paper's."""

    wall_model: str = parameter("repulsive", unit="-", choices=("repulsive", "dummy"),
                                doc="walls: the paper's, eq. (18) repulsion (repulsive), or Adami et al. "
                                    "(2012) dummy particles, 3 rows at dp (dummy)")
    dummy_mirror: str = parameter("linear", unit="-", choices=("linear", "adami"),
                                  doc="dummy walls' mirrored velocity where a wall has a no-slip surface: "
                                      "extrapolated by the distance ratio (linear) or Adami's 2 v_wall - <v_f> "
                                      "(adami). The flume cases' dummy walls have no such surface: Adami's "
                                      "mirror there, whatever this says")
    no_slip_extrapolation: str = parameter("linear", unit="-", choices=("linear", "quadratic"),
                                           doc="velocity of the wall particles behind a no-slip surface "
                                               "(either wall model): the mirror by the distance "
                                               "ratio (linear) or a no-slip quadratic fitted to the fluid "
                                               "(quadratic; sph2d.boundaries.quadratic_wall_fields; refused "
                                               "where no wall has a no-slip surface, as in the flume cases)")
    density_diffusion: float = parameter(0.0, unit="-", minimum=0.0, maximum=1.0,
                                         doc="delta-SPH density diffusion delta (0: the paper's eq. 11; "
                                             "0.1 usual)")
    shifting: float = parameter(0.0, unit="-", minimum=0.0, maximum=10.0,
                                doc="particle shifting coefficient A, delta r = -A h |v| dt grad C (0: the "
                                    "paper's, none; 2 usual; sph2d.shifting)")
    initial_density: str = parameter("reference", unit="-", choices=("reference", "hydrostatic"),
                                     doc="the damped start begins from the fluid at rho0 (reference, the "
                                         "paper's) or at its columns' hydrostatic densities (hydrostatic; "
                                         "sph2d.cases.hydrostatic_densities)")

    def sph_options(self) -> dict:
        """The matching keyword arguments of ``sph2d.SPHParameters``."""
        return dict(wall_model=self.wall_model, dummy_mirror=self.dummy_mirror,
                    no_slip_extrapolation=self.no_slip_extrapolation,
                    density_diffusion=self.density_diffusion, shifting=self.shifting,
                    initial_density=self.initial_density)
