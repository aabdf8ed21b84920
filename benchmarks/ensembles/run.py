"""How the uncertainty of a small-ratio point falls with the travel and with the number of
packings (issue 11, item 4): growth at D_root/D50 = RATIO in the default profile's chamber
(10 D50 wide, side walls at 100 kPa), SEEDS packings, each run to TRAVEL D50 without
stopping; then, for every travel L and every number of seeds k, the ensemble's mean
pressure and its standard error (analysis.sweep.ensemble: spread over the seeds combined
with the runs' own SEMs), the runs' windows cut at L (analysis.steady_state.steady_test).

    python benchmarks/ensembles/run.py [RATIO] [SEEDS] [TRAVEL]     (defaults 0.1 6 30)

Packings and runs are kept under benchmarks/ensembles/ (ignored by git); the table is
printed (benchmarks/README.md, "Small ratios: seeds against travel").
"""
import json
import math
import os
import sys
import time

import numpy as np

from rootsweep import config as cfgmod
from rootsweep import packing, store
from rootsweep.analysis.steady_state import SteadyRule, steady_test
from rootsweep.analysis.sweep import ensemble
from rootsweep.scenes.penetration import penetrate
from rootsweep.scenes.sample import compact, tall_chamber

HERE = os.path.dirname(os.path.abspath(__file__))
D50 = 1e-3


def run_seed(ratio, seed, travel_d50):
    out = os.path.join(HERE, f"run_r{ratio:g}_s{seed}_t{travel_d50:g}.npz")
    if os.path.exists(out):
        return dict(np.load(out))
    width = 10 * D50
    mt = {"per_root": 2.0, "per_d50": travel_d50, "bottom_margin_root": 0.75,
          "bottom_margin_d50": 3.0}
    height, tip = tall_chamber(width, ratio * D50, D50, mt)
    pk = os.path.join(HERE, f"pack_r{ratio:g}_s{seed}_t{travel_d50:g}.h5")
    if not os.path.exists(pk):
        cfg = cfgmod.validate({"sample": {
            "D50": D50, "D_chamber": width, "H_chamber": height, "porosity": 0.41,
            "porosity_tol": 0.03, "seed": seed, "intruder": {"ratio": ratio, "tip_height": tip}}})
        s, _ = compact(cfg["sample"])
        store.write(packing.to_dataset(s, {"D50": D50, "D_chamber": width,
                                           "config": json.dumps(cfg),
                                           "pressure_target": 1e5}), pk)
    s = packing.from_dataset(store.read(pk), max_overlap=0.75)
    t0 = time.time()
    r = penetrate(s, D50, "growth", 1.0, travel_d50 * D50, 100, "lateral_servo", 1e5,
                  safety=0.5)
    print(f"seed {seed}: {s.n} grains, {r['steps']} steps, {time.time() - t0:.0f} s",
          flush=True)
    res = dict(depth=r["records"]["depth"], pressure=r["pressure"])
    np.savez(out, **res)
    return res


def main(argv):
    ratio = float(argv[0]) if argv else 0.1
    nseeds = int(argv[1]) if len(argv) > 1 else 6
    travel = float(argv[2]) if len(argv) > 2 else 30.0
    runs = [run_seed(ratio, k, travel) for k in range(nseeds)]
    rule = SteadyRule(min_travel_d50=0.0, min_records=3)  # cut windows: judge the numbers
    d_root = ratio * D50
    print(f"\nD_root/D50 = {ratio:g}: mean pressure [MPa] +/- ensemble standard error "
          f"(relative), by travel (rows) and number of packings (columns)")
    ks = [1, 2, 3, 4, 6][: sum(1 for k in (1, 2, 3, 4, 6) if k <= nseeds)]
    print("| travel [D50] | " + " | ".join(f"{k} packing{'s' * (k > 1)}" for k in ks) +
          " | spread over packings / mean |")
    print("|---|" + "---|" * (len(ks) + 1))
    for L in (5, 10, 15, 20, 30):
        if L > travel:
            continue
        res = []
        for r in runs:
            m = r["depth"] <= L * D50 + 1e-12
            t = steady_test(r["depth"][m], r["pressure"][m], d_root, D50, rule)
            res.append((t["mean"], t["sem"]))
        cells = []
        for k in ks:
            mean, se, _ = ensemble([a for a, _ in res[:k]], [b for _, b in res[:k]])
            cells.append(f"{mean / 1e6:.4g} +/- {se / 1e6:.3g} ({100 * se / mean:.0f} %)")
        means = np.array([a for a, _ in res])
        spread = np.std(means, ddof=1) / means.mean() if len(means) > 1 else math.nan
        print(f"| {L:g} | " + " | ".join(cells) + f" | {100 * spread:.0f} % |")


if __name__ == "__main__":
    main(sys.argv[1:])
