"""Shared fixtures: small compacted packings, built once per test session."""

import numpy as np
import pytest

from rootsweep.dem.system import ContactLaw, System, Walls
from rootsweep.scenes.cloud import lattice_cloud, uniform_radii
from rootsweep.scenes.compaction import equilibrate

R50 = 0.5e-3  # median radius used by the tests [m]


def compacted(n, seed, phi_c_deg=0.0, pressure=1e5, unbalanced_tol=0.05):
    rng = np.random.default_rng(seed)
    rad = uniform_radii(n, 2 * R50, 0.3, rng)
    pos, side = lattice_cloud(rad, rng)
    s = System(pos, rad, law=ContactLaw(phi_c_deg=phi_c_deg), walls=Walls.box(0.0, side))
    equilibrate(s, pressure, unbalanced_tol=unbalanced_tol)
    return s


@pytest.fixture(scope="session")
def dense_frictionless():
    """600 grains compacted without friction to 1 MPa (positions, radii, walls).

    Frictionless packings at 100 kPa are barely jammed (porosity ~0.42 in so small a box,
    many rattlers) and can creep and "melt" when undamped; at 1 MPa the packing is a stable
    jammed state, which the energy test needs. The servo's end state is then relaxed with
    damping between the walls held where they are, to a static equilibrium (unbalanced
    force below 1e-4): the undamped tests start from a local energy minimum, not from a
    state the servo left still rearranging (such a state may creep and collapse when
    undamped, whatever the time step: measured on one realization, 24 % energy drift at
    0.5 x the spectral step from the unrelaxed state)."""
    from rootsweep.dem import diagnostics as dg
    s = compacted(600, seed=3, pressure=1e6, unbalanced_tol=0.01)
    r = System(s.by_id("pos"), s.by_id("rad"), law=ContactLaw(phi_c_deg=0.0),
               walls=Walls(pos=s.walls.pos.copy()))
    for _ in range(200):
        r.run(1000)
        if dg.unbalanced_force_ratio(r) < 1e-4:
            break
    else:
        raise RuntimeError("dense_frictionless: no static equilibrium in 200,000 steps")
    return r.by_id("pos"), r.by_id("rad"), r.walls.pos.copy()


@pytest.fixture(scope="session")
def dense_frictional():
    """About 1500 grains at 100 kPa with the Table I law (friction and rolling)."""
    s = compacted(1500, seed=5)
    s2 = System(s.by_id("pos"), s.by_id("rad"), law=ContactLaw(), walls=s.walls.copy())
    equilibrate(s2, 1e5, unbalanced_tol=0.05)
    i, j, h = s2.history_pairs()
    return dict(pos=s2.by_id("pos"), rad=s2.by_id("rad"), walls=s2.walls.pos.copy(),
                vel=s2.by_id("vel"), omg=s2.by_id("omg"), hist=(i, j, h))
