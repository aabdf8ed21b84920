# Names of the result files, derived from the config. Every number in a file name is
# spelled by rootsweep.workflow.fmt (the planned value, written exactly), so a run is found by
# its values and runs with the value its name says.
import copy

from rootsweep.config import validate as validate_sections
from rootsweep.scenes.penetration import density_scale_for, inertial_number
from rootsweep.scenes.refinement import refinement_radius
from rootsweep.scenes.sample import tall_chamber
from rootsweep.workflow import fmt

# the package's own schema checks the sample and penetration sections at once (key + range)
# the sections with the package's defaults filled in (the workflow's admissibility rules
# read these, never defaults of their own)
CHECKED = validate_sections({"sample": copy.deepcopy(config["sample"]),
                             "penetration": copy.deepcopy(config["penetration"])})
_sve = config.get("speed_vs_error", {})
validate_sections({"sample": dict(copy.deepcopy(config["sample"]),
                                  refinement=copy.deepcopy(_sve.get("refinement"))),
                   "penetration": dict(copy.deepcopy(config["penetration"]),
                                       active_zone=copy.deepcopy(_sve.get("active_zone")))})

D50 = float(config["sample"].get("D50", 0.001))
THREADS = config["threads"]
V0 = config["penetration"]["velocity"]
REP = config["penetration"].get("representation", "analytic")


def chamber_d50(ratio, per_root=None):
    """D_chamber / D50 for a ratio: max(per_root x D_root, per_d50 x D50) (paper: 20, 136)."""
    c = config["chamber"]
    k = c["per_root"] if per_root is None else per_root
    return max(k * float(ratio), c["per_d50"])


def packing_path(ratio, cd50):
    return f"results/packings/intruder_r{fmt(ratio)}_c{fmt(cd50)}.h5"


def chamber_geometry(ratio, cd50):
    """(H_chamber, tip_height) [m] of a packing (scenes/sample.py tall_chamber): room below
    the tip for penetration.max_travel and its bottom margin; the cube without it."""
    return tall_chamber(float(cd50) * D50, float(ratio) * D50, D50,
                        config["penetration"].get("max_travel"))


def intruder_sample(ratio, cd50, **extra):
    """The sample section of a packing compacted around the intruder at (ratio, cd50)."""
    height, tip = chamber_geometry(ratio, cd50)
    return dict(config["sample"], D_chamber=float(cd50) * D50, H_chamber=height,
                intruder={"ratio": float(ratio), "tip_height": tip}, **extra)


SEEDS = [int(k) for k in config["sweep"].get("seeds", [0])]
SEED_BELOW = float(config["sweep"].get("seeds_below", 1.0))


def seeds_at(ratio):
    """Packings (sample.seed values) of a sweep point: an ensemble below seeds_below, where
    one packing's grains decide the answer; the profile's own packing (seed 0) above."""
    return SEEDS if float(ratio) < SEED_BELOW else [0]


def density_scale_at(ratio, velocity=None):
    """Mass scaling of a run: penetration.density_scale, or with sweep.inertial_target set
    the largest power of 2 (at most sweep.max_density_scale) keeping the scaled inertial
    number at or below the target (scenes/penetration.py density_scale_for)."""
    target = config["sweep"].get("inertial_target")
    if not target:
        return MSCALE
    smp = CHECKED["sample"]
    return density_scale_for(V0 if velocity is None else float(velocity), float(ratio) * D50,
                             D50, smp["density"], smp["pressure"],
                             target, config["sweep"].get("max_density_scale", 16.0))


SAFETY = config["penetration"].get("safety", 0.5)
MSCALE = config["penetration"].get("density_scale", 1.0)
# the kind of critical step the penetration's safety multiplies (null: the packing's)
STEP = {"gershgorin": "s", "spectral": "sp"}[
    config["penetration"].get("time_step") or config["sample"].get("time_step", "gershgorin")]


def run_path(mode, ratio, cd50=None, velocity=None, rep=None, safety=None, mscale=None, lev="",
             step=None):
    """results/runs/<mode>_r<ratio>_c<D_chamber/D50>[_<lev>]_v<velocity>_<representation>
    _<step><safety>_m<density scale>.h5 (defaults: the profile's penetration section; lev: pr
    refined packing, az active zone, praz both; step: s = safety x the Gershgorin bound,
    sp = safety x the spectral critical step)."""
    cd50 = chamber_d50(ratio) if cd50 is None else cd50
    tag = f"_{lev}" if lev else ""
    return (f"results/runs/{mode}_r{fmt(ratio)}_c{fmt(cd50)}{tag}_v{fmt(V0 if velocity is None else velocity)}"
            f"_{REP if rep is None else rep}_{STEP if step is None else step}"
            f"{fmt(SAFETY if safety is None else safety)}"
            f"_m{fmt(MSCALE if mscale is None else mscale)}.h5")


