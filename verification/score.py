"""``python -m verification score CASE RESULTS_DIR``: a case's metrics on any code's CSVs.

::

    python -m verification score ritter runs/pysph --as sph --set dp=0.005 --out runs/pysph-score

1. Reads the case's tables (``Case.tables``: ``profiles.csv``, ``front.csv``, ...) from
   RESULTS_DIR, in the documented long formats (``python -m verification spec CASE``),
   with one-line errors for a missing or an unexpected column, a NaN, a time outside the
   case window or a wrong unit guessed from the magnitudes (``did you write mm?``).
   Other files are ignored (and named). The files are only read.
2. Every model name in the files that is not one of ours (``OUR_LABELS``) is an outside
   code's, scored in the role ``--as`` names (like our ``sph`` or our ``sw1d``); ``--model``
   restricts the scoring to the named models. Rows of our own models are scored as ours
   (so scoring a run folder of ours reproduces its ``metrics.json`` exactly); rows of the
   exact solutions and data are dropped: ``score`` recomputes them.
3. Where the case compares models (``Case.references``: laigle-a and the deposits compare
   with our sw1d), our run is read from ``--reference DIR`` or run on demand at the same
   parameters.
4. Calls the case's own ``score`` (the one ``run`` calls) on the merged tables and writes
   ``metrics.json`` (the scored models' metrics, the format of a run's), the case's figures
   with the outside code drawn beside ours, ``score.md`` (a short report), ``score.json``
   and ``case.toml`` (the parameters used) into ``--out DIR``.

Parameters: RESULTS_DIR/case.toml when there is one (a run folder of ours), else the case's
defaults; then ``--ci``, then ``--set``.
"""
import difflib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from .cases.base import OUR_LABELS, REFERENCE_LABELS, TABLES, CaseResult, ScoreInputError, Table
from .compare import Metric
from .tables import read_tables

__all__ = ["ScoreOutcome", "score_results", "write_score", "check_tables", "load_results"]


@dataclass
class ScoreOutcome:
    """What ``score`` judged: the merged result, the scored labels and their roles."""

    result: CaseResult
    scored: dict                       # label -> role
    references: dict = field(default_factory=dict)   # model key -> where it came from
    notes: list = field(default_factory=list)
    results_dir: Path | None = None

    @property
    def metrics(self) -> list:
        """The scored models' metrics, then those of the stored references they were compared
        with (e.g. interFoam against sw1d: the same for every code, so not part of its verdict)."""
        labels = self.result.metric_models
        return self._judged() + [m for m in self.result.metrics if labels.get(m.name) in REFERENCE_LABELS]

    def _judged(self) -> list:
        return [m for m in self.result.metrics if self.result.metric_models.get(m.name) in self.scored]

    @property
    def passed(self) -> bool:
        return all(m.passed for m in self._judged() if m.asserted)

    def failures(self) -> list:
        return [m for m in self._judged() if m.asserted and not m.passed]


# ----------------------------------------------------------------------------- reading
def load_results(case, folder) -> tuple:
    """({stem: Table} of the case's tables in ``folder``, notes on the files left alone)."""
    folder = Path(folder)
    if not folder.is_dir():
        raise ScoreInputError(f"results folder {str(folder)!r} does not exist or is not a folder")
    tables = read_tables(folder, case.tables)
    notes = []
    wanted = {f"{stem}.csv" for stem in case.tables}
    others = sorted(p.name for p in folder.iterdir() if p.suffix.lower() == ".csv" and p.name not in wanted)
    for name in others:
        close = difflib.get_close_matches(name, sorted(wanted), n=1, cutoff=0.7)
        hint = f" (did you mean {close[0]}?)" if close else ""
        notes.append(f"ignored {name}: not a table of {case.name}{hint}")
    if not tables:
        hints = " ".join(n for n in notes if "did you mean" in n)
        raise ScoreInputError(f"{folder} has none of {case.name}'s tables "
                              f"({', '.join(f'{s}.csv' for s in case.tables)}){'; ' + hints if hints else ''}; "
                              f"see python -m verification spec {case.name}")
    return tables, notes


def _labels(tables, stems) -> list:
    seen = []
    for stem in stems:
        for label in (tables[stem].models() if stem in tables else ()):
            if label not in seen:
                seen.append(label)
    return seen


_UNIT_NAMES = {"time": ("s", "ms"), "position": ("m", "mm"), "depth": ("m", "mm"),
               "height": ("m", "mm"), "speed": ("m/s", "mm/s"), "discharge": ("m2/s", "mm2/s")}


