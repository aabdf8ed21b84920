"""The intruder: exact contact geometry, growth vs push kinematics, force bookkeeping."""

import math

import numpy as np
import pytest
from hypothesis import example, given, settings, strategies as st
from scipy.spatial import cKDTree

from rootsweep.dem.intruder import (A_SHAFT_FX, A_TIP_FX, I_VSHAFT, I_VTIP, NACC,
                                    intruder_contacts, intruder_gap, make_intruder)
from rootsweep.dem.system import ContactLaw, System

R_ROOT = 1.0e-3
ALPHA = 30.0
INTR = make_intruder((0.0, 0.0), 0.0, 2 * R_ROOT, ALPHA, 8e-3)


def surface_samples(n_theta=1440, n_cone=400, n_shaft=1200):
    """Dense points on the flank (apex to rim) and the shaft (rim to top)."""
    t = math.tan(math.radians(ALPHA))
    h = R_ROOT / t
    th = np.linspace(0, 2 * np.pi, n_theta, endpoint=False)
    zc = np.linspace(0, h, n_cone)
    zs = np.linspace(h, 8e-3, n_shaft)
    pts = []
    for z in zc:
        r = z * t
        pts.append(np.stack([r * np.cos(th), r * np.sin(th), np.full_like(th, z)], 1))
    for z in zs:
        pts.append(np.stack([R_ROOT * np.cos(th), R_ROOT * np.sin(th), np.full_like(th, z)], 1))
    return np.concatenate(pts)


SURF = surface_samples()
SURF_TREE = cKDTree(SURF)  # the exact nearest sample, as a brute-force scan finds it, faster
H = R_ROOT / math.tan(math.radians(ALPHA))


@settings(max_examples=200, deadline=None, derandomize=True)
@example(rho=6.2e-159, zeta=0.0, theta=0.0, r_p=0.001953125)  # centre at the apex
@example(rho=0.0, zeta=-1e-4, theta=0.0, r_p=2e-4)  # on the axis below the apex
@example(rho=R_ROOT + 1e-4, zeta=R_ROOT / math.tan(math.radians(ALPHA)), theta=1.0, r_p=2e-4)
@given(rho=st.floats(0.0, 3 * R_ROOT), zeta=st.floats(-2 * R_ROOT, 6e-3),
       theta=st.floats(0, 2 * math.pi), r_p=st.floats(0.02 * R_ROOT, 2 * R_ROOT))
def test_gap_and_normal_match_brute_force(rho, zeta, theta, r_p):
    """Distance and normal from a sphere centre to the flank, apex, rim and shaft against
    the nearest of 2.3 million surface samples (found exactly, by a k-d tree). The samples
    are at most 0.0044 R apart around and 0.0052 R along, so the nearest sample is within
    half a cell diagonal, 0.0034 R, of the exact closest point: tolerance 0.004 R on the
    distance and 0.005 R on the closest point. A wrong branch (rim, apex, flank vs shaft) is
    off by more than 0.05 R."""
    p = np.array([rho * math.cos(theta), rho * math.sin(theta), zeta])
    t = math.tan(math.radians(ALPHA))
    inside = 0 <= zeta and rho <= min(zeta * t, R_ROOT)
    if inside:
        return  # centres inside the body are covered by the overlap tests below
    gap, nx, ny, nz, on_tip = intruder_gap(p[0], p[1], p[2], r_p, INTR)
    d_near, k = SURF_TREE.query(p)
    if not math.isfinite(gap):
        assert d_near >= r_p - 4e-3 * R_ROOT  # out of reach
        return
    assert gap + r_p == pytest.approx(d_near, abs=4e-3 * R_ROOT)
    n = np.array([nx, ny, nz])
    assert np.linalg.norm(n) == pytest.approx(1.0, abs=1e-12)
    q = p - (gap + r_p) * n  # the closest point must lie on the surface
    assert SURF_TREE.query(q)[0] < 5e-3 * R_ROOT
    if abs(SURF[k, 2] - H) > 1e-2 * R_ROOT:  # away from the rim, the feature is clear
        assert on_tip == (SURF[k, 2] < H)


def test_overlap_inside_the_body_is_signed():
    # a centre just inside the flank: negative distance, normal pointing out
    p = np.array([0.5 * H * math.tan(math.radians(ALPHA)) - 1e-5, 0.0, 0.5 * H])
    gap, nx, ny, nz, on_tip = intruder_gap(p[0], p[1], p[2], 1e-4, INTR)
    assert on_tip and gap < -1e-4
    assert nx > 0 and nz < 0  # outward normal of the flank: away from the axis, downward


