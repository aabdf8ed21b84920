"""Commit one point of a profile with sweep.stored_runs (config/converged.yaml): copy its
run files, job benchmarks and logs, its packings' compaction benchmarks and logs and its
table (results/points/r<ratio>.md) under the stored folder's parent, so that the profile's
analysis reads them instead of rerunning them (rootsweep.plan.SweepPlan.point_pieces).

    python workflow/scripts/store_point.py config/converged.yaml 6.8 [2.6 ...]

Run the point first (snakemake -j2 results/points/r6.8.md --configfile
config/converged.yaml); a run is stored with its benchmark and log or not at all, so part of
a point's seeds can be committed, and the rest run later.
"""

import copy
import os
import shutil
import sys

import yaml
from snakemake.utils import update_config

from rootsweep.plan import SweepPlan


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    cfg = yaml.safe_load(open("config/config.yaml"))
    update_config(cfg, yaml.safe_load(open(argv[0])))
    plan = SweepPlan(copy.deepcopy(cfg))
    allowed = cfg["sweep"]["ratios"]
    for ratio in argv[1:]:
        try:
            plan.point_runs(float(ratio))
        except ValueError:
            sys.exit(f"store_point: ratio {ratio!r} is not one of sweep.ratios {allowed} "
                     f"of {argv[0]}: nothing stored")
    for ratio in argv[1:]:
        table, *runs = plan.point_pieces(float(ratio))
        # a run is stored with all its pieces or not at all; the point's table once every
        # run of the point exists (the point rule needs them all)
        for group in runs + [table]:
            src = group[0][0]
            if not os.path.exists(src):
                done = os.path.exists(group[0][1])
                print(f"point {ratio}: {src} " + (f"already stored ({group[0][1]})" if done
                                                   else "not produced yet, not stored"))
                continue
            missing = [a for a, _ in group if not os.path.exists(a)]
            if missing:
                sys.exit(f"point {ratio}: {src} has no {missing}: not stored")
            for a, b in group:
                os.makedirs(os.path.dirname(b), exist_ok=True)
                shutil.copy2(a, b)
                print(f"{a} -> {b}")

if __name__ == "__main__":
    main(sys.argv[1:])
