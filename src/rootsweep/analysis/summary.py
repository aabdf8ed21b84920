"""Headline numbers of Section III, and ``analyse``: everything into ``analysis/sweep.h5``.

- Growth vs push (Fig. 8): reduction = 1 - p_growth / p_push at D_root/D50 = 0.1 and 6.8
  (paper: 70.4 % and 7.7 %), taken at equal depths (``equal_depth_reduction``): on each
  packing, both modes' mean pressure over the growth run's steady window (cut where either
  run ends), then the ensemble over packings. A pushed intruder's shaft force grows with its
  embedded length (at small ratios it is most of the push force and never levels off), so
  the saving depends on the depth it is taken at; the window's depths are stored with it.
  Per packing, se = (p_g/p_p) sqrt((se_g/p_g)^2 + (se_p/p_p)^2) from the two blocking SEMs;
  over packings the spread and those SEMs combine as in ``sweep.ensemble``.
- <F_tip>/<F_particles> (Fig. 7) at 0.03 and 6.8: the run's mean grain-tip normal force over
  the mean grain-grain normal force of the compacted packing.
- Regression of log F on log(D_root/D50) per regime (eq. 5), growth runs.
- Pile theory q = a Nq_max(phi) (eq. 6) at 40 deg and at our triaxial friction angle.

All of it is stored, as variables and attributes, in the sweep file (never only in a figure).
"""

import dataclasses
import json
import math
import time

import numpy as np
import xarray as xr

from .. import store
from . import contact_forces as cf
from . import paper, pile_theory, regression
from .bracket import bracket_dataset
from .width import rule_for, width_dataset
from .steady_state import SteadyRule, blocking_sem
from .runs import series, window_mean
from .sweep import collect, collect_sensitivity, ensemble, read_run_attrs, unique_paths


def pressure_reduction(p_growth, sem_growth, p_push, sem_push):
    """(1 - p_growth/p_push, its standard error); works on arrays, NaN propagates."""
    g, sg = np.asarray(p_growth, dtype=float), np.asarray(sem_growth, dtype=float)
    p, sp = np.asarray(p_push, dtype=float), np.asarray(sem_push, dtype=float)
    q = g / p
    se = np.abs(q) * np.sqrt((sg / g) ** 2 + (sp / p) ** 2)
    return 1.0 - q, se


def _runs_at(sweep, ratio, mode, rtol):
    """{seed: index along dim run} of the sweep's runs at (ratio, mode)."""
    r = np.asarray(sweep["run_ratio"].values, dtype=float)
    out = {}
    for k in np.flatnonzero(np.abs(r - ratio) <= rtol * ratio):
        if str(sweep["run_mode"].values[k]) == mode:
            out[int(sweep["run_seed"].values[k])] = int(k)
    return out


def pair_window(growth_steady, growth_start, growth_travel, push_travel, d_root, d50, rule):
    """The depth window [a, b] over which a growth / push pair on one packing is compared:
    the growth run's steady window cut where either run ends. Returns (a, b, reason), with
    reason "" when the pair is usable, else why it is skipped (growth run not steady, or
    the common window shorter than the rule's minimum)."""
    a, b = float(growth_start), min(float(growth_travel), float(push_travel))
    if not growth_steady:
        return a, b, "growth run not steady"
    if b - a < rule.min_travel(d_root, d50) * (1.0 - 1e-9):
        return a, b, "common window shorter than the steady rule's minimum"
    return a, b, ""


def saving_by_depth(growth_file, push_file, bins=10):
    """The growth-vs-push saving 1 - p_g / p_p of one pair on one packing, bin by bin: the
    two runs' common travel [0, shorter run's end] cut into `bins` equal depth bins, each
    bin's mean pressures and SEMs (as ``runs.window_mean``, each file read once) giving the
    saving and its SEM (``pressure_reduction``). Where the push pressure carries a shaft friction that grows
    with the embedded length (6.8), the saving grows with depth, and this is its curve.
    Returns a dict of arrays: start, end [m], growth, push [Pa], saving, sem (fractions);
    empty arrays when the runs share no travel."""
    (dg, yg), (dp, yp) = series(growth_file), series(push_file)
    out = {k: np.array([]) for k in ("start", "end", "growth", "push", "saving", "sem")}
    top = min(dg.max(initial=0.0), dp.max(initial=0.0))
    if not top > 0.0:
        return out
    edges = np.linspace(0.0, top, int(bins) + 1)

    def mean(d, y, a, b):  # as runs.window_mean: the records with depth in [a, b]
        sel = (d >= a) & (d <= b)
        return (float(y[sel].mean()), blocking_sem(y[sel])) if sel.any() else (math.nan,) * 2

    rows = []
    for a, b in zip(edges[:-1], edges[1:]):
        (mg, sg), (mp, sp) = mean(dg, yg, a, b), mean(dp, yp, a, b)
        with np.errstate(divide="ignore", invalid="ignore"):  # a bin at zero pressure: NaN SEM
            red, se = pressure_reduction(mg, sg, mp, sp)
        rows.append((a, b, mg, mp, float(red), float(se)))
    return dict(zip(("start", "end", "growth", "push", "saving", "sem"),
                    (np.array(c, dtype=float) for c in zip(*rows))))


