# Names of the result files and the admissibility rules, from the package's planner
# (rootsweep.plan.sweep.SweepPlan, tested in tests/test_plan.py): every number in a file
# name is the planned value written exactly (rootsweep.workflow.fmt), so a run is found by
# its values and runs with the value its name says. The rules use the names bound here.
from rootsweep.plan import STEP_KIND, SweepPlan
from rootsweep.workflow import fmt

PLAN = SweepPlan(config)
CHECKED = PLAN.checked
D50 = PLAN.d50
THREADS = PLAN.threads
V0 = PLAN.velocity
REP = PLAN.representation
SAFETY = PLAN.safety
MSCALE = PLAN.density_scale
STEP = PLAN.step
SENS = PLAN.sens
SVE = PLAN.sve
SVE_IN_MAIN = PLAN.sve_in_main
PLAIN = PLAN.plain
TRIAX = PLAN.triax
TRIAX_PERIODIC = PLAN.triax_periodic

chamber_d50 = PLAN.chamber_d50
packing_path = PLAN.packing_path
chamber_geometry = PLAN.chamber_geometry
intruder_sample = PLAN.intruder_sample
plain_sample = PLAN.plain_sample
seeds_at = PLAN.seeds_at
density_scale_at = PLAN.density_scale_at
run_path = PLAN.run_path
seed_run_path = PLAN.seed_run_path
sweep_runs = PLAN.sweep_runs
sensitivity_chamber_runs = PLAN.sensitivity_chamber_runs
sensitivity_velocity_runs = PLAN.sensitivity_velocity_runs
periodic_triaxial_path = PLAN.periodic_triaxial_path
triaxial_size_runs = PLAN.triaxial_size_runs
sve_settings = PLAN.sve_settings
stored_bracket = PLAN.stored_bracket
stored_bracket_twins = PLAN.stored_bracket_twins
stored_widths = PLAN.stored_widths


def all_benchmarks(wildcards):
    """Snakemake benchmark TSVs of every simulation in the DAG (for the report's speed table)."""
    return PLAN.all_benchmarks()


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
