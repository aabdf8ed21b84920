"""Hard case: 100,000 steps of a small frictional packing under cyclic wall loading, with
many neighbour rebuilds and re-sorts: the contact set never drifts from brute force and the
springs are carried through every rebuild (a lost touching pair would stop the run)."""

import numpy as np

from rootsweep.dem import diagnostics as dg
from rootsweep.dem.cell_list import brute_force_pairs
from rootsweep.dem.system import ContactLaw, System

from conftest import compacted


def contacts_by_id(s):
    c = dg.contact_table(s)
    out = {}
    for i, j, fs in zip(c["i"], c["j"], c["shear_force"]):
        key = (min(i, j), max(i, j))
        out[key] = fs if i < j else -fs
    return out


def test_long_run_with_many_rebuilds():
    base = compacted(300, seed=11)
    s = System(base.by_id("pos"), base.by_id("rad"), law=ContactLaw(),
               walls=base.walls.copy(), skin=0.05e-3)
    s.walls.servo(1e5)
    rebuilds0 = s.rebuilds
    mu = np.tan(np.radians(19.0))
    for cycle in range(10):
        s.walls.target[:] = 1.6e5 if cycle % 2 == 0 else 0.6e5  # load, unload
        s.run(10_000)
        # contact set = brute force
        bi, bj = brute_force_pairs(s.pos, s.rad, 0.0)
        brute = {(min(a, b), max(a, b)) for a, b in zip(s.ids[bi], s.ids[bj])}
        table = contacts_by_id(s)
        assert set(table) == brute
        # Coulomb cap on the stored springs (capped with the normal force of the last step:
        # checked against the current one where it is not vanishing, 2 % allowed for the drift)
        c = dg.contact_table(s)
        fs = np.linalg.norm(c["shear_force"], axis=1)
        fn = c["normal_force"]
        firm = fn > 0.05 * fn.mean()
        assert np.all(fs[firm] <= 1.02 * mu * fn[firm])
        # a forced rebuild with a re-sort carries every spring unchanged
        s.rebuild()
        after = contacts_by_id(s)
        assert set(after) == set(table)
        for k, v in table.items():
            np.testing.assert_array_equal(after[k], v)
    assert s.steps == 100_000
    assert s.rebuilds - rebuilds0 > 20  # measured 32 and 40+ on two builds (last-bit wall Kn)
    assert np.all(np.isfinite(s.pos)) and np.all(np.isfinite(s.omg))
