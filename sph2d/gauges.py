"""Gauges on SPH particles: bed-normal layer thickness at stations, front, deposit.

Pure numpy functions of particle positions ``x`` (along the bed, m), ``y`` (normal to
the bed, m, bed surface at ``bed_y``) and the particle spacing ``dp`` (m). They work in
the bed-aligned frame of the sloping cases (x downstream, y normal to the bed).

Layer thickness at a station (what an ultrasonic gauge above the flume sees)
-----------------------------------------------------------------------------
* **window**: the fluid particles with ``|x_i - x_station| <= window / 2``; the default
  window width is ``2 dp`` (about two particle columns: one column alone flickers as
  particles pass, wider windows smear the steep front).
* **free-surface criterion**: sort the window's particles by ``y`` and walk up from the
  bed; the layer is the contiguous stack that starts within ``gap_factor * dp`` of the
  bed and has no vertical gap larger than ``gap_factor * dp`` (default 2.0) between
  successive particles. Detached spray above such a gap is not part of the layer. Each
  particle stands for a ``dp x dp`` cell, so the layer runs from half a spacing below
  the centre of its lowest particle to half a spacing above its top one::

      thickness = y_top - y_bottom + dp          (0 when no stack touches the bed)

  Measuring from the lowest particle, not from the wall line, removes the gap that the
  repulsive wall force keeps between the bed particles and the fluid (measured ~1.7 dp
  to the first fluid row at dp = 3 mm in laigle-a, where counting from the wall line
  would add ~3.5 mm to a 25 mm layer). A layer one particle thick reads ``dp``:
  thickness is quantised at the particle spacing; compare models with that in mind.

Front position
--------------
The downstream end of the main body of fluid: bins of width ``dp`` along x are filled
with the column thickness above; bins with thickness >= ``threshold`` (default one
particle layer) are wet, and wet bins separated by at most ``max_gap_bins`` (default
2) dry bins form one segment. The front is the downstream edge (``x + dp/2`` of its most
downstream particle) of the downstream-most segment that holds at least
``min_fraction`` (default 5 %) of the wet columns' particles and at least
``min_particles`` (default 4): droplets ahead of a dry gap are ignored, and so is a thin residue left behind (e.g. upstream in a reservoir)
when the layer breaks.

Volume front (a definition common to particles and depth profiles)
-------------------------------------------------------------------
:func:`volume_front` gives the x beyond which a fraction ``fraction`` (default 5 %) of
the fluid volume lies. Each particle's volume m_i / rho0 (equal volumes by default) is
spread uniformly over its cell [x_i - dp/2, x_i + dp/2], so the downstream volume

    D(x) = sum_i V_i clip((x_i + dp/2 - x) / dp, 0, 1)

is continuous and piecewise linear in x, and the front x_q solves D(x_q) = q sum_i V_i.
A shallow-water profile is the same thing with cells [x_j - dx/2, x_j + dx/2] of volume
h_j dx, so the one function :func:`downstream_volume_front` serves both models with the
same definition. Unlike the thickness-threshold front it does not depend on whether a
one-particle sheet passes a threshold: a particle moving by dx moves x_q by at most
dx (V_i / sum V) / (local volume per length), so x_q(t) is continuous when the sheet
breaks up. It is not the tip: it measures where the leading ``fraction`` of the mass is.

Deposit
-------
:func:`thickness_profile` gives the layer thickness at stations ``dp`` apart over the
whole extent of the fluid (window 1.5 dp): the final deposit when called on a run at rest.
It is quantised at dp and flickers between columns of a disordered deposit (0.65-1.3 h_c
between neighbouring stations of a 3.5-particle-thick deposit), so a deposit's
thickness is better measured by :func:`volume_thickness_profile`, the volume per unit
length with the volume-front convention (each particle's volume spread over its cell
[x_i - dp/2, x_i + dp/2]) averaged over bins of width ``width`` (default 3 dp)::

    h_bin = (volume inside the bin) / width = (D(x_left) - D(x_right)) / width

the same quantity as a shallow-water cell's h, so the two models' deposits compare on
one definition; the bins' sum times ``width`` is the total volume exactly.

Volume thickness at a station
-----------------------------
:func:`volume_thickness` is the same volume per unit length in one window centred on
each station (default 4 dp wide): a gauge reading that moves continuously as particles
pass (a particle entering the window by dx changes it by dx V_i / (dp window)) instead
of in steps of dp, at the price of seeing the layer's volume, not its free surface
(spray counts, a void does not).
"""
import numpy as np

