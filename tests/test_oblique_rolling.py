"""Frictional and rolling contacts against analytic results.

Oblique impact on a rigid frictional plane (the sphere-surface kernel the intruder uses).
With alpha_s = 2/7 and I = 2/5 m R^2 the tangential oscillator of the contact point
(stiffness Ks, effective mass 2m/7) has exactly the normal frequency sqrt(Kn/m), so the
ratio of tangential to normal spring force is constant while the contact sticks. The
linear-spring/Coulomb impact then has a closed form (cf. Maw, Barber & Fawcett 1976):

* v_tc0 / v_n <= 3.5 mu : sticks throughout, the contact-point tangential velocity reverses
  (v_tc' = -v_tc0), tangential impulse J = -(4/7) m v_tc0;
* v_tc0 / v_n >  3.5 mu : slides throughout, J = -2 mu m v_n.

Centre velocity v_x' = v_x + J/m and spin omega_y' = -R J / I.  The time step is T/4000,
leapfrog errors are O((omega dt)^2) ~ 1e-6; the 1 % tolerance leaves room for the last-step
discretisation of the contact end, while a factor error in mu or in the lever arm (R vs 2R)
or a missing rotation term changes the results by > 10 %.
"""

import math

import numpy as np
import pytest
from numba import njit

from rootsweep.dem.contact_law import sphere_surface
from rootsweep.dem.integrator import kick_drift
from rootsweep.dem.system import ContactLaw, System

R = 0.5e-3
RHO = 2650.0
M = 4.0 / 3.0 * math.pi * RHO * R ** 3
I = 0.4 * M * R ** 2


@njit
def sphere_on_plane(z0, vx, vz, wy, ec, alpha_s, alpha_r, tan_phi, eta_r, dt, nsteps,
                    press, rolling):
    """Integrate one sphere on the plane z = 0 (normal +z) with sphere_surface.

    press: constant extra force pushing the sphere onto the plane (-z).
    Returns final (x, z, vx, vz, wy), the largest |Mr| / (eta_r Fn R) ratio seen and the
    number of steps in contact."""
    x = 0.0
    z = z0
    m = 4.0 / 3.0 * math.pi * 2650.0 * R ** 3
    inertia = 0.4 * m * R ** 2
    fs = np.zeros(3)
    mr = np.zeros(3)
    worst = 0.0
    n_in = 0
    for _ in range(nsteps):
        gap = z - R
        touch, delta, fx, fy, fz, tx, ty, tz, f0, f1, f2, m0, m1, m2 = sphere_surface(
            gap, 0.0, 0.0, 1.0, R, vx, 0.0, vz, 0.0, wy, 0.0, 0.0, 0.0, 0.0,
            fs[0], fs[1], fs[2], mr[0], mr[1], mr[2],
            dt, ec, alpha_s, alpha_r, tan_phi, eta_r, True, rolling)
        fs[0], fs[1], fs[2] = f0, f1, f2
        mr[0], mr[1], mr[2] = m0, m1, m2
        if touch:
            n_in += 1
            fn = ec * R * delta
            if eta_r > 0 and fn > 0:
                worst = max(worst, math.sqrt(m0 * m0 + m1 * m1 + m2 * m2) / (eta_r * fn * R))
        x, vx = kick_drift(x, vx, fx, 1.0 / m, dt, 0.0)
        z, vz = kick_drift(z, vz, fz - press, 1.0 / m, dt, 0.0)
        _, wy = kick_drift(0.0, wy, ty, 1.0 / inertia, dt, 0.0)
    return x, z, vx, vz, wy, worst, n_in


def impact(ratio, mu, alpha_s=2.0 / 7.0):
    ec = 5e8
    T = math.pi * math.sqrt(M / (ec * R))
    dt = T / 4000
    vn = 0.1
    vx = ratio * vn
    z0 = R + 1e-3 * R
    n = int(3 * T / dt) + int(z0 - R) + 200
    x, z, vx1, vz1, wy1, _, n_in = sphere_on_plane(z0, vx, -vn, 0.0, ec, alpha_s, 0.0, mu,
                                                   0.0, dt, n, 0.0, False)
    assert z > R and n_in > 0
    return vx, vn, vx1, vz1, wy1


@pytest.mark.parametrize("ratio", [0.2, 0.5, 0.9])
def test_oblique_impact_sticking(ratio):
    mu = math.tan(math.radians(19.0))  # 3.5 mu = 1.205: these incidences stick
    vx, vn, vx1, vz1, wy1 = impact(ratio, mu)
    vtc0 = vx
    assert vz1 == pytest.approx(vn, rel=1e-3)
    assert vx1 - R * wy1 == pytest.approx(-vtc0, rel=1e-2)  # contact velocity reverses
    assert vx1 == pytest.approx(vx - 4.0 / 7.0 * vtc0, rel=1e-2)
    assert wy1 == pytest.approx(10.0 / 7.0 * vtc0 / R, rel=1e-2)


