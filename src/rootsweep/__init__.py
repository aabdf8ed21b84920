"""rootsweep: DEM study of root-like growth versus pushing in dry granular soil."""

import hashlib
import os
from pathlib import Path

__version__ = "0.1.0"


def _numba_cache_dir():
    """Numba's cache is keyed by each function's own source file only: a kernel that inlines
    a changed function from another module would load stale machine code. So the cache
    lives in a folder named after a hash of every source file of the compiled core, below
    NUMBA_CACHE_DIR (default ~/.cache/rootsweep/numba)."""
    here = Path(__file__).parent
    h = hashlib.sha256()
    for p in sorted(here.glob("dem/*.py")) + sorted(here.glob("scenes/*.py")):
        h.update(p.name.encode())
        h.update(p.read_bytes())
    base = os.environ.get("ROOTSWEEP_NUMBA_CACHE_BASE") or os.environ.get("NUMBA_CACHE_DIR") \
        or os.path.join(os.path.expanduser("~"), ".cache", "rootsweep", "numba")
    os.environ["ROOTSWEEP_NUMBA_CACHE_BASE"] = base  # child processes hash from the same base
    return os.path.join(base, "src-" + h.hexdigest()[:16])


os.environ["NUMBA_CACHE_DIR"] = _numba_cache_dir()
# Threading layer: OpenMP first. With TBB (Numba's first choice when installed) the time of
# the two parallel loops per step grew 30-fold within 20,000 steps of a 2,231-grain packing
# (0.35 s -> 9 s per 2,000 steps, nothing moving), while OpenMP stayed flat at 0.17 s and is
# also 13 % faster on the 20,000-grain bench (7.7 M vs 6.8 M particle-steps/s, same run).
# The results do not depend on the layer (no atomics, fixed reduction order). An explicit
# NUMBA_THREADING_LAYER or _PRIORITY in the environment wins.
if "NUMBA_THREADING_LAYER" not in os.environ:
    os.environ.setdefault("NUMBA_THREADING_LAYER_PRIORITY", "omp tbb workqueue")
try:  # numba imported already: point its config at the same folder
    import sys as _sys
    if "numba" in _sys.modules:
        from numba.core import config as _cfg
        _cfg.CACHE_DIR = os.environ["NUMBA_CACHE_DIR"]
        if "NUMBA_THREADING_LAYER" not in os.environ:
            _cfg.THREADING_LAYER_PRIORITY = os.environ[
                "NUMBA_THREADING_LAYER_PRIORITY"].split()
except Exception:  # pragma: no cover
    pass
