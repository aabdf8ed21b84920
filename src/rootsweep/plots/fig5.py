"""Fig. 5: sensitivity of the steady mean force at D_root/D50 = 6.8 to (a) the chamber size
D_chamber/D_root and (b) the tip velocity (the paper picks 20 and 1 m/s); with more chamber
studies stored (e.g. D_root/D50 = 0.1 in D50, the paper's 136 D50), one panel each after (b)."""

import numpy as np

from ._common import COLOURS, new_figure, note, read, save

PANELS = (
    ("sens_chamber_", "sensitivity_chamber_ratio", r"$D_{chamber}/D_{root}$", 20.0, 1.0),
    ("sens_velocity_", "sensitivity_velocity", r"velocity [m s$^{-1}$]", 1.0, 1.0),
)


def _chamber_panel(ax, ds, cds, tag="a", own=True):
    """A chamber study's panel (plots/chamber.draw_series, growth): (a) the first study with
    the profile's own sensitivity runs beside it as pressure (own), the paper's choice marked
    (20 D_root, or 136 D50 for a study in D50)."""
    from .chamber import draw_bracket, draw_series, draw_widths
    draw_series(ax, cds, "growth")
    in_d50 = cds.attrs.get("unit", "root") == "d50"
    if own and not in_d50:
        draw_bracket(ax, ds, float(cds.attrs.get("ratio", np.nan)))
        draw_widths(ax, ds, float(cds.attrs.get("ratio", np.nan)))
    name = "sens_chamber_mean_force"
    if own and not in_d50 and name in ds and np.isfinite(ds[name].values).any():
        ratio = float(ds.attrs.get("sens_chamber_ratio", cds.attrs.get("ratio", np.nan)))
        d_root = ratio * float(cds["D50"].values[0])
        area = np.pi * d_root ** 2 / 4.0
        x = ds["sensitivity_chamber_ratio"].values
        ax.plot(x, ds[name].values / area / 1e6, "x", color="0.35", ms=6,
                label="the profile's own sensitivity runs")
    paper = 136.0 if in_d50 else 20.0
    ax.axvline(paper, color="0.5", ls=":", lw=1, label=f"paper's choice: {paper:g}")
    ax.set_title(f"({tag}) chamber width, growth, $D_{{root}}/D_{{50}}$ = "
                 f"{float(cds.attrs.get('ratio', np.nan)):g}", loc="left", fontsize=10)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(0.0, -0.18), frameon=False)


def _has(ds, prefix, dim):
    name = prefix + "mean_force"
    return name in ds and ds.sizes.get(dim, 0) > 0 and bool(np.isfinite(ds[name].values).any())


def fig5_sensitivity(sweep_path, out):
    """Mean force +/- SEM vs D_chamber/D_root and vs velocity, from the sweep file; with
    the chamber study in it (analyse's chamber_study), panel (a) is the study's pressure
    against the width, both boundary types, out to the paper's 20 D_root, with the stored
    profile's twin pairs beside it (analyse's bracket). Without velocity runs beside a
    chamber study (the stored report) the velocity panel is left out, not drawn empty."""
    from .chamber import studies_from_sweep
    ds = read(sweep_path)
    studies = studies_from_sweep(ds)
    cds = studies[0] if studies else None
    panels = list(PANELS)
    if cds is not None and not _has(ds, PANELS[1][0], PANELS[1][1]):
        panels = panels[:1]
    fig, axes = new_figure(len(panels) + max(len(studies) - 1, 0),
                           height=3.6 if cds is None else 4.4)
    tags = "abcdefgh"
    for ax, cdk, tag in zip(axes[len(panels):], studies[1:], tags[len(panels):]):
        _chamber_panel(ax, ds, cdk, tag, own=False)
    for ax, (prefix, dim, label, chosen, _), tag in zip(axes, panels, tags):
        if tag == "a" and cds is not None:
            _chamber_panel(ax, ds, cds)
            continue
        ax.set_xlabel(label)
        ax.set_ylabel("mean force [N]")
        ax.set_title(f"({tag})", loc="left")
        name = prefix + "mean_force"
        if not _has(ds, prefix, dim):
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
