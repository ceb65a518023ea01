"""Figures of a sweep (the ``[[plot]]`` entries of its spec, :mod:`verification.sweep`).

* ``kind = "metric"``: columns of ``sweep.csv`` (``y``) against a swept parameter (``x``),
  one line per value of ``by``; members that did not finish are left out.
* ``kind = "band"``: for each model, the median and the 5-95 % band (``quantiles``) over
  the members of a time series of their run folders (``table``, e.g. ``front.csv``,
  column ``value``), each member linearly interpolated onto 600 common times (members
  count only within their own time range). With ``reference`` (e.g. the measured front,
  model ``data``), its points are drawn and compared with each band: the fraction of
  reference points inside it and the time intervals where they lie above or below it
  go to ``NAME.json`` and the log; the band itself (t, low, middle, high, members) to
  ``NAME.csv``.
"""
from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .plots import MODEL_STYLE  # noqa: E402
from .sweep import read_table  # noqa: E402

__all__ = ["draw_plots", "band_series", "compare_with_band"]

_BAND_COLOURS = ("tab:blue", "tab:red", "tab:green", "tab:orange", "tab:purple", "tab:brown")


def _sweep_rows(out: Path) -> list:
    with open(Path(out) / "sweep.csv", newline="") as handle:
        return list(csv.DictReader(handle))


def _number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def _caption(spec, rows_used: int, extra: str = "") -> str:
    return (f"sweep {spec.name} | case {spec.case_name} | {rows_used} member(s)"
            + (f" | {extra}" if extra else ""))


def _finish(fig, path, caption):
    fig.text(0.01, 0.01, caption, fontsize=7, ha="left", va="bottom")
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _metric_plot(spec, plot, out: Path, log) -> list:
    options = plot.options
    rows = [r for r in _sweep_rows(out) if r["status"] == "ok"
            and ("group" not in options or r["group"] == options["group"])]
    x_key, by, ys = options["x"], options.get("by"), options["y"]
    points_only = any(m.sample is not None for m in spec.members)   # samples: a scatter
    fig, axes = plt.subplots(len(ys), 1, figsize=(7, 3.2 * len(ys)), squeeze=False)
    for ax, y in zip(axes[:, 0], ys):
        lines = {}
        for row in rows:
            lines.setdefault(row.get(by, "") if by else "", []).append(
                (_number(row.get(x_key)), _number(row.get(y))))
        for label, points in sorted(lines.items(), key=lambda item: _number(item[0])):
            points = sorted(p for p in points if math.isfinite(p[0]) and math.isfinite(p[1]))
            if points:
                ax.plot(*zip(*points), marker="o", markersize=3 if points_only else 4,
                        linestyle="none" if points_only else "-",
                        label=f"{by} = {_number(label):g}" if by else None)
        if not any(lines.values()) or not any(
                math.isfinite(_number(r.get(y))) for r in rows):
            ax.text(0.5, 0.5, f"no finite values of {y}", transform=ax.transAxes, ha="center")
        ax.set_xlabel(x_key)
        ax.set_ylabel(y, fontsize=8)
        if options.get("log_x"):
            ax.set_xscale("log")
        if options.get("log_y"):
            ax.set_yscale("log")
        ax.grid(alpha=0.3)
        if by and ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    axes[0, 0].set_title(options.get("title", f"sweep {spec.name}"), fontsize=10)
    path = out / f"{plot.name}.png"
    _finish(fig, path, _caption(spec, len(rows), options.get("group", "")))
    log(f"wrote {path}")
    return [path]


def band_series(spec, out: Path, table: str, value: str, group: str | None = None):
    """(label -> list of (t, v) arrays, reference candidates by model) of the finished members."""
    rows = [r for r in _sweep_rows(out) if r["status"] == "ok" and (group is None or r["group"] == group)]
    by_group, references = {}, {}
    for row in rows:
        path = out / "members" / row["key"] / f"{table}.csv"
        if not path.is_file():
            continue
        columns, records = read_table(path)
        if not {"model", "t", value} <= set(columns):
            continue
        im, it, iv = columns.index("model"), columns.index("t"), columns.index(value)
        by_model = {}
        for record in records:
            by_model.setdefault(record[im], []).append((record[it], record[iv]))
        for model, points in by_model.items():
            points = np.array(sorted(points), float)
            references.setdefault(model, points)
            by_group.setdefault((row["group"], model), {})[row["key"]] = points   # duplicates once
    models = [model for _, model in by_group]
    series = {}
    for (group_name, model), curves in by_group.items():
        label = model if models.count(model) == 1 or not group_name else f"{group_name}: {model}"
        series[label] = list(curves.values())
    return series, references


