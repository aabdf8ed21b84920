"""Snakemake script: the chamber study's runs -> output.analysis (HDF5) and its figures."""
from rootsweep.workflow import as_list, logged, named

sm = snakemake  # noqa: F821 (injected by Snakemake)
with logged(sm) as log:
    from rootsweep import store
    from rootsweep.analysis.chamber import chamber_dataset, study_tables
    from rootsweep.analysis.steady_state import SteadyRule
    from rootsweep.plots.chamber import fig_chamber, fig_chamber_curves, fig_chamber_depth

    ds = chamber_dataset(as_list(named(sm.input, "runs")), dict(sm.params.study),
                         SteadyRule.from_config(dict(named(sm.params, "steady", {}) or {})))
    store.write(ds, sm.output.analysis)
    fig_chamber(ds, sm.output.figure)
    fig_chamber_curves(ds, sm.output.curves)
    if named(sm.output, "depth", None):
        fig_chamber_depth(ds, sm.output.depth)
    log.info("wrote %s: %d runs, %d steady; converged width %s",
             sm.output.analysis, ds.sizes["run"], int(ds["steady"].sum()),
             {k: v for k, v in ds.attrs.items() if k.startswith("converged_width")})
    for name, table in study_tables(ds):
        log.info("%s:\n%s", name, table)
