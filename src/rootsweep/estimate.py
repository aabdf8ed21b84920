"""Core-hours of a workflow profile, from its sizes and a measured throughput.

grains  = (D_chamber^2 H_chamber - intruder volume inside) (1 - porosity) / mean grain volume,
          H_chamber from penetration.max_travel and chamber.tip_depth (scenes/sample.py
          tall_chamber; the cube without them); with sample.refinement the refined
          packing's count in that chamber (shell by shell); a quarter of it from
          chamber.quarter.from_ratio on
steps   = compaction steps (measured on the default profile's packings, per grain count
          independent to first order; radius growth: GROWTH_COMPACTION_STEPS, or _COARSE for shells coarser
          than 3 D50) + penetration steps travel / (v dt sqrt(s)), the
          travel the profile's limit (max_travel: an upper bound, runs stop once steady; or
          depth_fraction of the distance to the bottom), s the run's mass scaling
          (sweep.inertial_target); points below sweep.seeds_below and at sweep.seed_ratios count once per seed
dt      = dt_ref (D50 / 1 mm) (safety / 0.5)   (dt scales with sqrt(m / Kn), i.e. with D50)
cost    = grains x steps / (rate per core), in core-hours

rate: particle-steps per core-second; the default 2.0e6 is half the 2-core throughput measured
at 1,000,000 grains (benchmarks/README.md: 3.93e6 on 2 cores).

With the levers (``levers=True``: the profile's speed_vs_error.refinement and active_zone):
grains  = the refined packing's count (scenes/refinement.py, shell by shell)
cost    = penetration steps x (N_active + FROZEN_COST x N_frozen) / rate, N_active the grains
          within ZONE_REACH x the zone radius of the tip (the zone and the band of grains its
          moving grains keep awake), at the refined packing's fine-grain size; compaction
          is not zoned (every grain moves)
FROZEN_COST and ZONE_REACH are measured on the default profile's active-zone runs
(benchmarks/README.md, "Scale levers").
"""

import math

from .plan.sweep import seeds_at

FROZEN_COST = 0.4   # cost of a frozen grain / an active one (row scan, walls, intruder)
ZONE_REACH = 2.1   # active grains: within ZONE_REACH x the zone radius of the tip

DT_REF = 2.0e-7  # s, safety 0.5, D50 = 1 mm, Table I law (measured: 1.96e-7 - 2.07e-7)
COMPACTION_STEPS = 150_000  # median of the default profile's compactions
# radius growth (sample.compaction.method = growth): 38,600-46,850 steps measured over the
# chamber studies' packings, 5,875-52,202 grains (benchmarks/README.md), shells of at most 3 D50
GROWTH_COMPACTION_STEPS = 45_000
# packings whose shells are coarser than 3 D50 reach the porosity target only at a friction
# near zero, after many more lowerings: 82,650 steps (6 D50 shells at 6.8), 92,500 (the 10
# quarter, 4.4 D50), 180,650 (the 15 quarter, 6.6 D50, then the core servo's 23 chunks);
# measured 2026-12-22, the count not monotone in the shell size (the schedule's last lowerings
# are a collapse), so the estimate takes the largest measured, an upper bound
GROWTH_COMPACTION_STEPS_COARSE = 181_000
COARSE_SHELL_SCALE = 3.0  # shells coarser than this (of D50): GROWTH_COMPACTION_STEPS_COARSE
# grown at a low friction (compaction.low_friction_growth_from_ratio): 52,500 steps measured
# on the 15 quarter (6.6 D50 shells, 62,231 grains), no friction rounds
GROWTH_COMPACTION_STEPS_LOW_FRICTION = 53_000


def mean_grain_volume(d50, spread=0.3):
    lo, hi = (1 - spread) * d50 / 2, (1 + spread) * d50 / 2
    r3 = (hi ** 4 - lo ** 4) / (4 * (hi - lo)) if hi > lo else lo ** 3
    return 4.0 / 3.0 * math.pi * r3


def intruder_volume(d_root, length, half_angle_deg=30.0):
    """Volume of a cone-tipped shaft of `length` from the apex (the part inside the box)."""
    r = d_root / 2
    h = r / math.tan(math.radians(half_angle_deg))
    shaft = max(length - h, 0.0)
    return math.pi * r * r * (h / 3 + shaft)


def geometry(ratio, cd50, d50, max_travel=None, tip_depth=None):
    """(width, height, tip height) [m] of a packing (tip_depth [m]: the slab of
    chamber.tip_depth, plan.sweep.tip_depth_for)."""
    from .scenes.sample import tall_chamber
    width = cd50 * d50
    height, tip = tall_chamber(width, ratio * d50, d50, max_travel, tip_depth=tip_depth)
    return width, height, tip


def grains(ratio, cd50, d50, porosity, spread=0.3, max_travel=None, tip_depth=None):
    width, height, tip = geometry(ratio, cd50, d50, max_travel, tip_depth)
    v = width ** 2 * height - (intruder_volume(ratio * d50, height - tip) if ratio else 0.0)
    return v * (1 - porosity) / mean_grain_volume(d50, spread)


