# rootsweep: the reproduction DAG. Stages live in workflow/rules/*.smk.
# At this stage of the project the DAG holds the core's throughput benchmark; the soil
# sample, penetration, analysis and figure stages are added by their issues.

configfile: "config/config.yaml"


include: "workflow/rules/bench.smk"


rule all:
    input:
        rules.bench_all.input,
    default_target: True
