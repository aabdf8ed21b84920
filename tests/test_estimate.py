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
    assert plain == pytest.approx(5275, rel=0.02)  # the figure quoted in the README
