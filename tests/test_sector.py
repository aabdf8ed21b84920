"""The quarter chamber (sample.sector = quarter, issue 12): the quarter x >= 0, y >= 0 of the
chamber about the intruder axis, its x_min and y_min walls the symmetry planes. What it must
hold: a quarter of every grain count (shell by shell) and of the intruder's volume, every
grain inside the quarter and none in the intruder, the symmetry planes never moved by a
servo, the grains in equilibrium against them (force balance with the intruder's share),
and a pressure that divides the quarter body's force by a quarter of the tip's area."""

import math

import numpy as np
import pytest

from rootsweep import config as cfgmod
from rootsweep.dem import diagnostics as dg
from rootsweep.dem.intruder import A_SHAFT_FX, A_TIP_FX, I_AX, I_AY, I_R, NACC, intruder_gap
from rootsweep.dem.system import ConfigError
from rootsweep.dem.walls import FIXED, SERVO
from rootsweep.scenes import sample as S
from rootsweep.scenes.penetration import penetrate
from rootsweep.scenes.refinement import refined_counts


def _sample(sector, refinement=None, **over):
    smp = {"D50": 0.001, "D_chamber": 0.02, "H_chamber": 0.012, "porosity": 0.42,
           "intruder": {"ratio": 2.0, "tip_height": 0.006}, "sector": sector}
    if refinement:
        smp["refinement"] = refinement
    smp.update(over)
    return cfgmod.validate({"sample": smp})["sample"]


REF = dict(per_root=1.0, per_d50=3.0, factor=1.5, max_scale=3.0, layers=3)


def test_a_quarter_holds_a_quarter_of_the_grains():
    """Unrefined: the box is D_chamber / 2 wide, the intruder a quarter of its volume, so the
    count is a quarter of the full chamber's to rounding. Refined: every shell a quarter of
    the full shell's count (the square's quadrature is symmetric about the axis)."""
    full, quarter = _sample("full"), _sample("quarter")
    assert S.box_width(quarter) == pytest.approx(0.01, rel=1e-15)
    assert S.intruder_volume(quarter) == pytest.approx(S.intruder_volume(full) / 4, rel=1e-14)
    assert abs(S.grain_count(quarter) - S.grain_count(full) / 4) <= 1
    full, quarter = _sample("full", REF), _sample("quarter", REF)
    cf = refined_counts(full, S.intruder_volume(full))[2]
    cq = refined_counts(quarter, S.intruder_volume(quarter))[2]
    assert np.all(np.abs(cq - cf / 4) <= 1)
    assert cq.sum() > 200 and np.all(cq > 50)  # +/- 1 is tight at these counts


@pytest.mark.parametrize("refinement", [None, REF])
def test_the_quarter_cloud_lies_inside_the_quarter_and_outside_the_intruder(refinement):
    smp = _sample("quarter", refinement)
    pos, full, scale, sides, intr = S.growth_cloud(smp)
    # the growth cloud starts at scale x the drawn radii
    for pos, rad, sides, intr in (S.loose_cloud(smp), (pos, full * scale, sides, intr)):
        assert intr[I_AX] == 0.0 and intr[I_AY] == 0.0  # the axis on the x_min, y_min edge
        assert np.all(pos[:, :2] - rad[:, None] >= 0.0)
        assert np.all(pos[:, :2] + rad[:, None] <= sides[:2])
        gaps = np.array([intruder_gap(p[0], p[1], p[2], r, intr)[0] for p, r in zip(pos, rad)])
        assert np.all(gaps > 0.0)
        # grains all round the quarter of the axis: both planes are reached near the axis
        near = np.hypot(pos[:, 0], pos[:, 1]) < intr[I_R] + 3e-3
        assert np.any(near & (pos[:, 0] < 1.5e-3)) and np.any(near & (pos[:, 1] < 1.5e-3))


def test_bad_sector_input():
    with pytest.raises(Exception, match="sector"):
        _sample("half")
    with pytest.raises(ConfigError, match="sample.sector = 'quarter' needs sample.intruder"):
        S.sector_fraction(dict(_sample("full"), intruder=None, sector="quarter"))


