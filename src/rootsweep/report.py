"""``results/report.md``: our headline numbers beside the paper's, figures, timings.

Reads only stored files: the sweep file (``analysis/sweep.h5``), the figures folder,
optionally Snakemake benchmark TSV files (columns ``s``, ``h:m:s``, ``max_rss``, ``max_vms``,
``max_uss``, ``max_pss``, ``io_in``, ``io_out``, ``mean_load``, ``cpu_time``; one row per
repeat) and ``analysis/speed_vs_error.h5`` (dim ``setting``; ``wall_seconds``,
``relative_error``, ``relative_error_sem``).

Agreement is stated as what it is: whether the paper's value lies inside our 95 % interval,
whether two intervals overlap, or the relative / absolute difference.
"""

import json
import math
import os
from pathlib import Path

import numpy as np

from . import store
from .analysis import paper
from .analysis.bracket import bracket_markdown
from .analysis.width import width_markdown
from .plots import FIGURE_NAMES

FIGURE_CAPTIONS = {
    "fig5": "Fig. 5: sensitivity of the mean force to D_chamber/D_root and to the velocity "
            "(D_root/D50 = 6.8)",
    "fig6": "Fig. 6: mean force (a) and pressure (b) vs D_root/D50, regressions with 95 % "
            "bands, pile theory",
    "fig7": "Fig. 7: inter-particle normal contact forces of the packing, <F_tip> marked",
    "fig8": "Fig. 8: pressure vs depth, growth vs push, D_root/D50 = 0.1 and 6.8",
    "speed": "Wall time and particle-steps/s of the runs",
    "speed_vs_error": "Speed against error of the model reductions",
    "triaxial": "Triaxial tests: stress ratio and volumetric strain against axial strain, "
                "periodic cell (the pile line's angle) and rigid-wall box",
}


def _finite(*v):
    return all(isinstance(x, (int, float, np.floating, np.integer)) and math.isfinite(x)
               for x in v)


def _fmt(v, digits=3, unit=""):
    if not _finite(v):
        return "n/a"
    return f"{v:.{digits}g}{unit}"


def agree_interval(ours, ours_half, ref, ref_half=None):
    """Compare ours +/- ours_half with ref (+/- ref_half)."""
    if not _finite(ours, ref):
        return "not computed"
    d = ours - ref
    if _finite(ours_half) and abs(d) <= ours_half:
        return "paper value within our 95 % CI"
    if _finite(ours_half) and ref_half is not None and _finite(ref_half) \
            and abs(d) <= ours_half + ref_half:
        return "95 % intervals overlap"
    tail = "outside our 95 % CI" if _finite(ours_half) else "no CI (too few points)"
    return f"differs by {d:+.3g} ({tail})"


def agree_relative(ours, ref):
    if not _finite(ours, ref) or ref == 0:
        return "not computed"
    return f"differs by {100.0 * (ours / ref - 1.0):+.1f} %"


def agree_percent_points(ours, ours_se, ref):
    if not _finite(ours, ref):
        return "not computed (growth or push run missing)"
    d = ours - ref
    if abs(d) < 0.05:
        return "agrees to 0.1 percentage points"
    if _finite(ours_se) and ours_se > 0:
        return f"differs by {d:+.1f} points ({abs(d) / ours_se:.1f} standard errors)"
    return f"differs by {d:+.1f} points"


