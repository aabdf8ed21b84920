# Analysis, figures and report: read stored results only (no simulation reruns).


rule analyse:
    input:
        runs=sweep_runs(),
        packing=PLAIN,
        triaxial=TRIAX_PERIODIC,
        triaxial_walls=TRIAX,
        sensitivity_chamber=sensitivity_chamber_runs(),
        sensitivity_velocity=sensitivity_velocity_runs(),
        # a stored chamber-study analysis (committed under docs/reproduction/chamber/):
        # Fig. 5a and the report draw on it without rerunning the study
        chamber_study=config["analysis"].get("chamber_study", []),
    output:
        sweep="results/analysis/sweep.h5",
    log:
        "results/logs/analyse.log",
    benchmark:
        "results/benchmarks/analyse.tsv"
    params:
        boundary=1.0,
        reduction_ratios=config["sweep"]["push_ratios"],
        force_ratios=config["analysis"]["force_ratios"],
        steady=config.get("steady", {}),
    threads: 1
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=1000,
    script:
        "../scripts/analyse.py"


rule figures:
    input:
        sweep=rules.analyse.output.sweep,
        runs=sweep_runs(),
        packing=PLAIN,
        triaxial=[TRIAX_PERIODIC, TRIAX],
    output:
        fig5=report("results/figures/fig5_sensitivity.png", caption="../report/figure.rst", category="Figures"),
        fig6=report("results/figures/fig6_force_pressure.png", caption="../report/figure.rst", category="Figures"),
        fig7=report("results/figures/fig7_contact_pdf.png", caption="../report/figure.rst", category="Figures"),
        fig8=report("results/figures/fig8_growth_vs_push.png", caption="../report/figure.rst", category="Figures"),
        speed=report("results/figures/fig_speed.png", caption="../report/figure.rst", category="Figures"),
        triaxial=report("results/figures/fig_triaxial.png", caption="../report/figure.rst", category="Figures"),
    log:
        "results/logs/figures.log",
    benchmark:
        "results/benchmarks/figures.tsv"
    params:
        fig8_ratios=config["sweep"]["push_ratios"],
    threads: 1
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=1000,
    script:
        "../scripts/figures.py"


rule report:
    input:
        sweep=rules.analyse.output.sweep,
        figures=rules.figures.output,
        # the speed-against-error study is in the main job unless the profile leaves it to
        # its own target (speed_vs_error.in_main: false; `snakemake -j2 speed_vs_error`)
        sve_figure=rules.speed_vs_error_figure.output if SVE_IN_MAIN else [],
        speed_vs_error=rules.speed_vs_error_analysis.output.sve if SVE_IN_MAIN else [],
        bench=all_benchmarks,
    output:
        report="results/report.md",
    log:
        "results/logs/report.log",
    benchmark:
        "results/benchmarks/report.tsv"
    threads: 1
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=500,
    script:
        "../scripts/report.py"


# ---- the friction angle against sample size, both boundary types (its own target)


rule triaxial_sizes_analysis:
    input:
        tests=triaxial_size_runs(),
    output:
        sizes="results/analysis/triaxial_sizes.h5",
        figure=report("results/figures/fig_triaxial_sizes.png", caption="../report/figure.rst", category="Figures"),
        curves=report("results/figures/fig_triaxial_curves.png", caption="../report/figure.rst", category="Figures"),
    log:
        "results/logs/triaxial_sizes.log",
    threads: 1
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=1000,
    script:
        "../scripts/triaxial_sizes.py"


rule triaxial_sizes:
    input:
        rules.triaxial_sizes_analysis.output,


# ---- the committed pieces of a profile with sweep.stored_runs (config/converged.yaml)


rule stored_report:
    """Analysis, figures and report of the runs stored so far under sweep.stored_runs
    (`snakemake -j1 stored_report --configfile config/converged.yaml`): no simulation."""
    input:
        runs=[r for r in sweep_runs() if PLAN.is_stored(r)],
        bench=[b for b in all_benchmarks(None) if not b.startswith("results/")],
        chamber_study=config["analysis"].get("chamber_study", []),
        # the pile line's friction angle: a stored periodic-cell test of the same grains
        triaxial=config["analysis"].get("stored_triaxial", []),
        # Fig. 7's packing: a stored plain packing of the same grains (committed, small)
        packing=config["analysis"].get("stored_packing", []),
        # the other boundary type on the same packings (analysis/bracket.py), committed
        bracket=stored_bracket(),
        # what they pair with where the profile's runs are another scene (bracket/twins/)
        bracket_twins=stored_bracket_twins(),
        # one scene at several chamber widths (analysis/width.py), committed
        widths=stored_widths(),
    output:
        sweep="results/stored/sweep.h5",
        figures=directory("results/stored/figures"),
        report="results/stored/report.md",
    log:
        "results/logs/stored_report.log",
    params:
        reduction_ratios=config["sweep"]["push_ratios"],
        force_ratios=config["analysis"]["force_ratios"],
        steady=config.get("steady", {}),
        # a stored bracket / width folder judged by the rule it was made under
        stored_steady=PLAN.stored_steady(),
        fig8_ratios=config["sweep"]["push_ratios"],
    threads: 1
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=1000,
    script:
        "../scripts/stored_report.py"
