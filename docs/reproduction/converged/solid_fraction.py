"""Solid fraction in rings about the intruder's shaft of compacted packings (full or quarter
chamber), over 10-90 % of the height: the README's quarter-chamber table.

    python docs/reproduction/converged/solid_fraction.py results/packings/intruder_r6.8_c136_q.h5 \
        results/packings/intruder_r6.8_c136.h5

A ring R + a to R + b D50 off the axis (R the shaft's radius); a quarter's axis lies on its
x_min, y_min edge and its rings are quarter rings. The packings are not committed (10-30 MB):
produce them with `snakemake -j2 results/packings/intruder_r6.8_c136_q.h5 --configfile
config/converged.yaml`."""

import json
import math
import sys

import numpy as np
import xarray as xr

RINGS_D50 = ((0, 2), (2, 4), (4, 8))


def ring_solid_fractions(path):
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        pos, rad, wp = ds["position"].values, ds["radius"].values, ds["wall_position"].values
        smp = json.loads(ds.attrs["config"])["sample"]
    d50 = smp["D50"]
    quarter = smp.get("sector", "full") == "quarter"
    ax = (wp[0], wp[2]) if quarter else (0.5 * (wp[0] + wp[1]), 0.5 * (wp[2] + wp[3]))
    rho = np.hypot(pos[:, 0] - ax[0], pos[:, 1] - ax[1]) / d50
    r = 0.5 * smp["intruder"]["ratio"]
    lo, hi = wp[4] + 0.1 * (wp[5] - wp[4]), wp[4] + 0.9 * (wp[5] - wp[4])
    band = (pos[:, 2] > lo) & (pos[:, 2] < hi)
    out = []
    for a, b in RINGS_D50:
        m = band & (rho >= r + a) & (rho < r + b)
        area = math.pi * ((r + b) ** 2 - (r + a) ** 2) * d50 ** 2 * (0.25 if quarter else 1.0)
        out.append(float(np.sum(4.0 / 3.0 * math.pi * rad[m] ** 3) / (area * (hi - lo))))
    return out


if __name__ == "__main__":
    for p in sys.argv[1:]:
        f = ring_solid_fractions(p)
        print(p, "; ".join(f"R+{a}-{b} D50: {v:.3f}" for (a, b), v in zip(RINGS_D50, f)))
