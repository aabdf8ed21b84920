"""Neighbour search against brute force; contact history across rebuilds and re-sorts;
action = reaction."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from rootsweep.dem import diagnostics as dg
from rootsweep.dem.cell_list import brute_force_pairs
from rootsweep.dem.system import ContactLaw, System, Walls

R = 0.5e-3


def pair_set(ids_i, ids_j):
    return {(min(a, b), max(a, b)) for a, b in zip(ids_i.tolist(), ids_j.tolist())}


def listed_pairs(s):
    pi = np.repeat(np.arange(s.n), np.diff(s.row))
    return pair_set(s.ids[pi], s.ids[s.pj])


@settings(max_examples=25, deadline=None, derandomize=True)
@given(n=st.integers(2, 300), spread=st.floats(0.0, 0.6), density=st.floats(0.05, 0.6),
       skin=st.floats(0.01, 0.5), seed=st.integers(0, 2 ** 31))
def test_pair_list_equals_brute_force(n, spread, density, skin, seed):
    """Random polydisperse clouds (overlaps allowed), any packing density and skin: the cell
    list finds exactly the pairs with gap < skin that an O(N^2) search finds."""
    rng = np.random.default_rng(seed)
    rad = R * rng.uniform(1 - spread, 1 + spread, n)
    side = (np.sum(4 / 3 * np.pi * rad ** 3) / density) ** (1 / 3)
    pos = rng.uniform(0, side, (n, 3))
    s = System(pos, rad, law=ContactLaw(phi_c_deg=0.0, eta_r=0.0), skin=skin * R, dt=1e-9,
               max_overlap=0.99)
    bi, bj = brute_force_pairs(pos, rad, skin * R)
    assert listed_pairs(s) == pair_set(bi, bj)


def test_contact_set_after_many_rebuilds():
    """A hot frictionless gas of polydisperse grains (wide PSD: radius ratio 4) in a box,
    thousands of steps and many rebuilds and re-sorts: every touching pair is in the list."""
    rng = np.random.default_rng(7)
    n = 400
    rad = R * rng.uniform(0.4, 1.6, n)
    side = 14 * R * 2
    pos = rng.uniform(2 * R, side - 2 * R, (n, 3))
    keep = np.ones(n, bool)
    # drop initial deep overlaps
    bi, bj = brute_force_pairs(pos, rad, -0.02 * R)
    keep[bj] = False
    pos, rad = pos[keep], rad[keep]
    vel = rng.normal(scale=0.5, size=pos.shape)
    s = System(pos, rad, law=ContactLaw(phi_c_deg=0.0, eta_r=0.0), walls=Walls.box(0, side),
               damping=0.0, vel=vel, skin=0.1 * R, coordination=4.0, max_overlap=0.5)
    for _ in range(20):
        s.run(250)
        bi, bj = brute_force_pairs(s.pos, s.rad, 0.0)
        touching = pair_set(s.ids[bi], s.ids[bj])
        assert touching <= listed_pairs(s)
        c = dg.contact_table(s)
        assert pair_set(c["i"], c["j"]) == touching
    assert s.rebuilds > 50


def sheared_pair(skin):
    """Sphere 0 held, sphere 1 carried tangentially over it at constant velocity (infinite
    mass), pressed by an overlap: the shear spring grows by Ks v dt each step."""
    delta = 1e-3 * R
    pos = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 2 * R - delta],
                    [5 * R, 0, 0], [-5 * R, 0, 0], [0, 5 * R, 0]])  # bystanders
    vel = np.zeros((5, 3))
    vel[1, 0] = 1e-3
    s = System(pos, [R] * 5, damping=0.0, vel=vel, skin=skin, dt=1e-8)
    s.inv_m[:] = 0.0
    s.inv_i[:] = 0.0
    return s


def shear_of(s):
    c = dg.contact_table(s)
    k = np.flatnonzero((np.minimum(c["i"], c["j"]) == 0) & (np.maximum(c["i"], c["j"]) == 1))
    sign = 1.0 if c["i"][k[0]] == 0 else -1.0  # stored as the force on the higher index
    return sign * c["shear_force"][k[0]]


def test_history_survives_forced_rebuilds_and_resorts():
    ref = sheared_pair(skin=0.5 * R)
    test = sheared_pair(skin=0.5 * R)
    orders = set()
    for step in range(300):
        ref.run(1)
        test.run(1)
        if step % 3 == 0:
            # scramble the particle order, then rebuild: the history must follow the grains
            perm = np.random.default_rng(step).permutation(test.n)
            for name in ("pos", "vel", "omg", "rad", "inv_m", "inv_i", "ids", "frc", "trq",
                         "pos0"):
                setattr(test, name, np.ascontiguousarray(getattr(test, name)[perm]))
            inv = np.empty(test.n, dtype=np.int64)
            inv[perm] = np.arange(test.n)
            test.row, test.pj, test.hist = _permute_list(test.row, test.pj, test.hist, inv)
            test.rebuild()
            orders.add(tuple(test.ids))
        np.testing.assert_allclose(shear_of(test), shear_of(ref), rtol=1e-12, atol=0)
    fs = np.linalg.norm(shear_of(ref))
    ks = 0.3 * 5e8 * R
    assert fs == pytest.approx(ks * 1e-3 * 300 * 1e-8, rel=1e-3)  # Ks * v * t, continuous
    assert len(orders) > 1


def _permute_list(row, pj, hist, inv):
    """The half list of a relabelled system (what a re-sort does), for the test above."""
    n = len(row) - 1
    pi = np.repeat(np.arange(n), np.diff(row))
    a, b = inv[pi], inv[pj]
    h = hist.copy()
    swap = a > b
    a, b = np.where(swap, b, a), np.where(swap, a, b)
    h[swap] *= -1.0
    order = np.lexsort((b, a))
    a, b, h = a[order], b[order], h[order]
    new_row = np.zeros(n + 1, dtype=np.int64)
    np.add.at(new_row, a + 1, 1)
    return np.cumsum(new_row), b.astype(np.int64), np.ascontiguousarray(h)


def test_rebuild_every_step_matches_no_rebuild(dense_frictional):
    """Frictional packing with rolling: rebuilding and re-sorting every 10 steps gives the
    same trajectory as the normal schedule (up to summation order)."""
    d = dense_frictional
    rng = np.random.default_rng(3)
    v = rng.normal(scale=0.01, size=d["pos"].shape)
    a = System(d["pos"], d["rad"], walls=Walls(pos=d["walls"].copy()), vel=v,
               hist_pairs=d["hist"])
    b = System(d["pos"], d["rad"], walls=Walls(pos=d["walls"].copy()), vel=v,
               hist_pairs=d["hist"])
    for _ in range(50):
        a.run(10)
        b.run(10)
        b.rebuild()
    np.testing.assert_allclose(b.by_id("pos"), a.by_id("pos"), rtol=0, atol=1e-13)
    np.testing.assert_allclose(b.by_id("omg"), a.by_id("omg"), rtol=1e-7,
                               atol=1e-9 * np.abs(a.omg).max())


def test_action_equals_reaction():
    """An isolated overlapping cluster with random velocities and spins, full law, no
    damping: the forces sum to zero (1e-10 of the summed magnitudes), and the total angular
    momentum sum m x_{n+1} x v_{n+1/2} + I w_{n+1/2} is conserved, which holds only if
    every torque balances its force's moment (contact point, lever arms, rolling pair)."""
    rng = np.random.default_rng(11)
    g = np.stack(np.meshgrid(*[np.arange(6)] * 3), -1).reshape(-1, 3)
    n = len(g)
    rad = R * rng.uniform(0.9, 1.1, n)
    pos = 1.9 * R * g + rng.uniform(-0.05, 0.05, (n, 3)) * R  # overlaps up to ~0.4 R
    s = System(pos, rad, vel=rng.normal(scale=0.05, size=(n, 3)), damping=0.0,
               omg=rng.normal(scale=100.0, size=(n, 3)), dt=1e-9, max_overlap=0.99)

    def angular_momentum(sy):
        m = 1.0 / sy.inv_m
        inertia = 1.0 / sy.inv_i
        return (np.cross(sy.pos, sy.vel) * m[:, None]).sum(0) + \
            (sy.omg * inertia[:, None]).sum(0)

    s.run(1)
    l0 = angular_momentum(s)
    scale_l = np.abs(np.cross(s.pos, s.vel) / s.inv_m[:, None]).sum() + \
        np.abs(s.omg / s.inv_i[:, None]).sum()
    for _ in range(5):
        s.run(20)
        c = dg.contact_table(s)
        scale = np.abs(c["force"]).sum()
        assert scale > 0
        assert np.abs(s.frc.sum(axis=0)).max() <= 1e-10 * scale
    assert np.abs(angular_momentum(s) - l0).max() <= 1e-10 * scale_l


