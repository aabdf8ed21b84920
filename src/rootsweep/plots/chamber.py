"""Figures of the chamber-width study: pressure and largest overlap against the width, and
every run's pressure against depth (to be looked at before any mean is trusted)."""

import json
import math

import numpy as np
import xarray as xr

from .. import store
from ._common import COLOURS, new_figure, note, save

WALL_STYLE = {"fixed": dict(marker="s", ls="-", label="rigid walls (BC3-like)"),
              "lateral_servo": dict(marker="o", ls="--",
                                    label="side walls at the pressure (BC1-like)"),
              "servo": dict(marker="D", ls=":", label="six walls at the pressure")}


def _series(ds, mode, walls):
    """The width series of one mode and boundary (seed 0, the study's refinement)."""
    rf, rref = ds.attrs.get("refine_from", math.nan), ds.attrs.get("rref", math.nan)
    series_comp = ds.attrs.get("compaction", "walls")
    comps = ds["comp"].values if "comp" in ds else ["walls"] * ds.sizes["run"]
    bottoms = ds["bottom"].values if "bottom" in ds else np.full(ds.sizes["run"], np.nan)
    keep = []
    for i in range(ds.sizes["run"]):
        if str(ds["mode"].values[i]) != mode or str(ds["walls"].values[i]) != walls \
                or int(ds["seed"].values[i]) != 0:
            continue
        w, r = float(ds["width"].values[i]), float(ds["rref"].values[i])
        refined = not math.isnan(rf) and w >= rf
        want = rref if refined else math.nan
        if ((math.isnan(want) and math.isnan(r)) or r == want) and str(comps[i]) == series_comp \
                and math.isnan(float(bottoms[i])):
            keep.append(i)
    keep.sort(key=lambda i: float(ds["width"].values[i]))
    return keep


def _plain_ticks(ax, widths):
    """Log axes labelled with plain numbers: the widths on x, 1-2-5 steps on y."""
    from matplotlib.ticker import NullFormatter, ScalarFormatter
    ax.set_xticks(widths)
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_formatter(NullFormatter())
    if ax.get_yscale() == "log":
        lo, hi = ax.get_ylim()
        ticks = [v * 10.0 ** k for k in range(-2, 4) for v in (1, 2, 5)]
        ax.set_yticks([t for t in ticks if lo <= t <= hi])
        ax.set_ylim(lo, hi)
        ax.yaxis.set_major_formatter(ScalarFormatter())
        ax.yaxis.set_minor_formatter(NullFormatter())


def from_sweep(sweep, k=0):
    """The k-th chamber-study table stored in a sweep file (<prefix>* on dim <prefix>run,
    attrs <prefix>*; analysis.summary.study_prefix) as the analysis file's Dataset, or None."""
    pre = "chamber_" if k == 0 else f"chamber{k}_"
    dims = {f"{pre}{d}": d for d in ("run", "ens", "enscheck")}  # the seed ensemble's too
    names = [v for v in sweep.data_vars if v.startswith(pre) and len(sweep[v].dims) == 1
             and sweep[v].dims[0] in dims]
    if not any(sweep[v].dims == (f"{pre}run",) for v in names):
        return None
    ds = xr.Dataset({v[len(pre):]: sweep[v].rename({sweep[v].dims[0]: dims[sweep[v].dims[0]]})
                     for v in names})
    ds.attrs = {a[len(pre):]: v for a, v in sweep.attrs.items() if a.startswith(pre)}
    return ds


def studies_from_sweep(sweep):
    """Every chamber study stored in a sweep file, in order."""
    out, k = [], 0
    while (cds := from_sweep(sweep, k)) is not None:
        out.append(cds)
        k += 1
    return out


