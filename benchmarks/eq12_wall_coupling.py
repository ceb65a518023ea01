"""Why the eq. (12) front sheet of laigle-a slides: stand-off and wall coupling of one particle.

A lone fluid particle (mass rho dp^2) at height d above the flume bed feels

* eq. (18)'s repulsion (:func:`sph2d.boundaries.monaghan_kajtar_shape`, K_b / beta, mass
  ratio 2 m_w / (m_i + m_w), as in :func:`sph2d.boundaries.wall_forces`) from the bed's
  boundary particles; it floats where that balances g cos(theta) (its stand-off);
* eq. (12)'s Cleary wall term when it slides at u over the resting bed,
  a_x = sum_w m_w 8 eta / (rho rho0) (v_iw . r_iw) / (r^2 + 0.01 h^2) F(r) x_iw
  (times the Morris factor for rows below the no-slip surface). Its resistance per bed
  length, one particle per dp, is -rho a_x dp; the printed *coupling* is that divided by
  eta u / d, the wall stress of a linear velocity profile from the bed line (1 = the
  wall passes the stress of the shear it sees; a wall that passes 0.2 of it lets a
  sheet slide).

Pure numpy over the bed's particles (Wendland C2, h = 1.3 dp, the case's defaults); no
simulation.  Usage: ``PYTHONPATH=. python benchmarks/eq12_wall_coupling.py``.
"""
import math

import numpy as np
from scipy.optimize import brentq

from sph2d.boundaries import monaghan_kajtar_shape
from sph2d.kernels import get_kernel

GRAVITY = 9.81
THETA = math.atan(0.21)
RHO = 1410.0
BETA = 3.0
KERNEL = get_kernel("wendland_c2")


def bed(dp, layers, spacing):
    """(x, y, volume) of the bed rows of :func:`verification.cases.flume.bed_rows` near x = 0."""
    xs = np.arange(-40, 41) * dp / BETA
    rows = [(xs, np.full_like(xs, -k * spacing)) for k in range(layers)]
    volume = dp * dp / BETA if layers == 1 else dp / BETA * spacing
    return np.concatenate([r[0] for r in rows]), np.concatenate([r[1] for r in rows]), volume


def repulsion(d, dp, layers, spacing, boundary_stiffness):
    """Bed-normal acceleration [m/s^2] of eq. (18) on a particle at height d."""
    h = 1.3 * dp
    x, y, volume = bed(dp, layers, spacing)
    rx, ry = -x, d - y
    r = np.hypot(rx, ry)
    shape = np.array([monaghan_kajtar_shape(q) for q in r / h])
    mass_ratio = 2.0 * volume / (dp * dp + volume)
    return float(np.sum(boundary_stiffness / BETA * shape / r ** 2 * mass_ratio * ry))


def coupling(d, dp, layers, spacing):
    """Eq. (12) wall resistance on a particle sliding at height d, / (eta u / d)."""
    h = 1.3 * dp
    x, y, volume = bed(dp, layers, spacing)
    rx, ry = -x, d - y
    r2 = rx ** 2 + ry ** 2
    factor = np.where(y < 0.0, np.minimum(1.0 - y / d, 4.0), 1.0)     # Morris, surface y = 0
    f = KERNEL.gradient_factor(np.sqrt(r2), h)
    a_x_per_eta_u = np.sum(RHO * volume * 8.0 / RHO ** 2 * factor * rx / (r2 + 0.01 * h * h) * f * rx)
    return float(-RHO * dp * a_x_per_eta_u * d)


def stand_off(dp, layers, spacing, boundary_stiffness):
    weight = GRAVITY * math.cos(THETA)
    return brentq(lambda d: repulsion(d * dp, dp, layers, spacing, boundary_stiffness) - weight, 0.2, 1.99)


def main():
    k_b = GRAVITY * 0.14             # the case's K_b = g H_v
    print("coupling of eq. (12)'s wall term vs height d (dp = 8 mm):")
    for d in (0.5, 0.75, 1.0, 1.25, 1.5, 1.75):
        dp = 0.008
        print(f"  d = {d:4.2f} dp: line {coupling(d * dp, dp, 1, dp / 3):.3f}, "
              f"3 rows @ dp/3 {coupling(d * dp, dp, 3, dp / 3):.3f}, "
              f"3 rows @ dp {coupling(d * dp, dp, 3, dp):.3f}")
    print("lone-particle stand-off (eq. 18 = g cos theta) and the coupling there:")
    for factor in (1.0, 0.5, 0.25):
        for dp in (0.008, 0.005, 0.003):
            cells = []
            for name, layers, spacing in (("line", 1, dp / 3), ("3@dp/3", 3, dp / 3),
                                          ("8@dp/3", 8, dp / 3), ("3@dp", 3, dp)):
                d = stand_off(dp, layers, spacing, factor * k_b)
                cells.append(f"{name} {d:.2f} dp / {coupling(d * dp, dp, layers, spacing):.3f}")
            print(f"  K_b x{factor:g}, dp {1e3 * dp:g} mm: " + ", ".join(cells))


if __name__ == "__main__":
    main()
