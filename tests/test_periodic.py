"""Periodic images (dem/periodic.py, issue 13): the periodic cell list against brute force
over all 27 images, invariance under a translation of the whole packing, and the refusal of
a cell too small for the minimum image."""

import numpy as np
import pytest

from rootsweep.dem.periodic import (brute_force_pairs_periodic, build_pairs_periodic,
                                    minimum_image, wrap)


def _cloud(n=600, length=(6e-3, 5e-3, 7e-3), seed=0):
    rng = np.random.default_rng(seed)
    lo = np.array([-1e-3, 2e-3, 0.5e-3])
    length = np.array(length)
    pos = lo + rng.random((n, 3)) * length
    rad = rng.uniform(0.2e-3, 0.35e-3, n)
    return pos, rad, lo, length


def _as_set(row, pj, shift):
    out = set()
    for i in range(len(row) - 1):
        for k in range(row[i], row[i + 1]):
            out.add((i, int(pj[k]), tuple(int(v) for v in shift[k])))
    return out


def test_minimum_image_component():
    assert minimum_image(0.9, 1.0) == (pytest.approx(-0.1), -1)
    assert minimum_image(-0.9, 1.0) == (pytest.approx(0.1), 1)
    assert minimum_image(0.3, 1.0) == (pytest.approx(0.3), 0)


def test_periodic_cell_list_equals_brute_force():
    """Every pair with a gap below the skin through its nearest image, and only those, each
    once with the shift of that image (pairs across faces, edges and corners included)."""
    pos, rad, lo, length = _cloud()
    skin = 0.1e-3
    row, pj, shift = build_pairs_periodic(pos, rad, skin, lo, length)
    bi, bj, bs = brute_force_pairs_periodic(pos, rad, skin, length)
    ref = {(int(i), int(j), tuple(int(v) for v in s)) for i, j, s in zip(bi, bj, bs)}
    got = _as_set(row, pj, shift)
    assert got == ref
    assert len(got) == len(pj)  # no pair twice
    across = sum(1 for *_, s in got if any(s))
    assert across > 0.1 * len(got)  # the boundary is really exercised
    for i in range(len(row) - 1):  # rows sorted (history lookup by bisection)
        assert np.all(np.diff(pj[row[i]:row[i + 1]]) > 0)


def test_translation_of_the_whole_packing_changes_no_branch_vector():
    """Moving every grain by the same vector and wrapping again moves pairs across the
    boundary: the listed pairs and their branch vectors x_j + s L - x_i stay the same."""
    pos, rad, lo, length = _cloud(seed=3)
    skin = 0.05e-3

    def branches(p):
        row, pj, shift = build_pairs_periodic(p, rad, skin, lo, length)
        out = {}
        for i in range(len(row) - 1):
            for k in range(row[i], row[i + 1]):
                out[(i, int(pj[k]))] = p[pj[k]] + shift[k] * length - p[i]
        return out

    a = branches(pos)
    moved = wrap(pos + np.array([0.37, -0.81, 0.55]) * length, lo, length)
    b = branches(moved)
    assert set(a) == set(b)
    for key, d in a.items():
        np.testing.assert_allclose(b[key], d, rtol=0, atol=1e-15)


def test_cell_too_small_for_the_minimum_image_is_refused():
    pos, rad, lo, length = _cloud(n=50, length=(1.5e-3, 5e-3, 5e-3))
    with pytest.raises(ValueError, match="3 cut-offs"):
        build_pairs_periodic(pos, rad, 0.1e-3, lo, length)


# ---------------------------------------------------------------- the periodic cell (issue 13)
import math
import os
import subprocess
import sys

from rootsweep.dem.contact_law import stiffnesses
from rootsweep.dem.periodic_system import PeriodicSystem
from rootsweep.dem.system import ContactLaw, System, Walls

R = 0.5e-3


def _pair_state(offset):
    """Two grains (radii R, 1.1 R) touching obliquely (overlap 2 % of R), sliding and
    rolling: positions of i at `offset` and of j, velocities and spins."""
    branch = 2.08 * R * np.array([0.8, 0.36, 0.48])
    xi = np.array(offset, float)
    pos = np.array([xi, xi + branch])
    vel = np.array([[0.01, -0.02, 0.005], [-0.01, 0.03, -0.004]])
    omg = np.array([[20.0, -5.0, 3.0], [-4.0, 10.0, 7.0]])
    return pos, vel, omg


