"""The chamber-width study (issue 12): its run files -> one table and a convergence verdict.

Every run is tested for steadiness (``runs.run_result``: the pressure's trend over the last
window, a test a ramp fails) and measured twice: its steady mean (where steady) and its mean
over the same depths for every run of a study (``window``: the last ``SteadyRule.min_travel``
of the planned travel), the comparison that still means something where the rigid box's
pressure climbs.

Convergence (per mode), from the width series only (seed 0; refined from the study's
refine_from on):
* bracket: at one width both boundary types steady and |p_fixed - p_servo| within
  ``bracket_tol`` (10 %) of their mean, the 95 % interval of the difference included; the
  two runs share their packing, so where the run files are at hand the difference is taken
  record by record over their common steady depths (``paired_rel_diff``: the grains the tip
  meets, and their fluctuation, are the same in both) and its blocking SEM is the sigma;
  the independent difference of the two steady means is kept beside it;
* successive: two successive widths of one boundary type both steady and within
  ``successive_tol`` (5 %) of the wider one, the 95 % interval included.
The converged width is the smallest width where either holds (for successive sizes: the
narrower of the two), NaN where none does.

The refinement test (one width, growth): the equal-depth mean of each R_ref (compacted by
the wall servo, and by radius growth for ``growth_rref``) against the mean of the unrefined
packings (seeds, wall servo), with the seeds' sample standard deviation as the spread; an
R_ref is inside the spread when |error| <= spread.
"""

import json
import math

import numpy as np
import xarray as xr

from .. import store
from ..plan import other_comp, series_comp, series_rref, vertical_cases
from ..workflow import name_values
from .runs import run_result, window_mean
from .steady_state import SteadyRule, blocking_sem

Z95 = 1.96


def _packing_attrs(path):
    try:
        with xr.open_dataset(path, engine=store.ENGINE) as ds:
            return dict(ds.attrs)
    except (OSError, ValueError):
        return {}


def run_row(path, rule):
    """One run of the study: its key~value name, its steady result and its window mean."""
    kv = name_values(path)
    r = run_result(path, rule)
    d_root, d50 = float(r["D_root"]), float(r["D50"])
    unit = "root" if "wroot" in kv else "d50"
    width = float(kv["wroot"] if unit == "root" else kv["wd50"])
    planned = float(r.get("max_travel") or r["travel"])
    span = rule.min_travel(d_root, d50)
    lo = max(0.0, planned - span)
    wmean, wsem, nrec = window_mean(path, lo, planned)
    pack = _packing_attrs(r.get("packing", ""))
    return dict(
        path=str(path), mode=r["mode"], walls=kv.get("walls", r.get("walls", "")),
        unit=unit, width=width, rref=math.nan if kv["rref"] == "none" else float(kv["rref"]),
        comp=kv.get("comp", "walls"), bottom=float(kv.get("bot", "nan")), seed=int(kv["seed"]), grains=int(r["particles"]), D_root=d_root, D50=d50,
        D_chamber_per_root=float(r["D_chamber"]) / d_root,
        D_chamber_per_d50=float(r["D_chamber"]) / d50,
        steady=bool(r["steady"]), steady_reason=str(r["steady_reason"]),
        steady_mean_pressure=float(r["steady_mean_pressure"]) if r["steady"] else math.nan,
        steady_sem_pressure=float(r["steady_sem_pressure"]) if r["steady"] else math.nan,
        trend=float(r["steady_trend"]), window_start=lo, window_end=planned,
        window_mean_pressure=wmean, window_sem_pressure=wsem, window_records=nrec,
        travel_D_root=float(r["travel_D_root"]), max_overlap=float(r["max_overlap"]),
        travel=float(r["travel"]), steady_start_depth=float(r["steady_start_depth"]),
        wall_seconds=float(r.get("wall_seconds", math.nan)),
        compaction_seconds=float(pack.get("wall_seconds", math.nan)),
        porosity=float(pack.get("porosity", math.nan)),
        # soil left below the tip at the end of the planned travel, in the study's unit
        below_end=(float(r.get("tip_start_gap", math.nan)) - planned)
        / (d_root if unit == "root" else d50))


