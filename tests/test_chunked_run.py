"""Travel until steady: a tall chamber, the travel limit, and a run that stops as soon as
its pressure passes the steady-state test, or at the limit with the verdict 'not steady'.

The sample is small and loosely compacted (CI); what is tested is the stopping logic and
the geometry, not the value of the pressure."""

import math

import numpy as np
import pytest

from rootsweep import config as cfgmod
from rootsweep.analysis.steady_state import SteadyRule, replay_stop, steady_test
from rootsweep.dem.intruder import I_ZTIP
from rootsweep.dem.system import ConfigError
from rootsweep.scenes.penetration import penetrate, stop_confirm, stop_rule, travel_limit
from rootsweep.scenes.sample import compact

D50 = 1e-3
RATIO = 2.0


@pytest.fixture(scope="module")
def tall_sample():
    """A 6 D50 wide, 14 D50 tall chamber, the tip 10 D50 above the bottom wall."""
    cfg = cfgmod.validate({"sample": {
        "D_chamber": 0.006, "H_chamber": 0.014, "porosity": 0.45, "porosity_tol": 0.05,
        "stress_tol": 0.05, "unbalanced_tol": 0.1,
        "intruder": {"ratio": RATIO, "tip_height": 0.010},
        "compaction": {"friction_start_deg": 10.0, "chunk": 500}}})
    s, _ = compact(cfg["sample"])
    return s


def _copy(s):
    from rootsweep import packing
    return packing.from_dataset(packing.to_dataset(s, {"D50": D50}), max_overlap=0.75)


def test_tall_chamber_keeps_its_shape_and_tip_height(tall_sample):
    """The compacted box keeps the cloud's aspect (height / width 14 / 6 within 15 %) and the
    tip its fraction of the height above the bottom (10 / 14 within 0.05)."""
    w = tall_sample.walls.pos
    width, height = w[1] - w[0], w[5] - w[4]
    assert w[3] - w[2] == pytest.approx(width, rel=0.05)
    assert height / width == pytest.approx(14 / 6, rel=0.15)
    frac = (tall_sample.intr[I_ZTIP] - w[4]) / height
    assert frac == pytest.approx(10 / 14, abs=0.05)


def test_travel_limit_by_regime_and_room_below():
    mt = {"per_root": 3.0, "per_d50": 20.0, "ratio_split": 1.0, "bottom_margin_root": 1.0,
          "bottom_margin_d50": 5.0}
    pen = {"max_travel": mt, "depth_fraction": 0.5}
    assert travel_limit(pen, 2e-3, D50, 0.01) == pytest.approx(6e-3)      # 3 D_root
    assert travel_limit(pen, 0.1e-3, D50, 0.03) == pytest.approx(20e-3)   # 20 D50
    with pytest.raises(ConfigError, match="H_chamber"):
        travel_limit(pen, 2e-3, D50, 0.007)  # 6 mm of travel + 2 mm of margin > 7 mm
    assert travel_limit({"max_travel": None, "depth_fraction": 0.5}, 2e-3, D50, 0.01) == \
        pytest.approx(5e-3)


def test_stops_as_soon_as_the_test_passes(tall_sample):
    """A lenient rule (window 0.3 D_root, trends up to 100 %): the run stops at the first
    check whose series passes, before the travel limit, and every earlier check failed."""
    s = _copy(tall_sample)
    every = 5
    rule = SteadyRule(min_travel_root=0.3, trend_tol=1.0, min_records=10)
    d_root = RATIO * D50
    limit = 3.0 * d_root
    r = penetrate(s, D50, "growth", 1.0, limit, record_every=50, walls="lateral_servo",
                  stop_rule=rule, check_every=every)
    rec = r["records"]
    assert r["stop_reason"] == "steady"
    n = len(rec["depth"])
    assert n % every == 0 and rec["depth"][-1] < limit
    p = r["pressure"]
    assert steady_test(rec["depth"], p, d_root, D50, rule)["steady"]
    for k in range(every, n, every):  # every earlier check failed
        assert not steady_test(rec["depth"][:k], p[:k], d_root, D50, rule)["steady"], k
    # the stored time is the penetration's own clock, from zero
    assert rec["time"][0] == pytest.approx(50 * s.dt, rel=1e-9)
    assert np.all(np.diff(rec["time"]) > 0)


