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