__all__ = ["layer_thickness", "thickness_profile", "volume_thickness_profile", "volume_thickness", "front_position",
           "volume_front",
           "downstream_volume_front", "DEFAULT_GAP_FACTOR", "DEFAULT_VOLUME_FRACTION"]

DEFAULT_GAP_FACTOR = 2.0
"""A vertical gap larger than this many spacings separates the layer from spray."""


DEFAULT_VOLUME_FRACTION = 0.05
"""The volume front's fraction: x beyond which 5 % of the volume lies (see module doc)."""


def _check(x, y, dp):
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.shape != y.shape or x.ndim != 1:
        raise ValueError(f"x and y must be 1D arrays of equal length, got {x.shape} and {y.shape}")
    if not (np.isfinite(dp) and dp > 0):
        raise ValueError(f"dp must be positive and finite, got {dp!r}")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ValueError("particle positions contain non-finite values")
    return x, y, float(dp)


def _stack_thickness(y_sorted, dp, bed_y, gap_factor):
    """Thickness of the contiguous stack starting at the bed (0 if none touches the bed):
    from half a spacing below its lowest particle to half a spacing above its top one."""
    max_gap = gap_factor * dp
    if y_sorted.size == 0 or y_sorted[0] - bed_y > max_gap:
        return 0.0
    gaps = np.diff(y_sorted)
    breaks = np.nonzero(gaps > max_gap)[0]
    top = y_sorted[breaks[0]] if breaks.size else y_sorted[-1]
    return float(top - y_sorted[0] + dp)


def layer_thickness(x, y, dp, stations, *, window=None, bed_y=0.0,
                    gap_factor=DEFAULT_GAP_FACTOR):
    """Bed-normal thickness [m] of the particle layer below each station (see module doc).

    ``stations`` are x positions [m]; ``window`` [m] defaults to ``2 dp``.
    """
    x, y, dp = _check(x, y, dp)
    window = 2.0 * dp if window is None else float(window)
    if not window > 0:
        raise ValueError(f"window must be positive, got {window!r}")
    stations = np.atleast_1d(np.asarray(stations, dtype=float))
    thickness = np.zeros(stations.shape)
    for k, station in enumerate(stations):
        inside = np.abs(x - station) <= 0.5 * window
        thickness[k] = _stack_thickness(np.sort(y[inside]), dp, bed_y, gap_factor)
    return thickness


def thickness_profile(x, y, dp, *, window=None, bed_y=0.0, gap_factor=DEFAULT_GAP_FACTOR,
                      x_min=None, x_max=None):
    """Layer thickness on stations dp apart: returns (station x [m], thickness [m]).

    Stations are the centres of bins of width dp covering [x_min, x_max] (default: the
    particles' extent); at each, the thickness follows :func:`layer_thickness` with the
    same ``window`` (default 1.5 dp: a station always sees at least one particle column
    of a continuous layer, and only its own column on an aligned lattice).
    """
    x, y, dp = _check(x, y, dp)
    if x.size == 0:
        return np.zeros(0), np.zeros(0)
    window = 1.5 * dp if window is None else float(window)
    x_min = x.min() - 0.5 * dp if x_min is None else float(x_min)
    x_max = x.max() + 0.5 * dp if x_max is None else float(x_max)
    n_bins = max(int(np.ceil((x_max - x_min) / dp)), 1)
    centres = x_min + (np.arange(n_bins) + 0.5) * dp
    order = np.argsort(x, kind="stable")
    x_sorted, y_sorted = x[order], y[order]
    starts = np.searchsorted(x_sorted, centres - 0.5 * window, side="left")
    ends = np.searchsorted(x_sorted, centres + 0.5 * window, side="right")
    thickness = np.zeros(n_bins)
    for k in range(n_bins):
        if ends[k] > starts[k]:
            thickness[k] = _stack_thickness(np.sort(y_sorted[starts[k]:ends[k]]), dp, bed_y, gap_factor)
    return centres, thickness


