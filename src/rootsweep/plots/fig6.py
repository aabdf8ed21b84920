"""Fig. 6: (a) mean penetration force and (b) mean pressure vs D_root/D50 on log axes.

(a) growth (and push where run) with SEM error bars, an entry run in a quarter chamber
ringed; per regime, the log-log regression line
of eq. (5) with its 95 % confidence band (from the fit stored in the sweep file).
(b) pressures, and pile theory q = a Nq_max(phi) (eq. 6) as horizontal lines at phi = 40 deg
(the paper's 17.75 MPa, and ours from the N*_q table) and at our triaxial friction angle.
"""

import numpy as np

from ..analysis import paper
from ..analysis.regression import LogLogFit
from ._common import COLOURS, MARKERS, new_figure, note, read, save

REGIMES = {"small": ("#7048e8", "-"), "large": ("#1c7ed6", "--")}


def _unsteady(ax, ds, var, scale):
    """Runs outside the table (failed the steady-state test, the steady member of a
    small-ratio ensemble too few of whose packings passed, or of an ensemble whose mean
    curve failed it), as open markers at their window mean (not in the fits or the
    headlines)."""
    if "run" not in ds.dims:
        return
    inside = ds["in_table"].values.astype(bool) if "in_table" in ds \
        else ds["steady"].values.astype(bool)
    bad = ~inside
    if not bad.any():
        return
    y = ds["run_" + var].values[bad] * scale
    x = ds["run_ratio"].values[bad]
    modes = ds["run_mode"].values[bad]
    for mode in ("growth", "push"):
        k = (modes == mode) & np.isfinite(y) & (y > 0)
        if k.any():
            ax.plot(x[k], y[k], MARKERS[mode], mfc="none", color=COLOURS[mode], ms=6,
                    label=f"{mode}, not steady (run or ensemble) or too few steady "
                    f"packings ({int(k.sum())} runs)")


def _points(ax, ds, var, scale):
    _unsteady(ax, ds, var, scale)
    drawn = False
    for mode in ("growth", "push"):
        if mode not in ds["mode"].values:
            continue
        y = ds[var].sel(mode=mode).values * scale
        e = ds[var.replace("mean_", "sem_")].sel(mode=mode).values * scale
        ok = np.isfinite(y) & (y > 0)
        if ok.any():
            ax.errorbar(ds["ratio"].values[ok], y[ok], yerr=np.nan_to_num(e[ok]),
                        fmt=MARKERS[mode], color=COLOURS[mode], capsize=2, ms=5, label=mode)
            drawn = True
            _quarter(ax, ds, mode, y, ok)
    return drawn


def _quarter(ax, ds, mode, y, ok):
    """Entries resting on quarter-chamber runs (sample.sector = quarter: a lever measured
    against the full chamber, not the full chamber itself), ringed and named."""
    if "sector_fraction" not in ds:
        return
    frac = ds["sector_fraction"].sel(mode=mode).values
    k = ok & np.isfinite(frac) & (frac < 1.0)
    if k.any():
        ax.plot(ds["ratio"].values[k], y[k], "s", mfc="none", color="0.3", ms=11, mew=1.0,
                label=f"{mode} in a quarter chamber (sample.sector)")


def fig6_force_pressure(sweep_path, out):
    """Mean force and pressure vs D_root/D50, regression bands, pile-theory lines."""
    ds = read(sweep_path)
    fig, (ax_f, ax_p) = new_figure(2)
    for ax, tag in ((ax_f, "a"), (ax_p, "b")):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(r"$D_{root}/D_{50}$")
        ax.set_title(f"({tag})", loc="left")
    ax_f.set_ylabel("mean penetration force [N]")
    ax_p.set_ylabel("mean penetration pressure [MPa]")

    if not _points(ax_f, ds, "mean_force", 1.0):
        note(ax_f, "no runs")
    for name, (colour, ls) in REGIMES.items():
        fit = LogLogFit.from_attrs(ds.attrs, f"fit_{name}_")
        if not np.isfinite(fit.slope):
            continue
        x = np.geomspace(fit.x_min, fit.x_max, 50)
        label = f"k = {fit.slope:.2f}" + (f" $\\pm$ {fit.slope_ci:.2f}"
                                           if np.isfinite(fit.slope_ci) else "")
        ax_f.plot(x, fit.predict(x), ls, color=colour, label=label)
        if np.isfinite(fit.slope_ci):
            lo, hi = fit.band(x)
            ax_f.fill_between(x, lo, hi, color=colour, alpha=0.2, lw=0)
    ax_f.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.27), ncol=1)

    drawn = _points(ax_p, ds, "mean_pressure", 1e-6)
    lines = [(paper.PILE_PRESSURE_40DEG, r"pile theory, 40$^\circ$ (paper)", "#e03131", "-"),
             (ds.attrs.get("pile_pressure_40deg", np.nan),
              r"pile theory, 40$^\circ$ (Meyerhof table)", "#e03131", ":")]
    phi = ds.attrs.get("friction_angle_deg", np.nan)
    where = ds.attrs.get("friction_angle_boundary", "")
    where = f" ({where} triaxial, peak)" if where and where != "none" else ""
    lines.append((ds.attrs.get("pile_pressure_measured_phi", np.nan),
                  f"pile theory, our $\\varphi$ = {phi:.1f}$^\\circ${where}", "#f08c00", "--"))
    phi_cs = ds.attrs.get("critical_state_angle_deg", np.nan)
    lines.append((ds.attrs.get("pile_pressure_critical_state_phi", np.nan),
                  f"pile theory, our critical-state $\\varphi$ = {phi_cs:.1f}$^\\circ$",
                  "#f08c00", ":"))
    for q, label, colour, ls in lines:
        if np.isfinite(q):
            ax_p.axhline(q * 1e-6, color=colour, ls=ls, lw=1.2, label=label)
    top = ds.attrs.get("pile_table_max_deg", 45.0)
    if np.isfinite(phi) and phi > top:
        ax_p.plot([], [], " ", label=f"(peak $\\varphi$ = {phi:.1f}$^\\circ$: beyond Meyerhof's "
                                     f"table, 20-{top:g}$^\\circ$)")
    if not drawn:
        note(ax_p, "no runs")
    ax_p.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.27), ncol=1)
    return save(fig, out)