def refined_grains(ratio, cd50, cfg):
    """Grains of the refined packing (speed_vs_error.refinement) of this ratio and chamber."""
    from .config import validate
    from .scenes.refinement import refined_counts, refinement_radius
    smp = dict(cfg["sample"], D_chamber=cd50 * cfg["sample"].get("D50", 0.001),
               intruder={"ratio": ratio},
               refinement=dict(cfg["speed_vs_error"]["refinement"]))
    smp = validate({"sample": smp})["sample"]
    dc = smp["D_chamber"]
    if refinement_radius(smp["refinement"], ratio * smp["D50"], smp["D50"]) >= 0.5 * dc:
        return None  # the refinement radius reaches the walls: nothing to refine
    return float(refined_counts(smp, intruder_volume(ratio * smp["D50"], dc / 2))[2].sum())


def sample_refined_grains(ratio, cd50, cfg):
    """Grains of the profile's own refined packing (sample.refinement), in the profile's
    chamber (its height and tip: geometry), as the compaction lays them out; None when the
    refinement radius reaches the walls (the packing is then refused)."""
    from .config import validate
    from .plan.sweep import tip_depth_for
    from .scenes.refinement import refined_counts, refinement_radius
    d50 = cfg["sample"].get("D50", 0.001)
    width, height, tip = geometry(ratio, cd50, d50, cfg["penetration"].get("max_travel"),
                                  tip_depth_for(cfg, ratio))
    from .plan.sweep import sector_for
    from .sector import sector_fraction
    sector = sector_for(cfg, ratio)
    smp = dict(cfg["sample"], D_chamber=width, H_chamber=height,
               intruder={"ratio": ratio, "tip_height": tip}, sector=sector)
    smp = validate({"sample": smp})["sample"]
    if refinement_radius(smp["refinement"], ratio * d50, d50) >= 0.5 * width:
        return None
    return float(refined_counts(smp, sector_fraction(sector) *
                                intruder_volume(ratio * d50, height - tip))[2].sum())


def compaction_steps(cfg, ratio=None):
    """Steps of one compaction: COMPACTION_STEPS for the wall servo; for radius growth
    (sample.compaction.method) GROWTH_COMPACTION_STEPS, or GROWTH_COMPACTION_STEPS_COARSE
    where the packing of this ratio has shells coarser than COARSE_SHELL_SCALE D50
    (sample.refinement's largest scale, scenes.refinement.largest_scale), or
    GROWTH_COMPACTION_STEPS_LOW_FRICTION from compaction.low_friction_growth_from_ratio."""
    smp = cfg["sample"]
    method = (smp.get("compaction") or {}).get("method", "walls")
    if method != "growth":
        return COMPACTION_STEPS
    ref = smp.get("refinement")
    start = (smp.get("compaction") or {}).get("low_friction_growth_from_ratio")
    if ratio and ref and start is not None and float(ratio) >= float(start):
        return GROWTH_COMPACTION_STEPS_LOW_FRICTION
    if ratio and ref:
        from .scenes.refinement import largest_scale
        ref = dict({"max_scale": 4.0, "max_scale_per_root": 0.0}, **ref)
        if largest_scale(ref, float(ratio), 1.0) > COARSE_SHELL_SCALE + 1e-9:
            return GROWTH_COMPACTION_STEPS_COARSE
    return GROWTH_COMPACTION_STEPS


def active_grains(ratio, cfg, n):
    """Grains the active zone keeps integrated: within ZONE_REACH x its radius of the tip."""
    az = cfg["speed_vs_error"]["active_zone"]
    smp = cfg["sample"]
    d50 = smp.get("D50", 0.001)
    r = ZONE_REACH * max(az.get("per_root", 1.5) * ratio * d50, az.get("per_d50", 4.0) * d50)
    vol = 4.0 / 3.0 * math.pi * r ** 3
    return min(n, vol * (1 - smp.get("porosity", 0.39)) /
               mean_grain_volume(d50, smp.get("psd", {}).get("spread", 0.3)))


def travel(ratio, cd50, cfg):
    """The travel limit [m] of a run (penetration.max_travel, or depth_fraction)."""
    d50 = cfg["sample"].get("D50", 0.001)
    pen = cfg["penetration"]
    mt = pen.get("max_travel")
    if mt:
        mt = dict({"per_root": 3.0, "per_d50": 30.0, "ratio_split": 1.0}, **mt)
        return mt["per_root"] * ratio * d50 if ratio >= mt["ratio_split"] \
            else mt["per_d50"] * d50
    _, _, tip = geometry(ratio, cd50, d50)
    return pen.get("depth_fraction", 0.5) * tip


