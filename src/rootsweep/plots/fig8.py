"""Fig. 8: penetration pressure vs depth, growth (pink) against push (green), at
D_root/D50 = 0.1 (a) and 6.8 (b); each run's steady window and mean (from the analysis'
per-run table in the sweep file) are marked, and a run that failed the steady-state test
says so in the legend (its mean is drawn dotted: not a steady value). The shaded band is
the depth window of the equal-depth growth-vs-push saving (``summary.equal_depth_reduction``),
quoted in the panel. Below each panel, the saving bin by bin over each packing's pair
(``summary.saving_by_depth``): at 6.8 it grows with depth, with the pushed shaft's friction,
so a saving is a number only with its depths; the paper's value is drawn for reference."""

import numpy as np
import xarray as xr

from .. import store
from ..analysis import paper
from ..analysis.summary import saving_by_depth
from ._common import COLOURS, new_figure, note, read, save


def _runs_at(run_paths, ratio, rtol=1e-6):
    found = {}
    for p in run_paths:
        with xr.open_dataset(p, engine=store.ENGINE) as ds:
            r = float(ds.attrs.get("ratio", np.nan))
            if abs(r - ratio) <= rtol * ratio:
                found.setdefault(ds.attrs["mode"], []).append(
                    (str(p), ds[["depth", "pressure"]].load().assign_attrs(ds.attrs)))
    return found


def _verdicts(sweep_path):
    """(run file -> (steady, reason, window start depth, mean), the sweep Dataset) from the
    sweep file."""
    if sweep_path is None:
        return {}, None
    ds = read(sweep_path)
    if "run" not in ds.dims:
        return {}, ds
    return {str(f): (bool(ok), str(why), float(d0), float(m)) for f, ok, why, d0, m in zip(
        ds["run_file"].values, ds["steady"].values, ds["steady_reason"].values,
        ds["steady_start_depth_run"].values, ds["run_mean_pressure"].values)}, ds


def _ensemble_label(sweep, ratio, mode):
    """'ensemble mean X +/- Y MPa (k of n steady)' from the sweep table, or ''."""
    if sweep is None or "n_steady" not in sweep:
        return ""
    r = sweep["ratio"].values
    i = int(np.argmin(np.abs(r - ratio)))
    if abs(r[i] - ratio) > 1e-6 * ratio:
        return ""
    sub = sweep.isel(ratio=i).sel(mode=mode)
    m, e = float(sub["mean_pressure"]) * 1e-6, float(sub["sem_pressure"]) * 1e-6
    k, n = int(sub["n_steady"]), int(sub["n_runs"])
    if not np.isfinite(m):
        if k == 0:
            return f"; none of {n} steady"
        if "ensemble_steady" in sub and float(sub["ensemble_steady"]) == 0.0:
            return f"; {k} of {n} steady, refused as an ensemble"
        return f"; {k} of {n} steady: too few for an ensemble"
    return f"; ensemble {m:.3g} $\\pm$ {e:.2g} MPa ({k} of {n} steady)"


def _saving(ax, sweep, ratio, runs):
    """Shade the equal-depth window and quote the saving stored in the sweep file."""
    if sweep is None or not runs:
        return
    a = sweep.attrs
    red = float(a.get(f"reduction_percent_{ratio:g}", np.nan))
    if not np.isfinite(red):
        return
    d50 = float(next(iter(runs.values()))[0][1].attrs["D50"]) * 1e3
    s0 = float(a[f"reduction_start_D50_{ratio:g}"]) * d50
    s1 = float(a[f"reduction_end_D50_{ratio:g}"]) * d50
    se = float(a.get(f"reduction_percent_{ratio:g}_sem", np.nan))
    n = int(a.get(f"reduction_pairs_{ratio:g}", 0))
    ax.axvspan(s0, s1, color="0.85", zorder=0, lw=0)
    ax.text(0.02, 0.97, f"growth saves {red:.3g} $\\pm$ {se:.2g} % at equal depths\n"
            f"(shaded; {n} packing{'s' if n > 1 else ''})", transform=ax.transAxes,
            fontsize=7, va="top")


