"""Command line: ``python -m verification list | show | spec | run | score | report | animate``.

::

    python -m verification list
    python -m verification show CASE [--set k=v] > case.toml   # the case as a TOML case file
    python -m verification spec CASE [--set k=v] [--ci]        # what an outside code must write
    python -m verification run CASE|FILE.toml [--dp DP] [--models sph,sw1d,analytic]
                                    [--set key=value ...] [--out DIR] [--overwrite]
                                    [--quiet] [--no-figures] [--ci] [--vtk]
                                    [--checkpoint-minutes M] [--threads N]
    python -m verification run --resume DIR [--quiet]
    python -m verification score CASE|FILE.toml RESULTS_DIR [--as sph|sw1d] [--model NAME ...]
                                    [--set key=value ...] [--ci] [--reference DIR] [--out DIR]
                                    [--overwrite] [--quiet] [--no-figures]
    python -m verification report [--full | --ci] [--cases a,b] [--out DIR] [--overwrite] [--quiet]
                                  [--threads N]
    python -m verification animate DIR [--field speed] [--model sph-eq12] [--format gif|mp4]
    python -m verification sweep SPEC.toml|NAME [--workers N | --scheduler ADDRESS] [--out DIR]
                                 [--retry-failed] [--dry-run] [--quiet]   # verification.sweep

``python -m sph2d run FILE.toml`` and ``python -m sw1d run FILE.toml`` are ``run`` with
the model fixed (:func:`main_single_model`).

Exit status: 0 when every asserted metric passed, 1 when a metric failed, 2 for a usage
error (unknown case/key/model, invalid value or case file, output folder not empty, results
that ``score`` cannot read: a missing or extra column, a NaN, a wrong unit, a time outside
the case window) or a missing or corrupted reference data file (``muddy_data``: reinstall, the message says how),
3 when a model went unstable (its last good snapshot and checkpoint are kept), 130
when stopped by Ctrl-C or SIGTERM (checkpoint written: ``--resume DIR`` continues).
Usage errors are one line on stderr, never a traceback.
"""
import argparse
import json
import sys
import time
from pathlib import Path

from muddy_data import DataFileError

from .casefile import OutputOptions, case_file_text, is_case_file, load_case_file
from .cases import CASES, MODEL_NAMES, get_case
from .overrides import apply_overrides
from .parameters import flatten
from .output import prepare_output_folder, write_results
from .runtime import LOGGER, RunContext, RunInterrupted, run_context

__all__ = ["main", "main_single_model", "run_case", "UsageError"]

EXIT_UNSTABLE = 3
EXIT_INTERRUPTED = 130


class UsageError(ValueError):
    """Anything the user asked for that cannot be done; printed as one line, exit 2."""


def _parse_models(text, case) -> tuple:
    if text is None:
        return case.models_by_default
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


def resolve_parameters(case, dp=None, overrides=(), ci=False, base=None):
    """Case defaults (or a case file's ``base``), then the CI overrides (if asked), then
    --dp, then --set items."""
    items = list(case.ci_overrides) if ci else []
    if dp is not None:
        items.append(f"dp={dp}")
    items.extend(overrides)
    return apply_overrides(case.parameters if base is None else base, items)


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
    shown = {name: "[" + ",".join(m if m in case.models_by_default else f"({m})" for m in case.models) + "]"
             for name, case in CASES.items()}  # (model): applicable, run only when named
    models_width = max(len(text) for text in shown.values())
    for name, case in CASES.items():
        print(f"{name:<{width}}  {shown[name]:<{models_width}}  {case.title}")
    if any(case.default_models for case in CASES.values()):
        print("(model): applicable but run only when named, e.g. --models analytic,sw1d,sph")
    return 0


def _command_show(args) -> int:
    case = get_case(args.case)
    params = resolve_parameters(case, overrides=args.set or (), ci=args.ci)
    sys.stdout.write(case_file_text(case, params))
    return 0


def _command_spec(args) -> int:
    from .spec import spec_text

    case = get_case(args.case)
    params = resolve_parameters(case, overrides=args.set or (), ci=args.ci)
    sys.stdout.write(spec_text(case, params))
    return 0


def _score_request(args):
    """(case, params, notes): the case (name or case file), parameters from RESULTS_DIR/case.toml
    (a run folder of ours) or the defaults, then --ci and --set."""
    notes = []
    if is_case_file(args.case):
        request = load_case_file(args.case)
        case, base = get_case(request.case_name), request.parameters
    else:
        case, base = get_case(args.case), None
        run_file = Path(args.results) / "case.toml"
        if run_file.is_file():
            request = load_case_file(run_file)
            if request.case_name != case.name:
                raise UsageError(f"{run_file} is a run of case {request.case_name}, not {case.name}")
            base = request.parameters
            notes.append(f"parameters from {run_file}")
    params = resolve_parameters(case, overrides=args.set or (), ci=args.ci, base=base)
    return case, params, notes


