"""verification: the shared cases that run sph2d, sw1d and the exact solutions side by side.

Command line (see :mod:`verification.__main__`)::

    python -m verification list
    python -m verification show CASE [--ci] [--set key=value ...]
    python -m verification spec CASE [--ci] [--set key=value ...]     # what an outside code writes
    python -m verification run CASE [--dp DP] [--models sph,sw1d,analytic] [--set key=value ...]
                                    [--out DIR] [--overwrite] [--quiet] [--no-figures] [--ci]
    python -m verification score CASE RESULTS_DIR [--as sph|sw1d] [--set key=value ...] [--out DIR]
    python -m verification report [--full] [--out DIR] [--overwrite] [--quiet]

Layout (one concept per module):

* :mod:`verification.parameters`  validated frozen parameter dataclasses (unit, range and
  doc per field), nested tables, dict/TOML-ready round trip;
* :mod:`verification.overrides`   ``--set key=value`` parsing and validation;
* :mod:`verification.cases`       the registry, one module per case (``base``: Case,
  CaseResult, the long-format tables; ``flume``: what the six flume dam breaks share:
  reservoirs, the sw1d runner, the SPH lock/tank, release and sampling; ``common``:
  helpers). A case is ``simulate(params, models) -> tables`` and ``score(params, tables)
  -> metrics``; ``CASE.run`` is one then the other;
* :mod:`verification.tables`      the CSV files, written losslessly and read back with
  one-line errors; :mod:`verification.score` ``score`` (any code's CSVs through the case's
  own ``score``); :mod:`verification.spec` ``spec`` (what an outside code must write);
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
    tables = case.simulate(params, ("sw1d",))     # the same in two steps: tables ...
    scored = case.score(params, tables)           # ... then the metrics computed from them

The models are used only through their public APIs (``analytic``, ``sw1d``, ``sph2d``
and its ``cases``/``gauges`` modules).
"""