def headline_rows(attrs):
    """Rows (quantity, paper, ours, agreement) of the headline table."""
    a = attrs
    rows = []
    k, kc = a.get("slope_small", math.nan), a.get("slope_small_ci95", math.nan)
    rows.append(("slope k of log F vs log(D_root/D50), ratio < "
                 f"{a.get('regime_boundary', 1.0):g} (eq. 5)",
                 f"{paper.SLOPE_SMALL} ± {paper.SLOPE_SMALL_CI95}",
                 f"{_fmt(k)} ± {_fmt(kc)} (n = {a.get('fit_small_n', 0)})",
                 agree_interval(k, kc, paper.SLOPE_SMALL, paper.SLOPE_SMALL_CI95)))
    k, kc = a.get("slope_large", math.nan), a.get("slope_large_ci95", math.nan)
    rows.append((f"slope k, ratio > {a.get('regime_boundary', 1.0):g}",
                 f"tends to {paper.SLOPE_LARGE:g}",
                 f"{_fmt(k)} ± {_fmt(kc)} (n = {a.get('fit_large_n', 0)})",
                 agree_interval(k, kc, paper.SLOPE_LARGE)))
    q40 = a.get("pile_pressure_40deg", math.nan)
    rows.append(("pile theory q = a Nq_max at 40° (eq. 6)",
                 f"{paper.PILE_PRESSURE_40DEG / 1e6:g} MPa",
                 f"{_fmt(q40 / 1e6, 4)} MPa (Nq_max = {_fmt(a.get('pile_Nq_max_40deg'), 4)}, "
                 "Meyerhof 1976 via Das' table)",
                 agree_relative(q40, paper.PILE_PRESSURE_40DEG)))
    qphi = a.get("pile_pressure_measured_phi", math.nan)
    pl, r = a.get("largest_ratio_mean_pressure", math.nan), a.get("largest_ratio", math.nan)
    phi = a.get("friction_angle_deg", math.nan)
    qcs = a.get("pile_pressure_critical_state_phi", math.nan)
    cs = f"; at the critical-state {_fmt(a.get('critical_state_angle_deg'), 3)}°: " \
         f"{_fmt(qcs / 1e6)} MPa" if _finite(qcs) else ""
    top = a.get("pile_table_max_deg", 45.0)
    if _finite(phi) and not _finite(qphi) and phi > top:
        qtxt = (f"q({_fmt(phi, 3)}°) beyond Meyerhof's table (20-{top:g}°): above "
                f"{_fmt(a.get('pile_pressure_table_max', math.nan) / 1e6)} MPa")
    else:
        qtxt = f"q({_fmt(phi, 3)}°) = {_fmt(qphi / 1e6)} MPa"
    quarter = ", quarter chamber" if a.get("largest_ratio_sector_fraction", 1.0) < 1.0 else ""
    rows.append((f"growth pressure at the largest ratio ({_fmt(r)}{quarter}) vs pile theory at our φ "
                 f"(peak, {_triaxial_basis(a, '')})",
                 "triangles tend to the 17.75 MPa line",
                 f"{_fmt(pl / 1e6)} ± {_fmt(a.get('largest_ratio_sem_pressure', math.nan) / 1e6)}"
                 f" MPa vs {qtxt}{cs}",
                 agree_relative(pl, qphi) if _finite(qphi) else "not comparable (angle beyond the table)"))
    for ratio, ref in paper.REDUCTION_PERCENT.items():
        key = f"reduction_percent_{ratio:g}"
        v, se = a.get(key, math.nan), a.get(key + "_sem", math.nan)
        rows.append((f"pressure reduction growth vs push, D_root/D50 = {ratio:g} (Fig. 8)",
                     f"{ref:g} %", f"{_fmt(v)} ± {_fmt(se, 2)} %{_reduction_basis(a, ratio)}",
                     agree_percent_points(v, se, ref)))
    for ratio, within in paper.TIP_FORCE_WITHIN_PARTICLE_RANGE.items():
        key = f"tip_to_particle_force_{ratio:g}"
        v = a.get(key, math.nan)
        ours_within = bool(a.get(key + "_within_range", 0))
        pc = a.get(key + "_percentile", math.nan)
        ref = "within the range of F_particles" if within else "outside the range"
        if _finite(v):
            ours = f"{_fmt(v)} ({'within' if ours_within else 'outside'} the range; " \
                   f"percentile {_fmt(pc)})"
            agreement = "same" if ours_within == within else "differs"
        else:
            ours, agreement = "n/a", ("not computed (no steady entry at this ratio, or "
                                        "the packing missing)")
        rows.append((f"<F_tip>/<F_particles>, D_root/D50 = {ratio:g} (Fig. 7)", ref, ours,
                     agreement))
    rows += _extra_ratio_rows(a)
    for prefix, what in (("", "pile-theory input"), ("walls_", "beside it")):
        phi = a.get(f"{prefix}friction_angle_deg", math.nan)
        where = _triaxial_basis(a, prefix)
        if prefix and not _finite(phi):
            continue  # no rigid-wall test beside the pile-theory input: no row
        rows.append((f"friction angle of the soil, triaxial peak ({where}; {what})",
                     f"{paper.FRICTION_ANGLE_DEG}°",
                     f"{_fmt(phi, 3)}°" if _finite(phi) else "n/a",
                     agree_relative(phi, paper.FRICTION_ANGLE_DEG)))
        cs = a.get(f"{prefix}critical_state_angle_deg", math.nan)
        if _finite(cs):
            rows.append((f"critical-state friction angle, 15-20 % axial strain ({where})",
                         "n/a", f"{_fmt(cs, 3)} ± {_fmt(a.get(f'{prefix}critical_state_sem_deg'), 2)}°",
                         "paper gives one angle"))
    return rows


