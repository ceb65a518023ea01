"""The one error the adapter reports to a user: :class:`AdapterError`, a one-line message.

The command line prints it and exits with status 2 (interFoam missing, a case the adapter
cannot express, a mesh too coarse for the initial depth, a failed OpenFOAM run), the
convention of ``python -m verification``.
"""

__all__ = ["AdapterError", "INSTALL_HINT"]

INSTALL_HINT = "apt-get install openfoam"
"""How to get interFoam on Debian/Ubuntu (the ESI v1912 build of Debian bookworm)."""


class AdapterError(RuntimeError):
    """Something the adapter cannot do, said in one line for the user (exit status 2)."""
