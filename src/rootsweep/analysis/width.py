"""Wider chambers of one scene (``analysis.stored_widths``): does the width still change the
answer?

A folder of run files of one scene (mode, ratio, boundary type, slab, refinement, velocity,
representation, time step, sector) at two or more chamber widths, each width over one or
more packings (seeds); several folders are several series (e.g. two compaction protocols,
which the run attributes do not tell apart). Runs are grouped by folder and scene
(``width_scene``): another folder, far field or slab is another group, never averaged in.

Per width: the mean of the packings' steady means. Its sigma is the packing-to-packing
spread, not a run's SEM (one run's blocking SEM, a fraction of a percent, says nothing about
another packing of the same width): the pooled sample SD over every width of the group with
two or more steady packings, divided by sqrt(n); where no width has two, the runs' SEM and
the verdict says so (``sigma_from``).

Verdict (the chamber study's successive-size rule, issue 12): two successive widths of one
boundary type, every packing at both steady, within ``tol`` (5 %) of the wider one with the
95 % interval included: |p_w - p_w2| / p_w2 + 1.96 sigma_d <= tol. The converged width is the
narrower one of the first such pair. A width of two or more steady packings whose mean curve
fails ``ensemble_steady_test`` by a trend (the sweep's ensemble gate, ``steady.ensemble_gate``)
takes no part in a verdict: each packing flat within its own resolution, their mean still
rising over the depths they share.

Beside the steady means each run's mean over the group's common depth window (from the
latest steady start to the shortest travel): the same depths for every width, so a start-up
transient that one run's window reaches into shows as a difference between the two means.
"""

import json
import math
import os

import numpy as np
import xarray as xr

from .. import store
from ..scenes.refinement import largest_scale
from .bracket import WALLS
from .chamber import Z95
from .runs import run_result, series, window_mean
from .steady_state import SteadyRule, ensemble_steady_test

# what makes runs of different widths the same scene (run attributes)
SCENE_KEYS = ("mode", "ratio", "walls", "H_chamber", "velocity", "representation", "safety",
              "time_step", "sector", "max_travel")


def _config(path):
    with xr.open_dataset(path, engine=store.ENGINE) as ds:
        return json.loads(ds.attrs.get("config", "{}"))


def width_scene(r, cfg):
    """The scene key of a run (attrs r, its stored config cfg): SCENE_KEYS and the sample's
    refinement (the far field's grains), as one string."""
    key = {k: str(r.get(k, "")) for k in SCENE_KEYS}
    key["refinement"] = (cfg.get("sample") or {}).get("refinement")
    key["porosity_judged"] = judged(r)
    return json.dumps(key, sort_keys=True)


def judged(r):
    """The porosity the run's packing was compacted to (compaction.porosity_at): box or tip;
    box for run files from before the key (every packing then judged the box)."""
    return str(r.get("packing_porosity_judged", "box"))


def _far_field(r, cfg):
    """The coarsest grains of the run's chamber [D50] (1 unrefined)."""
    ref = (cfg.get("sample") or {}).get("refinement")
    if not ref:
        return 1.0
    return float(largest_scale(ref, float(r["D_root"]), float(r["D50"])))


def rule_for(path, rule=None, rules=None):
    """The steady rule a stored run is judged by: ``rules[<its folder>]`` where given (the
    rule a committed series was made under, analysis.stored_steady), else ``rule``."""
    folder = os.path.normpath(os.path.dirname(os.path.normpath(str(path))))
    mine = {os.path.normpath(str(k)): v for k, v in (rules or {}).items()}.get(folder)
    return mine if mine is not None else (SteadyRule() if rule is None else rule)