def _triaxial_basis(a, prefix):
    """'periodic cell, 8000 grains, porosity 0.41' for the friction-angle rows."""
    b = a.get(f"{prefix}friction_angle_boundary", "none")
    n = int(a.get(f"{prefix}friction_angle_grains", 0) or 0)
    por = a.get(f"{prefix}friction_angle_porosity", math.nan)
    if b == "none":
        return "no test"
    return f"{b}, {n:,} grains, porosity {_fmt(por, 3)}"


def _reduction_basis(a, ratio):
    """' (3 packings, equal depths 0-16 D50; push shaft +0.45 N/mm)' for a reduction row."""
    n = int(a.get(f"reduction_pairs_{ratio:g}", 0) or 0)
    if n == 0:
        return " (no packing with a steady growth run and a push run)"
    s0, s1 = a.get(f"reduction_start_D50_{ratio:g}"), a.get(f"reduction_end_D50_{ratio:g}")
    r0, r1 = a.get(f"reduction_start_D_root_{ratio:g}"), a.get(f"reduction_end_D_root_{ratio:g}")
    depth = f"{_fmt(s0, 2)}-{_fmt(s1, 3)} D50" if ratio < 1 else \
        f"{_fmt(r0, 2)}-{_fmt(r1, 3)} D_root"
    out = f" ({n} packing{'s' if n > 1 else ''}, equal depths {depth}"
    g = a.get(f"shaft_force_gradient_{ratio:g}", math.nan)
    if _finite(g):
        out += f"; push shaft force grows {_fmt(g * 1e-3, 2)} N/mm"
        f = a.get(f"unit_skin_friction_{ratio:g}", math.nan)
        if _finite(f):
            out += f", unit skin friction {_fmt(f * 1e-3, 3)} kPa"
    return out + ")"


def _stored_ratios(attrs, prefix):
    """Ratios r with an attribute ``<prefix>_<r>`` (not its _sem/_percentile/... companions)."""
    out = []
    for k in attrs:
        if k.startswith(prefix + "_"):
            try:
                out.append(float(k[len(prefix) + 1:]))
            except ValueError:
                pass
    return sorted(out)


def _extra_ratio_rows(a):
    """Reductions and force ratios the analysis computed at ratios the paper does not quote."""
    rows = []
    for r in _stored_ratios(a, "reduction_percent"):
        if any(abs(r - q) <= 1e-9 * q for q in paper.REDUCTION_PERCENT):
            continue
        key = f"reduction_percent_{r:g}"
        rows.append((f"pressure reduction growth vs push, D_root/D50 = {r:g}", "—",
                     f"{_fmt(a[key])} ± {_fmt(a.get(key + '_sem', math.nan), 2)} %"
                     f"{_reduction_basis(a, r)}",
                     "no paper value at this ratio"))
    for r in _stored_ratios(a, "tip_to_particle_force"):
        if any(abs(r - q) <= 1e-9 * q for q in paper.TIP_FORCE_WITHIN_PARTICLE_RANGE):
            continue
        key = f"tip_to_particle_force_{r:g}"
        within = "within" if a.get(key + "_within_range", 0) else "outside"
        rows.append((f"<F_tip>/<F_particles>, D_root/D50 = {r:g}", "—",
                     f"{_fmt(a[key])} ({within} the range)", "no paper value at this ratio"))
    return rows


def pile_rows(a):
    """Issue 12, item 5: q = a Nq at 40 deg, the measured peak and the critical state for
    each factor (Meyerhof's table; the factor the paper's 17.75 MPa implies), and the ratio
    of the growth pressure at the largest ratio to each."""
    from .analysis.pile_theory import pile_rows as rows_of
    angles = {"40° (the paper's)": 40.0,
              f"measured peak ({_triaxial_basis(a, '')})": a.get("friction_angle_deg", math.nan),
              "measured critical state": a.get("critical_state_angle_deg", math.nan)}
    p = a.get("largest_ratio_mean_pressure", math.nan)
    out = []
    for r in rows_of(angles, p, a.get("pile_a", 0.05e6)):
        nq = _fmt(r["Nq"], 4) if _finite(r["Nq"]) else "beyond the table"
        q = f"{_fmt(r['q'] / 1e6, 4)} MPa" if _finite(r["q"]) else "-"
        ratio = _fmt(r["ratio"], 3) if _finite(r["ratio"]) else "-"
        out.append((r["description"], f"{r['angle']}: {_fmt(r['phi_deg'], 3)}°", nq, q, ratio))
    return out