def equal_depth_reduction(sweep, ratio, rule, rtol=1e-6):
    """Growth-vs-push saving at equal depths at one D_root/D50, over packings (seeds).

    For each packing with a steady growth run and a push run: the window is the growth
    run's steady window [start, travel], cut at the push run's travel; it must span the
    rule's minimum window (else the packing is skipped, with the reason). Both runs' mean
    pressure over it (``runs.window_mean``) give 1 - p_g / p_p and its SEM; the packings
    combine by ``sweep.ensemble``. Returns a dict: reduction, sem, spread, pairs, the mean
    window [start_D50, end_D50] and [start_D_root, end_D_root], growth_pressure and
    push_pressure (ensemble means over the windows), per_seed {seed: reduction} and
    skipped {seed: reason}."""
    nan = math.nan
    out = dict(reduction=nan, sem=nan, spread=nan, pairs=0, start_D50=nan, end_D50=nan,
               start_D_root=nan, end_D_root=nan, growth_pressure=nan, push_pressure=nan,
               per_seed={}, skipped={})
    if "run" not in sweep.dims:
        return out
    growth, push = _runs_at(sweep, ratio, "growth", rtol), _runs_at(sweep, ratio, "push", rtol)
    reds, ses, pg, pp, win = [], [], [], [], []
    for seed in sorted(set(growth) | set(push)):
        if seed not in growth or seed not in push:
            out["skipped"][seed] = "no " + ("growth" if seed not in growth else "push") + " run"
            continue
        g, p = growth[seed], push[seed]
        d_root, d50 = float(sweep["run_D_root"].values[g]), float(sweep["run_D50"].values[g])
        a, b, why = pair_window(bool(sweep["steady"].values[g]),
                                float(sweep["steady_start_depth_run"].values[g]),
                                float(sweep["run_travel"].values[g]),
                                float(sweep["run_travel"].values[p]), d_root, d50, rule)
        if why:
            out["skipped"][seed] = why
            continue
        mg, sg, _ = window_mean(str(sweep["run_file"].values[g]), a, b)
        mp, sp, _ = window_mean(str(sweep["run_file"].values[p]), a, b)
        red, se = pressure_reduction(mg, sg, mp, sp)
        reds.append(float(red))
        ses.append(float(se))
        pg.append(mg)
        pp.append(mp)
        win.append((a / d50, b / d50, a / d_root, b / d_root))
        out["per_seed"][seed] = float(red)
    if reds:
        m, se, spread = ensemble(reds, ses)
        w = np.mean(np.array(win), axis=0)
        out.update(reduction=m, sem=se, spread=spread, pairs=len(reds),
                   start_D50=float(w[0]), end_D50=float(w[1]), start_D_root=float(w[2]),
                   end_D_root=float(w[3]), growth_pressure=float(np.mean(pg)),
                   push_pressure=float(np.mean(pp)))
    return out


def ratio_index(sweep, ratio, rtol=1e-6):
    """Index of D_root/D50 = ratio on the sweep's ratio axis, or None."""
    r = np.asarray(sweep["ratio"].values, dtype=float)
    if len(r) == 0:
        return None
    i = int(np.argmin(np.abs(r - ratio)))
    return i if abs(r[i] - ratio) <= rtol * ratio else None


def reduction_at(sweep, ratio, rtol=1e-6):
    """(percent, sem percent) of the growth-vs-push pressure reduction at a ratio (NaN if
    either run is missing)."""
    i = ratio_index(sweep, ratio, rtol)
    if i is None:
        return math.nan, math.nan
    red = sweep["pressure_reduction"].values[i]
    sem = sweep["pressure_reduction_sem"].values[i]
    return 100.0 * float(red), 100.0 * float(sem)


