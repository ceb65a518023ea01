"""``python -m sw1d run CASE.toml --out DIR``: run the shallow-water model of a case file.

A case file describes one physical problem for all three models (see
``verification/casefile.py`` and ``docs/user_guide.md``), so this command line is the
verification suite's ``run`` with the model fixed to ``sw1d``: same options (``--set``,
``--dp``, ``--overwrite``, ``--quiet``; the SPH-only ``--vtk`` and checkpoints have
nothing to do: a sw1d run takes seconds, and ``--resume DIR`` simply runs it again, with
the same result), same outputs, same exit codes. Only this entry point imports
``verification``; the sw1d library never does.
"""
import sys


def main(argv=None) -> int:
    from verification.__main__ import main_single_model

    return main_single_model("sw1d", argv, prog="python -m sw1d")


if __name__ == "__main__":
    sys.exit(main())
