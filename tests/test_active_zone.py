"""Active zone (frozen grains far from the tip) and the wall-reach switch.

Each test builds a few grains by hand so that the expected outcome is exact: a frozen grain
does not move, a pair of frozen grains is not computed, a moving grain sees a frozen one
exactly as a grain at rest, and the wake rules fire."""

import numpy as np
import pytest

from rootsweep.dem.intruder import make_intruder
from rootsweep.dem.system import ConfigError, ContactLaw, System, Walls

R = 0.5e-3
TIP = np.array([0.0, 0.0, 0.05])  # apex far above the grains (their zone is empty)


def scene(pos, vel=None, tip=TIP, zone=(2e-3, 1e-3, 1e-2, 1)):
    intr = make_intruder(tip[:2], tip[2], 1e-3, 30.0, tip[2] + 0.1)
    s = System(np.array(pos, float), np.full(len(pos), R), law=ContactLaw(), dt=1e-7,
               vel=None if vel is None else np.array(vel, float), intruder=intr)
    if zone is not None:
        s.set_active_zone(*zone)
    return s


def test_slow_far_grains_freeze_and_are_not_integrated():
    """Two overlapping grains far from the tip, at rest: both freeze at the first zone
    check; their pair is skipped (springs untouched) and neither moves although they
    overlap. Without the zone they push each other apart."""
    pos = [[0.0, 0.0, 0.0], [1.9 * R, 0.0, 0.0]]
    s = scene(pos)
    s.run(200)
    assert list(s.by_id("frozen")) == [1, 1]
    np.testing.assert_array_equal(s.by_id("pos"), np.array(pos))
    assert np.all(s.hist == 0.0)
    ref = scene(pos, zone=None)
    ref.run(200)
    assert ref.by_id("pos")[1, 0] > 1.9 * R  # they separate when integrated


def test_moving_grain_sees_a_frozen_grain_as_a_grain_at_rest():
    """A grain slower than the wake speed presses on a frozen one: the force on it equals,
    to the last bit, the force of the same contact with the other grain at rest and
    integrated (the pair is computed the same way); the frozen grain stays put."""
    # a light touch (overlap 1e-5 R): the rebound stays below the wake speed
    pos = [[0.0, 0.0, 0.0], [(2.0 - 1e-5) * R, 0.0, 0.0]]
    vel = [[0.0, 0.0, 0.0], [-5e-3, 0.0, 0.0]]  # above v_freeze 1e-3, below v_wake 1e-2
    s = scene(pos, vel)
    ref = scene(pos, vel, zone=None)
    s.run(1)
    ref.run(1)
    assert list(s.by_id("frozen")) == [1, 0]
    np.testing.assert_array_equal(s.by_id("frc")[1], ref.by_id("frc")[1])
    np.testing.assert_array_equal(s.by_id("pos")[1], ref.by_id("pos")[1])
    np.testing.assert_array_equal(s.by_id("pos")[0], np.array(pos[0]))
    assert ref.by_id("pos")[0, 0] != 0.0
    s.run(50)
    np.testing.assert_array_equal(s.by_id("pos")[0], np.array(pos[0]))


def test_fast_neighbour_wakes_a_frozen_grain():
    """A neighbour faster than the wake speed wakes the frozen grain (from the next step),
    which then moves."""
    pos = [[0.0, 0.0, 0.0], [2.02 * R, 0.0, 0.0]]  # 0.02 R apart: within the Verlet skin
    s = scene(pos)
    s.run(2)
    assert list(s.by_id("frozen")) == [1, 1]
    s.frozen[s.ids == 1] = 0
    s.vel[s.ids == 1, 0] = -0.5  # > v_wake: the grain moves towards the frozen one
    s.zone = (s.zone[0], s.zone[1], s.zone[2], 10 ** 6)  # no zone check: only the wake rule
    s.run(1)
    assert s.by_id("frozen")[0] == 0
    s.run(1000)
    assert s.by_id("pos")[0, 0] < 0.0  # pushed away once awake


def test_touching_the_intruder_wakes_a_grain():
    """A frozen grain pressed by the intruder's shaft (far above the tip apex, outside the
    zone radius) wakes."""
    tip = np.array([0.0, 0.0, -0.01])  # apex 10 mm below; the shaft (radius 0.5 mm) passes z = 0
    pos = [[0.5e-3 + R - 0.01 * R, 0.0, 0.0]]  # overlaps the shaft by 0.01 R
    s = scene(pos, tip=tip)
    s.info[3] = 1.0  # zone check at the first step
    s.frozen[:] = 1
    s.run(1)
    assert s.by_id("frozen")[0] == 0
    s.run(100)
    assert s.by_id("pos")[0, 0] > pos[0][0]


def test_the_tip_coming_near_wakes_grains():
    pos = [[0.0, 0.0, 0.0]]
    s = scene(pos)
    s.run(2)
    assert s.by_id("frozen")[0] == 1
    s.intr[3] = 1.5e-3  # apex 1.5 mm above the grain: inside the 2 mm zone
    s.run(2)
    assert s.by_id("frozen")[0] == 0


def test_bad_active_zone_input():
    s = scene([[0.0, 0.0, 0.0]], zone=None)
    with pytest.raises(ConfigError, match="active_zone radius"):
        s.set_active_zone(0.0, 1e-3, 1e-2, 10)
    with pytest.raises(ConfigError, match="wake speed"):
        s.set_active_zone(1e-3, 1e-2, 1e-3, 10)


def test_unreached_fixed_walls_are_skipped_without_changing_the_result():
    """A grain flies towards a fixed wall: the switch turns the wall off while no grain can
    reach it before the next rebuild and back on in time; the trajectory (bounce included)
    is bit-identical to computing every wall for every grain."""
    def run(skip):
        s = System(np.array([[5e-3, 2e-3, 2e-3]]), [R], law=ContactLaw(), dt=1e-7,
                   vel=np.array([[2.0, 0.0, 0.0]]), walls=Walls.box(0.0, 8e-3))
        s.skip_unreached_walls = skip
        seen = []
        for _ in range(100):
            s.run(200)
            seen.append(s.wall_on.copy())
        return s, np.array(seen)
    a, seen_a = run(True)
    b, seen_b = run(False)
    assert a.state_sha256() == b.state_sha256()
    assert a.by_id("vel")[0, 0] < 0.0  # it bounced off the x_max wall
    assert seen_a[:, 1].min() == 0 and seen_a[:, 1].max() == 1  # off, then on near it
    assert np.all(seen_b == 1)


def test_active_zone_is_refused_with_servo_walls():
    """Frozen grains would not follow servo walls: refused before any step, naming the keys."""
    from rootsweep.scenes.penetration import penetrate
    intr = make_intruder((4e-3, 4e-3), 4e-3, 1e-3, 30.0, 0.1)
    s = System(np.array([[1e-3, 1e-3, 1e-3]]), [R], law=ContactLaw(), dt=1e-7,
               walls=Walls.box(0.0, 8e-3), intruder=intr)
    az = dict(per_root=1.5, per_d50=4.0, freeze_fraction=0.01, wake_fraction=0.03, every=50)
    with pytest.raises(ConfigError, match="active_zone needs penetration.walls"):
        penetrate(s, 1e-3, "growth", 1.0, 1e-3, walls="servo", active_zone=az)
    assert s.steps == 0
    az_bad = dict(az, freeze_fraction=0.05, wake_fraction=0.01)
    with pytest.raises(ConfigError, match="freeze_fraction"):
        penetrate(s, 1e-3, "growth", 1.0, 1e-3, active_zone=az_bad)