def _one_run_per_seed(mode_runs, ratio, mode):
    """{packing seed: run file} of one mode at one ratio; two runs on one packing (e.g. run
    files of two chambers passed without the sweep file that picks the sweep's own) would
    make the pairing depend on the files' order, so they are refused."""
    found = {}
    for path, ds in mode_runs:
        seed = int(ds.attrs.get("seed", 0))
        if seed in found:
            raise ValueError(f"fig8: two {mode} runs at D_root/D50 = {ratio:g} on packing seed "
                             f"{seed} ({found[seed]}, {path}); pass one run per mode and "
                             "packing, or the sweep file (sweep_path) that names the sweep's runs")
        found[seed] = path
    return found


def _saving_curves(ax, ratio, runs):
    """The saving against depth of each packing's growth / push pair (paired by the
    packing's seed), with its SEM per bin, and the paper's value as a dotted line."""
    ax.set_xlabel("depth [mm]")
    ax.set_ylabel("saving 1 - $p_g/p_p$ [%]")
    by_seed = {mode: _one_run_per_seed(runs.get(mode, []), ratio, mode)
               for mode in ("growth", "push")}
    pairs = [(seed, g, by_seed["push"][seed]) for seed, g in by_seed["growth"].items()
             if seed in by_seed["push"]]
    if not pairs:
        note(ax, "no growth / push pair on one packing")
        return
    for seed, g, p in sorted(pairs):
        c = saving_by_depth(g, p)
        if len(c["saving"]) == 0:
            continue
        mid = 0.5 * (c["start"] + c["end"]) * 1e3
        ax.errorbar(mid, 100 * c["saving"], yerr=100 * c["sem"], marker="o", ms=3, lw=0.8,
                    capsize=2, label=f"packing {seed}")
    ref = paper.REDUCTION_PERCENT.get(ratio)
    if ref is not None:
        ax.axhline(ref, color="0.4", ls=":", lw=1, label=f"paper {ref:g} %")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=3)


def fig8_growth_vs_push(run_paths, out, ratios=(0.1, 6.8), sweep_path=None):
    """Pressure traces of growth and push runs at each ratio (every seed of an ensemble);
    missing runs are left out."""
    verdicts, sweep = _verdicts(sweep_path)
    if verdicts:  # the sweep's own runs (not the sensitivity runs at the same ratio)
        run_paths = [p for p in run_paths if str(p) in verdicts]
    fig, axes = new_figure(len(ratios), nrows=2, width=5.4, height=4.0)
    below = axes[len(ratios):]
    for k_ax, (ax, ratio, tag) in enumerate(zip(axes, ratios, "abcdefgh")):
        ax.set_title(f"({tag}) $D_{{root}}/D_{{50}}$ = {ratio:g}", loc="left")
        ax.set_xlabel("depth [mm]")
        ax.set_ylabel("penetration pressure [MPa]")
        runs = _runs_at(run_paths, ratio)
        for mode in ("growth", "push"):
            for k, (path, ds) in enumerate(runs.get(mode, [])):
                d, pr = ds["depth"].values * 1e3, ds["pressure"].values * 1e-6
                many = len(runs[mode]) > 1
                ax.plot(d, pr, color=COLOURS[mode], lw=0.6 if many else 0.8,
                        alpha=0.6 if many else 1.0,
                        label=(f"{mode} ({len(runs[mode])} packings)" if many else mode)
                        if k == 0 else None)
                if path not in verdicts:
                    continue
                ok, why, d0, m = verdicts[path]
                if np.isfinite(d0) and np.isfinite(m):
                    m *= 1e-6
                    if many:
                        label = (f"{mode}: each packing's window mean"
                                 + _ensemble_label(sweep, ratio, mode)) if k == 0 else None
                    else:
                        label = (f"{mode} steady mean {m:.3g} MPa" if ok else
                                 f"{mode}: not steady ({why}), mean {m:.3g} MPa")
                    ax.hlines(m, d0 * 1e3, np.nanmax(d), color=COLOURS[mode],
                              ls="--" if ok else ":", lw=1.5, label=label)
        _saving(ax, sweep, ratio, runs)
        if not runs:
            note(ax, "no runs at this ratio")
        else:
            missing = [m for m in ("growth", "push") if m not in runs]
            if missing:
                ax.text(0.02, 0.02, f"no {missing[0]} run", transform=ax.transAxes,
                        fontsize=8, color="0.4")
            ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16))
        below[k_ax].set_title(f"({tag}') saving against depth, $D_{{root}}/D_{{50}}$ = "
                              f"{ratio:g}", loc="left")
        _saving_curves(below[k_ax], ratio, runs)
    return save(fig, out)