def seed_run_path(mode, ratio, seed, **kw):
    """The run of one packing seed (seed 0: the profile's own packing)."""
    lev = "" if int(seed) == 0 else f"sd{int(seed)}"
    return run_path(mode, ratio, mscale=density_scale_at(ratio), lev=lev, **kw)


def sweep_runs():
    """Growth at every sweep ratio, push at push_ratios, each over seeds_at(ratio)."""
    runs = [seed_run_path("growth", r, k) for r in config["sweep"]["ratios"] for k in seeds_at(r)]
    runs += [seed_run_path("push", r, k) for r in config["sweep"]["push_ratios"]
             for k in seeds_at(r)]
    return runs


SENS = config["sensitivity"]


def sensitivity_chamber_runs():
    """Fig. 5a: D_chamber = k D_root exactly (no D50 floor), k from sensitivity.chamber_per_root."""
    return [run_path("growth", SENS["ratio"], k * SENS["ratio"],
                     mscale=density_scale_at(SENS["ratio"]))
            for k in SENS["chamber_per_root"]]


def sensitivity_velocity_runs():
    return [run_path("growth", SENS["ratio"], velocity=v) for v in SENS["velocities"]]


PLAIN = f"results/packings/plain_c{fmt(config['triaxial']['chamber_per_d50'])}.h5"
TRIAX = f"results/triaxial/plain_c{fmt(config['triaxial']['chamber_per_d50'])}.h5"


def periodic_triaxial_path(grains, porosity, seed=0):
    """results/triaxial/periodic_n<grains>_p<porosity>_s<seed>.h5: the periodic-cell test."""
    return f"results/triaxial/periodic_n{int(grains)}_p{fmt(porosity)}_s{int(seed)}.h5"


# the friction angle of the pile-theory line: a periodic cell at the sample's porosity
TRIAX_PERIODIC = periodic_triaxial_path(config["triaxial"].get("periodic_grains", 8000),
                                        config["sample"]["porosity"])


def triaxial_size_runs():
    """The triaxial_sizes target's tests: periodic cells (per porosity: sizes and seeds)
    and rigid-wall boxes (sample.porosity) of about the same sizes."""
    ts = config.get("triaxial_sizes")
    if not ts:
        return []
    out = []
    for entry in ts["periodic"]:
        if len(entry["grains"]) != len(entry["seeds"]):
            raise ValueError("triaxial_sizes.periodic: grains and seeds must have the same "
                             "length (packings per size)")
        out += [periodic_triaxial_path(n, entry["porosity"], k)
                for n, m in zip(entry["grains"], entry["seeds"]) for k in range(m)]
    w = ts["walls"]
    if len(w["chamber_per_d50"]) != len(w["seeds"]):
        raise ValueError("triaxial_sizes.walls: chamber_per_d50 and seeds must have the same "
                         "length (packings per box)")
    out += [f"results/triaxial/plain_c{fmt(c)}_seed{k}.h5"
            for c, m in zip(w["chamber_per_d50"], w["seeds"]) for k in range(m)]
    return out


# ---- speed against error (speed_vs_error.smk)
import math

SVE = config.get("speed_vs_error", {})
SVE_IN_MAIN = bool(SVE.get("in_main", True))


def _inertial(ratio, velocity, scale):
    """The inertial number of a run (scenes/penetration.py inertial_number) at the profile's
    density x scale and pressure."""
    smp = CHECKED["sample"]
    return inertial_number(velocity, float(ratio) * D50, D50, smp["density"] * scale,
                           smp["pressure"])