def attr_key(prefix, ratio):
    """The attribute name for a ratio, e.g. ``reduction_percent_0.1`` (the store contract)."""
    return f"{prefix}_{ratio:g}"


def _sensitivity(paths, by, prefix, dim, rule):
    ds = collect_sensitivity(paths, by=by, rule=rule)
    old = next(iter(ds.dims))
    ds = ds.rename({old: dim, **{v: f"{prefix}{v}" for v in ds.data_vars}})
    attrs = {f"{prefix}{k}": v for k, v in ds.attrs.items()}
    ds.attrs = {}
    return ds, attrs


def triaxial_attrs(path, prefix):
    """The angles of one triaxial file as attrs (NaN without one): <prefix>friction_angle_deg
    (peak), critical_state_angle_deg, dilatancy_angle_deg, and its boundary, grains and
    porosity (friction_angle_boundary, ...)."""
    keys = ("friction_angle_deg", "critical_state_angle_deg", "critical_state_sem_deg",
            "dilatancy_angle_deg")
    out = {f"{prefix}{k}": math.nan for k in keys}
    out.update({f"{prefix}friction_angle_boundary": "none", f"{prefix}friction_angle_grains": 0,
                f"{prefix}friction_angle_porosity": math.nan})
    if path is None:
        return out
    with xr.open_dataset(path, engine=store.ENGINE) as tri:
        for k in keys:
            out[f"{prefix}{k}"] = float(tri.attrs.get(k, math.nan))
        out[f"{prefix}friction_angle_boundary"] = str(tri.attrs.get("boundary", "rigid walls"))
        out[f"{prefix}friction_angle_grains"] = int(tri.attrs.get("particles", 0))
        out[f"{prefix}friction_angle_porosity"] = float(tri.attrs.get("porosity", math.nan))
    return out


def study_prefix(k):
    """The variable prefix of the k-th chamber study in a sweep file: chamber_ (the first),
    chamber1_, chamber2_, ... (each on its own dim <prefix>run)."""
    return "chamber_" if k == 0 else f"chamber{k}_"


def attach_chamber_study(ds, attrs, path, k=0):
    """ds with the k-th chamber study's per-run table (the analysis file at `path`) as
    <prefix>* on dim <prefix>run (its seed ensemble on <prefix>ens, <prefix>enscheck), its
    verdict and settings into attrs as <prefix>* (study_prefix(k); Fig. 5a and the panels
    after it)."""
    pre = study_prefix(k)
    cds = store.read(path)
    # the per-run table and the seed ensemble's (dims ens, enscheck: analysis.chamber)
    keep = {f"{pre}{v}": cds[v].rename({cds[v].dims[0]: f"{pre}{cds[v].dims[0]}"})
            for v in cds.data_vars if cds[v].dims in (("run",), ("ens",), ("enscheck",))}
    ds = xr.merge([ds, xr.Dataset(keep)], combine_attrs="override")
    for key, val in cds.attrs.items():
        if key.startswith("converged_width_") or key in ("ratio", "unit", "tip_depth",
                                                            "refine_from", "rref",
                                                            "compaction"):
            attrs[f"{pre}{key}"] = val
    attrs[f"{pre}source"] = str(path)
    return ds


def _is_study_key(name):
    return name.startswith("chamber_") or (name.startswith("chamber")
                                           and name[len("chamber"):].split("_")[0].isdigit())


def replace_chamber_study(sweep_path, chamber_paths, out):
    """A stored sweep file with its chamber studies replaced by the analysis files at
    chamber_paths (one path or a list, in panel order), written to out (Fig. 5 then
    regenerates from stored results only: plots.fig5_sensitivity(out, ...))."""
    if isinstance(chamber_paths, (str, bytes)) or hasattr(chamber_paths, "__fspath__"):
        chamber_paths = [chamber_paths]
    ds = store.read(sweep_path)
    ds = ds.drop_vars([v for v in ds.data_vars if _is_study_key(str(v))])
    ds = ds.drop_dims([d for d in ds.dims if _is_study_key(str(d))])
    attrs = {k: v for k, v in ds.attrs.items() if not _is_study_key(k)}
    for k, path in enumerate(chamber_paths):
        ds = attach_chamber_study(ds, attrs, path, k)
    ds.attrs = attrs
    store.write(ds, out)
    return out


