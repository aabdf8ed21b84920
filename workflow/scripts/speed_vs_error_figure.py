"""Snakemake script: input.sve -> output[0] (PNG, PDF beside it)."""
from rootsweep.plots.speed_vs_error import fig_speed_vs_error
from rootsweep.workflow import logged

sm = snakemake  # noqa: F821 (injected by Snakemake)
with logged(sm) as log:
    log.info("wrote %s", fig_speed_vs_error(sm.input.sve, sm.output[0]))
