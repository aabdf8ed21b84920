"""Snakemake script: compact wildcards.grains grains of params.sample into a periodic cell and
shear it (rootsweep triaxial --periodic) -> output[0]."""
from rootsweep.workflow import config_file, run_cli

sm = snakemake  # noqa: F821 (injected by Snakemake)
with config_file({"sample": dict(sm.params.sample)}) as cfg:
    run_cli(sm, ["triaxial", "--periodic", "--config", cfg, "--grains", sm.wildcards.grains,
                 "--out", sm.output[0]])
