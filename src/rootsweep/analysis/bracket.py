"""Both boundary types at the converged chamber: each stored run of the profile beside its
twin on the same packing with the other wall type (``analysis.stored_bracket``).

The chamber study closes the free-field answer between rigid lateral walls (BC3-like,
over-predicting) and side walls held at the sample pressure (BC1-like, under-predicting).
A twin is the same scene (mode, ratio, packing, chamber, velocity, representation, safety,
sector) run with the other ``walls``; the two meet the same grains, so they are compared
record by record (``chamber.paired_rel_diff``: the difference series over the depths both
runs are steady, its blocking SEM). The verdict is the chamber study's: converged where both
runs are steady and |d| + 1.96 sigma <= the tolerance (10 %).
"""

import math

import numpy as np
import xarray as xr

from .. import store
from .chamber import Z95, paired_rel_diff
from .runs import run_result
from .steady_state import SteadyRule

# what makes two runs the same scene (apart from the walls)
# (the packing by its path and its grain count: a packing of another refinement under the
# same name has another count)
SCENE_KEYS = ("mode", "ratio", "seed", "packing", "particles", "D_chamber", "H_chamber",
              "velocity", "representation", "safety", "sector")


def _scene(r):
    return tuple(str(r.get(k, "")) for k in SCENE_KEYS)


def twins(bracket_paths, run_paths, rule=None):
    """[(run, twin)] run_result dicts: each bracket file with the run of the same scene and
    the other wall type. A bracket file without such a run is an error (it names the file)."""
    rule = SteadyRule() if rule is None else rule
    runs = [run_result(p, rule) for p in run_paths]
    out = []
    for p in bracket_paths:
        t = run_result(p, rule)
        match = [r for r in runs if _scene(r) == _scene(t) and r.get("walls") != t.get("walls")]
        if not match:
            raise ValueError(f"{p}: no stored run of the same scene ({', '.join(SCENE_KEYS)}) "
                             f"with walls other than {t.get('walls')!r} to pair it with")
        out.append((match[0], t))
    return out


LATERAL = ("x_min", "x_max", "y_min", "y_max")


def _series(path):
    """(depth, pressure, mean stress on the four lateral walls) of a run file."""
    with xr.open_dataset(path, engine=store.ENGINE) as ds:
        lat = [i for i, w in enumerate(ds["wall"].values.tolist()) if str(w) in LATERAL]
        return (ds["depth"].values.astype(float), ds["pressure"].values.astype(float),
                ds["wall_stress"].values[:, lat].astype(float).mean(axis=1))


def confinement(a, b):
    """What the boundary does to the confinement: over the depths of a's steady window (from
    its start to the shorter travel), the mean pressure and lateral wall stress of both runs,
    and the apparent stress exponent n = ln(p_b / p_a) / ln(sigma_b / sigma_a) (q ~ sigma_h^n;
    NaN where the two stresses differ by under 2 %); each run's lateral stress over its last
    tenth of travel."""
    da, pa, sa = _series(a["path"])
    db, pb, sb = _series(b["path"])
    lo = float(a.get("steady_start_depth", math.nan))
    hi = min(da[-1], db[-1])
    out = dict(run_lateral_stress_end=float(sa[da >= 0.9 * da[-1]].mean()),
               twin_lateral_stress_end=float(sb[db >= 0.9 * db[-1]].mean()),
               window_run_pressure=math.nan, window_twin_pressure=math.nan,
               window_run_lateral_stress=math.nan, window_twin_lateral_stress=math.nan,
               stress_exponent=math.nan)
    sel_a, sel_b = (da >= lo) & (da <= hi), (db >= lo) & (db <= hi)
    if not (np.isfinite(lo) and sel_a.sum() >= 8 and sel_b.sum() >= 8):
        return out
    out.update(window_run_pressure=float(pa[sel_a].mean()),
               window_twin_pressure=float(pb[sel_b].mean()),
               window_run_lateral_stress=float(sa[sel_a].mean()),
               window_twin_lateral_stress=float(sb[sel_b].mean()))
    ls = math.log(out["window_twin_lateral_stress"] / out["window_run_lateral_stress"])
    if abs(ls) > 0.02:
        out["stress_exponent"] = math.log(out["window_twin_pressure"]
                                          / out["window_run_pressure"]) / ls
    return out


def bracket_rows(pairs, tol=0.10):
    """One row per twin pair: both runs' steady verdicts and means, the paired relative
    difference (twin - run) / mean with its 1-sigma, and the verdict."""
    rows = []
    for a, b in pairs:
        ok = bool(a["steady"] and b["steady"])
        d, sd = paired_rel_diff(b, a) if ok else (math.nan, math.nan)
        rows.append(dict(
            mode=str(a["mode"]), ratio=float(a["ratio"]), seed=int(a.get("seed", 0)),
            walls=str(a.get("walls", "")), twin_walls=str(b.get("walls", "")),
            steady=ok, run_steady=bool(a["steady"]), twin_steady=bool(b["steady"]),
            run_pressure=float(a["steady_mean_pressure"]),
            run_sem=float(a["steady_sem_pressure"]),
            twin_pressure=float(b["steady_mean_pressure"]),
            twin_sem=float(b["steady_sem_pressure"]),
            run_trend=float(a["steady_trend"]), run_trend_ci=float(a["steady_trend_ci"]),
            twin_trend=float(b["steady_trend"]), twin_trend_ci=float(b["steady_trend_ci"]),
            paired_rel_diff=d, paired_rel_diff_sigma=sd,
            converged=bool(ok and np.isfinite(d) and abs(d) + Z95 * sd <= tol),
            run_max_overlap=float(a["max_overlap"]), twin_max_overlap=float(b["max_overlap"]),
            twin_travel_D_root=float(b["travel_D_root"]),
            twin_wall_seconds=float(b.get("wall_seconds", math.nan)),
            twin_file=str(b["path"]).rsplit("/", 1)[-1],
            chamber_D_root=float(a["D_chamber"]) / float(a["D_root"]),
            chamber_D50=float(a["D_chamber"]) / float(a["D50"]), **confinement(a, b)))
    return rows