def _magnitude_error(where, column, kind, value, scale, what):
    """A one-line message when |value| is far beyond the case's scale (None if plausible)."""
    if scale is None or scale <= 0.0 or abs(value) <= 20.0 * scale:
        return None
    unit, small = _UNIT_NAMES[kind]
    ratio = abs(value) / scale
    guess = f"; did you write {small}?" if abs(value) / 1000.0 <= 20.0 * scale else ""
    if not guess and kind in ("depth", "height") and abs(value) / 100.0 <= 20.0 * scale:
        guess = "; did you write cm?"
    return (f"{where}: {column} = {value:g} {unit} is {ratio:.0f} times the case's {what} "
            f"({scale:.4g} {unit}){guess}")


def check_tables(case, params, tables, labels) -> None:
    """Units, time window, stations: raise :class:`ScoreInputError` (one line) on the first
    implausible column of a model in ``labels``."""
    scales = case.scales(params)
    t_max = scales.get("t_max")
    by_kind = {"position": (scales.get("length"), "flume length"),
               "depth": (scales.get("depth"), "reservoir depth"),
               "height": (scales.get("height"), "channel width"),
               "speed": (scales.get("speed"), "velocity scale"),
               "discharge": (None if scales.get("depth") is None or scales.get("speed") is None
                             else scales["depth"] * scales["speed"], "discharge scale")}
    stations = list(getattr(params, "gauges", ()) or ())
    for stem, table in tables.items():
        spec = TABLES[stem]
        for label in labels:
            rows = [row for row in table.rows if row[0] == label]
            if not rows:
                continue
            where = f"{stem}.csv, model {label!r}"
            for k, (column, kind) in enumerate(zip(spec.columns, spec.kinds)):
                values = [row[k] for row in rows]
                if kind == "time" and t_max is not None:
                    low, high = min(values), max(values)
                    if low < -1e-9:
                        raise ScoreInputError(f"{where}: time t = {low:g} s is before the gate opens (t = 0)")
                    if high > t_max * (1.0 + 1e-6) + 1e-9:
                        guess = "; did you write ms?" if high / 1000.0 <= t_max * 1.01 else ""
                        raise ScoreInputError(f"{where}: time t = {high:g} s is outside the case window "
                                              f"[0, {t_max:g}] s{guess}")
                elif kind in by_kind:
                    scale, what = by_kind[kind]
                    worst = max(values, key=abs)
                    message = _magnitude_error(where, column, kind, worst, scale, what)
                    if message:
                        raise ScoreInputError(message)
                    if kind == "depth" and min(values) < 0.0:
                        raise ScoreInputError(f"{where}: {column} = {min(values):g} m is negative")
            if spec.kinds[1] == "index" and stations:
                for row in rows:
                    gauge, x = row[1], row[2]
                    if gauge >= len(stations):
                        raise ScoreInputError(f"{where}: gauge {gauge} does not exist; the case's stations are "
                                              f"gauge 0..{len(stations) - 1} at x = "
                                              f"{', '.join(f'{s:g}' for s in stations)} m")
                    tolerance = max(1e-3 * scales.get("length", 1.0), 0.5 * getattr(params, "dp", 0.0))
                    if abs(x - stations[gauge]) > tolerance:
                        hint = "; did you write mm?" if abs(x / 1000.0 - stations[gauge]) <= tolerance else ""
                        raise ScoreInputError(f"{where}: gauge {gauge} is at x = {x:g} m but the case's station "
                                              f"{gauge} is at {stations[gauge]:g} m{hint}")
            if stem == "diagnostics":
                for row in rows:
                    quantity, value = row[1], row[2]
                    if quantity.endswith("_m_s"):
                        message = _magnitude_error(where, quantity, "speed", value, scales.get("speed"),
                                                   "velocity scale")
                    elif quantity.endswith("_m"):
                        message = _magnitude_error(where, quantity, "position", value, scales.get("length"),
                                                   "flume length")
                    else:
                        message = None
                    if message:
                        raise ScoreInputError(message)


# ----------------------------------------------------------------------------- scoring
def _merge(target: CaseResult, tables: dict, labels=None) -> None:
    for stem, table in tables.items():
        rows = table.rows if labels is None else [row for row in table.rows if row[0] in labels]
        if rows:
            target.tables.setdefault(stem, Table(table.columns)).rows.extend(rows)


