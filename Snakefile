# rootsweep: the reproduction DAG (paper Section III).
#   numba_warm -> compaction (one packing per ratio and chamber) -> triaxial
#   -> sensitivity (chamber, velocity) -> growth sweep + push runs -> analysis -> figures
#   -> report.   Profiles: config/config.yaml (default), config/smoke.yaml, config/paper.yaml.
from snakemake.utils import min_version, validate

min_version("8.0")


configfile: "config/config.yaml"


validate(config, "workflow/schemas/config.schema.yaml")


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/numba.smk"
include: "workflow/rules/sample.smk"
include: "workflow/rules/penetration.smk"
include: "workflow/rules/speed_vs_error.smk"
include: "workflow/rules/chamber.smk"
include: "workflow/rules/analysis.smk"
include: "workflow/rules/bench.smk"


rule all:
    input:
        rules.report.output,
    default_target: True
