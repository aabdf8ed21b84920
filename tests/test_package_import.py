"""Importing rootsweep leaves the process environment alone; the core's Numba settings are
made on Numba's own configuration (cache folder keyed by the core's sources, OpenMP first)."""

import json
import os
import subprocess
import sys

PROBE = """
import json, os
before = dict(os.environ)
import rootsweep, rootsweep.dem, rootsweep.cli, rootsweep.scenes.penetration
from numba.core import config
from rootsweep.dem.simulate import advance
print(json.dumps(dict(changed=sorted(k for k in set(before) | set(os.environ)
                                     if before.get(k) != os.environ.get(k)),
                      cache=config.CACHE_DIR, expected=rootsweep.numba_cache_dir(),
                      layers=list(config.THREADING_LAYER_PRIORITY),
                      locator=type(advance._cache._cache_path).__name__,
                      path=advance._cache._cache_path)))
"""


def _probe(**env):
    e = {k: v for k, v in os.environ.items()
         if k not in ("NUMBA_THREADING_LAYER", "NUMBA_THREADING_LAYER_PRIORITY")}
    e.update(env)
    out = subprocess.run([sys.executable, "-c", PROBE], env=e, capture_output=True, text=True,
                         check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_import_changes_no_environment_variable(tmp_path):
    r = _probe(NUMBA_CACHE_DIR=str(tmp_path))
    assert r["changed"] == []
    # the cache folder: below NUMBA_CACHE_DIR, named after the core's sources, and the
    # compiled loop's cache really lives there
    assert r["cache"] == r["expected"] and r["cache"].startswith(str(tmp_path) + os.sep)
    assert os.path.basename(r["cache"]).startswith("src-")
    assert r["path"].startswith(r["cache"])
    assert r["layers"] == ["omp", "tbb", "workqueue"]


def test_an_explicit_threading_order_wins(tmp_path):
    r = _probe(NUMBA_CACHE_DIR=str(tmp_path), NUMBA_THREADING_LAYER_PRIORITY="workqueue omp tbb")
    assert r["layers"] == ["workqueue", "omp", "tbb"] and r["changed"] == []