def _reference_run(case, params, key, reference_dir, progress, log):
    """(tables, labels, where) of our model ``key`` for the comparisons."""
    if reference_dir is not None:
        tables, _ = load_results(case, reference_dir)
        labels = [label for label in _labels(tables, case.tables) if OUR_LABELS.get(label) == key]
        if labels:
            return tables, labels, f"read from {reference_dir}"
        raise ScoreInputError(f"--reference {reference_dir}: no rows of our {key} model there "
                              f"(a run folder of `python -m verification run {case.name} --models {key}`)")
    log(f"running our {key} model for the comparison (at the same parameters)")
    run = case.simulate(params, (key,), progress=progress)
    labels = [label for label in run.roles if OUR_LABELS.get(label) == key]
    return run.tables, labels, "run on demand"


def score_results(case, params, results_dir, models=None, role=None, reference_dir=None,
                  progress=False, log=print) -> ScoreOutcome:
    """Score the CSVs of ``results_dir`` on ``case`` at ``params`` (see the module doc)."""
    results_dir = Path(results_dir)
    tables, notes = load_results(case, results_dir)
    found = _labels(tables, case.tables)
    dropped = [label for label in found if label in REFERENCE_LABELS]
    if dropped:
        notes.append(f"ignored the rows of {', '.join(dropped)} (exact solutions and data are recomputed)")
    found = [label for label in found if label not in REFERENCE_LABELS]
    if role is not None and role not in case.roles:
        raise ScoreInputError(f"--as {role}: case {case.name} scores outside codes as "
                              f"{' or '.join(case.roles)}")
    if models:
        missing = [m for m in models if m not in found]
        if missing:
            raise ScoreInputError(f"model {missing[0]!r} is in none of the files of {results_dir}; "
                                  f"found: {', '.join(found) or 'none'}")
        scored_names = list(dict.fromkeys(models))
    else:
        scored_names = list(found)
    roles = {}
    for label in found:
        ours = OUR_LABELS.get(label)
        if ours is not None:
            if ours in case.roles:
                roles[label] = ours
            else:
                notes.append(f"ignored the rows of {label}: case {case.name} scores no {ours} model")
        elif label in scored_names:
            roles[label] = role or case.roles[0]
        else:
            notes.append(f"ignored the rows of {label} (not named by --model)")
    scored = {label: roles[label] for label in scored_names if label in roles}
    if not scored:
        raise ScoreInputError(f"no model to score in {results_dir}: its files hold only "
                              f"{', '.join(dropped) or 'no rows'}; see python -m verification spec {case.name}")
    check_tables(case, params, tables, [label for label in scored if OUR_LABELS.get(label) is None])

    result = CaseResult()
    if "analytic" in case.models:
        reference = case.simulate(params, ("analytic",), progress=False)
        _merge(result, reference.tables)
        result.add_model("analytic")
    for label in found:
        if label in roles and OUR_LABELS.get(label) is not None:
            result.add_model(OUR_LABELS[label])
    _merge(result, tables, set(roles))
    result.roles.update(roles)
    sources = {}
    needed = [key for r in dict.fromkeys(scored.values()) for key in case.references.get(r, ())]
    for key in dict.fromkeys(needed):
        if any(OUR_LABELS.get(label) == key for label in roles):
            sources[key] = f"read from {results_dir}"
            continue
        ref_tables, ref_labels, where = _reference_run(case, params, key, reference_dir, progress, log)
        _merge(result, ref_tables, set(ref_labels))
        for label in ref_labels:
            result.roles[label] = OUR_LABELS[label]
        result.add_model(key)
        sources[key] = where
    if reference_dir is not None:   # our runs of the scored roles, for the "ours" column
        ref_tables, _ = load_results(case, reference_dir)
        extra = [label for label in _labels(ref_tables, case.tables)
                 if OUR_LABELS.get(label) in set(scored.values()) and label not in result.roles]
        if extra:
            _merge(result, ref_tables, set(extra))
            for label in extra:
                result.roles[label] = OUR_LABELS[label]
                result.add_model(OUR_LABELS[label])
            sources.setdefault("ours", f"our {', '.join(extra)} read from {reference_dir} (the ours column)")
    for label in scored:
        if OUR_LABELS.get(label) is None:
            result.models.append(label)
    case.score(params, result)
    outcome = ScoreOutcome(result, scored, sources, notes, results_dir)
    empty = [label for label in scored
             if not any(result.metric_models.get(m.name) == label for m in result.metrics)]
    if empty:
        why = "; ".join(f"{metric}: {reason}" for label, metric, reason in result.unscored if label == empty[0])
        raise ScoreInputError(f"nothing to score for model {empty[0]!r}{': ' + why if why else ''}; "
                              f"see python -m verification spec {case.name}")
    return outcome


