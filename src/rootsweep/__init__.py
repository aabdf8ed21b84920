"""rootsweep: DEM study of root-like growth versus pushing in dry granular soil.

Importing the package changes nothing outside it: the Numba settings of the compiled core
(its cache folder and threading layer) are made in ``rootsweep.dem`` as it loads, on Numba's
own configuration, not in the environment (``configure_numba``)."""

import hashlib
import os
from pathlib import Path

__version__ = "0.1.0"

#: Numba's threading layers in the order the core asks for them (unless the environment
#: names a layer or an order). With TBB (Numba's first choice when installed) the time of
#: the two parallel loops per step grew 30-fold within 20,000 steps of a 2,231-grain packing
#: (0.35 s -> 9 s per 2,000 steps, nothing moving), while OpenMP stayed flat at 0.17 s and
#: is also 13 % faster on the 20,000-grain bench (7.7 M vs 6.8 M particle-steps/s, same run).
#: The results do not depend on the layer (no atomics, fixed reduction order).
THREADING_LAYER_PRIORITY = ("omp", "tbb", "workqueue")


def numba_cache_dir():
    """Numba's cache is keyed by each function's own source file only: a kernel that inlines
    a changed function from another module would load stale machine code. So the cache
    lives in a folder named after a hash of every source file of the compiled core, below
    NUMBA_CACHE_DIR (default ~/.cache/rootsweep/numba)."""
    here = Path(__file__).parent
    h = hashlib.sha256()
    for p in sorted(here.glob("dem/*.py")) + sorted(here.glob("scenes/*.py")):
        h.update(p.name.encode())
        h.update(p.read_bytes())
    base = os.environ.get("NUMBA_CACHE_DIR") \
        or os.path.join(os.path.expanduser("~"), ".cache", "rootsweep", "numba")
    return os.path.join(base, "src-" + h.hexdigest()[:16])


def configure_numba():
    """Point Numba's configuration (numba.core.config) at the core's cache folder and
    threading-layer order; called by rootsweep.dem before its kernels are defined (the cache
    folder is read when a cached function is decorated). os.environ is left as it is."""
    from numba.core import config as cfg
    cfg.CACHE_DIR = numba_cache_dir()
    if "NUMBA_THREADING_LAYER" not in os.environ \
            and "NUMBA_THREADING_LAYER_PRIORITY" not in os.environ:
        cfg.THREADING_LAYER_PRIORITY = list(THREADING_LAYER_PRIORITY)
