"""Agreement figures between a model and a reference (exact solution, data, another model).

All functions are plain numpy. Each case turns their numbers into :class:`Metric` s: a
value, the tolerance the case asserts with its justification, and a pass flag. They
go to ``metrics.json`` and are what ``pytest verification/`` asserts.
"""
import math
from dataclasses import asdict, dataclass

import numpy as np

__all__ = [
    "Metric",
    "relative_l1_error",
    "relative_l2_error",
    "relative_error",
    "max_relative_deviation",
    "arrival_time",
    "observed_order",
    "richardson_limit",
    "front_position",
    "worst",
]


BOUND_KINDS = ("accuracy", "regression")
"""The kinds of tolerance (:attr:`Metric.bound`)."""


@dataclass(frozen=True)
class Metric:
    """One agreement figure: ``value <= tolerance`` (or ``>=`` when ``comparison=">="``,
    e.g. an observed convergence order that must reach a bound).

    ``justification`` says where the tolerance comes from (resolution, expected order
    of convergence, known model differences), ``unit`` is the unit of value/tolerance
    ("-" for relative errors). ``bound`` is the kind of tolerance: ``"accuracy"`` (set by
    an argument that does not use the measured value: round-off, an exact or physical
    bound, an order times the resolution, one cell or particle, a required accuracy) or
    ``"regression"`` (a guard: the value measured on a date, and a margin, stated in the
    justification), so that a reader sees which claims are claims.
    """

    name: str
    value: float
    tolerance: float
    unit: str
    description: str
    justification: str
    asserted: bool = True
    comparison: str = "<="
    bound: str = "accuracy"

    def __post_init__(self):
        if self.comparison not in ("<=", ">="):
            raise ValueError(f"comparison must be '<=' or '>=', got {self.comparison!r}")
        if self.bound not in BOUND_KINDS:
            raise ValueError(f"bound must be one of {BOUND_KINDS}, got {self.bound!r}")

    @property
    def passed(self) -> bool:
        if not math.isfinite(self.value):
            return False
        if self.comparison == ">=":
            return bool(self.value >= self.tolerance)
        return bool(self.value <= self.tolerance)

    def as_dict(self) -> dict:
        out = asdict(self)
        out["value"] = float(self.value) if math.isfinite(self.value) else str(self.value)
        out["passed"] = self.passed
        return out

    def line(self) -> str:
        flag = "ok  " if self.passed else ("FAIL" if self.asserted else "info")
        guard = ", a regression guard" if self.bound == "regression" else ""
        return (f"[{flag}] {self.name}: {self.value:.4g} (must be {self.comparison} "
                f"{self.tolerance:.3g} {self.unit}{guard})"
                f" - {self.description}")


def worst(values) -> float:
    """The largest of ``values``, NaN if any is NaN (or there are none): Python's ``max``
    keeps whichever comes first of NaN and a number, so a metric that could not be
    computed at one gauge or time could vanish behind the others."""
    values = np.asarray(list(values), float)
    if values.size == 0 or np.isnan(values).any():
        return math.nan
    return float(values.max())


def _trapezoid(y, x):
    return float(np.trapezoid(y, x))


def relative_l1_error(x_model, h_model, x_ref, h_ref, refine: int = 0) -> float:
    """int |h_model - h_ref| dx / int |h_ref| dx on the reference abscissae.

    The model profile is linearly interpolated onto the (possibly unequally spaced)
    reference points, zero outside the model's extent (dry bed).

    ``refine`` > 0: the integrals are taken on the reference points plus ``refine`` equally
    spaced ones, the reference linearly interpolated between its points. For a reference
    sampled sparsely where it is linear (Ancey et al.'s profiles give the still reservoir,
    from the back wall to the rarefaction head, by its two end points), the trapezoid rule on
    the reference points alone spreads the model's error at one of them over the whole gap.
    """
    x_ref = np.asarray(x_ref, float)
    h_ref = np.asarray(h_ref, float)
    if refine > 0:
        fine = np.union1d(x_ref, np.linspace(x_ref.min(), x_ref.max(), int(refine)))
        x_ref, h_ref = fine, np.interp(fine, x_ref, h_ref)
    h_on_ref = np.interp(x_ref, np.asarray(x_model, float), np.asarray(h_model, float),
                         left=0.0, right=0.0)
    norm = _trapezoid(np.abs(h_ref), x_ref)
    if norm <= 0.0:
        raise ValueError("reference profile has zero L1 norm")
    return _trapezoid(np.abs(h_on_ref - h_ref), x_ref) / norm


