"""Energy conservation and the critical time step.

The Gershgorin bound of simulate/timestep.py is a guaranteed bound on the highest
frequency of the linearised contact network, so dt = safety x dt_crit with safety <= 1 must
be stable; a step a few times larger must blow up and be reported, never run silently.
"""

import math

import numpy as np
import pytest

from rootsweep.dem import diagnostics as dg
from rootsweep.dem.system import ContactLaw, InstabilityError, System, Walls
from rootsweep.dem.timestep import critical_time_step

FRICTIONLESS = ContactLaw(phi_c_deg=0.0, eta_r=0.0)


def total_energy(s):
    """Leapfrog's discrete energy at step n: elastic energy at x_n plus the kinetic term
    1/2 m v_{n-1/2} . v_{n+1/2} (and the same for spins), which leapfrog conserves exactly
    for a linear spring network; what is left is the error of contacts that open and close.
    Advances the system by one step. Returns (energy, kinetic part)."""
    e_el = dg.elastic_energy(s)
    v_old = s.by_id("vel")
    w_old = s.by_id("omg")
    s.run(1)
    inv_m, inv_i = s.by_id("inv_m"), s.by_id("inv_i")
    e_k = 0.5 * np.sum(np.einsum("ij,ij->i", v_old, s.by_id("vel")) / inv_m) + \
        0.5 * np.sum(np.einsum("ij,ij->i", w_old, s.by_id("omg")) / inv_i)
    return e_el + e_k, e_k


def vibrating(pos, rad, walls, fraction=0.01, seed=0, **kw):
    """The undamped frictionless packing with random velocities carrying `fraction` of its
    stored elastic energy (kw: more System arguments, e.g. the time step)."""
    rng = np.random.default_rng(seed)
    s = System(pos, rad, law=FRICTIONLESS, walls=Walls(pos=walls.copy()), damping=0.0)
    e_el = dg.elastic_energy(s)
    m = 1.0 / s.by_id("inv_m")
    v = rng.normal(size=(len(rad), 3))
    v *= math.sqrt(fraction * e_el / (0.5 * np.sum(m[:, None] * v * v)))
    return System(pos, rad, law=FRICTIONLESS, walls=Walls(pos=walls.copy()), damping=0.0,
                  vel=v, **kw)


def test_energy_conserved_undamped_frictionless(dense_frictionless):
    """Jammed packing at 1 MPa, random velocities with 1 % of the stored elastic energy,
    fixed walls, no damping: the total energy changes by < 1e-3 over 10,000 steps at the
    default safety factor (0.5). A wrong sign, factor or missing pair in any force breaks
    energy conservation at the percent level; measured at 0.5 on two realizations of the
    packing (the same seed compacted by two builds whose wall stiffness differs in the last
    bit) and four velocity seeds: 4e-6 to 3e-5 on one, 6e-5 to 1.4e-4 on the other."""
    s = vibrating(*dense_frictionless)
    e0, k0 = total_energy(s)
    assert k0 > 0.005 * e0
    s.run(10_000)
    e1, k1 = total_energy(s)
    assert abs(e1 - e0) / e0 < 1e-3
    assert k1 < 0.05 * e1  # it stayed a vibrating solid (no melting: the test is meaningful)
    assert s.rebuilds > 1  # the list was rebuilt while energy was kept


def test_energy_with_friction_and_rolling_decreases(dense_frictional):
    """Undamped but frictional with rolling resistance: springs store and slip dissipates,
    so the total energy can only decrease (up to the integrator's O(dt^2) fluctuation)."""
    d = dense_frictional
    rng = np.random.default_rng(1)
    v = rng.normal(scale=0.02, size=d["pos"].shape)
    s = System(d["pos"], d["rad"], walls=Walls(pos=d["walls"].copy()), damping=0.0, vel=v,
               hist_pairs=d["hist"])
    e0, _ = total_energy(s)
    prev = e0
    for _ in range(10):
        s.run(300)
        e, _ = total_energy(s)
        assert e <= prev * (1 + 1e-4)
        prev = e
    assert prev < e0


def test_rotation_limits_the_step_with_alpha_r_5(dense_frictional):
    d = dense_frictional
    s = System(d["pos"], d["rad"], walls=Walls(pos=d["walls"].copy()), hist_pairs=d["hist"])
    dt_crit, binding = critical_time_step(s)
    assert binding == "rotation"
    s_norolling = System(d["pos"], d["rad"], law=ContactLaw(eta_r=0.0),
                         walls=Walls(pos=d["walls"].copy()))
    dt_trans, binding2 = critical_time_step(s_norolling)
    assert binding2 == "translation"
    assert dt_crit < 0.75 * dt_trans


@pytest.mark.parametrize("safety", [0.5, 0.9])
def test_stable_at_and_below_the_critical_step(dense_frictional, safety):
    """Undamped, with rolling (alpha_r = 5) and random spins: bounded energy for 4000 steps."""
    d = dense_frictional
    rng = np.random.default_rng(2)
    w = rng.normal(scale=20.0, size=d["pos"].shape)
    s = System(d["pos"], d["rad"], walls=Walls(pos=d["walls"].copy()), damping=0.0,
               omg=w, safety=safety, hist_pairs=d["hist"])
    e0, _ = total_energy(s)
    s.run(4000)
    e1, _ = total_energy(s)
    assert np.isfinite(e1) and e1 < 1.01 * e0


def test_too_large_step_refused_before_compute(dense_frictional):
    d = dense_frictional
    probe = System(d["pos"], d["rad"], walls=Walls(pos=d["walls"].copy()), hist_pairs=d["hist"])
    dt_crit, _ = critical_time_step(probe)
    with pytest.raises(InstabilityError, match="exceeds the critical step.*rotation"):
        System(d["pos"], d["rad"], walls=Walls(pos=d["walls"].copy()), dt=3 * dt_crit,
               hist_pairs=d["hist"])


def test_too_large_step_detected_at_run_time(dense_frictional):
    """A step forced past the construction check (as a changing network could make it) is
    caught when the run starts, and mid-run by the blow-up detection. Without the check, an
    8x step gives spins of ~7,500 rad/s in a static packing, bounded by the plastic caps:
    garbage that no NaN check would see."""
    d = dense_frictional
    s = System(d["pos"], d["rad"], walls=Walls(pos=d["walls"].copy()), damping=0.0,
               hist_pairs=d["hist"])
    s.dt *= 8.0
    with pytest.raises(InstabilityError, match="exceeds the critical step"):
        s.run(20_000)
    # bypassing that check too, the blow-up detection stops a 16x step with its cause
    s2 = System(d["pos"], d["rad"], walls=Walls(pos=d["walls"].copy()), damping=0.0,
                hist_pairs=d["hist"])
    s2.dt *= 16.0
    s2.check_time_step = lambda: None
    with pytest.raises(InstabilityError, match="time step is too large"):
        s2.run(20_000)


def test_a_priori_step_bounds_the_network_step(dense_frictional):
    """The a-priori step used for loose clouds (12 contacts per grain) is below the critical
    step of the real dense network."""
    from rootsweep.dem.timestep import a_priori_time_step
    d = dense_frictional
    s = System(d["pos"], d["rad"], walls=Walls(pos=d["walls"].copy()), hist_pairs=d["hist"])
    dt_crit, _ = critical_time_step(s)
    assert a_priori_time_step(d["rad"], 2650.0, ContactLaw(), 12) < dt_crit
