"""`rootsweep estimate`: the cost model against its own ingredients."""

import math

import pytest
import yaml

from rootsweep import config as cfgmod
from rootsweep.estimate import active_grains, estimate, grains, refined_grains
from rootsweep.scenes.sample import grain_count


def paper():
    with open("config/paper.yaml") as f:
        return yaml.safe_load(f)


def test_refined_grain_count_is_the_samples():
    """The estimate's refined count is the count the compaction would lay out."""
    cfg = paper()
    smp = cfgmod.validate({"sample": dict(cfg["sample"], D_chamber=0.136,
                                          intruder={"ratio": 6.8},
                                          refinement=cfg["speed_vs_error"]["refinement"])})
    assert refined_grains(6.8, 136, cfg) == grain_count(smp["sample"])
    plain = grains(6.8, 136, 0.001, 0.39)
    assert refined_grains(6.8, 136, cfg) < 0.1 * plain  # most of the chamber is coarse


def test_active_grains_is_the_zone_sphere():
    cfg = paper()
    az = cfg["speed_vs_error"]["active_zone"]
    r = 2.1 * max(az["per_root"] * 6.8e-3, az["per_d50"] * 1e-3)
    v = 4 / 3 * math.pi * r ** 3 * (1 - 0.39)
    n = active_grains(6.8, cfg, 1e9)
    assert n == pytest.approx(v / (4 / 3 * math.pi * (0.65 ** 4 - 0.35 ** 4) / 1.2 * 1e-9))
    assert active_grains(6.8, cfg, 10.0) == 10.0  # never more than the packing


def test_levers_lower_the_paper_profiles_cost():
    cfg = paper()
    plain = sum(r[3] for r in estimate(cfg))
    with_levers = sum(r[3] for r in estimate(cfg, levers=True))
    assert with_levers < 0.2 * plain
    assert plain == pytest.approx(5149, rel=0.02)  # the figure quoted in the README


def test_a_refined_grown_slab_profile_is_estimated_as_laid_out():
    """With sample.refinement, chamber.tip_depth and radius growth: the grain count is the
    one the compaction lays out for that packing, and the compaction's steps the growth's."""
    from rootsweep.estimate import COMPACTION_STEPS, GROWTH_COMPACTION_STEPS, run_cost
    from rootsweep.plan import SweepPlan
    cfg = yaml.safe_load(open("config/config.yaml"))
    cfg["chamber"] = {"per_root": 10, "per_d50": 40, "tip_depth": {"per_root": 1.5,
                                                                   "per_d50": 5}}
    cfg["sample"]["refinement"] = {"per_root": 1.0, "per_d50": 5.0, "factor": 1.5,
                                   "max_scale": 3.0, "layers": 4}
    cfg["sample"]["compaction"] = {"method": "growth"}
    plan = SweepPlan(cfg)
    for ratio in (0.1, 6.8):
        cd = plan.chamber_d50(ratio)
        smp = cfgmod.validate({"sample": plan.intruder_sample(ratio, cd)})["sample"]
        n, _, comp = run_cost(ratio, cd, cfg, 1.0, 2.0e6)
        assert n == grain_count(smp)
        assert comp == pytest.approx(n * GROWTH_COMPACTION_STEPS / 2.0e6 / 3600.0)
    del cfg["sample"]["compaction"]
    assert run_cost(6.8, 68, cfg, 1.0, 2.0e6)[2] == pytest.approx(
        run_cost(6.8, 68, cfg, 1.0, 2.0e6)[0] * COMPACTION_STEPS / 2.0e6 / 3600.0)


def test_coarse_shells_take_the_measured_coarse_compaction_count():
    """Radius growth with sample.refinement.max_scale_per_root: a ratio whose coarsest shell
    is at most 3 D50 gets GROWTH_COMPACTION_STEPS, one whose shells are coarser (0.44 x 15 =
    6.6 D50) GROWTH_COMPACTION_STEPS_COARSE; without max_scale_per_root neither changes."""
    from rootsweep.estimate import (GROWTH_COMPACTION_STEPS, GROWTH_COMPACTION_STEPS_COARSE,
                                    compaction_steps)
    cfg = {"sample": {"compaction": {"method": "growth"},
                      "refinement": {"per_root": 1.0, "per_d50": 5.0, "factor": 1.5,
                                     "max_scale": 3.0, "max_scale_per_root": 0.44}}}
    assert compaction_steps(cfg, 6.8) == GROWTH_COMPACTION_STEPS  # 0.44 x 6.8 = 2.99 D50
    assert compaction_steps(cfg, 10) == GROWTH_COMPACTION_STEPS_COARSE  # 4.4 D50
    assert compaction_steps(cfg, 15) == GROWTH_COMPACTION_STEPS_COARSE
    assert GROWTH_COMPACTION_STEPS_COARSE > 3 * GROWTH_COMPACTION_STEPS
    from rootsweep.estimate import GROWTH_COMPACTION_STEPS_LOW_FRICTION
    cfg["sample"]["compaction"]["low_friction_growth_from_ratio"] = 15.0
    assert compaction_steps(cfg, 15) == GROWTH_COMPACTION_STEPS_LOW_FRICTION  # no rounds
    assert compaction_steps(cfg, 10) == GROWTH_COMPACTION_STEPS_COARSE
    del cfg["sample"]["compaction"]["low_friction_growth_from_ratio"]
    del cfg["sample"]["refinement"]["max_scale_per_root"]
    assert compaction_steps(cfg, 15) == GROWTH_COMPACTION_STEPS


def test_a_quarter_ratio_is_estimated_as_its_quarter_packing():
    """chamber.quarter.from_ratio: the estimate counts the quarter packing the compaction
    lays out (a quarter of the full chamber's shells), and the quarter test rows a quarter
    of the full point's cost."""
    from rootsweep.estimate import run_cost
    from rootsweep.plan import SweepPlan
    cfg = yaml.safe_load(open("config/config.yaml"))
    cfg["chamber"] = {"per_root": 10, "per_d50": 40,
                      "tip_depth": {"per_root": 1.5, "per_d50": 5},
                      "quarter": {"from_ratio": 5.0, "test_ratios": [2.6]}}
    cfg["sample"]["refinement"] = {"per_root": 1.0, "per_d50": 5.0, "factor": 1.5,
                                   "max_scale": 3.0, "layers": 4}
    plan = SweepPlan(cfg)
    cd = plan.chamber_d50(6.8)
    smp = cfgmod.validate({"sample": plan.intruder_sample(6.8, cd, sector="quarter")})["sample"]
    n, _, _ = run_cost(6.8, cd, cfg, 1.0, 2.0e6)
    assert n == grain_count(smp)
    full = grain_count(cfgmod.validate({"sample": plan.intruder_sample(6.8, cd)})["sample"])
    from rootsweep.scenes.refinement import shell_layout
    shells = len(shell_layout(smp)[1])
    assert n == pytest.approx(full / 4, abs=shells)  # each shell's count rounded once
    rows = {(stage, what): ch for stage, what, _, ch in estimate(cfg)}
    n26, ch26, comp26 = run_cost(2.6, plan.chamber_d50(2.6), cfg, 1.0, 2.0e6)
    q = [v for (stage, what), v in rows.items() if stage == "quarter test"]
    assert q == [pytest.approx(0.25 * (ch26 + comp26))]
