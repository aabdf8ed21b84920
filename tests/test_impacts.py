"""Binary impacts against the analytic linear-spring solution.

For an undamped linear spring the contact lasts T = pi sqrt(m*/Kn) and the restitution is 1.
The time step is T/2000, so the contact time is resolved to 0.05 %: the 0.5 % tolerance is
ten times the resolution and far below any factor error (a factor 2 in Kn moves T by 41 %).
"""

import math

import numpy as np
import pytest

from rootsweep.dem.system import ContactLaw, System, Walls

R = 0.5e-3
RHO = 2650.0
FRICTIONLESS = ContactLaw(phi_c_deg=0.0, eta_r=0.0)


def mass(r):
    return 4.0 / 3.0 * math.pi * RHO * r ** 3


def collide(system, touching, max_steps=200_000):
    """Step until the contact has come and gone; returns (contact steps)."""
    steps_in = 0
    started = False
    for _ in range(max_steps):
        system.run(1)
        t = touching(system)
        if t:
            started = True
            steps_in += 1
        elif started:
            return steps_in
    raise AssertionError("the contact never ended")


@pytest.mark.parametrize("r1,r2", [(R, R), (R, 0.6 * R)])
def test_head_on_sphere_sphere(r1, r2):
    law = FRICTIONLESS
    kn = 2 * law.Ec * r1 * r2 / (r1 + r2)
    m1, m2 = mass(r1), mass(r2)
    mstar = m1 * m2 / (m1 + m2)
    T = math.pi * math.sqrt(mstar / kn)
    gap = 1e-3 * r2
    pos = np.array([[0.0, 0.0, 0.0], [r1 + r2 + gap, 0.0, 0.0]])
    vel = np.array([[0.3, 0.0, 0.0], [-0.5, 0.0, 0.0]])
    s = System(pos, [r1, r2], law=law, damping=0.0, vel=vel, dt=T / 2000, skin=0.5 * r2)
    p0 = m1 * s.by_id("vel")[0] + m2 * s.by_id("vel")[1]
    v_rel0 = vel[1, 0] - vel[0, 0]

    def touching(sy):
        p = sy.by_id("pos")
        return np.linalg.norm(p[1] - p[0]) < r1 + r2

    n_in = collide(s, touching)
    v = s.by_id("vel")
    assert n_in * s.dt == pytest.approx(T, rel=5e-3)
    e = -(v[1, 0] - v[0, 0]) / v_rel0
    assert e == pytest.approx(1.0, abs=5e-3)
    p1 = m1 * v[0] + m2 * v[1]
    assert np.linalg.norm(p1 - p0) <= 1e-12 * (m1 * 0.3 + m2 * 0.5)


@pytest.mark.parametrize("wall", [0, 1, 4, 5])
def test_head_on_sphere_wall(wall):
    law = FRICTIONLESS
    kn = law.Ec * R  # rigid wall: the particle's own radius for the other body
    T = math.pi * math.sqrt(mass(R) / kn)
    axis, side = wall // 2, wall % 2
    walls = Walls.box(-2e-3, 2e-3)
    pos = np.zeros((1, 3))
    start = walls.pos[wall] + (1 if side == 0 else -1) * (R + 1e-6)
    pos[0, axis] = start
    vel = np.zeros((1, 3))
    v0 = 0.2 * (-1 if side == 0 else 1)  # towards the wall
    vel[0, axis] = v0
    s = System(pos, [R], law=law, walls=walls, damping=0.0, vel=vel, dt=T / 2000, skin=0.1 * R)

    def touching(sy):
        return abs(sy.pos[0, axis] - walls.pos[wall]) < R

    n_in = collide(s, touching)
    assert n_in * s.dt == pytest.approx(T, rel=5e-3)
    assert -s.vel[0, axis] / v0 == pytest.approx(1.0, abs=5e-3)
    # the other components stay exactly zero
    others = [a for a in range(3) if a != axis]
    assert np.all(s.vel[0, others] == 0.0)
