"""Fig. 5: sensitivity of the steady mean force at D_root/D50 = 6.8 to (a) the chamber size
D_chamber/D_root and (b) the tip velocity (the paper picks 20 and 1 m/s)."""

import numpy as np

from ._common import COLOURS, new_figure, note, read, save

PANELS = (
    ("sens_chamber_", "sensitivity_chamber_ratio", r"$D_{chamber}/D_{root}$", 20.0, 1.0),
    ("sens_velocity_", "sensitivity_velocity", r"velocity [m s$^{-1}$]", 1.0, 1.0),
)


def fig5_sensitivity(sweep_path, out):
    """Mean force +/- SEM vs D_chamber/D_root and vs velocity, from the sweep file."""
    ds = read(sweep_path)
    fig, axes = new_figure(2)
    for ax, (prefix, dim, label, chosen, _), tag in zip(axes, PANELS, "ab"):
        ax.set_xlabel(label)
        ax.set_ylabel("mean force [N]")
        ax.set_title(f"({tag})", loc="left")
        name = prefix + "mean_force"
        if name not in ds or ds.sizes.get(dim, 0) == 0 \
                or not np.isfinite(ds[name].values).any():
            note(ax, "no sensitivity runs")
            continue
        x = ds[dim].values
        ratio = ds.attrs.get(prefix + "ratio", np.nan)
        y, e = ds[name].values, ds[prefix + "sem_force"].values
        ok = ds[prefix + "steady"].values.astype(bool) if prefix + "steady" in ds \
            else np.ones(len(x), bool)
        ax.plot(x, y, "-", color=COLOURS["growth"], lw=0.8)
        if ok.any():
            ax.errorbar(x[ok], y[ok], yerr=e[ok], fmt="o", color=COLOURS["growth"], capsize=3,
                        label=f"{ds.attrs.get(prefix + 'mode', '')}, "
                              f"$D_{{root}}/D_{{50}}$ = {ratio:g}, steady")
        if (~ok).any():
            ax.plot(x[~ok], y[~ok], "o", mfc="none", color=COLOURS["growth"],
                    label="not steady (mean of a window that failed the test)")
        ax.axvline(chosen, color="0.5", ls=":", lw=1, label=f"paper's choice: {chosen:g}")
        if dim == "sensitivity_velocity" and np.nanmax(x) / np.nanmin(x) > 20:
            ax.set_xscale("log")
        ax.legend(fontsize=8)
    return save(fig, out)