def test_unsteady_run_goes_to_the_limit(tall_sample):
    """A rule no series can pass (no trend at all tolerated, every slope significant): the
    run travels to its limit, says so, and the analysis' verdict on it is 'not steady'."""
    s = _copy(tall_sample)
    rule = SteadyRule(min_travel_root=0.3, trend_tol=1e-12, alpha=1.0 - 1e-12, min_records=10)
    d_root = RATIO * D50
    limit = 0.8 * d_root
    r = penetrate(s, D50, "growth", 1.0, limit, record_every=50, walls="fixed",
                  stop_rule=rule, check_every=5)
    rec = r["records"]
    assert r["stop_reason"] == "max_travel"
    assert rec["depth"][-1] == pytest.approx(limit, rel=0.02)
    verdict = steady_test(rec["depth"], r["pressure"], d_root, D50, rule)
    assert not verdict["steady"] and "trend" in verdict["reason"]


def test_stop_section_of_the_config():
    cfg = cfgmod.validate({"penetration": {"stop": {"check_every": 7, "trend_tol": 0.1}}})
    rule, every = stop_rule(cfg["penetration"])
    assert every == 7 and rule.trend_tol == 0.1 and rule.min_travel_root == 1.0
    assert stop_rule(cfgmod.validate({"penetration": {}})["penetration"]) == (None, 0)
    with pytest.raises(ConfigError, match="check_every"):
        cfgmod.validate({"penetration": {"stop": {"check_every": 0}}})


def test_deep_overlap_error_names_pressure_and_bottom_distance(tall_sample):
    """An overlap bound far below what the run reaches: the error gives the pressure and the
    distance from the tip to the bottom wall (in D_root and D50), not only the velocity."""
    from rootsweep.dem.system import InstabilityError
    s = _copy(tall_sample)
    s.max_overlap = 0.05
    with pytest.raises(InstabilityError) as e:
        penetrate(s, D50, "growth", 1.0, 1.5 * RATIO * D50, record_every=50, walls="fixed")
    msg = str(e.value)
    assert "MPa" in msg and "D_root" in msg and "D50 above the bottom wall" in msg
    assert "4 p / Ec" in msg and "penetration.velocity" in msg
    assert math.isfinite(float(msg.split("penetration pressure is ")[1].split(" MPa")[0]))


def test_tall_chamber_geometry():
    """The tip D_chamber / 2 below the top; below it 1.25 x (travel + margin), at least
    D_chamber / 2; the cube without max_travel."""
    from rootsweep.scenes.sample import BELOW_SLACK, tall_chamber
    mt = {"per_root": 2.0, "per_d50": 15.0, "bottom_margin_root": 0.75, "bottom_margin_d50": 3}
    h, tip = tall_chamber(0.01224, 6.8e-3, D50, mt)
    assert tip == pytest.approx(BELOW_SLACK * 2.75 * 6.8e-3)
    assert h - tip == pytest.approx(0.5 * 0.01224)
    h, tip = tall_chamber(0.01, 0.1e-3, D50, mt)
    assert tip == pytest.approx(BELOW_SLACK * 18 * D50)
    h, tip = tall_chamber(0.01, 1.0e-3, D50, mt)  # short travel: the paper's centre
    assert (h, tip) == pytest.approx((0.01, 0.005))
    assert tall_chamber(0.01, 6.8e-3, D50, None) == (0.01, 0.005)


def test_tall_chamber_slab_keeps_its_height_as_the_width_grows():
    """With a tip_depth (the chamber study's slab) the height and the tip's place do not
    depend on the width; the room below the tip is 1.25 x (travel + margin)."""
    from rootsweep.dem.system import ConfigError
    from rootsweep.scenes.sample import BELOW_SLACK, tall_chamber
    mt = {"per_root": 2.0, "per_d50": 15.0, "bottom_margin_root": 0.75, "bottom_margin_d50": 3}
    d = 6.8e-3
    shapes = {tall_chamber(w * d, d, D50, mt, tip_depth=1.5 * d) for w in (2, 5, 20)}
    assert len(shapes) == 1
    h, tip = shapes.pop()
    assert tip == pytest.approx(BELOW_SLACK * 2.75 * d)
    assert h - tip == pytest.approx(1.5 * d)
    with pytest.raises(ConfigError, match="max_travel"):
        tall_chamber(5 * d, d, D50, None, tip_depth=d)


