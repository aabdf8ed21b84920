"""The spectral critical step (dem/spectrum.py, issue 14).

The operator is checked three ways: against closed-form spectra (two spheres, a chain
between two walls), against the linearisation of the real force kernel (one step of the
integrator with a tiny displacement field: K q = -dF), and dynamically (a step 2 % above
2 / sqrt(lambda_max) grows, 2 % below does not: the estimate is tight, not only safe).
"""

import math

import numpy as np
import pytest

from rootsweep.dem import diagnostics as dg
from rootsweep.dem.spectrum import largest_eigenvalue, spectral_time_step, stiffness_product
from rootsweep.dem.system import ContactLaw, InstabilityError, System, Walls
from rootsweep.dem.timestep import critical_time_step
from rootsweep.dem.walls import ABSENT

FRICTIONLESS = ContactLaw(phi_c_deg=0.0, eta_r=0.0)
R = 0.5e-3


def _no_walls():
    w = Walls.box(-1.0, 1.0)
    w.mode[:] = ABSENT
    return w


def test_two_spheres_closed_form():
    """One frictionless contact: the only non-zero mode is the normal one,
    lambda = Kn (1/m_i + 1/m_j)."""
    r1, r2 = R, 0.7 * R
    pos = np.array([[0.0, 0.0, 0.0], [r1 + r2 - 1e-7, 0.0, 0.0]])
    s = System(pos, np.array([r1, r2]), law=FRICTIONLESS, walls=_no_walls(), damping=0.0)
    lam, _ = largest_eigenvalue(s, tol=1e-12)
    kn = 2.0 * s.law.Ec * r1 * r2 / (r1 + r2)
    assert lam == pytest.approx(kn * (s.inv_m[0] + s.inv_m[1]), rel=1e-10)


def test_chain_between_walls_closed_form():
    """N equal frictionless spheres in a row between two walls, every contact (walls too)
    of stiffness Kn = Ec R: a fixed-fixed spring chain, lambda_k = 4 Kn/m sin^2(k pi/(2N+2))."""
    n, delta = 12, 2e-8
    x = R - delta / 2 + np.arange(n) * (2 * R - delta)
    pos = np.column_stack([x, np.zeros(n), np.zeros(n)])
    w = _no_walls()
    w.mode[0] = w.mode[1] = 0  # FIXED
    w.pos[0], w.pos[1] = 0.0, x[-1] + R - delta / 2
    s = System(pos, np.full(n, R), law=FRICTIONLESS, walls=w, damping=0.0)
    lam, _ = largest_eigenvalue(s, tol=1e-12)
    kn = s.law.Ec * R
    m = 1.0 / s.inv_m[0]
    exact = 4 * kn / m * math.sin(n * math.pi / (2 * n + 2)) ** 2
    assert lam == pytest.approx(exact, rel=1e-9)
    # the Gershgorin bound is above, by less than its worst case of 4 Kn / m
    dt_g = critical_time_step(s)[0]
    assert 4.0 / dt_g ** 2 >= lam


def _step_force(pos, rad, walls, law, q_u=None, q_w=None, dt=1e-7):
    """Forces and torques (internal order) at the displaced state: one step with velocities
    that drift the grains by q_u and turn the springs by the relative motion (q_u, q_w),
    the grains 1e15 times heavier (the kicks move nothing), then the velocities zeroed and
    a second step, whose forces are those of the displaced positions and springs."""
    n = len(rad)
    v = np.zeros((n, 3)) if q_u is None else q_u / dt
    w = np.zeros((n, 3)) if q_w is None else q_w / dt
    s = System(pos, rad, density=2650e15, law=law, walls=Walls(pos=walls.copy()),
               damping=0.0, dt=dt, vel=v, omg=w)
    s.run(1)
    s.vel[:] = 0.0
    s.omg[:] = 0.0
    s.run(1)
    return s.frc.copy(), s.trq.copy(), s


