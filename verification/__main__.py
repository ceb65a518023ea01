"""Command line: ``python -m verification list | show | run | report``.

::

    python -m verification list
    python -m verification show CASE                  # every parameter, unit, range
    python -m verification run CASE [--dp DP] [--models sph,sw1d,analytic]
                                    [--set key=value ...] [--out DIR] [--overwrite]
                                    [--quiet] [--no-figures] [--ci]
    python -m verification report [--full] [--out DIR] [--overwrite] [--quiet]

Exit status: 0 when every asserted metric passed, 1 when a metric failed, 2 for a usage
error (unknown case/key/model, invalid value, output folder not empty). Usage errors
are one line on stderr, never a traceback.
"""
import argparse
import sys
import time
from pathlib import Path

from .cases import CASES, MODEL_NAMES, get_case
from .overrides import apply_overrides
from .parameters import describe_range, flatten, parameter_fields
from .output import prepare_output_folder, write_results

__all__ = ["main", "run_case", "UsageError"]


class UsageError(ValueError):
    """Anything the user asked for that cannot be done; printed as one line, exit 2."""


def _parse_models(text, case) -> tuple:
    if text is None:
        return tuple(case.models)
    models = tuple(m.strip() for m in text.split(",") if m.strip())
    if not models:
        raise UsageError("--models needs at least one of " + ", ".join(case.models))
    for model in models:
        if model not in MODEL_NAMES:
            raise UsageError(f"unknown model {model!r}; models are {', '.join(MODEL_NAMES)}")
        if model not in case.models:
            raise UsageError(f"case {case.name} has no {model!r} model; "
                             f"applicable: {', '.join(case.models)}")
    return models


def resolve_parameters(case, dp=None, overrides=(), ci=False):
    """Case defaults, then the CI overrides (if asked), then --dp, then --set items."""
    items = list(case.ci_overrides) if ci else []
    if dp is not None:
        items.append(f"dp={dp}")
    items.extend(overrides)
    return apply_overrides(case.parameters, items)


def run_case(case, params, models, out_dir, progress=True, draw_figures=True, log=print):
    """Run a case into an already prepared ``out_dir``; return its CaseResult."""
    start = time.perf_counter()
    result = case.run(params, models, progress=progress)
    result.wall_time_s.setdefault("total", time.perf_counter() - start)
    write_results(out_dir, case, params, models, result, draw_figures=draw_figures)
    for metric in result.metrics:
        log(metric.line())
    for note in result.notes:
        log("note: " + note)
    return result


def _command_list(args) -> int:
    width = max(len(name) for name in CASES)
    for name, case in CASES.items():
        print(f"{name:<{width}}  [{','.join(case.models)}]  {case.title}")
    return 0


def _command_show(args) -> int:
    case = get_case(args.case)
    params = resolve_parameters(case, overrides=args.set or (), ci=args.ci)
    print(f"# {case.name}: {case.title}")
    fields = parameter_fields(params)
    for key, value in flatten(params).items():
        _, meta = fields[key]
        print(f"{key} = {value!r}    # [{meta['unit']}] {meta['doc']}; allowed: "
              f"{describe_range(meta)}")
    return 0


def _command_run(args) -> int:
    case = get_case(args.case)
    models = _parse_models(args.models, case)
    params = resolve_parameters(case, dp=args.dp, overrides=args.set or (), ci=args.ci)
    out_dir = Path(args.out) if args.out else Path("verification-output") / case.name
    prepare_output_folder(out_dir, overwrite=args.overwrite)
    log = (lambda *a, **k: None) if args.quiet else print
    log(f"running {case.name} ({', '.join(models)}) into {out_dir}")
    result = run_case(case, params, models, out_dir, progress=not args.quiet,
                      draw_figures=not args.no_figures, log=log)
    failures = result.failures()
    if failures:
        print(f"{case.name}: {len(failures)} metric(s) failed: "
              + ", ".join(m.name for m in failures), file=sys.stderr)
        return 1
    log(f"{case.name}: all metrics passed; wall time {result.wall_time_s['total']:.1f} s")
    return 0


def _command_report(args) -> int:
    from .report import write_report

    out_dir = Path(args.out) if args.out else Path("verification-output") / (
        "report-full" if args.full else "report")
    prepare_output_folder(out_dir, overwrite=args.overwrite)
    ok = write_report(out_dir, full=args.full, progress=not args.quiet,
                      log=(lambda *a, **k: None) if args.quiet else print)
    return 0 if ok else 1


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m verification",
                                     description="Shared verification cases of sph2d, sw1d, analytic.")
    commands = parser.add_subparsers(dest="command", required=True)
    commands.add_parser("list", help="name the cases")
    show = commands.add_parser("show", help="print a case's parameters with units and ranges")
    show.add_argument("case")
    show.add_argument("--set", action="append", metavar="KEY=VALUE")
    show.add_argument("--ci", action="store_true", help="apply the case's CI-sized overrides")
    run = commands.add_parser("run", help="run every applicable model on a case")
    run.add_argument("case")
    run.add_argument("--dp", type=float, help="resolution [m]: SPH particle spacing "
                     "(sw1d cell size = dp / sw1d_refinement)")
    run.add_argument("--models", help="comma-separated subset of the case's models")
    run.add_argument("--set", action="append", metavar="KEY=VALUE",
                     help="override a case parameter by dotted name, e.g. rheology.tau_c=40")
    run.add_argument("--out", help="output folder (default verification-output/CASE)")
    run.add_argument("--overwrite", action="store_true", help="allow a non-empty output folder")
    run.add_argument("--quiet", action="store_true", help="no progress bars, no log lines")
    run.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    run.add_argument("--ci", action="store_true", help="apply the case's CI-sized overrides first")
    report = commands.add_parser("report", help="run every case and write report.md")
    report.add_argument("--full", action="store_true",
                        help="paper resolution (dp = 3 mm for laigle-a): long")
    report.add_argument("--out", help="output folder (default verification-output/report)")
    report.add_argument("--overwrite", action="store_true")
    report.add_argument("--quiet", action="store_true")
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    handlers = {"list": _command_list, "show": _command_show, "run": _command_run,
                "report": _command_report}
    try:
        return handlers[args.command](args)
    except ValueError as error:  # UsageError, OverrideError, UnknownCaseError, parameter errors
        print(f"error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
