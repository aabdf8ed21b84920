"""The porosity of the soil ahead of the tip (dem.diagnostics.tip_porosity) and a compaction
that judges it (sample.compaction.porosity_at = tip, issue 12): the box's porosity hides the
soil the tip meets (measured at 6.8: 0.375-0.397 ahead of the tip for boxes at 0.400-0.408,
about 1 % of tip pressure per 0.001)."""

import math

import numpy as np
import pytest

from rootsweep import config as cfgmod
from rootsweep.dem import diagnostics as dg
from rootsweep.dem.intruder import I_AX, I_AY, I_R, I_ZTIP
from rootsweep.dem.system import ConfigError
from rootsweep.scenes.sample import compact, judged_porosity, judges_box


def _intr(ax, ay, z_tip, d_root):
    intr = np.zeros(max(I_AX, I_AY, I_R, I_ZTIP) + 1)
    intr[I_AX], intr[I_AY], intr[I_ZTIP], intr[I_R] = ax, ay, z_tip, 0.5 * d_root
    return intr


def test_tip_slab_reaches_five_d_root_down_or_stops_one_above_the_base():
    box = np.array([0.0, 10.0, 0.0, 10.0, 0.0, 30.0])
    assert dg.tip_slab(box, 20.0, 2.0) == (10.0, 20.0)  # 5 D_root below the tip
    assert dg.tip_slab(box, 8.0, 2.0) == (2.0, 8.0)  # 1 D_root above the base
    assert dg.tip_slab(box, 1.5, 2.0) == (0.0, 1.5)  # thinner than 1 D_root: all of it
    with pytest.raises(ValueError, match="at or below the base"):
        dg.tip_slab(box, 0.0, 2.0)


def test_tip_porosity_of_a_simple_cubic_lattice():
    """Spheres of diameter a on a simple cubic lattice of spacing a: porosity 1 - pi / 6.
    The slab spans whole lattice layers (tip at a layer boundary, 5 D_root = 10 layers
    down), so only the cylinder's wall cuts cells: a cut cell's solid fraction differs from
    pi / 6 by at most its own, and the cut cells are ~ 2 pi R a / (pi R^2) = 2 a / R = 25 %
    of the area at R = 8 a with signs that cancel on average. Measured error 0.002; the
    tolerance 0.01 is 5x that and 13x the Monte Carlo standard error (0.0008 at 400,000
    points), and excludes every other regular packing (bcc 0.32, fcc 0.26)."""
    a = 1.0
    k = np.arange(24) + 0.5
    pos = np.stack(np.meshgrid(k, k, k, indexing="ij"), axis=-1).reshape(-1, 3) * a
    rad = np.full(len(pos), 0.5 * a)
    box = np.array([0.0, 24.0, 0.0, 24.0, 0.0, 24.0])
    n, err = dg.tip_porosity(pos, rad, box, _intr(12.0, 12.0, 22.0, 2.0), radius_root=4.0,
                             depth_root=5.0, samples=400_000)
    assert err < 1e-3
    assert n == pytest.approx(1.0 - math.pi / 6.0, abs=0.01)
    # a hole ahead of the tip shows in the tip's porosity, and not in a slab below it
    keep = ~((np.hypot(pos[:, 0] - 12.0, pos[:, 1] - 12.0) < 4.0) & (pos[:, 2] < 22.0) &
             (pos[:, 2] > 12.0))
    n_hole, _ = dg.tip_porosity(pos[keep], rad[keep], box, _intr(12.0, 12.0, 22.0, 2.0),
                                radius_root=4.0, depth_root=5.0, samples=400_000)
    # a quarter of the cylinder's section emptied (centres within R / 2): n + (1 - n) / 4
    assert n_hole == pytest.approx(n + 0.25 * (1.0 - n), abs=0.01)
    n_below, _ = dg.tip_porosity(pos[keep], rad[keep], box, _intr(12.0, 12.0, 11.0, 2.0),
                                 radius_root=1.0, depth_root=4.0, samples=100_000)
    assert n_below == pytest.approx(1.0 - math.pi / 6.0, abs=0.03)


def _sample(**compaction):
    return cfgmod.validate({"sample": {
        "D_chamber": 0.006, "H_chamber": 0.010, "porosity": 0.45, "porosity_tol": 0.05,
        "stress_tol": 0.05, "unbalanced_tol": 0.1, "time_step": "spectral", "safety": 0.8,
        "intruder": {"ratio": 2.0, "tip_height": 0.006},
        "compaction": dict({"friction_start_deg": 19.0, "chunk": 500}, **compaction)}})["sample"]


def test_a_compaction_judging_the_tip_stops_when_the_soil_ahead_of_it_is_at_the_target():
    """Near the intruder the grains pack denser than in the box (its walls loosen theirs):
    measured on this 331-grain chamber, judged by the box the friction falls to 0 and
    leaves the tip's soil at 0.381 for a box at 0.454; judged at the tip the rounds stop at
    9.6 deg, after the first chunk at it, with the tip's soil at 0.447 and the box at 0.510
    (one round of three chunks: 0.445, 0.509). What must hold: the rounds
    stop at the first chunk whose tip soil is at or below the target (every chunk before
    was above it), the box then looser than the target (so a box-judged compaction would
    have gone on), and the packing's soil ahead of the tip within porosity_tol of the
    target."""
    smp = _sample(porosity_at="tip")
    assert not judges_box(smp) and judges_box(dict(smp, intruder=None))
    rounds = []

    def watch(s, stage, sig, ub):
        if stage.startswith("friction lowered") or stage.startswith("compaction at"):
            rounds.append((stage, judged_porosity(s, smp), dg.porosity(s)))

    s, info = compact(smp, watch)
    tip = dg.tip_porosity(s.pos, s.rad, s.walls.pos, s.intr)[0]
    assert smp["porosity"] - smp["porosity_tol"] <= tip <= smp["porosity"] + 0.005
    assert dg.porosity(s) > smp["porosity"] + 0.02
    lowered = [st for st in info["stages"] if st[0] == "lower friction"]
    assert lowered and lowered[-1][1] > 1.0  # stopped well before frictionless
    # judged by the tip's soil after every chunk: above the target at every chunk but the
    # last one of the rounds (which stop there, not at the round's end)
    assert rounds[-1][1] <= smp["porosity"]
    assert all(p > smp["porosity"] for _, p, _ in rounds[:-1])


def test_tip_judging_names_the_region_when_the_target_is_out_of_reach():
    """A target looser than the tip's soil at the starting friction (0.466 measured) is
    refused once that compaction is done, naming the region judged and the key to change."""
    smp = dict(_sample(porosity_at="tip"), porosity=0.55, porosity_tol=0.01)
    with pytest.raises(ConfigError, match=r"already gives porosity 0\.\d+ \(the soil within "
                                          r"1 D_root of the axis ahead of the tip.*"
                                          r"friction_start_deg"):
        compact(smp)


def test_bad_porosity_at_names_the_key():
    with pytest.raises(ConfigError, match=r"sample\.compaction\.porosity_at"):
        cfgmod.validate({"sample": {"compaction": {"porosity_at": "core"}}})
    with pytest.raises(ConfigError, match=r"tip_porosity_radius_per_root"):
        cfgmod.validate({"sample": {"compaction": {"tip_porosity_radius_per_root": 0}}})