def _rel_diff(a, sa, b, sb):
    """(a - b) / mean(a, b) and its 1-sigma (independent errors)."""
    m = 0.5 * (a + b)
    d = (a - b) / m
    sd = math.hypot(sa, sb) / m
    return d, sd


def paired_rel_diff(a, b):
    """The two boundary types on one packing compared record by record: (p_a - p_b) over
    the depths both runs are steady and travelled (from the later steady start to the
    shorter travel; b interpolated onto a's record depths), relative to the mean of both,
    and its 1-sigma from the blocking SEM of the difference series. The grains the tip
    meets are the same in both runs, so their common fluctuation cancels: the uncertainty
    is the boundary's, not the packing's. (NaN, NaN) without run files or common depths."""
    pa_path, pb_path = a.get("path"), b.get("path")
    if not pa_path or not pb_path:
        return math.nan, math.nan
    lo = max(a.get("steady_start_depth", math.nan), b.get("steady_start_depth", math.nan))
    hi = min(a.get("travel", math.nan), b.get("travel", math.nan))
    if not (np.isfinite(lo) and np.isfinite(hi) and hi > lo):
        return math.nan, math.nan
    with xr.open_dataset(pa_path, engine=store.ENGINE) as da, \
            xr.open_dataset(pb_path, engine=store.ENGINE) as db:
        xa, ya = da["depth"].values.astype(float), da["pressure"].values.astype(float)
        xb, yb = db["depth"].values.astype(float), db["pressure"].values.astype(float)
    sel = (xa >= lo) & (xa <= hi)
    if sel.sum() < 8:
        return math.nan, math.nan
    pa, pb = ya[sel], np.interp(xa[sel], xb, yb)
    m = 0.5 * (pa.mean() + pb.mean())
    d = pa - pb
    return float(d.mean() / m), float(blocking_sem(d) / m)


def _within(d, sd, tol):
    return bool(np.isfinite(d) and abs(d) + Z95 * sd <= tol)


def convergence(rows, study, bracket_tol=0.10, successive_tol=0.05):
    """Per mode: the bracket and successive-size verdicts, and the converged width."""
    widths = sorted(study["widths"])

    def pick(mode, walls, w):
        rref, comp = series_rref(study, w), series_comp(study, w)
        for r in rows:
            same_ref = (math.isnan(r["rref"]) and rref is None) or r["rref"] == rref
            if (r["mode"], r["walls"], r["width"], r["seed"]) == (mode, walls, w, 0) \
                    and same_ref and r["comp"] == comp and math.isnan(r["bottom"]):
                return r
        return None

    out = {}
    for mode in study["modes"]:
        checks, found = [], math.nan
        for i, w in enumerate(widths):
            pair = [pick(mode, b, w) for b in study["walls"]]
            if len(pair) == 2 and all(p is not None for p in pair):
                a, b = pair
                ok = a["steady"] and b["steady"]
                d, sd = _rel_diff(a["steady_mean_pressure"], a["steady_sem_pressure"],
                                  b["steady_mean_pressure"], b["steady_sem_pressure"]) \
                    if ok else (math.nan, math.nan)
                # the same packing under both boundaries: compared record by record where
                # both run files are at hand (the verdict then rests on the paired sigma)
                dp, sdp = paired_rel_diff(a, b) if ok else (math.nan, math.nan)
                hit = ok and (_within(dp, sdp, bracket_tol) if np.isfinite(dp)
                              else _within(d, sd, bracket_tol))
                checks.append(dict(kind="bracket", width=w, width_to=w, walls="both",
                                   rel_diff=d, rel_diff_sigma=sd, paired_rel_diff=dp,
                                   paired_rel_diff_sigma=sdp, converged=hit))
                if hit and math.isnan(found):
                    found = w
            if i + 1 < len(widths):
                w2 = widths[i + 1]
                for b in study["walls"]:
                    p, q = pick(mode, b, w), pick(mode, b, w2)
                    if p is None or q is None:
                        continue
                    ok = p["steady"] and q["steady"]
                    if ok:
                        m2 = q["steady_mean_pressure"]
                        d = (p["steady_mean_pressure"] - m2) / m2
                        sd = math.hypot(p["steady_sem_pressure"], q["steady_sem_pressure"]) / m2
                    else:
                        d = sd = math.nan
                    hit = ok and _within(d, sd, successive_tol)
                    checks.append(dict(kind="successive", width=w, width_to=w2, walls=b,
                                       rel_diff=d, rel_diff_sigma=sd, paired_rel_diff=math.nan,
                                       paired_rel_diff_sigma=math.nan, converged=hit))
                    if hit and (math.isnan(found) or w < found):
                        found = w
        out[mode] = dict(converged_width=found, checks=checks)
    return out