def test_rebuild_stops_on_a_contact_the_list_missed_even_without_springs():
    """Two frictionless, non-rolling grains (no springs are ever stored for them) farther
    apart than the skin are not listed; one is then put into contact with the other without
    a rebuild, as a grain moving more than the skin in one step would be. The rebuild must
    stop: the pair touched and was never computed. (Counting carried springs alone, as the
    check did before, passes this case silently: 0 of 0 springs carried.)"""
    from rootsweep.dem.system import InstabilityError
    law = ContactLaw(phi_c_deg=0.0, eta_r=0.0)
    assert not law.rolling and law.tan_phi == 0.0
    pos = np.array([[0.0, 0.0, 0.0], [3.0 * R, 0.0, 0.0]])
    s = System(pos, [R, R], law=law, damping=0.0, skin=0.2 * R)
    assert s.pj.size == 0  # 1 R apart, beyond the skin
    j = int(np.flatnonzero(s.ids == 1)[0])
    i = int(np.flatnonzero(s.ids == 0)[0])
    s.pos[j] = s.pos[i] + np.array([1.9 * R, 0.0, 0.0])  # overlapping by 0.1 R
    with pytest.raises(InstabilityError, match="missing from the neighbour list"):
        s.rebuild()
    # a rebuild after a legitimate step (nothing moved) passes
    s2 = System(pos, [R, R], law=law, damping=0.0, skin=0.2 * R)
    s2.rebuild()
