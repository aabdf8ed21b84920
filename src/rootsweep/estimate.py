"""Core-hours of a workflow profile, from its sizes and a measured throughput.

grains  = (D_chamber^3 - intruder volume inside) (1 - porosity) / mean grain volume
steps   = compaction steps (measured on the default profile's packings, per grain count
          independent to first order) + penetration steps depth / (v dt)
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

FROZEN_COST = 0.4   # cost of a frozen grain / an active one (row scan, walls, intruder)
ZONE_REACH = 2.1   # active grains: within ZONE_REACH x the zone radius of the tip

DT_REF = 2.0e-7  # s, safety 0.5, D50 = 1 mm, Table I law (measured: 1.96e-7 - 2.07e-7)
COMPACTION_STEPS = 150_000  # median of the default profile's compactions


def mean_grain_volume(d50, spread=0.3):
    lo, hi = (1 - spread) * d50 / 2, (1 + spread) * d50 / 2
    r3 = (hi ** 4 - lo ** 4) / (4 * (hi - lo)) if hi > lo else lo ** 3
    return 4.0 / 3.0 * math.pi * r3


def intruder_volume(d_root, d_chamber, half_angle_deg=30.0):
    r = d_root / 2
    h = r / math.tan(math.radians(half_angle_deg))
    shaft = max(d_chamber / 2 - h, 0.0)
    return math.pi * r * r * (h / 3 + shaft)


def grains(ratio, cd50, d50, porosity, spread=0.3):
    dc = cd50 * d50
    v = dc ** 3 - (intruder_volume(ratio * d50, dc) if ratio else 0.0)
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
    return float(refined_counts(smp, intruder_volume(ratio * smp["D50"], dc))[2].sum())


def active_grains(ratio, cfg, n):
    """Grains the active zone keeps integrated: within ZONE_REACH x its radius of the tip."""
    az = cfg["speed_vs_error"]["active_zone"]
    smp = cfg["sample"]
    d50 = smp.get("D50", 0.001)
    r = ZONE_REACH * max(az.get("per_root", 1.5) * ratio * d50, az.get("per_d50", 4.0) * d50)
    vol = 4.0 / 3.0 * math.pi * r ** 3
    return min(n, vol * (1 - smp.get("porosity", 0.39)) /
               mean_grain_volume(d50, smp.get("psd", {}).get("spread", 0.3)))


def run_cost(ratio, cd50, cfg, velocity, rate, safety=0.5, push=False, levers=False):
    smp = cfg["sample"]
    d50 = smp.get("D50", 0.001)
    n = grains(ratio, cd50, d50, smp.get("porosity", 0.39), smp.get("psd", {}).get("spread", 0.3))
    dt = DT_REF * (d50 / 1e-3) * (safety / 0.5)
    depth = cfg["penetration"].get("depth_fraction", 0.5) * cd50 * d50 / 2
    steps = depth / (velocity * dt)
    work = n
    if levers:
        nr = refined_grains(ratio, cd50, cfg)
        n = n if nr is None else nr
        na = active_grains(ratio, cfg, n)
        work = na + FROZEN_COST * (n - na)
    return n, work * steps / rate / 3600.0, n * COMPACTION_STEPS / rate / 3600.0


def estimate(cfg, rate=2.0e6, levers=False):
    """Rows (stage, what, grains, core-hours) for a workflow config (levers: with the
    profile's particle refinement and active zone)."""
    c = cfg["chamber"]

    def cd(ratio, k=None):
        return max((c["per_root"] if k is None else k) * ratio, c["per_d50"])

    v0 = cfg["penetration"].get("velocity", 1.0)
    rows = []
    packs = {}
    for r in cfg["sweep"]["ratios"]:
        n, ch, comp = run_cost(r, cd(r), cfg, v0, rate, levers=levers)
        packs[(r, cd(r))] = (n, comp)
        rows.append(("growth sweep", f"D_root/D50 = {r:g}", n, ch))
    for r in cfg["sweep"]["push_ratios"]:
        n, ch, _ = run_cost(r, cd(r), cfg, v0, rate, levers=levers)
        rows.append(("push", f"D_root/D50 = {r:g}", n, ch))
    s = cfg["sensitivity"]
    for k in s["chamber_per_root"]:
        n, ch, comp = run_cost(s["ratio"], k * s["ratio"], cfg, v0, rate, levers=levers)
        packs[(s["ratio"], k * s["ratio"])] = (n, comp)
        rows.append(("sensitivity: chamber", f"D_chamber/D_root = {k:g}", n, ch))
    for v in s["velocities"]:
        n, ch, _ = run_cost(s["ratio"], cd(s["ratio"]), cfg, v, rate, levers=levers)
        rows.append(("sensitivity: velocity", f"v = {v:g} m/s", n, ch))
    for (r, cdd), (n, comp) in sorted(packs.items()):
        rows.append(("compaction", f"D_root/D50 = {r:g}, D_chamber/D50 = {cdd:.4g}", n, comp))
    return rows