@pytest.mark.parametrize("ratio", [1.5, 3.0, 6.0])
@pytest.mark.parametrize("alpha_s", [2.0 / 7.0, 0.3])
def test_oblique_impact_sliding(ratio, alpha_s):
    mu = math.tan(math.radians(19.0))
    vx, vn, vx1, vz1, wy1 = impact(ratio, mu, alpha_s)
    assert vz1 == pytest.approx(vn, rel=1e-3)
    assert vx1 == pytest.approx(vx - 2.0 * mu * vn, rel=1e-2)
    assert wy1 == pytest.approx(5.0 * mu * vn / R, rel=1e-2)


def test_rolling_sphere_is_stopped_by_rolling_resistance():
    """A sphere rolling without slip on a plane, pressed by a force P: the plastic rolling
    moment eta_r P R dissipates the kinetic energy 0.7 m v0^2 over a distance
    d = 0.7 m v0^2 / (eta_r P). Rolling without slip needs a friction force
    eta_r P / 1.4 < mu P, so mu = tan 30 deg here (at 19 deg the contact would also slide).
    The elastic rolling travel eta_r P R^2 / Kr is 3000 times shorter than d. Without
    rolling resistance the sphere keeps rolling."""
    ec, eta_r = 5e8, 0.55
    mu = math.tan(math.radians(30.0))
    P = 0.01
    delta0 = P / (ec * R)
    T = math.pi * math.sqrt(M / (ec * R))
    dt = T / 200
    v0 = 0.5
    d_expected = 0.7 * M * v0 ** 2 / (eta_r * P)
    nsteps = int(1.5 * (2 * d_expected / v0) / dt)
    x, z, vx, vz, wy, worst, _ = sphere_on_plane(R - delta0, v0, 0.0, v0 / R, ec, 0.3, 5.0,
                                                 mu, eta_r, dt, nsteps, P, True)
    assert abs(vx) < 0.01 * v0  # at rest (only the elastic oscillation is left)
    assert x == pytest.approx(d_expected, rel=0.02)
    assert worst <= 1.0 + 1e-12
    # control: the same without rolling resistance rolls on at v0
    x2, _, vx2, _, _, _, _ = sphere_on_plane(R - delta0, v0, 0.0, v0 / R, ec, 0.3, 5.0,
                                             mu, 0.0, dt, nsteps, P, False)
    assert vx2 == pytest.approx(v0, rel=1e-3)


def pinned_pair(omega0, law):
    """Sphere i fixed, sphere j held in place but free to spin, pressed together so that
    the normal force is Kn * delta. The spin of j loads only the rolling spring when the
    contact is frictionless in shear (phi_c = 0)."""
    delta = 2e-4 * R
    pos = np.array([[0.0, 0.0, 0.0], [2 * R - delta, 0.0, 0.0]])
    omg = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, omega0]])
    s = System(pos, [R, R], law=law, damping=0.0, omg=omg, dt=1e-8, skin=0.1 * R)
    s.inv_m[:] = 0.0  # both held in place
    s.inv_i[s.ids == 0] = 0.0  # i cannot rotate
    return s, delta


def test_rolling_spring_elastic_below_cap():
    law = ContactLaw(phi_c_deg=0.0, eta_r=0.55)
    kr = law.alpha_r * R * R * law.alpha_s * law.Ec * R
    fn = law.Ec * R * 2e-4 * R
    cap = law.eta_r * fn * R
    w0 = 0.5 * cap / math.sqrt(kr * I)  # peak moment sqrt(Kr I) w0 = half the cap
    s, _ = pinned_pair(w0, law)
    period = 2 * math.pi * math.sqrt(I / kr)
    n = int(round(period / s.dt))
    peak = 0.0
    for _ in range(n // 20):
        s.run(20)
        peak = max(peak, np.abs(s.hist[:, 5]).max())
    assert peak == pytest.approx(math.sqrt(kr * I) * w0, rel=1e-2)
    s.run(n - 20 * (n // 20))
    assert s.by_id("omg")[1, 2] == pytest.approx(w0, rel=1e-2)  # back after one period


def test_rolling_moment_capped():
    law = ContactLaw(phi_c_deg=0.0, eta_r=0.55)
    kr = law.alpha_r * R * R * law.alpha_s * law.Ec * R
    fn = law.Ec * R * 2e-4 * R
    cap = law.eta_r * fn * R
    w0 = 5.0 * cap / math.sqrt(kr * I)
    s, _ = pinned_pair(w0, law)
    ratios = []
    for _ in range(200):
        s.run(10)
        mr = np.linalg.norm(s.hist[:, 3:6], axis=1).max()
        ratios.append(mr / cap)
    assert max(ratios) <= 1.0 + 1e-9
    assert max(ratios) == pytest.approx(1.0, rel=1e-6)  # it does reach the cap (plastic)
    # plastic rolling dissipates: the spin decays, it does not oscillate back to +w0
    assert s.by_id("omg")[1, 2] < 0.999 * w0
