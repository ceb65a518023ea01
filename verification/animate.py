"""``python -m verification animate DIR``: the SPH particle frames of a run as a movie.

Reads ``DIR/snapshots/LABEL/frame_*.npz`` (written by ``run`` every
``[output] snapshot_interval`` of simulated time), draws the boundary particles (the
flume) in grey and the fluid particles coloured by a field with one fixed colour scale
for the whole movie, and writes an MP4 when ffmpeg is installed, else a GIF (Pillow,
which matplotlib already needs).
"""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

__all__ = ["animate", "FIELDS", "frame_files"]

FIELDS = {
    "speed": ("|v| [m/s]", lambda s: np.hypot(s["velocities"][:, 0], s["velocities"][:, 1])),
    "vx": ("v_x (along the bed) [m/s]", lambda s: s["velocities"][:, 0]),
    "vy": ("v_y (bed-normal) [m/s]", lambda s: s["velocities"][:, 1]),
    "pressure": ("pressure p [Pa]", lambda s: s["pressure"]),
    "density": ("density [kg/m3]", lambda s: s["density"]),
    "viscosity": ("apparent viscosity eta [Pa s]", lambda s: s["viscosity"]),
    "shear_rate": ("shear rate [1/s]", lambda s: s["shear_rate"]),
}
"""Colour fields: name -> (label with unit, snapshot -> values)."""


def frame_files(folder: Path, model: str | None = None) -> tuple[str, list]:
    """(label, sorted frame paths) of the SPH run ``model`` in a run folder."""
    root = Path(folder) / "snapshots"
    labels = sorted(p.name for p in root.iterdir() if p.is_dir() and any(p.glob("frame_*.npz"))) \
        if root.is_dir() else []
    if not labels:
        raise ValueError(f"{str(folder)!r} has no SPH frames (snapshots/*/frame_*.npz); run a case "
                         "with an SPH model and [output] snapshot_interval > 0 first")
    if model is None:
        if len(labels) > 1:
            raise ValueError(f"{str(folder)!r} holds several SPH runs {labels}; choose one with --model")
        model = labels[0]
    if model not in labels:
        raise ValueError(f"no frames for model {model!r} in {str(folder)!r}; available: {labels}")
    return model, sorted((root / model).glob("frame_*.npz"))


def _caption(folder: Path, label: str) -> str:
    import json

    case_json = Path(folder) / "case.json"
    name, dp = "?", None
    if case_json.is_file():
        data = json.loads(case_json.read_text())
        name, dp = data.get("case", "?"), data.get("parameters", {}).get("dp")
    resolution = f"dp = {1e3 * dp:g} mm" if dp else "dp = ?"
    return f"case {name} | {resolution} | model: {label}"


def animate(folder, field: str = "speed", model: str | None = None, fmt: str | None = None,
            out=None, fps: int = 10) -> Path:
    """Render the frames of ``folder`` to ``out`` (default ``FOLDER/animation_LABEL_FIELD.EXT``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import animation

    if field not in FIELDS:
        raise ValueError(f"unknown field {field!r}; fields: {', '.join(FIELDS)}")
    if not (isinstance(fps, int) and 1 <= fps <= 120):
        raise ValueError(f"fps must be an integer in [1, 120], got {fps!r}")
    folder = Path(folder)
    label, paths = frame_files(folder, model)
    if fmt is None:
        fmt = "mp4" if shutil.which("ffmpeg") else "gif"
    if fmt == "mp4" and not shutil.which("ffmpeg"):
        raise ValueError("--format mp4 needs ffmpeg on the PATH; use --format gif")
    out = Path(out) if out else folder / f"animation_{label}_{field}.{fmt}"
    colour_label, values_of = FIELDS[field]
    frames = []
    for path in paths:
        with np.load(path) as data:
            frames.append({k: data[k] for k in data.files})
    values = [values_of(f) for f in frames]
    low = min(float(np.min(v)) for v in values)
    high = max(float(np.max(v)) for v in values)
    fluid_points = np.concatenate([f["positions"] for f in frames])
    walls = frames[0]["wall_positions"]
    (x0, y0), (x1, y1) = fluid_points.min(axis=0), fluid_points.max(axis=0)
    margin_x = 0.05 * (x1 - x0) + 1e-9
    x0, x1 = x0 - margin_x, x1 + margin_x
    y0 = min(y0, walls[:, 1].min()) - 0.05 * (y1 - y0)
    y1 = y1 + 0.1 * (y1 - y0)
    # thin layers on long flumes: exaggerate the vertical so that the plot is ~1:4
    exaggeration = max(1.0, round((x1 - x0) / max(y1 - y0, 1e-9) / 4.0))
    fig, ax = plt.subplots(figsize=(11, 4.2), constrained_layout=True)
    near = (walls[:, 0] >= x0) & (walls[:, 0] <= x1) & (walls[:, 1] >= y0) & (walls[:, 1] <= y1)
    ax.scatter(walls[near, 0], walls[near, 1], s=1, c="0.5", label="boundary particles (flume)")
    fluid = ax.scatter(frames[0]["positions"][:, 0], frames[0]["positions"][:, 1], s=3, c=values[0],
                       cmap="viridis", vmin=low, vmax=high, label="mud (SPH particles)")
    fig.colorbar(fluid, ax=ax, label=colour_label, shrink=0.9)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect(exaggeration)
    ax.set_xlabel("x along the bed [m]")
    ax.set_ylabel("y normal to the bed [m]" + (f"\n(vertical x{exaggeration:g})" if exaggeration > 1 else ""))
    ax.legend(loc="upper right", fontsize="small", markerscale=4)
    title = ax.set_title("")
    caption = _caption(folder, label)

    def draw(k):
        fluid.set_offsets(frames[k]["positions"])
        fluid.set_array(values[k])
        title.set_text(f"{caption} | t = {float(frames[k]['time']):.3f} s")
        return fluid, title

    movie = animation.FuncAnimation(fig, draw, frames=len(frames), blit=False)
    writer = animation.FFMpegWriter(fps=fps) if fmt == "mp4" else animation.PillowWriter(fps=fps)
    movie.save(out, writer=writer, dpi=90)
    plt.close(fig)
    return out
