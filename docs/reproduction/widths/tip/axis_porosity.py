"""The soil along the intruder's axis of a packing before its run: the porosity of the
cylinder of 1 D_root radius about the axis in 1 D_root slices below the tip's start (Monte
Carlo, rootsweep.dem.diagnostics.local_porosity, 100,000 points a slice: +/- 0.0015):

    python docs/reproduction/widths/tip/axis_porosity.py packing1.h5 [packing2.h5 ...]

The packings are not committed (results/packings/ of the worktree that made them); the
numbers it printed are in tip/README.md ("Seed 1 at 40 D_root to the limit")."""
import sys

import numpy as np
import xarray as xr

from rootsweep import packing
from rootsweep.dem.diagnostics import local_porosity
from rootsweep.dem.intruder import I_AX, I_AY, I_R, I_ZTIP

for path in sys.argv[1:]:
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        s = packing.from_dataset(ds.load(), max_overlap=0.75)
    d = 2.0 * s.intr[I_R]
    zt, box = s.intr[I_ZTIP], s.walls.pos
    axis = (s.intr[I_AX], s.intr[I_AY])
    slices = []
    for a in np.arange(0.0, min(10.0, (zt - box[4]) / d - 1.0), 1.0):
        phi, _ = local_porosity(s.pos, s.rad, box, axis, d, zt - (a + 1) * d, zt - a * d,
                                samples=100_000)
        slices.append(f"{a:.0f}-{a + 1:.0f}: {phi:.3f}")
    print(f"{path}: soil {(zt - box[4]) / d:.2f} D_root below the tip;", ", ".join(slices))
