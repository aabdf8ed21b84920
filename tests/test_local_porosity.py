"""dem.diagnostics.local_porosity: the porosity of a cylinder about the intruder's axis, cut
by the box, by Monte Carlo. Checked against volumes known in closed form (one sphere inside
the cylinder; a sphere on the corner of a quarter chamber, of which the cylinder and the
sphere keep a quarter each) and against a brute-force grid count over a random polydisperse
cloud; tolerances are 5 binomial standard errors (the function's own error estimate), so a
wrong region, a wrong cut or a missed grain fails them."""

import math

import numpy as np
import pytest

from rootsweep.dem.diagnostics import local_porosity

BOX = np.array([0.0, 0.02, 0.0, 0.02, 0.0, 0.03])


def test_one_sphere_in_the_cylinder():
    R, z0, z1, r = 0.006, 0.005, 0.025, 0.004
    pos, rad = np.array([[0.01, 0.01, 0.015]]), np.array([r])
    n, err = local_porosity(pos, rad, BOX, (0.01, 0.01), R, z0, z1, samples=100_000)
    exact = 1.0 - (4.0 / 3.0 * math.pi * r ** 3) / (math.pi * R ** 2 * (z1 - z0))
    assert err == pytest.approx(math.sqrt(exact * (1 - exact) / 100_000), rel=0.05)
    assert abs(n - exact) < 5 * err


def test_a_sphere_on_a_quarter_chambers_corner():
    """The axis on the box's corner (a quarter chamber): the region is a quarter cylinder,
    the sphere centred on the axis keeps a quarter of its volume in it: the same ratio as the
    full cylinder's. A region not cut by the box would count points outside it."""
    R, z0, z1, r = 0.008, 0.005, 0.025, 0.006
    pos, rad = np.array([[0.0, 0.0, 0.015]]), np.array([r])
    n, err = local_porosity(pos, rad, BOX, (0.0, 0.0), R, z0, z1, samples=100_000)
    exact = 1.0 - (4.0 / 3.0 * math.pi * r ** 3) / (math.pi * R ** 2 * (z1 - z0))
    assert abs(n - exact) < 5 * err
    # a grain wholly inside the quarter: its volume over the quarter cylinder's (an uncut
    # region would divide by the whole cylinder: 1 - V / (4 V_q))
    rs = 0.0025
    nq, errq = local_porosity(np.array([[0.004, 0.004, 0.015]]), np.array([rs]), BOX,
                              (0.0, 0.0), R, z0, z1, samples=100_000)
    exact_q = 1.0 - (4.0 / 3.0 * math.pi * rs ** 3) / (math.pi * R ** 2 * (z1 - z0) / 4.0)
    assert abs(nq - exact_q) < 5 * errq
    uncut = 1.0 - (4.0 / 3.0 * math.pi * rs ** 3) / (math.pi * R ** 2 * (z1 - z0))
    assert abs(uncut - exact_q) > 10 * errq  # the test tells the two apart
    # a sphere outside the cylinder, and one beyond the slab, add nothing
    pos2 = np.vstack([pos, [[0.015, 0.015, 0.015]], [[0.001, 0.001, 0.0295]]])
    rad2 = np.array([r, 0.003, 0.0004])
    n2, _ = local_porosity(pos2, rad2, BOX, (0.0, 0.0), R, z0, z1, samples=100_000)
    assert n2 == n  # same points (seeded), none in the added grains


def test_a_polydisperse_cloud_against_a_grid_count():
    rng = np.random.default_rng(3)
    pos = rng.random((400, 3)) * BOX[[1, 3, 5]]
    rad = 0.0008 + 0.0012 * rng.random(400)
    centre, R, z0, z1 = (0.012, 0.009), 0.005, 0.006, 0.022
    n, err = local_porosity(pos, rad, BOX, centre, R, z0, z1, samples=200_000, seed=1)
    # brute force: a regular grid of the region, every grain tested at every node
    h = 0.00025
    xs = np.arange(centre[0] - R + h / 2, centre[0] + R, h)
    ys = np.arange(centre[1] - R + h / 2, centre[1] + R, h)
    zs = np.arange(z0 + h / 2, z1, h)
    X, Y, Z = np.meshgrid(xs, ys, zs, indexing="ij")
    keep = np.hypot(X - centre[0], Y - centre[1]) <= R
    p = np.stack([X[keep], Y[keep], Z[keep]], axis=1)
    solid = np.zeros(len(p), dtype=bool)
    for c, r in zip(pos, rad):
        solid |= np.sum((p - c) ** 2, axis=1) < r * r
    grid = 1.0 - solid.mean()
    assert 0.3 < grid < 0.95
    # the grid's own discretisation error is well under the Monte Carlo's 5 sigma here
    assert abs(n - grid) < 5 * err


def test_a_cylinder_outside_the_box_is_refused():
    with pytest.raises(ValueError, match="does not meet the box"):
        local_porosity(np.zeros((1, 3)), np.ones(1), BOX, (0.01, 0.01), 0.005, 0.04, 0.05)
