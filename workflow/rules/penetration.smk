# Penetration runs: growth and push, any ratio, chamber, velocity and representation;
# step s: dt = safety x the Gershgorin bound, sp: safety x the spectral critical step.

rule penetrate:
    input:
        packing="results/packings/intruder_r{ratio}_c{cd50}.h5",
    output:
        "results/runs/{mode}_r{ratio}_c{cd50}_v{velocity}_{rep}_{step}{safety}_m{mscale}.h5",
    wildcard_constraints:
        mode="growth|push",
        rep="analytic|sphere_chain",
        cd50=r"[0-9.]+",
        mscale=r"[0-9.]+",
        step="s|sp",
        safety=r"[0-9.]+",
    log:
        "results/logs/{mode}_r{ratio}_c{cd50}_v{velocity}_{rep}_{step}{safety}_m{mscale}.log",
    benchmark:
        "results/benchmarks/{mode}_r{ratio}_c{cd50}_v{velocity}_{rep}_{step}{safety}_m{mscale}.tsv"
    params:
        penetration=lambda w: dict(config["penetration"], safety=float(w.safety),
                                   density_scale=float(w.mscale), time_step=STEP_KIND[w.step]),
    threads: THREADS
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=3000,
    script:
        "../scripts/penetrate.py"


rule penetrate_levers:
    """Runs with the scale levers of speed_vs_error: lev = pr (refined packing), az (active
    zone: speed_vs_error.active_zone), praz (both), sd<k> (the packing of seed k), q (the
    quarter chamber's packing: chamber.quarter) or qsd<k> (the quarter's of seed k)."""
    input:
        packing=lambda w: (f"results/packings/intruder_r{w.ratio}_c{w.cd50}"
                           + (f"_{w.lev.replace('sd', 'seed')}" if w.lev.startswith("sd")
                              else f"_q_seed{w.lev[3:]}" if w.lev.startswith("qsd")
                              else "_pr" if "pr" in w.lev else "_q" if w.lev == "q"
                              else "") + ".h5"),
    output:
        "results/runs/{mode}_r{ratio}_c{cd50}_{lev}_v{velocity}_{rep}_{step}{safety}_m{mscale}.h5",
    wildcard_constraints:
        mode="growth|push",
        rep="analytic|sphere_chain",
        cd50=r"[0-9.]+",
        lev="pr|az|praz|q|qsd[0-9]+|sd[0-9]+",
        step="s|sp",
        safety=r"[0-9.]+",
    log:
        "results/logs/{mode}_r{ratio}_c{cd50}_{lev}_v{velocity}_{rep}_{step}{safety}_m{mscale}.log",
    benchmark:
        "results/benchmarks/{mode}_r{ratio}_c{cd50}_{lev}_v{velocity}_{rep}_{step}{safety}_m{mscale}.tsv"
    params:
        penetration=lambda w: dict(config["penetration"], safety=float(w.safety),
                                   density_scale=float(w.mscale),
                                   active_zone=(dict(SVE["active_zone"]) if "az" in w.lev
                                                else None),
                                   time_step=STEP_KIND[w.step]),
    threads: THREADS
    conda:
        "../envs/rootsweep.yaml"
    resources:
        mem_mb=3000,
    script:
        "../scripts/penetrate.py"


rule sensitivity:
    input:
        chamber=sensitivity_chamber_runs(),
        velocity=sensitivity_velocity_runs(),


rule sweep:
    input:
        sweep_runs(),


rule point:
    """One sweep point (every seed, growth and push) as its own target:
    `snakemake -j2 results/points/r6.8.md --configfile config/converged.yaml`."""
    input:
        runs=lambda w: PLAN.point_runs(w.ratio),
    output:
        "results/points/r{ratio}.md",
    log:
        "results/logs/point_r{ratio}.log",
    params:
        steady=config.get("steady", {}),
    threads: 1
    conda:
        "../envs/rootsweep.yaml"
    script:
        "../scripts/point.py"