def test_pair_across_the_boundary_feels_the_same_force_as_inside():
    """A contact through a face, an edge and a corner of the cell runs as the same contact
    between two free spheres (System, no walls): same forces, springs and motion over 80
    steps of sliding and rolling (1.6 us, within the contact), to 1e-9. The
    only difference is the rounding of x_j + s L - x_i, about 1e-16 of L."""
    law = ContactLaw()
    length = np.array([8 * R, 9 * R, 10 * R])
    pos, vel, omg = _pair_state([0.0, 0.0, 0.0])
    free = System(pos + 20 * R, [R, 1.1 * R], law=law, vel=vel, omg=omg, damping=0.0,
                  dt=2e-8, skin=0.1 * R)
    free.run(80)
    d_ref = free.by_id("pos")[1] - free.by_id("pos")[0]
    f_ref = free.by_id("frc")
    assert np.linalg.norm(f_ref[0]) > 0.0 and np.any(free.hist != 0.0)
    # grain j's image is across the x face; across an edge (x, y); across the corner
    for xi in ([7.5 * R, 4 * R, 4 * R], [7.5 * R, 8.6 * R, 4 * R], [7.5 * R, 8.6 * R, 9.4 * R]):
        pos, vel, omg = _pair_state(xi)
        s = PeriodicSystem(pos, [R, 1.1 * R], length, law=law, vel=vel, omg=omg, damping=0.0,
                           dt=2e-8, skin=0.1 * R)
        assert np.any(s.shift != 0)
        s.run(80)
        p = s.by_id("pos")
        d = p[1] - p[0]
        d -= np.round((d - d_ref) / length) * length  # the image j is seen through
        assert np.allclose(d, d_ref, rtol=0, atol=1e-9 * R)
        assert np.allclose(s.by_id("vel"), free.by_id("vel"), rtol=1e-9, atol=1e-12)
        assert np.allclose(s.by_id("omg"), free.by_id("omg"), rtol=1e-9, atol=1e-9)
        assert np.allclose(s.by_id("frc"), f_ref, rtol=1e-8, atol=1e-12 * np.abs(f_ref).max())


def _cubic_lattice(m, overlap):
    """Equal spheres on a simple cubic lattice of spacing 2R - overlap filling the cell."""
    a = 2 * R - overlap
    g = (np.arange(m) + 0.5) * a
    pos = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T
    return pos, np.full(len(pos), R), np.full(3, m * a), a


def test_love_weber_stress_of_a_strained_lattice_is_analytic():
    """A simple cubic lattice with overlap delta along the axes: every grain has one
    contact per axis (force Kn delta, branch a = 2R - delta) in a volume a^3, so
    sigma_aa = Kn delta / a^2, and d sigma / d eps = Kn / a (affine strain is exact here)."""
    law = ContactLaw()
    delta = 0.01 * R
    pos, rad, length, a = _cubic_lattice(5, delta)
    s = PeriodicSystem(pos, rad, length, law=law, damping=0.0, dt=1e-7)
    s.run(1)
    kn = stiffnesses(R, R, law.Ec, law.alpha_s, law.alpha_r)[0]
    assert np.allclose(s.stress, kn * delta / a ** 2, rtol=1e-9)
    assert np.allclose(s.cell[6], kn / a, rtol=1e-9)
    sig = s.love_weber_stress()
    assert np.allclose(np.diag(sig), kn * delta / a ** 2, rtol=1e-9)
    assert abs(sig[0, 1]) < 1e-9 * sig[0, 0]


def test_cell_servo_reaches_its_target_in_one_step_of_gain_one():
    """On the lattice, where the affine stiffness is exact and no grain feels a net force,
    a servo of gain 1 moves each side nearly to its own target in one step: the stiffness
    Kn / a leaves out the change of the branch length, a relative error 2 delta / a = 1 %
    of the step; the error then shrinks by that factor each step. The stress the contacts
    carry afterwards (numpy, independent of the kernel's sum) equals the targets."""
    law = ContactLaw()
    pos, rad, length, a = _cubic_lattice(5, 0.01 * R)
    s = PeriodicSystem(pos, rad, length, law=law, damping=0.0, dt=1e-7, servo_gain=1.0,
                       max_strain_rate=1e6)
    s.run(1)
    sig0 = s.stress
    targets = np.array([2e5, 1e5, 5e4])
    for ax in range(3):
        s.servo(targets[ax], axes=[ax])
    s.run(1)  # measures, then strains
    s.run(1)  # measures the strained lattice
    err = np.abs(s.stress - targets) / np.abs(sig0 - targets)
    assert np.all(err < 2.5 * 0.01 / 1.99) and np.all(err > 0.0)
    s.run(4)
    assert np.allclose(np.diag(s.love_weber_stress()), targets, rtol=1e-7)
    assert np.allclose(s.stress, targets, rtol=1e-7)


