"""``python -m muddy_data verify``: check every packaged reference data file against SHA256SUMS.

Exit status 0 when all are intact, 2 otherwise (one line per bad file on stderr).
"""
import argparse
import sys

from . import MANIFEST_NAME, _package_root, manifest, verify


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m muddy_data",
                                     description="The reference data shipped with muddy-sph.")
    commands = parser.add_subparsers(dest="command", required=True)
    commands.add_parser("verify", help=f"check every packaged file against {MANIFEST_NAME}")
    parser.parse_args(argv)
    problems = verify()
    for problem in problems:
        print(f"error: {problem}", file=sys.stderr)
    if problems:
        return 2
    print(f"{len(manifest())} reference data files intact in {_package_root()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
