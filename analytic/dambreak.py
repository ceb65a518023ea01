"""Exact frictionless dam-break solutions of the 1D shallow-water (Saint-Venant) equations.

* Ritter (1892): horizontal dry bed. Dam at x = 0, reservoir of depth h0 at x < 0,
  released at t = 0. With c0 = sqrt(g h0), a centred rarefaction fills
  -c0 t <= x <= 2 c0 t::

      h = (2 c0 - x/t)^2 / (9 g),      u = 2/3 (x/t + c0),

  h = h0, u = 0 upstream and a dry bed (h = 0) beyond the front x_f = 2 c0 t.

* Stoker (1957): horizontal wet bed, depth h_left at x < 0, h_right > 0 at x > 0. A
  rarefaction travels left, a shock right; between them a uniform state (h_m, u_m).
  Along the rarefaction's right-going characteristic, u_m = 2 (c_left - c_m); across
  the shock (speed s) the Rankine-Hugoniot conditions::

      s (h_m - h_right) = h_m u_m,                                  (mass)
      s h_m u_m = h_m u_m^2 + g (h_m^2 - h_right^2) / 2,            (momentum)

  give u_m = (h_m - h_right) sqrt(g (h_m + h_right) / (2 h_m h_right)). Equating the two
  expressions for u_m fixes h_m in (h_right, h_left) (scipy brentq); then
  s = h_m u_m / (h_m - h_right).

* Ancey, Iverson, Rentschler & Denlinger (2008), Water Resour. Res. 44, W01430: dam
  break of a triangular reservoir (free surface at rest) on a slope theta. In their
  scalings (``muddy_data/ancey2008_ideal_dambreak_slope/SOURCE.md``) the
  dimensionless equations are h_t + (hu)_x = 0, u_t + u u_x + h_x = 1, and the dry front
  is at x = 2t + t^2/2. The scales: L the along-slope reservoir length, H = L tan(theta),
  T = sqrt(L / (g sin(theta))), U = sqrt(g H cos(theta)) = L/T.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np
from scipy import optimize

import muddy_data

from . import validation as check

__all__ = [
    "ritter_depth",
    "ritter_velocity",
    "StokerSolution",
    "stoker_solution",
    "stoker_depth",
    "stoker_velocity",
    "AnceyScales",
    "ancey_scales",
    "ancey_front_position",
    "AnceyProfile",
    "load_ancey2008_profiles",
    "ANCEY2008_RELATIVE_PATH",
]


# ------------------------------------------------------------------------- Ritter
def _ritter_checked(x, t, h0, g):
    return (
        check.finite_array("x", x),
        check.non_negative("t", t),
        check.positive("h0", h0),
        check.positive("g", g),
    )


def ritter_depth(x, t, *, h0, g=9.81):
    """Depth h(x, t) [m] of the Ritter dry-bed dam break (module docstring); t = 0 is the step."""
    x, t, h0, g = _ritter_checked(x, t, h0, g)
    if t == 0.0:
        return np.where(x < 0.0, h0, 0.0)[()]
    celerity = math.sqrt(g * h0)
    similarity = x / t
    fan = (2.0 * celerity - similarity) ** 2 / (9.0 * g)
    depth = np.where(similarity < -celerity, h0, np.where(similarity < 2.0 * celerity, fan, 0.0))
    return depth[()]


def ritter_velocity(x, t, *, h0, g=9.81):
    """Velocity u(x, t) [m/s] of the Ritter dam break: 2/3 (x/t + c0) in the fan, 0 elsewhere.

    The dry bed beyond the front x_f = 2 c0 t carries no fluid; its velocity is set to 0.
    """
    x, t, h0, g = _ritter_checked(x, t, h0, g)
    if t == 0.0:
        return np.zeros_like(x)[()]
    celerity = math.sqrt(g * h0)
    similarity = x / t
    in_fan = (similarity >= -celerity) & (similarity < 2.0 * celerity)
    return np.where(in_fan, 2.0 / 3.0 * (similarity + celerity), 0.0)[()]


# ------------------------------------------------------------------------- Stoker
@dataclass(frozen=True)
class StokerSolution:
    """The wet-bed dam break's constant states and wave speeds (SI units).

    Waves: rarefaction from x/t = -c_left (head) to x/t = u_middle - c_middle (tail);
    middle state (h_middle, u_middle); shock at x/t = shock_speed.
    """

    h_left: float
    h_right: float
    g: float
    h_middle: float
    u_middle: float
    shock_speed: float

    @property
    def rarefaction_head_speed(self) -> float:
        return -math.sqrt(self.g * self.h_left)

    @property
    def rarefaction_tail_speed(self) -> float:
        return self.u_middle - math.sqrt(self.g * self.h_middle)


def stoker_solution(*, h_left, h_right, g=9.81) -> StokerSolution:
    """Solve the Stoker wet-bed dam break for its middle state and shock speed.

    Requires h_left > h_right > 0 (the dry bed h_right = 0 is :func:`ritter_depth`).
    """
    h_left = check.positive("h_left", h_left)
    h_right = check.positive("h_right", h_right)
    g = check.positive("g", g)
    if not h_left > h_right:
        raise ValueError(f"h_left must exceed h_right, got h_left={h_left!r}, h_right={h_right!r}")

    def rarefaction_minus_shock(h_middle):
        u_rarefaction = 2.0 * (math.sqrt(g * h_left) - math.sqrt(g * h_middle))
        u_shock = (h_middle - h_right) * math.sqrt(g * (h_middle + h_right) / (2.0 * h_middle * h_right))
        return u_rarefaction - u_shock

    # positive at h_right (no shock, rarefaction speed > 0), negative at h_left
    h_middle = optimize.brentq(rarefaction_minus_shock, h_right, h_left, xtol=1e-15 * h_left, rtol=1e-15)
    u_middle = 2.0 * (math.sqrt(g * h_left) - math.sqrt(g * h_middle))
    shock_speed = h_middle * u_middle / (h_middle - h_right)
    return StokerSolution(h_left, h_right, g, h_middle, u_middle, shock_speed)


def _stoker_fields(x, t, h_left, h_right, g):
    x = check.finite_array("x", x)
    t = check.non_negative("t", t)
    solution = stoker_solution(h_left=h_left, h_right=h_right, g=g)
    if t == 0.0:
        return x, np.where(x < 0.0, solution.h_left, solution.h_right), np.zeros_like(x)
    similarity = x / t
    c_left = math.sqrt(solution.g * solution.h_left)
    fan_depth = (2.0 * c_left - similarity) ** 2 / (9.0 * solution.g)
    fan_velocity = 2.0 / 3.0 * (similarity + c_left)
    regions = [
        similarity < solution.rarefaction_head_speed,
        similarity < solution.rarefaction_tail_speed,
        similarity < solution.shock_speed,
    ]
    depth = np.select(regions, [solution.h_left, fan_depth, solution.h_middle], solution.h_right)
    velocity = np.select(regions, [0.0, fan_velocity, solution.u_middle], 0.0)
    return x, depth, velocity


def stoker_depth(x, t, *, h_left, h_right, g=9.81):
    """Depth h(x, t) [m] of the Stoker wet-bed dam break, dam at x = 0 (module docstring)."""
    return _stoker_fields(x, t, h_left, h_right, g)[1][()]


def stoker_velocity(x, t, *, h_left, h_right, g=9.81):
    """Velocity u(x, t) [m/s] of the Stoker wet-bed dam break."""
    return _stoker_fields(x, t, h_left, h_right, g)[2][()]


# ----------------------------------------------------------- Ancey et al. (2008)
class AnceyScales(NamedTuple):
    """Scales of the Ancey et al. (2008) problem (SI); unpacks as ``L, H, T, U``."""

    length: float  # L [m], along-slope reservoir length
    depth: float  # H = L tan(theta) [m]
    time: float  # T = sqrt(L / (g sin(theta))) [s]
    velocity: float  # U = L / T [m/s]


def ancey_scales(reservoir_length, slope, g=9.81) -> AnceyScales:
    """L = reservoir_length (along the slope), H = L tan(theta), T = sqrt(L/(g sin(theta))), U = L/T.

    U = sqrt(g L sin(theta)) = sqrt(g H cos(theta)) (SOURCE.md of the data set).
    """
    length = check.positive("reservoir_length", reservoir_length)
    slope = check.bed_angle("slope", slope)
    g = check.positive("g", g)
    if slope == 0.0:
        raise ValueError("slope must be > 0 for the Ancey et al. (2008) scales, got 0.0")
    time = math.sqrt(length / (g * math.sin(slope)))
    return AnceyScales(length=length, depth=length * math.tan(slope), time=time, velocity=length / time)


def ancey_front_position(t, *, scales: AnceyScales | None = None):
    """Dry front of the frictionless dam break on a slope: x_f = 2t + t^2/2 (Ancey et al. 2008).

    Dimensionless by default. With ``scales`` (from :func:`ancey_scales`) t is in seconds
    and x_f in metres from the dam: x_f = L (2 t/T + (t/T)^2 / 2) = 2 U t + g sin(theta) t^2/2.
    """
    t = check.non_negative_array("t", t)
    if scales is None:
        return (2.0 * t + 0.5 * t**2)[()]
    if not isinstance(scales, AnceyScales):
        raise ValueError(f"scales must be an AnceyScales (see ancey_scales), got {scales!r}")
    tau = t / scales.time
    return (scales.length * (2.0 * tau + 0.5 * tau**2))[()]


@dataclass(frozen=True)
class AnceyProfile:
    """One dimensionless Ancey et al. (2008) profile: depth h at along-slope positions x, time t."""

    time: float
    x: np.ndarray
    h: np.ndarray

    @property
    def mass(self) -> float:
        """Trapezoid integral of h over x (the initial reservoir holds 1/2)."""
        return float(np.trapezoid(self.h, self.x))

    @property
    def front(self) -> float:
        return float(self.x[-1])


#: The data set (a folder of the ``muddy_data`` package) and its file of profiles.
ANCEY2008_DATASET = "ancey2008_ideal_dambreak_slope"
ANCEY2008_FILE = "ancey2008_profiles_long.csv"
#: Where the file lies under ``$MUDDY_SHARED_DIR`` when that override is set.
ANCEY2008_RELATIVE_PATH = Path("data") / ANCEY2008_DATASET / ANCEY2008_FILE


def load_ancey2008_profiles(path=None) -> dict[float, AnceyProfile]:
    """Read the Ancey et al. (2008) exact profiles, {t: AnceyProfile}, dimensionless.

    ``path`` defaults to the copy shipped in the ``muddy_data`` package
    (``ancey2008_ideal_dambreak_slope/ancey2008_profiles_long.csv``, or the same file
    under ``$MUDDY_SHARED_DIR/data/`` when that variable is set; a missing or corrupted
    file raises ``muddy_data.DataFileError``). For t <= 1 the files omit the
    undisturbed part of the reservoir behind the rarefaction head, h = 1 + x for
    -1 <= x <= x_head = (1 - t/2)^2 - 1 (SOURCE.md); it is added here as its two end points
    (the wedge is linear, so the trapezoid rule integrates it exactly).
    """
    text = (muddy_data.read_text(ANCEY2008_DATASET, ANCEY2008_FILE) if path is None
            else Path(path).read_text(encoding="utf-8"))
    columns: dict[float, list[tuple[float, float]]] = {}
    for row in muddy_data.csv_rows(text):
        columns.setdefault(float(row["t"]), []).append((float(row["x"]), float(row["h"])))
    profiles = {}
    for time, points in sorted(columns.items()):
        x, h = np.array(points).T
        head = (1.0 - 0.5 * time) ** 2 - 1.0
        if time <= 1.0 and head < x[0]:
            x = np.concatenate([[-1.0, head], x])
            h = np.concatenate([[0.0, 1.0 + head], h])
        profiles[time] = AnceyProfile(time=time, x=x, h=h)
    return profiles