def width_runs(paths, rule=None, rules=None):
    """One dict per run file: its scene, width [D_root], packing seed, steady result (by
    ``rule_for``: its folder's rule in ``rules``, else ``rule``) and its mean over its
    group's common depth window."""
    rows = []
    for p in paths:
        mine = rule_for(p, rule, rules)
        r, cfg = run_result(p, mine), _config(p)
        folder = os.path.dirname(os.path.normpath(str(p)))
        rows.append(dict(
            path=str(p), file=os.path.basename(str(p)), series=os.path.basename(folder),
            scene=folder + "|" + width_scene(r, cfg),
            mode=str(r["mode"]), ratio=float(r["ratio"]), walls=str(r.get("walls", "")),
            D_root=float(r["D_root"]), far_field_D50=_far_field(r, cfg),
            # rounded: D_chamber / D_root of one width can differ in the last bits
            width_D_root=round(float(r["D_chamber"]) / float(r["D_root"]), 6),
            width_D50=round(float(r["D_chamber"]) / float(r["D50"]), 6),
            seed=int(r.get("seed", 0)), particles=int(r.get("particles", 0)),
            steady=bool(r["steady"]), pressure=float(r["steady_mean_pressure"]),
            sem=float(r["steady_sem_pressure"]), trend=float(r["steady_trend"]),
            trend_ci=float(r["steady_trend_ci"]),
            start_D_root=float(r["steady_start_depth"]) / float(r["D_root"]),
            start=float(r["steady_start_depth"]), travel=float(r["travel"]),
            travel_D_root=float(r["travel_D_root"]), max_overlap=float(r["max_overlap"]),
            wall_seconds=float(r.get("wall_seconds", math.nan)),
            # the soil the tip meets (runs since the soil diagnostics: within 0.5 / 1 D_root
            # of the axis below the tip's start; NaN in older files) and the friction the
            # compaction stopped at: what a width series must hold fixed
            soil_porosity_ahead=float(r.get("soil_porosity_ahead", math.nan)),
            soil_porosity_near=float(r.get("soil_porosity_near", math.nan)),
            compaction_friction_deg=float(r.get("packing_compaction_friction_deg", math.nan)),
            porosity_judged=judged(r),
            # the earliest window start of the rule that judged it [D_root] (above ratio_split)
            rule_min_start_root=float(mine.min_start_root)))
    keys = {}
    for row in rows:
        keys.setdefault(row["scene"], len(keys))
    for scene, g in keys.items():
        mine = [r for r in rows if r["scene"] == scene]
        starts = [r["start"] for r in mine if np.isfinite(r["start"])]
        lo = max(starts) if starts else math.nan
        hi = min(r["travel"] for r in mine)
        for r in mine:
            r["group"] = g
            r["common_from_D_root"] = lo / r["D_root"]
            r["common_to_D_root"] = hi / r["D_root"]
            m = window_mean(r["path"], lo, hi)[0] if np.isfinite(lo) and hi > lo else math.nan
            r["common_pressure"] = float(m)
    return rows


def width_sizes(rows):
    """Per group and width: packings, steady packings, the mean of the steady means and its
    sigma (the pooled packing spread / sqrt(n); see the module doc)."""
    out = []
    for g in sorted({r["group"] for r in rows}):
        mine = [r for r in rows if r["group"] == g]
        widths = sorted({r["width_D_root"] for r in mine})
        steady = {w: [r["pressure"] for r in mine if r["width_D_root"] == w and r["steady"]]
                  for w in widths}
        # pooled within-width variance over the widths with >= 2 steady packings
        num = sum((len(v) - 1) * float(np.var(v, ddof=1)) for v in steady.values() if len(v) > 1)
        dof = sum(len(v) - 1 for v in steady.values() if len(v) > 1)
        pooled = math.sqrt(num / dof) if dof else math.nan
        for w in widths:
            at = [r for r in mine if r["width_D_root"] == w]
            v = steady[w]
            mean = float(np.mean(v)) if v else math.nan
            if v and np.isfinite(pooled):
                sigma, frm = pooled / math.sqrt(len(v)), "packing spread"
            elif v:
                sem = [r["sem"] for r in at if r["steady"]]
                sigma, frm = math.sqrt(sum(s * s for s in sem)) / len(sem), "run SEM"
            else:
                sigma, frm = math.nan, "none steady"
            out.append(dict(group=g, series=at[0]["series"], mode=at[0]["mode"],
                            ratio=at[0]["ratio"],
                            walls=at[0]["walls"], far_field_D50=at[0]["far_field_D50"],
                            width_D_root=w, width_D50=at[0]["width_D50"], packings=len(at),
                            steady_packings=len(v), pressure=mean, sigma=sigma,
                            sigma_from=frm, packing_sd=pooled,
                            common_pressure=float(np.mean([r["common_pressure"] for r in at])),
                            particles=int(np.mean([r["particles"] for r in at]))))
    return out