def front_position(x, y, dp, *, threshold=None, bed_y=0.0, gap_factor=DEFAULT_GAP_FACTOR,
                   max_gap_bins=2, min_fraction=0.05, min_particles=4):
    """Downstream end x [m] of the main body of the particle layer (see module doc).

    ``threshold`` [m] is the least column thickness that counts as wet; default ``dp``
    (one particle layer). Returns nan when there is no fluid.
    """
    x, y, dp = _check(x, y, dp)
    if x.size == 0:
        return float("nan")
    threshold = dp if threshold is None else float(threshold)
    x_min = x.min() - 0.5 * dp
    centres, thickness = thickness_profile(x, y, dp, window=dp, bed_y=bed_y, gap_factor=gap_factor,
                                           x_min=x_min)
    wet = np.nonzero(thickness >= threshold - 1e-12 * dp)[0]
    if wet.size == 0:
        return float("nan")
    index = np.clip(np.floor((x - x_min) / dp).astype(np.int64), 0, centres.size - 1)
    counts = np.bincount(index, minlength=centres.size)
    breaks = np.nonzero(np.diff(wet) - 1 > max_gap_bins)[0]
    segments = np.split(wet, breaks + 1)
    weights = np.array([counts[segment].sum() for segment in segments], dtype=float)
    main = [k for k, w in enumerate(weights)
            if w >= min_fraction * weights.sum() and w >= min_particles]
    if not main:
        main = [int(np.argmax(weights))]
    last = segments[main[-1]][-1]
    return float(x[index == last].max() + 0.5 * dp)


def downstream_volume_front(lower, upper, volume, fraction=DEFAULT_VOLUME_FRACTION):
    """x [m] beyond which ``fraction`` of the total volume lies, volume ``volume[k]`` spread
    uniformly over the interval [lower[k], upper[k]] (see module doc).

    Model-agnostic: particles (``lower, upper = x -+ dp/2``, :func:`volume_front`) or
    finite-volume cells (faces, ``h dx``). Returns nan when the total volume is 0.
    """
    lower = np.asarray(lower, dtype=float).ravel()
    upper = np.asarray(upper, dtype=float).ravel()
    volume = np.asarray(volume, dtype=float).ravel()
    if not (lower.shape == upper.shape == volume.shape):
        raise ValueError(f"lower, upper and volume must have equal lengths, got "
                         f"{lower.shape}, {upper.shape} and {volume.shape}")
    if not (np.all(np.isfinite(lower)) and np.all(np.isfinite(upper)) and np.all(np.isfinite(volume))):
        raise ValueError("lower, upper and volume must be finite")
    if np.any(upper <= lower):
        raise ValueError("every interval needs upper > lower")
    if np.any(volume < 0.0):
        raise ValueError("volumes must be >= 0")
    if not (0.0 < fraction < 1.0):
        raise ValueError(f"fraction must lie in (0, 1), got {fraction!r}")
    total = float(volume.sum())
    if total <= 0.0:
        return float("nan")
    density = volume / (upper - lower)                 # volume per unit x of each interval
    edges = np.concatenate([lower, upper])
    change = np.concatenate([density, -density])       # d(line density)/dx steps at the edges
    order = np.argsort(edges, kind="stable")
    edges, change = edges[order], change[order]
    line_density = np.cumsum(change)[:-1]              # on [edges[k], edges[k + 1])
    segment_volume = line_density * np.diff(edges)
    downstream = np.concatenate([np.cumsum(segment_volume[::-1])[::-1], [0.0]])   # D(edges[k])
    target = fraction * total
    k = int(np.nonzero(downstream >= target)[0][-1])  # D(edges[k]) >= target > D(edges[k + 1])
    if k >= line_density.size or line_density[k] <= 0.0:
        return float(edges[k])
    return float(edges[k] + (downstream[k] - target) / line_density[k])


