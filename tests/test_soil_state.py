"""analysis.soil_state (`rootsweep soil`): the rings' porosity against closed-form volumes,
the contact counts and ring statistics against brute force over a random polydisperse cloud,
the soil slab below the tip, and bad input. Porosity tolerances are 5 binomial standard
errors (the estimate's own), counts exact."""

import math

import numpy as np
import pytest
import xarray as xr

from rootsweep.analysis.soil_state import contact_counts, packing_profile, ring_profile
from rootsweep.dem.diagnostics import local_porosity
from rootsweep.dem.intruder import I_AX, I_AY, I_R, I_ZTIP

BOX = np.array([0.0, 0.02, 0.0, 0.02, 0.0, 0.03])


def test_a_ring_counts_the_grain_inside_it_and_not_the_one_within_its_inner_radius():
    centre, a, b, z0, z1, r = (0.01, 0.01), 0.003, 0.009, 0.005, 0.025, 0.002
    ring_vol = math.pi * (b * b - a * a) * (z1 - z0)
    inside = np.array([[0.016, 0.01, 0.015]])  # rho = 6 mm: wholly in the ring
    n, err = local_porosity(inside, np.array([r]), BOX, centre, b, z0, z1,
                            samples=100_000, inner=a)
    exact = 1.0 - 4.0 / 3.0 * math.pi * r ** 3 / ring_vol
    assert abs(n - exact) < 5 * err
    # a grain on the axis, within the inner radius: the ring's points are the same, none in it
    both = np.vstack([inside, [[0.01, 0.01, 0.015]]])
    n2, _ = local_porosity(both, np.array([r, 0.0025]), BOX, centre, b, z0, z1,
                           samples=100_000, inner=a)
    assert n2 == n
    # inner = 0 is the cylinder, point for point
    assert local_porosity(inside, np.array([r]), BOX, centre, b, z0, z1, samples=50_000) == \
        local_porosity(inside, np.array([r]), BOX, centre, b, z0, z1, samples=50_000, inner=0.0)


def _cloud(n=600, seed=5):
    rng = np.random.default_rng(seed)
    pos = rng.random((n, 3)) * BOX[[1, 3, 5]]
    rad = 0.0006 + 0.0008 * rng.random(n)
    return pos, rad


def test_contact_counts_against_all_pairs():
    pos, rad = _cloud()
    d = np.linalg.norm(pos[:, None, :] - pos[None, :, :], axis=2)
    touch = d < rad[:, None] + rad[None, :]
    np.fill_diagonal(touch, False)
    brute = touch.sum(axis=1)
    assert brute.sum() > 200 and np.any(brute == 0)  # contacts and rattlers both present
    assert np.array_equal(contact_counts(pos, rad), brute)


def test_ring_statistics_against_brute_force():
    pos, rad = _cloud()
    centre, edges, z0, z1 = (0.008, 0.011), [0.0, 0.003, 0.006, 0.01], 0.004, 0.026
    rings = ring_profile(pos, rad, BOX, centre, edges, z0, z1, samples=100_000)
    d = np.linalg.norm(pos[:, None, :] - pos[None, :, :], axis=2)
    touch = d < rad[:, None] + rad[None, :]
    np.fill_diagonal(touch, False)
    z = touch.sum(axis=1)
    rho = np.hypot(pos[:, 0] - centre[0], pos[:, 1] - centre[1])
    for ring, a, b in zip(rings, edges[:-1], edges[1:]):
        k = (rho >= a) & (rho < b) & (pos[:, 2] >= z0) & (pos[:, 2] < z1)
        assert ring.grains == k.sum() > 10
        assert ring.coordination == pytest.approx(z[k].mean(), rel=1e-12)
        assert ring.rattlers == pytest.approx(np.mean(z[k] == 0), rel=1e-12)
        assert ring.mean_diameter == pytest.approx(2 * rad[k].mean(), rel=1e-12)
        n, err = local_porosity(pos, rad, BOX, centre, b, z0, z1, samples=100_000, inner=a)
        assert (ring.porosity, ring.porosity_err) == (n, err)
    with pytest.raises(ValueError, match="edges must rise"):
        ring_profile(pos, rad, BOX, centre, [0.0, 0.003, 0.003], z0, z1)


def _packing(pos, rad, box, axis, d_root, tip):
    intr = np.zeros(32)
    intr[I_AX], intr[I_AY], intr[I_R], intr[I_ZTIP] = axis[0], axis[1], d_root / 2, tip
    return xr.Dataset({"position": (("particle", "xyz"), pos),
                       "radius": (("particle",), rad),
                       "wall_position": (("wall",), box),
                       "intruder": (("param",), intr)}, attrs={"porosity": 0.41})


def test_a_packings_soil_slab_and_rings_follow_its_intruder():
    """The slab is depth D_root below the tip, kept 1 D_root above the base; rings in D_root
    about the intruder's axis (here a quarter chamber's corner), those beyond the box's reach
    dropped."""
    pos, rad = _cloud()
    d_root, tip = 0.004, 0.022
    ds = _packing(pos, rad, BOX, (0.0, 0.0), d_root, tip)
    rings, info = packing_profile(ds, bands_root=(0.0, 1.0, 2.0, 100.0), depth_root=3.0,
                                  samples=50_000)
    assert info["z_lo"] == pytest.approx(tip - 3 * d_root) and info["z_hi"] == tip
    assert [(r.inner, r.outer) for r in rings] == [(0.0, 0.004), (0.004, 0.008)]
    direct = ring_profile(pos, rad, BOX, (0.0, 0.0), [0.0, 0.004, 0.008], tip - 3 * d_root,
                          tip, samples=50_000)
    assert rings == direct
    _, info = packing_profile(ds, depth_root=10.0, samples=20_000)
    assert info["z_lo"] == pytest.approx(BOX[4] + d_root)  # 1 D_root above the base
    # a slab thinner than 1 D_root below the tip: all the soil below it
    _, info = packing_profile(_packing(pos, rad, BOX, (0.0, 0.0), 0.004, 0.003),
                              samples=20_000)
    assert info["z_lo"] == BOX[4] and info["z_hi"] == 0.003
    plain = _packing(pos, rad, BOX, (0.0, 0.0), 0.0, tip)
    with pytest.raises(ValueError, match="no intruder"):
        packing_profile(plain)


def test_the_cli_refuses_bad_rings(capsys):
    from rootsweep.cli import main
    with pytest.raises(SystemExit) as e:
        main(["soil", "--packing", "x.h5", "--rings", "0,1,0.5"])
    assert e.value.code == 2
    assert "--rings" in capsys.readouterr().err
    assert main(["soil", "--packing", "/nonexistent/x.h5"]) == 2
    assert "no such file" in capsys.readouterr().err
