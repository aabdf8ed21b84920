"""Compaction by radius growth (sample.compaction.method = growth, issue 12): the grains of a
cloud shrunk into the chamber grow by one factor to their full size in the fixed box, then
the wall protocol brings the packing to the pressure. What it must achieve: every radius
ends exactly at its drawn size, the walls do not move while the grains grow, the neighbour
list holds every contact the growth creates, and the refined core carries the pressure."""

import math

import numpy as np
import pytest

from rootsweep import config as cfgmod
from rootsweep.dem import diagnostics as dg
from rootsweep.dem.cell_list import touching_in_list
from rootsweep.dem.system import System, Walls
from rootsweep.scenes import sample as S


def _brute_touching(pos, rad):
    d = np.linalg.norm(pos[:, None, :] - pos[None, :, :], axis=-1)
    r = rad[:, None] + rad[None, :]
    iu = np.triu_indices(len(rad), 1)
    return int(np.count_nonzero(d[iu] < r[iu]))


def test_set_radii_updates_masses_and_the_neighbour_list():
    """Growing a loose lattice by 30 % creates contacts: the rebuilt list holds exactly the
    brute-force touching pairs, the masses and inertias follow at the density, and the
    skin scales with the mean radius."""
    rng = np.random.default_rng(4)
    g = np.arange(6) * 1.1e-3
    pos = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3) + 2e-3
    pos += rng.uniform(-5e-5, 5e-5, pos.shape)
    rad = rng.uniform(0.4e-3, 0.5e-3, len(pos))
    s = System(pos, rad, walls=Walls.box(0.0, np.full(3, 1.0e-2)))
    assert touching_in_list(s.pos, s.rad, s.row, s.pj) == 0
    skin = s.skin
    s.set_radii(rad * 1.3)
    assert np.array_equal(s.by_id("rad"), rad * 1.3)
    n_brute = _brute_touching(s.pos, s.rad)
    assert n_brute > 50
    assert touching_in_list(s.pos, s.rad, s.row, s.pj) == n_brute
    m = 4.0 / 3.0 * math.pi * s.density * (rad * 1.3) ** 3
    assert np.allclose(s.by_id("inv_m"), 1.0 / m, rtol=1e-14)
    assert np.allclose(s.by_id("inv_i"), 1.0 / (0.4 * m * (rad * 1.3) ** 2), rtol=1e-14)
    assert s.skin == pytest.approx(1.3 * skin, rel=1e-12)


def _refined_slab(stress_tol, core_stress_min, **compaction):
    """A refined slab around an intruder (D_root/D50 = 3, 4 D_root wide), grown."""
    return cfgmod.validate({"sample": {
        "D_chamber": 0.012, "H_chamber": 0.006, "porosity": 0.45, "porosity_tol": 0.05,
        "stress_tol": stress_tol, "unbalanced_tol": 0.1, "time_step": "spectral",
        "safety": 0.8, "intruder": {"ratio": 3.0, "tip_height": 0.003},
        "refinement": {"per_root": 1.5, "per_d50": 0.0, "factor": 1.5, "max_scale": 2.25,
                       "layers": 3, "core_stress_min": core_stress_min},
        "compaction": dict({"friction_start_deg": 10.0, "chunk": 500, "method": "growth"},
                           **compaction)}})["sample"]


@pytest.fixture(scope="module")
def grown():
    """A refined slab around an intruder (D_root/D50 = 3, 4 D_root wide), compacted by growth."""
    smp = _refined_slab(0.05, 0.75)
    _, full, scale, sides, _ = S.growth_cloud(smp)
    c = S.Compaction(smp)
    seen = {}

    def watch(s, stage, sig, ub):  # the walls while the grains grow
        if stage.startswith("radius growth"):
            seen.setdefault("walls", []).append(s.walls.pos.copy())
    c.progress = watch
    s = c.run()
    return smp, s, c, full, scale, sides, seen


