"""Drained triaxial compression of a compacted sample: the soil's internal friction angle.

The four lateral walls keep sigma3 (servo), the two axial walls approach each other at a
constant axial strain rate chosen from the inertial number I = rate D50 sqrt(rho / sigma3)
(quasi-static for I <= 1e-3). The peak friction angle is phi = asin((s1 - s3) / (s1 + s3))
at the peak of the stress ratio s1/s3, the ratio being smoothed over five records (a
running mean) so that a single-record fluctuation does not count as the peak.
"""

import math
import time

import numpy as np

from ..dem import diagnostics as dg
from ..dem.walls import FIXED


def friction_angle(sigma1, sigma3, window=5):
    """(phi_peak_deg, index of the peak) from recorded principal stresses."""
    ratio = np.asarray(sigma1) / np.asarray(sigma3)
    w = min(window, len(ratio))
    smooth = np.convolve(ratio, np.ones(w) / w, mode="same") if w > 1 else ratio
    k = int(np.argmax(smooth))
    r = smooth[k]
    return math.degrees(math.asin((r - 1.0) / (r + 1.0))), k


def run_triaxial(system, sigma3, d50, inertial_number=1e-3, max_axial_strain=0.12,
                 record_every=500, progress=None):
    """Run the test on a System (modified in place). Returns a dict of records and results."""
    s = system
    t0 = time.perf_counter()
    w = s.walls
    for k in range(4):
        w.mode[k] = 1  # SERVO
        w.target[k] = sigma3
    rate = inertial_number / (d50 * math.sqrt(s.density / sigma3))
    lz0 = w.pos[5] - w.pos[4]
    v = 0.5 * rate * lz0
    w.mode[4] = w.mode[5] = FIXED
    w.vel[4], w.vel[5] = v, -v
    vol0 = dg.box_volume(w.pos)
    rec = {k: [] for k in ("axial_strain", "volumetric_strain", "sigma1", "sigma3", "steps")}
    while True:
        s.run(record_every)
        lz = w.pos[5] - w.pos[4]
        sig = dg.wall_stresses(s)
        rec["axial_strain"].append((lz0 - lz) / lz0)
        rec["volumetric_strain"].append((vol0 - dg.box_volume(w.pos)) / vol0)
        rec["sigma1"].append(0.5 * (sig[4] + sig[5]))
        rec["sigma3"].append(float(np.mean(sig[:4])))
        rec["steps"].append(s.steps)
        if progress is not None:
            progress(s, rec)
        if rec["axial_strain"][-1] >= max_axial_strain:
            break
    rec = {k: np.asarray(v) for k, v in rec.items()}
    phi, k = friction_angle(rec["sigma1"], rec["sigma3"])
    return dict(records=rec, friction_angle_deg=phi, peak_index=k,
                peak_axial_strain=float(rec["axial_strain"][k]), strain_rate=rate,
                inertial_number=inertial_number, wall_seconds=time.perf_counter() - t0)