def relative_l2_error(values, reference) -> float:
    """sqrt(sum (v - r)^2 / sum r^2) on common sample points."""
    values = np.asarray(values, float)
    reference = np.asarray(reference, float)
    norm = float(np.sum(reference**2))
    if norm <= 0.0:
        raise ValueError("reference has zero L2 norm")
    return math.sqrt(float(np.sum((values - reference) ** 2)) / norm)


def relative_error(value: float, reference: float) -> float:
    """|value - reference| / |reference|."""
    if reference == 0.0:
        raise ValueError("relative error against a zero reference")
    return abs(value - reference) / abs(reference)


def max_relative_deviation(t_model, x_model, t_ref, x_ref, t_min=-math.inf, t_max=math.inf) -> float:
    """max over reference times in [t_min, t_max] of |x_model(t) - x_ref| / |x_ref|.

    ``x_model`` is linearly interpolated in time onto the reference times.
    """
    t_ref = np.asarray(t_ref, float)
    x_ref = np.asarray(x_ref, float)
    keep = (t_ref >= t_min) & (t_ref <= t_max)
    if not np.any(keep):
        raise ValueError(f"no reference sample between t = {t_min} and {t_max} s")
    x_interp = np.interp(t_ref[keep], np.asarray(t_model, float), np.asarray(x_model, float))
    return float(np.max(np.abs(x_interp - x_ref[keep]) / np.abs(x_ref[keep])))


def arrival_time(times, depths, threshold: float) -> float:
    """First time a gauge depth exceeds ``threshold`` (linear interpolation); nan if never."""
    times = np.asarray(times, float)
    depths = np.asarray(depths, float)
    above = np.nonzero(depths > threshold)[0]
    if above.size == 0:
        return math.nan
    k = above[0]
    if k == 0:
        return float(times[0])
    h0, h1 = depths[k - 1], depths[k]
    return float(times[k - 1] + (threshold - h0) / (h1 - h0) * (times[k] - times[k - 1]))


def front_position(x, h, threshold: float) -> float:
    """Downstream-most position where a profile h(x) exceeds ``threshold``; nan if dry."""
    x = np.asarray(x, float)
    wet = np.nonzero(np.asarray(h, float) > threshold)[0]
    return float(x[wet[-1]]) if wet.size else math.nan


def observed_order(resolutions, errors) -> float:
    """Least-squares slope of log(error) against log(resolution) (dp or dx, not 1/dx)."""
    resolutions = np.log(np.asarray(resolutions, float))
    errors = np.log(np.asarray(errors, float))
    slope, _ = np.polyfit(resolutions, errors, 1)
    return float(slope)


def richardson_limit(values, refinement: float):
    """(order p, limit e_inf) of e(dp) = e_inf + C dp^p from three values, coarsest first,
    each resolution ``refinement`` times finer than the one before (Richardson).

    p = log((e_0 - e_1) / (e_1 - e_2)) / log(refinement) and e_inf = e_2 - (e_1 - e_2) /
    (refinement^p - 1). Raises ValueError unless both differences are positive (the values
    fall monotonically) and refinement > 1.
    """
    e0, e1, e2 = (float(v) for v in values)
    if not refinement > 1.0:
        raise ValueError(f"refinement = {refinement} must be > 1")
    step_coarse, step_fine = e0 - e1, e1 - e2
    if not (step_coarse > 0 and step_fine > 0):
        raise ValueError(f"values {list(values)} do not fall monotonically")
    order = math.log(step_coarse / step_fine) / math.log(refinement)
    limit = e2 - step_fine / (refinement ** order - 1.0) if order > 0 else -math.inf
    return order, limit