def _table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c).replace("|", "/") for c in r) + " |" for r in rows]
    return "\n".join(out)


def sweep_rows(ds):
    rows = []
    for i, r in enumerate(ds["ratio"].values):
        for mode in ds["mode"].values:
            sub = ds.sel(mode=mode).isel(ratio=i)
            f = float(sub["mean_force"])
            refused = "ensemble_reason" in sub and str(sub["ensemble_reason"].values) == "trend"
            if not math.isfinite(f) and not refused:
                continue
            frac = float(sub["sector_fraction"]) if "sector_fraction" in sub else 1.0
            rows.append((f"{r:g}", f"{mode} (quarter)" if frac < 1.0 else str(mode),
                         f"{int(sub['n_steady'])} / {int(sub['n_runs'])}"
                         if "n_steady" in sub else "1 / 1",
                         "refused as an ensemble" if not math.isfinite(f) else
                         f"{f:.4g} ± {float(sub['sem_force']):.2g}",
                         "n/a (the runs' mean curve trends: Steady state of the ensembles)"
                         if not math.isfinite(f) else
                         f"{float(sub['mean_pressure']) / 1e6:.4g} ± "
                         f"{float(sub['sem_pressure']) / 1e6:.2g}",
                         _fmt(float(sub["particles"]), 6),
                         _fmt(float(sub["wall_seconds"]), 4),
                         _fmt(float(sub["particle_steps_per_s"]), 3),
                         _fmt(float(sub["inertial_number"]), 2)))
    return rows


def _tip_verdict(sub):
    """'; tip alone steady (+a ± b %, p MPa)' for a push run (its total climbs with the
    shaft); '' for growth runs and sweep files without the tip's verdict."""
    if "tip_steady" not in sub or not math.isfinite(float(sub["tip_steady"])):
        return ""
    word = "steady" if float(sub["tip_steady"]) > 0.5 else "not steady"
    return (f"; tip alone {word} ({100 * float(sub['tip_trend']):+.1f} ± "
            f"{100 * float(sub['tip_trend_ci']):.1f} %, "
            f"{float(sub['tip_mean_pressure']) / 1e6:.4g} MPa)")


def _stop_note(sub):
    """' (stopped at its first pass)' where the stop rule stopped the run unconfirmed; ' (first
    passed at x D_root, unconfirmed)' where it passed once and the run went on to its limit."""
    if "stop_confirmed" in sub and float(sub["stop_confirmed"]) == 0.0:
        return " (stopped at its first pass)"
    if "stop_first_pass_D_root" in sub and "stop_confirmed" in sub and \
            math.isnan(float(sub["stop_confirmed"])) and \
            math.isfinite(float(sub["stop_first_pass_D_root"])):
        return f" (first passed at {float(sub['stop_first_pass_D_root']):.2f} D_root, unconfirmed)"
    return ""


def run_rows(ds):
    """Rows (run file, D_root/D50, mode, seed, verdict, trend, window, travel, largest
    overlap, window mean) of the per-run table: every run's steady-state verdict."""
    if "run" not in ds.dims:
        return []
    rows = []
    order = np.lexsort((ds["run_seed"].values, ds["run_mode"].values, ds["run_ratio"].values))
    for k in order:
        sub = ds.isel(run=int(k))
        ovl = float(sub["max_overlap"])
        rows.append((f"`{Path(str(sub['run_file'].values)).name}`",
                     f"{float(sub['run_ratio']):g}", str(sub["run_mode"].values),
                     str(int(sub["run_seed"])),
                     ("steady" if bool(sub["steady"]) else f"**not steady** "
                                                           f"({sub['steady_reason'].values})")
                     + _tip_verdict(sub),
                     f"{100 * float(sub['steady_trend']):+.1f}" + (
                         f" ± {100 * float(sub['steady_trend_ci']):.1f}"
                         if "steady_trend_ci" in sub else "") + " %",
                     f"{float(sub['window_D_root']):.2f} D_root / "
                     f"{float(sub['window_D50']):.3g} D50",
                     f"{float(sub['travel_D_root']):.2f} D_root" + _stop_note(sub),
                     f"{ovl:.2f}" + (" (> 0.3)" if ovl > 0.3 else ""),
                     f"{float(sub['run_mean_pressure']) / 1e6:.4g} ± "
                     f"{float(sub['run_sem_pressure']) / 1e6:.2g}"))
    return rows


