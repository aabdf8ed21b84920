"""Particle refinement: the shell layout, the loose cloud, and the neighbour search for the
wide size range it creates."""

import math

import numpy as np
import pytest

from rootsweep import config as cfgmod
from rootsweep.dem.cell_list import brute_force_pairs, build_pairs, cell_grid, cell_order
from rootsweep.dem.system import ConfigError
from rootsweep.scenes.refinement import refined_cloud, refined_counts, shell_areas, shell_layout
from rootsweep.scenes.sample import grain_count, intruder_volume


def sample(**refinement):
    ref = dict(per_root=1.0, per_d50=3.0, factor=1.5, max_scale=3.0, layers=3)
    ref.update(refinement)
    return cfgmod.validate({"sample": {"D50": 0.001, "D_chamber": 0.02, "porosity": 0.42,
                                       "intruder": {"ratio": 2.0}, "refinement": ref}})["sample"]


def test_shell_layout():
    """Shell 0 has radius max(per_root D_root, per_d50 D50) and the PSD scale 1; scales grow
    by `factor` up to max_scale; each shell is `layers` of its own grain diameters thick;
    the last shell reaches the chamber's corners."""
    edges, scales = shell_layout(sample())
    assert edges[1] == pytest.approx(3e-3)
    np.testing.assert_allclose(scales[:3], [1.0, 1.5, 2.25])
    np.testing.assert_allclose(np.diff(edges)[1:-1], 3 * scales[1:-1] * 1e-3)
    assert scales.max() <= 3.0
    assert edges[-1] >= 0.01 * math.sqrt(2)
    assert edges[-2] < 0.01  # every shell starts inside the walls' inscribed circle


def test_largest_scale_follows_the_intruder_with_max_scale_per_root():
    """max_scale_per_root x D_root / D50 above max_scale sets the coarsest shell (here
    0.5 x 12 = 6 D50 at D_root/D50 = 12); below it max_scale stays (1.5 at ratio 2), and 0
    (the default) leaves max_scale alone."""
    wide = cfgmod.validate({"sample": {"D50": 0.001, "D_chamber": 0.3, "porosity": 0.42,
                                       "intruder": {"ratio": 12.0},
                                       "refinement": dict(per_root=1.0, per_d50=3.0,
                                                          factor=1.5, max_scale=3.0,
                                                          layers=3, max_scale_per_root=0.5)}}
                           )["sample"]
    scales = shell_layout(wide)[1]
    assert scales.max() == pytest.approx(6.0)
    np.testing.assert_allclose(scales[1:6], [1.5, 2.25, 3.375, 5.0625, 6.0])
    plain = dict(wide, refinement=dict(wide["refinement"], max_scale_per_root=0.0))
    assert shell_layout(plain)[1].max() == pytest.approx(3.0)
    # at D_root/D50 = 2 the per-root term (1.0) is below max_scale (1.2): max_scale caps
    small = shell_layout(sample(max_scale_per_root=0.5, max_scale=1.2))[1]
    np.testing.assert_allclose(small[1:], 1.2)


def test_shell_areas_sum_to_the_cross_section():
    """Quadrature of the shells' cross-sections: they tile the square (exact), and a disc
    inside it has area pi r^2 to the quadrature's accuracy (1 / QUAD of the perimeter)."""
    edges = np.array([0.0, 3e-3, 7e-3, 0.02])
    a = shell_areas(edges, 0.02)
    assert a.sum() == pytest.approx(0.02 ** 2, rel=1e-12)
    assert a[0] == pytest.approx(math.pi * 9e-6, rel=2e-3)