def refinement_test(rows, study):
    """Per boundary type: the unrefined seeds' mean and spread, each R_ref's error. The
    pressure compared is the steady mean where every run of the boundary type is steady,
    else the mean over the study's common depth window (``measure``)."""
    t = study.get("refinement_test")
    if not t:
        return []
    out = []
    basecomp = t.get("compaction", "walls")
    for b in study["walls"]:
        rows_b = [r for r in rows if math.isnan(r["bottom"])]
        base = [r for r in rows_b if r["mode"] == "growth" and r["walls"] == b
                and r["width"] == t["width"] and math.isnan(r["rref"])
                and r["seed"] in t["seeds"] and r["comp"] == basecomp]
        wanted = [(float(rr), basecomp) for rr in t["rref"]] + \
            [(float(rr), "growth") for rr in t.get("growth_rref", []) or []]
        refs = {(rr, comp): [r for r in rows_b if r["mode"] == "growth" and r["walls"] == b
                             and r["width"] == t["width"] and r["rref"] == rr
                             and r["comp"] == comp and r["seed"] == 0]
                for rr, comp in wanted}
        group = base + [h[0] for h in refs.values() if h]
        steady = bool(group) and all(r["steady"] for r in group)
        key = "steady_mean_pressure" if steady else "window_mean_pressure"
        measure = "steady mean" if steady else "equal-depth window"
        vals = np.array([r[key] for r in base], float)
        mean = float(vals.mean()) if len(vals) else math.nan
        spread = float(vals.std(ddof=1) / mean) if len(vals) > 1 else math.nan
        grains = float(np.mean([r["grains"] for r in base])) if base else math.nan
        cost = float(np.mean([r["wall_seconds"] + r["compaction_seconds"] for r in base])) \
            if base else math.nan
        out.append(dict(walls=b, rref=math.nan, comp=basecomp, grains=grains, seconds=cost,
                        pressure=mean, error=0.0, spread=spread, inside=True,
                        seeds=len(base), measure=measure))
        for (rr, comp), hit in refs.items():
            if not hit:
                continue
            r = hit[0]
            err = (r[key] - mean) / mean
            out.append(dict(walls=b, rref=rr, comp=comp, grains=float(r["grains"]),
                            seconds=r["wall_seconds"] + r["compaction_seconds"],
                            pressure=r[key], error=err, spread=spread,
                            inside=bool(abs(err) <= spread), seeds=1, measure=measure))
    return out


def _run(rows, mode, walls, width, rref, comp, bottom=None):
    """The seed-0 run of (mode, walls, width, R_ref, compaction, bottom margin), or None."""
    for r in rows:
        if (r["mode"], r["walls"], r["width"], r["seed"], r["comp"]) != \
                (mode, walls, float(width), 0, comp):
            continue
        if not ((rref is None and math.isnan(r["rref"])) or r["rref"] == rref):
            continue
        if (math.isnan(r["bottom"]) if bottom is None else r["bottom"] == bottom):
            return r
    return None