def read_benchmark(path):
    """Mean of each numeric column of a Snakemake benchmark TSV (pandas: an xarray
    dependency), the first value of the others, and the number of repeats."""
    import pandas as pd
    df = pd.read_csv(path, sep="\t")
    rec = {c: float(df[c].mean()) if pd.api.types.is_numeric_dtype(df[c])
           else df[c].iloc[0] for c in df.columns}
    rec["repeats"] = len(df)
    return rec


def _bench_items(bench_records):
    if bench_records is None:
        return []
    if isinstance(bench_records, dict):
        return list(bench_records.items())
    return [(Path(p).stem, p) for p in bench_records]


def run_rate(bench_path, run_rates):
    """particle-steps/s of the run a benchmark file belongs to: the run file with the same
    stem (results/benchmarks/<name>.tsv <-> results/runs/<name>.h5); when several run files
    share the stem, the one whose folder also matches. NaN when none does (compaction, ...)."""
    p = Path(bench_path)
    same = [(Path(r), v) for r, v in run_rates.items() if Path(r).stem == p.stem]
    if len(same) > 1:
        same = [(r, v) for r, v in same if r.parent.name == p.parent.name]
    return float(same[0][1][0]) if len(same) == 1 else math.nan


def ensemble_rows(ds):
    """Rows (D_root/D50, mode, steady packings, common window, trend +/- 95 %, verdict, the
    single runs' resolutions) of the ensemble steady test: entries with two or more steady
    packings (sweep variable ensemble_trend)."""
    if "ensemble_trend" not in ds:
        return []
    rows = []
    for i, r in enumerate(ds["ratio"].values):
        for mode in ds["mode"].values:
            sub = ds.sel(mode=mode).isel(ratio=i)
            if not math.isfinite(float(sub["ensemble_steady"])):
                continue
            w = float(sub["ensemble_window"])
            runs = (ds["run_mode"].values == mode) & np.isclose(ds["run_ratio"].values, r) \
                & ds["steady"].values
            # from the runs: a gated entry's own D_root is NaN
            d_root = float(ds["run_D_root"].values[runs][0])
            d50 = float(ds["run_D50"].values[runs][0])
            single = 100 * ds["steady_trend_ci"].values[runs]
            trend = float(sub["ensemble_trend"])
            why = str(sub["ensemble_reason"].values) if "ensemble_reason" in sub else (
                "trend" if math.isfinite(trend) else "no fit")
            rows.append((f"{r:g}", str(mode), str(int(sub["n_steady"])),
                         f"{w / d_root:.2f} D_root / {w / d50:.3g} D50",
                         f"{100 * trend:+.1f} ± "
                         f"{100 * float(sub['ensemble_trend_ci']):.1f} %",
                         "steady" + f", p = {float(sub['ensemble_p_value']):.2g}"
                         if float(sub["ensemble_steady"]) > 0.5 else
                         "**not steady** (trend)" + f", p = {float(sub['ensemble_p_value']):.2g}"
                         if why == "trend" else f"not tested ({why}): the runs' verdicts stand",
                         ", ".join(f"{c:.0f}" for c in sorted(single)) + " %"))
    return rows


def bench_rows(bench_records, ds):
    import json
    rates = json.loads(ds.attrs.get("run_rates", "{}"))
    rows = []
    for label, path in _bench_items(bench_records):
        if not Path(path).exists():
            rows.append((label, "missing", "", "", "", "", "", 0))
            continue
        rec = read_benchmark(path)
        rows.append((label, _fmt(rec.get("s", math.nan), 4), str(rec.get("h:m:s", "n/a")),
                     _fmt(rec.get("max_rss", math.nan), 4),
                     _fmt(rec.get("cpu_time", math.nan), 4),
                     _fmt(rec.get("mean_load", math.nan), 3),
                     _fmt(run_rate(path, rates), 3), rec["repeats"]))
    return rows