def test_compacted_periodic_packing_holds_the_servo_target():
    """A random packing compacted isotropically in the cell: the Love-Weber stress from
    the contact table (numpy, after the run) equals the servo's target on every axis
    within the compaction tolerance and the kernel's running sum (the last step's) agrees
    with it; the largest overlap lies between 4 p / Ec of the radius (the mean contact's
    scale) and 10 times that (the exponential tail of the force distribution). (Shear stresses are not zero: the cell has no shear freedom, and 300 grains lock
    in about 10 % of p; the rigid-wall box has none by its frictionless walls.)"""
    from rootsweep.scenes.periodic_triaxial import compact_periodic
    from rootsweep.config import validate
    smp = validate({"sample": {"D50": 1e-3, "D_chamber": 0.01, "porosity": 0.42,
                               "stress_tol": 0.01, "unbalanced_tol": 0.02}})["sample"]
    s, info = compact_periodic(smp, 300)
    sig = s.love_weber_stress()
    p = smp["pressure"]
    assert np.allclose(np.diag(sig), p, rtol=0.02)
    assert np.allclose(s.stress, np.diag(sig), rtol=1e-3)
    assert s.porosity() <= 0.42 + smp["porosity_tol"]
    scale = 4 * p / smp["contact"]["Ec"]
    assert scale < s.info[0] < 10 * scale


PERIODIC_SCRIPT = r"""
import numpy as np
from rootsweep.config import validate
from rootsweep.scenes.periodic_triaxial import compact_periodic, run_triaxial_periodic
import numba
smp = validate({"sample": {"D50": 1e-3, "D_chamber": 0.01, "porosity": 0.42,
                           "unbalanced_tol": 0.05}})["sample"]
s, _ = compact_periodic(smp, 200)
r = run_triaxial_periodic(s, 1e5, 1e-3, 1e-2, 0.01, 200)
print(numba.get_num_threads(), s.rebuilds, s.state_sha256())
"""


def test_periodic_cell_bit_identical_for_1_and_2_threads():
    """Compaction (servo on three sides, friction lowered) and shear (one side strained,
    two servo-held) give the same state hash under 1 and 2 Numba threads."""
    out = {}
    for t in ("1", "2"):
        env = dict(os.environ, NUMBA_NUM_THREADS=t)
        r = subprocess.run([sys.executable, "-c", PERIODIC_SCRIPT], env=env, check=True,
                           capture_output=True, text=True)
        threads, rebuilds, sha = r.stdout.split()
        assert threads == t
        out[t] = (int(rebuilds), sha)
    assert out["1"][0] > 1
    assert out["1"] == out["2"]


def test_affine_motion_of_the_image_drives_the_shear_spring():
    """Two grains at rest touching obliquely through the z face while the cell shortens in
    z at a prescribed rate: the image's velocity relative to i is edot d (no grain moves),
    so after the step that sees the rate the shear spring on j is Ks dt times the tangential
    part of (0, 0, edot d_z): direction and magnitude (a sign error in the affine term
    flips it)."""
    law = ContactLaw(phi_c_deg=60.0)  # far from sliding
    length = np.array([8 * R, 8 * R, 8 * R])
    d = 1.98 * R * np.array([0.6, 0.0, 0.8])
    pos = np.array([[4 * R, 4 * R, 7.5 * R], [4 * R + d[0], 4 * R, 7.5 * R + d[2] - 8 * R]])
    s = PeriodicSystem(pos, [R, R], length, law=law, damping=0.0, dt=1e-9, skin=0.1 * R)
    rate = 50.0  # 1/s, compression
    s.strain_at(2, rate)
    s.run(1)  # measures, then strains the cell: the rate is seen from the next step
    s.run(1)
    k = int(np.flatnonzero(np.any(s.shift != 0, axis=1))[0])
    i = int(np.searchsorted(np.cumsum(np.diff(s.row)), k, side="right"))
    j = int(s.pj[k])
    branch = s.pos[j] + s.shift[k] * s.length - s.pos[i]
    n = branch / np.linalg.norm(branch)
    edot = -rate * 8 * R / s.length[2]  # dL/dt = -rate L0, per current length
    v = np.array([0.0, 0.0, edot * branch[2]])
    v_t = v - np.dot(v, n) * n
    ks = stiffnesses(R, R, law.Ec, law.alpha_s, law.alpha_r)[1]
    fs = s.hist[k, :3]
    # the same increment as a free pair whose j moves at that relative velocity (the law's
    # own sign convention), and of magnitude Ks dt |v_t|
    free = System(np.array([[0.0, 0.0, 0.0], branch]) + 20 * R, [R, R], law=law,
                  vel=np.array([[0.0, 0.0, 0.0], v]), damping=0.0, dt=1e-9, skin=0.1 * R)
    free.run(1)
    k_free = 0
    assert np.linalg.norm(free.hist[k_free, :3]) > 0.0
    assert np.allclose(fs, free.hist[k_free, :3], rtol=2e-3, atol=1e-6 * np.linalg.norm(fs))
    assert np.linalg.norm(fs) == pytest.approx(ks * 1e-9 * np.linalg.norm(v_t), rel=2e-3)
