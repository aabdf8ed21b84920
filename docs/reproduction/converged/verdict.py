"""Each run file's steady verdict under config/converged.yaml's rule, with its 0.5 D_root
bins of pressure from 1 D_root on (to read beside its curve, curve.py):

    python docs/reproduction/converged/verdict.py [--set key=value ...] run1.h5 [run2.h5 ...]

--set overrides one key of the profile's `steady` section (e.g. `--set min_start_root=2.5`).
"""
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from rootsweep.analysis.runs import run_result

sys.path.insert(0, str(Path(__file__).resolve().parent))
from steady_rule import rule_and_paths  # noqa: E402

rule, paths = rule_and_paths(sys.argv[1:], "verdict.py")
for path in paths:
    r = run_result(path, rule)
    d = r["D_root"]
    print(f"{Path(path).name}: steady {r['steady']} {r['steady_reason']}; "
          f"{r['steady_mean_pressure'] / 1e6:.3f} +/- {r['steady_sem_pressure'] / 1e6:.3f} MPa, "
          f"trend {100 * r['steady_trend']:+.1f} +/- {100 * r['steady_trend_ci']:.1f} %, "
          f"window from {r['steady_start_depth'] / d:.2f} D_root, travel "
          f"{r['travel_D_root']:.2f} D_root, largest overlap {r['max_overlap']:.2f} R, "
          f"{r['steps']} steps, {r['wall_seconds']:.0f} s")
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        x, y = ds["depth"].values / d, ds["pressure"].values / 1e6
    bins = [f"{y[(x >= a) & (x < a + 0.5)].mean():.2f}" for a in np.arange(1.0, x[-1], 0.5)]
    print("  0.5 D_root bins from 1 D_root [MPa]:", ", ".join(bins))
