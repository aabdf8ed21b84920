"""Compile every Numba kernel into the cache with a tiny scene (seconds once compiled).

Used by the workflow's first rule, so that parallel simulation jobs only read the cache."""

import copy
import time

from .. import config as cfgmod
from .. import packing
from .penetration import penetrate
from .sample import compact
from .periodic_triaxial import compact_periodic, run_triaxial_periodic
from .triaxial import run_triaxial


def warm_up(log=None):
    t0 = time.perf_counter()
    cfg = cfgmod.validate({"sample": {"D_chamber": 0.006, "porosity": 0.55, "porosity_tol": 0.1,
                                      "intruder": {"ratio": 2.0},
                                      "compaction": {"chunk": 200}}})
    smp = cfg["sample"]
    s, _ = compact(smp)
    ds = packing.to_dataset(s, {"D50": smp["D50"], "D_chamber": smp["D_chamber"]})
    for rep in ("analytic", "sphere_chain"):
        for mode in ("growth", "push"):
            sy = packing.from_dataset(ds)
            penetrate(sy, smp["D50"], mode, 1.0, 50 * sy.dt, record_every=20,
                      representation=rep)
    plain = copy.deepcopy(smp)
    plain["intruder"] = None
    s, _ = compact(plain)
    run_triaxial(s, smp["pressure"], smp["D50"], 1e-2, 1e-4, 50)
    loose = dict(plain, porosity=0.5, unbalanced_tol=0.05)
    s, _ = compact_periodic(loose, 150)
    run_triaxial_periodic(s, smp["pressure"], smp["D50"], 1e-2, 1e-4, 50)
    if log is not None:
        print(f"numba kernels compiled or loaded in {time.perf_counter() - t0:.1f} s", file=log)
