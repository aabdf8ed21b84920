"""Friction and dilatancy angles from a drained triaxial test's records (issue 13).

- peak: phi = asin((R - 1) / (R + 1)) at the largest stress ratio R = sigma1 / sigma3,
  the ratio smoothed over five records (scenes/triaxial.friction_angle);
- critical state: the same formula with R the mean ratio over the last part of the test
  (axial strain in [cs_from, cs_to], default 15-20 %), with the standard error of that mean
  from the records' batch means (statistics of a correlated series: 5 batches);
- dilatancy: sin psi = -(d eps_v / d eps_1) / (2 - d eps_v / d eps_1) (triaxial, compression
  positive), the largest value over the test of the slope fitted over a window of records.
"""

import math

import numpy as np

from ..scenes.triaxial import friction_angle as peak_friction_angle


def angle_of_ratio(ratio):
    """Mobilised friction angle [deg] of a principal stress ratio sigma1 / sigma3."""
    r = np.asarray(ratio, dtype=float)
    return np.degrees(np.arcsin((r - 1.0) / (r + 1.0)))


def critical_state_angle(axial_strain, sigma1, sigma3, cs_from=0.15, cs_to=0.20, batches=5):
    """(phi_cs_deg, standard error [deg], records used) over cs_from <= eps_1 <= cs_to;
    NaN when the test stops before cs_to (it has not reached the window)."""
    e = np.asarray(axial_strain, float)
    ratio = np.asarray(sigma1, float) / np.asarray(sigma3, float)
    sel = (e >= cs_from) & (e <= cs_to * (1 + 1e-9))
    if e.size == 0 or e.max() < cs_to * (1 - 1e-3) or sel.sum() < batches:
        return math.nan, math.nan, int(sel.sum())
    r = ratio[sel]
    phi = float(angle_of_ratio(r.mean()))
    means = np.array([b.mean() for b in np.array_split(r, batches)])
    sem_r = means.std(ddof=1) / math.sqrt(batches)
    # d phi / d R = 1 / ((R + 1) sqrt(R)) [rad]
    rm = r.mean()
    sem = math.degrees(sem_r / ((rm + 1.0) * math.sqrt(rm)))
    return phi, sem, int(sel.sum())


def dilatancy_angle(axial_strain, volumetric_strain, window=9):
    """(psi_max_deg, axial strain where it occurs): the largest dilatancy angle of the
    slope d eps_v / d eps_1 fitted (least squares) over `window` consecutive records."""
    e = np.asarray(axial_strain, float)
    v = np.asarray(volumetric_strain, float)
    if e.size < window:
        return math.nan, math.nan
    best, where = -math.inf, math.nan
    for k in range(e.size - window + 1):
        x = e[k:k + window]
        y = v[k:k + window]
        if np.ptp(x) == 0.0:
            continue
        slope = np.polyfit(x, y, 1)[0]
        s = -slope / (2.0 - slope)
        if s > best:
            best, where = s, float(x.mean())
    if not math.isfinite(best):
        return math.nan, math.nan
    return math.degrees(math.asin(max(-1.0, min(1.0, best)))), where


def angles(records):
    """Peak, critical-state and dilatancy angles of one test's records (a mapping)."""
    phi, k = peak_friction_angle(records["sigma1"], records["sigma3"])
    cs, cs_sem, n_cs = critical_state_angle(records["axial_strain"], records["sigma1"],
                                            records["sigma3"])
    psi, psi_at = dilatancy_angle(records["axial_strain"], records["volumetric_strain"])
    return dict(friction_angle_deg=phi, peak_axial_strain=float(records["axial_strain"][k]),
                critical_state_angle_deg=cs, critical_state_sem_deg=cs_sem,
                critical_state_records=n_cs, dilatancy_angle_deg=psi,
                dilatancy_axial_strain=psi_at)