def _default_levers(sve):
    """One paragraph: the lever settings of the default profile's run and what they cost."""
    roles = [str(r) for r in sve["role"].values]
    files = sve.attrs.get("run_files", [])
    if isinstance(files, str):  # the store keeps lists as JSON text
        import json
        files = json.loads(files)
    files = list(np.atleast_1d(files))
    out = []
    for k, role in enumerate(roles):
        if role != "default" or k >= len(files) or not Path(str(files[k])).exists():
            continue
        a = store.read(str(files[k])).attrs
        e = 100 * float(sve["relative_error"].values[k])
        es = 100 * float(sve["relative_error_sem"].values[k])
        out += [f"**Default profile's levers at D_root/D50 = {float(sve['ratio'].values[k]):g}**: "
                f"safety {float(a['safety']):g}, velocity {float(a['velocity']):g} m/s, density "
                f"scale {float(a['density_scale']):g}, representation {a['representation']}, "
                f"D_chamber = {float(a['D_chamber']) / float(a['D50']):.4g} D50, refinement "
                f"{'on' if int(a.get('refinement', 0)) else 'off'}, active zone "
                f"{'on' if int(a.get('active_zone', 0)) else 'off'}, physics switches on; "
                f"{_fmt(float(sve['speedup'].values[k]), 3)} times faster than the reference, "
                f"error of the steady pressure {_fmt(e, 3)} ± {_fmt(es, 2)} %.", ""]
    return out


def speed_vs_error_rows(path):
    ds = store.read(path)
    levers = [c for c in ds.coords if c not in ("setting", "compared_with")]
    cols = ["particles", "frozen_fraction"]
    cols = [c for c in cols if c in ds]
    header = ["setting"] + levers + ["wall time [s]", "speed-up", "particle-steps/s",
                                     "inertial number", "error of the steady pressure"] + \
        [{"particles": "grains", "frozen_fraction": "frozen (mean)"}[c] for c in cols] + \
        (["compared with"] if "compared_with" in ds.coords else [])
    rows = []
    for k in range(ds.sizes["setting"]):
        sub = ds.isel(setting=k)
        rows.append([str(sub["setting"].values)] + [str(sub[c].values) for c in levers]
                    + [_fmt(float(sub["wall_seconds"]), 4),
                       _fmt(float(sub["speedup"]), 3) if "speedup" in sub else "n/a",
                       _fmt(float(sub["particle_steps_per_s"]), 3)
                       if "particle_steps_per_s" in sub else "n/a",
                       _fmt(float(sub["inertial_number"]), 2)
                       if "inertial_number" in sub else "n/a",
                       f"{_fmt(100 * float(sub['relative_error']), 3)} ± "
                       f"{_fmt(100 * float(sub['relative_error_sem']), 2)} %"
                       + ("" if "equal_depths" not in sub or bool(sub["equal_depths"])
                          else " (own windows)")
                       + ("" if "steady" not in sub or bool(sub["steady"])
                          else " (not steady)")]
                    + [(f"{int(sub[c]):,}" if c == "particles" else
                        f"{100 * float(sub[c]):.0f} %") for c in cols]
                    + ([Path(str(sub["compared_with"].values)).stem]
                       if "compared_with" in ds.coords else []))
    return header, rows


def _series_by_start(ds):
    """{earliest window start [D_root]: the width series judged with it} (files without the
    record: {})."""
    if "width_run_rule_min_start_root" not in ds:
        return {}
    out = {}
    for name, start in zip(ds["width_run_series"].values,
                           ds["width_run_rule_min_start_root"].values):
        names = out.setdefault(float(start), [])
        if str(name) not in names:
            names.append(str(name))
    return out