def _compared(a, b):
    """(pressure of a, of b, measure): steady means where both are steady, else their means
    over the common depth window."""
    steady = a["steady"] and b["steady"]
    key = "steady_mean_pressure" if steady else "window_mean_pressure"
    return a[key], b[key], "steady mean" if steady else "equal-depth window"


def protocol_test(rows, study):
    """At each of the study's protocol_widths, per mode and boundary type: the series' run
    against the same run on a packing of the other compaction protocol (same width, R_ref and
    seed), compared by their steady means where both are steady, else by their means over the
    common depth window; rel_diff = (other - series) / series."""
    out = []
    for w in study.get("protocol_widths", []) or []:
        rref, comp = series_rref(study, w), series_comp(study, w)
        for mode in study["modes"]:
            for b in study["walls"]:
                a = _run(rows, mode, b, w, rref, comp)
                o = _run(rows, mode, b, w, rref, other_comp(comp))
                if a is None or o is None:
                    continue
                pa, po, measure = _compared(a, o)
                out.append(dict(mode=mode, walls=b, width=float(w),
                                rref=math.nan if rref is None else float(rref),
                                series_comp=comp, other_comp=other_comp(comp),
                                series_pressure=pa, other_pressure=po,
                                rel_diff=(po - pa) / pa, measure=measure))
    return out


def vertical_test(rows, study):
    """For each slab of the vertical test (``plan.vertical_cases``: widths, bottom margins),
    per mode and boundary type: the series' run against the run in the slab with more soil
    below the tip, by their steady means where both are steady, else by their means over
    the same depth window (the last SteadyRule.min_travel of the planned travel);
    rel_diff = (deep - series) / series."""
    out = []
    for w, bottom, modes, walls in vertical_cases(study, study.get("modes", ["growth"]),
                                                  study.get("walls", [])):
        rref, comp = series_rref(study, w), series_comp(study, w)
        for mode in modes:
            for b in walls:
                a = _run(rows, mode, b, w, rref, comp)
                d = _run(rows, mode, b, w, rref, comp, bottom)
                if a is None or d is None:
                    continue
                pa, pd, measure = _compared(a, d)
                out.append(dict(mode=mode, walls=b, width=w, bottom=bottom,
                                series_pressure=pa, deep_pressure=pd,
                                rel_diff=(pd - pa) / pa, measure=measure,
                                series_steady=bool(a["steady"]), deep_steady=bool(d["steady"]),
                                deep_max_overlap=float(d.get("max_overlap", math.nan))))
    return out


