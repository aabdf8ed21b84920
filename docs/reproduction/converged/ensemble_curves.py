"""The pressure curves of a point's steady packings beside their ensemble batch means (the
batches `steady_state.ensemble_steady_test` judges), for the converged profile's committed
runs: python docs/reproduction/converged/ensemble_curves.py out.png 0.03 0.1"""

import glob
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from rootsweep.analysis.runs import run_result, series  # noqa: E402
from rootsweep.analysis.steady_state import SteadyRule  # noqa: E402

HERE = "docs/reproduction/converged/runs"


def main(out, ratios):
    fig, axs = plt.subplots(1, len(ratios), figsize=(5.5 * len(ratios), 3.8), squeeze=False)
    for ax, r0 in zip(axs[0], ratios):
        paths = sorted(glob.glob(f"{HERE}/growth_r{r0}_c*_v1_analytic_sp0.8_m1.h5"))
        ok = [r for r in map(run_result, paths) if r["steady"]]
        curves = [series(r["path"]) for r in ok]
        d50 = float(ok[0]["D50"])
        lo = max(r["steady_start_depth"] for r in ok)
        hi = min(r["travel"] for r in ok)
        for (d, p), r in zip(curves, ok):
            ax.plot(d / d50, p / 1e9, lw=0.5, alpha=0.7, label=f"seed {int(r.get('seed', 0))}")
        e = np.linspace(lo, hi, SteadyRule().batches + 1)
        yb = np.mean([[p[(d >= a) & (d <= b)].mean() for a, b in zip(e[:-1], e[1:])]
                      for d, p in curves], axis=0)
        ax.step(e / d50, np.r_[yb, yb[-1]] / 1e9, where="post", color="k", lw=2,
                label="ensemble batch means")
        ax.set_xlabel("depth / D50")
        ax.set_ylabel("pressure [GPa]")
        ax.set_title(f"growth, D_root/D50 = {r0}, {len(ok)} steady packings")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=90)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