def _command_score(args) -> int:
    from .score import metric_line, score_results, write_score

    case, params, notes = _score_request(args)
    results = Path(args.results)
    out_dir = Path(args.out) if args.out else Path("verification-output") / f"score-{case.name}"
    if out_dir.resolve() == results.resolve():
        raise UsageError("--out must not be the results folder (score never writes into your files)")
    if not results.is_dir():
        raise UsageError(f"results folder {str(results)!r} does not exist or is not a folder")
    if out_dir.is_dir() and any(out_dir.iterdir()) and not args.overwrite:
        prepare_output_folder(out_dir)            # the usual "not empty" error, before any work
    log = (lambda *a, **k: None) if args.quiet else print
    outcome = score_results(case, params, results, models=args.model, role=args.role,
                            reference_dir=Path(args.reference) if args.reference else None,
                            progress=not args.quiet, log=log)
    outcome.notes[:0] = notes
    prepare_output_folder(out_dir, overwrite=args.overwrite)
    write_score(out_dir, case, params, outcome, draw_figures=not args.no_figures)
    for metric in outcome.metrics:
        log(metric_line(outcome, metric))
    for label, metric, why in outcome.result.unscored:
        if label in outcome.scored:
            log(f"not scored: {metric} ({why})")
    log(f"wrote {out_dir / 'metrics.json'} and {out_dir / 'score.md'}")
    failures = outcome.failures()
    if failures:
        print(f"{case.name}: {len(failures)} metric(s) failed: " + ", ".join(m.name for m in failures),
              file=sys.stderr)
        return 1
    log(f"{case.name}: all scored metrics passed")
    return 0


def _fingerprint(case, params) -> str:
    return json.dumps({"case": case.name, "parameters": flatten(params)}, sort_keys=True)


def _load_run_request(args, forced_models):
    """(case, params, models, output options, out_dir, resume) from the arguments."""
    if args.resume:
        given = [flag for flag, value in (("CASE", args.case), ("--set", args.set), ("--dp", args.dp),
                                          ("--models", args.models), ("--out", args.out),
                                          ("--vtk", args.vtk), ("--ci", args.ci),
                                          ("--checkpoint-minutes", args.checkpoint_minutes))
                 if value]
        if given:
            raise UsageError(f"--resume DIR continues a run exactly as it started (DIR/case.toml); "
                             f"drop {', '.join(given)}")
        out_dir = Path(args.resume)
        if not (out_dir / "case.toml").is_file():
            raise UsageError(f"--resume {str(out_dir)!r}: no case.toml there (not a run folder)")
        request = load_case_file(out_dir / "case.toml")
        case = get_case(request.case_name)
        models = request.models or case.models_by_default
        return case, request.parameters, models, request.output, out_dir, True
    if args.case is None:
        raise UsageError("give a CASE (name or .toml file) or --resume DIR")
    if is_case_file(args.case):
        request = load_case_file(args.case)
        case, base, output, file_models = (get_case(request.case_name), request.parameters,
                                           request.output, request.models)
    else:
        case, base, output, file_models = get_case(args.case), None, OutputOptions(), None
    params = resolve_parameters(case, dp=args.dp, overrides=args.set or (), ci=args.ci, base=base)
    if forced_models is not None:
        if args.models:
            raise UsageError("this command runs one model; --models is for python -m verification")
        if forced_models[0] not in case.models:
            raise UsageError(f"case {case.name} has no {forced_models[0]!r} model; "
                             f"its models: {', '.join(case.models)}")
        models = forced_models
    elif args.models is None and file_models is not None:
        models = file_models
    else:
        models = _parse_models(args.models, case)
    changes = {}
    if args.vtk:
        changes["vtk"] = True
    if args.no_figures:
        changes["figures"] = False
    if args.checkpoint_minutes is not None:
        changes["checkpoint_minutes"] = args.checkpoint_minutes
    if changes:
        output = OutputOptions(**{**flatten(output), **changes})
    suffix = "" if forced_models is None else "-" + forced_models[0]
    out_dir = Path(args.out) if args.out else Path("verification-output") / (case.name + suffix)
    return case, params, models, output, out_dir, False


def _add_threads_argument(parser) -> None:
    parser.add_argument("--threads", type=int, metavar="N",
                        help="SPH threads (default: NUMBA_NUM_THREADS if set, else 1); the results are "
                             "the same bits on any number")


