"""Snakemake script: the sweep's run files -> results/analysis/sweep.h5.

Expects (names of the rule's input/output/params/log):
    input.runs                  list of run files, growth and push (runs/<mode>/<name>.h5)
    input.packing               the compacted packing for <F_particles> / Fig. 7 (optional)
    input.triaxial              triaxial file whose friction_angle_deg the pile line uses
                                (the periodic cell's; optional)
    input.triaxial_walls        the rigid-wall box's triaxial file, reported beside it
    input.sensitivity_chamber   run files of Fig. 5a, D_chamber/D_root varied (optional)
    input.sensitivity_velocity  run files of Fig. 5b, velocity varied (optional)
    input.chamber_study         a chamber-study analysis file for Fig. 5a (optional)
    output.sweep                the sweep file to write (results/analysis/sweep.h5)
    params.boundary             D_root/D50 between the two regression regimes (default 1.0)
    params.reduction_ratios     ratios of the growth-vs-push reduction (default [0.1, 6.8])
    params.force_ratios         ratios of <F_tip>/<F_particles> (default [0.03, 6.8])
    params.steady               thresholds of the steady-state test (SteadyRule; {} defaults)
    log[0]                      log file (logging, stdout, stderr)
"""

from rootsweep.workflow import as_list, logged, named
from rootsweep.analysis.summary import analyse

sm = snakemake  # noqa: F821 (injected by Snakemake)
with logged(sm) as log:
    ds = analyse(as_list(named(sm.input, "runs")),
                 packing_path=named(sm.input, "packing"),
                 triaxial_path=named(sm.input, "triaxial"),
                 triaxial_walls_path=named(sm.input, "triaxial_walls"),
                 out_path=sm.output.sweep,
                 sensitivity_chamber=as_list(named(sm.input, "sensitivity_chamber")),
                 sensitivity_velocity=as_list(named(sm.input, "sensitivity_velocity")),
                 boundary=float(named(sm.params, "boundary", 1.0)),
                 reduction_ratios=tuple(named(sm.params, "reduction_ratios", (0.1, 6.8))),
                 force_ratios=tuple(named(sm.params, "force_ratios", (0.03, 6.8))),
                 steady=dict(named(sm.params, "steady", {}) or {}),
                 chamber_study=as_list(named(sm.input, "chamber_study")))
    log.info("wrote %s: %d ratios; slope small %.3g +/- %.3g, large %.3g +/- %.3g",
             sm.output.sweep, ds.sizes["ratio"], ds.attrs["slope_small"],
             ds.attrs["slope_small_ci95"], ds.attrs["slope_large"],
             ds.attrs["slope_large_ci95"])
