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
            for k in PROV + ("mode", "ratio", "stop_reason", "max_travel", "seed",
                             "wall_seconds", "particle_steps_per_s", "inertial_number"):
                assert k in ds.attrs, f"{p}: attribute {k} missing"
            # raw series only: the steady verdict is the analysis'
            assert not any(k.startswith("steady_") for k in ds.attrs), f"{p}: steady attrs"
            assert ds.attrs["stop_reason"] in ("steady", "max_travel")
            assert ds["depth"].values[-1] <= ds.attrs["max_travel"] * (1 + 1e-9) + \
                ds.attrs["velocity"] * ds.attrs["dt"] * 200, f"{p}: travelled past max_travel"
            assert np.all(np.isfinite(ds["pressure"].values)), f"{p}: non-finite pressure"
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
        n_ok = ds["n_steady"].sel(mode="growth").values
        # an entry is a steady mean (finite, > 0) or, where no run passed, NaN
        assert np.all((n_ok > 0) == np.isfinite(f)) and np.all(f[n_ok > 0] > 0), \
            "growth entries must be steady means or NaN"
        assert ds.sizes["run"] == len(set(ds["run_file"].values)) >= 10
        assert set(ds["steady_reason"].values) <= {"steady", "short window", "trend",
                                                    "short window, trend"}
        # seed ensembles below D_root/D50 = 1
        small = ds["run_ratio"].values < 1.0
        assert len(set(ds["run_seed"].values[small])) >= 2, "no seed ensemble below 1"
        assert ds.attrs["runs_total"] == ds.sizes["run"]
        unsteady = int((~ds["steady"].values.astype(bool)).sum())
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
    assert "## Steady state of every run" in text
    assert (text.count("**not steady**") == unsteady), "unsteady runs not marked in the report"
    print(f"smoke outputs OK: {len(runs)} runs, {unsteady} of them not steady (marked)")


if __name__ == "__main__":
    sys.exit(main())
