"""Penetration run files -> arrays over the sweep (Figs. 5, 6, 8 of the paper).

A run file (``runs/<name>.h5``, written by ``rootsweep penetrate``) holds one penetration's
raw series; its steady-state result is computed here (``runs.run_result``, with the
analysis' ``SteadyRule``).

``collect`` puts the sweep on a (ratio, mode) grid, ratio = D_root/D50 and mode in
(growth, push): each entry rests only on the runs that passed the steady-state test (NaN
where none did), and says how many (``n_runs``, ``n_steady``). Several runs at one entry
are an ensemble over packings (seeds): the entry is their mean, its uncertainty the
standard error over the seeds combined with the runs' own SEMs (``ensemble``), and its
steady test is also taken on the ensemble's mean curve (``ensemble_*``: the resolution
shrinks with the packings, ``steady_state.ensemble_steady_test``). Beside the
grid, dim ``run`` lists every run file with its verdict (steady, trend, window, overlap).
``collect_sensitivity`` puts the sensitivity runs of Fig. 5 on one axis: the chamber ratio
D_chamber/D_root (Fig. 5a) or the tip velocity (Fig. 5b), each with its verdict.
"""

import json
import math
from pathlib import Path

import numpy as np
import xarray as xr

from .runs import MODES, run_result, series
from .steady_state import SteadyRule, ensemble_steady_test

#: run-file key -> (SI units, long name, its name on the (ratio, mode) grid, its name on dim
#: run); None: not on that dimension. The grid takes the steady runs' mean (seconds and
#: steps: their sum; force and pressure: the ensemble), dim run every run's own value.
QUANTITIES = {
    "steady_mean_force": ("N", "steady mean axial force (growth: tip; push: tip + shaft)",
                          "mean_force", "run_mean_force"),
    "steady_sem_force": ("N", "standard error of the steady mean force (blocking)",
                         "sem_force", None),
    "steady_mean_pressure": ("Pa", "steady mean penetration pressure, force / (pi D_root^2 / 4)",
                             "mean_pressure", "run_mean_pressure"),
    "steady_sem_pressure": ("Pa", "standard error of the steady mean pressure (blocking)",
                            "sem_pressure", "run_sem_pressure"),
    "mean_tip_contact_force": ("N", "mean normal force of the grain-tip contacts (Fig. 7 "
                               "<F_tip>)", "mean_tip_contact_force", None),
    "steady_start_depth": ("m", "depth where the steady part starts", "steady_start_depth",
                           "steady_start_depth_run"),
    "wall_seconds": ("s", "wall-clock time of the run", "wall_seconds", "wall_seconds_run"),
    "particle_steps_per_s": ("s-1", "particles x steps / wall time", "particle_steps_per_s",
                             None),
    "particles": ("1", "number of grains", "particles", "particles_run"),
    "steps": ("1", "time steps of the run", "steps", None),
    "D_chamber": ("m", "width of the chamber", "D_chamber", None),
    "D_root": ("m", "intruder diameter", "D_root", "run_D_root"),
    "D50": ("m", "median grain diameter", "D50", "run_D50"),
    "velocity": ("m s-1", "tip velocity", "velocity", None),
    "inertial_number": ("1", "inertial number of the penetration", "inertial_number", None),
    "steady_trend": ("1", "relative change of the fitted line across the window", None,
                     "steady_trend"),
    "steady_trend_ci": ("1", "95 % half-width of the trend (the test's resolution)", None,
                        "steady_trend_ci"),
    "steady_p_value": ("1", "p value of the window's slope (batch means)", None,
                       "steady_p_value"),
    "window_D_root": ("1", "length of the steady window / D_root", None, "window_D_root"),
    "window_D50": ("1", "length of the steady window / D50", None, "window_D50"),
    "travel_D_root": ("1", "final depth / D_root", None, "travel_D_root"),
    "travel": ("m", "final depth of the tip", None, "run_travel"),
    "shaft_force_gradient": ("N m-1", "push: slope of the shaft force against depth (NaN for "
                             "growth)", None, "shaft_force_gradient"),
    "shaft_force_gradient_se": ("N m-1", "standard error of the shaft force gradient", None,
                                "shaft_force_gradient_se"),
    "unit_skin_friction": ("Pa", "push: shaft force gradient / (pi D_root), the unit skin "
                           "friction (NaN for growth)", None, "unit_skin_friction"),
    "max_overlap": ("1", "largest grain overlap / R over the run", None, "max_overlap"),
    "stop_confirmed": ("1", "1 where the run's stop rule stopped it at a pass confirmed "
                       "further on (penetration.stop.confirm_root / confirm_d50), 0 where it "
                       "stopped at its first pass (unconfirmed: a first passing window may be "
                       "a pause in a slow climb), NaN where it travelled to its limit", None,
                       "stop_confirmed"),
    "stop_first_pass_D_root": ("1", "depth of the first check the run's stop rule passed / "
                               "D_root (NaN: none passed, no stop rule, or a file from "
                               "before it was recorded)", None, "stop_first_pass_D_root"),
    "sector_fraction": ("1", "simulated part of the chamber (sample.sector: 1 the full "
                        "chamber, 0.25 a quarter; on (ratio, mode) the mean over the entry's "
                        "runs)", "sector_fraction", "run_sector_fraction"),
    "tip_steady": ("1", "push: 1 where the tip pressure alone passes the steady test, else 0 "
                   "(NaN for growth)", None, "tip_steady"),
    "tip_trend": ("1", "push: trend of the tip pressure alone across its window", None,
                  "tip_trend"),
    "tip_trend_ci": ("1", "push: 95 % half-width of the tip pressure's trend", None,
                     "tip_trend_ci"),
    "tip_mean_pressure": ("Pa", "push: window mean of the tip pressure alone", None,
                          "tip_mean_pressure"),
}

