"""``python -m verification spec CASE``: what an outside code must simulate and write.

The text is the benchmark user's page for a case: the case's own part (geometry,
material, initial and boundary conditions, output times, stations, and how each metric is
computed: ``Case.spec(params)``, written next to the metrics it describes), then the file
formats of the tables the case reads (:data:`verification.cases.base.TABLES`), the rules
every file follows, and every parameter with its unit. Numbers are for the parameters
given (``--set`` changes them, as for ``run``).
"""
from .cases.base import OUR_LABELS, TABLES
from .parameters import flatten, parameter_fields

__all__ = ["spec_text"]


def _formats(case) -> list:
    lines = ["## File formats", "",
             "Long-format CSV files in one folder (RESULTS_DIR), each with one header line and one row",
             "per sample; SI units; floats in any notation Python's float() reads.", "",
             "| file | columns | units | what |", "|---|---|---|---|"]
    for stem in case.tables:
        spec = TABLES[stem]
        lines.append(f"| `{stem}.csv` | `{spec.column_doc()}` | {', '.join(spec.units)} | {spec.what} |")
    lines += ["",
              "* `model`: your code's name (e.g. `pysph`); several models may share a file. Not one of",
              f"  ours ({', '.join(OUR_LABELS)}):",
              "  rows of ours are our runs, and the exact solutions and data are recomputed by",
              "  `score`, never read.",
              "* The columns exactly as above, in any order; no other column. No NaN or infinity: leave",
              "  the row out where a quantity is undefined (a dry bed has no front).",
              "* Times within the case's window [0, t_end]; positions in metres in the case's frame (x",
              "  from the gate, along the bed). `score` guesses a wrong unit from the magnitudes (a front",
              "  in mm, a time in ms) and says so.",
              "* Your files are only read; `score` writes into `--out DIR` (never the results folder).",
              ""]
    return lines


def spec_text(case, params) -> str:
    """The spec of ``case`` at ``params`` (markdown)."""
    roles = "|".join(case.roles)
    lines = [f"# {case.name}: {case.title}", "",
             "What an outside code must simulate and write to be scored on this case, with",
             "",
             f"    python -m verification score {case.name} RESULTS_DIR [--as {roles}] [--set key=value ...]",
             "",
             f"`--as` says which of our models yours is scored like (default: {case.roles[0]});",
             "`--set` gives your resolution (dp, ...) and any other parameter you changed, as for",
             "`run`. Every number below is for the parameters listed at the end.", ""]
    if case.references:
        refs = sorted({key for keys in case.references.values() for key in keys})
        lines += [f"Metrics that compare with our {', '.join(refs)} run it at the same parameters (or read it",
                  "with `--reference DIR`, a run folder of ours).", ""]
    lines.append(case.spec(params).rstrip())
    lines.append("")
    lines += _formats(case)
    lines += ["## Parameters", ""]
    fields = parameter_fields(params)
    for key, value in flatten(params).items():
        meta = fields[key][1]
        lines.append(f"* `{key}` = {value!r} [{meta['unit']}]: {meta['doc']}")
    return "\n".join(lines) + "\n"
