"""The long-format CSV files: written losslessly, read back with one-line errors.

Every table of a case (:data:`verification.cases.base.TABLES`) is a CSV file with a header
line and one row per sample, e.g. ``front.csv``::

    model,t,x_front
    sw1d,0.0,0.0025
    sw1d,0.001,0.005
    ...

Floats are written as the shortest text that reads back to the same double
(``repr``), so ``score`` on a run folder sees exactly the numbers the run computed and
reproduces its ``metrics.json`` bit for bit.

:func:`read_table` reads a file written by any code. Columns may come in any order; a
missing or an unexpected column, an empty or non-numeric value, a NaN or an infinity raise
:class:`~verification.cases.base.ScoreInputError` naming the file, the line and the column.
The file is only read.
"""
import csv
import math
from pathlib import Path

from .cases.base import TABLES, ScoreInputError, Table

__all__ = ["format_value", "write_table", "read_table", "read_tables"]


def format_value(value) -> str:
    """A cell's text: floats losslessly (shortest round-trip form), the rest as str."""
    if isinstance(value, float):
        return repr(float(value))
    return str(value)


def write_table(path, table: Table) -> None:
    with Path(path).open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(table.columns)
        for row in table.rows:
            writer.writerow([format_value(v) for v in row])


def _parse(path, line, column, kind, text):
    where = f"{path.name}: line {line}, column {column}"
    if kind in ("model", "name"):
        if not text.strip():
            raise ScoreInputError(f"{where}: empty {column}")
        return text.strip()
    try:
        value = float(text)
    except ValueError:
        raise ScoreInputError(f"{where}: {text!r} is not a number") from None
    if not math.isfinite(value):
        raise ScoreInputError(f"{where}: {text.strip()} (a NaN or infinity is not a result: leave the "
                              "row out where the quantity is undefined)")
    if kind == "index":
        if not value.is_integer() or value < 0:
            raise ScoreInputError(f"{where}: {text!r} is not a station index (0, 1, ...)")
        return int(value)
    return value


def read_table(path, stem: str | None = None) -> Table:
    """The rows of ``path`` as a :class:`Table` with the columns of ``TABLES[stem]``
    (default: the file's stem), in the spec's column order."""
    path = Path(path)
    spec = TABLES[stem or path.stem]
    try:
        handle = path.open(newline="", encoding="utf-8")
    except OSError as error:
        raise ScoreInputError(f"{path}: cannot be read: {error}") from None
    with handle:
        reader = csv.reader(handle)
        try:
            header = next(reader)
        except StopIteration:
            raise ScoreInputError(f"{path.name}: empty file (expected the header "
                                  f"{spec.column_doc()})") from None
        except (csv.Error, UnicodeDecodeError) as error:
            raise ScoreInputError(f"{path.name}: not a CSV file: {error}") from None
        header = [h.strip() for h in header]
        missing = [c for c in spec.columns if c not in header]
        extra = [c for c in header if c not in spec.columns]
        if missing or extra:
            parts = []
            if missing:
                parts.append(f"missing column{'s' if len(missing) > 1 else ''} {', '.join(missing)}")
            if extra:
                parts.append(f"unexpected column{'s' if len(extra) > 1 else ''} {', '.join(repr(c) for c in extra)}")
            raise ScoreInputError(f"{path.name}: {'; '.join(parts)} (expected the header "
                                  f"{spec.column_doc()}: {spec.what})")
        if len(set(header)) != len(header):
            raise ScoreInputError(f"{path.name}: a column appears twice in the header {','.join(header)}")
        index = [header.index(c) for c in spec.columns]
        table = Table(spec.columns)
        try:
            for line, row in enumerate(reader, start=2):
                if not row or all(not cell.strip() for cell in row):
                    continue
                if len(row) != len(header):
                    raise ScoreInputError(f"{path.name}: line {line} has {len(row)} values, the header "
                                          f"{len(header)}")
                table.rows.append(tuple(_parse(path, line, c, kind, row[k])
                                        for c, kind, k in zip(spec.columns, spec.kinds, index)))
        except (csv.Error, UnicodeDecodeError) as error:
            raise ScoreInputError(f"{path.name}: not a CSV file: {error}") from None
    return table


def read_tables(folder, stems) -> dict:
    """{stem: Table} of the files ``folder/STEM.csv`` that exist, for the given stems."""
    folder = Path(folder)
    return {stem: read_table(folder / f"{stem}.csv", stem) for stem in stems
            if (folder / f"{stem}.csv").is_file()}
