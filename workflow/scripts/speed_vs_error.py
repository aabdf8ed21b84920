"""Snakemake script: params.entries / params.refused (see speed_vs_error.smk) ->
output.sve (results/analysis/speed_vs_error.h5)."""
from rootsweep import store
from rootsweep.analysis.speed_vs_error import collect
from rootsweep.workflow import logged

sm = snakemake  # noqa: F821 (injected by Snakemake)
with logged(sm) as log:
    ds = collect(list(sm.params.entries), list(sm.params.refused),
                 dict(getattr(sm.params, "steady", None) or {}))
    store.write(ds, sm.output.sve)
    log.info("wrote %s: %d settings; refused: %s", sm.output.sve, ds.sizes["setting"],
             ds.attrs["refused"] or "none")