@pytest.fixture(scope="module")
def quarter_packing():
    """A quarter slab (D_root/D50 = 2, a 12 mm chamber: 6 mm box) compacted by growth."""
    smp = cfgmod.validate({"sample": {
        "D50": 0.001, "D_chamber": 0.012, "H_chamber": 0.010, "porosity": 0.45,
        "porosity_tol": 0.05, "stress_tol": 0.05, "unbalanced_tol": 0.1,
        "time_step": "spectral", "safety": 0.8, "sector": "quarter",
        "intruder": {"ratio": 2.0, "tip_height": 0.006},
        "compaction": {"friction_start_deg": 10.0, "chunk": 500, "method": "growth"}}})["sample"]
    s, _ = S.compact(smp)
    return smp, s


def test_the_symmetry_planes_stay_put_and_carry_the_load(quarter_packing):
    """The servo moves x_max, y_max and the z walls only; in equilibrium the force on each
    symmetry plane balances the far wall's less the intruder's share (the grains' force
    balance along x and along y: F_min = F_max + F_intruder, the intruder's reaction being
    negative), checked over 200 steps with every wall held."""
    smp, s = quarter_packing
    assert s.walls.pos[0] == 0.0 and s.walls.pos[2] == 0.0
    s.walls.fix()
    s.acc[:] = 0.0
    f = np.zeros(6)
    for _ in range(200):
        s.run(1)
        f += s.walls.force
    f /= 200
    fi = (s.acc[A_TIP_FX:A_TIP_FX + 2] + s.acc[A_SHAFT_FX:A_SHAFT_FX + 2]) / s.acc[NACC]
    assert fi[0] < 0.0 and fi[1] < 0.0  # the grains press the intruder away from the planes
    for lo, hi, k in ((0, 1, 0), (2, 3, 1)):
        # the unbalanced force the packing was accepted with (0.1 of the mean contact force)
        # bounds the imbalance: 5 % of the wall force covers it at this size
        assert f[lo] == pytest.approx(f[hi] + fi[k], rel=0.05)
    # the planes see the confining pressure less the intruder's share of the section
    sig = dg.wall_stresses(s)
    assert 0.5 * smp["pressure"] < sig[0] < 1.05 * smp["pressure"]


def test_a_quarter_run_divides_by_a_quarter_of_the_area(quarter_packing):
    """Growth with constant-stress side walls: the far side walls servo, the planes stay at
    0, the grains stay in the quarter, and pressure = tip force / (pi D_root^2 / 16)."""
    smp, s = quarter_packing
    d_root = 2.0 * float(s.intr[I_R])
    r = penetrate(s, 1e-3, "growth", 2.0, 0.4 * d_root, record_every=20,
                  walls="lateral_servo", pressure=1e5, time_step="spectral", safety=0.8,
                  density_scale=4.0, inertial_bound=1.0, sector="quarter")
    sy = r["system"]
    assert sy.walls.pos[0] == 0.0 and sy.walls.pos[2] == 0.0
    assert list(sy.walls.mode) == [FIXED, SERVO, FIXED, SERVO, FIXED, FIXED]
    assert np.all(sy.pos[:, :2] + 0.75 * sy.rad[:, None] >= 0.0)
    area = 0.25 * math.pi * d_root ** 2 / 4.0
    assert np.array_equal(r["pressure"], r["records"]["tip_force"] / area)
    assert r["sector"] == "quarter"
    assert np.mean(r["pressure"][len(r["pressure"]) // 2:]) > 1e5  # the tip meets the soil


def test_a_full_packing_is_refused_as_a_quarter(quarter_packing):
    smp = cfgmod.validate({"sample": {
        "D50": 0.001, "D_chamber": 0.006, "H_chamber": 0.008, "porosity": 0.45,
        "porosity_tol": 0.05, "stress_tol": 0.05, "unbalanced_tol": 0.1,
        "intruder": {"ratio": 2.0, "tip_height": 0.005},
        "compaction": {"friction_start_deg": 10.0, "chunk": 500, "method": "growth"}}})["sample"]
    s, _ = S.compact(smp)
    with pytest.raises(ConfigError, match="x_min, y_min edge"):
        penetrate(s, 1e-3, "growth", 2.0, 1e-3, walls="lateral_servo", sector="quarter")
    # and a quarter's packing run as a full chamber is refused, naming the sector
    _, q = quarter_packing
    with pytest.raises(ConfigError, match="sector = 'quarter'"):
        penetrate(q, 1e-3, "growth", 2.0, 1e-3, walls="lateral_servo")
