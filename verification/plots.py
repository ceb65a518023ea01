"""Figures of the verification cases (matplotlib, Agg backend, PNG).

Every figure has axis labels with units, a legend, and a caption line at the bottom
saying the case, the resolution and the models shown. The functions read the
long-format tables of :mod:`verification.cases.base` so that what is plotted is what
is written to CSV.
"""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

__all__ = ["caption_text", "plot_profiles", "plot_gauge", "plot_front", "plot_velocity_profiles",
           "plot_particles", "plot_convergence"]

MODEL_STYLE = {
    "analytic": dict(color="black", linestyle="-", linewidth=1.2),
    "analytic-regularised": dict(color="tab:purple", linestyle="--", linewidth=1.2),
    "data": dict(color="black", linestyle="none", marker="o", markersize=2.5),
    "sw1d": dict(color="tab:blue", linestyle="--", linewidth=1.4),
    "sw1d-exact": dict(color="tab:blue", linestyle="--", linewidth=1.4),
    "sw1d-coussot": dict(color="tab:cyan", linestyle="-.", linewidth=1.4),
    "sph": dict(color="tab:red", linestyle="-", linewidth=1.4),
    "sph-eq12": dict(color="tab:red", linestyle="-", linewidth=1.4),
    "sph-eq14": dict(color="tab:orange", linestyle=":", linewidth=1.6),
    "fipy": dict(color="tab:green", linestyle=":", linewidth=1.6),
    "similarity": dict(color="tab:gray", linestyle="-.", linewidth=1.4),
    "openfoam-ref": dict(color="tab:green", linestyle="-", linewidth=1.6),
    "openfoam-ref-coarse": dict(color="tab:green", linestyle="-", linewidth=0.8, alpha=0.5),
}


