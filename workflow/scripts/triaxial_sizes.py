"""Snakemake script: the triaxial_sizes tests -> results/analysis/triaxial_sizes.h5 and its
figures (angles against sample size; the curves of the largest sample of each kind)."""
from rootsweep.workflow import as_list, logged
from rootsweep.analysis.triaxial import size_series, size_table
from rootsweep import plots

sm = snakemake  # noqa: F821 (injected by Snakemake)
with logged(sm) as log:
    tests = as_list(sm.input.tests)
    ds = size_series(tests, sm.output.sizes)
    for b, p, n, k, m, e, c, ce in zip(ds["boundary"].values, ds["porosity_target"].values,
                                       ds["grains"].values, ds["packings"].values,
                                       ds["peak_mean"].values, ds["peak_sem"].values,
                                       ds["critical_state_mean"].values,
                                       ds["critical_state_sem"].values):
        log.info("%s, target porosity %g, %d grains, %d packings: peak %.2f +/- %.2f deg, "
                 "critical state %.2f +/- %.2f deg", b, p, n, k, m, e, c, ce)
    log.info("table (README):\n%s", size_table(ds))
    plots.fig_triaxial_sizes(sm.output.sizes, sm.output.figure)
    # the curves: the first packing of the largest sample of each (boundary, porosity)
    best = {}
    for path, b, p, n, s in zip(ds["test_path"].values, ds["test_boundary"].values,
                                ds["test_porosity_target"].values, ds["test_grains"].values,
                                ds["test_seed"].values):
        key = (str(b), float(p))
        if key not in best or n > best[key][0] or (n == best[key][0] and s < best[key][1]):
            best[key] = (n, s, str(path))
    plots.fig_triaxial([v[2] for v in best.values()], sm.output.curves)