def test_every_shell_at_the_target_solid_fraction():
    """Grains per shell = (1 - porosity) x shell volume / mean grain volume of the shell:
    the solid volume of each shell's grains is within sampling noise of the target."""
    smp = sample()
    edges, scales, counts = refined_counts(smp, intruder_volume(smp))
    rng = np.random.default_rng(1)
    _, rad, shell, _, _ = refined_cloud(smp, intruder_volume(smp), rng)
    vol = shell_areas(edges, 0.02) * 0.02
    vol[0] -= intruder_volume(smp)
    for k in range(len(scales)):
        solid = np.sum(4.0 / 3.0 * math.pi * rad[shell == k] ** 3)
        n = np.count_nonzero(shell == k)
        assert n == counts[k]
        # the PSD's volume has a relative spread of ~0.6 per grain: 4 / sqrt(n) bounds it
        assert solid / vol[k] == pytest.approx(0.58, rel=4 * 0.6 / math.sqrt(n) + 1e-3)
    assert grain_count(smp) == counts.sum()
    plain = dict(smp, refinement=None)
    assert grain_count(smp) < 0.6 * grain_count(plain)


def test_cloud_has_no_overlaps_and_grains_sit_in_their_shells():
    smp = sample()
    rng = np.random.default_rng(2)
    pos, rad, shell, side, _ = refined_cloud(smp, intruder_volume(smp), rng)
    i, j = brute_force_pairs(pos, rad, 0.0)
    assert len(i) == 0  # no two grains touch
    assert np.all(pos - rad[:, None] >= 0) and np.all(pos + rad[:, None] <= side)
    edges, scales = shell_layout(smp)
    e = edges * side / 0.02
    rho = np.hypot(pos[:, 0] - side / 2, pos[:, 1] - side / 2)
    outer = shell > 0
    assert np.all(rho[outer] - rad[outer] >= e[shell[outer]] - 1e-12)
    assert np.all(rho + rad <= e[shell + 1] + 1e-12)
    d = 2 * rad / 1e-3
    for k, s in enumerate(scales):
        assert d[shell == k].max() <= 1.3 * s + 1e-9 and d[shell == k].min() >= 0.7 * s - 1e-9


def test_neighbour_list_of_a_refined_packing_matches_brute_force():
    """Grains 1 to 3 x D50 (cells sized by the small grains, each grain scanning as many
    cells as its reach needs) against the O(N^2) pair list."""
    smp = sample()
    rng = np.random.default_rng(3)
    pos, rad, _, side, _ = refined_cloud(smp, intruder_volume(smp), rng)
    # squeeze the cloud so that grains come close (skin 0.5 mm: many pairs, across shells)
    pos = pos * 0.75
    rad = rad.copy()
    skin = 5e-4
    lo, size, ncell = cell_grid(pos, rad, skin, 8)
    assert size.min() < 2 * rad.max() + skin  # cells smaller than the largest cut-off
    order, start = cell_order(pos, lo, size, ncell)
    ps, rs = np.ascontiguousarray(pos[order]), np.ascontiguousarray(rad[order])
    row, pj = build_pairs(ps, rs, skin, lo, size, ncell, start, np.arange(len(rs)))
    got = {(a, b) for a in range(len(rs)) for b in pj[row[a]:row[a + 1]]}
    bi, bj = brute_force_pairs(ps, rs, skin)
    assert got == set(zip(bi.tolist(), bj.tolist()))
    assert len(got) > len(rs)  # a meaningful number of pairs
    big = rs > 1.2e-3
    assert any(big[a] != big[b] for a, b in got)  # pairs across shells are found


def test_bad_refinement_input():
    # a radius inside the shaft is raised to the shaft + 2 D50
    assert shell_layout(sample(per_root=0.1, per_d50=0.5))[0][1] == pytest.approx(3e-3)
    with pytest.raises(ConfigError, match="reaches the chamber walls"):
        shell_layout(sample(per_d50=15.0))
    with pytest.raises(ConfigError, match="factor"):
        sample(factor=1.0)


