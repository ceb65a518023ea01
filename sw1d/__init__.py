"""sw1d: 1D Godunov finite-volume shallow water with Herschel-Bulkley bed friction.

The second, independent model of the project (Laigle & Coussot 1997 approach): a
depth-averaged mudflow along an inclined flume.

Equations (bed-aligned frame, x along the bed, downstream positive; h the bed-normal
depth [m], q = h u the discharge per unit width [m^2/s])::

    h_t + q_x = 0
    q_t + (q^2/h + g cos(theta) h^2/2)_x = g h sin(theta) - tau_b/rho

With a piecewise-constant slope the gravity terms are written through a continuous
bed elevation b(x) = -int tan(theta) dx (see :mod:`sw1d.parameters`)::

    q_t + (q^2/h)_x + g cos(theta) h (h + b)_x = -tau_b/rho

which is the equation above on each constant-slope segment, and makes a lake at rest
(h + b = const, q = 0) an exact discrete steady state, also across a slope break.

Modules (one concept each, PyClaw-like):

* :mod:`sw1d.parameters`     ``Grid``, ``SlopeProfile``, ``Friction``, ``Inflow``,
  ``ShallowWaterParameters`` (frozen, validated dataclasses)
* :mod:`sw1d.riemann`        pure numba numerical fluxes (``"hll"``, ``"rusanov"``)
* :mod:`sw1d.reconstruction` first order / MUSCL (minmod, MC) and the hydrostatic
  reconstruction of Audusse et al. (2004)
* :mod:`sw1d.friction`       implicit HB bed friction that can stop but never reverse
* :mod:`sw1d.solver`         ``run``: finite-volume update, SSP-RK2, CFL step, boundaries
* :mod:`sw1d.initial`        ``rectangular_lock``, ``sloping_reservoir``, ``lake_at_rest``
* :mod:`sw1d.gauges`         depth at stations, front position, deposit
* :mod:`sw1d.io`             ``.npz`` profiles and long-format CSV

Public API::

    from sw1d import Grid, ShallowWaterParameters, Friction, run, rectangular_lock, sloping_reservoir
    grid = Grid(x_min, x_max, n_cells)
    params = ShallowWaterParameters(g=9.81, slope=theta_or_SlopeProfile, rho=1410.0,
                                    friction=None or Friction(rheology, method="exact"|"coussot1994"),
                                    scheme="first"|"muscl", limiter="minmod"|"mc",
                                    riemann="hll"|"rusanov", cfl=0.45,
                                    boundary_left="wall"|"outflow"|Inflow(depth, discharge),
                                    boundary_right="outflow", dry_depth=1e-6)
    h0 = rectangular_lock(grid, x_gate=..., depth=...)         # cell averages [m]
    result = run(params, grid, h0, q0=None, t_end=..., output_times=[...], gauges=[x, ...],
                 front_threshold=1e-3, progress=False)
    result.x, result.times, result.h[k], result.q[k], result.u[k]
    result.gauge_positions, result.gauge_times, result.gauge_depths[step, gauge]
    result.front_times, result.front_positions, result.mass_history, result.boundary_outflow
    result.final_h, result.final_q, result.deposit()   # rear, front, max_thickness, volume

numba note: every kernel is ``@numba.njit(cache=True)``. numba's cache does not track
dependencies between files: after editing ``riemann.py``, ``reconstruction.py``,
``friction.py`` or ``analytic/uniform_flow.py``, delete ``sw1d/__pycache__`` (``*.nbi``,
``*.nbc``) or the solver kernels keep running the old inlined code.

Throughput (``benchmarks/sw1d_throughput.py``, dam break on 10^4 cells x 10^4 steps, 2
shared cores, compile excluded; timings noisy): frictionless 4.6 s (first order) / 8.9 s
(MUSCL); material A with the exact HB friction 22.8 s / 29.8 s, with Coussot's fit
18.5 s / 21.7 s.

Front position: the downstream face of the downstream-most cell whose depth exceeds
``front_threshold`` [m] (NaN when no cell does).
"""
from .parameters import Friction, Grid, Inflow, ShallowWaterParameters, SlopeProfile
from .initial import lake_at_rest, rectangular_lock, sloping_reservoir
from .solver import SimulationResult, run, UnstableRunError

__all__ = [
    "Friction",
    "Grid",
    "Inflow",
    "ShallowWaterParameters",
    "SlopeProfile",
    "SimulationResult",
    "UnstableRunError",
    "lake_at_rest",
    "rectangular_lock",
    "run",
    "sloping_reservoir",
]