def width_ensembles(runs, sizes, rule=None, rules=None):
    """Each width's steady packings as an ensemble (``steady_state.ensemble_steady_test``,
    the sweep's gate): their mean curve over their common window. Adds to every size
    ensemble_reason ('steady', 'trend', 'no common window', 'no fit'; 'n/a' below two steady
    packings), ensemble_trend, ensemble_trend_ci, ensemble_window_D_root, and refused: the
    mean curve trends and ``rule.ensemble_gate`` is set (the width then takes no part in a
    verdict: each packing flat within its own resolution, their mean still rising). Its
    packings still count in the group's pooled packing spread (their means scatter as
    packings do; the trend is the ensemble's, not the spread's). A group is judged by its
    runs' rule (``rule_for``: one folder, one rule)."""
    for s in sizes:
        ok = [r for r in runs if r["group"] == s["group"] and
              r["width_D_root"] == s["width_D_root"] and r["steady"]]
        s.update(ensemble_reason="n/a", ensemble_trend=math.nan, ensemble_trend_ci=math.nan,
                 ensemble_window_D_root=math.nan, refused=False)
        if len(ok) < 2:
            continue
        rule_g = rule_for(ok[0]["path"], rule, rules)
        d_root = ok[0]["D_root"]
        e = ensemble_steady_test([series(r["path"]) for r in ok], [r["start"] for r in ok],
                                 [r["travel"] for r in ok], d_root, d_root / ok[0]["ratio"],
                                 rule_g)
        s.update(ensemble_reason=e["reason"] or "steady", ensemble_trend=float(e["trend"]),
                 ensemble_trend_ci=float(e["trend_ci"]),
                 ensemble_window_D_root=float(e["window_D_root"]),
                 refused=bool(rule_g.ensemble_gate and e["reason"] == "trend"))
    return sizes


def width_checks(sizes, tol=0.05):
    """Successive widths of each group: (p_w - p_w2) / p_w2, its sigma (where every packing
    at both is steady: ``every_steady``), the verdict (none where a width is refused as an
    ensemble, ``refused``: ``width_ensembles``)."""
    out = []
    for g in sorted({s["group"] for s in sizes}):
        mine = sorted((s for s in sizes if s["group"] == g), key=lambda s: s["width_D_root"])
        for a, b in zip(mine, mine[1:]):
            every = (a["steady_packings"] == a["packings"] and
                     b["steady_packings"] == b["packings"] and a["packings"] > 0 and
                     b["packings"] > 0)
            refused = bool(a.get("refused") or b.get("refused"))
            d = (a["pressure"] - b["pressure"]) / b["pressure"] if every else math.nan
            sd = (math.hypot(a["sigma"], b["sigma"]) / b["pressure"]) if every else math.nan
            # a refused width's difference is shown, but gives no verdict
            ok = bool(every and not refused and np.isfinite(d) and abs(d) + Z95 * sd <= tol)
            out.append(dict(group=g, width=a["width_D_root"], width_to=b["width_D_root"],
                            rel_diff=d, rel_diff_sigma=sd, every_steady=every, converged=ok,
                            refused=refused,
                            sigma_from=f"{a['sigma_from']} / {b['sigma_from']}"))
    return out


def width_dataset(paths, rule=None, tol=0.05, rules=None):
    """The runs (dim width_run), the widths (dim width_size) and the checks (dim
    width_check) as variables width_run_*, width_size_*, width_check_* (attrs width_tol);
    ``rules``: a folder's own steady rule (``rule_for``)."""
    runs = width_runs(list(paths), rule, rules)
    sizes = width_ensembles(runs, width_sizes(runs), rule, rules)
    checks = width_checks(sizes, tol)
    ds = xr.Dataset(attrs={"width_tol": float(tol)})
    units = {"pressure": "Pa", "sem": "Pa", "sigma": "Pa", "packing_sd": "Pa",
             "common_pressure": "Pa", "wall_seconds": "s", "start": "m", "travel": "m",
             "width_D_root": "D_root", "width_D50": "D50", "D_root": "m", "width": "D_root",
             "width_to": "D_root", "far_field_D50": "D50"}
    for dim, rows in (("width_run", runs), ("width_size", sizes), ("width_check", checks)):
        if not rows:
            continue
        for k in rows[0]:
            if k in ("path", "scene"):
                continue
            ds[f"{dim}_{k}"] = (dim, np.array([r[k] for r in rows]), {"units": units.get(k, "1")})
    return ds


def _rows(ds, dim):
    n = ds.sizes.get(dim, 0)
    keys = [k for k in ds if k.startswith(dim + "_")]
    return [{k[len(dim) + 1:]: ds[k].values[i] for k in keys} for i in range(n)]


def _num(v, fmt):
    v = float(v)
    return format(v, fmt) if np.isfinite(v) else "-"


