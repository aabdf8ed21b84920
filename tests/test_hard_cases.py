"""Hard cases: they stay finite and bounded, or stop with an error that says what to change.

The samples are small and compacted to loose tolerances (stress within 5 %, unbalanced
force 0.1, porosity 0.45) so that CI can afford them; what is tested is numerical
robustness, not the physics of the steady state."""

import math

import numpy as np
import pytest

from rootsweep import config as cfgmod
from rootsweep.dem import diagnostics as dg
from rootsweep.dem.intruder import I_ZTIP, intruder_gap
from rootsweep.scenes.penetration import penetrate
from rootsweep.scenes.sample import compact


def loose_sample(d_chamber, ratio, seed=0, wall_speed=0.5, **sample):
    cfg = cfgmod.validate({"sample": {
        "D_chamber": d_chamber, "porosity": 0.45, "porosity_tol": 0.05, "stress_tol": 0.05,
        "unbalanced_tol": 0.1, "seed": seed, "intruder": {"ratio": ratio}, **sample,
        "compaction": {"friction_start_deg": 10.0, "chunk": 500,
                       "max_wall_speed": wall_speed}}})
    s, _ = compact(cfg["sample"])
    return s


def overlap_scale(s, records, f_before):
    """The largest overlap the law allows for the forces of the run (eq. 4: Kn >= Ec r_min
    for every pair and for a rigid surface, so overlap / R <= F / (Ec r_min^2)): the largest
    contact force is at most the grains' own before the run plus the intruder's largest
    force, all of it on one contact of the cone (F_tip / sin(half angle)) or of the shaft."""
    from rootsweep.dem.intruder import I_TAN
    sin_a = math.sin(math.atan(s.intr[I_TAN]))
    f = f_before + (np.abs(records["tip_force"]).max() / sin_a
                    + np.abs(records["shaft_force"]).max())
    return f / (s.law.Ec * s.rad.min() ** 2)


@pytest.fixture(scope="module")
def tiny_tip_sample():
    return loose_sample(0.008, 0.03)


def test_tip_much_smaller_than_the_grains(tiny_tip_sample):
    """D_root/D50 = 0.03: the tip (radius 15 um) pushes grains 20-40 times larger aside.
    The tip-grain overlap is measured against the grain's radius: the rigid-surface law has
    the grain's stiffness Kn = Ec R_p, and the force on a thin tip is grain-scale (a few N at
    100 kPa), so the overlap F / Kn does not shrink with the tip: bounded against the tip's
    radius it would forbid thin tips at any load. The bound is the run's max_overlap (0.5 R_p),
    beyond which it stops; no grain centre ever gets inside the body (tunnelling)."""
    s = tiny_tip_sample
    z0 = s.intr[I_ZTIP]
    depth = 0.3 * (z0 - s.walls.pos[4])
    f_before = dg.contact_table(s)["normal_force"].max()
    r = penetrate(s, 1e-3, "growth", 1.0, depth, record_every=200)
    assert np.all(np.isfinite(r["pressure"]))
    # the overlaps are those of the forces the run measured (measured: 0.0082 against a
    # scale of 0.019), not merely below the stop at max_overlap = 0.5
    assert r["records"]["max_overlap"].max() <= overlap_scale(s, r["records"], f_before)
    assert r["records"]["depth"][-1] == pytest.approx(depth, rel=1e-2)
    for i in range(s.n):
        gap = intruder_gap(s.pos[i, 0], s.pos[i, 1], s.pos[i, 2], s.rad[i], s.intr)[0]
        assert gap + s.rad[i] > 0.0  # the centre is outside the body
    assert np.all(np.isfinite(s.pos))


def test_fast_intruder_is_stable_or_stopped(tiny_tip_sample):
    """10 m/s (dynamic regime, I ~ 50): the run completes at the computed time step, its
    overlaps are those of its measured forces and the grains' kinetic energy stays below
    the energy put in (the stored energy plus the intruder's work)."""
    s = tiny_tip_sample
    z0 = s.intr[I_ZTIP]
    f_before = dg.contact_table(s)["normal_force"].max()
    e_before = dg.elastic_energy(s) + dg.kinetic_energy(s)
    r = penetrate(s, 1e-3, "push", 10.0, 0.2 * (z0 - s.walls.pos[4]), record_every=100)
    rec = r["records"]
    assert np.all(np.isfinite(r["pressure"]))
    assert rec["max_overlap"].max() <= overlap_scale(s, rec, f_before)
    # energy: the grains' kinetic energy never exceeds what they held before plus the work
    # the intruder has done on them (trapezoidal sum of F dz; measured KE 7.7e-5 J)
    f = np.abs(rec["tip_force"]) + np.abs(rec["shaft_force"])
    work = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(rec["depth"]))])
    assert np.all(rec["kinetic_energy"] <= e_before + work + f.max() * np.diff(
        rec["depth"], prepend=0.0).max())


def test_large_intruder_in_a_small_chamber():
    """D_root/D50 = 15 with the chamber only 1.2 D_root wide (about 5,000 grains), driven
    at 2 m/s (twice the paper's speed: harder, and half the steps) at the spectral time step
    (safety 0.8: the largest step the core offers; 3,010 steps), the packing's walls servoed
    at up to 2 m/s (22,000 compaction steps, against 66,000 at the default 0.5 m/s): wall
    forces, overlaps and the kinetic energy stay bounded (measured: largest overlap 0.36 R,
    wall stress 7.9 MPa, kinetic energy 1.4e-3 J against 1.3 J stored)."""
    s = loose_sample(0.018, 15.0, seed=1, wall_speed=2.0, time_step="spectral", safety=0.8)
    z0 = s.intr[I_ZTIP]
    f_before = dg.contact_table(s)["normal_force"].max()
    depth = 0.3 * (z0 - s.walls.pos[4])
    r = penetrate(s, 1e-3, "growth", 2.0, depth, record_every=200)
    rec = r["records"]
    assert np.all(np.isfinite(r["pressure"])) and r["pressure"][-10:].mean() > 0
    # it went the whole way without passing the run's overlap stop (0.5 R; the force-based
    # scale below is loose here, tens of R, since the tip force of a D_root/D50 = 15 intruder
    # is thousands of grain forces)
    assert rec["depth"][-1] == pytest.approx(depth, rel=1e-2)
    assert rec["max_overlap"].max() <= overlap_scale(s, rec, f_before)
    assert np.all(rec["wall_stress"] < 50e6)
    # kinetic energy stays well below the elastic energy stored in the sample
    assert rec["kinetic_energy"].max() < dg.elastic_energy(s)
