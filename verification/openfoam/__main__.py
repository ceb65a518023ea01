"""``python -m verification.openfoam run CASE [--set key=value ...] [--cell SIZE_M] [--threads N] [--out DIR]``
and ``python -m verification.openfoam reference CASE --cell SIZE_M`` (a stored reference folder,
:mod:`~verification.openfoam.references`).

Runs the case in interFoam and writes a results folder that ``python -m verification score
CASE DIR --as sph`` scores as an outside 2D code. Errors (interFoam missing, a case the
adapter cannot express, a mesh too coarse, a failed run): one line, exit status 2.
"""
import argparse
import sys

from .errors import AdapterError

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m verification.openfoam",
                                     description="OpenFOAM interFoam (VOF, HerschelBulkley) runs of the "
                                                 "verification cases")
    commands = parser.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help="run a case in interFoam and write its CSVs + case.toml")
    run.add_argument("case", help="one of: " + ", ".join(__import__("verification.openfoam.cases", fromlist=["SUPPORTED"]).SUPPORTED))
    run.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                     help="a case parameter (as for python -m verification run)")
    run.add_argument("--cell", type=float, help="cell size [m] (default: the case's dp)")
    run.add_argument("--nu0", type=float, help="HerschelBulkley cap nu0 [m^2/s] (default: B tau_c / rho)")
    run.add_argument("--max-courant", type=float, default=0.5, help="Courant limit of the time step (0.5)")
    run.add_argument("--threads", type=int, default=1, help="MPI processes (decomposePar + mpirun; 1: serial)")
    run.add_argument("--out", help="results folder (default verification-output/openfoam-CASE)")
    run.add_argument("--overwrite", action="store_true", help="replace a non-empty results folder")
    run.add_argument("--keep-fields", action="store_true", help="keep interFoam's sampled time folders")
    run.add_argument("--quiet", action="store_true", help="no progress line")
    ref = commands.add_parser("reference", help="run a case at its defaults on one core and write its stored "
                                                "reference folder (references/CASE/cell_<N>mm)")
    ref.add_argument("case")
    ref.add_argument("--cell", type=float, required=True, help="cell size [m]")
    ref.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                     help="a documented departure from the case's defaults (recorded in PROVENANCE.toml)")
    ref.add_argument("--root", help="where the references go (default: the package's references/)")
    ref.add_argument("--quiet", action="store_true", help="no progress line")
    return parser


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    from .adapter import run_case
    from .references import write_reference

    log = (lambda *a, **k: None) if args.quiet else print
    try:
        if args.command == "reference":
            write_reference(args.case, args.cell, overrides=args.set, root=args.root, progress=not args.quiet,
                            log=log)
            return 0
        out = args.out or f"verification-output/openfoam-{args.case}"
        run_case(args.case, out, overrides=args.set, cell=args.cell, nu0_cap=args.nu0,
                 max_courant=args.max_courant, threads=args.threads, overwrite=args.overwrite,
                 keep_fields=args.keep_fields, progress=not args.quiet,
                 log=log)
    except AdapterError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
