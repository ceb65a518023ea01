"""verification: the shared cases that run sph2d, sw1d and the exact solutions side by side.

Command line (see :mod:`verification.__main__`)::

    python -m verification list
    python -m verification show CASE [--ci] [--set key=value ...]
    python -m verification run CASE [--dp DP] [--models sph,sw1d,analytic] [--set key=value ...]
                                    [--out DIR] [--overwrite] [--quiet] [--no-figures] [--ci]
    python -m verification report [--full] [--out DIR] [--overwrite] [--quiet]

Layout (one concept per module):

* :mod:`verification.parameters`  validated frozen parameter dataclasses (unit, range and
  doc per field), nested tables, dict/TOML-ready round trip;
* :mod:`verification.overrides`   ``--set key=value`` parsing and validation;
* :mod:`verification.cases`       the registry, one module per case (``base``: Case,
  CaseResult, long-format tables; ``flume``: the inclined flume with its wedge reservoir
  for sw1d and sph2d; ``common``: helpers);
* :mod:`verification.compare`     agreement figures (:class:`~verification.compare.Metric`);
* :mod:`verification.output`      the run folder: case.json, metrics.json, CSVs, PNGs;
* :mod:`verification.plots`       the figures; :mod:`verification.report` the report;
* :mod:`verification.sweep`       parametric sweeps and uncertainty bands on Dask
  (``python -m verification sweep``; figures in :mod:`verification.sweep_plots`).

In Python::

    from verification.cases import get_case
    from verification.overrides import apply_overrides
    case = get_case("laigle-a")
    params = apply_overrides(case.parameters, ["dp=0.006", "momentum=eq14"])
    result = case.run(params, case.models)        # CaseResult: metrics, tables, figures
    assert result.passed

The models are used only through their public APIs (``analytic``, ``sw1d``, ``sph2d``
and its ``cases``/``gauges`` modules).
"""