def _quantiles(curves, quantiles, t_min, n=600):
    t_lo = max(t_min, min(c[0, 0] for c in curves))
    t_hi = max(c[-1, 0] for c in curves)
    t = np.linspace(t_lo, t_hi, n)
    values = np.full((len(curves), n), np.nan)
    for k, c in enumerate(curves):
        inside = (t >= c[0, 0]) & (t <= c[-1, 0])
        values[k, inside] = np.interp(t[inside], c[:, 0], c[:, 1])
    count = np.sum(np.isfinite(values), axis=0)
    with np.errstate(all="ignore"):
        q = np.full((3, n), np.nan)
        ok = count > 0
        if ok.any():
            q[:, ok] = np.nanquantile(values[:, ok], quantiles, axis=0)
    return t, q, count


def compare_with_band(t_ref, x_ref, t, q, count) -> dict:
    """Where the reference (t_ref, x_ref) lies relative to the band [q[0], q[2]](t)."""
    valid = count > 0
    if not valid.any():
        return {"points": 0}
    t_valid = t[valid]
    keep = (t_ref >= t_valid[0]) & (t_ref <= t_valid[-1])
    t_ref, x_ref = t_ref[keep], x_ref[keep]
    lo = np.interp(t_ref, t_valid, q[0, valid])
    mid = np.interp(t_ref, t_valid, q[1, valid])
    hi = np.interp(t_ref, t_valid, q[2, valid])
    side = np.where(x_ref < lo, "below", np.where(x_ref > hi, "above", "inside"))
    intervals = []
    for k, where in enumerate(side):
        if where == "inside":
            continue
        gap = max(lo[k] - x_ref[k], x_ref[k] - hi[k]) / max(abs(x_ref[k]), 1e-300)
        if intervals and intervals[-1]["side"] == where and intervals[-1]["last"] == k - 1:
            interval = intervals[-1]
            interval.update(t_to=float(t_ref[k]), last=k, points=interval["points"] + 1,
                            max_gap_rel=max(interval["max_gap_rel"], float(gap)))
        else:
            intervals.append({"side": str(where), "t_from": float(t_ref[k]), "t_to": float(t_ref[k]),
                              "points": 1, "max_gap_rel": float(gap), "last": k})
    for interval in intervals:
        interval.pop("last")
    median_dev = np.abs(mid - x_ref) / np.maximum(np.abs(x_ref), 1e-300)
    return {"points": int(t_ref.size), "t_from": float(t_ref[0]) if t_ref.size else None,
            "t_to": float(t_ref[-1]) if t_ref.size else None,
            "inside_fraction": float(np.mean(side == "inside")) if t_ref.size else None,
            "median_max_rel_deviation": float(median_dev.max()) if t_ref.size else None,
            "band_rel_width_max": float(np.nanmax((hi - lo) / np.maximum(np.abs(mid), 1e-300)))
            if t_ref.size else None,
            "outside": intervals}


