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
