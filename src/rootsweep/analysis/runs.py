"""One penetration run file -> its steady-state result (computed here, never stored by the
simulation).

A run file holds raw series (depth, tip and shaft force, pressure, tip contact forces,
largest overlap, ...) and provenance attributes. ``run_result`` applies the steady-state
test (``steady_state.steady_test`` with a ``SteadyRule``) to the pressure series and
returns the file's attributes together with the results, under the names the sweep and
the speed-against-error tables use:

    steady (bool), steady_reason, steady_trend, steady_trend_ci, steady_p_value,
    window_D_root, window_D50,
    steady_start_depth, steady_mean_pressure, steady_sem_pressure, steady_mean_force,
    steady_sem_force, mean_tip_contact_force (grain-tip normal force over the window),
    max_overlap (largest over the run), travel (final depth), sector_fraction (the
    simulated part of the chamber: 1 full, 0.25 a quarter), and for push runs
    shaft_force_gradient / _se: the slope of the shaft force against depth [N/m] (least
    squares through batch means, ``trend_test``): the shaft term of a pushed intruder grows
    with its embedded length, so its pressure has no plateau where that term dominates;
    unit_skin_friction [Pa] = shaft_force_gradient / (pi D_root), the shear stress the
    soil carries along the shaft (pile design's f_s), NaN for growth;
    hence for push runs also tip_steady (1 / 0: the same test on the tip pressure alone),
    tip_trend, tip_trend_ci and tip_mean_pressure (its window mean); NaN for growth.

Changing the rule changes these and nothing upstream: the workflow's ``analyse`` rule is
the only job that reads it.
"""

import math

import numpy as np
import xarray as xr

from .. import store
from ..sector import sector_fraction
from .steady_state import SteadyRule, blocking_sem, steady_test, trend_test

MODES = ("growth", "push")


def run_result(path, rule=None):
    """Attributes of a run file plus its steady-state result (see module doc)."""
    rule = SteadyRule() if rule is None else rule
    with xr.open_dataset(path, engine=store.ENGINE) as ds:
        attrs = dict(ds.attrs)
        for key in ("mode", "ratio"):
            if key not in attrs:
                raise ValueError(f"{path}: not a run file (no '{key}' attribute)")
        if attrs["mode"] not in MODES:
            raise ValueError(f"{path}: mode {attrs['mode']!r} is not one of {MODES}")
        depth = ds["depth"].values.astype(float)
        shaft = ds["shaft_force"].values.astype(float) if "shaft_force" in ds else None
        pressure = ds["pressure"].values.astype(float)
        tip_p = ds["tip_pressure"].values.astype(float) if "tip_pressure" in ds else None
        overlap = ds["max_overlap"].values.astype(float) if "max_overlap" in ds else None
        f_tip = ds["tip_contact_force"].values.astype(float) \
            if "tip_contact_force" in ds else np.zeros(0)
        f_rec = ds["tip_contact_record"].values.astype(np.int64) \
            if "tip_contact_record" in ds else np.zeros(0, np.int64)
    d_root, d50 = float(attrs["D_root"]), float(attrs["D50"])
    area = math.pi * d_root ** 2 / 4.0
    attrs["path"] = str(path)
    if len(pressure) == 0:
        raise ValueError(f"{path}: the run has no records")
    r = steady_test(depth, pressure, d_root, d50, rule)
    in_window = f_rec >= r["start"]
    attrs.update(
        steady=bool(r["steady"]), steady_reason=r["reason"], steady_trend=r["trend"],
        steady_trend_ci=r["trend_ci"], steady_p_value=r["p_value"],
        window_D_root=r["window_D_root"],
        window_D50=r["window_D50"], steady_start_depth=r["start_depth"],
        steady_mean_pressure=r["mean"], steady_sem_pressure=r["sem"],
        steady_mean_force=r["mean"] * area, steady_sem_force=r["sem"] * area,
        mean_tip_contact_force=float(f_tip[in_window].mean()) if in_window.any() else math.nan,
        max_overlap=float(np.max(overlap)) if overlap is not None and len(overlap) else math.nan,
        travel=float(depth[-1]), travel_D_root=float(depth[-1]) / d_root,
        travel_D50=float(depth[-1]) / d50)
    # how the stop rule stopped it (files from before stop_confirm was recorded: confirm 0)
    confirm = float(attrs.get("stop_confirm", 0.0))
    attrs["stop_confirmed"] = (float(confirm > 0.0) if attrs.get("stop_reason") == "steady"
                               else math.nan)
    attrs["stop_first_pass_D_root"] = float(attrs.get("stop_first_pass", math.nan)) / d_root
    g = trend_test(depth, shaft, rule.batches) if attrs["mode"] == "push" \
        and shaft is not None else dict(slope=math.nan, slope_se=math.nan)
    # a quarter chamber's shaft is a quarter of the body's (the pressure already divides by
    # the quarter's area): the gradient of the whole shaft
    fraction = sector_fraction(attrs.get("sector", "full"))
    whole = 1.0 / fraction
    attrs.update(sector_fraction=fraction, shaft_force_gradient=g["slope"] * whole,
                 shaft_force_gradient_se=g["slope_se"] * whole,
                 # pile design's unit skin friction: the gradient over the shaft's perimeter
                 unit_skin_friction=g["slope"] * whole / (math.pi * d_root))
    # a push run's total climbs with its shaft: is its tip steady on its own?
    t = steady_test(depth, tip_p, d_root, d50, rule) if attrs["mode"] == "push" \
        and tip_p is not None else None
    attrs.update(tip_steady=float(t["steady"]) if t else math.nan,
                 tip_trend=t["trend"] if t else math.nan,
                 tip_trend_ci=t["trend_ci"] if t else math.nan,
                 tip_mean_pressure=t["mean"] if t else math.nan)
    return attrs


