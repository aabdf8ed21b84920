"""Objectivity of the incremental springs: under a rigid-body rotation of a pair the stored
shear force and rolling moment turn with the pair and keep their magnitude (no spurious
increment, no shrinking). Without the twist term a spin about the normal would leave the
springs fixed in space; without the projection a tilt of the normal would leave a normal
component in the 'tangential' force."""

import math

import numpy as np
import pytest

from rootsweep.dem.system import ContactLaw, System

R = 0.5e-3


def pair(delta, omega, spin_axis, hist):
    """Two equal spheres along x, overlapping by delta, moving as one rigid body with
    angular velocity omega about spin_axis through the midpoint (held: infinite mass)."""
    pos = np.array([[-(R - 0.5 * delta), 0.0, 0.0], [R - 0.5 * delta, 0.0, 0.0]])
    w = omega * np.asarray(spin_axis, float)
    vel = np.cross(w, pos)
    omg = np.array([w, w])
    s = System(pos, [R, R], law=ContactLaw(phi_c_deg=89.0), vel=vel, omg=omg, damping=0.0,
               dt=1e-8, skin=0.5 * R, hist_pairs=([0], [1], [hist]))
    s.inv_m[:] = 0.0
    s.inv_i[:] = 0.0
    return s


def springs(s):
    k = np.flatnonzero(np.any(s.hist != 0, axis=1))[0]
    i = np.repeat(np.arange(s.n), np.diff(s.row))[k]
    sign = 1.0 if s.ids[i] == 0 else -1.0
    return sign * s.hist[k, :3], sign * s.hist[k, 3:]


def test_spin_about_the_normal_turns_the_springs():
    fs0, mr0 = 0.01, 2e-6
    omega, theta = 1000.0, 0.5
    s = pair(2e-3 * R, omega, (1, 0, 0), [0, fs0, 0, 0, mr0, 0])
    s.run(int(round(theta / (omega * s.dt))))
    fs, mr = springs(s)
    np.testing.assert_allclose(fs, fs0 * np.array([0, math.cos(theta), math.sin(theta)]),
                               atol=1e-5 * fs0)
    np.testing.assert_allclose(mr, mr0 * np.array([0, math.cos(theta), math.sin(theta)]),
                               atol=1e-5 * mr0)


def test_rotation_of_the_normal_turns_the_springs():
    """Rigid rotation about z by 0.01 rad. The held grains move on straight tangents, so the
    motion is rigid only to second order: the pair opens by d theta^2 / 2 and the contact
    point slips by about d omega^3 t^3 / 6, a spurious shear increment of 1.2e-5 N against the
    stored 1 N; hence the 1e-4 and 3e-3 tolerances. Without turning with the plane the force
    would keep its direction (angle 0)."""
    fs0 = 1.0
    omega, theta = 1000.0, 0.01
    s = pair(2e-2 * R, omega, (0, 0, 1), [0, fs0, 0, 0, 0, 0])
    s.run(int(round(theta / (omega * s.dt))))
    fs, _ = springs(s)
    assert np.linalg.norm(fs) == pytest.approx(fs0, rel=1e-4)
    ang = math.atan2(-fs[0], fs[1])
    assert ang == pytest.approx(math.atan(theta), rel=3e-3)
