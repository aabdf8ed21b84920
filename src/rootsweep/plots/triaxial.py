"""Triaxial figures (issue 13): the tests of both boundary types, and the size series.

    fig_triaxial(paths, out)           stress ratio and volumetric strain against axial
                                       strain, one curve per triaxial file
    fig_triaxial_sizes(sizes_path, out)  peak and critical-state angle against grains per
                                       boundary type and porosity (triaxial_sizes.h5)
"""

import numpy as np

from ..analysis import paper
from ._common import new_figure, note, read, save

STYLE = {"periodic": "-", "rigid walls": "--"}


def _label(ds):
    a = ds.attrs
    return (f"{a.get('boundary', 'rigid walls')}, {int(a.get('particles', 0)):,} grains, "
            f"n = {float(a.get('porosity', np.nan)):.3f}")


def fig_triaxial(paths, out):
    fig, (ax1, ax2) = new_figure(ncols=2, width=4.4)
    if not paths:
        note(ax1, "no triaxial test")
    for k, path in enumerate(paths):
        ds = read(path)
        e = 100 * ds["axial_strain"].values
        ls = STYLE.get(ds.attrs.get("boundary", "rigid walls"), ":")
        ax1.plot(e, ds["sigma1"].values / ds["sigma3"].values, ls, color=f"C{k}", lw=1.2,
                 label=f"{_label(ds)}: peak {ds.attrs['friction_angle_deg']:.1f}°")
        ax2.plot(e, 100 * ds["volumetric_strain"].values, ls, color=f"C{k}", lw=1.2)
    r = (1 + np.sin(np.radians(paper.FRICTION_ANGLE_DEG))) / \
        (1 - np.sin(np.radians(paper.FRICTION_ANGLE_DEG)))
    ax1.axhline(r, color="0.3", lw=0.8, ls=":", label=f"paper's {paper.FRICTION_ANGLE_DEG}°")
    ax1.set_xlabel("axial strain [%]")
    ax1.set_ylabel(r"$\sigma_1 / \sigma_3$")
    ax2.set_xlabel("axial strain [%]")
    ax2.set_ylabel("volumetric strain [%] (compression > 0)")
    ax2.axhline(0.0, color="0.6", lw=0.6)
    fig.legend(*ax1.get_legend_handles_labels(), loc="outside lower center", ncol=1,
               fontsize=8, frameon=False)
    return save(fig, out)


def fig_triaxial_sizes(sizes_path, out):
    ds = read(sizes_path)
    fig, (ax1, ax2) = new_figure(ncols=2, width=4.4)
    groups = sorted({(str(b), float(p)) for b, p in zip(ds["boundary"].values,
                                                         ds["porosity_target"].values)})
    for k, (b, p) in enumerate(groups):
        sel = (ds["boundary"].values == b) & (ds["porosity_target"].values == p)
        n = ds["grains"].values[sel]
        for ax, var in ((ax1, "peak"), (ax2, "critical_state")):
            m = ds[f"{var}_mean"].values[sel]
            e = ds[f"{var}_sem"].values[sel]
            ax.errorbar(n, m, yerr=np.where(np.isfinite(e), e, 0.0), fmt="o" + STYLE.get(b, ":"),
                        color=f"C{k}", capsize=3, ms=4, label=f"{b}, target n = {p:g}")
    sizes = []  # one tick per nominal size (tests within 25 % of each other share it)
    for n in sorted(float(g) for g in ds["grains"].values):
        if not sizes or n > 1.25 * sizes[-1]:
            sizes.append(n)
    sizes = [int(float(f"{n:.2g}")) for n in sizes]
    for ax, what in ((ax1, "peak"), (ax2, "critical state (15-20 %)")):
        ax.axhline(paper.FRICTION_ANGLE_DEG, color="0.3", lw=0.8, ls=":",
                   label=f"paper {paper.FRICTION_ANGLE_DEG}°")
        ax.set_xscale("log")
        ax.minorticks_off()
        ax.set_xticks(sizes, [f"{n:,}" for n in sizes])
        ax.set_xlabel("grains")
        ax.set_ylabel(f"friction angle, {what} [deg]")
    fig.legend(*ax1.get_legend_handles_labels(), loc="outside lower center", ncol=2,
               fontsize=8, frameon=False)
    return save(fig, out)
