"""Herschel-Bulkley rheology, exact and Papanastasiou-regularised.

Notation (SI units throughout):

* ``shear_rate``  gamma_dot = sqrt(2 tr(D^2))  [1/s], D the strain-rate tensor (paper eq. 4);
* ``tau_c``       yield stress                 [Pa];
* ``K``           consistency                  [Pa s^n];
* ``n``           flow index                   [-];
* ``B``           Papanastasiou regularisation parameter [s].

Constitutive law (paper eq. 5), where the material yields::

    tau = tau_c + K gamma_dot^n,        eta = tau / gamma_dot = K gamma_dot^(n-1) + tau_c / gamma_dot

Papanastasiou (1987) regularisation (paper eq. 16)::

    eta_B = (K gamma_dot^(n-1) + tau_c / gamma_dot) (1 - exp(-B gamma_dot))
          = (tau_c + K gamma_dot^n) * phi_B(gamma_dot),  phi_B = (1 - exp(-B gamma_dot)) / gamma_dot

and phi_B(0) = B, so eta_B(0) = B tau_c (paper eq. 17), finite.  Writing eta_B as
``stress * phi_B`` with ``phi_B = -expm1(-B gamma_dot)/gamma_dot`` is what makes the
zero-shear limit exact in floating point: no 0/0, no overflow, no warning.

Special cases: Newtonian (tau_c = 0, n = 1, K = mu), Bingham (n = 1, K = plastic
viscosity), power law (tau_c = 0).

The same law is needed inside numba kernels (SPH viscosity pass, shallow-water
friction): :func:`viscosity_scalar` is the ``@njit`` scalar version, and the test
suite checks it against the numpy method :meth:`HerschelBulkley.viscosity`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from .validation import real_number

__all__ = [
    "HerschelBulkley",
    "newtonian",
    "bingham",
    "power_law",
    "viscosity_scalar",
    "stress_scalar",
    "regularisation_factor_scalar",
    "slope_from_percent",
]


def slope_from_percent(percent: float) -> float:
    """Bed angle theta [rad] of a slope given in percent: tan(theta) = percent / 100.

    A flume at 21 % has theta = atan(0.21) = 11.86 deg.
    """
    percent = real_number("slope percent", percent)
    return math.atan(percent / 100.0)


@dataclass(frozen=True)
class HerschelBulkley:
    """Herschel-Bulkley fluid: tau = tau_c + K gamma_dot^n beyond the yield stress.

    Parameters are validated at construction: ``tau_c >= 0``, ``K > 0``, ``n > 0``,
    all finite; anything else raises :class:`ValueError` naming the field and value.
    """

    tau_c: float
    K: float
    n: float

    def __post_init__(self) -> None:
        for name in ("tau_c", "K", "n"):
            object.__setattr__(self, name, real_number(name, getattr(self, name)))
        if self.tau_c < 0.0:
            raise ValueError(f"tau_c (yield stress, Pa) must be >= 0, got {self.tau_c!r}")
        if self.K <= 0.0:
            raise ValueError(f"K (consistency, Pa s^n) must be > 0, got {self.K!r}")
        if self.n <= 0.0:
            raise ValueError(f"n (flow index) must be > 0, got {self.n!r}")

    # ------------------------------------------------------------------ numpy API
    def stress(self, shear_rate):
        """Shear stress magnitude tau = tau_c + K |gamma_dot|^n [Pa] of the yielded material (eq. 5)."""
        rate = np.abs(np.asarray(shear_rate, dtype=float))
        return self.tau_c + self.K * rate**self.n

    def viscosity(self, shear_rate, B: float | None = None):
        """Apparent viscosity [Pa s].

        ``B=None``: the exact HB viscosity, eq. (5), ``tau_c/gamma_dot + K gamma_dot^(n-1)``;
        it is ``inf`` at zero shear rate when ``tau_c > 0`` or ``n < 1`` (returned
        without a warning).

        ``B`` given [s]: Papanastasiou's regularisation, eq. (16), finite everywhere,
        with the limit ``B tau_c`` at zero shear rate (eq. 17).

        With ``tau_c = 0`` there is no yield stress to regularise and ``B`` is not
        applied (eq. 16 taken literally would send a Newtonian viscosity to zero at
        rest): the result is ``K gamma_dot^(n-1)``, i.e. ``K`` for a Newtonian fluid.
        """
        rate = np.abs(np.asarray(shear_rate, dtype=float))
        if B is not None:
            B = real_number("B", B)
            if B <= 0.0:
                raise ValueError(f"B (Papanastasiou parameter, s) must be > 0, got {B!r}")
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            if self.tau_c == 0.0:
                # No yield stress: nothing to regularise, eta = K gamma_dot^(n-1).
                if self.n == 1.0:
                    return np.full(rate.shape, self.K) if rate.shape else self.K
                eta = self.K * rate ** (self.n - 1.0)
                return np.where(rate > 0.0, eta, np.inf if self.n < 1.0 else 0.0)
            stress = self.stress(rate)
            safe_rate = np.where(rate > 0.0, rate, 1.0)
            if B is None:
                return np.where(rate > 0.0, stress / safe_rate, np.inf)
            phi = np.where(rate > 0.0, -np.expm1(-B * safe_rate * (rate > 0.0)) / safe_rate, B)
        return stress * phi

    def max_viscosity(self, B: float) -> float:
        """The paper's maximum regularised viscosity, eq. (17): B tau_c (the zero-shear value).

        For n < 1 eq. (16) rises slightly above B tau_c at small shear rates (by a
        few percent for material A with B = 10 s: 192.5 Pa s at 1e-3 1/s); solvers
        that need a strict bound take the maximum over their own particles.

        For a fluid without yield stress the maximum over the shear rates that matter
        is its zero-shear value: K for Newtonian, inf for a shear-thinning power law
        (n < 1), and 0 for n > 1 (then the maximum is set by the largest shear rate).
        """
        if self.tau_c > 0.0:
            return B * self.tau_c
        return self.K if self.n == 1.0 else (math.inf if self.n < 1.0 else 0.0)

    @property
    def is_newtonian(self) -> bool:
        return self.tau_c == 0.0 and self.n == 1.0


def newtonian(mu: float) -> HerschelBulkley:
    """Newtonian fluid of dynamic viscosity ``mu`` [Pa s] (tau_c = 0, n = 1, K = mu)."""
    return HerschelBulkley(tau_c=0.0, K=mu, n=1.0)


def bingham(tau_c: float, plastic_viscosity: float) -> HerschelBulkley:
    """Bingham fluid (n = 1)."""
    return HerschelBulkley(tau_c=tau_c, K=plastic_viscosity, n=1.0)


def power_law(K: float, n: float) -> HerschelBulkley:
    """Ostwald-de Waele power-law fluid (tau_c = 0)."""
    return HerschelBulkley(tau_c=0.0, K=K, n=n)


# ---------------------------------------------------------------------- numba API
@numba.njit(cache=True, inline="always")
def stress_scalar(shear_rate, tau_c, K, n):
    """Scalar eq. (5) stress tau_c + K |gamma_dot|^n, for numba kernels."""
    return tau_c + K * abs(shear_rate) ** n


@numba.njit(cache=True, inline="always")
def regularisation_factor_scalar(shear_rate, B):
    """phi_B = (1 - exp(-B gamma_dot)) / gamma_dot, with phi_B(0) = B; B = inf gives 1/gamma_dot."""
    rate = abs(shear_rate)
    if math.isinf(B):
        return 1.0 / rate if rate > 0.0 else math.inf
    if rate > 0.0:
        return -math.expm1(-B * rate) / rate
    return B


@numba.njit(cache=True, inline="always")
def viscosity_scalar(shear_rate, tau_c, K, n, B):
    """Scalar regularised HB viscosity, eq. (16), for numba kernels.

    ``eta = (tau_c + K gamma_dot^n) (1 - exp(-B gamma_dot)) / gamma_dot``; at zero
    shear it returns ``B tau_c`` (eq. 17). Without yield stress (``tau_c = 0``) it
    returns ``K gamma_dot^(n-1)`` unregularised, as :meth:`HerschelBulkley.viscosity`.
    Pass ``B = inf`` for the unregularised law (eq. 5).
    """
    rate = abs(shear_rate)
    if tau_c == 0.0:
        if n == 1.0:
            return K
        if rate > 0.0:
            return K * rate ** (n - 1.0)
        return math.inf if n < 1.0 else 0.0
    return stress_scalar(shear_rate, tau_c, K, n) * regularisation_factor_scalar(shear_rate, B)