def bracket_dataset(bracket_paths, run_paths, rule=None, tol=0.10):
    """The twin pairs as variables bracket_<name> on dim ``bracket`` (attrs bracket_tol)."""
    rows = bracket_rows(twins(bracket_paths, run_paths, rule), tol)
    ds = xr.Dataset(attrs={"bracket_tol": float(tol)})
    if not rows:
        return ds
    units = {k: "Pa" for k in ("run_pressure", "run_sem", "twin_pressure", "twin_sem",
                               "run_lateral_stress_end", "twin_lateral_stress_end",
                               "window_run_pressure", "window_twin_pressure",
                               "window_run_lateral_stress", "window_twin_lateral_stress")}
    units.update(twin_travel_D_root="D_root", twin_wall_seconds="s", chamber_D_root="D_root",
                 chamber_D50="D50")
    for k in rows[0]:
        ds[f"bracket_{k}"] = ("bracket", np.array([r[k] for r in rows]),
                              {"units": units.get(k, "1")})
    return ds


WALLS = {"fixed": "rigid walls", "lateral_servo": "side walls at the pressure",
         "servo": "six walls at the pressure"}


def bracket_markdown(ds):
    """The report's table of the twin pairs (empty string without any)."""
    if "bracket_mode" not in ds:
        return ""
    tol = float(ds.attrs.get("bracket_tol", 0.10))
    lines = ["| mode | D_root/D50 | packing | stored run [MPa] (trend +/- 95 %) | its twin [MPa] "
             "(trend +/- 95 %) | twin - run, paired | verdict | largest overlap [R] |",
             "|---|---|---|---|---|---|---|---|"]

    def cell(v, who):
        walls = WALLS.get(str(v["walls" if who == "run" else "twin_walls"]), "")
        value = (f"{v[who + '_pressure'] / 1e6:.4g} +/- {v[who + '_sem'] / 1e6:.2g}"
                 if v[who + "_steady"] else "not steady")
        return (f"{walls}: {value} ({v[who + '_trend']:+.1%} +/- "
                f"{v[who + '_trend_ci']:.1%})")

    for i in range(ds.sizes["bracket"]):
        v = {k[len("bracket_"):]: ds[k].values[i] for k in ds if k.startswith("bracket_")}
        d, sd = float(v["paired_rel_diff"]), float(v["paired_rel_diff_sigma"])
        diff = f"{d:+.1%} +/- {sd:.1%}" if np.isfinite(d) else "-"
        verdict = (f"**converged** (within {tol:.0%} with the 95 % interval)"
                   if v["converged"] else
                   ("not both steady" if not v["steady"] else f"apart by more than {tol:.0%}"))
        lines.append(f"| {v['mode']} | {float(v['ratio']):g} | {int(v['seed'])} | "
                     f"{cell(v, 'run')} | {cell(v, 'twin')} | {diff} | {verdict} | "
                     f"{float(v['run_max_overlap']):.2f} / {float(v['twin_max_overlap']):.2f} |")
    lines += ["", "What each boundary does to the confinement, over the stored run's steady "
              "window (from its start to the shorter travel): mean pressure and mean stress on "
              "the four lateral walls of both runs, the apparent exponent n of q ~ sigma_h^n "
              "between them, and each run's lateral stress over its last tenth of travel:", "",
              "| mode | D_root/D50 | packing | pressure run / twin [MPa] | lateral stress run / "
              "twin [kPa] | n | lateral stress at the end, run / twin [kPa] |",
              "|---|---|---|---|---|---|---|"]
    for i in range(ds.sizes["bracket"]):
        v = {k[len("bracket_"):]: float(ds[k].values[i]) for k in ds
             if k.startswith("bracket_") and ds[k].dtype.kind in "fiub"}
        n = f"{v['stress_exponent']:.2f}" if np.isfinite(v["stress_exponent"]) else "-"
        lines.append(
            f"| {ds['bracket_mode'].values[i]} | {v['ratio']:g} | {int(v['seed'])} | "
            f"{v['window_run_pressure'] / 1e6:.4g} / {v['window_twin_pressure'] / 1e6:.4g} | "
            f"{v['window_run_lateral_stress'] / 1e3:.4g} / "
            f"{v['window_twin_lateral_stress'] / 1e3:.4g} | {n} | "
            f"{v['run_lateral_stress_end'] / 1e3:.4g} / {v['twin_lateral_stress_end'] / 1e3:.4g} |")
    return "\n".join(lines) + "\n"
