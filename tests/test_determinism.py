"""Thread determinism and exact restarts."""

import os
import subprocess
import sys

import numba
import numpy as np
import pytest

from rootsweep.dem.system import System, Walls

SCRIPT = r"""
import sys, numpy as np
from rootsweep.dem.system import System, Walls
z = np.load(sys.argv[1])
rng = np.random.default_rng(0)
s = System(z["pos"], z["rad"], walls=Walls(pos=z["walls"].copy()), vel=z["vel"],
           hist_pairs=(z["hi"], z["hj"], z["hh"]), skin=5e-6, time_step=sys.argv[2])
s.walls.servo(1e5)
s.run(int(sys.argv[3]))
import numba
print(numba.get_num_threads(), s.rebuilds, s.state_sha256(), int(s.spectral_state[3]), s.dt)
"""


@pytest.mark.parametrize("time_step,steps", [("gershgorin", 1000), ("spectral", 2500)])
def test_bit_identical_for_1_and_2_threads(dense_frictional, tmp_path, time_step, steps):
    """The same steps (friction, rolling, servo walls, neighbour rebuilds; with the spectral
    step, Lanczos solves that move dt) under NUMBA_NUM_THREADS=1 and =2 in fresh processes
    give the same SHA-256 of the state."""
    d = dense_frictional
    rng = np.random.default_rng(1)
    f = tmp_path / "state.npz"
    np.savez(f, pos=d["pos"], rad=d["rad"], walls=d["walls"],
             vel=rng.normal(scale=0.05, size=d["pos"].shape),
             hi=d["hist"][0], hj=d["hist"][1], hh=d["hist"][2])
    out = {}
    for t in ("1", "2"):
        env = dict(os.environ, NUMBA_NUM_THREADS=t)
        r = subprocess.run([sys.executable, "-c", SCRIPT, str(f), time_step, str(steps)],
                           env=env, check=True, capture_output=True, text=True)
        threads, rebuilds, sha, solves, dt = r.stdout.split()
        assert threads == t
        out[t] = (int(rebuilds), sha, int(solves), dt)
    assert out["1"][0] > 1  # rebuilds happened inside the compared run
    if time_step == "spectral":
        assert out["1"][2] >= 2  # and at least one spectral solve after the first
    assert out["1"] == out["2"]


def test_set_num_threads_in_process(dense_frictional):
    d = dense_frictional
    shas = []
    for t in (1, numba.config.NUMBA_NUM_THREADS):
        numba.set_num_threads(t)
        s = System(d["pos"], d["rad"], walls=Walls(pos=d["walls"].copy()), hist_pairs=d["hist"],
                   omg=np.full(d["pos"].shape, 50.0))
        s.run(300)
        shas.append(s.state_sha256())
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    assert shas[0] == shas[1]


def test_restart_is_bit_identical(dense_frictional):
    """Saving the state (internal order, reference positions of the last build, springs)
    and continuing equals not stopping, bit for bit."""
    d = dense_frictional
    rng = np.random.default_rng(2)
    v = rng.normal(scale=0.05, size=d["pos"].shape)
    a = System(d["pos"], d["rad"], walls=Walls(pos=d["walls"].copy()), vel=v,
               hist_pairs=d["hist"], skin=5e-6)
    a.walls.servo(1e5)
    a.run(400)
    snap = dict(pos=a.pos.copy(), rad=a.rad.copy(), vel=a.vel.copy(), omg=a.omg.copy(),
                ids=a.ids.copy(), pos0=a.pos0.copy(), walls=a.walls.copy(), dt=a.dt,
                hist=a.history_pairs())
    a.run(600)
    b = System(snap["pos"], snap["rad"], walls=snap["walls"], vel=snap["vel"], omg=snap["omg"],
               ids=snap["ids"], pos0=snap["pos0"], dt=snap["dt"], hist_pairs=snap["hist"],
               skin=5e-6)
    b.run(600)
    assert a.rebuilds > 1 and b.rebuilds > 1
    assert b.state_sha256() == a.state_sha256()


ZONE_SCRIPT = r"""
import sys, numpy as np
from rootsweep.dem.intruder import intruder_gap, make_intruder
from rootsweep.dem.system import System, Walls
z = np.load(sys.argv[1])
w = z["walls"].copy()
c = 0.5 * (w[0::2] + w[1::2])
intr = make_intruder(c[:2], c[2], 2e-3, 30.0, w[5] + 0.01)
keep = np.array([intruder_gap(p[0], p[1], p[2], r, intr)[0] > 0 for p, r in zip(z["pos"], z["rad"])])
s = System(z["pos"][keep], z["rad"][keep], walls=Walls(pos=w), intruder=intr)
s.walls.fix()
s.intr[7] = -1.0  # the tip moves down at 1 m/s (push: the shaft too)
s.intr[8] = -1.0
s.set_active_zone(2e-3, 0.01, 0.03, 20)
s.run(1500)
import numba
print(numba.get_num_threads(), s.rebuilds, int(s.frozen.sum()), s.state_sha256())
"""


def test_active_zone_bit_identical_for_1_and_2_threads(dense_frictional, tmp_path):
    """An intruder pushed into the packing with the active zone on (grains freezing and
    waking, pairs of frozen grains skipped): the same state for 1 and 2 threads."""
    d = dense_frictional
    f = tmp_path / "state.npz"
    np.savez(f, pos=d["pos"], rad=d["rad"], walls=d["walls"])
    out = {}
    for t in ("1", "2"):
        env = dict(os.environ, NUMBA_NUM_THREADS=t)
        r = subprocess.run([sys.executable, "-c", ZONE_SCRIPT, str(f)], env=env, check=True,
                           capture_output=True, text=True)
        threads, rebuilds, frozen, sha = r.stdout.split()
        assert threads == t
        out[t] = (int(rebuilds), int(frozen), sha)
    assert out["1"][1] > 0  # some grains are frozen at the end
    assert out["1"] == out["2"]