def draw_series(ax, ds, mode, unit_label=True):
    """Pressure against the chamber width of one mode, every boundary type: filled where
    steady (steady mean, 2 SEM bars), hollow where not (the mean over the study's common
    depth window); the converged width marked."""
    unit = "D_{root}" if ds.attrs.get("unit", "root") == "root" else "D_{50}"
    walls = [b for b in WALL_STYLE if b in set(ds["walls"].values.tolist())]
    for b in walls:
        idx = _series(ds, mode, b)
        if not idx:
            continue
        w = ds["width"].values[idx].astype(float)
        st = ds["steady"].values[idx].astype(bool)
        pm = np.where(st, ds["steady_mean_pressure"].values[idx],
                      ds["window_mean_pressure"].values[idx]) / 1e6
        ps = np.where(st, ds["steady_sem_pressure"].values[idx],
                      ds["window_sem_pressure"].values[idx]) / 1e6
        sty = WALL_STYLE[b]
        ax.plot(w, pm, ls=sty["ls"], color=COLOURS[mode], lw=1)
        if st.any():
            ax.errorbar(w[st], pm[st], yerr=2 * ps[st], fmt=sty["marker"], color=COLOURS[mode],
                        ms=6, capsize=2, label=f"{sty['label']}, steady")
        if (~st).any():
            ax.plot(w[~st], pm[~st], sty["marker"], mfc="white", mec=COLOURS[mode], ms=6,
                    label=f"{sty['label']}, not steady (window mean)")
    for r in json.loads(ds.attrs.get("refused", "[]") or "[]"):
        if r.get("mode", mode) == mode and r["walls"] in WALL_STYLE:
            ax.axvline(float(r["width"]), color=COLOURS[mode], lw=0.6, ls=(0, (1, 3)))
            # along its line (two refused widths side by side do not overwrite each other)
            ax.text(float(r["width"]), 0.97, f"{r['walls']}: no result ",
                    transform=ax.get_xaxis_transform(), fontsize=7, color="0.3",
                    rotation=90, va="top", ha="right")
    cw = float(ds.attrs.get(f"converged_width_{mode}", math.nan))
    if math.isfinite(cw):
        ax.axvline(cw, color="0.3", lw=0.8, ls=":")
        # inside the axes: left of the line when it is the widest chamber
        last = cw >= max(float(x) for x in ds["width"].values)
        ax.text(cw, 0.97, f"converged: {cw:g} ${unit}$ " if last else f" converged: {cw:g} ${unit}$",
                transform=ax.get_xaxis_transform(), va="top", ha="right" if last else "left",
                fontsize=8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    _plain_ticks(ax, sorted(set(ds["width"].values.astype(float).tolist())))
    ax.set_xlabel(f"$D_{{chamber}}/{unit}$")
    ax.set_ylabel("tip pressure [MPa]")


def draw_bracket(ax, sweep, ratio, mode="growth"):
    """The stored profile's twin pairs at one ratio (analysis/bracket.py; sweep bracket_*):
    per boundary type the mean over the packings at the profile's chamber width (D_root),
    bars the packings' spread (2 SEM over packings, or 2 SEM of the one run); the width
    marked converged where every pair there is. Returns the number of pairs drawn."""
    if "bracket_mode" not in sweep:
        return 0
    sel = [i for i in range(sweep.sizes["bracket"])
           if str(sweep["bracket_mode"].values[i]) == mode
           and float(sweep["bracket_ratio"].values[i]) == float(ratio)]
    if not sel:
        return 0
    width = float(np.median(sweep["bracket_chamber_D_root"].values[sel]))
    for who, shift in (("run", 0.96), ("twin", 1.04)):
        key = "bracket_walls" if who == "run" else "bracket_twin_walls"
        for b in sorted({str(sweep[key].values[i]) for i in sel}):
            if b not in WALL_STYLE:
                continue
            mine = [i for i in sel if str(sweep[key].values[i]) == b]
            ok = [i for i in mine if bool(sweep[f"bracket_{who}_steady"].values[i])]
            short = WALL_STYLE[b]["label"].split(" (")[0].replace(" at the pressure", "")
            slab = "the profile's slab"
            if ok:
                p = sweep[f"bracket_{who}_pressure"].values[ok] / 1e6
                e = (2 * p.std(ddof=1) / math.sqrt(len(p)) if len(p) > 1
                     else 2 * float(sweep[f"bracket_{who}_sem"].values[ok[0]]) / 1e6)
                ax.errorbar([width * shift], [p.mean()], yerr=[e], fmt=WALL_STYLE[b]["marker"],
                            color="0.15", ms=7, capsize=3,
                            label=f"{short}, steady: {slab}, {len(p)} "
                                  f"packing{'s' if len(p) > 1 else ''}")
            rest = [i for i in mine if i not in ok]
            if rest:
                # not steady: the mean over the steady twin's window (analysis/bracket.py)
                p = sweep[f"bracket_window_{who}_pressure"].values[rest] / 1e6
                ax.plot([width * shift], [np.nanmean(p)], WALL_STYLE[b]["marker"], mfc="white",
                        mec="0.15", ms=7,
                        label=f"{short}, not steady: {slab} (twin's window), {len(rest)} "
                              f"packing{'s' if len(rest) > 1 else ''}")
    if all(bool(sweep["bracket_converged"].values[i]) for i in sel):
        ax.axvline(width, color="0.3", lw=0.8, ls=":")
        ax.text(width, 0.97, f"converged: {width:g} $D_{{root}}$ ",
                transform=ax.get_xaxis_transform(), va="top", ha="right", fontsize=8)
    return len(sel)


def draw_widths(ax, sweep, ratio, mode="growth"):
    """The stored width series at one ratio (analysis/width.py; sweep width_*): per width the
    mean over its steady packings, bars 2 sigma (the packing spread); the narrower width of
    a converged successive pair marked. Returns the number of widths drawn."""
    if "width_size_width_D_root" not in sweep:
        return 0
    n = sweep.sizes["width_size"]
    sel = [i for i in range(n) if str(sweep["width_size_mode"].values[i]) == mode
           and float(sweep["width_size_ratio"].values[i]) == float(ratio)]
    drawn = 0
    for n_series, g in enumerate(sorted({int(sweep["width_size_group"].values[i]) for i in sel})):
        mine = [i for i in sel if int(sweep["width_size_group"].values[i]) == g]
        walls = str(sweep["width_size_walls"].values[mine[0]])
        style = WALL_STYLE.get(walls, WALL_STYLE["lateral_servo"])
        far = float(sweep["width_size_far_field_D50"].values[mine[0]])
        series = str(sweep["width_size_series"].values[mine[0]])
        w = sweep["width_size_width_D_root"].values[mine].astype(float)
        p = sweep["width_size_pressure"].values[mine].astype(float) / 1e6
        e = 2 * sweep["width_size_sigma"].values[mine].astype(float) / 1e6
        k = sweep["width_size_steady_packings"].values[mine].astype(int)
        ok = np.isfinite(p)
        if not ok.any():
            continue
        short = style["label"].split(" (")[0].replace(" at the pressure", "")
        grey = ("0.45", "0.7", "0.25", "0.55")[n_series % 4]
        ax.errorbar(w[ok], p[ok], yerr=e[ok], fmt=style["marker"], ls="-", color=grey,
                    mfc="white", ms=6, capsize=3, lw=0.8,
                    label=f"{short}, steady: the profile's slab, far field {far:g} $D_{{50}}$, "
                          f"{series}, {'/'.join(str(x) for x in k[ok])} packings")
        # a width whose steady packings' mean curve trends (analysis.width.width_ensembles)
        refused = (sweep["width_size_refused"].values[mine].astype(bool)
                   if "width_size_refused" in sweep else np.zeros(len(mine), bool)) & ok
        if refused.any():
            ax.plot(w[refused], p[refused], "x", color="k", ms=9, mew=1.2,
                    label=f"{series}: refused as an ensemble (the packings' mean curve "
                          f"trends)")
        drawn += int(ok.sum())
        if "width_check_group" in sweep:
            for j in range(sweep.sizes["width_check"]):
                if int(sweep["width_check_group"].values[j]) == g and \
                        bool(sweep["width_check_converged"].values[j]):
                    wc = float(sweep["width_check_width"].values[j])
                    ax.axvline(wc, color="0.3", lw=0.8, ls="--")
                    ax.text(wc, 0.90, f"converged: {wc:g} $D_{{root}}$ (successive sizes) ",
                            transform=ax.get_xaxis_transform(), va="top", ha="right",
                            fontsize=8)
                    break
    if drawn and ax.get_xscale() == "log":
        # the study's widths and the series' on the axis
        lo, hi = ax.get_xlim()
        ticks = {round(float(t), 6) for t in ax.get_xticks() if lo <= t <= hi}
        _plain_ticks(ax, sorted(ticks | {round(float(x), 6) for x in
                                         sweep["width_size_width_D_root"].values[sel]}))
    return drawn


def fig_chamber(ds, out):
    """(a) growth and (b) push pressure against the chamber width, both boundary types:
    filled where steady (steady mean, 2 SEM bars), hollow where not (the mean over the
    study's common depth window); the converged width marked; (c) largest overlap."""
    unit = "D_{root}" if ds.attrs.get("unit", "root") == "root" else "D_{50}"
    fig, axes = new_figure(3, 1, width=4.3, height=3.6)
    modes = [m for m in ("growth", "push") if m in set(ds["mode"].values.tolist())]
    walls = [b for b in WALL_STYLE if b in set(ds["walls"].values.tolist())]
    for k, mode in enumerate(("growth", "push")):
        ax = axes[k]
        if mode not in modes:
            note(ax, f"no {mode} runs")
            continue
        draw_series(ax, ds, mode)
        ax.set_title(f"({'ab'[k]}) {mode}, $D_{{root}}/D_{{50}}$ = {ds.attrs['ratio']:g}",
                     fontsize=10)
    ax = axes[2]
    for mode in modes:
        for b in walls:
            idx = _series(ds, mode, b)
            if idx:
                ax.plot(ds["width"].values[idx], ds["max_overlap"].values[idx],
                        WALL_STYLE[b]["marker"] + WALL_STYLE[b]["ls"], color=COLOURS[mode],
                        lw=1, ms=5, label=f"{mode}, {b}")
    ax.axhline(0.3, color="0.5", lw=0.8, ls=":")
    ax.text(0.02, 0.3, " flag: 0.3 R", transform=ax.get_yaxis_transform(), va="bottom",
            fontsize=8)
    ax.set_xscale("log")
    _plain_ticks(ax, sorted(set(ds["width"].values.astype(float).tolist())))
    ax.set_xlabel(f"$D_{{chamber}}/{unit}$")
    ax.set_ylabel("largest overlap / smaller radius")
    ax.set_title("(c) largest overlap of the run", fontsize=10)
    handles, labels = [], []
    for a in axes:
        h, lab = a.get_legend_handles_labels()
        for hh, ll in zip(h, lab):
            if ll not in labels:
                handles.append(hh)
                labels.append(ll)
    fig.legend(handles, labels, loc="outside lower center", ncols=3, fontsize=8, frameon=False)
    return save(fig, out)


def fig_chamber_curves(ds, out):
    """Pressure against travel of every run of the width series: a column per width,
    a row per mode, both boundary types in each panel (the steady window shaded)."""
    widths = sorted(set(ds["width"].values.astype(float).tolist()))
    modes = [m for m in ("growth", "push") if m in set(ds["mode"].values.tolist())]
    fig, axes = new_figure(len(widths), len(modes), width=2.7, height=2.4)
    walls = [b for b in WALL_STYLE if b in set(ds["walls"].values.tolist())]
    unit = "D_root" if ds.attrs.get("unit", "root") == "root" else "D50"
    for j, mode in enumerate(modes):
        for i, w in enumerate(widths):
            ax = axes[j * len(widths) + i]
            for b in walls:
                for k in _series(ds, mode, b):
                    if float(ds["width"].values[k]) != w:
                        continue
                    with xr.open_dataset(str(ds["path"].values[k]), engine=store.ENGINE) as r:
                        depth = r["depth"].values / float(ds[unit].values[k])
                        p = r["pressure"].values / 1e6
                    steady = bool(ds["steady"].values[k])
                    ax.plot(depth, p, WALL_STYLE[b]["ls"], color=COLOURS[mode], lw=0.9,
                            label=f"{b} ({'steady' if steady else 'not steady'})")
                    lo = float(ds["window_start"].values[k]) / float(ds[unit].values[k])
                    hi = float(ds["window_end"].values[k]) / float(ds[unit].values[k])
                    ax.axvspan(lo, hi, color="0.93", zorder=0)
            ax.set_title(f"{mode}, {w:g} {unit}", fontsize=8)
            ax.set_xlabel(f"travel / {unit}", fontsize=8)
            if i == 0:
                ax.set_ylabel("pressure [MPa]", fontsize=8)
            ax.tick_params(labelsize=7)
            ax.legend(fontsize=6, frameon=False)
    return save(fig, out)


def _same(a, b):
    """Equal, NaN (unrefined) equal to NaN."""
    return (math.isnan(a) and math.isnan(b)) or a == b


def fig_chamber_depth(ds, out):
    """The vertical test: pressure against the soil left below the tip at the end of the
    travel, one panel per width with deeper slabs (series slab and deeper ones, seed 0,
    the study's refinement and compaction), both boundary types; filled markers steady
    means, open ones means over the equal-depth window. None when there is no vertical test."""
    if "below_end" not in ds or "vert_width" not in ds:
        fig, axes = new_figure(1, 1, width=3.4, height=2.8)
        note(axes[0], "no vertical test in this study")
        return save(fig, out)
    unit = "D_root" if ds.attrs.get("unit", "root") == "root" else "D50"
    widths = sorted(set(float(w) for w in ds["vert_width"].values))
    modes = [m for m in ("growth", "push") if m in set(ds["vert_mode"].values.tolist())]
    fig, axes = new_figure(len(widths), 1, width=3.4, height=2.8)
    for ax, w in zip(axes, widths):
        for mode in modes:
            for b in WALL_STYLE:
                series = [k for k in _series(ds, mode, b) if float(ds["width"].values[k]) == w]
                if not series:
                    continue
                deep = [k for k in range(ds.sizes["run"])
                        if float(ds["width"].values[k]) == w and str(ds["mode"].values[k]) == mode
                        and str(ds["walls"].values[k]) == b and int(ds["seed"].values[k]) == 0
                        and not math.isnan(float(ds["bottom"].values[k]))
                        and _same(float(ds["rref"].values[k]), float(ds["rref"].values[series[0]]))
                        and str(ds["comp"].values[k]) == str(ds["comp"].values[series[0]])]
                ks = sorted(series + deep, key=lambda k: float(ds["below_end"].values[k]))
                x = [float(ds["below_end"].values[k]) for k in ks]
                y = [float(ds["window_mean_pressure"].values[k]) / 1e6 for k in ks]
                st = WALL_STYLE[b]
                ax.plot(x, y, st["ls"], color=COLOURS[mode], lw=0.9,
                        label=f"{mode}, {st['label']}")
                for k, xi, yi in zip(ks, x, y):
                    steady = bool(ds["steady"].values[k])
                    ax.plot([xi], [yi], st["marker"], color=COLOURS[mode], ms=5,
                            mfc=COLOURS[mode] if steady else "white")
        ax.set_title(f"$D_{{chamber}}$ = {w:g} {unit}", fontsize=9)
        ax.set_xlabel(f"soil below the tip at the end of the travel [{unit}]", fontsize=8)
        ax.set_ylabel("pressure over the equal-depth window [MPa]", fontsize=8)
        ax.tick_params(labelsize=7)
    from matplotlib.lines import Line2D
    handles, labels = axes[0].get_legend_handles_labels()
    handles += [Line2D([], [], ls="", marker="o", color="0.3"),
                Line2D([], [], ls="", marker="o", color="0.3", mfc="white")]
    labels += ["steady run", "not steady"]
    fig.legend(handles, labels, loc="outside lower center", ncols=2, fontsize=7, frameon=False)
    return save(fig, out)