@pytest.mark.parametrize("law", [FRICTIONLESS, ContactLaw()], ids=["frictionless", "table1"])
def test_operator_is_the_force_kernels_linearisation(dense_frictionless, law):
    """K q from the operator equals -dF of the real kernel (simulate.advance) for a random
    displacement of 1e-3 of the mean overlap: springs start empty, so no cap is reached and
    no contact opens; the geometric stiffness left out is of relative size delta / R."""
    pos, rad, walls = dense_frictionless
    rng = np.random.default_rng(7)
    eps = 1e-10
    q_u = rng.normal(size=pos.shape) * eps
    q_w = rng.normal(size=pos.shape) * eps / R
    f0, t0, s = _step_force(pos, rad, walls, law)
    f1, t1, _ = _step_force(pos, rad, walls, law, q_u, q_w)
    df = -np.concatenate([f1 - f0, t1 - t0], axis=1)
    # the operator at the same (start) state, unscaled: sqrt(1/m) = sqrt(1/I) = 1
    s0 = System(pos, rad, law=law, walls=Walls(pos=walls.copy()), damping=0.0)
    q = np.concatenate([q_u, q_w], axis=1)[s0.ids]
    one = np.ones(len(rad))
    kq = stiffness_product(q, s0.pos, s0.rad, one, one, s0.row, s0.pj, law.Ec, law.alpha_s,
                           law.alpha_r, law.tan_phi > 0, law.rolling, s0.walls.pos,
                           s0.walls.mode, s0.intr)
    assert np.array_equal(s.ids, s0.ids)
    # the left-out geometric stiffness of a contact is F / d = Kn delta / d across n: on a
    # grain with up to 12 contacts it adds at most 12 max(delta / d) of the Kn scale
    i = np.repeat(np.arange(s0.n), np.diff(s0.row))
    d = np.linalg.norm(s0.pos[s0.pj] - s0.pos[i], axis=1)
    delta = s0.rad[i] + s0.rad[s0.pj] - d
    tol = 12 * np.max(delta[delta > 0] / d[delta > 0])
    scale = np.abs(kq[:, :3]).max()  # forces [N]; torques are compared on the scale R F
    assert scale > 0
    err_f = np.abs(kq[:, :3] - df[:, :3]).max() / scale
    err_t = np.abs(kq[:, 3:] - df[:, 3:]).max() / (R * scale)
    print("tolerance", tol, "errors", err_f, err_t, "torque scale", np.abs(df[:, 3:]).max() / (R * scale))
    assert err_f < tol and err_t < tol


def test_operator_symmetric_positive(dense_frictional):
    d = dense_frictional
    s = System(d["pos"], d["rad"], walls=Walls(pos=d["walls"].copy()), hist_pairs=d["hist"])
    rng = np.random.default_rng(3)
    x, y = rng.normal(size=(2, s.n, 6))
    args = (s.pos, s.rad, np.sqrt(s.inv_m), np.sqrt(s.inv_i), s.row, s.pj, s.law.Ec,
            s.law.alpha_s, s.law.alpha_r, True, True, s.walls.pos, s.walls.mode, s.intr)
    ax, ay = stiffness_product(x, *args), stiffness_product(y, *args)
    assert np.sum(x * ay) == pytest.approx(np.sum(y * ax), rel=1e-10)
    assert np.sum(x * ax) > 0
    # the spectrum lies below the Gershgorin bound, and not far below it
    lam, _ = largest_eigenvalue(s)
    lam_g = 4.0 / critical_time_step(s)[0] ** 2
    assert 0.3 * lam_g < lam <= lam_g


def _perturbed(pos, rad, walls, law, frac):
    s = System(pos, rad, law=law, walls=Walls(pos=walls.copy()), damping=0.0)
    dt_s, _ = spectral_time_step(s, tol=1e-8)
    e_el = dg.elastic_energy(s)
    rng = np.random.default_rng(0)
    m = 1.0 / s.by_id("inv_m")
    v = rng.normal(size=(len(rad), 3))
    v *= math.sqrt(1e-6 * e_el / (0.5 * np.sum(m[:, None] * v * v)))
    s = System(pos, rad, law=law, walls=Walls(pos=walls.copy()), damping=0.0, vel=v,
               dt=frac * dt_s, time_step="spectral", safety=frac,
               spectral_state=[4.0 / dt_s ** 2, 4.0 / critical_time_step(s)[0] ** 2, 0, 1])
    return s


@pytest.fixture
def unchecked(monkeypatch):
    """The run-time refusal of a step above the critical one switched off, to see what such
    a step does."""
    monkeypatch.setattr(System, "check_time_step", lambda self: None)


