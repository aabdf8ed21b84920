"""Fig. 8: penetration pressure vs depth, growth (pink) against push (green), at
D_root/D50 = 0.1 (a) and 6.8 (b); each run's steady window and mean (from the analysis'
per-run table in the sweep file) are marked, and a run that failed the steady-state test
says so in the legend (its mean is drawn dotted: not a steady value)."""

import numpy as np
import xarray as xr

from .. import store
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
    """run file -> (steady, reason, window start depth, mean) from the sweep file."""
    if sweep_path is None:
        return {}
    ds = read(sweep_path)
    if "run" not in ds.dims:
        return {}
    return {str(f): (bool(ok), str(why), float(d0), float(m)) for f, ok, why, d0, m in zip(
        ds["run_file"].values, ds["steady"].values, ds["steady_reason"].values,
        ds["steady_start_depth_run"].values, ds["run_mean_pressure"].values)}


def fig8_growth_vs_push(run_paths, out, ratios=(0.1, 6.8), sweep_path=None):
    """Pressure traces of growth and push runs at each ratio (every seed of an ensemble);
    missing runs are left out."""
    verdicts = _verdicts(sweep_path)
    fig, axes = new_figure(len(ratios))
    for ax, ratio, tag in zip(axes, ratios, "abcdefgh"):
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
                    ax.hlines(m, d0 * 1e3, np.nanmax(d), color=COLOURS[mode],
                              ls="--" if ok else ":", lw=1.5,
                              label=(f"{mode} steady mean {m:.3g} MPa" if ok else
                                     f"{mode}: not steady ({why}), mean {m:.3g} MPa")
                              if not many or k == 0 else None)
        if not runs:
            note(ax, "no runs at this ratio")
        else:
            missing = [m for m in ("growth", "push") if m not in runs]
            if missing:
                ax.text(0.02, 0.02, f"no {missing[0]} run", transform=ax.transAxes,
                        fontsize=8, color="0.4")
            ax.legend(fontsize=7)
    return save(fig, out)
