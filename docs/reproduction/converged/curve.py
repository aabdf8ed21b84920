"""Pressure against depth / D_root of run files, to look at every curve before trusting its mean:

    python docs/reproduction/converged/curve.py out.png run1.h5 [run2.h5 ...]

prints each run's stop reason, steps, largest overlap [R] and soil porosity within 1 D_root."""
import sys
from pathlib import Path
import matplotlib; matplotlib.use("Agg")
import matplotlib.pyplot as plt
import xarray as xr

out, files = sys.argv[1], sys.argv[2:]
fig, ax = plt.subplots(figsize=(7, 4.2))
for f in files:
    ds = xr.open_dataset(f, engine="h5netcdf")
    droot = ds.attrs["D_root"]
    d = ds["depth"].values / droot
    name = f.split("/")[-1].replace("_v1_analytic_sp0.8_m1.h5", "")
    soil = ds.attrs.get("soil_porosity_near")
    # the folder and the soil within 1 D_root: runs of one name from several series apart
    label = f"{Path(f).parent.parent.name}/{Path(f).parent.name}/{name}" + (f", soil {float(soil):.3f}" if soil is not None else "")
    ax.plot(d, ds["pressure"].values / 1e6, lw=1, label=label)
    print(f, ds.attrs["stop_reason"], ds.attrs["steps"], float(ds["max_overlap"].max()), ds.attrs.get("soil_porosity_near"))
ax.set_xlabel("depth / D_root"); ax.set_ylabel("pressure (MPa)"); ax.legend(fontsize=7); ax.grid(alpha=.3)
fig.tight_layout(); fig.savefig(out, dpi=120)