def test_growth_ends_at_the_drawn_radii_with_the_walls_fixed(grown):
    smp, s, c, full, scale, sides, seen = grown
    assert scale < 0.9
    assert np.array_equal(s.by_id("rad"), full)  # the PSD as drawn, not a product of factors
    assert c.stages[0][0] == "radius growth"
    box = np.array([0.0, sides[0], 0.0, sides[1], 0.0, sides[2]])
    for w in seen["walls"]:
        assert np.array_equal(w, box)
    # at the end of the growth the box holds the full-size grains at porosity + slack
    # (the intruder's volume counted as pores by dg.porosity)
    solid = float(np.sum(4.0 / 3.0 * math.pi * full ** 3))
    assert c.stages[0][3] == pytest.approx(1.0 - solid / np.prod(sides), abs=1e-12)


def test_growth_packing_is_at_the_pressure_with_its_core_loaded(grown):
    smp, s, c, *_ = grown
    ok, sig, ub = S.is_equilibrated(s, smp["pressure"], smp["stress_tol"], smp["unbalanced_tol"])
    assert ok, (sig, ub)
    mask, sigma = S.refined_core(s, smp)
    assert mask.sum() > 100
    assert sigma >= 0.75 * smp["pressure"]
    assert abs(dg.porosity(s) - smp["porosity"]) <= smp["porosity_tol"]


def test_touching_per_grain_matches_brute_force(grown):
    """Each grain's overlapping partners, counted from the half list, equal an O(N^2)
    count; they sum to twice the pair count."""
    from rootsweep.dem.cell_list import touching_per_grain
    _, s, _, _, _, _, _ = grown
    counts = touching_per_grain(s.pos, s.rad, s.row, s.pj)
    d = np.linalg.norm(s.pos[:, None, :] - s.pos[None, :, :], axis=2)
    touch = d < (s.rad[:, None] + s.rad[None, :])
    np.fill_diagonal(touch, False)
    assert np.array_equal(counts, touch.sum(axis=1))
    assert counts.sum() == 2 * touching_in_list(s.pos, s.rad, s.row, s.pj)


def test_growth_coordination_by_shells(grown):
    """compaction.growth_shells_from_ratio: below it (or null) the mean of all grains; at or
    above it the largest shell mean, which a shell of jammed grains sets while the mean of
    the others stays low. Checked against shells assigned by brute force (distance to the
    axis against shell_layout's edges)."""
    from rootsweep.scenes.refinement import shell_layout
    smp, s, _, _, _, _, _ = grown
    mean = 2.0 * touching_in_list(s.pos, s.rad, s.row, s.pj) / s.n
    assert S.growth_coordination(s, smp) == mean  # null: the mean
    below = dict(smp, compaction=dict(smp["compaction"], growth_shells_from_ratio=3.5))
    assert not S.by_shells(below) and S.growth_coordination(s, below) == mean
    at = dict(smp, compaction=dict(smp["compaction"], growth_shells_from_ratio=3.0))
    assert S.by_shells(at)
    assert not S.by_shells(dict(at, refinement=None))  # an unrefined packing: the mean
    # the edges follow the box's width (the walls' servo moved them after the growth)
    edges = shell_layout(smp)[0] * (s.walls.pos[1] - s.walls.pos[0]) / smp["D_chamber"]
    from rootsweep.dem.intruder import I_AX, I_AY
    ax = s.intr[I_AX], s.intr[I_AY]  # the intruder's axis
    rho = np.hypot(s.pos[:, 0] - ax[0], s.pos[:, 1] - ax[1])
    d = np.linalg.norm(s.pos[:, None, :] - s.pos[None, :, :], axis=2)
    touch = d < (s.rad[:, None] + s.rad[None, :])
    np.fill_diagonal(touch, False)
    z = touch.sum(axis=1)
    means = [z[(rho >= lo) & (rho < hi)].mean() for lo, hi in zip(edges[:-1], edges[1:])
             if np.any((rho >= lo) & (rho < hi))]
    assert len(means) >= 2
    assert S.growth_coordination(s, at) == pytest.approx(max(means), rel=1e-12)
    assert max(means) > mean  # the shells differ: the largest is above the mean


