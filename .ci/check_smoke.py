"""Assertions on the smoke workflow's outputs (schema, finiteness, signs). Run by .ci/run."""
import glob
import math
import sys

import numpy as np
import xarray as xr

PROV = ("rootsweep_version", "git_commit", "numba_version", "threads", "config")


def check_units(ds, path):
    for name in list(ds.data_vars) + list(ds.coords):
        assert "units" in ds[name].attrs, f"{path}: variable {name} has no units"


def main():
    runs = sorted(glob.glob("results/runs/*.h5"))
    assert len(runs) >= 10, f"only {len(runs)} run files"
    for p in runs:
        with xr.open_dataset(p, engine="h5netcdf") as ds:
            check_units(ds, p)
            for k in PROV + ("mode", "ratio", "steady_mean_pressure", "steady_sem_pressure",
                             "wall_seconds", "particle_steps_per_s", "inertial_number"):
                assert k in ds.attrs, f"{p}: attribute {k} missing"
            assert np.all(np.isfinite(ds["pressure"].values)), f"{p}: non-finite pressure"
            assert ds.attrs["steady_mean_pressure"] > 0, f"{p}: steady pressure <= 0"
            assert ds.attrs["steady_sem_pressure"] >= 0
            assert np.all(np.diff(ds["depth"].values) > 0), f"{p}: depth not increasing"
            assert np.all(ds["tip_contact_force"].values >= 0)
    for p in sorted(glob.glob("results/packings/*.h5")):
        with xr.open_dataset(p, engine="h5netcdf") as ds:
            check_units(ds, p)
            assert 0.26 < ds.attrs["porosity"] < 0.6
            assert np.all(np.abs(ds["wall_stress"].values / 1e5 - 1) < 0.03), p
    with xr.open_dataset("results/analysis/sweep.h5", engine="h5netcdf") as ds:
        check_units(ds, "sweep.h5")
        assert set(ds["mode"].values) >= {"growth", "push"}
        f = ds["mean_force"].sel(mode="growth").values
        assert np.all(np.isfinite(f)) and np.all(f > 0), "growth forces must be finite, > 0"
        assert math.isfinite(ds.attrs["fit_small_slope"]) and math.isfinite(ds.attrs["fit_large_slope"])
    with xr.open_dataset("results/analysis/speed_vs_error.h5", engine="h5netcdf") as ds:
        check_units(ds, "speed_vs_error.h5")
        assert (ds["role"].values == "reference").sum() >= 1
        assert np.all(np.isfinite(ds["relative_error"].values))
        lev = ds["lever"].values
        assert "refinement" in lev and "active_zone" in lev, "levers missing from the smoke"
        az = ds["frozen_fraction"].values[lev == "active_zone"]
        # a tip of 3 D50 in a 7 D50 chamber moves every grain; the thin tip leaves most still
        assert az.max() > 0, "the active zone froze no grain in any run"
        n, ratio, role = ds["particles"].values, ds["ratio"].values, ds["role"].values
        for k in np.flatnonzero(lev == "refinement"):
            ref = n[(role == "reference") & (ratio == ratio[k])]
            assert n[k] < ref.min(), f"the refined packing at {ratio[k]} is not smaller"
    for fig in glob.glob("results/figures/*.png"):
        assert open(fig, "rb").read(8) == b"\x89PNG\r\n\x1a\n", fig
    assert len(glob.glob("results/figures/*.png")) >= 6
    text = open("results/report.md").read()
    assert "| quantity | paper | ours | agreement |" in text and "Speed against error" in text
    print(f"smoke outputs OK: {len(runs)} runs")


if __name__ == "__main__":
    sys.exit(main())
