"""``python -m sph2d run CASE.toml --out DIR``: run the SPH model of a case file.

A case file describes one physical problem for all three models (see
``verification/casefile.py`` and ``docs/user_guide.md``), so this command line is the
verification suite's ``run`` with the model fixed to ``sph``: same options (``--set``,
``--dp``, ``--vtk``, ``--checkpoint-minutes``, ``--resume DIR``, ``--overwrite``,
``--quiet``), same outputs, same exit codes. Only this entry point imports
``verification``; the sph2d library never does.
"""
import sys


def main(argv=None) -> int:
    from verification.__main__ import main_single_model

    return main_single_model("sph", argv, prog="python -m sph2d")


if __name__ == "__main__":
    sys.exit(main())