def _use_threads(args) -> None:
    if getattr(args, "threads", None) is not None:
        from sph2d.threads import set_threads
        set_threads(args.threads)


def _command_run(args, forced_models=None) -> int:
    _use_threads(args)
    case, params, models, output, out_dir, resume = _load_run_request(args, forced_models)
    if not resume:
        prepare_output_folder(out_dir, overwrite=args.overwrite)
        (out_dir / "case.toml").write_text(case_file_text(case, params, output, models))
    log = (lambda *a, **k: None) if args.quiet else print
    ctx = RunContext(out_dir=out_dir, output=output, fingerprint=_fingerprint(case, params),
                     resume=resume, progress=not args.quiet)
    log(f"{'resuming' if resume else 'running'} {case.name} ({', '.join(models)}) in {out_dir}")
    with run_context(ctx):
        from sph2d.threads import threads
        LOGGER.info("%s %s, models %s, parameters %s, output %s, SPH threads %d", "resume" if resume else "run",
                    case.name, list(models), flatten(params), flatten(output), threads())
        try:
            result = run_case(case, params, models, out_dir, progress=not args.quiet,
                              draw_figures=output.figures, log=log)
        except RunInterrupted as error:
            LOGGER.warning("%s", error)
            print(f"stopped: {error}. Continue with: {getattr(args, 'prog', 'python -m verification')} "
                  f"run --resume {out_dir}", file=sys.stderr)
            return EXIT_INTERRUPTED
        except Exception as error:
            from sph2d import SimulationUnstable
            if not isinstance(error, SimulationUnstable):
                raise
            print(f"error: {error}\nThe last good state is in {out_dir / 'snapshots'} (last_good.npz) "
                  f"and {out_dir / 'checkpoints'}; see {out_dir / 'run.log'}.", file=sys.stderr)
            return EXIT_UNSTABLE
        failures = result.failures()
        LOGGER.info("%s: wall time %.1f s; %d metric(s) failed", case.name,
                    result.wall_time_s["total"], len(failures))
    if failures:
        print(f"{case.name}: {len(failures)} metric(s) failed: "
              + ", ".join(m.name for m in failures), file=sys.stderr)
        return 1
    log(f"{case.name}: all metrics passed; wall time {result.wall_time_s['total']:.1f} s")
    return 0


def _command_report(args) -> int:
    from .report import write_report

    _use_threads(args)
    out_dir = Path(args.out) if args.out else Path("verification-output") / (
        "report-full" if args.full else ("report-ci" if args.ci else "report"))
    prepare_output_folder(out_dir, overwrite=args.overwrite)
    names = None
    if args.cases:
        names = [get_case(name.strip()).name for name in args.cases.split(",") if name.strip()]
    ok = write_report(out_dir, full=args.full, ci=args.ci, progress=not args.quiet,
                      log=(lambda *a, **k: None) if args.quiet else print, case_names=names)
    return 0 if ok else 1


def _command_animate(args) -> int:
    from .animate import animate

    path = animate(Path(args.folder), field=args.field, model=args.model, fmt=args.format,
                   out=args.out, fps=args.fps)
    print(f"wrote {path}")
    return 0


