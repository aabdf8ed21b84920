# Speed against error of the scale levers (issue 6): at each ratio, a reference run at the
# finest setting, then one lever changed at a time; plus the default profile's own run.
# The settings come from sve_settings() in common.smk.


rule speed_vs_error_analysis:
    input:
        [e["path"] for e in sve_settings()[0]],
    output:
        sve="results/analysis/speed_vs_error.h5",
    log:
        "results/logs/speed_vs_error.log",
    benchmark:
        "results/benchmarks/speed_vs_error.tsv"
    params:
        entries=sve_settings()[0],
        refused=sve_settings()[1],
        steady=config.get("steady", {}),
    threads: 1
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=500,
    script:
        "../scripts/speed_vs_error.py"


rule speed_vs_error_figure:
    input:
        sve=rules.speed_vs_error_analysis.output.sve,
    output:
        report("results/figures/speed_vs_error.png", caption="../report/figure.rst",
               category="Figures"),
    log:
        "results/logs/speed_vs_error_figure.log",
    benchmark:
        "results/benchmarks/speed_vs_error_figure.tsv"
    threads: 1
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=500,
    script:
        "../scripts/speed_vs_error_figure.py"


rule speed_vs_error:
    input:
        rules.speed_vs_error_analysis.output.sve,
        rules.speed_vs_error_figure.output,