def test_density_scale_for_keeps_the_inertial_number_below_the_target():
    from rootsweep.scenes.penetration import density_scale_for, inertial_number
    for ratio, expected in ((1.5, 1.0), (6.8, 4.0), (10.0, 8.0), (15.0, 16.0)):
        s = density_scale_for(1.0, ratio * D50, D50, 2650.0, 1e5, 0.05, 16.0)
        assert s == expected
        if s > 1.0:  # (an unscaled run above the target stays unscaled)
            assert inertial_number(1.0, ratio * D50, D50, 2650.0 * s, 1e5) <= 0.05
        if s < 16.0:
            assert inertial_number(1.0, ratio * D50, D50, 2650.0 * 2 * s, 1e5) > 0.05


def test_start_gap_is_taken_before_servo_walls_move(tall_sample):
    """With all six walls servo-controlled the bottom wall moves during the run: the stored
    start gap is the one at the start (a live reference to the wall array would give the
    end's)."""
    s = _copy(tall_sample)
    gap = float(s.intr[I_ZTIP] - s.walls.pos[4])
    r = penetrate(s, D50, "growth", 1.0, 0.2 * RATIO * D50, record_every=50, walls="servo")
    assert r["tip_start_gap"] == gap


def test_spectral_time_step_travels_to_the_limit(tall_sample):
    """penetration.time_step = spectral: dt starts at safety x the spectral step (above the
    Gershgorin one) and moves during the run (this loose sample unloads to a mean
    coordination below 2 within 2,000 steps, where the a priori bound takes over: dt halves),
    and the travel still ends at the limit."""
    from rootsweep.dem.spectrum import spectral_time_step
    from rootsweep.dem.timestep import a_priori_time_step, critical_time_step
    s = _copy(tall_sample)
    dt_s = spectral_time_step(s)[0]
    assert dt_s > critical_time_step(s)[0]
    d_root = RATIO * D50
    limit = 0.5 * d_root
    r = penetrate(s, D50, "growth", 1.0, limit, record_every=50, walls="lateral_servo",
                  safety=0.8, time_step="spectral")
    assert s.time_step == "spectral" and s.spectral_state[3] >= 2
    rec = r["records"]
    dts = np.diff(np.concatenate([[0.0], rec["time"]])) / 50
    assert dts[0] == pytest.approx(0.8 * dt_s, rel=1e-3)
    assert dts[-1] != pytest.approx(dts[0], rel=1e-3)  # it moved
    if s.spectral_state[0] > 0:
        assert s.dt == pytest.approx(0.8 * 2 / math.sqrt(s.spectral_state[0]), rel=1e-9)
    else:
        assert s.dt <= 0.8 * a_priori_time_step(s.rad, s.density, s.law, s.coordination,
                                                s.rolling) * (1 + 1e-9)
    assert rec["depth"][-1] == pytest.approx(limit, rel=1e-3)
    with pytest.raises(ConfigError, match="time_step"):
        penetrate(_copy(tall_sample), D50, "growth", 1.0, limit, time_step="lanczos")


LENIENT = dict(min_travel_root=0.3, trend_tol=1.0, min_records=10)


def _confirm_kw():
    return dict(record_every=50, walls="lateral_servo", stop_rule=SteadyRule(**LENIENT),
                check_every=5, stop_confirm=0.3 * RATIO * D50)


@pytest.fixture(scope="module")
def confirmed_run(tall_sample):
    """The run with its first pass confirmed 0.3 D_root on, never interrupted."""
    return penetrate(_copy(tall_sample), D50, "growth", 1.0, 3.0 * RATIO * D50, **_confirm_kw())


def test_a_first_pass_must_pass_again_further_on(tall_sample, confirmed_run):
    """stop_confirm 0.3 D_root: the run goes on past its first passing check (where the run
    without confirmation stops, with the same records so far) and stops at the first passing
    check at least 0.3 D_root deeper, as replay_stop finds on its own series; the first
    pass's depth is returned."""
    d_root = RATIO * D50
    kw = _confirm_kw()
    del kw["stop_confirm"]
    rule = kw["stop_rule"]
    first = penetrate(_copy(tall_sample), D50, "growth", 1.0, 3.0 * d_root, **kw)
    late = confirmed_run
    assert first["stop_reason"] == late["stop_reason"] == "steady"
    n0, n = len(first["pressure"]), len(late["pressure"])
    x = late["records"]["depth"]
    assert n > n0
    np.testing.assert_array_equal(late["pressure"][:n0], first["pressure"])
    assert late["stop_first_pass"] == first["stop_first_pass"] == x[n0 - 1]
    assert x[n - 1] - x[n0 - 1] >= 0.3 * d_root * (1 - 1e-9)
    assert steady_test(x, late["pressure"], d_root, D50, rule)["steady"]
    assert replay_stop(x, late["pressure"], d_root, D50, rule, 5, 0.3 * d_root) == (n, n0)