def size_series(paths, out_path=None):
    """The triaxial_sizes study: per test (dim `test`, variables test_<name>: path,
    boundary, grains, porosity, porosity_target, seed, peak, critical_state, dilatancy,
    wall_seconds) and, per (boundary, target porosity, size) (dim `case`), the mean and
    standard error over its packings (NaN error for one packing). Written to out_path
    (HDF5) if given."""
    import xarray as xr

    from .. import store
    rows = []
    for p in paths:
        with xr.open_dataset(p, engine=store.ENGINE) as ds:
            a = ds.attrs
            rows.append(dict(
                path=str(p), boundary=str(a.get("boundary", "rigid walls")),
                grains=int(a["particles"]), porosity=float(a["porosity"]),
                porosity_target=float(a.get("porosity_target", _packing_target(a))),
                seed=int(a.get("seed", -1)), peak=float(a["friction_angle_deg"]),
                critical_state=float(a["critical_state_angle_deg"]),
                dilatancy=float(a["dilatancy_angle_deg"]),
                wall_seconds=float(a.get("wall_seconds", np.nan))
                + float(a.get("compaction_seconds", 0.0))))
    test = {f"test_{k}": ("test", np.array([r[k] for r in rows]), {"units": _unit(k)})
            for k in rows[0]} if rows else {}
    out = xr.Dataset(test)
    # groups: the same boundary and target porosity, sizes within 25 % of each other
    keys = []
    for r in rows:
        size = _size_class([q["grains"] for q in rows if q["boundary"] == r["boundary"]],
                           r["grains"])
        keys.append((r["boundary"], r["porosity_target"], size))
    uniq = sorted(set(keys))
    agg = {f"{v}_{s}": [] for v in ("peak", "critical_state", "dilatancy", "porosity")
           for s in ("mean", "sem")}
    agg.update(boundary=[], porosity_target=[], grains=[], packings=[])
    for key in uniq:
        idx = [i for i, k in enumerate(keys) if k == key]
        agg["boundary"].append(key[0])
        agg["porosity_target"].append(key[1])
        agg["grains"].append(float(np.mean([rows[i]["grains"] for i in idx])))
        agg["packings"].append(len(idx))
        for v in ("peak", "critical_state", "dilatancy", "porosity"):
            x = np.array([rows[i][v] for i in idx])
            agg[f"{v}_mean"].append(float(np.mean(x)))
            agg[f"{v}_sem"].append(float(np.std(x, ddof=1) / np.sqrt(len(x)))
                                   if len(x) > 1 else np.nan)
    for k, v in agg.items():
        out[k] = ("case", np.array(v), {"units": _unit(k)})
    out.attrs.update(cs_window="axial strain 0.15-0.20", paper_friction_angle_deg=38.1)
    if out_path is not None:
        store.write(out, out_path)
    return out


def _unit(name):
    if name.split("_")[0] in ("peak", "critical", "dilatancy"):
        return "deg"
    return "s" if name == "wall_seconds" else "1"


def _packing_target(attrs):
    import json
    try:
        return float(json.loads(attrs["config"])["sample"]["porosity"])
    except (KeyError, ValueError, TypeError):
        return math.nan


def _size_class(all_sizes, n):
    """The smallest size within 25 % of n (tests of one nominal size share it)."""
    near = [m for m in all_sizes if abs(m - n) <= 0.25 * n]
    return min(near)


def size_table(ds, paper_deg=38.1):
    """The size series as a markdown table (README): boundary, grains, packings, porosity
    reached, peak, critical-state and dilatancy angles (mean +/- standard error over the
    packings), against the paper's angle."""
    def pm(m, e, digits=2):
        return f"{m:.{digits}f}" + (f" +/- {e:.{digits}f}" if np.isfinite(e) else "")
    lines = ["| boundary | target porosity | grains | packings | porosity reached | peak phi "
             "[deg] | critical-state phi, 15-20 % [deg] | largest dilatancy [deg] | paper |",
             "|---|---|---|---|---|---|---|---|---|"]
    order = np.lexsort((ds["grains"].values, ds["porosity_target"].values,
                        ds["boundary"].values))
    for k in order:
        lines.append(
            f"| {ds['boundary'].values[k]} | {float(ds['porosity_target'].values[k]):g} | "
            f"{int(round(float(ds['grains'].values[k]))):,} | "
            f"{int(ds['packings'].values[k])} | "
            f"{pm(ds['porosity_mean'].values[k], ds['porosity_sem'].values[k], 3)} | "
            f"{pm(ds['peak_mean'].values[k], ds['peak_sem'].values[k])} | "
            f"{pm(ds['critical_state_mean'].values[k], ds['critical_state_sem'].values[k])} | "
            f"{pm(ds['dilatancy_mean'].values[k], ds['dilatancy_sem'].values[k], 1)} | "
            f"{paper_deg} |")
    return "\n".join(lines) + "\n"