def _ensemble_cell(s):
    """The width's ensemble verdict in words (files without it: '-')."""
    reason = str(s.get("ensemble_reason", "n/a"))
    if reason in ("n/a", "-"):
        return "-"
    tr = (f"{float(s['ensemble_trend']):+.1%} +/- {float(s['ensemble_trend_ci']):.1%} over "
          f"{float(s['ensemble_window_D_root']):.2f} D_root"
          if np.isfinite(float(s["ensemble_trend"])) else "")
    if reason == "trend":
        word = ("**refused**, trend" if bool(s.get("refused", True))
                else "not steady (trend; the ensemble gate off)")
    elif reason == "steady":
        word = "steady"
    else:  # no common window / no fit: no test, the packings' verdicts stand
        word = f"not tested ({reason}): the packings' verdicts stand"
    return f"{word}: {tr}" if tr else word


def width_markdown(ds):
    """The report's tables of the stored width series (empty string without any)."""
    if "width_size_width_D_root" not in ds:
        return ""
    tol = float(ds.attrs.get("width_tol", 0.05))
    lines = ["| scene | width [D_root] | grains | packings (steady) | steady mean over the "
             "packings [MPa] | sigma | mean over the common depths [MPa] | the steady "
             "packings as an ensemble (trend +/- 95 %, common window) |",
             "|---|---|---|---|---|---|---|---|"]
    for s in _rows(ds, "width_size"):
        scene = (f"{s['series']}: {s['mode']} at {float(s['ratio']):g}, "
                 f"{WALLS.get(str(s['walls']), s['walls'])}, far field "
                 f"{float(s['far_field_D50']):g} D50")
        p = float(s["pressure"])
        lines.append(
            f"| {scene} | {float(s['width_D_root']):g} | {int(s['particles']):,} | "
            f"{int(s['packings'])} ({int(s['steady_packings'])}) | "
            + (f"{p / 1e6:.4g}" if np.isfinite(p) else "-") + " | "
            + (f"{float(s['sigma']) / 1e6:.2g} ({s['sigma_from']})"
               if np.isfinite(float(s["sigma"])) else "-")
            + f" | {float(s['common_pressure']) / 1e6:.4g} | {_ensemble_cell(s)} |")
    lines += ["", "| series | run | width [D_root] | packing | steady mean [MPa] (trend +/- 95 %, window "
              "from) | earliest window start [D_root] | travel [D_root] | largest overlap [R] | "
              "soil ahead of the tip, porosity within 0.5 / 1 D_root | compaction's friction "
              "[deg] (porosity judged) |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for r in _rows(ds, "width_run"):
        val = (f"{float(r['pressure']) / 1e6:.4g} +/- {float(r['sem']) / 1e6:.2g} "
               f"({float(r['trend']):+.1%} +/- {float(r['trend_ci']):.1%}, from "
               f"{float(r['start_D_root']):.2f} D_root)" if bool(r["steady"]) else
               f"not steady ({float(r['trend']):+.1%} +/- {float(r['trend_ci']):.1%})")
        start = _num(r.get("rule_min_start_root", math.nan), "g")
        lines.append(f"| {r['series']} | {r['file']} | {float(r['width_D_root']):g} | {int(r['seed'])} | {val} | "
                     f"{start} | {float(r['travel_D_root']):.2f} | {float(r['max_overlap']):.2f} | "
                     f"{_num(r['soil_porosity_ahead'], '.3f')} / {_num(r['soil_porosity_near'], '.3f')} | "
                     f"{_num(r['compaction_friction_deg'], '.2f')} ({r['porosity_judged']}) |")
    checks = _rows(ds, "width_check")
    if checks:
        series = {int(s["group"]): str(s["series"]) for s in _rows(ds, "width_size")}
        lines += ["", "| series | widths [D_root] | narrower - wider, over the wider | verdict |",
                  "|---|---|---|---|"]
        for c in checks:
            d = float(c["rel_diff"])
            diff = f"{d:+.1%} +/- {float(c['rel_diff_sigma']):.1%} ({c['sigma_from']})" \
                if np.isfinite(d) else "-"
            refused = bool(c["refused"]) if "refused" in c else False
            verdict = (f"**converged** at {float(c['width']):g} D_root (within {tol:.0%} with "
                       "the 95 % interval)" if bool(c["converged"]) else
                       "none: a width refused as an ensemble (its packings' mean curve "
                       "trends)" if refused else
                       ("not every packing steady" if not bool(c["every_steady"])
                        else f"apart by more than {tol:.0%} with the 95 % interval"))
            lines.append(f"| {series.get(int(c['group']), '')} | {float(c['width']):g} -> "
                         f"{float(c['width_to']):g} | {diff} | "
                         f"{verdict} |")
    return "\n".join(lines) + "\n"