def test_a_run_killed_between_its_first_pass_and_its_stop_resumes_to_the_same_stop(
        tall_sample, confirmed_run, tmp_path, monkeypatch):
    """The first pass's depth is part of the checkpoint: a run that dies at the check after
    its first pass (the checkpoint written at that pass) resumes to the same stop, bit for bit."""
    from rootsweep.scenes import penetration as pen
    d_root = RATIO * D50
    kw = _confirm_kw()
    whole = confirmed_run
    real = pen.stop_check
    seen = []

    def dies_after_the_first_pass(*a):
        if seen:
            raise RuntimeError("killed")
        out = real(*a)
        if out[1] is not None:
            seen.append(out[1])
        return out
    ckpt = tmp_path / "run.ckpt"
    monkeypatch.setattr(pen, "stop_check", dies_after_the_first_pass)
    with pytest.raises(RuntimeError, match="killed"):
        penetrate(_copy(tall_sample), D50, "growth", 1.0, 3.0 * d_root, checkpoint=ckpt,
                  checkpoint_every=5, checkpoint_key="k", **kw)
    monkeypatch.setattr(pen, "stop_check", real)
    again = penetrate(_copy(tall_sample), D50, "growth", 1.0, 3.0 * d_root, checkpoint=ckpt,
                      checkpoint_every=5, checkpoint_key="k", **kw)
    assert again["resumed"] and seen == [whole["stop_first_pass"]]
    assert again["stop_first_pass"] == whole["stop_first_pass"]
    np.testing.assert_array_equal(again["pressure"], whole["pressure"])
    np.testing.assert_array_equal(again["records"]["depth"], whole["records"]["depth"])


def test_push_stops_on_the_push_pressure_tip_plus_shaft(tall_sample, monkeypatch):
    """In push mode the in-run check tests (tip + shaft) / area, the pressure the run file
    stores, not the tip's share: every series the check is handed is the stored push pressure
    up to that record, and replay_stop on the stored series finds the same stop."""
    from rootsweep.scenes import penetration as pen
    d_root = RATIO * D50
    rule = SteadyRule(**LENIENT)
    real = pen.stop_check
    handed = []

    def records(depth, y, *a):
        handed.append(np.array(y))
        return real(depth, y, *a)
    monkeypatch.setattr(pen, "stop_check", records)
    r = penetrate(_copy(tall_sample), D50, "push", 1.0, 3.0 * d_root, record_every=50,
                  walls="lateral_servo", stop_rule=rule, check_every=5,
                  stop_confirm=0.3 * d_root)
    p, n = r["pressure"], len(r["pressure"])
    assert r["stop_reason"] == "steady" and n % 5 == 0
    np.testing.assert_allclose(p, r["total_pressure"], rtol=0, atol=0)
    assert np.any(r["total_pressure"] != r["tip_pressure"])  # the shaft carries load
    assert [len(y) for y in handed] == list(range(5, n + 1, 5))
    for y in handed:
        np.testing.assert_array_equal(y, p[:len(y)])
    x = r["records"]["depth"]
    n_stop, n_first = replay_stop(x, p, d_root, D50, rule, 5, 0.3 * d_root)
    assert n_stop == n and x[n_first - 1] == r["stop_first_pass"]


def test_confirm_travel_by_regime():
    cfg = cfgmod.validate({"penetration": {"stop": {"confirm_root": 1.0, "confirm_d50": 10.0,
                                                    "ratio_split": 3.0}}})
    pen = cfg["penetration"]
    assert stop_confirm(pen, 6.8e-3, D50) == pytest.approx(6.8e-3)   # 1 D_root above 3
    assert stop_confirm(pen, 2.6e-3, D50) == pytest.approx(10e-3)    # 10 D50 below
    assert stop_confirm(cfgmod.validate({"penetration": {}})["penetration"], 6.8e-3, D50) == 0
    assert stop_rule(pen)[0].ratio_split == 3.0  # the confirm keys are not the test's
    with pytest.raises(ConfigError, match="confirm_root"):
        cfgmod.validate({"penetration": {"stop": {"confirm_root": -1.0}}})
