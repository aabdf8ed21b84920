"""Speed against error: wall time vs relative error of the steady pressure, per lever."""

import numpy as np
from matplotlib.ticker import FuncFormatter, NullFormatter

from ._common import new_figure, note, read, save

LEVER_MARKERS = {"safety": "s", "velocity": "^", "density_scale": "D",
                 "representation": "P", "chamber_scale": "v", "default": "o",
                 "reference": "*", "refinement": "h", "active_zone": "X",
                 "refinement+active_zone": "p", "spectral": "d"}


CHAMBER_VALUED = ("chamber_scale", "refinement", "active_zone", "refinement+active_zone")


def fig_speed_vs_error(path, out):
    """One panel per ratio: x wall time [s] (log), y relative error [%] with 1-sigma bars;
    the reference is the star at 0, the default profile's own setting the open circle."""
    ds = read(path)
    ratios = sorted(set(float(r) for r in ds["ratio"].values))
    fig, axes = new_figure(max(1, len(ratios)))
    axes = np.atleast_1d(axes)
    if not ratios:
        note(axes[0], "no runs")
        return save(fig, out)
    for ax, ratio in zip(axes, ratios):
        sel = ds.where(ds["ratio"] == ratio, drop=True)
        for lever in dict.fromkeys(str(v) for v in sel["lever"].values):
            s = sel.where(sel["lever"] == lever, drop=True)
            role = str(s["role"].values[0])
            mk = LEVER_MARKERS.get(role if role != "lever" else lever, "x")
            face = "none" if role == "default" else None
            ax.errorbar(s["wall_seconds"].values, 100 * s["relative_error"].values,
                        yerr=100 * s["relative_error_sem"].values, fmt=mk, ms=7 if role ==
                        "reference" else 5, mfc=face, capsize=2,
                        label=("reference" if role == "reference" else
                               "default profile" if role == "default" else lever))
            if role == "lever":
                for t, e, v in zip(s["wall_seconds"].values, s["relative_error"].values,
                                   s["value"].values):
                    tag = (f"x{float(v):g} chamber" if lever in CHAMBER_VALUED else str(v))
                    ax.annotate(tag, (t, 100 * e), fontsize=6, xytext=(3, 3),
                                textcoords="offset points")
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x:g}"))
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel("error of the steady pressure [%]")
        ax.set_title(f"$D_{{root}}/D_{{50}}$ = {ratio:g}", fontsize=9)
        ax.legend(fontsize=6, ncol=2, framealpha=0.5)
    return save(fig, out)