def ensemble_test(rows, study, successive_tol=0.05):
    """The seed ensemble (``ensemble``): per (mode, walls) of the ensemble and series width,
    every packing of the series' kind (its R_ref and compaction, any seed: the series'
    seed 0, the ensemble's, a refinement-test packing of the same kind), the mean of their
    steady means and its sigma, the pooled packing spread / sqrt(n) (``analysis.width``'s
    rule, the run SEM where no width has two steady packings), and the successive-size
    verdict on those means (every packing at both widths steady; the width series' ensemble
    gate, analysis.width.width_ensembles, is not applied here). Returns (sizes, checks)."""
    from .width import width_checks, width_sizes
    e = study.get("ensemble") or {}
    if not e:
        return [], []
    widths = [float(w) for w in e.get("widths", study["widths"])]
    pairs = [(m, b) for m in e.get("modes", study["modes"]) for b in e.get("walls", study["walls"])]
    picked = []
    for g, (mode, walls) in enumerate(pairs):
        for w in widths:
            rref, comp = series_rref(study, w), series_comp(study, w)
            for r in rows:
                same_ref = (math.isnan(r["rref"]) and rref is None) or r["rref"] == rref
                if (r["mode"], r["walls"], r["width"]) == (mode, walls, w) and same_ref \
                        and r["comp"] == comp and math.isnan(r["bottom"]):
                    picked.append(dict(
                        group=g, series=f"{mode}, {walls}", mode=mode, ratio=float(study["ratio"]),
                        walls=walls, far_field_D50=math.nan, width_D_root=w,
                        width_D50=r["D_chamber_per_d50"], steady=r["steady"],
                        pressure=r["steady_mean_pressure"], sem=r["steady_sem_pressure"],
                        common_pressure=r["window_mean_pressure"], particles=r["grains"],
                        seed=r["seed"]))
    sizes = width_sizes(picked)
    for s in sizes:
        s["width"] = s.pop("width_D_root")
        s.pop("far_field_D50")
        s["seeds"] = " ".join(str(p["seed"]) for p in picked
                              if p["group"] == s["group"] and p["width_D_root"] == s["width"])
    checks = width_checks([dict(s, width_D_root=s["width"]) for s in sizes], successive_tol)
    for c in checks:
        c["series"] = pairs[c["group"]][0] + ", " + pairs[c["group"]][1]
        c.pop("refused")  # no ensemble test here (width_ensembles): not stored as passed
    return sizes, checks


def chamber_dataset(paths, study, rule=None, bracket_tol=0.10, successive_tol=0.05):
    """The study's table (dimension run), its refinement test (dimension ref) and its
    convergence checks (dimension check), with the converged width per mode as attrs."""
    rule = SteadyRule() if rule is None else rule
    rows = sorted((run_row(p, rule) for p in paths),
                  key=lambda r: (r["mode"], r["walls"], r["width"],
                                 -1 if math.isnan(r["rref"]) else r["rref"], r["comp"],
                                 r["seed"]))
    if not rows:
        raise ValueError("chamber study: no run files")
    conv = convergence(rows, study, bracket_tol, successive_tol)
    ref = refinement_test(rows, study)
    proto = protocol_test(rows, study)
    vert = vertical_test(rows, study)
    ens, ens_checks = ensemble_test(rows, study, successive_tol)
    data = {k: ("run", np.array([r[k] for r in rows])) for k in rows[0]}
    units = {"width": "D_root" if rows[0]["unit"] == "root" else "D50", "rref": "same as width",
             "steady_mean_pressure": "Pa", "steady_sem_pressure": "Pa",
             "window_mean_pressure": "Pa", "window_sem_pressure": "Pa", "window_start": "m",
             "window_end": "m", "max_overlap": "1 (of the smaller radius)",
             "wall_seconds": "s", "compaction_seconds": "s", "D_root": "m", "D50": "m"}
    ds = xr.Dataset({k: (d, v, {"units": units.get(k, "1")}) for k, (d, v) in data.items()})
    checks = [dict(c, mode=m) for m, v in conv.items() for c in v["checks"]]
    if checks:
        for k in checks[0]:
            ds[f"check_{k}"] = ("check", np.array([c[k] for c in checks]), {"units": "1"})
    if ref:
        for k in ref[0]:
            ds[f"ref_{k}"] = ("ref", np.array([r[k] for r in ref]),
                              {"units": {"pressure": "Pa", "seconds": "s"}.get(k, "1")})
    if proto:
        for k in proto[0]:
            ds[f"proto_{k}"] = ("proto", np.array([r[k] for r in proto]),
                                {"units": "Pa" if k.endswith("pressure") else "1"})
    if vert:
        for k in vert[0]:
            ds[f"vert_{k}"] = ("vert", np.array([r[k] for r in vert]),
                               {"units": "Pa" if k.endswith("pressure") else "1"})
    for dim, table in (("ens", ens), ("enscheck", ens_checks)):
        for k in (table[0] if table else []):
            ds[f"{dim}_{k}"] = (dim, np.array([r[k] for r in table]),
                                {"units": "Pa" if k in ("pressure", "sigma", "packing_sd",
                                                        "common_pressure") else "1"})
    ds.attrs.update(ratio=float(study["ratio"]), unit=study.get("unit", "root"),
                    tip_depth=float(study["tip_depth"]), bracket_tol=bracket_tol,
                    successive_tol=successive_tol,
                    refine_from=float(study["refine_from"])
                    if study.get("refine_from") is not None else math.nan,
                    rref=float(study.get("rref", math.nan)),
                    compaction=str(study.get("compaction", "walls")),
                    refused=json.dumps(study.get("refused", []) or []))
    for m, v in conv.items():
        ds.attrs[f"converged_width_{m}"] = float(v["converged_width"])
    return ds


