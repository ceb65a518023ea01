"""``--set key=value`` overrides: dotted keys, typed parsing, validation like the case.

``apply_overrides(params, ["rheology.tau_c=40", "slope_percent=15"])`` returns a new
parameter set; the original is frozen and untouched. Every override is

1. split at the first ``=`` (``key=value``; spaces around either side are ignored);
2. looked up among the dotted keys of the case, or as ``show`` writes them
   (``numerics.viscous.integration`` for ``viscous.integration``; an unknown key raises
   :class:`OverrideError` with a "did you mean" suggestion from :mod:`difflib`);
3. parsed with the field's type: numbers with ``float()``/``int()``, booleans as
   ``true``/``false``, lists of numbers as ``0.5,1,2`` or ``[0.5, 1, 2]``;
4. validated by rebuilding the (frozen) parameter set, so the same range checks and
   cross-field checks as at construction apply.

:class:`OverrideError` is a :class:`ValueError`; the command line turns it into a
one-line message and exit status 2.
"""
import dataclasses
import difflib
import typing

from .parameters import (ParameterSet, check_value, describe_range, from_nested_dict,
                         parameter_fields, to_nested_dict)

__all__ = ["OverrideError", "parse_override", "parse_value", "apply_overrides", "set_value"]


class OverrideError(ValueError):
    """A ``--set`` item that cannot be applied (unknown key, malformed or invalid value)."""


def parse_override(text: str) -> tuple[str, str]:
    """Split ``key=value`` into its stripped parts."""
    if "=" not in text:
        raise OverrideError(f"--set expects key=value, got {text!r}")
    key, value = text.split("=", 1)
    key, value = key.strip(), value.strip()
    if not key:
        raise OverrideError(f"--set expects key=value, got {text!r} (empty key)")
    return key, value


def _suggest(key: str, known) -> str:
    close = difflib.get_close_matches(key, list(known), n=3, cutoff=0.5)
    if not close:
        # also try matching the last part only ("tau_c" -> "rheology.tau_c")
        tails = {k.rsplit(".", 1)[-1]: k for k in known}
        close = [tails[t] for t in difflib.get_close_matches(key.rsplit(".", 1)[-1], list(tails),
                                                            n=3, cutoff=0.6)]
    return f"; did you mean {' or '.join(repr(c) for c in close)}?" if close else ""


def _parse_number(key: str, text: str, kind: type, metadata: dict):
    try:
        if kind is int:
            number = float(text)
            if not number.is_integer():
                raise ValueError
            return int(number)
        return float(text)
    except (ValueError, OverflowError):
        raise OverrideError(f"{key}={text!r}: not a valid {kind.__name__} "
                            f"(unit {metadata.get('unit', '-')}); allowed: {describe_range(metadata)}"
                            ) from None


def parse_value(key: str, text: str, kind, metadata: dict):
    """Turn the text of an override into a value of the field's type (no range check yet)."""
    if kind in (float, int):
        return _parse_number(key, text, kind, metadata)
    if kind is bool:
        lowered = text.lower()
        if lowered in ("true", "yes", "1", "on"):
            return True
        if lowered in ("false", "no", "0", "off"):
            return False
        raise OverrideError(f"{key}={text!r}: expected true or false")
    if kind is str:
        return text
    if typing.get_origin(kind) is tuple:
        body = text.strip()
        if body.startswith("[") and body.endswith("]"):
            body = body[1:-1]
        items = [item.strip() for item in body.split(",")]
        if not body.strip() or any(not item for item in items):
            raise OverrideError(f"{key}={text!r}: expected a comma-separated list of numbers, "
                                f"e.g. {key}=0.5,1,2")
        return tuple(_parse_number(key, item, float, metadata) for item in items)
    raise OverrideError(f"{key} cannot be set from the command line")


def set_value(params: ParameterSet, dotted_key: str, value) -> ParameterSet:
    """A copy of ``params`` with one (possibly nested) field replaced and re-validated."""
    head, _, rest = dotted_key.partition(".")
    if rest:
        inner = set_value(getattr(params, head), rest, value)
        return dataclasses.replace(params, **{head: inner})
    return dataclasses.replace(params, **{head: value})


def _case_file_path_to_key(known) -> dict:
    """The keys as ``show`` writes them (``numerics.viscous.integration``, ``gauges.stations``:
    section, table, key) -> the parameter's own dotted key (``viscous.integration``, ``gauges``),
    so that a key copied from ``show`` is taken as it is."""
    from .casefile import file_path_of

    return {file_path_of(key): key for key in known}


def apply_overrides(params: ParameterSet, overrides) -> ParameterSet:
    """Apply ``key=value`` strings; raise :class:`OverrideError` on the first bad one.

    Each value is type- and range-checked on its own (message naming key, value and
    range); the cross-field checks of the case run once, after all overrides, so that
    ``--set t_end=2 --set gauges=0.5,1`` does not trip over an intermediate state.
    """
    known = parameter_fields(params)
    nested = to_nested_dict(params)
    applied = []
    from_case_file = _case_file_path_to_key(known)
    for text in overrides:
        key, raw = parse_override(text)
        key = from_case_file.get(key, key)
        if key not in known:
            raise OverrideError(f"unknown parameter {key!r} for this case{_suggest(key, known)} "
                                f"(see `python -m verification show CASE`)")
        kind, metadata = known[key]
        value = parse_value(key, raw, kind, metadata)
        try:
            value = check_value(key, value, kind, metadata)
        except ValueError as error:
            raise OverrideError(str(error)) from None
        table = nested
        *parents, leaf = key.split(".")
        for part in parents:
            table = table[part]
        table[leaf] = list(value) if isinstance(value, tuple) else value
        applied.append(f"{key}={raw}")
    try:
        return from_nested_dict(type(params), nested)
    except ValueError as error:
        # a cross-field check: say which overrides led there
        raise OverrideError(f"{error} (after --set {' '.join(applied)})") from None