def volume_front(x, dp, fraction=DEFAULT_VOLUME_FRACTION, *, volume=None):
    """x [m] beyond which ``fraction`` of the particles' volume lies (see module doc).

    ``x`` [m] particle positions along the bed, ``dp`` [m] the spacing (each particle's
    volume is spread over [x - dp/2, x + dp/2]), ``volume`` [m^2] per particle (default:
    equal, e.g. m_i / rho0 on a uniform lattice). Returns nan when there is no fluid.
    """
    x = np.asarray(x, dtype=float)
    if x.ndim != 1:
        raise ValueError(f"x must be a 1D array, got shape {x.shape}")
    if not (np.isfinite(dp) and dp > 0):
        raise ValueError(f"dp must be positive and finite, got {dp!r}")
    if x.size == 0:
        return float("nan")
    volume = np.ones(x.size) if volume is None else np.asarray(volume, dtype=float)
    if volume.shape != x.shape:
        raise ValueError(f"volume must have the shape of x {x.shape}, got {volume.shape}")
    return downstream_volume_front(x - 0.5 * dp, x + 0.5 * dp, volume, fraction)


def volume_thickness_profile(x, dp, *, width=None, volume=None, x_min=None, x_max=None):
    """Volume per unit bed length on bins of width ``width``: (bin centres [m], h [m]).

    ``x`` [m] particle positions along the bed, ``dp`` [m] the spacing (each particle's
    volume ``volume[i]`` [m^2], default dp^2, is spread over [x_i - dp/2, x_i + dp/2]);
    ``width`` [m] defaults to 3 dp; the bins cover [x_min, x_max] (default: the
    particles' cells). See the module doc. sum(h) * width equals the total volume when
    the bins cover every particle's cell.
    """
    x = np.asarray(x, dtype=float)
    if x.ndim != 1:
        raise ValueError(f"x must be a 1D array, got shape {x.shape}")
    if not (np.isfinite(dp) and dp > 0):
        raise ValueError(f"dp must be positive and finite, got {dp!r}")
    if not np.all(np.isfinite(x)):
        raise ValueError("x must be finite")
    width = 3.0 * dp if width is None else float(width)
    if not (np.isfinite(width) and width > 0):
        raise ValueError(f"width must be positive and finite, got {width!r}")
    volume = np.full(x.size, dp * dp) if volume is None else np.asarray(volume, dtype=float)
    if volume.shape != x.shape:
        raise ValueError(f"volume must have the shape of x {x.shape}, got {volume.shape}")
    if x.size == 0:
        return np.zeros(0), np.zeros(0)
    x_min = x.min() - 0.5 * dp if x_min is None else float(x_min)
    x_max = x.max() + 0.5 * dp if x_max is None else float(x_max)
    n_bins = max(int(np.ceil((x_max - x_min) / width - 1e-9)), 1)
    edges = x_min + np.arange(n_bins + 1) * width
    # volume of each particle's cell inside each bin (bins x particles, fine for 1e4 x 1e3)
    lower = np.maximum(edges[:-1, None], (x - 0.5 * dp)[None, :])
    upper = np.minimum(edges[1:, None], (x + 0.5 * dp)[None, :])
    inside = np.clip(upper - lower, 0.0, None) / dp
    return 0.5 * (edges[:-1] + edges[1:]), inside @ volume / width


def volume_thickness(x, dp, stations, *, window=None, volume=None):
    """Volume per unit bed length [m] in a window of width ``window`` (default 4 dp) centred
    on each station (see the module doc): the volume-front convention, each particle's
    volume ``volume[i]`` [m^2] (default dp^2) spread over [x_i - dp/2, x_i + dp/2]."""
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or not np.all(np.isfinite(x)):
        raise ValueError("x must be a finite 1D array")
    if not (np.isfinite(dp) and dp > 0):
        raise ValueError(f"dp must be positive and finite, got {dp!r}")
    window = 4.0 * dp if window is None else float(window)
    if not (np.isfinite(window) and window > 0):
        raise ValueError(f"window must be positive and finite, got {window!r}")
    volume = np.full(x.size, dp * dp) if volume is None else np.asarray(volume, dtype=float)
    if volume.shape != x.shape:
        raise ValueError(f"volume must have the shape of x {x.shape}, got {volume.shape}")
    stations = np.atleast_1d(np.asarray(stations, dtype=float))
    lower = np.maximum((stations - 0.5 * window)[:, None], (x - 0.5 * dp)[None, :])
    upper = np.minimum((stations + 0.5 * window)[:, None], (x + 0.5 * dp)[None, :])
    return np.clip(upper - lower, 0.0, None) / dp @ volume / window
