"""Snakemake script: stored results -> the figures (PNG, with the PDF beside each).

Expects:
    input.sweep     results/analysis/sweep.h5
    input.runs      list of run files (Fig. 8 reads their pressure traces)
    input.packing   the compacted packing (Fig. 7; optional: Fig. 7 is then skipped)
    output          either named PNG paths  fig5, fig6, fig7, fig8, speed  (each optional;
                    declare the PDFs too if the DAG needs them: same path, .pdf), or
                    output.figures, a directory() in which the standard names are written
                    (fig5_sensitivity, fig6_force_pressure, fig7_contact_pdf,
                    fig8_growth_vs_push, fig_speed; .png and .pdf)
    input.triaxial  triaxial files of fig_triaxial (optional)
    params.fig8_ratios   ratios of the Fig. 8 panels (default [0.1, 6.8])
    log[0]          log file
"""
from pathlib import Path

from rootsweep.workflow import as_list, logged, named
from rootsweep import plots

sm = snakemake  # noqa: F821 (injected by Snakemake)
with logged(sm) as log:
    sweep = sm.input.sweep
    runs = as_list(named(sm.input, "runs"))
    packing = named(sm.input, "packing")
    ratios = tuple(named(sm.params, "fig8_ratios", (0.1, 6.8)))
    folder = named(sm.output, "figures")
    out = {k: (Path(folder) / name if folder else named(sm.output, k))
           for k, name in plots.FIGURE_NAMES.items()}
    jobs = {
        "fig5": lambda p: plots.fig5_sensitivity(sweep, p),
        "fig6": lambda p: plots.fig6_force_pressure(sweep, p),
        "fig7": lambda p: plots.fig7_contact_forces(packing, p, sweep),
        "fig8": lambda p: plots.fig8_growth_vs_push(runs, p, ratios, sweep),
        "speed": lambda p: plots.fig_speed(sweep, p),
        "triaxial": lambda p: plots.fig_triaxial(as_list(named(sm.input, "triaxial")), p),
    }
    for key, job in jobs.items():
        if out[key] is None or (key == "fig7" and packing is None):
            log.info("%s: not requested or no input, skipped", key)
            continue
        log.info("%s: wrote %s", key, ", ".join(str(p) for p in job(out[key])))
