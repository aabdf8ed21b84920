"""The chamber study's analysis file, figures and tables from the committed run files, with
the calls of workflow/scripts/chamber_analysis.py (the study read from config/config.yaml),
for a study whose packings are not all in results/ (they are not stored):

    python docs/reproduction/chamber/reanalyse.py 0.1 > docs/reproduction/chamber/analysis_ratio~0.1.log
"""
import os
import sys
from pathlib import Path

import yaml

from rootsweep import plan, store
from rootsweep.analysis.chamber import chamber_dataset, study_tables
from rootsweep.analysis.steady_state import SteadyRule
from rootsweep.plots.chamber import fig_chamber, fig_chamber_curves, fig_chamber_depth
from rootsweep.workflow import exact

ROOT = Path(__file__).resolve().parents[3]
ratio = sys.argv[1]
cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
cs = cfg["chamber_study"]
study = [s for s in cs["studies"] if exact(s["ratio"]) == ratio][0]
here = Path(__file__).resolve().parent
paths = [str(here / "runs" / Path(r["path"]).name)
         for r in plan.study_runs(study, cs["modes"], cs["walls"])]
missing = [p for p in paths if not os.path.exists(p)]
if missing:
    sys.exit(f"not committed: {missing}")
ds = chamber_dataset(paths, dict(study, walls=cs["walls"], modes=cs["modes"]),
                     SteadyRule.from_config(dict(cfg.get("steady", {}) or {})))
store.write(ds, str(here / f"analysis_ratio~{ratio}.h5"))
fig_chamber(ds, str(here / f"fig5_chamber_ratio~{ratio}.png"))
fig_chamber_curves(ds, str(here / f"fig_chamber_curves_ratio~{ratio}.png"))
fig_chamber_depth(ds, str(here / f"fig_chamber_depth_ratio~{ratio}.png"))
print(f"# reanalyse.py {ratio}: {len(paths)} committed runs, {int(ds['steady'].sum())} steady; "
      f"converged width {dict((k, v) for k, v in ds.attrs.items() if k.startswith('converged_width'))}")
for name, table in study_tables(ds):
    print(f"{name}:\n{table}")
