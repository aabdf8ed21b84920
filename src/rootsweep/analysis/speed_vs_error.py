"""Speed against error of the scale levers (issue 6): one setting changed at a time from a
reference run at the finest setting; the error is that of the steady pressure.

relative_error = p / p_ref - 1 (p_ref: the reference run of the ratio, or for a lever run in
an enlarged chamber the plain run of that chamber at the reference settings, `baseline`), its standard error sqrt(sem^2 + (p sem_ref / p_ref)^2) / p_ref
(both means carry their blocking standard errors; the runs are independent).

Both means are taken **at equal depths**: over the common part of the two runs' steady
windows, [max of the two starts, min of the two travels] (``runs.window_mean``), when it
spans at least half the steady rule's minimum window (each run's own verdict is taken over
its full window; the common part must only be long enough for a mean, and the two runs'
SEMs over it carry its shortness); otherwise each run's own window mean, and
``equal_depths`` says so. A slow creep of the pressure with the travel (the small BC1
chamber's, README) then cancels instead of showing as the lever's error when two runs stop
at different travels.
"""

import math

import numpy as np
import xarray as xr

from .. import store
from .runs import run_result, window_mean
from .steady_state import SteadyRule


def relative_error(p, sem, p_ref, sem_ref):
    e = p / p_ref - 1.0
    s = math.sqrt(sem ** 2 + (p * sem_ref / p_ref) ** 2) / abs(p_ref)
    return e, s


def collect(entries, refused=(), steady=None):
    """entries: dicts with ratio, lever, value, path, role ('reference', 'default' or
    'lever'); refused: dicts with ratio, lever, value, why (settings not admitted);
    steady: the steady-state thresholds (SteadyRule mapping) applied to every run.
    Returns the speed_vs_error Dataset (dim setting)."""
    rule = SteadyRule.from_config(steady)
    rows = []
    for e in entries:
        a = run_result(e["path"], rule)
        rows.append(dict(e, particles=float(a["particles"]), steady=bool(a["steady"]),
                         frozen=float(a.get("mean_frozen_fraction", 0.0)),
                         p=float(a["steady_mean_pressure"]),
                         sem=float(a["steady_sem_pressure"]),
                         wall=float(a["wall_seconds"]),
                         psteps=float(a["particles"]) * float(a["steps"]),
                         rate=float(a["particle_steps_per_s"]),
                         inertial=float(a["inertial_number"]), dt=float(a["dt"]),
                         start=float(a["steady_start_depth"]), travel=float(a["travel"]),
                         min_window=rule.min_travel(float(a["D_root"]), float(a["D50"])),
                         d_root=float(a["D_root"])))
    refs = {r["ratio"]: r for r in rows if r["role"] == "reference"}
    by_path = {str(r["path"]): r for r in rows}
    err, err_s, speedup, against, equal, window = [], [], [], [], [], []
    for r in rows:
        ref = refs.get(r["ratio"])
        if r.get("baseline"):
            # a lever run in a larger chamber: compared with the plain run of that chamber
            ref = by_path.get(str(r["baseline"]))
            if ref is None:
                raise ValueError(f"{r['path']}: its baseline {r['baseline']} is not among "
                                 f"the entries")
        if ref is None:
            raise ValueError(f"no reference run at D_root/D50 = {r['ratio']}")
        against.append(str(ref["path"]))
        lo, hi = max(r["start"], ref["start"]), min(r["travel"], ref["travel"])
        if hi - lo >= 0.5 * r["min_window"] * (1.0 - 1e-9):
            p, sem, _ = window_mean(r["path"], lo, hi)
            p_ref, sem_ref, _ = window_mean(ref["path"], lo, hi)
            equal.append(True)
            window.append((hi - lo) / r["d_root"])
        else:
            p, sem, p_ref, sem_ref = r["p"], r["sem"], ref["p"], ref["sem"]
            equal.append(False)
            window.append(math.nan)
        e, s = relative_error(p, sem, p_ref, sem_ref)
        err.append(e)
        err_s.append(s)
        speedup.append(ref["wall"] / r["wall"])
    n = len(rows)

    def col(k):
        return np.array([r[k] for r in rows])

    ds = xr.Dataset({
        "steady_pressure": ("setting", col("p"), {"units": "Pa"}),
        "steady_pressure_sem": ("setting", col("sem"), {"units": "Pa"}),
        "wall_seconds": ("setting", col("wall"), {"units": "s"}),
        "steady": ("setting", col("steady").astype(bool), {"units": "1", "long_name":
                   "the run passed the steady-state test (an error between unsteady runs "
                   "compares two ramps)"}),
        "particle_steps": ("setting", col("psteps"), {"units": "1"}),
        "particle_steps_per_s": ("setting", col("rate"), {"units": "1/s"}),
        "inertial_number": ("setting", col("inertial"), {"units": "1"}),
        "dt": ("setting", col("dt"), {"units": "s"}),
        "particles": ("setting", col("particles"), {"units": "1"}),
        "frozen_fraction": ("setting", col("frozen"), {"units": "1", "long_name":
                            "mean fraction of grains frozen by the active zone"}),
        "relative_error": ("setting", np.array(err), {"units": "1",
                           "long_name": "mean pressure / the reference's - 1, at equal depths "
                                        "where the windows overlap"}),
        "equal_depths": ("setting", np.array(equal, dtype=bool), {"units": "1", "long_name":
                         "the error compares the two runs over the same depths"}),
        "common_window_D_root": ("setting", np.array(window), {"units": "1", "long_name":
                                 "length of the common window / D_root (NaN: none)"}),
        "relative_error_sem": ("setting", np.array(err_s), {"units": "1"}),
        "speedup": ("setting", np.array(speedup), {"units": "1",
                    "long_name": "reference wall time / wall time"}),
    }, coords={
        "setting": ("setting", np.arange(n), {"units": "1"}),
        "ratio": ("setting", col("ratio").astype(float), {"units": "1"}),
        "lever": ("setting", [str(r["lever"]) for r in rows], {"units": "1"}),
        "value": ("setting", [str(r["value"]) for r in rows], {"units": "1"}),
        "role": ("setting", [str(r["role"]) for r in rows], {"units": "1"}),
        "compared_with": ("setting", against, {"units": "1"}),
    })
    ds.attrs["refused"] = "; ".join(
        f"D_root/D50 = {r['ratio']}: {r['lever']} = {r['value']} ({r['why']})" for r in refused)
    ds.attrs["run_files"] = [str(r["path"]) for r in rows]
    return ds
