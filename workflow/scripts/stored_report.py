"""Snakemake script: the committed runs of a profile with sweep.stored_runs (the converged
profile's pieces, docs/reproduction/converged/long7/runs/ and runs/) -> their analysis, figures and report,
whatever points are stored so far (the full analysis needs every point: rule analyse).

Expects: input.runs (the stored run files), input.bench (their benchmark TSVs),
input.chamber_study (stored chamber-study analyses), input.triaxial (a stored periodic
triaxial test whose peak angle the pile line uses; optional), input.packing (a stored plain
packing for Fig. 7 and <F_tip>/<F_particles>; optional), input.bracket (stored runs of the
other boundary type on the same packings; optional), input.bracket_twins (the runs they pair
with where the profile's are another scene; optional), input.widths (stored runs of one scene at
several chamber widths; optional), output.sweep, output.figures (a
folder), output.report, params (reduction_ratios, force_ratios, steady, stored_steady,
fig8_ratios), log[0].
"""
from pathlib import Path

from rootsweep import plots
from rootsweep.analysis.summary import analyse
from rootsweep.report import write_report
from rootsweep.workflow import as_list, logged, named

sm = snakemake  # noqa: F821 (injected by Snakemake)
with logged(sm) as log:
    runs = as_list(named(sm.input, "runs"))
    if not runs:
        raise ValueError("stored_report: no stored run (sweep.stored_runs holds none of the "
                         "profile's runs; store a point first: workflow/scripts/store_point.py)")
    packing = (as_list(named(sm.input, "packing")) or [None])[0]
    ds = analyse(runs, packing_path=packing, out_path=sm.output.sweep,
                 reduction_ratios=tuple(sm.params.reduction_ratios),
                 force_ratios=tuple(sm.params.force_ratios),
                 steady=dict(sm.params.steady or {}),
                 triaxial_path=(as_list(named(sm.input, "triaxial")) or [None])[0],
                 chamber_study=as_list(named(sm.input, "chamber_study")),
                 bracket=as_list(named(sm.input, "bracket")),
                 bracket_twins=as_list(named(sm.input, "bracket_twins")),
                 widths=as_list(named(sm.input, "widths")),
                 stored_steady=dict(getattr(sm.params, "stored_steady", None) or {}))
    folder = Path(sm.output.figures)
    folder.mkdir(parents=True, exist_ok=True)
    names = plots.FIGURE_NAMES
    plots.fig5_sensitivity(sm.output.sweep, folder / names["fig5"])
    plots.fig6_force_pressure(sm.output.sweep, folder / names["fig6"])
    if packing is not None:
        plots.fig7_contact_forces(packing, folder / names["fig7"], sm.output.sweep)
    plots.fig8_growth_vs_push(runs, folder / names["fig8"], tuple(sm.params.fig8_ratios),
                              sm.output.sweep)
    plots.fig_speed(sm.output.sweep, folder / names["speed"])
    write_report(sm.output.sweep, folder, sm.output.report,
                 bench_records=as_list(named(sm.input, "bench")) or None)
    log.info("stored pieces: %d runs at %d ratios -> %s", len(runs), ds.sizes["ratio"],
             sm.output.report)