#: sweep variable on (ratio, mode) -> (run-file key, SI units, long name)
RUN_VARIABLES = {grid: (key, u, name) for key, (u, name, grid, _) in QUANTITIES.items() if grid}

#: per-run variable on dim run -> (run-file key, SI units, long name)
PER_RUN = {run: (key, u, name) for key, (u, name, _, run) in QUANTITIES.items() if run}


def read_run_attrs(path, rule=None):
    """The attributes of one run file with its steady-state result, plus its ``path``."""
    return run_result(path, rule)


def unique_paths(paths):
    """paths without repeats of the same file (a DAG may list one run in two roles), in order."""
    seen, out = set(), []
    for p in paths:
        key = str(Path(p).resolve())
        if key not in seen:
            seen.add(key)
            out.append(p)
    return out


def _value(attrs, key):
    v = attrs.get(key, math.nan)
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def group_values(values, rtol=1e-6):
    """Sorted distinct values, merging those within a relative tolerance rtol."""
    out = []
    for v in sorted(float(x) for x in values):
        if out and abs(v - out[-1]) <= rtol * max(abs(v), abs(out[-1])):
            continue
        out.append(v)
    return np.array(out, dtype=float)


def _index(grid, v, rtol):
    i = int(np.argmin(np.abs(grid - v)))
    if abs(grid[i] - v) > rtol * max(abs(v), abs(grid[i])):
        raise KeyError(v)
    return i


def _variable(name, dims, data):
    _, units, long_name = RUN_VARIABLES[name]
    return (dims, data, {"units": units, "long_name": long_name})


def ensemble(means, sems):
    """(mean, standard error, spread) of an ensemble of independent runs (one per packing).

    The standard error combines the spread over the runs, s / sqrt(n), with the runs' own
    SEMs, sqrt(sum sem_i^2) / n, in quadrature: the spread already contains the runs' noise,
    so this errs on the safe side (by at most sqrt(2)), and one run keeps its own SEM."""
    m = np.asarray(means, dtype=float)
    e = np.asarray(sems, dtype=float)
    n = len(m)
    if n == 0:
        return math.nan, math.nan, math.nan
    own = math.sqrt(float(np.sum(e ** 2))) / n
    if n == 1:
        return float(m[0]), own, math.nan
    spread = float(np.std(m, ddof=1))
    return float(m.mean()), math.sqrt(spread ** 2 / n + own ** 2), spread


