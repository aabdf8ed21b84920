"""Fig. 7: histogram and PDF (log scale) of the inter-particle normal contact forces of the
compacted packing, normalised by their mean, with <F_tip>/<F_particles> marked for
D_root/D50 = 0.03 and 6.8 (from the sweep file)."""

import numpy as np

from ..analysis import contact_forces as cf
from ._common import new_figure, note, read, save

MARK_COLOURS = ("#e03131", "#1c7ed6", "#2b8a3e", "#f08c00")


def fig7_contact_forces(packing_path, out, sweep_path=None, ratios=(0.03, 6.8), bins=40):
    """Density histogram + kernel-density PDF of F/<F>; vertical marks of <F_tip>/<F>."""
    forces = cf.packing_normal_forces(packing_path)
    fig, (ax,) = new_figure(1, width=5.0)
    ax.set_xlabel(r"$F / \langle F_{particles} \rangle$")
    ax.set_ylabel("probability density")
    if len(forces) < 2:
        note(ax, "no contacts in the packing")
        return save(fig, out)
    h = cf.normalised_histogram(forces, bins)
    ax.bar(h["edges"][:-1], h["density"], width=np.diff(h["edges"]), align="edge",
           color="0.8", edgecolor="0.5", lw=0.5, label=f"histogram ({len(forces)} contacts)")
    x = np.geomspace(h["edges"][0], h["edges"][-1], 200)
    ax.plot(x, cf.log_kde_pdf(forces, x), color="k", lw=1.2, label="PDF (KDE of ln F)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.axvline(1.0, color="0.3", ls=":", lw=1, label=r"$\langle F_{particles} \rangle$")
    if sweep_path is not None:
        attrs = read(sweep_path).attrs
        for r, colour in zip(ratios, MARK_COLOURS):
            v = attrs.get(f"tip_to_particle_force_{r:g}", np.nan)
            if np.isfinite(v) and v > 0:
                ax.axvline(v, color=colour, lw=1.5, label=r"$\langle F_{tip} \rangle$, "
                           f"$D_{{root}}/D_{{50}}$ = {r:g} ({v:.3g})")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2)
    return save(fig, out)