def test_two_percent_above_the_spectral_step_grows(dense_frictionless, unchecked):
    """Undamped frictionless packing, tiny random velocities: at 0.98 x 2/sqrt(lambda_max)
    leapfrog conserves its (shadow) energy, so the kinetic energy stays below the energy the
    run started with (elastic + kinetic; the packing may relax and creep, which converts one
    into the other: measured speeds 0.07-1.4 m/s depending on the packing's bits); at 1.02 x
    the unstable mode grows exponentially until the run blows up."""
    pos, rad, walls = dense_frictionless
    below = _perturbed(pos, rad, walls, FRICTIONLESS, 0.98)
    e0 = dg.elastic_energy(below) + dg.kinetic_energy(below)
    below.run(2000)
    assert np.all(np.isfinite(below.vel))
    assert dg.kinetic_energy(below) < e0
    above = _perturbed(pos, rad, walls, FRICTIONLESS, 1.02)
    with pytest.raises(InstabilityError):
        above.run(2000)


def test_caps_do_not_hide_a_spectral_instability(dense_frictionless, unchecked):
    """With friction and rolling the top modes are spins; above the spectral step the caps
    of eqs. 2-3 bound them, so the run goes on, but the spins are 100 times those below."""
    pos, rad, walls = dense_frictionless
    spins = []
    for frac in (0.98, 1.02):
        s = _perturbed(pos, rad, walls, ContactLaw(), frac)
        s.run(2000)
        spins.append(np.abs(s.omg).max())
    assert spins[1] > 30 * spins[0]


def test_spectral_mode_sets_and_follows_the_step(dense_frictional):
    d = dense_frictional
    s = System(d["pos"], d["rad"], walls=Walls(pos=d["walls"].copy()), hist_pairs=d["hist"],
               time_step="spectral", safety=0.8)
    dt_s, _ = spectral_time_step(s)
    assert s.dt == pytest.approx(0.8 * dt_s, rel=1e-3)
    assert s.dt > 0.8 * critical_time_step(s)[0]  # longer than the Gershgorin one
    solves = s.spectral_state[3]
    s.run(2500)
    assert s.spectral_state[3] > solves  # re-solved after SPECTRAL_EVERY steps


def test_energy_at_the_spectral_step(dense_frictionless):
    """Undamped frictionless packing with 1 % of its elastic energy as random velocities (as
    test_energy_timestep): leapfrog's discrete energy at 0.5 x the spectral step (0.9 x the
    Gershgorin bound here) drifts by < 3e-3 over 10,000 steps (measured 4.8e-4 to 1.4e-3 on
    two realizations of the packing; 4e-6 to 1.4e-4 at 0.5 x Gershgorin). The drift comes
    from contacts that open and close within a step, not from the linear network: it grows
    steeply with dt (1.9e-3 at 0.6, 5.4e-3 at 0.7; at 0.8 the run blows up after 5,000
    steps, measured on the first realization), so an undamped scene stays near 0.5 even
    though its linear network is stable up to 0.98 (test above)."""
    from test_energy_timestep import total_energy, vibrating
    s = vibrating(*dense_frictionless, time_step="spectral", safety=0.5)
    e0, _ = total_energy(s)
    s.run(10_000)
    e1, k1 = total_energy(s)
    print("energy drift", abs(e1 - e0) / e0)
    assert abs(e1 - e0) / e0 < 3e-3
    assert k1 < 0.05 * e1


def test_unconverged_lanczos_falls_back_to_gershgorin(dense_frictional, monkeypatch):
    """An unconverged Ritz value lies below lambda_max: the step is then taken from the
    guaranteed bound, never from it."""
    from scipy.sparse.linalg import ArpackNoConvergence

    from rootsweep.dem import spectrum

    def fail(*a, **k):
        raise ArpackNoConvergence("no convergence", np.array([1.0]), np.ones((1, 1)))
    monkeypatch.setattr(spectrum, "largest_eigenvalue", fail)
    d = dense_frictional
    s = System(d["pos"], d["rad"], walls=Walls(pos=d["walls"].copy()), hist_pairs=d["hist"],
               time_step="spectral", safety=0.8)
    assert s.dt == pytest.approx(0.8 * critical_time_step(s)[0], rel=1e-12)

