"""Commit one point of a profile with sweep.stored_runs (config/converged.yaml): copy its
run files, job benchmarks and logs, its packings' compaction benchmarks and logs and its
table (results/points/r<ratio>.md) under the stored folder's parent, so that the profile's
analysis reads them instead of rerunning them (rootsweep.plan.SweepPlan.point_pieces).

    python workflow/scripts/store_point.py config/converged.yaml 6.8 [2.6 ...] [--replace]
        [--into FOLDER]

Run the point first (snakemake -j2 results/points/r6.8.md --configfile
config/converged.yaml); a run is stored with its benchmark and log or not at all, so part of
a point's seeds can be committed, and the rest run later. A stored piece is never replaced
by a different one unless --replace is given (rootsweep.plan.stored: a run on a recompaction
of its packing would otherwise rewrite the stored compaction log of the runs already there);
nothing is copied when one would be. New pieces go to the first sweep.stored_runs folder, or
to the one --into names (one of sweep.stored_runs: e.g. new seeds of a point below 3 beside
its other seeds, in the folder the long7 rule left them in); a run stored in front of a
same-named run in a later folder (one made under an earlier rule) is said to hide it
(SweepPlan.shadowed), and the later copy is left as it was.
"""

import argparse
import copy
import sys

import yaml
from snakemake.utils import update_config

from rootsweep.plan import SweepPlan
from rootsweep.plan.stored import StoreConflict, copy_pieces, plan_copies


def parse(argv):
    ap = argparse.ArgumentParser(prog="store_point", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("profile", help="the profile, e.g. config/converged.yaml")
    ap.add_argument("ratios", nargs="+", help="the points' D_root/D50, each one of sweep.ratios")
    ap.add_argument("--replace", action="store_true",
                    help="overwrite stored pieces that differ (on purpose)")
    ap.add_argument("--into", metavar="FOLDER", default=None,
                    help="store into this sweep.stored_runs folder instead of the first")
    return ap.parse_args(argv)


def main(argv):
    args = parse(argv)
    replace, into = args.replace, args.into
    argv = [args.profile] + args.ratios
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
    todo = []
    for ratio in argv[1:]:
        try:
            copies, notes = plan_copies(plan.point_pieces(float(ratio), into),
                                        replace=replace)
        except (StoreConflict, FileNotFoundError, ValueError) as err:
            sys.exit(f"store_point: point {ratio}: {err}")
        todo += copies
        for _, dst in copies:
            for old in plan.shadowed(dst) if dst.endswith(".h5") else ():
                print(f"point {ratio}: {dst} will be read in place of {old} (a later "
                      "sweep.stored_runs folder), which stays as the record of its rule")
        for n in notes:
            print(f"point {ratio}: {n}")
    for line in copy_pieces(todo):
        print(line)


if __name__ == "__main__":
    main(sys.argv[1:])