#: (ratio, mode) variables of the ensemble steady test -> (units, long name)
ENSEMBLE_VARIABLES = {
    "ensemble_trend": ("1", "steady runs' mean curve (two or more packings): change of the "
                            "fitted line across their common window / mean"),
    "ensemble_trend_ci": ("1", "95 % half-width of ensemble_trend (the ensemble test's "
                               "resolution)"),
    "ensemble_p_value": ("1", "p value of the slope of the steady runs' mean curve"),
    "ensemble_steady": ("1", "1 where the steady runs' mean curve passes the steady test "
                             "over their common window, 0 where not, NaN with fewer than two "
                             "steady runs"),
    "ensemble_window": ("m", "common window of the steady runs: latest steady start to "
                             "earliest final depth"),
}
#: the ensemble test's verdict in words, on (ratio, mode): '' steady, 'trend' (the gate
#: refuses the entry), 'no common window' / 'no fit' (no test: the single runs' verdicts
#: stand), 'n/a' fewer than two steady runs
ENSEMBLE_REASON = ("1", "why the steady runs' mean curve failed the steady test (trend: the "
                        "entry is refused with steady.ensemble_gate; no common window, no "
                        "fit: not testable, the entry stands on its runs); steady where it "
                        "passed, n/a with fewer than two steady runs")
#: an entry's cost and set-up, kept where the ensemble gate refuses its value (the runs
#: were run; the inertial number is the set-up's: velocity, D_root, D50 and the sample
#: pressure, not the refused tip pressure)
COSTS = ("wall_seconds", "steps", "particles", "particle_steps_per_s", "D_root", "D50",
         "D_chamber", "velocity", "sector_fraction", "inertial_number")


def ensemble_entry(group, rule=None):
    """ensemble_steady_test on a (ratio, mode) entry's steady runs (run_result dicts, two or
    more): their pressure curves over their common window. Returns {ENSEMBLE_VARIABLES}."""
    r = ensemble_steady_test([series(g["path"]) for g in group],
                             [_value(g, "steady_start_depth") for g in group],
                             [_value(g, "travel") for g in group],
                             _value(group[0], "D_root"), _value(group[0], "D50"), rule)
    return dict(ensemble_trend=r["trend"], ensemble_trend_ci=r["trend_ci"],
                ensemble_p_value=r["p_value"], ensemble_steady=float(r["steady"]),
                ensemble_window=r["window"], ensemble_reason=r["reason"] or "steady")


#: below SteadyRule.ratio_split, an entry planned as an ensemble (several packings) needs
#: at least this many steady members: an ensemble of one has no spread
MIN_ENSEMBLE = 2