def _unit(ds):
    """The study's length unit as a label (D_root or D50)."""
    return {"root": "D_root", "d50": "D50"}[ds.attrs.get("unit", "root")]


def refinement_markdown(ds):
    """The refinement test as a markdown table (benchmarks/README.md)."""
    if "ref_walls" not in ds:
        return ""
    lines = [f"| walls | R_ref [{_unit(ds)}] | compaction | grains | wall time (compaction + run) "
             "[s] | pressure [MPa] (measure) | error vs unrefined | seed spread |",
             "|---|---|---|---|---|---|---|---|"]
    comps = ds["ref_comp"].values if "ref_comp" in ds else ["walls"] * ds.sizes["ref"]
    for i in range(ds.sizes["ref"]):
        rr = float(ds.ref_rref[i])
        lines.append(
            f"| {ds.ref_walls.values[i]} | {'unrefined' if math.isnan(rr) else f'{rr:g}'}"
            f"{'' if not math.isnan(rr) else f' ({int(ds.ref_seeds[i])} seeds)'} | "
            f"{comps[i]} | "
            f"{float(ds.ref_grains[i]):,.0f} | {float(ds.ref_seconds[i]):.0f} | "
            f"{float(ds.ref_pressure[i]) / 1e6:.2f} ({ds.ref_measure.values[i]}) | "
            f"{'-' if math.isnan(rr) else f'{100 * float(ds.ref_error[i]):+.1f} %'} | "
            f"{100 * float(ds.ref_spread[i]):.1f} % |")
    return "\n".join(lines)


def _table(ds, dim, columns):
    """A markdown table with one row per index of dim: columns = (title, value of row i)."""
    lines = ["| " + " | ".join(c[0] for c in columns) + " |", "|" + "---|" * len(columns)]
    for i in range(ds.sizes[dim]):
        lines.append("| " + " | ".join(c[1](i) for c in columns) + " |")
    return "\n".join(lines)


def _mpa(ds, name):
    return lambda i: f"{float(ds[name].values[i]) / 1e6:.2f}"


def _text(ds, name, fmt="{}"):
    return lambda i: fmt.format(ds[name].values[i])


def protocol_markdown(ds):
    """The protocol test as a markdown table (README)."""
    if "proto_mode" not in ds:
        return ""
    return _table(ds, "proto", [
        (f"width [{_unit(ds)}]", _text(ds, "proto_width", "{:g}")), ("mode", _text(ds, "proto_mode")),
        ("walls", _text(ds, "proto_walls")),
        ("series [MPa]", _mpa(ds, "proto_series_pressure")),
        ("series compaction", _text(ds, "proto_series_comp")),
        ("other [MPa]", _mpa(ds, "proto_other_pressure")),
        ("other compaction", _text(ds, "proto_other_comp")),
        ("other / series - 1", lambda i: f"{100 * float(ds.proto_rel_diff[i]):+.1f} %"),
        ("measure", _text(ds, "proto_measure"))])


