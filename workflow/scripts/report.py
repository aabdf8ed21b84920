"""Snakemake script: sweep file + figures + benchmark TSVs -> results/report.md.

Expects:
    input.sweep            results/analysis/sweep.h5
    input.figures          the figure PNGs (list) or the figures directory; the report links
                           the standard names found in that folder (relative paths)
    input.bench            Snakemake benchmark TSV files (list, optional), labelled by stem
    input.speed_vs_error   results/analysis/speed_vs_error.h5 (optional)
    output.report          results/report.md
    log[0]                 log file
"""
from pathlib import Path

from rootsweep.workflow import as_list, logged, named
from rootsweep.report import write_report

sm = snakemake  # noqa: F821 (injected by Snakemake)
with logged(sm) as log:
    figs = as_list(named(sm.input, "figures"))
    if not figs:
        raise ValueError("report.py needs input.figures (PNG files or the figures folder)")
    folder = Path(figs[0]) if Path(figs[0]).is_dir() else Path(figs[0]).parent
    bench = as_list(named(sm.input, "bench")) or None
    path = write_report(sm.input.sweep, folder, sm.output.report, bench_records=bench,
                        speed_vs_error_path=named(sm.input, "speed_vs_error") or None)
    log.info("wrote %s", path)
