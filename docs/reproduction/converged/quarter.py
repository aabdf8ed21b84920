"""The quarter chamber's error against the full chamber: pairs of growth runs on packings of one
seed, each judged by the profile's steady rule (its window mean and standard error), then the
seeds together (the mean of the quarter means against the mean of the full ones, the seed
spread as their error, and Welch's t-test of the two sets):

    python docs/reproduction/converged/quarter.py [--set key=value ...] [--depths A B] quarter1.h5 full1.h5 [quarter2.h5 full2.h5 ...]

--set overrides one key of the profile's `steady` section (e.g. `--set min_start_root=2.5`).
--depths A B compares each pair at equal depths instead, A to B D_root (cut where either run
ends), whatever the runs' verdicts (printed beside): for a full run the rule calls short.
"""
import sys
from pathlib import Path

import numpy as np
from scipy import stats

from rootsweep.analysis.runs import run_result, window_mean
from rootsweep.analysis.summary import pressure_reduction

sys.path.insert(0, str(Path(__file__).resolve().parent))
from steady_rule import rule_and_pairs  # noqa: E402

argv, depths = sys.argv[1:], None
if "--depths" in argv:
    k = argv.index("--depths")
    try:
        depths = float(argv[k + 1]), float(argv[k + 2])
    except (IndexError, ValueError):
        sys.exit("quarter.py: --depths wants two numbers, A B in D_root (0 <= A < B)")
    if not 0.0 <= depths[0] < depths[1]:
        sys.exit(f"quarter.py: --depths {depths[0]:g} {depths[1]:g}: want 0 <= A < B (D_root)")
    del argv[k:k + 3]
rule, pairs = rule_and_pairs(argv, "quarter.py", "quarter", "full")
quarters, fulls, ratios, full_files = [], [], set(), set()
for q, f in pairs:
    rq, rf = run_result(q, rule), run_result(f, rule)
    ratios |= {float(rq["ratio"]), float(rf["ratio"])}
    if len(ratios) > 1:
        sys.exit(f"quarter.py: every pair must be at one D_root/D50 (given: {sorted(ratios)})")
    if not float(rq["sector_fraction"]) < 1.0 or float(rf["sector_fraction"]) != 1.0:
        sys.exit(f"quarter.py: {q} must be a quarter-chamber run and {f} a full-chamber one")
    verdicts = f"quarter: {rq['steady_reason'] or 'steady'}, full: {rf['steady_reason'] or 'steady'}"
    if depths is not None:
        d = float(rq["D_root"])
        a, b = depths[0] * d, min(depths[1] * d, float(rq["travel"]), float(rf["travel"]))
        if b <= a:
            print(f"{Path(q).name} / {Path(f).name}: skipped, a run ends before {depths[0]:g} D_root")
            continue
        (mq, sq, _), (mf, sf, _) = window_mean(q, a, b), window_mean(f, a, b)
        mq, sq, mf, sf = mq / 1e6, sq / 1e6, mf / 1e6, sf / 1e6
        where = f" over {a / d:.2f}-{b / d:.2f} D_root ({verdicts})"
    elif not (rq["steady"] and rf["steady"]):
        print(f"{Path(q).name} / {Path(f).name}: skipped, not steady ({verdicts})")
        continue
    else:
        mq, sq = rq["steady_mean_pressure"] / 1e6, rq["steady_sem_pressure"] / 1e6
        mf, sf = rf["steady_mean_pressure"] / 1e6, rf["steady_sem_pressure"] / 1e6
        where = ""
    red, se = pressure_reduction(mq, sq, mf, sf)  # 1 - quarter / full
    quarters.append(mq)
    fulls.append(mf)
    full_files.add(Path(f).resolve())
    print(f"{Path(q).name} / {Path(f).name}: quarter {mq:.2f} +/- {sq:.2f} MPa, "
          f"full {mf:.2f} +/- {sf:.2f} MPa, quarter error {-100 * red:+.1f} +/- {100 * se:.1f} %{where}")
if len(quarters) >= 2 and len(full_files) == len(fulls):  # seeds: one full run each
    q, f = np.array(quarters), np.array(fulls)
    sq, sf = q.std(ddof=1) / np.sqrt(q.size), f.std(ddof=1) / np.sqrt(f.size)
    red, se = pressure_reduction(q.mean(), sq, f.mean(), sf)
    p = stats.ttest_ind(q, f, equal_var=False).pvalue
    print(f"{q.size} seeds: quarter {q.mean():.2f} +/- {sq:.2f} MPa, full {f.mean():.2f} +/- "
          f"{sf:.2f} MPa (seed spread), quarter error {-100 * red:+.1f} +/- {100 * se:.1f} % "
          f"(Welch p {p:.2f})")
