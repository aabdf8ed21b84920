"""xarray <-> HDF5 (engine h5netcdf): SI units, provenance attributes, atomic writes.

Every file written here opens with ``xarray.open_dataset(path, engine="h5netcdf")``.
A file is complete or absent: it is written under a temporary name in the same folder and
renamed into place only after the write has succeeded.
"""

import datetime as _dt
import json
import os
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from . import __version__

ENGINE = "h5netcdf"


def git_commit():
    """The commit of the source tree rootsweep runs from ('unknown' outside git)."""
    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(["git", "-C", str(here), "rev-parse", "HEAD"], check=True,
                             capture_output=True, text=True, timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(here), "status", "--porcelain", "--",
                                str(here)], capture_output=True, text=True,
                               timeout=10).stdout.strip()
        return out + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def provenance(config, threads=None, wall_seconds=None, steps=None, particles=None):
    """The provenance attributes every stored dataset carries."""
    import numba
    attrs = {
        "config": json.dumps(config, sort_keys=True, default=_jsonable),
        "rootsweep_version": __version__,
        "git_commit": git_commit(),
        "numba_version": numba.__version__,
        "threads": int(threads if threads is not None else numba.get_num_threads()),
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
    }
    if wall_seconds is not None:
        attrs["wall_seconds"] = float(wall_seconds)
    if steps is not None:
        attrs["steps"] = int(steps)
    if particles is not None:
        attrs["particles"] = int(particles)
    return attrs


def _jsonable(v):
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, np.ndarray):
        return v.tolist()
    return str(v)


def _clean_attrs(attrs):
    out = {}
    for k, v in attrs.items():
        if isinstance(v, (bool, np.bool_)):
            v = int(v)
        elif isinstance(v, (dict, list, tuple)) and not isinstance(v, str):
            v = json.dumps(v, default=_jsonable)
        out[k] = v
    return out


def check_units(ds):
    """Every data variable and coordinate must carry a ``units`` attribute."""
    missing = [n for n in list(ds.data_vars) + list(ds.coords) if "units" not in ds[n].attrs]
    if missing:
        raise ValueError(f"variables without a 'units' attribute: {missing}")


def write(ds, path):
    """Write a Dataset atomically (temporary file in the same folder, then rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    check_units(ds)
    ds = ds.copy()
    ds.attrs = _clean_attrs(ds.attrs)
    for name in ds.variables:
        ds[name].attrs = _clean_attrs(ds[name].attrs)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine=ENGINE, invalid_netcdf=True)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
    return path


def read(path):
    """Open a stored dataset fully into memory (the file is closed afterwards)."""
    with xr.open_dataset(path, engine=ENGINE) as ds:
        return ds.load()