def sve_settings():
    """(entries, refused): every run of the target and the settings refused by the bound."""
    entries, refused = [], []
    ref = SVE["reference"]
    bound = config["penetration"].get("inertial_bound", 0.1)
    for ratio in SVE["ratios"]:
        # the reference and the safety lever: safety x the Gershgorin bound (a guaranteed
        # step), whatever the profile's own kind
        base = dict(velocity=ref["velocity"], rep=ref["representation"], safety=ref["safety"],
                    mscale=ref["density_scale"], step="s")
        cd = chamber_d50(ratio)
        entries.append(dict(ratio=ratio, lever="reference", value="", role="reference",
                            path=run_path("growth", ratio, cd, **base)))
        entries.append(dict(ratio=ratio, lever="default", value="", role="default",
                            path=seed_run_path("growth", ratio, 0)))
        for lever, values in SVE["levers"].items():
            for v in values:
                kw = dict(base)
                cdl = cd
                if lever == "safety":
                    kw["safety"] = v
                elif lever == "spectral":
                    # dt = v x the spectral critical step, followed through the run
                    kw["safety"] = v
                    kw["step"] = "sp"
                elif lever == "velocity":
                    kw["velocity"] = v
                elif lever == "density_scale":
                    i = _inertial(ratio, kw["velocity"], v)
                    if i > bound:
                        refused.append(dict(ratio=ratio, lever=lever, value=v,
                                            why=f"inertial number {i:.3g} > {bound}"))
                        continue
                    kw["mscale"] = v
                elif lever == "representation":
                    lo = SVE.get("chain_min_ratio", 1.0)
                    if v == "sphere_chain" and ratio < lo:
                        # the chain spheres (radius D_root/2) take grain-scale forces with the
                        # stiffness 2 Ec R_root: they overlap grains by more than half their
                        # radius and the run stops (measured at D_root/D50 = 0.1)
                        refused.append(dict(ratio=ratio, lever=lever, value=v,
                                            why=f"D_root/D50 < chain_min_ratio = {lo}: chain "
                                                f"spheres overlap grains beyond max_overlap"))
                        continue
                    kw["rep"] = v
                elif lever == "chamber_scale":
                    cdl = v * cd  # the profile's chamber, enlarged (or shrunk) by v
                elif lever == "seed":
                    kw["lev"] = f"sd{int(v)}"  # another realization of the same packing
                elif lever in ("refinement", "active_zone", "refinement+active_zone"):
                    # value: the chamber scale it runs at (1: the profile's chamber); at a
                    # scale != 1 the comparison is with the plain run of the same chamber
                    cdl = v * cd
                    walls = config["penetration"].get("walls", "fixed")
                    if "active_zone" in lever and walls != "fixed":
                        refused.append(dict(ratio=ratio, lever=lever, value=v,
                                            why=f"penetration.walls = {walls}: frozen grains "
                                                f"do not follow servo walls"))
                        continue
                    if "refinement" in lever:
                        r_ref = refinement_radius(SVE["refinement"], ratio, 1.0)  # in D50
                        if r_ref >= 0.5 * cdl:
                            refused.append(dict(ratio=ratio, lever=lever, value=v,
                                                why=f"refinement radius {r_ref:.3g} D50 "
                                                    f"reaches the walls of a {cdl:.4g} D50 "
                                                    f"chamber"))
                            continue
                    kw["lev"] = {"refinement": "pr", "active_zone": "az",
                                 "refinement+active_zone": "praz"}[lever]
                    if v != 1.0:
                        # the enlarged chamber at the profile's own settings (4x cheaper than
                        # the reference's), lever off and on: the difference is the lever's
                        prof = dict(velocity=V0, rep=REP, safety=SAFETY, mscale=MSCALE)
                        plain = run_path("growth", ratio, cdl, **prof)
                        entries.append(dict(ratio=ratio, lever="chamber_scale", value=v,
                                            role="lever", path=plain))
                        entries.append(dict(ratio=ratio, lever=lever, value=v, role="lever",
                                            path=run_path("growth", ratio, cdl, **prof,
                                                          lev=kw["lev"]),
                                            baseline=plain))
                        continue
                else:
                    raise ValueError(f"speed_vs_error.levers: unknown lever {lever!r}")
                entries.append(dict(ratio=ratio, lever=lever, value=v, role="lever",
                                    path=run_path("growth", ratio, cdl, **kw)))
    seen, unique = set(), []
    for e in entries:  # a chamber lever may be listed twice
        key = (e["ratio"], e["lever"], str(e["value"]), e["path"])
        if key not in seen:
            seen.add(key)
            unique.append(e)
    return unique, refused


# ---- benchmarks for the report (analysis.smk)
import os


def all_benchmarks(wildcards):
    """Snakemake benchmark TSVs of every simulation in the DAG (for the report's speed table)."""
    runs = sweep_runs() + sensitivity_chamber_runs() + sensitivity_velocity_runs()
    if SVE_IN_MAIN:
        runs += [e["path"] for e in sve_settings()[0]]
    stems = {os.path.splitext(os.path.basename(r))[0] for r in runs}
    names = sorted(f"results/benchmarks/{s}.tsv" for s in stems)
    packs = sorted({s.split("_", 1)[1].rsplit("_v", 1)[0].replace("_praz", "_pr")
                    .replace("_az", "").replace("_sd", "_seed") for s in stems})
    names += [f"results/benchmarks/compact_intruder_{p}.tsv" for p in packs]
    cd = fmt(config["triaxial"]["chamber_per_d50"])
    names += [f"results/benchmarks/compact_plain_c{cd}.tsv", f"results/benchmarks/triaxial_c{cd}.tsv",
              "results/benchmarks/numba_warm.tsv"]
    return names


# ---- the chamber study (chamber.smk)
from rootsweep import plan
from rootsweep.workflow import exact

CS = config.get("chamber_study") or {}
CS_WALLS = "fixed|lateral_servo|servo"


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
    """The sample section of a study packing (rootsweep.plan.study_sample)."""
    rref, comp = plan.parse_rref(w.rref)
    top, bottom = plan.parse_top(w.top)
    return plan.study_sample(config["sample"], config["penetration"].get("max_travel"),
                             CS["refinement"], w.ratio, w.unit, top, w.width, rref, w.seed,
                             comp, bottom)