def _band_plot(spec, plot, out: Path, log) -> list:
    options = plot.options
    reference = options.get("reference")
    series, references = band_series(spec, out, options["table"], options["value"], options.get("group"))
    wanted = options.get("models")
    labels = [label for label in series
              if label.rsplit(": ", 1)[-1] != reference
              and (wanted is None or label.rsplit(": ", 1)[-1] in wanted)]
    has_reference = bool(reference) and reference in references
    if has_reference:
        fig, (ax, ax_rel) = plt.subplots(2, 1, figsize=(8, 7), sharex=True,
                                         gridspec_kw={"height_ratios": (2, 1)})
    else:
        fig, ax = plt.subplots(figsize=(8, 4.8))
        ax_rel = None
    relative_values = []
    summary, band_rows = {}, []
    low, middle, high = options["quantiles"]
    for colour, label in zip(_BAND_COLOURS * 4, labels):
        curves = series[label]
        t, q, count = _quantiles(curves, options["quantiles"], options["t_min"])
        ax.fill_between(t, q[0], q[2], color=colour, alpha=0.25, linewidth=0,
                        label=f"{label}: {100 * low:g}-{100 * high:g} % of {len(curves)} members")
        ax.plot(t, q[1], color=colour, linewidth=1.3, label=f"{label}: median")
        band_rows.extend((label, float(a), *map(float, b), int(c)) for a, b, c in zip(t, q.T, count))
        entry = {"members": len(curves)}
        if has_reference:
            ref = references[reference]
            keep = ref[:, 0] >= options["t_min"]
            entry.update(compare_with_band(ref[keep, 0], ref[keep, 1], t, q, count))
            valid = count > 0
            inside = keep & (ref[:, 0] >= t[valid][0]) & (ref[:, 0] <= t[valid][-1])
            t_ref, x_ref = ref[inside, 0], ref[inside, 1]
            if t_ref.size:
                rel = [np.interp(t_ref, t[valid], q[i, valid]) / np.where(x_ref == 0, np.nan, x_ref) - 1
                       for i in range(3)]
                ax_rel.fill_between(t_ref, rel[0], rel[2], color=colour, alpha=0.25, linewidth=0)
                ax_rel.plot(t_ref, rel[1], color=colour, linewidth=1.1)
                late = t_ref >= t_ref[0] + 0.1 * (t_ref[-1] - t_ref[0])
                relative_values.extend(np.concatenate([r[late] for r in rel]).tolist())
        summary[label] = entry
    if has_reference:
        ref = references[reference]
        style = dict(MODEL_STYLE.get(reference, dict(color="black", linestyle="none", marker="o",
                                                     markersize=2.5)))
        style.update(markersize=2)
        ax.plot(ref[:, 0], ref[:, 1], label=f"{reference} (reference)", **style)
        ax_rel.axhline(0.0, color="black", linewidth=1.0)
        finite = np.array([v for v in relative_values if math.isfinite(v)])
        if finite.size:
            span = max(0.01, 1.15 * float(np.max(np.abs(finite))))
            ax_rel.set_ylim(-span, span)
        ax_rel.set_ylabel(f"band / {reference} - 1", fontsize=9)
        ax_rel.set_xlabel("t [s]")
        ax_rel.grid(alpha=0.3)
        ax_rel.set_title(f"relative to {reference} (band, median); y range from the last 90 % of "
                         "the time", fontsize=8)
    elif reference:
        log(f"note: plot {plot.name}: no member has the reference model {reference!r}")
    if ax_rel is None:
        ax.set_xlabel("t [s]")
    ax.set_ylabel(f"{options['value']} [m]")
    ax.set_title(options.get("title", f"sweep {spec.name}: {options['table']} band"), fontsize=10)
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8, loc="lower right")
    path = out / f"{plot.name}.png"
    _finish(fig, path, _caption(spec, sum(len(series[label]) for label in labels),
                                f"{100 * low:g}/{100 * middle:g}/{100 * high:g} % quantiles"))
    with open(out / f"{plot.name}.csv", "w", newline="") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(("band", "t", "low", "middle", "high", "members"))
        writer.writerows(band_rows)
    (out / f"{plot.name}.json").write_text(json.dumps(summary, indent=2) + "\n")
    log(f"wrote {path}")
    for label, entry in summary.items():
        if entry.get("points"):
            outside = "; ".join(f"{reference} {i['side']} it over t = {i['t_from']:.3g}-{i['t_to']:.3g} s "
                                f"({i['points']} points, up to {100 * i['max_gap_rel']:.1f} %)"
                                for i in entry["outside"]) or "none outside"
            log(f"  {label}: {100 * entry['inside_fraction']:.1f} % of the {entry['points']} "
                f"{reference} points over t = {entry['t_from']:.3g}-{entry['t_to']:.3g} s inside the "
                f"{100 * low:g}-{100 * high:g} % band; {outside}")
    return [path]


def draw_plots(spec, out, log=print) -> list:
    """Draw every ``[[plot]]`` of ``spec`` from the results in ``out``; return the paths."""
    out = Path(out)
    paths = []
    for plot in spec.plots:
        paths += (_metric_plot if plot.kind == "metric" else _band_plot)(spec, plot, out, log)
    return paths