def _core_servo_scene(servo):
    smp = _refined_slab(0.02, 0.5, core_servo_from_ratio=servo)
    full = S.growth_cloud(smp)[1]
    c = S.Compaction(smp)
    return smp, c.run(), c, full


def test_core_servo_reloads_an_unloaded_core():
    """The core servo's stage on a core unloaded by construction: the unservoed packing's
    core radii shrunk by 0.2 %, ten times the relative overlap sigma / Ec = 2e-4 that carries
    100 kPa, so that its grains barely touch (the core at a small fraction of the pressure,
    whatever the packing's realization). The servo grows them back by one factor, within
    core_servo_max, until the core is within 3 x stress_tol of the pressure in
    equilibrium; the grains outside the core keep their drawn sizes (but for the few that
    drift across R_ref meanwhile)."""
    smp0, s, c0, full = _core_servo_scene(None)
    p, band = smp0["pressure"], 3.0 * smp0["stress_tol"] * smp0["pressure"]
    assert c0.core_scale == 1.0 and c0.stages[-1][0] == "equilibrium"
    smp = dict(smp0, compaction=dict(smp0["compaction"], core_servo_from_ratio=3.0))
    core = np.empty(s.n, dtype=bool)
    core[s.ids] = S.core_grains(s, smp)  # by particle id
    rad = s.by_id("rad")
    rad[core] *= 0.998
    s.set_radii(rad)
    s.run(1)  # the forces of the shrunk radii
    assert S.refined_core(s, smp)[1] < 0.3 * p
    c = S.Compaction(smp)
    st = {"stage": "core", "core_scale": 1.0}
    while st["stage"] != "done":
        c._core_servo(s, st)
    assert c.stages[-1][0] == "core servo"
    assert abs(S.refined_core(s, smp)[1] - p) <= band
    ok, sig, ub = S.is_equilibrated(s, p, smp["stress_tol"], smp["unbalanced_tol"])
    assert ok, (sig, ub)
    # it regrew the core (the shrink took 0.2 %), by less than core_servo_max
    assert 1.0 < st["core_scale"] < 1.0 + smp["compaction"]["core_servo_max"]
    ratio = s.by_id("rad") / full
    # grains that drifted across R_ref meanwhile took part of the factor, the rest all of
    # it (grains drift by a fraction of a radius while the servo runs)
    assert np.mean(ratio[~core] != 1.0) < 0.02
    assert np.mean(np.abs(ratio[core] - 0.998 * st["core_scale"]) > 1e-12) < 0.05


def test_core_servo_reloads_a_loose_core_in_few_chunks():
    """A loose core (the 15 quarter's: 28 kPa, its grains closing gaps before they press):
    the unservoed packing's core radii shrunk by 2 %, a hundred times the relative overlap
    that carries 100 kPa. A servo stepping by the deficit over Ec alone moves at most 2e-4 a
    chunk (the deficit at most 100 kPa), so it needs over 100 chunks to regrow 2 %; the
    chord stiffness lets it take core_servo_step (1e-3) steps, and halving at each change of
    sign stops it in the band, in equilibrium, in well under that."""
    smp0, s, c0, full = _core_servo_scene(None)
    p, band = smp0["pressure"], 3.0 * smp0["stress_tol"] * smp0["pressure"]
    smp = dict(smp0, compaction=dict(smp0["compaction"], core_servo_from_ratio=3.0,
                                     core_servo_step=1e-3, core_servo_max=0.05))
    core = np.empty(s.n, dtype=bool)
    core[s.ids] = S.core_grains(s, smp)
    rad = s.by_id("rad")
    rad[core] *= 0.98
    s.set_radii(rad)
    s.run(1)
    assert S.refined_core(s, smp)[1] < 0.1 * p
    c = S.Compaction(smp)
    st = {"stage": "core", "core_scale": 1.0}
    chunks = 0
    while st["stage"] != "done":
        c._core_servo(s, st)
        chunks += 1
        assert chunks <= 60, (st["core_scale"], st["core_stress"])
    assert abs(S.refined_core(s, smp)[1] - p) <= band
    ok, sig, ub = S.is_equilibrated(s, p, smp["stress_tol"], smp["unbalanced_tol"])
    assert ok, (sig, ub)
    assert 1.01 < st["core_scale"] < 1.0 + smp["compaction"]["core_servo_max"]