OUTSIDE_COLOURS = ("tab:green", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:gray")
"""Colours of the models that are not ours (``score``: an outside code drawn beside ours)."""
_OUTSIDE = {}


def _style(model: str) -> dict:
    """Our models' fixed styles; any other model a fixed colour of its own (thick, solid)."""
    if model in MODEL_STYLE:
        return dict(MODEL_STYLE[model])
    if model not in _OUTSIDE:
        _OUTSIDE[model] = OUTSIDE_COLOURS[len(_OUTSIDE) % len(OUTSIDE_COLOURS)]
    return dict(color=_OUTSIDE[model], linestyle="-", linewidth=1.8)


def caption_text(case: str, resolution: str, models) -> str:
    return f"case {case} | resolution {resolution} | models: {', '.join(models)}"


def _finish(fig, ax, path, caption: str, legend=True):
    if legend and ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.text(0.01, 0.01, caption, fontsize=7, ha="left", va="bottom")
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _models(table):
    seen = []
    for row in table.rows:
        if row[0] not in seen:
            seen.append(row[0])
    return seen


def _curves_by_model_and_time(table):
    """Yield (model, k, t, a, b, label) for each model and each stored time t (index k),
    with the table's last two columns (a, b) as arrays sorted by a (h(x) or u(y) curves);
    ``label`` is the model name on its first curve, None after (one legend entry each)."""
    times = sorted({row[1] for row in table.rows})
    for model in _models(table):
        label = model
        for k, t in enumerate(times):
            rows = table.select(model=model, t=t)
            if not rows:
                continue
            a = np.array([r[2] for r in rows])
            b = np.array([r[3] for r in rows])
            order = np.argsort(a)
            yield model, k, t, a[order], b[order], label
            label = None


def plot_profiles(path, table, caption: str, title: str = "", x_label="x [m]", h_label="h [m]"):
    """Depth profiles h(x) of every model at every stored time (one colour shade per time)."""
    fig, ax = plt.subplots(figsize=(7, 4))
    times = sorted({row[1] for row in table.rows})
    shades = np.linspace(0.35, 1.0, max(len(times), 1))
    for model, k, t, x, h, label in _curves_by_model_and_time(table):
        style_k = dict(_style(model), alpha=float(shades[k]))
        ax.plot(x, h, label=label, **style_k)
    ax.set_xlabel(x_label)
    ax.set_ylabel(h_label)
    ax.set_title(title or f"profiles at t = {', '.join(f'{t:g}' for t in times)}", fontsize=9)
    _finish(fig, ax, path, caption)


def plot_gauge(path, table, gauge: int, caption: str, title: str = ""):
    """Time series h(t) at one gauge for every model (the paper's Fig. 5 layout)."""
    fig, ax = plt.subplots(figsize=(7, 3.6))
    station = None
    for model in _models(table):
        rows = table.select(model=model, gauge=gauge)
        if not rows:
            continue
        station = rows[0][2]
        t = np.array([r[3] for r in rows])
        h = np.array([r[4] for r in rows])
        ax.plot(t, 1e3 * h, label=model, **_style(model))
    ax.set_xlabel("t after gate opening [s]")
    ax.set_ylabel("bed-normal thickness h [mm]")
    ax.set_title(title or f"gauge {gauge + 1} at x = {station:g} m downstream of the gate", fontsize=9)
    _finish(fig, ax, path, caption)


def plot_front(path, table, caption: str, title: str = "front position", loglog=False):
    """Front position x_front(t) for every model."""
    fig, ax = plt.subplots(figsize=(7, 4))
    for model in _models(table):
        rows = table.select(model=model)
        t = np.array([r[1] for r in rows])
        x = np.array([r[2] for r in rows])
        ax.plot(t, x, label=model, **_style(model))
    if loglog:
        ax.set_xscale("log")
        ax.set_yscale("log")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("front position x_front [m]")
    ax.set_title(title, fontsize=9)
    _finish(fig, ax, path, caption)


def plot_velocity_profiles(path, table, caption: str, title: str = "", y_label="y [m]"):
    """Velocity profiles u(y) (u on the horizontal axis, as in channel-flow plots)."""
    fig, ax = plt.subplots(figsize=(6, 4.5))
    times = sorted({row[1] for row in table.rows})
    for model, k, t, y, u, label in _curves_by_model_and_time(table):
        ax.plot(u, y, label=label, **_style(model))
    ax.set_xlabel("u [m/s]")
    ax.set_ylabel(y_label)
    ax.set_title(title or f"velocity profiles at t = {', '.join(f'{t:g}' for t in times)} s",
                 fontsize=9)
    _finish(fig, ax, path, caption)


def plot_particles(path, positions, values, caption: str, colour_label: str, title: str,
                   walls=None, marker_size=None):
    """Particles coloured by a field (paper Figs. 2-4); walls drawn in grey."""
    positions = np.asarray(positions)
    fig, ax = plt.subplots(figsize=(9, 3.2))
    size = marker_size if marker_size is not None else max(0.5, 4000.0 / max(len(positions), 1))
    if walls is not None and len(walls):
        walls = np.asarray(walls)
        ax.scatter(walls[:, 0], walls[:, 1], s=0.3, c="0.5", label="wall particles")
    points = ax.scatter(positions[:, 0], positions[:, 1], c=values, s=size, cmap="viridis",
                        label="fluid particles")
    fig.colorbar(points, ax=ax, label=colour_label, shrink=0.9)
    x_lo, x_hi = positions[:, 0].min(), positions[:, 0].max()
    y_hi = positions[:, 1].max()
    pad = 0.05 * (x_hi - x_lo)
    ax.set_xlim(x_lo - pad, x_hi + pad)
    ax.set_ylim(-0.1 * y_hi, 1.3 * y_hi)
    exaggeration = ((x_hi - x_lo + 2 * pad) / (1.4 * y_hi)) / (6.5 / 2.2)
    ax.set_xlabel("x along the bed [m]")
    ax.set_ylabel("y normal to the bed [m]")
    suffix = f" (vertical scale x{exaggeration:.0f})" if exaggeration > 1.5 else ""
    ax.set_title(title + suffix, fontsize=9)
    _finish(fig, ax, path, caption)


def plot_convergence(path, resolutions, errors, caption: str, label: str, order_guides=(1, 2),
                     x_label="resolution dp [m]"):
    """log-log error vs resolution with reference slopes."""
    fig, ax = plt.subplots(figsize=(5.5, 4))
    resolutions = np.asarray(resolutions, float)
    errors = np.asarray(errors, float)
    ax.loglog(resolutions, errors, "o-", label=label)
    for order in order_guides:
        guide = errors[-1] * (resolutions / resolutions[-1]) ** order
        ax.loglog(resolutions, guide, ":", color="0.5", label=f"order {order}")
    ax.set_xlabel(x_label)
    ax.set_ylabel("relative error [-]")
    _finish(fig, ax, path, caption)
