"""Smoothing kernels in 2D: a small registry so that every test loops over all of them.

A kernel is ``W(r, h) = sigma / h^2 * w(q)`` with ``q = r / h`` and compact support
``q < 2`` (support radius ``2 h``). The SPH sums use its gradient with respect to the
position of particle i,

    grad_i W_ij = dW/dr (r_ij / |r_ij|) = F(r, h) r_ij,     F = (dW/dr) / r,

where ``r_ij = r_i - r_j``. Storing ``F`` (finite at r = 0 for every kernel here) makes
``grad_i W_ij = -grad_j W_ij`` exact by construction: it is the same number times
``r_ij`` or ``r_ji = -r_ij``.

Entries:

* ``wendland_c2`` (default, as in the paper's code family; Wendland 1995,
  Dehnen & Aly 2012): ``w = (1 - q/2)^4 (2 q + 1)``, ``sigma = 7 / (4 pi)``;
* ``cubic_spline`` (Monaghan & Lattanzio 1985): ``w = 1 - 1.5 q^2 + 0.75 q^3`` for
  ``q < 1``, ``0.25 (2 - q)^3`` for ``1 <= q < 2``, ``sigma = 10 / (7 pi)``;
* ``wendland_c4`` (Wendland 1995, Dehnen & Aly 2012):
  ``w = (1 - q/2)^6 (35/12 q^2 + 3 q + 1)``, ``sigma = 9 / (4 pi)``. At the same h it
  is more peaked than C2: its second moment ``int r^2 W dA`` is 0.424 h^2 against C2's
  0.556 h^2 (the cubic spline's 0.633 h^2), so it smooths a field over a narrower width,
  and the smoothing error of a sheared layer, which goes as that moment times the
  field's curvature, is ~24 % smaller (``poiseuille-hb``'s default since 2026-12-23;
  measured in the model guide, section 5).

The paper does not name its kernel (it asks only for a bell-shaped, even kernel of compact
support, eqs. 7-10), so none of these is a departure; the cases choose one by name.

Inside numba the kernel is selected by its integer ``code`` (a branch the CPU predicts
perfectly); the Python registry :data:`KERNELS` maps names to :class:`Kernel` entries.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

__all__ = ["Kernel", "KERNELS", "get_kernel", "kernel_value", "kernel_gradient_factor"]

WENDLAND_C2 = 0
CUBIC_SPLINE = 1
WENDLAND_C4 = 2

_SIGMA_WENDLAND_C2 = 7.0 / (4.0 * math.pi)
_SIGMA_CUBIC_SPLINE = 10.0 / (7.0 * math.pi)
_SIGMA_WENDLAND_C4 = 9.0 / (4.0 * math.pi)


@numba.njit(cache=True, inline="always")
def kernel_value(r, h, code):
    """W(r, h) [1/m^2] of the kernel with integer ``code``; zero beyond r = 2 h."""
    q = r / h
    if q >= 2.0:
        return 0.0
    if code == WENDLAND_C2:
        a = 1.0 - 0.5 * q
        return _SIGMA_WENDLAND_C2 / (h * h) * a * a * a * a * (2.0 * q + 1.0)
    if code == WENDLAND_C4:
        a = 1.0 - 0.5 * q
        a3 = a * a * a
        return _SIGMA_WENDLAND_C4 / (h * h) * a3 * a3 * (35.0 / 12.0 * q * q + 3.0 * q + 1.0)
    if q < 1.0:
        return _SIGMA_CUBIC_SPLINE / (h * h) * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
    b = 2.0 - q
    return _SIGMA_CUBIC_SPLINE / (h * h) * 0.25 * b * b * b


@numba.njit(cache=True, inline="always")
def kernel_gradient_factor(r, h, code):
    """F = (dW/dr) / r [1/m^4], so that grad_i W_ij = F r_ij; zero beyond r = 2 h.

    Wendland C2: dW/dq = -5 q sigma (1 - q/2)^3 / h^2, hence F = -5 sigma (1 - q/2)^3 / h^4.
    Cubic spline: dW/dq = sigma (-3 q + 2.25 q^2) / h^2 (q < 1), -0.75 sigma (2 - q)^2 / h^2.
    """
    q = r / h
    if q >= 2.0:
        return 0.0
    h4 = h * h * h * h
    if code == WENDLAND_C2:
        a = 1.0 - 0.5 * q
        return -5.0 * _SIGMA_WENDLAND_C2 * a * a * a / h4
    if code == WENDLAND_C4:
        a = 1.0 - 0.5 * q
        return -14.0 / 3.0 * _SIGMA_WENDLAND_C4 * a * a * a * a * a * (1.0 + 2.5 * q) / h4
    if q < 1.0:
        return _SIGMA_CUBIC_SPLINE * (-3.0 + 2.25 * q) / h4
    b = 2.0 - q
    return -0.75 * _SIGMA_CUBIC_SPLINE * b * b / (q * h4)


@dataclass(frozen=True)
class Kernel:
    """Registry entry: a name, the numba ``code`` and the support radius in units of h."""

    name: str
    code: int
    support_factor: float = 2.0

    def support_radius(self, h: float) -> float:
        """Radius [m] beyond which W vanishes: ``support_factor * h``."""
        return self.support_factor * h

    def value(self, r, h):
        """Vectorised W(r, h) [1/m^2] (numpy; for tests and plots)."""
        r = np.asarray(r, dtype=float)
        return np.vectorize(lambda s: kernel_value(s, h, self.code), otypes=[float])(r)

    def gradient_factor(self, r, h):
        """Vectorised F = (dW/dr)/r [1/m^4] (numpy; for tests)."""
        r = np.asarray(r, dtype=float)
        return np.vectorize(lambda s: kernel_gradient_factor(s, h, self.code), otypes=[float])(r)


KERNELS: dict[str, Kernel] = {
    "wendland_c2": Kernel("wendland_c2", WENDLAND_C2),
    "cubic_spline": Kernel("cubic_spline", CUBIC_SPLINE),
    "wendland_c4": Kernel("wendland_c4", WENDLAND_C4),
}


def get_kernel(name: str) -> Kernel:
    """Registry lookup with a clear error naming the known kernels."""
    try:
        return KERNELS[name]
    except KeyError:
        raise ValueError(f"kernel must be one of {sorted(KERNELS)}, got {name!r}") from None