def test_region_stress_and_the_refined_core_check(dense_frictional):
    """region_mean_stress on a packing compacted to 100 kPa: its central grains carry the
    pressure (within 15 %: Love-Weber over a region of a few hundred grains, its contacts
    with the top and bottom walls left out). The same core
    made to lose its contacts (radii shrunk by 2 %, the state of a core that coarse shells
    shield) carries almost nothing, and check_refined_core refuses it, naming the stress."""
    from rootsweep.dem import diagnostics as dg
    from rootsweep.dem.system import ConfigError, System, Walls
    from rootsweep.scenes.sample import check_refined_core, refined_core
    d = dense_frictional
    s = System(d["pos"], d["rad"], walls=Walls(pos=d["walls"].copy()), hist_pairs=d["hist"])
    n = dg.porosity(s)
    centre = 0.5 * (s.walls.pos[0::2] + s.walls.pos[1::2])
    half = 0.5 * (s.walls.pos[1] - s.walls.pos[0])
    rho = np.hypot(s.pos[:, 0] - centre[0], s.pos[:, 1] - centre[1])
    core = rho < 0.5 * half
    assert core.sum() > 250
    assert dg.region_mean_stress(s, core, n) == pytest.approx(1e5, rel=0.15)
    smp = {"D50": 1e-3, "pressure": 1e5, "intruder": None,
           "refinement": {"per_root": 0.0, "per_d50": 0.5 * half / 1e-3, "core_stress_min": 0.75}}
    mask, sigma = refined_core(s, smp)
    assert sigma == pytest.approx(1e5, rel=0.15)
    check_refined_core(s, smp)  # a loaded core passes
    rad = s.rad.copy()
    rad[mask] *= 0.98
    shrunk = System(s.pos, rad, walls=Walls(pos=s.walls.pos.copy()))
    assert dg.region_mean_stress(shrunk, mask, n) < 0.1 * 1e5
    with pytest.raises(ConfigError, match="refined core .* kPa, below"):
        check_refined_core(shrunk, smp)


def test_region_stress_counts_a_symmetry_planes_contacts():
    """A region against a wall, analytically: a simple cubic lattice (5 x 5 x 5 grains of
    radius R, spacing a = 2R - delta) in a box whose walls overlap the outer grains by
    delta, so that every contact, grain or wall, carries the same force F (a wall contact
    has the stiffness of a contact with an equal grain). An interior grain's grain-centred
    Love-Weber load is 6 x F a / 2; one against x_min has 5 grain contacts (5/6 of it)
    and, with x_min taken as a symmetry plane, the mirror grain's half, F (R - delta):
    3 F a - F delta / 2 in all, 1 - delta / (6 a) of the interior's. A quarter chamber's
    core lies against two such planes (scenes/sample.py refined_core)."""
    from rootsweep.dem import diagnostics as dg
    from rootsweep.dem.system import System, Walls
    r, delta, n = 5e-4, 5e-7, 5
    a = 2.0 * r - delta
    idx = np.array([(i, j, k) for i in range(n) for j in range(n) for k in range(n)])
    pos = (r - delta) + a * idx.astype(float)
    side = 2.0 * (r - delta) + a * (n - 1)
    s = System(pos, np.full(len(pos), r), walls=Walls.box(0.0, np.full(3, side)))
    pi, pw, ov, fm = dg.wall_contacts(s.pos, s.rad, s.walls.pos, s.walls.mode, s.law.Ec)
    fn = dg.contact_table(s)["normal_force"]
    assert np.allclose(ov, delta, rtol=1e-6) and np.allclose(fm, fn[0], rtol=1e-6)
    assert np.allclose(fn, fn[0], rtol=1e-6) and len(fn) == 3 * n * n * (n - 1)
    ids = idx[s.ids]  # the lattice index of each grain in the system's (internal) order
    middle = np.all((ids[:, 1:] >= 1) & (ids[:, 1:] <= n - 2), axis=1)
    first, interior = middle & (ids[:, 0] == 0), middle & (ids[:, 0] == 2)
    porosity = dg.porosity(s)
    ref = dg.region_mean_stress(s, interior, porosity)
    assert ref > 0
    assert dg.region_mean_stress(s, first, porosity) == pytest.approx(ref * 5 / 6, rel=1e-9)
    assert dg.region_mean_stress(s, first, porosity, planes=(0,)) == pytest.approx(
        ref * (1.0 - delta / (6.0 * a)), rel=1e-9)
    # a plane the region does not touch adds nothing; an interior region has no plane term
    assert dg.region_mean_stress(s, first, porosity, planes=(1, 2)) == pytest.approx(
        ref * 5 / 6, rel=1e-9)
    assert dg.region_mean_stress(s, interior, porosity, planes=(0, 1)) == ref