def write_report(sweep_path, figures_dir, out_md, bench_records=None,
                 speed_vs_error_path=None):
    """Write the Markdown report; returns its path.

    bench_records: Snakemake benchmark TSV paths (list, labelled by file stem) or
    {label: path}. Figures are linked relative to out_md's folder; missing ones are listed.
    """
    out_md = Path(out_md)
    figures_dir = Path(figures_dir)
    ds = store.read(sweep_path)
    a = ds.attrs
    parts = ["# rootsweep: results against the paper", "",
             f"Sweep file `{sweep_path}` (rootsweep {a.get('rootsweep_version', '?')}, commit "
             f"`{a.get('git_commit', '?')}`, created {a.get('created', '?')}).", "",
             "## Headline numbers", "",
             _table(("quantity", "paper", "ours", "agreement"), headline_rows(a)), "",
             "Pile theory (eq. 6) uses Meyerhof's (1976) maximum N*_q as tabulated by Das "
             "(log interpolation); the paper's 17.75 MPa corresponds to Nq_max = 355, the "
             "table gives 346 at 40°. Uncertainties are standard errors (blocking) of the "
             "steady means, propagated; slope intervals are 95 % t intervals.", "",
             "## Pile theory beside the answer", "",
             f"q = a Nq (eq. 6, a = {_fmt(a.get('pile_a', 0.05e6) / 1e6)} MPa) for two factors; "
             f"the ratio is the growth pressure at the largest ratio "
             f"({_fmt(a.get('largest_ratio', math.nan))}) over q.", "",
             _table(("factor", "friction angle", "Nq", "q", "pressure / q"), pile_rows(a)), "",
             "## Sweep", ""]
    srows = sweep_rows(ds)
    parts.append(_table(("D_root/D50", "mode", "runs (steady / all)", "mean force [N]",
                         "mean pressure [MPa]", "particles (mean of its runs)",
                         "wall time [s] (sum of its runs)", "particle-steps/s",
                         "inertial number"), srows)
                 if srows else "No steady runs.")
    rrows = run_rows(ds)
    if rrows:
        parts += ["", "## Steady state of every run", "",
                  f"{a.get('runs_steady', '?')} of {a.get('runs_total', '?')} sweep runs pass "
                  "the steady-state test (MSER-5 start, then a window of at least the minimum "
                  "travel with no significant trend beyond the tolerance: "
                  "`analysis/steady_state.py`, thresholds in the sweep file's `config`). Only "
                  "these enter the table above, the fits and the headline numbers (a "
                  "saving: two means at equal depths on a packing whose growth run is "
                  "steady), and a point of several packings only where their mean curve "
                  "passes too (Steady state of the ensembles); a point below the rule's "
                  "ratio_split is the mean over its steady packings (seeds). Trend: "
                  "change of the fitted line across the window, relative to the mean, with "
                  "its 95 % half-width: the test's resolution (a ramp well inside it passes; "
                  "where it exceeds 100 %, below D_root/D50 = 1, the window cannot tell a "
                  "flat series from a steep ramp and its verdict says only that none was "
                  "seen). A travel marked \"stopped at its first pass\" ended where the "
                  "run's stop rule first passed, unconfirmed (a first passing window may be a "
                  "pause in a slow climb: penetration.stop.confirm_root / confirm_d50 make "
                  "the rule pass again further on before it stops); the verdict here is the "
                  "analysis' own test of the stored series either way. A "
                  "largest overlap above 0.3 R is flagged: the soft contacts (Ec = 5e8 Pa) are "
                  "then far from the rigid-grain limit.", "",
                  _table(("run", "D_root/D50", "mode", "seed", "verdict", "trend (± 95 %)",
                          "window", "travel", "largest overlap / R", "window mean [MPa]"), rrows)]
    erows = ensemble_rows(ds)
    if erows:
        parts += ["", "## Steady state of the ensembles", "",
                  "A point over two or more steady packings is tested once more as a whole: "
                  "the same trend test on the packings' mean curve over the depths every "
                  "steady window covers (`steady_state.ensemble_steady_test`). The packings "
                  "are independent, so its resolution shrinks as 1/sqrt(n) with their number, "
                  "where a longer window of one packing buys little at small D_root/D50. "
                  + ("A point refused here (a trend) leaves the tables, the fits and the "
                     "headline numbers (`steady.ensemble_gate`), the growth-vs-push savings "
                     "excepted: they compare the two modes at equal depths."
                     # a sweep file written before the gate existed has no key: not gated
                     if json.loads(ds.attrs.get("config", "{}")).get("steady", {})
                     .get("ensemble_gate", False) else
                     "Reported only: `steady.ensemble_gate` is off, so a refused point "
                     "stays in the tables."), "",
                  _table(("D_root/D50", "mode", "steady packings", "common window",
                          "ensemble trend (± 95 %)", "verdict",
                          "the single runs' resolutions (± 95 %)"), erows)]
    btable = bracket_markdown(ds)
    sweep_start = float(json.loads(ds.attrs.get("config", "{}")).get("steady", {})
                        .get("min_start_root", 0.0))

    def own_rule(start, who="These runs are", made="they were"):
        """A sentence where stored runs are judged by another window start than the sweep's
        (analysis.stored_steady: the rule those runs were made under)."""
        if not np.isfinite(start) or start == sweep_start:
            return ""
        return (f" {who} judged by the rule {made} made under, the window's "
                f"earliest start at {start:g} D_root (`analysis.stored_steady`), where the "
                f"sweep's runs are judged from {sweep_start:g} D_root: a window that starts "
                "earlier may hold the tail of the start-up rise.")
    if btable:
        parts += ["", "## Both boundary types on the same packings", "",
                  "Each stored run beside its twin: the same packing and scene with the other "
                  "lateral boundary (rigid walls over-predict the free-field pressure, side "
                  "walls held at the sample pressure under-predict it). The twins meet the "
                  "same grains, so they are compared record by record over the depths both "
                  "are steady (the blocking SEM of the difference series, "
                  "`analysis/bracket.py`); converged where both are steady and the difference "
                  f"with its 95 % interval lies within {float(a.get('bracket_tol', 0.1)):.0%}."
                  + own_rule(float(a.get("bracket_rule_min_start_root", sweep_start))),
                  "", btable.rstrip("\n")]
    wtable = width_markdown(ds)
    if wtable:
        parts += ["", "## Wider chambers: successive sizes", "",
                  "One scene (mode, ratio, boundary type, slab, refinement) at two or more "
                  "chamber widths, each width over its packings (`analysis/width.py`). A "
                  "width's sigma is the packing-to-packing spread (the pooled sample SD over "
                  "the widths with two or more packings, over sqrt(n)), not one run's SEM. "
                  "Converged where two successive widths, every packing steady and neither "
                  "width refused as an ensemble (its steady packings' mean curve trending: "
                  "`steady.ensemble_gate`, the sweep's gate), lie within "
                  f"{float(a.get('width_tol', 0.05)):.0%} of the wider one with the 95 % "
                  "interval included (the chamber study's successive-size rule)."
                  + "".join(own_rule(start, "The series " + ", ".join(names) + (
                      " are" if len(names) > 1 else " is"),
                      "they were" if len(names) > 1 else "it was")
                      for start, names in _series_by_start(ds).items()), "",
                  wtable.rstrip("\n")]
    etables = []
    from .analysis.chamber import ensemble_markdown
    from .plots.chamber import studies_from_sweep
    for cds in studies_from_sweep(ds):
        t = ensemble_markdown(cds)
        if t:
            etables += ["", f"D_root/D50 = {float(cds.attrs.get('ratio', math.nan)):g}:", "",
                        t.rstrip("\n")]
    if etables:
        parts += ["", "## The chamber study's seed ensembles", "",
                  "More packings of the width series' kind at each width (`ensemble` in "
                  "`chamber_study`; analysis/chamber.py `ensemble_test`): each width's mean "
                  "over its packings, its sigma the pooled packing spread over sqrt(n), and "
                  "the successive-size rule on those means."] + etables
    parts += ["", "## Figures", ""]
    names = dict(FIGURE_NAMES, speed_vs_error="speed_vs_error.png")
    missing = []
    for key, name in names.items():
        f = figures_dir / name
        if f.exists():
            rel = os.path.relpath(f, out_md.parent)
            parts += [f"![{FIGURE_CAPTIONS[key]}]({rel})", "", f"*{FIGURE_CAPTIONS[key]}*", ""]
        else:
            missing.append(name)
    if missing:
        parts += ["Not produced: " + ", ".join(f"`{m}`" for m in missing) + ".", ""]
    parts += ["## Timings per stage", ""]
    brows = bench_rows(bench_records, ds)
    parts.append(_table(("stage", "wall time [s]", "h:m:s", "max RSS [MB]", "CPU time [s]",
                         "mean load [%]", "particle-steps/s", "repeats"), brows)
                 if brows else "No Snakemake benchmark files given.")
    parts.append("")
    if speed_vs_error_path is not None and Path(speed_vs_error_path).exists():
        header, rows = speed_vs_error_rows(speed_vs_error_path)
        sve = store.read(speed_vs_error_path)
        parts += ["## Speed against error", "",
                  "One lever changed at a time from a reference run at the finest setting "
                  "(role `reference`); `default` is the default profile's own run, so its "
                  "error is what the reproduction's settings cost. Errors are of the steady "
                  "tip pressure, with the standard errors of both steady means propagated. "
                  "For refinement / active_zone the value is the chamber scale they run at "
                  "(x the profile's chamber): at 1 they are compared with the reference, at 2 "
                  "with the plain run of the same enlarged chamber at the profile's own "
                  "settings (column `compared with`).", "",
                  _table(header, rows), ""]
        parts += _default_levers(sve)
        if sve.attrs.get("refused"):
            parts += [f"Not admitted: {sve.attrs['refused']}.", ""]
    out_md.parent.mkdir(parents=True, exist_ok=True)
    tmp = out_md.with_name(f".{out_md.name}.tmp")
    tmp.write_text("\n".join(parts) + "\n")
    os.replace(tmp, out_md)
    return out_md
