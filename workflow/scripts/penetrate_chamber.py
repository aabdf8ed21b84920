"""Snakemake script: one run of the chamber study (wildcards mode, ratio) of input.packing,
params.penetration the profile's penetration section with the study's walls -> output[0]."""
from rootsweep.workflow import config_file, run_cli

sm = snakemake  # noqa: F821 (injected by Snakemake)
w = sm.wildcards
with config_file({"penetration": dict(sm.params.penetration)}) as cfg:
    run_cli(sm, ["penetrate", "--packing", sm.input.packing, "--config", cfg,
                 "--mode", w.mode, "--ratio", w.ratio, "--out", sm.output[0]])