def analyse(run_paths, packing_path=None, triaxial_path=None, out_path=None,
            sensitivity_chamber=(), sensitivity_velocity=(), boundary=1.0,
            reduction_ratios=(0.1, 6.8), force_ratios=(0.03, 6.8), bins=40, a=pile_theory.A,
            steady=None, triaxial_walls_path=None, chamber_study=(), bracket=(), widths=(),
            bracket_twins=(), stored_steady=None):
    """Collect the sweep and compute every headline number; write ``out_path`` if given.

    run_paths: the sweep's run files (growth and push). packing_path: the compacted packing
    whose inter-particle forces give <F_particles> and Fig. 7 (None: NaN). triaxial_path:
    the triaxial file whose peak ``friction_angle_deg`` the pile-theory line uses (the
    periodic cell's, issue 13; None: NaN); triaxial_walls_path: the rigid-wall box's test,
    reported beside it (attrs walls_*). sensitivity_chamber /
    sensitivity_velocity: run files of Fig. 5a / 5b. boundary: D_root/D50 separating the two
    regression regimes. steady: the steady-state thresholds (a mapping for SteadyRule; None:
    its defaults); only runs that pass enter the table, the fits and the headlines.
    chamber_study: analysis files of the chamber study (analysis/chamber.py; e.g. the
    committed docs/reproduction/chamber/ ones), copied in as chamber_* on dim chamber_run
    (Fig. 5a draws the first, later ones under chamber<k>_; attrs <prefix>converged_width_<mode>).
    bracket: run files of the other boundary type on the same packings as run files in
    run_paths (analysis/bracket.py), compared pair by pair as bracket_* on dim bracket.
    bracket_twins: further runs a bracket file may pair with where no run of run_paths is its
    scene (the side-wall runs of an earlier stop rule kept beside their rigid twins); the
    profile's own runs come first.
    widths: run files of one scene at two or more chamber widths (analysis/width.py), the
    successive-size verdict as width_run_*, width_size_*, width_check_*.
    stored_steady: {folder: overrides of ``steady``}: the bracket and width runs of a folder
    judged by the rule they were made under (e.g. min_start_root 0 for series stopped before
    the late window start), recorded as bracket_rule_min_start_root / width_run_rule_*.
    Returns the Dataset (its names: docs/architecture.md, "The result store").
    """
    t0 = time.perf_counter()
    rule = SteadyRule.from_config(steady)
    ds = collect(run_paths, rule)
    g = ds.sel(mode="growth")
    p = ds.sel(mode="push")

    red = np.full(ds.sizes["ratio"], np.nan)
    red_se = np.full(ds.sizes["ratio"], np.nan)
    equal = {}
    for r in reduction_ratios:
        equal[r] = equal_depth_reduction(ds, r, rule)
        i = ratio_index(ds, r)
        if i is not None:
            red[i], red_se[i] = equal[r]["reduction"], equal[r]["sem"]
    ds["pressure_reduction"] = ("ratio", red, {
        "units": "1", "long_name": "1 - p_growth / p_push at equal depths, mean over packings "
                                   "(Fig. 8; equal_depth_reduction)"})
    ds["pressure_reduction_sem"] = ("ratio", red_se, {
        "units": "1", "long_name": "standard error of pressure_reduction (seeds and runs)"})

    attrs = {"regime_boundary": float(boundary), "regression_mode": "growth"}
    fits = regression.fit_regimes(ds["ratio"].values, g["mean_force"].values, boundary)
    for name, fit in fits.items():
        attrs.update(fit.to_attrs(f"fit_{name}_"))
        attrs[f"slope_{name}"] = fit.slope
        attrs[f"slope_{name}_ci95"] = fit.slope_ci
    fit_force = np.full(ds.sizes["ratio"], np.nan)
    small, large = regression.split_regimes(ds["ratio"].values, boundary)
    fit_force[small] = fits["small"].predict(ds["ratio"].values[small])
    fit_force[large] = fits["large"].predict(ds["ratio"].values[large])
    ds["fit_force"] = ("ratio", fit_force, {"units": "N", "long_name":
                                           "regression line of mean_force, per regime"})

    attrs.update(triaxial_attrs(triaxial_path, ""))
    attrs.update(triaxial_attrs(triaxial_walls_path, "walls_"))
    phi = attrs["friction_angle_deg"]
    attrs.update(
        pile_a=float(a),
        pile_source="Meyerhof (1976) maximum N*_q, Das table, log interpolation",
        pile_Nq_max_40deg=pile_theory.nq_max(40.0),
        pile_pressure_40deg=pile_theory.pile_pressure(40.0, a),
        pile_Nq_max_measured_phi=pile_theory.nq_max(phi),
        pile_pressure_measured_phi=pile_theory.pile_pressure(phi, a),
        # the same line at the critical-state angle (large strains), for comparison only
        pile_pressure_critical_state_phi=pile_theory.pile_pressure(
            attrs["critical_state_angle_deg"], a),
        # the table's range: beyond it the line is NaN (no extrapolation), above q(45 deg)
        pile_table_max_deg=float(max(pile_theory.MEYERHOF_NQ_MAX)),
        pile_pressure_table_max=pile_theory.pile_pressure(max(pile_theory.MEYERHOF_NQ_MAX), a),
        # the paper's implied factor beside it (pile_theory: comparison only)
        pile_implied_pressure_40deg=a * pile_theory.nq_paper_implied(40.0),
        pile_implied_pressure_measured_phi=a * pile_theory.nq_paper_implied(phi)
        if np.isfinite(phi) else math.nan,
        pile_implied_pressure_critical_state_phi=a * pile_theory.nq_paper_implied(
            attrs["critical_state_angle_deg"]) if np.isfinite(attrs["critical_state_angle_deg"])
        else math.nan)
    ok = np.isfinite(g["mean_pressure"].values)
    if ok.any():
        k = int(np.flatnonzero(ok)[-1])
        attrs.update(largest_ratio=float(ds["ratio"].values[k]),
                     largest_ratio_mean_pressure=float(g["mean_pressure"].values[k]),
                     largest_ratio_sem_pressure=float(g["sem_pressure"].values[k]),
                     largest_ratio_sector_fraction=float(g["sector_fraction"].values[k]))
    else:
        attrs.update(largest_ratio=math.nan, largest_ratio_mean_pressure=math.nan,
                     largest_ratio_sem_pressure=math.nan, largest_ratio_sector_fraction=math.nan)

    for r in reduction_ratios:
        pc, se = reduction_at(ds, r)
        attrs[attr_key("reduction_percent", r)] = pc
        attrs[attr_key("reduction_percent", r) + "_sem"] = se
        e = equal[r]
        attrs[attr_key("reduction_percent", r) + "_spread"] = 100.0 * e["spread"]
        attrs[attr_key("reduction_pairs", r)] = int(e["pairs"])
        for k in ("start_D50", "end_D50", "start_D_root", "end_D_root", "growth_pressure",
                  "push_pressure"):
            attrs[attr_key("reduction_" + k, r)] = e[k]
        attrs[attr_key("reduction_per_seed", r)] = json.dumps(
            {str(k): v for k, v in e["per_seed"].items()})
        attrs[attr_key("reduction_skipped", r)] = json.dumps(
            {str(k): v for k, v in e["skipped"].items()})
        push = _runs_at(ds, r, "push", 1e-6)
        grad = [float(ds["shaft_force_gradient"].values[k]) for k in push.values()]
        grad_se = [float(ds["shaft_force_gradient_se"].values[k]) for k in push.values()]
        gm, gse, _ = ensemble(grad, grad_se)
        attrs[attr_key("shaft_force_gradient", r)] = gm
        attrs[attr_key("shaft_force_gradient", r) + "_sem"] = gse
        attrs[attr_key("shaft_force_gradient", r) + "_runs"] = len(grad)
        # pile design's unit skin friction of the ensemble (the gradient over pi D_root)
        d_root = [float(ds["run_D_root"].values[k]) for k in push.values()]
        attrs[attr_key("unit_skin_friction", r)] = gm / (math.pi * d_root[0]) if d_root \
            else math.nan
    steady_flags = ds["steady"].values
    attrs.update(runs_total=int(len(steady_flags)), runs_steady=int(steady_flags.sum()),
                 unsteady_runs=json.dumps({str(f): str(why) for f, why, ok in zip(
                     ds["run_file"].values, ds["steady_reason"].values, steady_flags)
                     if not ok}))

    forces = cf.packing_normal_forces(packing_path) if packing_path is not None \
        else np.array([])
    fmean = float(forces.mean()) if len(forces) else math.nan
    attrs.update(mean_particle_force=fmean,
                 particle_force_min=float(forces.min()) if len(forces) else math.nan,
                 particle_force_max=float(forces.max()) if len(forces) else math.nan,
                 particle_contacts=int(len(forces)))
    ds["tip_to_particle_force"] = ds["mean_tip_contact_force"] / fmean
    ds["tip_to_particle_force"].attrs = {"units": "1", "long_name":
                                         "<F_tip> / <F_particles> (Fig. 7)"}
    for r in force_ratios:
        i = ratio_index(ds, r)
        t = ds["mean_tip_contact_force"].sel(mode="growth").values[i] if i is not None \
            else math.nan
        res = cf.tip_to_particle(t, forces)
        key = attr_key("tip_to_particle_force", r)
        attrs[key] = res["ratio"]
        attrs[key + "_percentile"] = res["percentile"]
        attrs[key + "_within_range"] = int(res["within_range"])

    if len(forces) > 1:
        h = cf.normalised_histogram(forces, bins)
        ds = ds.assign_coords(force_bin=("force_bin", h["centres"], {
            "units": "1", "long_name": "F / <F_particles>, geometric bin centre"}))
        ds["force_bin_lower"] = ("force_bin", h["edges"][:-1], {"units": "1"})
        ds["force_bin_upper"] = ("force_bin", h["edges"][1:], {"units": "1"})
        ds["contact_force_count"] = ("force_bin", h["counts"], {"units": "1"})
        ds["contact_force_pdf"] = ("force_bin", h["density"], {
            "units": "1", "long_name": "PDF of F / <F_particles> (Fig. 7)"})

    for paths, by, prefix, dim in ((sensitivity_chamber, "D_chamber", "sens_chamber_",
                                    "sensitivity_chamber_ratio"),
                                   (sensitivity_velocity, "velocity", "sens_velocity_",
                                    "sensitivity_velocity")):
        if paths:
            sds, sattrs = _sensitivity(list(paths), by, prefix, dim, rule)
            ds = xr.merge([ds, sds], combine_attrs="override")
            attrs.update(sattrs)

    for k, path in enumerate(chamber_study):
        ds = attach_chamber_study(ds, attrs, path, k)
    rules = {folder: SteadyRule.from_config(dict(steady or {}, **dict(over or {})))
             for folder, over in (stored_steady or {}).items()}
    if bracket:
        brule = rule_for(list(bracket)[0], rule, rules)
        bds = bracket_dataset(list(bracket), list(run_paths) + list(bracket_twins), brule)
        attrs.update(bds.attrs)
        attrs["bracket_rule_min_start_root"] = float(brule.min_start_root)
        ds = xr.merge([ds, bds], combine_attrs="override")
    if widths:
        wds = width_dataset(list(widths), rule, rules=rules)
        attrs.update(wds.attrs)
        ds = xr.merge([ds, wds], combine_attrs="override")

    config = dict(boundary=boundary, reduction_ratios=list(reduction_ratios),
                  steady=dataclasses.asdict(rule),
                  stored_steady={str(k): dict(v or {}) for k, v in (stored_steady or {}).items()},
                  force_ratios=list(force_ratios), bins=bins, a=a,
                  inputs=dict(runs=[str(x) for x in run_paths],
                              packing=str(packing_path), triaxial=str(triaxial_path),
                              triaxial_walls=str(triaxial_walls_path),
                              sensitivity_chamber=[str(x) for x in sensitivity_chamber],
                              sensitivity_velocity=[str(x) for x in sensitivity_velocity],
                              chamber_study=[str(x) for x in chamber_study],
                              bracket=[str(x) for x in bracket],
                              bracket_twins=[str(x) for x in bracket_twins],
                              widths=[str(x) for x in widths]))
    run_files = ds.attrs.get("run_files", "{}")
    rates = {}  # every run file -> [particle-steps/s, wall seconds, particles] (report)
    for path in unique_paths(list(run_paths) + list(sensitivity_chamber)
                             + list(sensitivity_velocity)):
        ra = read_run_attrs(path, rule)
        rates[str(path)] = [float(ra.get(k, math.nan)) for k in
                            ("particle_steps_per_s", "wall_seconds", "particles")]
    ds.attrs = store.provenance(config, wall_seconds=time.perf_counter() - t0)
    ds.attrs.update(attrs, run_files=run_files, run_rates=json.dumps(rates),
                    paper=json.dumps({"slope_small": paper.SLOPE_SMALL,
                                      "slope_small_ci95": paper.SLOPE_SMALL_CI95,
                                      "slope_large": paper.SLOPE_LARGE,
                                      "pile_pressure_40deg": paper.PILE_PRESSURE_40DEG,
                                      "friction_angle_deg": paper.FRICTION_ANGLE_DEG,
                                      "reduction_percent": {f"{k:g}": v for k, v in
                                                            paper.REDUCTION_PERCENT.items()}}))
    if out_path is not None:
        store.write(ds, out_path)
    return ds