# ----------------------------------------------------------------------------- writing
def _ours(outcome, metric) -> list:
    """(our label, our metric) pairs of the same definition as ``metric`` of an outside model."""
    result = outcome.result
    label = result.metric_models.get(metric.name)
    out = []
    for prefix in (label, label.replace("-", "_")):
        if not metric.name.startswith(prefix):
            continue
        suffix = metric.name[len(prefix):]
        for other, role in result.roles.items():
            if other in outcome.scored or role != outcome.scored[label] or OUR_LABELS.get(other) is None:
                continue
            for name in (other + suffix, other.replace("-", "_") + suffix):
                match = next((m for m in result.metrics if m.name == name), None)
                if match is not None:
                    out.append((other, match))
                    break
        break
    return out


def _value(value) -> str:
    return f"{value:.4g}" if isinstance(value, float) and math.isfinite(value) else str(value)


def score_report(case, params, outcome) -> str:
    result = outcome.result
    lines = [f"# Score: {case.name}", "", f"{case.title}.", "",
             f"Results: `{outcome.results_dir}`; models scored: "
             + ", ".join(f"{label} (as {role})" for label, role in outcome.scored.items()) + ".", ""]
    if outcome.references:
        lines += ["References: " + "; ".join(where if key == "ours" else f"our {key} {where}"
                                            for key, where in outcome.references.items())
                  + ". Exact solutions and data recomputed from the parameters.", ""]
    changed = [f"{k} = {v!r}" for k, v in _flatten_changed(case, params)]
    lines += [f"Parameters: {'the defaults' if not changed else 'defaults except ' + ', '.join(changed)}.", "",
              "| model | metric | value | must be | unit | passed | bound | ours | what |",
              "|---|---|---|---|---|---|---|---|---|"]
    for m in outcome.metrics:
        label = result.metric_models[m.name]
        ours = ", ".join(f"{other} {_value(match.value)}" for other, match in _ours(outcome, m)) \
            if OUR_LABELS.get(label) is None else ""
        lines.append(f"| {label} | {m.name} | {_value(m.value)} | {m.comparison} {m.tolerance:.3g} | {m.unit} | "
                     f"{'yes' if m.passed else ('no' if m.asserted else 'info')} | {m.bound} | {ours} | "
                     f"{m.description.replace('|', '&#124;')} |")
    lines.append("")
    unscored = [(label, metric, why) for label, metric, why in result.unscored if label in outcome.scored]
    if unscored:
        lines += ["Not scored (the files do not hold what the metric needs):", ""]
        lines += [f"- {metric}: {why}" for _, metric, why in unscored]
        lines.append("")
    for note in outcome.notes + result.notes:
        lines.append(f"- {note}")
    failed = outcome.failures()
    lines += ["", "All asserted metrics passed." if not failed else
              f"{len(failed)} asserted metric(s) failed: {', '.join(m.name for m in failed)}.", ""]
    for stem in result.figures:
        lines.append(f"![{stem}]({stem}.png)")
    return "\n".join(lines) + "\n"


def _flatten_changed(case, params):
    from .parameters import flatten

    base = flatten(case.parameters)
    return [(k, v) for k, v in flatten(params).items() if base.get(k) != v]


def write_score(out_dir, case, params, outcome, draw_figures=True) -> list:
    """Write metrics.json, score.json, score.md, case.toml and the figures into ``out_dir``."""
    from .casefile import case_file_text
    from .output import _json_safe

    out_dir = Path(out_dir)
    written = []
    metrics = [m.as_dict() for m in outcome.metrics]
    (out_dir / "metrics.json").write_text(json.dumps(_json_safe(metrics), indent=2) + "\n")
    summary = {"case": case.name, "results": str(outcome.results_dir), "scored": outcome.scored,
               "references": outcome.references,
               "metric_models": {m.name: outcome.result.metric_models[m.name] for m in outcome.metrics},
               "unscored": [list(u) for u in outcome.result.unscored if u[0] in outcome.scored],
               "notes": outcome.notes + outcome.result.notes, "derived": outcome.result.derived,
               "passed": outcome.passed}
    (out_dir / "score.json").write_text(json.dumps(_json_safe(summary), indent=2) + "\n")
    (out_dir / "case.toml").write_text(case_file_text(case, params))
    written += [out_dir / "metrics.json", out_dir / "score.json", out_dir / "case.toml"]
    if draw_figures:
        for stem, draw in outcome.result.figures.items():
            draw(out_dir / f"{stem}.png")
            written.append(out_dir / f"{stem}.png")
    (out_dir / "score.md").write_text(score_report(case, params, outcome))
    written.append(out_dir / "score.md")
    return written


def metric_line(outcome, metric: Metric) -> str:
    return f"{outcome.result.metric_models.get(metric.name, '?')}: {metric.line()}"