def series(path, variable="pressure"):
    """(depth [m], values) of one series of a run file: what its steady test judges."""
    with xr.open_dataset(path, engine=store.ENGINE) as ds:
        return ds["depth"].values.astype(float), ds[variable].values.astype(float)


def window_mean(path, start_depth, end_depth, variable="pressure"):
    """(mean, blocking SEM, records) of one series of a run file over the records whose
    depth lies in [start_depth, end_depth] (NaN, NaN, 0 when none do)."""
    with xr.open_dataset(path, engine=store.ENGINE) as ds:
        depth = ds["depth"].values.astype(float)
        y = ds[variable].values.astype(float)
    sel = (depth >= start_depth) & (depth <= end_depth)
    if not sel.any():
        return math.nan, math.nan, 0
    return float(y[sel].mean()), blocking_sem(y[sel]), int(sel.sum())


def point_markdown(paths, rule=None):
    """One sweep point's runs as a markdown table: mode, packing seed, grains, travel, the
    steady verdict with its mean (or why not), the largest overlap and the run's wall time."""
    rule = SteadyRule() if rule is None else rule
    rows = ["| run | mode | seed | grains | travel | steady | pressure [MPa] "
            "| largest overlap [R] | wall [s] |", "|---|---|---|---|---|---|---|---|---|"]
    results = []
    for p in paths:
        r = run_result(p, rule)
        results.append(r)
        # lengths in the unit of the rule's window (D_root from ratio_split on, else D50)
        unit = "D_root" if float(r["D_root"]) >= rule.ratio_split * float(r["D50"]) else "D50"
        seed = r.get("seed", r.get("sample_seed", ""))
        if r["steady"]:
            verdict = "yes"
            value = f"{r['steady_mean_pressure'] / 1e6:.4g} +/- {r['steady_sem_pressure'] / 1e6:.2g}"
        else:
            trend = r["steady_trend"]
            verdict = f"**no** ({r['steady_reason']}" + \
                (f" {trend:+.1%} over {r['window_' + unit]:.3g} {unit}"
                 if math.isfinite(trend) else "") + ")"
            value = (f"({r['steady_mean_pressure'] / 1e6:.4g} over the window)"
                     if math.isfinite(r["steady_mean_pressure"]) else "-")
        mode = r["mode"] + (f" ({r['sector']})" if r.get("sector", "full") != "full" else "")
        rows.append(f"| {str(p).rsplit('/', 1)[-1]} | {mode} | {seed} | "
                    f"{int(r.get('particles', 0)):,} | {r['travel_' + unit]:.3g} {unit} | {verdict} | "
                    f"{value} | {r['max_overlap']:.2f} | {float(r.get('wall_seconds', math.nan)):.0f} |")
    notes = []
    for mode in dict.fromkeys(r["mode"] for r in results):
        qs = [r for r in results if r["mode"] == mode and r.get("sector", "full") == "quarter"]
        fs = [r for r in results if r["mode"] == mode and r.get("sector", "full") == "full"]
        if len(qs) == 1 and len(fs) == 1:
            notes.append(quarter_note(qs[0], fs[0]))
        elif qs and fs:
            notes.append(quarter_ensemble_note(qs, fs))
    return "\n".join(rows) + "\n" + "".join(f"\n{n}\n" for n in notes)