def mass_scale(ratio, cfg, velocity):
    sw = cfg.get("sweep", {})
    if not sw.get("inertial_target"):
        return cfg["penetration"].get("density_scale", 1.0)
    from .scenes.penetration import density_scale_for
    smp = cfg["sample"]
    d50 = smp.get("D50", 0.001)
    return density_scale_for(velocity, ratio * d50, d50, smp.get("density", 2650.0),
                             smp.get("pressure", 1e5), sw["inertial_target"],
                             sw.get("max_density_scale", 16.0))


def run_cost(ratio, cd50, cfg, velocity, rate, safety=0.5, push=False, levers=False,
             scale=None):
    from .plan.sweep import tip_depth_for
    smp = cfg["sample"]
    d50 = smp.get("D50", 0.001)
    from .plan.sweep import sector_for
    from .sector import sector_fraction
    n = grains(ratio, cd50, d50, smp.get("porosity", 0.39), smp.get("psd", {}).get("spread", 0.3),
               cfg["penetration"].get("max_travel"), tip_depth_for(cfg, ratio)) * \
        sector_fraction(sector_for(cfg, ratio))  # chamber.quarter: a quarter of the grains
    if smp.get("refinement"):  # the profile's packings are refined themselves
        nr = sample_refined_grains(ratio, cd50, cfg)
        n = n if nr is None else nr
    s = mass_scale(ratio, cfg, velocity) if scale is None else scale
    dt = DT_REF * (d50 / 1e-3) * (safety / 0.5) * math.sqrt(s)
    steps = travel(ratio, cd50, cfg) / (velocity * dt)
    work = n
    if levers:
        nr = refined_grains(ratio, cd50, cfg)
        n = n if nr is None else nr
        na = active_grains(ratio, cfg, n)
        work = na + FROZEN_COST * (n - na)
    return n, work * steps / rate / 3600.0, n * compaction_steps(cfg, ratio) / rate / 3600.0


def seeds(ratio, cfg, mode=None):
    """Packings of a sweep point (mode None: every packing it needs; else that mode's runs)."""
    return len(seeds_at(ratio, cfg.get("sweep", {}), mode))


def estimate(cfg, rate=2.0e6, levers=False):
    """Rows (stage, what, grains, core-hours) for a workflow config (levers: with the
    profile's particle refinement and active zone). The chamber of a ratio is the plan's
    (plan.sweep.chamber_d50); a sensitivity run that is one of the sweep's growth
    runs (same ratio, chamber and velocity) is counted once, in the sweep."""
    from .plan.sweep import chamber_d50

    def cd(ratio):
        return chamber_d50(cfg, ratio)

    v0 = cfg["penetration"].get("velocity", 1.0)
    rows = []
    packs = {}
    growth = set()  # (ratio, chamber, velocity) of the sweep's growth runs
    for r in cfg["sweep"]["ratios"]:
        k = seeds(r, cfg, "growth")
        n, ch, comp = run_cost(r, cd(r), cfg, v0, rate, levers=levers)
        packs[(r, cd(r))] = (n, seeds(r, cfg) * comp)
        growth.add((float(r), float(cd(r)), float(v0)))
        rows.append(("growth sweep", f"D_root/D50 = {r:g}" + (f" ({k} seeds)" if k > 1 else ""),
                     n, k * ch))
    for r in cfg["sweep"]["push_ratios"]:
        k = seeds(r, cfg, "push")
        n, ch, _ = run_cost(r, cd(r), cfg, v0, rate, levers=levers)
        rows.append(("push", f"D_root/D50 = {r:g}" + (f" ({k} seeds)" if k > 1 else ""),
                     n, k * ch))
    for r in (cfg["chamber"].get("quarter") or {}).get("test_ratios", []):
        # the quarter beside the full chamber (chamber.quarter.test_ratios): a quarter of
        # the full chamber's grains, packing and growth run
        n, ch, comp = run_cost(r, cd(r), cfg, v0, rate, levers=levers)
        rows.append(("quarter test", f"D_root/D50 = {r:g} (growth, its own packing)",
                     0.25 * n, 0.25 * (ch + comp)))
    s = cfg["sensitivity"]
    r = float(s["ratio"])
    for k in s["chamber_per_root"]:
        if (r, float(k * r), float(v0)) in growth:
            continue
        n, ch, comp = run_cost(r, k * r, cfg, v0, rate, levers=levers)
        packs[(r, k * r)] = (n, comp)
        rows.append(("sensitivity: chamber", f"D_chamber/D_root = {k:g}", n, ch))
    for v in s["velocities"]:
        if (r, float(cd(r)), float(v)) in growth:
            continue
        n, ch, _ = run_cost(r, cd(r), cfg, v, rate, levers=levers, scale=1.0)
        rows.append(("sensitivity: velocity", f"v = {v:g} m/s", n, ch))
    for (r, cdd), (n, comp) in sorted(packs.items()):
        rows.append(("compaction", f"D_root/D50 = {r:g}, D_chamber/D50 = {cdd:.4g}", n, comp))
    return rows
