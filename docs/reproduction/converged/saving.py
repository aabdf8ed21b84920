"""Growth-vs-push saving at equal depths of growth / push pairs on one packing each, by the
rule of `summary.equal_depth_reduction` (the growth run's steady window, cut where either
run ends; both runs' mean pressure and, beside it, tip pressure over it):

    python docs/reproduction/converged/saving.py [--set key=value ...] growth1.h5 push1.h5 [growth2.h5 push2.h5 ...]

--set overrides one key of the profile's `steady` section (e.g. `--set min_start_root=2.5`).
"""
import sys
from pathlib import Path

from rootsweep.analysis.runs import run_result, window_mean
from rootsweep.analysis.summary import pair_window, pressure_reduction

sys.path.insert(0, str(Path(__file__).resolve().parent))
from steady_rule import rule_and_pairs  # noqa: E402

rule, pairs = rule_and_pairs(sys.argv[1:], "saving.py", "growth", "push")
for g, p in pairs:
    rg, rp = run_result(g, rule), run_result(p, rule)
    if rg["mode"] != "growth" or rp["mode"] != "push":
        sys.exit(f"saving.py: {g} must be a growth run and {p} a push run")
    d = float(rg["D_root"])
    # the pairs equal_depth_reduction skips are skipped here too, with its reasons
    a, b, why = pair_window(bool(rg["steady"]), float(rg["steady_start_depth"]),
                            float(rg["travel"]), float(rp["travel"]), d, float(rg["D50"]), rule)
    if why:
        detail = (f" ({rg['steady_reason']})" if not rg["steady"]
                  else f" ({a / d:.2f}-{b / d:.2f} D_root)")
        print(f"{Path(g).name} / {Path(p).name}: skipped, {why}{detail}")
        continue
    mg, sg, ng = window_mean(g, a, b)
    mp, sp, npush = window_mean(p, a, b)
    red, se = pressure_reduction(mg, sg, mp, sp)
    tg, tsg, _ = window_mean(g, a, b, "tip_pressure")
    tp, tsp, _ = window_mean(p, a, b, "tip_pressure")
    print(f"{Path(g).name} / {Path(p).name}: growth steady {rg['steady']} {rg['steady_reason']}, "
          f"push steady {rp['steady']} {rp['steady_reason']}")
    print(f"  window {a / d:.2f}-{b / d:.2f} D_root: growth {mg / 1e6:.3f} +/- {sg / 1e6:.3f} MPa "
          f"({ng} records), push {mp / 1e6:.3f} +/- {sp / 1e6:.3f} MPa ({npush}): "
          f"saving {100 * red:.1f} +/- {100 * se:.1f} %; tip pressure growth "
          f"{tg / 1e6:.3f} +/- {tsg / 1e6:.3f}, push {tp / 1e6:.3f} +/- {tsp / 1e6:.3f} MPa")
