"""``python -m verification report``: run every case, write one folder each and report.md.

Default resolution is each case's default (the one ``run`` uses); ``--full`` applies the
case's ``full_overrides`` (paper resolution, e.g. dp = 3 mm for laigle-a), which takes
hours on 2 cores. The report lists, per case, every metric with tolerance and pass flag,
the wall time per model, and links the figures.
"""
import time
from pathlib import Path

from .casefile import case_file_text
from .cases import CASES
from .overrides import apply_overrides
from .output import prepare_output_folder

__all__ = ["write_report"]


def write_report(out_dir, full=False, progress=True, log=print, case_names=None, ci=False) -> bool:
    """Run the cases into ``out_dir/CASE`` and write ``out_dir/report.md``; True if all pass.

    ``full``: each case's ``full_overrides`` (paper resolution); ``ci``: its ``ci_overrides``
    (what ``pytest verification/`` runs); neither: the defaults."""
    if full and ci:
        raise ValueError("choose --full or --ci, not both")
    from .__main__ import run_case

    out_dir = Path(out_dir)
    lines = ["# Verification report", "",
             f"Resolution: {'full (paper)' if full else ('CI' if ci else 'default')}; generated "
             f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}.", ""]
    all_passed = True
    for name in case_names or CASES:
        case = CASES[name]
        overrides = case.full_overrides if full else (case.ci_overrides if ci else ())
        params = apply_overrides(case.parameters, overrides)
        folder = prepare_output_folder(out_dir / name, overwrite=True)
        models = case.models_in_full if full else case.models_by_default
        # the resolved case file, as run writes it: `score CASE FOLDER` reads its parameters
        (folder / "case.toml").write_text(case_file_text(case, params, models=models))
        log(f"== {name}")
        start = time.perf_counter()
        try:
            result = run_case(case, params, models, folder, progress=progress, log=log)
        except Exception as error:  # a case that crashes is reported, the others still run
            all_passed = False
            lines += [f"## {name}: {case.title}", "", f"**crashed**: `{type(error).__name__}: "
                      f"{error}`", ""]
            log(f"{name} crashed: {error}")
            continue
        wall = time.perf_counter() - start
        all_passed &= result.passed
        lines += [f"## {name}: {case.title}", "",
                  f"Models: {', '.join(models)}; dp = {params.dp:g} m"
                  f"{f' (SPH dp = {params.sph_dp:g} m)' if 'sph' in models and hasattr(params, 'sph_dp') else ''}"
                  f"{' (' + ', '.join(overrides) + ')' if overrides else ''}; wall time {wall:.1f} s "
                  f"({', '.join(f'{k} {v:.1f} s' for k, v in result.wall_time_s.items())}); "
                  f"{'all metrics passed' if result.passed else 'FAILED'}.", "",
                  "| metric | value | must be | unit | passed | bound | what |",
                  "|---|---|---|---|---|---|---|"]
        for m in result.metrics:
            lines.append(f"| {m.name} | {m.value:.4g} | {m.comparison} {m.tolerance:.3g} | {m.unit} | "
                         f"{'yes' if m.passed else ('no' if m.asserted else 'info')} | {m.bound} | "
                         f"{m.description.replace('|', '&#124;')} |")
        lines.append("")
        for note in result.notes:
            lines.append(f"- {note}")
        for stem in result.figures:
            lines.append(f"![{stem}]({name}/{stem}.png)")
        lines.append("")
    (out_dir / "report.md").write_text("\n".join(lines) + "\n")
    log(f"report written to {out_dir / 'report.md'}")
    return all_passed