def vertical_markdown(ds):
    """The vertical test as a markdown table (README)."""
    if "vert_mode" not in ds:
        return ""
    return _table(ds, "vert", [
        (f"width [{_unit(ds)}]", _text(ds, "vert_width", "{:g}")), ("mode", _text(ds, "vert_mode")),
        ("walls", _text(ds, "vert_walls")), ("series slab [MPa]", _mpa(ds, "vert_series_pressure")),
        ("bottom margin of the deeper slab", _text(ds, "vert_bottom", "{:g}")),
        ("deeper slab [MPa]", _mpa(ds, "vert_deep_pressure")),
        ("deeper / series - 1", lambda i: f"{100 * float(ds.vert_rel_diff[i]):+.1f} %"),
        ("steady (series, deeper)", lambda i: _steady_pair(ds, i)),
        ("largest overlap, deeper [R]", _text(ds, "vert_deep_max_overlap", "{:.2f}")),
        ("measure", _text(ds, "vert_measure"))])


def checks_markdown(ds):
    """The convergence checks as a markdown table (README): each bracket (both boundary types
    at one width: the independent difference of the steady means and the record-by-record
    one on the shared packing) and each pair of successive widths."""
    if "check_kind" not in ds:
        return ""

    def pct(name):
        def cell(i):
            if name not in ds or not np.isfinite(float(ds[name][i])):
                return "-"
            return (f"{100 * float(ds[name][i]):+.1f} +/- "
                    f"{100 * float(ds[name + '_sigma'][i]):.1f} %")
        return cell
    return _table(ds, "check", [
        ("mode", _text(ds, "check_mode")), ("check", _text(ds, "check_kind")),
        (f"width [{_unit(ds)}]", lambda i: f"{float(ds.check_width[i]):g}" + (
            "" if float(ds.check_width_to[i]) == float(ds.check_width[i])
            else f" -> {float(ds.check_width_to[i]):g}")),
        ("walls", _text(ds, "check_walls")),
        # bracket: the study's first wall type minus its second (chamber_study.walls order:
        # fixed - lateral_servo); successive: the narrower width against the wider one
        ("difference (independent; bracket: first - second walls)", pct("check_rel_diff")),
        ("difference (paired, same packing)", pct("check_paired_rel_diff")),
        ("converged", lambda i: "**yes**" if bool(ds.check_converged[i]) else "no")])


def ensemble_markdown(ds):
    """The seed ensemble per width (mean of the packings' steady means, its sigma) and the
    successive-size verdicts on those means, as markdown (empty without an ensemble)."""
    if "ens_width" not in ds:
        return ""
    unit = _unit(ds)
    lines = [f"| series | width [{unit}] | grains | packings (steady) | seeds | mean of the "
             "steady means [MPa] | sigma | packing SD [MPa] | equal-depth window mean [MPa] |",
             "|---|---|---|---|---|---|---|---|---|"]
    for i in range(ds.sizes["ens"]):
        p, sg, sd = (float(ds[k].values[i]) for k in ("ens_pressure", "ens_sigma",
                                                        "ens_packing_sd"))
        lines.append(
            f"| {ds.ens_series.values[i]} | {float(ds.ens_width.values[i]):g} | "
            f"{int(ds.ens_particles.values[i]):,} | {int(ds.ens_packings.values[i])} "
            f"({int(ds.ens_steady_packings.values[i])}) | {ds.ens_seeds.values[i]} | "
            + (f"{p / 1e6:.4g}" if np.isfinite(p) else "-") + " | "
            + (f"{sg / 1e6:.2g} ({ds.ens_sigma_from.values[i]})" if np.isfinite(sg) else "-")
            + " | " + (f"{sd / 1e6:.3g}" if np.isfinite(sd) else "-")
            + f" | {float(ds.ens_common_pressure.values[i]) / 1e6:.4g} |")
    if "enscheck_width" in ds:
        tol = float(ds.attrs.get("successive_tol", 0.05))
        lines += ["", f"| series | widths [{unit}] | narrower - wider, over the wider | verdict |",
                  "|---|---|---|---|"]
        for i in range(ds.sizes["enscheck"]):
            d = float(ds.enscheck_rel_diff.values[i])
            diff = (f"{d:+.1%} +/- {float(ds.enscheck_rel_diff_sigma.values[i]):.1%} "
                    f"({ds.enscheck_sigma_from.values[i]})" if np.isfinite(d) else "-")
            verdict = ("**converged**" if bool(ds.enscheck_converged.values[i]) else
                       "not every packing steady" if not bool(ds.enscheck_every_steady.values[i])
                       else f"apart by more than {tol:.0%} with the 95 % interval")
            lines.append(f"| {ds.enscheck_series.values[i]} | "
                         f"{float(ds.enscheck_width.values[i]):g} -> "
                         f"{float(ds.enscheck_width_to.values[i]):g} | {diff} | {verdict} |")
    return "\n".join(lines)