def collect(run_paths, rule=None, rtol=1e-6, min_ensemble=MIN_ENSEMBLE):
    """Steady-state results of the sweep on a (ratio, mode) grid, and per run.

    run_paths: run files (growth and/or push); a file listed twice counts once; several
    files at one (ratio, mode) form a seed ensemble. Returns a Dataset with coords
    ``ratio`` (D_root/D50, sorted) and ``mode`` = (growth, push); the variables of
    ``RUN_VARIABLES`` on (ratio, mode) from the steady runs only (NaN where none passed),
    ``n_runs``, ``n_steady``, ``seed_spread_pressure``; dim ``run`` (coord ``run_file``,
    with ``run_ratio``, ``run_mode``, ``run_seed``) with ``steady``, ``steady_reason`` and
    ``PER_RUN``, and ``in_table`` (the run's mean is part of its entry); attribute
    ``run_files``: JSON {"<mode>/<ratio>": [paths]}. Below ``rule.ratio_split`` an entry with
    several runs (packings) needs ``min_ensemble`` steady ones (NaN otherwise: one steady run
    out of three is one packing's answer, not the ensemble's). An entry over two or more
    steady runs is NaN too where their mean curve fails ``ensemble_steady_test`` by a trend
    and ``rule.ensemble_gate`` is set (the default): each run flat within its own
    resolution, the ensemble still rising (its cost columns stay: the runs were run). An
    ensemble with no common window or no fit has no test, and stands on its runs
    (``ensemble_reason`` says which).
    """
    rule_split = (SteadyRule() if rule is None else rule).ratio_split
    gate = (SteadyRule() if rule is None else rule).ensemble_gate
    runs = [read_run_attrs(p, rule) for p in unique_paths(run_paths)]
    ratios = group_values([r["ratio"] for r in runs], rtol)
    shape = (len(ratios), len(MODES))
    data = {n: np.full(shape, np.nan) for n in RUN_VARIABLES}
    n_runs = np.zeros(shape, dtype=np.int64)
    n_steady = np.zeros(shape, dtype=np.int64)
    spread = np.full(shape, np.nan)
    ens = {n: np.full(shape, np.nan) for n in ENSEMBLE_VARIABLES}
    ens_reason = np.full(shape, "n/a", dtype=object)
    groups = {}
    for r in runs:
        i, j = _index(ratios, float(r["ratio"]), rtol), MODES.index(r["mode"])
        groups.setdefault((i, j), []).append(r)
    where = {}
    for (i, j), group in groups.items():
        where[f"{MODES[j]}/{ratios[i]:g}"] = [g["path"] for g in group]
        n_runs[i, j] = len(group)
        ok = [g for g in group if g["steady"]]
        n_steady[i, j] = len(ok)
        if not ok or (ratios[i] < rule_split and len(group) > 1
                      and len(ok) < min(min_ensemble, len(group))):
            continue
        refused = False
        if len(ok) >= 2:
            e = ensemble_entry(ok, rule)
            ens_reason[i, j] = e.pop("ensemble_reason")
            for name, v in e.items():
                ens[name][i, j] = v
            # only a trend refuses: without a common window or a fit there is no test
            refused = gate and ens_reason[i, j] == "trend"
        if not refused:
            for g in ok:
                g["in_table"] = True
        for name, (attr, _, _) in RUN_VARIABLES.items():
            if refused and name not in COSTS:
                continue
            vals = [_value(g, attr) for g in ok]
            if name in ("wall_seconds", "steps"):
                data[name][i, j] = float(np.sum(vals))
            else:
                data[name][i, j] = float(np.mean(vals))
        if refused:
            continue
        for what in ("pressure", "force"):
            m, e, sp = ensemble([_value(g, f"steady_mean_{what}") for g in ok],
                                [_value(g, f"steady_sem_{what}") for g in ok])
            data[f"mean_{what}"][i, j], data[f"sem_{what}"][i, j] = m, e
            if what == "pressure":
                spread[i, j] = sp
    ds = xr.Dataset({n: _variable(n, ("ratio", "mode"), v) for n, v in data.items()},
                    coords={"ratio": ("ratio", ratios, {"units": "1",
                                                        "long_name": "D_root / D50"}),
                            "mode": ("mode", list(MODES), {"units": "1"})})
    ds["n_runs"] = (("ratio", "mode"), n_runs, {"units": "1", "long_name": "run files"})
    ds["n_steady"] = (("ratio", "mode"), n_steady, {
        "units": "1", "long_name": "runs that passed the steady-state test (the entry rests "
                                   "on these only, or on none where the ensemble gate "
                                   "refuses their mean curve)"})
    ds["seed_spread_pressure"] = (("ratio", "mode"), spread, {
        "units": "Pa", "long_name": "standard deviation of the steady runs' means (seeds)"})
    for name, (units, long_name) in ENSEMBLE_VARIABLES.items():
        ds[name] = (("ratio", "mode"), ens[name], {"units": units, "long_name": long_name})
    ds["ensemble_reason"] = (("ratio", "mode"), ens_reason.astype(str),
                             {"units": ENSEMBLE_REASON[0], "long_name": ENSEMBLE_REASON[1]})
    ds = ds.assign_coords(
        run_file=("run", [r["path"] for r in runs], {"units": "1"}),
        run_ratio=("run", np.array([float(r["ratio"]) for r in runs]), {"units": "1"}),
        run_mode=("run", [r["mode"] for r in runs], {"units": "1"}),
        run_seed=("run", np.array([int(r.get("seed", 0)) for r in runs], dtype=np.int64),
                  {"units": "1", "long_name": "sample.seed of the run's packing"}))
    ds["steady"] = ("run", np.array([bool(r["steady"]) for r in runs], dtype=bool),
                    {"units": "1", "long_name": "the run passed the steady-state test"})
    ds["in_table"] = ("run", np.array([bool(r.get("in_table", False)) for r in runs]), {
        "units": "1", "long_name": "the run's mean is part of its (ratio, mode) entry (steady, "
                                   "below the steady rule's ratio_split one of at least two "
                                   "steady packings, and with the ensemble gate one of an "
                                   "ensemble whose mean curve is steady)"})
    ds["steady_reason"] = ("run", [r["steady_reason"] or "steady" for r in runs],
                           {"units": "1",
                            "long_name": "why the test failed (short window, trend)"})
    for name, (key, units, long_name) in PER_RUN.items():
        ds[name] = ("run", np.array([_value(r, key) for r in runs]),
                    {"units": units, "long_name": long_name})
    ds.attrs["run_files"] = json.dumps(where, sort_keys=True)
    return ds


