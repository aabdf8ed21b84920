# The chamber-width study (issue 12; its own target, `snakemake -j2 chamber_study`): at one
# D_root/D50, growth and push, rigid walls (BC3-like) and side walls held at the sample
# pressure (BC1-like), the chamber widened from 2 to 20 D_root in slabs of one height (the
# tip chamber_study.tip_depth below the top, the travel and its margin below: only the
# lateral boundary changes); the wide packings refined (R_ref = rref, chosen from the
# refinement test at one width where the unrefined packing is affordable). File names are
# key~value pairs, values written exactly (rootsweep.workflow.exact / name_values). The
# helpers (cs_study, cs_runs, cs_sample) are in common.smk.


rule compact_chamber:
    input:
        warm=rules.numba_warm.output,
    output:
        "results/chamber/packings/ratio~{ratio}_top~{top}_w{unit}~{width}_rref~{rref}_seed~{seed}.h5",
    wildcard_constraints:
        unit="root|d50",
        rref=r"(none|[0-9.e+-]+)(_comp~growth)?",
        top=r"[0-9.e+-]+(_bot~[0-9.e+-]+)?",
        seed=r"[0-9]+",
    log:
        "results/chamber/logs/compact_ratio~{ratio}_top~{top}_w{unit}~{width}_rref~{rref}_seed~{seed}.log",
    benchmark:
        "results/chamber/benchmarks/compact_ratio~{ratio}_top~{top}_w{unit}~{width}_rref~{rref}_seed~{seed}.tsv"
    params:
        sample=cs_sample,
    threads: THREADS
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=4000,
    script:
        "../scripts/compact.py"


rule penetrate_chamber:
    input:
        packing="results/chamber/packings/ratio~{ratio}_top~{top}_w{unit}~{width}_rref~{rref}_seed~{seed}.h5",
    output:
        "results/chamber/runs/mode~{mode}_walls~{walls}_ratio~{ratio}_top~{top}_w{unit}~{width}_rref~{rref}_seed~{seed}.h5",
    wildcard_constraints:
        mode="growth|push",
        walls=CS_WALLS,
        unit="root|d50",
        rref=r"(none|[0-9.e+-]+)(_comp~growth)?",
        top=r"[0-9.e+-]+(_bot~[0-9.e+-]+)?",
        seed=r"[0-9]+",
    log:
        "results/chamber/logs/mode~{mode}_walls~{walls}_ratio~{ratio}_top~{top}_w{unit}~{width}_rref~{rref}_seed~{seed}.log",
    benchmark:
        "results/chamber/benchmarks/mode~{mode}_walls~{walls}_ratio~{ratio}_top~{top}_w{unit}~{width}_rref~{rref}_seed~{seed}.tsv"
    params:
        penetration=lambda w: dict(config["penetration"], walls=w.walls),
    threads: THREADS
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=4000,
    script:
        "../scripts/penetrate_chamber.py"


rule chamber_analysis:
    input:
        runs=lambda w: cs_runs(cs_study(w.ratio)),
    output:
        analysis="results/chamber/analysis_ratio~{ratio}.h5",
        figure="results/chamber/fig5_chamber_ratio~{ratio}.png",
        curves="results/chamber/fig_chamber_curves_ratio~{ratio}.png",
        depth="results/chamber/fig_chamber_depth_ratio~{ratio}.png",
    log:
        "results/chamber/logs/analysis_ratio~{ratio}.log",
    params:
        steady=config.get("steady", {}),
        study=lambda w: dict(cs_study(w.ratio), walls=CS["walls"], modes=CS["modes"]),
    threads: 1
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=1000,
    script:
        "../scripts/chamber_analysis.py"


rule chamber_study:
    input:
        [f"results/chamber/analysis_ratio~{exact(st['ratio'])}.h5" for st in CS.get("studies", [])],