def ensemble_mean(results):
    """(mean, standard error, spread) of the steady means of independent packings: the
    standard error from their spread (std / sqrt(n)), or the one run's SEM when n = 1."""
    p = np.array([r["steady_mean_pressure"] for r in results if r["steady"]])
    if len(p) == 0:
        return math.nan, math.nan, math.nan
    if len(p) == 1:
        s = [r["steady_sem_pressure"] for r in results if r["steady"]][0]
        return float(p[0]), float(s), math.nan
    sd = float(np.std(p, ddof=1))
    return float(p.mean()), sd / math.sqrt(len(p)), sd


def quarter_ensemble_note(qs, fs):
    """The quarter chamber's packings against the full chamber's (independent packings each):
    quarter / full - 1 of the means over the steady runs, its standard error from both
    ensembles' spreads (ensemble_mean)."""
    name = f"{qs[0]['mode']} at D_root/D50 = {float(qs[0]['ratio']):g}"
    nq, nf = sum(r["steady"] for r in qs), sum(r["steady"] for r in fs)
    count = f"{nq} of {len(qs)} quarter and {nf} of {len(fs)} full runs steady"
    if nq == 0 or nf == 0:
        return f"Quarter against full chamber, {name}: not compared ({count})."
    (pq, sq, dq), (pf, sf, df) = ensemble_mean(qs), ensemble_mean(fs)
    d = pq / pf - 1.0
    se = math.hypot(sq / pf, pq * sf / pf ** 2)

    def spread(sd, p):
        return f"spread {sd / p:.1%}" if math.isfinite(sd) else "one packing"
    return (f"Quarter against full chamber, {name} ({count}): {pq / 1e6:.4g} "
            f"({spread(dq, pq)}) against {pf / 1e6:.4g} MPa ({spread(df, pf)}), "
            f"quarter / full - 1 = {d:+.1%} +/- {se:.1%} (standard error over the packings).")


def quarter_note(q, f):
    """The quarter chamber's run against the full chamber's (chamber.quarter.test_ratios):
    quarter / full - 1 of the steady means, its SEM from both (independent packings)."""
    pq, sq = q["steady_mean_pressure"], q["steady_sem_pressure"]
    pf, sf = f["steady_mean_pressure"], f["steady_sem_pressure"]
    name = f"{q['mode']} at D_root/D50 = {float(q['ratio']):g}"
    if not (q["steady"] and f["steady"]):
        return (f"Quarter against full chamber, {name}: not compared (steady: quarter "
                f"{'yes' if q['steady'] else 'no'}, full {'yes' if f['steady'] else 'no'}).")
    d = pq / pf - 1.0
    se = math.hypot(sq / pf, pq * sf / pf ** 2)
    return (f"Quarter against full chamber, {name}: {pq / 1e6:.4g} against {pf / 1e6:.4g} MPa, "
            f"quarter / full - 1 = {d:+.1%} +/- {se:.1%} (SEM; two packings, so the seed "
            f"spread is part of it); {int(q.get('particles', 0)):,} against "
            f"{int(f.get('particles', 0)):,} grains, {float(q.get('wall_seconds', math.nan)):.0f} "
            f"against {float(f.get('wall_seconds', math.nan)):.0f} s of run.")