SENSITIVITY = {
    "D_chamber": ("chamber_ratio", "1", "D_chamber / D_root"),
    "velocity": ("velocity", "m s-1", "tip velocity"),
}


def collect_sensitivity(run_paths, by="D_chamber", rule=None, rtol=1e-6):
    """Sensitivity runs (Fig. 5) on one axis.

    by="D_chamber": dim ``chamber_ratio`` = D_chamber / D_root (Fig. 5a);
    by="velocity": dim ``velocity`` [m s-1] (Fig. 5b).
    All runs must share D_root/D50 and mode (the paper: 6.8, growth); attributes ``ratio``,
    ``mode`` and ``by`` record them. Variables as in ``collect`` (less the swept one).
    A file listed twice counts once; two different files at the same value are an error.
    An empty run_paths gives a Dataset with an empty dim.
    """
    if by not in SENSITIVITY:
        raise ValueError(f"by must be one of {sorted(SENSITIVITY)}, got {by!r}")
    dim, units, long_name = SENSITIVITY[by]
    runs = [read_run_attrs(p, rule) for p in unique_paths(run_paths)]
    ratios = group_values([r["ratio"] for r in runs], rtol)
    modes = sorted({r["mode"] for r in runs})
    if len(ratios) > 1 or len(modes) > 1:
        raise ValueError(f"sensitivity runs by {by} mix D_root/D50 {list(ratios)} or modes "
                         f"{modes}: {[r['path'] for r in runs]}")

    def axis(r):
        return _value(r, "D_chamber") / _value(r, "D_root") if by == "D_chamber" \
            else _value(r, "velocity")

    x = group_values([axis(r) for r in runs], rtol)
    names = [n for n in RUN_VARIABLES if n != by]
    data = {n: np.full(len(x), np.nan) for n in names}
    steady = np.zeros(len(x), dtype=bool)
    trend = np.full(len(x), np.nan)
    seen = {}
    for r in runs:
        k = _index(x, axis(r), rtol)
        if k in seen:
            raise ValueError(f"two sensitivity runs at {dim} = {x[k]:g}: {seen[k]} and "
                             f"{r['path']}")
        seen[k] = r["path"]
        for n in names:
            data[n][k] = _value(r, RUN_VARIABLES[n][0])
        steady[k] = r["steady"]
        trend[k] = _value(r, "steady_trend")
    ds = xr.Dataset({n: _variable(n, (dim,), v) for n, v in data.items()},
                    coords={dim: (dim, x, {"units": units, "long_name": long_name})})
    ds["steady"] = ((dim,), steady, {"units": "1", "long_name": "the run passed the steady-state test "
                                                  "(means of unsteady runs are shown open)"})
    ds["steady_trend"] = ((dim,), trend, {"units": "1", "long_name": "relative change of "
                                                     "the fitted line across the window"})
    ds.attrs.update(by=by, ratio=float(ratios[0]) if len(ratios) else math.nan,
                    mode=modes[0] if modes else "",
                    run_files=json.dumps([seen[k] for k in sorted(seen)]))
    return ds