def _steady_pair(ds, i):
    if "vert_series_steady" not in ds:
        return "-"
    word = {True: "yes", False: "no"}
    return (f"{word[bool(ds.vert_series_steady[i])]}, "
            f"{word[bool(ds.vert_deep_steady[i])]}")


def series_markdown(ds):
    """The width series as a markdown table (README): per width, the grains and every
    (mode, walls) pressure, steady mean +/- SEM or, not steady, the equal-depth window mean,
    with the run's largest overlap."""
    from ..plots.chamber import _series
    modes = [m for m in ("growth", "push") if m in set(ds["mode"].values.tolist())]
    walls = [b for b in ("fixed", "lateral_servo", "servo") if b in set(ds["walls"].values.tolist())]
    cells, grains = {}, {}
    for m in modes:
        for b in walls:
            for i in _series(ds, m, b):
                w = float(ds["width"].values[i])
                grains[w] = int(ds["grains"].values[i])
                ovl = float(ds["max_overlap"].values[i])
                if bool(ds["steady"].values[i]):
                    txt = (f"{float(ds['steady_mean_pressure'].values[i]) / 1e6:.2f} +/- "
                           f"{float(ds['steady_sem_pressure'].values[i]) / 1e6:.2f} steady")
                else:
                    txt = (f"{float(ds['window_mean_pressure'].values[i]) / 1e6:.1f} window, "
                           f"**not steady**")
                cells[(w, m, b)] = f"{txt} (overlap {ovl:.2f})"
    refused = json.loads(ds.attrs.get("refused", "[]") or "[]")
    head = " | ".join(f"{m}, {b} [MPa]" for m in modes for b in walls)
    lines = [f"| width [{ds.attrs.get('unit', 'root')}] | grains | {head} |",
             "|" + "---|" * (2 + len(modes) * len(walls))]
    for w in sorted(grains):
        row = []
        for m in modes:
            for b in walls:
                c = cells.get((w, m, b))
                if c is None:
                    why = [r for r in refused if r["walls"] == b and float(r["width"]) == w]
                    c = "no result: " + why[0]["why"].split(" (")[0].replace(
                        "penetration.max_overlap", "max_overlap") if why else "-"
                row.append(c)
        lines.append(f"| {w:g} | {grains[w]:,} | " + " | ".join(row) + " |")
    return "\n".join(lines)


def study_tables(ds):
    """The study's markdown tables that have rows, as (name, table) pairs in the order the
    analysis log prints them (workflow/scripts/chamber_analysis.py)."""
    tables = (("width series", series_markdown(ds)), ("convergence checks", checks_markdown(ds)),
              ("refinement test", refinement_markdown(ds)),
              ("protocol test", protocol_markdown(ds)), ("vertical test", vertical_markdown(ds)),
              ("seed ensemble", ensemble_markdown(ds)))
    return [(name, table) for name, table in tables if table]
