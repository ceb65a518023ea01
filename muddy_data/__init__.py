"""muddy_data: the reference data sets of muddy-sph, shipped inside the package.

Each data set is a folder of this package, a byte-identical copy of the project's
reference data, with its ``SOURCE.md`` (provenance, licence, how to cite)::

    ancey2008_ideal_dambreak_slope/   exact frictionless dam-break profiles on a slope
                                      (Ancey et al. 2008), read by analytic.load_ancey2008_profiles
    birnbaum2021_dambreak_MVI4776/    measured front, EnKF posterior samples and metadata of a
                                      lock release (Birnbaum et al.), read by the viscous-lock case

``SHA256SUMS`` (the format of ``sha256sum``) lists every file with its SHA-256; every
read checks it, so a corrupted or missing file of an installation is a
:class:`DataFileError` (one line: the file and how to restore it), never a wrong result.
``python -m muddy_data verify`` checks them all.

Why a package of its own. Two layers read the data: ``analytic`` (the Ancey profiles
are an exact solution) and ``verification`` (the Birnbaum front). ``analytic`` must not
import ``verification`` nor a solver, so the data cannot live in ``verification``; and
one small package that imports nothing of the project gives both readers the same
checksums, the same override and the same error without adding a dependency between
the layers (analytic -> muddy_data <- verification). Files are found with
:mod:`importlib.resources`, so they come with the wheel and are read the same way from a
git checkout, an editable install or an installed wheel, whatever the current folder.

Override. With ``MUDDY_SHARED_DIR=DIR`` set, ``DIR/data/<data set>/<file>`` is read
instead (your own copy of the data, e.g. a newer version of a data set), as it is: it
is not checked against ``SHA256SUMS``. A file missing there is a :class:`DataFileError`
naming the variable; nothing falls back silently. Unset (the default), the packaged
copy is read.

After changing a data file (only when its source changes; cite the new version in its
``SOURCE.md``), rewrite the manifest from this folder::

    find . -type f ! -name '*.py' ! -name SHA256SUMS ! -path '*/__pycache__/*' \\
        | sed 's|^\\./||' | LC_ALL=C sort | xargs sha256sum > SHA256SUMS
"""
from __future__ import annotations

import csv
import hashlib
import os
from importlib import resources
from pathlib import Path

__all__ = ["DataFileError", "OVERRIDE_VARIABLE", "csv_rows", "manifest", "read_bytes", "read_csv",
           "read_text", "verify"]

OVERRIDE_VARIABLE = "MUDDY_SHARED_DIR"
MANIFEST_NAME = "SHA256SUMS"


class DataFileError(Exception):
    """A reference data file that is missing, corrupted or unknown; the message is one line."""


def _package_root():
    return resources.files(__name__)


def _packaged_file(relative: str):
    node = _package_root()
    for part in relative.split("/"):
        node = node / part
    return node


def manifest() -> dict[str, str]:
    """{path relative to the package ("<data set>/<file>"): SHA-256 hex digest}."""
    entries = {}
    for line in (_package_root() / MANIFEST_NAME).read_text(encoding="utf-8").splitlines():
        if line.strip():
            digest, relative = line.split(maxsplit=1)
            entries[relative.lstrip("*")] = digest
    return entries


def _restore_hint() -> str:
    """How to get the packaged files back: git in a source checkout, else reinstall."""
    checkout = Path(str(_package_root())).parent
    if (checkout / "pyproject.toml").is_file():
        return f"restore it: git -C {checkout} checkout -- {__name__}"
    return ("reinstall muddy-sph: pip install --force-reinstall --no-deps muddy-sph "
            "(or the wheel or source folder you installed it from)")


def _read_packaged(relative: str, digests=None) -> bytes:
    """The packaged file, checked against ``digests`` (default: the manifest)."""
    expected = (digests or manifest()).get(relative)
    if expected is None:
        raise DataFileError(f"{relative!r} is not a file of the packaged reference data "
                            f"(see {__name__}/{MANIFEST_NAME})")
    node = _packaged_file(relative)
    try:
        data = node.read_bytes()
    except OSError:
        raise DataFileError(f"reference data file {node} is missing from the installation; "
                            f"{_restore_hint()}") from None
    if hashlib.sha256(data).hexdigest() != expected:
        raise DataFileError(f"reference data file {node} is corrupted (its SHA-256 differs from "
                            f"{__name__}/{MANIFEST_NAME}); {_restore_hint()}")
    return data


def _read_override(folder: str, relative: str) -> bytes:
    path = Path(folder) / "data" / relative
    try:
        return path.read_bytes()
    except OSError:
        raise DataFileError(f"reference data file {path} not found: {OVERRIDE_VARIABLE}={folder} is "
                            f"set, so the data are read from there; point it at a folder holding "
                            f"data/{relative}, or unset it to read the data installed with muddy-sph") from None


def read_bytes(dataset: str, name: str) -> bytes:
    """The bytes of file ``name`` (e.g. ``"original/ex1.txt"``) of data set ``dataset``.

    From ``$MUDDY_SHARED_DIR/data/<dataset>/<name>`` when that variable is set (as it is),
    otherwise the packaged copy, checked against ``SHA256SUMS``. Raises
    :class:`DataFileError` for a missing, corrupted or unknown file.
    """
    relative = f"{dataset}/{name}"
    folder = os.environ.get(OVERRIDE_VARIABLE)
    if folder:
        return _read_override(folder, relative)
    return _read_packaged(relative)


def read_text(dataset: str, name: str) -> str:
    """:func:`read_bytes` decoded as UTF-8."""
    return read_bytes(dataset, name).decode("utf-8")


def csv_rows(text: str) -> list[dict[str, str]]:
    """The rows of a data set's CSV text as {column: string}, its ``#`` comment lines skipped."""
    return list(csv.DictReader(line for line in text.splitlines() if not line.startswith("#")))


def read_csv(dataset: str, name: str) -> list[dict[str, str]]:
    """:func:`csv_rows` of the file ``name`` of ``dataset`` (read by :func:`read_text`)."""
    return csv_rows(read_text(dataset, name))


def verify() -> list[str]:
    """One line per packaged file that is missing or corrupted; empty when all are intact."""
    problems = []
    digests = manifest()
    for relative in digests:
        try:
            _read_packaged(relative, digests)
        except DataFileError as error:
            problems.append(str(error))
    return problems
