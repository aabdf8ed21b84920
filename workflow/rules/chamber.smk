# The chamber-width study (issue 12; its own target, `snakemake -j2 chamber_study`): at one
# D_root/D50, growth and push, rigid walls (BC3-like) and side walls held at the sample
# pressure (BC1-like), the chamber widened from 2 to 20 D_root in slabs of one height (the
# tip chamber_study.tip_depth below the top, the travel and its margin below: only the
# lateral boundary changes); the wide packings refined (R_ref = rref, chosen from the
# refinement test at one width where the unrefined packing is affordable). File names are
# key~value pairs, values written exactly (rootsweep.workflow.exact / name_values).
from rootsweep import plan
from rootsweep.workflow import exact

CS = config.get("chamber_study") or {}
CS_WALLS = "fixed|lateral_servo|servo"


def cs_unit(study):
    """'root' (widths, tip depth and R_ref in D_root) or 'd50' (in D50)."""
    return study.get("unit", "root")


def cs_tag(study, width, rref, seed):
    u = cs_unit(study)
    return (f"ratio~{exact(study['ratio'])}_top~{exact(study['tip_depth'])}"
            f"_w{u}~{exact(width)}_rref~{'none' if rref is None else exact(rref)}"
            f"_seed~{int(seed)}")


def cs_packing(study, width, rref, seed):
    return f"results/chamber/packings/{cs_tag(study, width, rref, seed)}.h5"


def cs_run(study, mode, walls, width, rref, seed):
    return f"results/chamber/runs/mode~{mode}_walls~{walls}_{cs_tag(study, width, rref, seed)}.h5"


def cs_study(ratio):
    for st in CS.get("studies", []):
        if exact(st["ratio"]) == ratio:
            return st
    raise ValueError(f"chamber_study: no study at ratio {ratio}")


def cs_runs(study):
    """Every run of one study (rootsweep.plan.study_runs: the width series and the
    refinement test; the study's refused cases left out)."""
    return [r["path"] for r in plan.study_runs(study, CS["modes"], CS["walls"])]


def cs_sample(w):
    """The sample section of a study packing (wildcards ratio, top, unit, width, rref, seed)."""
    ratio = float(w.ratio)
    scale = ratio * D50 if w.unit == "root" else D50
    width = float(w.width) * scale
    height, tip = tall_chamber(width, ratio * D50, D50, config["penetration"].get("max_travel"),
                               tip_depth=float(w.top) * scale)
    smp = dict(config["sample"], D_chamber=width, H_chamber=height, seed=int(w.seed),
               intruder={"ratio": ratio, "tip_height": tip})
    if w.rref != "none":
        # R_ref = max(per_root D_root, per_d50 D50, D_root / 2 + 2 D50): the study's rref
        # sets the term of its unit, the other one is off
        ref = dict(CS["refinement"], per_root=0.0, per_d50=0.0)
        ref["per_root" if w.unit == "root" else "per_d50"] = float(w.rref)
        smp["refinement"] = ref
    return smp


rule compact_chamber:
    input:
        warm=rules.numba_warm.output,
    output:
        "results/chamber/packings/ratio~{ratio}_top~{top}_w{unit}~{width}_rref~{rref}_seed~{seed}.h5",
    wildcard_constraints:
        unit="root|d50",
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