def test_core_servo_ends_the_compaction_when_switched_on():
    """compaction.core_servo_from_ratio in the protocol: the compaction ends with the core
    servo's stage, the refined core within 3 x stress_tol of the pressure in equilibrium,
    only core grains changed, all by one factor of at most core_servo_max (1.0 when the core
    already carried the pressure)."""
    smp, s, c, full = _core_servo_scene(3.0)
    p, band = smp["pressure"], 3.0 * smp["stress_tol"] * smp["pressure"]
    assert S.by_core_servo(smp) and not S.by_core_servo(dict(smp, refinement=None))
    assert c.stages[-1][0] == "core servo"
    assert abs(S.refined_core(s, smp)[1] - p) <= band
    ok, sig, ub = S.is_equilibrated(s, p, smp["stress_tol"], smp["unbalanced_tol"])
    assert ok, (sig, ub)
    assert abs(c.core_scale - 1.0) <= smp["compaction"]["core_servo_max"]
    ratio = s.by_id("rad") / full
    lo, hi = sorted((1.0, c.core_scale))
    assert np.all((ratio >= lo * (1 - 1e-12)) & (ratio <= hi * (1 + 1e-12)))
    grown_ = np.abs(ratio - 1.0) > 1e-12
    if c.core_scale != 1.0:
        assert np.mean(np.isclose(ratio[grown_], c.core_scale, rtol=1e-12, atol=0)) > 0.95
        core = np.empty(s.n, dtype=bool)
        core[s.ids] = S.core_grains(s, smp)
        assert np.mean(grown_ == core) > 0.98 and grown_.sum() > 100
    else:
        assert not grown_.any()


class _Enough(Exception):
    pass


@pytest.mark.parametrize("chunks", [5])  # 5, not the default 3: a count the code could not have by default
def test_each_friction_is_held_for_round_chunks(chunks):
    """compaction.round_chunks: the friction is lowered every round_chunks chunks (the stages'
    'lower friction' entries that many chunks apart, each friction tan(phi) x friction_factor
    of the last), 3 by default as every committed packing was made."""
    smp = _refined_slab(0.05, 0.01, friction_start_deg=19.0, round_chunks=chunks)
    smp["porosity"] = 0.40
    c = S.Compaction(smp)

    def lowered(st):
        return [x for x in st if x[0] == "lower friction"]

    def three_rounds(s, stage, sig, ub):  # three rounds tell; the rest is the same rule
        if len(lowered(c.stages)) >= 3:
            raise _Enough
    c.progress = three_rounds
    with pytest.raises(_Enough):
        c.run()
    low = lowered(c.stages)
    assert len(low) == 3, c.stages
    gaps = np.diff([st[2] for st in low])
    assert np.all(gaps == chunks * smp["compaction"]["chunk"]), gaps
    tans = np.tan(np.radians([st[1] for st in low if st[1] > 0]))
    assert np.allclose(tans[1:] / tans[:-1], smp["compaction"]["friction_factor"], rtol=1e-12)
    assert cfgmod.validate({"sample": {}})["sample"]["compaction"]["round_chunks"] == 3


