# The soil sample: compaction around the intruder (one packing per ratio and chamber),
# and a plain packing for the triaxial test.


rule compact_intruder:
    input:
        warm=rules.numba_warm.output,
    output:
        "results/packings/intruder_r{ratio}_c{cd50}.h5",
    wildcard_constraints:
        cd50=r"[0-9.]+",
    log:
        "results/logs/compact_intruder_r{ratio}_c{cd50}.log",
    benchmark:
        "results/benchmarks/compact_intruder_r{ratio}_c{cd50}.tsv"
    params:
        sample=lambda w: intruder_sample(w.ratio, w.cd50),
    threads: THREADS
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=2000,
    script:
        "../scripts/compact.py"


rule compact_intruder_refined:
    """The same packing with particle refinement (speed_vs_error.refinement): grains of
    the PSD near the axis, coarser shells towards the walls."""
    input:
        warm=rules.numba_warm.output,
    output:
        "results/packings/intruder_r{ratio}_c{cd50}_pr.h5",
    wildcard_constraints:
        cd50=r"[0-9.]+",
    log:
        "results/logs/compact_intruder_r{ratio}_c{cd50}_pr.log",
    benchmark:
        "results/benchmarks/compact_intruder_r{ratio}_c{cd50}_pr.tsv"
    params:
        sample=lambda w: intruder_sample(w.ratio, w.cd50, refinement=dict(SVE["refinement"])),
    threads: THREADS
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=2000,
    script:
        "../scripts/compact.py"


rule compact_intruder_quarter:
    """The quarter x >= 0, y >= 0 of the packing about the intruder axis (sample.sector =
    quarter: its x_min and y_min walls the symmetry planes; chamber.quarter)."""
    input:
        warm=rules.numba_warm.output,
    output:
        "results/packings/intruder_r{ratio}_c{cd50}_q.h5",
    wildcard_constraints:
        cd50=r"[0-9.]+",
    log:
        "results/logs/compact_intruder_r{ratio}_c{cd50}_q.log",
    benchmark:
        "results/benchmarks/compact_intruder_r{ratio}_c{cd50}_q.tsv"
    params:
        sample=lambda w: intruder_sample(w.ratio, w.cd50, sector="quarter"),
    threads: THREADS
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=2000,
    script:
        "../scripts/compact.py"


rule compact_intruder_quarter_seed:
    """The quarter chamber's packing from another random cloud (sample.seed = {seed}): the
    quarter's spread between realizations, beside the full chamber's."""
    input:
        warm=rules.numba_warm.output,
    output:
        "results/packings/intruder_r{ratio}_c{cd50}_q_seed{seed}.h5",
    wildcard_constraints:
        cd50=r"[0-9.]+",
        seed=r"[0-9]+",
    log:
        "results/logs/compact_intruder_r{ratio}_c{cd50}_q_seed{seed}.log",
    benchmark:
        "results/benchmarks/compact_intruder_r{ratio}_c{cd50}_q_seed{seed}.tsv"
    params:
        sample=lambda w: dict(intruder_sample(w.ratio, w.cd50, sector="quarter"),
                              seed=int(w.seed)),
    threads: THREADS
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=2000,
    script:
        "../scripts/compact.py"


rule compact_intruder_seed:
    """The same packing from another random cloud (sample.seed = {seed}): the spread between
    realizations, the noise floor of every lever that changes the packing."""
    input:
        warm=rules.numba_warm.output,
    output:
        "results/packings/intruder_r{ratio}_c{cd50}_seed{seed}.h5",
    wildcard_constraints:
        cd50=r"[0-9.]+",
        seed=r"[0-9]+",
    log:
        "results/logs/compact_intruder_r{ratio}_c{cd50}_seed{seed}.log",
    benchmark:
        "results/benchmarks/compact_intruder_r{ratio}_c{cd50}_seed{seed}.tsv"
    params:
        sample=lambda w: dict(intruder_sample(w.ratio, w.cd50), seed=int(w.seed)),
    threads: THREADS
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=2000,
    script:
        "../scripts/compact.py"


rule compact_plain:
    input:
        warm=rules.numba_warm.output,
    output:
        "results/packings/plain_c{cd50}.h5",
    wildcard_constraints:
        cd50=r"[0-9.]+",
    log:
        "results/logs/compact_plain_c{cd50}.log",
    benchmark:
        "results/benchmarks/compact_plain_c{cd50}.tsv"
    params:
        sample=lambda w: plain_sample(w.cd50),
    threads: THREADS
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=2000,
    script:
        "../scripts/compact.py"


rule compact_plain_seed:
    input:
        warm=rules.numba_warm.output,
    output:
        "results/packings/plain_c{cd50}_seed{seed}.h5",
    wildcard_constraints:
        cd50=r"[0-9.]+",
        seed=r"[0-9]+",
    log:
        "results/logs/compact_plain_c{cd50}_seed{seed}.log",
    benchmark:
        "results/benchmarks/compact_plain_c{cd50}_seed{seed}.tsv"
    params:
        sample=lambda w: plain_sample(w.cd50, w.seed),
    threads: THREADS
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=2000,
    script:
        "../scripts/compact.py"


rule triaxial_periodic:
    input:
        warm=rules.numba_warm.output,
    output:
        "results/triaxial/periodic_n{grains}_p{porosity}_s{seed}.h5",
    wildcard_constraints:
        grains=r"[0-9]+",
        porosity=r"[0-9.]+",
        seed=r"[0-9]+",
    log:
        "results/logs/triaxial_periodic_n{grains}_p{porosity}_s{seed}.log",
    benchmark:
        "results/benchmarks/triaxial_periodic_n{grains}_p{porosity}_s{seed}.tsv"
    params:
        sample=lambda w: dict(config["sample"], porosity=float(w.porosity), seed=int(w.seed),
                              D_chamber=config["triaxial"]["chamber_per_d50"] * D50),
    threads: THREADS
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=4000,
    script:
        "../scripts/triaxial_periodic.py"


rule triaxial:
    input:
        packing="results/packings/plain_c{name}.h5",
    output:
        "results/triaxial/plain_c{name}.h5",
    wildcard_constraints:
        name=r"[0-9.]+(_seed[0-9]+)?",
    log:
        "results/logs/triaxial_c{name}.log",
    benchmark:
        "results/benchmarks/triaxial_c{name}.tsv"
    threads: THREADS
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=2000,
    script:
        "../scripts/triaxial.py"