def _add_run_arguments(run, single_model: bool) -> None:
    run.add_argument("case", nargs="?", help="case file (.toml)" if single_model else
                     "case name (see list) or case file (.toml)")
    run.add_argument("--dp", type=float, help="resolution [m]: SPH particle spacing "
                     "(sw1d cell size = dp / sw1d_refinement)")
    if not single_model:
        run.add_argument("--models", help="comma-separated subset of the case's models")
    run.add_argument("--set", action="append", metavar="KEY=VALUE",
                     help="override a case parameter by dotted name, e.g. rheology.tau_c=40")
    run.add_argument("--out", help="output folder (default verification-output/CASE)")
    run.add_argument("--overwrite", action="store_true", help="allow a non-empty output folder")
    run.add_argument("--quiet", action="store_true", help="no progress bars, no log lines")
    run.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    run.add_argument("--ci", action="store_true", help="apply the case's CI-sized overrides first")
    run.add_argument("--vtk", action="store_true",
                     help="also write SPH particle frames as .vtu + a .pvd collection (ParaView)")
    run.add_argument("--checkpoint-minutes", type=float, metavar="M",
                     help="wall time between SPH checkpoints (default 10)")
    run.add_argument("--resume", metavar="DIR", help="continue the run in DIR from its checkpoints")
    _add_threads_argument(run)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m verification",
                                     description="Shared verification cases of sph2d, sw1d, analytic.")
    commands = parser.add_subparsers(dest="command", required=True)
    commands.add_parser("list", help="name the cases")
    show = commands.add_parser("show", help="print a case as a TOML case file (units, ranges)")
    show.add_argument("case")
    show.add_argument("--set", action="append", metavar="KEY=VALUE")
    show.add_argument("--ci", action="store_true", help="apply the case's CI-sized overrides")
    spec = commands.add_parser("spec", help="print what an outside code must simulate and write to be scored")
    spec.add_argument("case")
    spec.add_argument("--set", action="append", metavar="KEY=VALUE")
    spec.add_argument("--ci", action="store_true", help="apply the case's CI-sized overrides")
    run = commands.add_parser("run", help="run every applicable model on a case")
    _add_run_arguments(run, single_model=False)
    score = commands.add_parser("score", help="compute a case's metrics on results written by any code")
    score.add_argument("case", help="case name (see list) or case file (.toml)")
    score.add_argument("results", metavar="RESULTS_DIR",
                       help="folder of long-format CSVs (profiles.csv, front.csv, ...: see spec CASE)")
    score.add_argument("--as", dest="role", choices=("sph", "sw1d"),
                       help="score outside models like our sph (a 2D code) or sw1d (depth-averaged); "
                            "default: the case's first role (see spec CASE)")
    score.add_argument("--model", action="append", metavar="NAME",
                       help="score only this model of the files (repeatable; default: every model)")
    score.add_argument("--set", action="append", metavar="KEY=VALUE",
                       help="a case parameter of your run, e.g. dp=0.005 (as for run)")
    score.add_argument("--ci", action="store_true", help="apply the case's CI-sized overrides first")
    score.add_argument("--reference", metavar="DIR",
                       help="a run folder of ours to compare with (default: our models run on demand "
                            "where the case compares models)")
    score.add_argument("--out", help="output folder (default verification-output/score-CASE)")
    score.add_argument("--overwrite", action="store_true", help="allow a non-empty output folder")
    score.add_argument("--quiet", action="store_true")
    score.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    report = commands.add_parser("report", help="run every case and write report.md")
    report.add_argument("--full", action="store_true",
                        help="paper resolution (dp = 3 mm for laigle-a): long")
    report.add_argument("--ci", action="store_true", help="the CI-sized runs of pytest verification/")
    report.add_argument("--cases", help="comma-separated subset of the cases (default: all)")
    report.add_argument("--out", help="output folder (default verification-output/report)")
    report.add_argument("--overwrite", action="store_true")
    report.add_argument("--quiet", action="store_true")
    _add_threads_argument(report)
    animate = commands.add_parser("animate", help="animate the SPH particle frames of a run folder")
    animate.add_argument("folder", help="a run folder with snapshots/ (written by run)")
    animate.add_argument("--field", default="speed",
                         help="colour: speed, pressure, density, viscosity, shear_rate, vx, vy")
    animate.add_argument("--model", help="which SPH run (e.g. sph-eq12) when there are several")
    animate.add_argument("--format", choices=("gif", "mp4"), help="default: mp4 when ffmpeg is "
                         "installed, else gif")
    animate.add_argument("--fps", type=int, default=10)
    animate.add_argument("--out", help="output file (default FOLDER/animation_MODEL_FIELD.gif|mp4)")
    from .sweep import add_sweep_arguments
    add_sweep_arguments(commands.add_parser("sweep", help="run a parametric sweep / uncertainty "
                                            "propagation of a case on Dask (verification.sweep)"))
    return parser


def _dispatch(handler, args) -> int:
    """Run a command; usage errors (UsageError, OverrideError, CaseFileError, parameter
    errors) and a missing or corrupted reference data file are one line, exit status 2."""
    try:
        return handler(args)
    except (ValueError, DataFileError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2


def _command_sweep(args) -> int:
    from .sweep import command_sweep

    return command_sweep(args)


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    handlers = {"list": _command_list, "show": _command_show, "spec": _command_spec, "run": _command_run,
                "score": _command_score, "report": _command_report, "animate": _command_animate,
                "sweep": _command_sweep}
    return _dispatch(handlers[args.command], args)


def main_single_model(model: str, argv=None, prog=None) -> int:
    """``python -m sph2d run`` / ``python -m sw1d run``: ``run`` with one model."""
    parser = argparse.ArgumentParser(prog=prog or f"python -m {model}",
                                     description=f"Run the {model} model of a case file.")
    commands = parser.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help=f"run the {model} model of a case file")
    _add_run_arguments(run, single_model=True)
    args = parser.parse_args(argv)
    args.models, args.prog = None, parser.prog
    return _dispatch(lambda a: _command_run(a, forced_models=(model,)), args)


if __name__ == "__main__":
    sys.exit(main())