def test_long_rounds_apply_from_their_ratio_to_refined_packings():
    from rootsweep.scenes.sample import round_chunks
    smp = _refined_slab(0.05, 0.01, long_rounds_from_ratio=3.0, long_round_chunks=7)
    assert round_chunks(smp) == 7  # ratio 3 >= 3
    smp["compaction"]["long_rounds_from_ratio"] = 3.5
    assert round_chunks(smp) == 3
    smp["compaction"]["long_rounds_from_ratio"] = None
    assert round_chunks(smp) == 3
    smp["compaction"]["long_rounds_from_ratio"], smp["refinement"] = 1.0, None
    assert round_chunks(smp) == 3  # an unrefined packing keeps the default


def test_low_friction_growth_from_its_ratio():
    """compaction.low_friction_growth_from_ratio: a refined packing at or above it grows at
    low_friction_growth_deg into a box at porosity + low_friction_growth_slack (the box's
    volume holds the full-size grains at that porosity, the intruder's volume added); below
    it, or unrefined, friction_start_deg and growth_slack."""
    smp = _refined_slab(0.05, 0.01, low_friction_growth_from_ratio=3.0,
                        low_friction_growth_deg=2.5, low_friction_growth_slack=0.007)
    assert S.start_friction(smp) == 2.5 and S.growth_slack(smp) == 0.007
    sides = S.growth_cloud(smp)[3]
    usual = dict(smp, compaction=dict(smp["compaction"], low_friction_growth_from_ratio=None))
    sides0 = S.growth_cloud(usual)[3]  # the same cloud in the growth_slack box
    vi, p = S.intruder_volume(smp), smp["porosity"]
    slack0 = smp["compaction"]["growth_slack"]
    assert (np.prod(sides) - vi) / (np.prod(sides0) - vi) == pytest.approx(
        (1 - p - slack0) / (1 - p - 0.007), rel=1e-12)
    for off in ({"low_friction_growth_from_ratio": 3.5}, {"low_friction_growth_from_ratio": None}):
        other = dict(smp, compaction=dict(smp["compaction"], **off))
        assert S.start_friction(other) == smp["compaction"]["friction_start_deg"]
        assert S.growth_slack(other) == smp["compaction"]["growth_slack"]
    assert S.start_friction(dict(smp, refinement=None)) == smp["compaction"]["friction_start_deg"]
    walls = dict(smp, compaction=dict(smp["compaction"], method="walls"))
    assert S.start_friction(walls) == smp["compaction"]["friction_start_deg"]  # growth only
    # the protocol runs at it: the growth and the first compaction at 2.5 deg
    smp["porosity"] = 0.42
    c = S.Compaction(smp)
    c.run()
    assert c.stages[0][0] == "radius growth" and c.stages[0][1] == 2.5
    assert c.stages[1][0] == "compaction" and c.stages[1][1] == 2.5


def test_a_blow_up_while_growing_names_the_growth_rate():
    """A radius growth of 50 % per increment (growth_rate_loose 0.01 x growth_every 50)
    overlaps grains by more than the allowed half radius at once: the compaction stops with
    the system's blow-up message plus the growth's cause and keys (the rate it ran at, and
    the per-shell watch for a refined packing that watches the mean)."""
    from rootsweep.dem.system import InstabilityError
    smp = _refined_slab(0.05, 0.75, growth_rate_loose=0.01, growth_every=50)
    with pytest.raises(InstabilityError) as e:
        S.Compaction(smp).run()
    msg = str(e.value)
    assert "blew up" in msg and "during the radius growth" in msg
    assert "the time step is rarely the cause" in msg
    assert "compaction.growth_rate_loose = 0.01" in msg
    assert "growth_shells_from_ratio <= 3" in msg
    shells = _refined_slab(0.05, 0.75, growth_rate_loose=0.01, growth_every=50,
                           growth_shells_from_ratio=1.0)
    with pytest.raises(InstabilityError) as e:
        S.Compaction(shells).run()
    assert "Lower compaction.growth_rate_loose." in str(e.value)
    assert "growth_shells_from_ratio" not in str(e.value)