def held_grain(z, mode, phi=19.0):
    """A grain pressed against the shaft (overlap 1e-3 r), held in place."""
    r = 0.3e-3
    delta = 1e-3 * r
    pos = np.array([[R_ROOT + r - delta, 0.0, z]])
    intr = INTR.copy()
    intr[I_VTIP] = -1.0
    intr[I_VSHAFT] = 0.0 if mode == "growth" else -1.0
    s = System(pos, [r], law=ContactLaw(phi_c_deg=phi), intruder=intr, dt=2e-8, damping=0.0)
    s.inv_m[:] = 0.0
    s.inv_i[:] = 0.0
    return s, r, delta


@pytest.mark.parametrize("mode", ["growth", "push"])
def test_grain_on_the_shaft(mode):
    s, r, delta = held_grain(5e-3, mode)
    fn = 5e8 * r * delta
    for _ in range(10):
        s.acc[:] = 0.0
        s.run(50)
    fs = np.linalg.norm(s.ihist[0, :3])
    shaft_fz = s.acc[A_SHAFT_FX + 2] / s.acc[NACC]
    if mode == "growth":
        assert fs == 0.0 and shaft_fz == 0.0  # the shaft surface is at rest: no friction
    else:
        mu = math.tan(math.radians(19.0))
        assert fs == pytest.approx(mu * fn, rel=1e-9)  # sliding: kinetic friction
        assert shaft_fz == pytest.approx(mu * fn, rel=1e-9)  # resists the downward push
        assert s.ihist[0, 2] < 0  # the moving shaft drags the grain down
    assert s.acc[A_TIP_FX + 2] == 0.0


def test_intruder_force_is_minus_the_grain_forces():
    """Grains (held) around the tip and shaft of a moving intruder: the reaction summed by
    the kernel equals minus the sum of Fn n + Fs over the grains, computed independently."""
    rng = np.random.default_rng(4)
    n = 400
    r = 0.25e-3
    zeta = rng.uniform(-0.5 * r, 3 * H, n)
    rho_surf = np.minimum(np.maximum(zeta, 0) * math.tan(math.radians(ALPHA)), R_ROOT)
    th = rng.uniform(0, 2 * np.pi, n)
    rho = rho_surf + r * rng.uniform(0.5, 1.0, n)
    pos = np.stack([rho * np.cos(th), rho * np.sin(th), zeta], 1)
    keep = []
    for i in range(n):  # grains apart from each other; they overlap only the intruder
        if all(np.linalg.norm(pos[i] - pos[j]) > 2.05 * r for j in keep):
            keep.append(i)
    pos = pos[keep]
    n = len(keep)
    intr = INTR.copy()
    intr[I_VTIP] = -0.5
    intr[I_VSHAFT] = -0.5
    s = System(pos, np.full(n, r), intruder=intr, dt=2e-8, damping=0.0, max_overlap=0.9,
               law=ContactLaw(phi_c_deg=25.0))
    s.inv_m[:] = 0.0
    s.inv_i[:] = 0.0
    for _ in range(5):
        s.run(20)
        probe = s.intr.copy()
        s.acc[:] = 0.0
        s.run(1)
        idx, on_tip, fn = intruder_contacts(s.pos, s.rad, probe, 5e8)
        assert len(idx) > 5 and on_tip.any() and (~on_tip).any()
        tot = np.zeros(3)
        tip = np.zeros(3)
        for i, t_, f in zip(idx, on_tip, fn):
            g, nx, ny, nz, _ = intruder_gap(*s.pos[i], s.rad[i], probe)
            force = f * np.array([nx, ny, nz]) + s.ihist[i, :3]
            tot -= force
            if t_:
                tip -= force
        kern_tip = s.acc[A_TIP_FX:A_TIP_FX + 3]
        kern_all = kern_tip + s.acc[A_SHAFT_FX:A_SHAFT_FX + 3]
        scale = np.abs(fn).sum()
        np.testing.assert_allclose(kern_all, tot, atol=1e-10 * scale)
        np.testing.assert_allclose(kern_tip, tip, atol=1e-10 * scale)


def test_bad_intruder_input():
    with pytest.raises(ValueError, match="half_angle_deg"):
        make_intruder((0, 0), 0.0, 1e-3, 95.0, 1.0)
    with pytest.raises(ValueError, match="half_angle_deg"):
        make_intruder((0, 0), 0.0, 1e-3, 0.0, 1.0)
