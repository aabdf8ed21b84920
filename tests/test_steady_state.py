"""The steady-state rule and block-averaged uncertainty on synthetic signals."""

import dataclasses

import numpy as np
import pytest

from rootsweep.analysis.steady_state import blocking_sem, mser_start, steady_mean


def ar1(n, phi, sigma, rng):
    """AR(1) noise with lag-1 correlation phi and marginal std sigma."""
    e = rng.normal(scale=sigma * np.sqrt(1 - phi ** 2), size=n)
    x = np.empty(n)
    x[0] = rng.normal(scale=sigma)
    for k in range(1, n):
        x[k] = phi * x[k - 1] + e[k]
    return x


@pytest.mark.parametrize("tau", [20.0, 60.0])
def test_transient_end_found_for_a_known_plateau(tau):
    """Exponential rise to a plateau of 10 plus correlated noise: the detected start lies
    after the transient has decayed to the noise level (within 2..7 time constants) and the
    steady mean is the plateau within its stated uncertainty."""
    rng = np.random.default_rng(int(tau))
    n = 2000
    t = np.arange(n)
    y = 10.0 * (1 - np.exp(-t / tau)) + ar1(n, 0.8, 0.3, rng)
    k, mean, sem = steady_mean(y)
    assert 2 * tau <= k <= 7 * tau
    assert abs(mean - 10.0) < 3 * sem
    assert sem < 0.05


def test_no_transient_keeps_nearly_everything():
    rng = np.random.default_rng(1)
    y = 5.0 + ar1(1500, 0.5, 1.0, rng)
    assert mser_start(y) < 0.2 * len(y)


def test_blocking_corrects_for_correlation():
    """For AR(1) the true SEM is sigma / sqrt(n) * sqrt((1 + phi) / (1 - phi)); the naive
    estimate is too small by that factor (3 for phi = 0.8); blocking recovers it within 25 %."""
    rng = np.random.default_rng(2)
    n, phi, sigma = 2 ** 15, 0.8, 1.0
    y = ar1(n, phi, sigma, rng)
    true = sigma / np.sqrt(n) * np.sqrt((1 + phi) / (1 - phi))
    naive = y.std(ddof=1) / np.sqrt(n)
    assert naive < 0.5 * true
    assert blocking_sem(y) == pytest.approx(true, rel=0.25)


def test_rejects_non_finite():
    with pytest.raises(ValueError):
        steady_mean([1.0, np.nan, 2.0])


# ---- the steady-state test (steady_test): a window must be long and trend-free

from rootsweep.analysis.steady_state import (  # noqa: E402
    SteadyRule, replay_stop, steady_test, trend_test)

D_ROOT, D50 = 6.8e-3, 1e-3


def _series(n, travel, rng, ramp=0.0, phi=0.9, noise=0.1):
    """Pressure-like series: mean 10, AR(1) noise of relative std `noise`, plus a linear
    ramp of relative size `ramp` over the whole travel; depth evenly spaced."""
    depth = np.linspace(0.0, travel, n)
    y = 10.0 * (1.0 + ramp * (depth / travel - 0.5)) + 10.0 * ar1(n, phi, noise, rng)
    return depth, y


def test_ramp_that_mser_accepts_fails_the_trend_test():
    """The fig8 b case: a ramp whose MSER window (its second half) still rises by ~30 %
    across it, with AR(1) noise (phi = 0.9, 5 % of the mean): MSER reports a mean, the test
    says 'trend' in every one of 50 realizations."""
    rng = np.random.default_rng(11)
    fails = 0
    for _ in range(50):
        depth, y = _series(300, 3 * D_ROOT, rng, ramp=0.6, noise=0.05)
        k, mean, sem = steady_mean(y)
        assert np.isfinite(mean) and k <= len(y) // 2  # MSER alone accepts it
        r = steady_test(depth, y, D_ROOT, D50)
        assert r["trend"] > 0.1
        fails += not r["steady"] and "trend" in r["reason"]
    assert fails == 50


def test_stationary_plateau_accepted_in_at_least_90_percent():
    """200 realizations of a stationary AR(1) plateau (phi = 0.9, 10 % noise) over 3 D_root:
    at least 90 % pass."""
    rng = np.random.default_rng(12)
    ok = 0
    for _ in range(200):
        depth, y = _series(400, 3 * D_ROOT, rng)
        ok += steady_test(depth, y, D_ROOT, D50)["steady"]
    assert ok >= 180


def test_window_shorter_than_the_minimum_is_rejected():
    """The same plateau over 0.8 D_root (large ratio) or 6 D50 (small ratio) is too short,
    and passes once it is long enough."""
    rng = np.random.default_rng(13)
    depth, y = _series(400, 0.8 * D_ROOT, rng, noise=0.01)
    r = steady_test(depth, y, D_ROOT, D50)
    assert not r["steady"] and r["reason"] == "short window"
    depth, y = _series(400, 6 * D50, rng, noise=0.01)
    r = steady_test(depth, y, 0.1 * D50, D50)
    assert not r["steady"] and r["reason"] == "short window"
    depth, y = _series(400, 30 * D50, rng, noise=0.01)
    assert steady_test(depth, y, 0.1 * D50, D50)["steady"]


def test_small_significant_drift_within_tolerance_is_steady():
    """A drift of 2 % across the window, significant with little noise, is below trend_tol
    (5 %): steady. The same drift with trend_tol = 1 % fails."""
    rng = np.random.default_rng(14)
    depth, y = _series(2000, 3 * D_ROOT, rng, ramp=0.02, phi=0.5, noise=0.002)
    r = steady_test(depth, y, D_ROOT, D50)
    assert r["p_value"] < 0.05 and r["steady"]
    assert not steady_test(depth, y, D_ROOT, D50, SteadyRule(trend_tol=0.01))["steady"]


def test_trend_slope_and_level_under_correlated_noise():
    """An exact line has its slope back; on stationary AR(1) noise (phi = 0.95, far longer
    correlated than the records) the slope test at level 0.05 rejects about 5 % of the
    time, not the ~60 % a test on the raw records would."""
    x = np.linspace(0.0, 1.0, 50)
    r = trend_test(x, 3.0 + 2.0 * x)
    assert r["slope"] == pytest.approx(2.0, rel=1e-12)
    rng = np.random.default_rng(15)
    rejected = 0
    for _ in range(400):
        y = 5.0 + ar1(1000, 0.95, 1.0, rng)
        rejected += trend_test(np.linspace(0.0, 1.0, 1000), y)["p_value"] < 0.05
    assert rejected / 400 < 0.10


def test_trend_ci_covers_the_true_ramp_95_percent_of_the_time():
    """The trend's 95 % half-width (trend_ci, the test's resolution): over 1,000 ramps of
    +10 % with AR(1) noise (phi = 0.5, 20 % of the mean; batches of 100 records, so their
    means are nearly independent) the interval trend +/- trend_ci holds the true ramp in
    95 +/- 2 % (3 binomial SEs) of them; a normal quantile in place of t with 8 degrees of
    freedom would cover 91 %, a half-width off by sqrt(2) 99.6 % or 83 %."""
    rng = np.random.default_rng(17)
    x = np.linspace(0.0, 1.0, 1000)
    ramp, covered = 0.10, 0
    for _ in range(1000):
        y = 10.0 * (1.0 + ramp * (x - 0.5)) + ar1(1000, 0.5, 2.0, rng)
        r = trend_test(x, y)
        assert r["trend_ci"] > 0.0
        covered += abs(r["trend"] - ramp) <= r["trend_ci"]
    assert 0.93 <= covered / 1000 <= 0.97


from rootsweep.analysis.steady_state import (  # noqa: E402
    ensemble_steady_test, ensemble_trend_test)


def _ensemble(n, rng, ramp=0.0, noise=0.5, records=400, travel=15 * D50):
    """n packings' pressure-like series over one travel (AR(1) noise, phi 0.9, of relative
    std `noise`), all sharing a linear ramp of relative size `ramp`."""
    return [_series(records, travel, rng, ramp=ramp, phi=0.9, noise=noise) for _ in range(n)]


def test_ensemble_resolution_shrinks_as_one_over_sqrt_packings():
    """The ensemble test's 95 % half-width on stationary packings: 12 packings give half of
    3 packings' (1/sqrt(4)); the median over 60 realizations within 0.40-0.62 of it (the
    half-width of one realization scatters by ~25 % with 8 degrees of freedom)."""
    rng = np.random.default_rng(21)
    ci = {n: np.median([ensemble_trend_test(_ensemble(n, rng), 0.0, 15 * D50)["trend_ci"]
                        for _ in range(60)]) for n in (3, 12)}
    assert 0.40 <= ci[12] / ci[3] <= 0.62


def test_ensemble_test_holds_its_level():
    """On 300 ensembles of 4 stationary packings (AR(1), phi 0.9) the slope is significant at
    level 0.05 in 2-9 % of them: averaging packings does not correlate the batch means."""
    rng = np.random.default_rng(22)
    p = [ensemble_trend_test(_ensemble(4, rng), 0.0, 15 * D50)["p_value"] for _ in range(300)]
    assert 0.02 <= np.mean(np.array(p) < 0.05) <= 0.09


def test_ensemble_sees_a_shared_ramp_that_single_packings_pass():
    """A ramp of +100 % across the window under noise of 120 % of the mean: one packing's
    test resolves about +/- 160 % and refuses fewer than half of them (about a fifth); the
    ensemble of 16 resolves about +/- 45 % and refuses at least 90 % of 50 realizations
    (its trend within 3 half-widths of the true ramp)."""
    rng = np.random.default_rng(23)
    rule = SteadyRule(min_travel_d50=10.0)
    single, refused = 0, 0
    for _ in range(50):
        runs = _ensemble(16, rng, ramp=1.0, noise=1.2)
        single += sum(not steady_test(d, y, 0.1 * D50, D50, rule)["steady"] for d, y in runs)
        r = ensemble_steady_test(runs, [0.0] * 16, [15 * D50] * 16, 0.1 * D50, D50, rule)
        refused += not r["steady"] and r["reason"] == "trend"
        assert abs(r["trend"] - 1.0) <= 3 * r["trend_ci"]
    assert refused >= 45 and single / (50 * 16) < 0.5


def test_ensemble_common_window_and_bad_input():
    """The common window runs from the latest steady start to the earliest end; packings
    that share no depth give 'no common window', a shared window with an empty batch or a zero
    mean curve 'no fit'; fewer than two packings is an error."""
    rng = np.random.default_rng(24)
    runs = _ensemble(3, rng, noise=0.01)
    r = ensemble_steady_test(runs, [1 * D50, 2 * D50, 0.0], [15 * D50, 14 * D50, 13 * D50],
                             0.1 * D50, D50)
    assert (r["start"], r["end"]) == (2 * D50, 13 * D50) and r["steady"]
    assert r["window_D50"] == pytest.approx(11.0) and r["packings"] == 3
    r = ensemble_steady_test(runs, [10 * D50] * 3, [5 * D50] * 3, 0.1 * D50, D50)
    assert not r["steady"] and r["reason"] == "no common window" and r["window"] == 0.0
    with pytest.raises(ValueError, match="two or more packings"):
        ensemble_trend_test(runs[:1], 0.0, 15 * D50)
    # a shared window with nothing to fit: one packing's records stop short of the last
    # batch, or the mean curve is zero
    short = [runs[0], (runs[1][0][runs[1][0] < 10 * D50], runs[1][1][runs[1][0] < 10 * D50])]
    r = ensemble_steady_test(short, [0.0] * 2, [15 * D50] * 2, 0.1 * D50, D50)
    assert not r["steady"] and r["reason"] == "no fit" and r["window_D50"] == pytest.approx(15)
    zero = [(d, 0.0 * y) for d, y in runs]
    r = ensemble_steady_test(zero, [0.0] * 3, [15 * D50] * 3, 0.1 * D50, D50)
    assert not r["steady"] and r["reason"] == "no fit"


def test_rule_from_config_names_unknown_keys():
    assert SteadyRule.from_config({"trend_tol": 0.1}).trend_tol == 0.1
    with pytest.raises(ValueError, match="trend_toll"):
        SteadyRule.from_config({"trend_toll": 0.1})


# ---- the converged profile's rule against a start-up transient that ends in a slow rise
# (docs/reproduction/plateau/: at D_root/D50 = 6.8 the tip pressure rises for ~2.5 D_root,
# its last 1.5 D_root by 6-7 %, then stays flat to 6 D_root)

import pathlib  # noqa: E402

import xarray as xr  # noqa: E402
import yaml  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[1]
PLATEAU = REPO / "docs" / "reproduction" / "plateau"
RUN = "growth_r6.8_c136{}_v1_analytic_sp0.8_m1.h5"


def _converged():
    """(steady rule, stop rule) of config/converged.yaml."""
    steady, stop, _, _ = _converged_stop()
    return steady, stop


def _converged_stop():
    """(steady rule, stop rule, check_every, penetration section) of config/converged.yaml,
    read as the penetration reads it (scenes/penetration.py stop_rule)."""
    from rootsweep import config as cfgmod
    from rootsweep.scenes.penetration import stop_rule
    cfg = yaml.safe_load((REPO / "config" / "converged.yaml").read_text())
    pen = cfgmod.validate({"penetration": cfg["penetration"]})["penetration"]
    stop, every = stop_rule(pen)
    return SteadyRule.from_config(cfg["steady"]), stop, every, pen


def _five_root():
    """(steady rule, stop rule) of the profile of sessions 32-41, config/converged.yaml's
    before the long7 rule: MSER from the first record (min_start_root 0), runs of 5 D_root."""
    steady, stop = _converged()
    return (dataclasses.replace(steady, min_start_root=0.0),
            dataclasses.replace(stop, min_start_root=0.0))


def _old_rule(rule):
    """The rule as it was before the plateau runs: a 1 D_root window from the first record."""
    return dataclasses.replace(rule, min_travel_root=1.0, min_start_root=0.0)


def _run(folder, seed=""):
    with xr.open_dataset(PLATEAU / folder / RUN.format(seed), engine="h5netcdf") as ds:
        return (ds["depth"].values, ds["pressure"].values, float(ds.attrs["D_root"]),
                float(ds.attrs["D50"]))


def test_five_root_rule_refuses_a_saturating_rise_over_3_root_not_over_6():
    """p = P (1 - exp(-x / 0.6 D_root)) (within 1.5 % of P from 2.5 D_root on, as measured at
    6.8) plus AR(1) noise of the measured plateau's size and memory (4 % of P, lag-1
    correlation 0.97 at 1,000 records over 6 D_root; long6/). Over 3 D_root the former 1 D_root
    window passed about half of 100 realizations with a mean 3-6 % low; the converged rule
    refuses every one. Over 6 D_root it accepts at least 85 of 100 (its level, 5 %, plus the
    realizations whose window starts inside the last 1.5 % of the rise), every accepted mean
    within 4 % of P (6 blocking SEMs at most). (The rule of sessions 32-41, MSER from the
    first record; the long7 rule's own test follows.)"""
    rule, _ = _five_root()
    d_root, d50, plateau = 6.8e-3, 1e-3, 15.7
    rng = np.random.default_rng(16)
    x = np.linspace(0.0, 6.0, 1000)
    short = x <= 3.0
    old_pass = new_pass_short = pass_long = 0
    for _ in range(100):
        y = plateau * (1.0 - np.exp(-x / 0.6)) + plateau * ar1(len(x), 0.97, 0.04, rng)
        old_pass += steady_test(x[short] * d_root, y[short], d_root, d50,
                                _old_rule(rule))["steady"]
        new_pass_short += steady_test(x[short] * d_root, y[short], d_root, d50, rule)["steady"]
        r = steady_test(x * d_root, y, d_root, d50, rule)
        if r["steady"]:
            pass_long += 1
            assert abs(r["mean"] / plateau - 1.0) < 0.04
    assert old_pass >= 30 and new_pass_short == 0 and pass_long >= 85


def test_committed_transient_tails_fail_and_the_plateau_passes():
    """The committed 6.8 series under config/converged.yaml's rule: the former profile's
    packing 0 (3 D_root of travel, profile3/) and the core-servo test (2.5 D_root,
    core_servo/) passed the former 1 D_root window inside the transient's tail; both fail now.
    The 6 D_root run (long6/) passes with a mean within 2 % of its last 2 D_root's, and the
    stop rule replayed on its records (every 10, as penetration.stop checks) stops after the
    transient (3.5-5 D_root) with a mean within 3 % of that plateau. (The rule of sessions
    32-41; under the long7 rule, below, the 3 D_root series are short windows.)"""
    rule, stop = _five_root()
    for folder in ("profile3", "core_servo"):
        x, y, d_root, d50 = _run(folder)
        assert steady_test(x, y, d_root, d50, _old_rule(rule))["steady"], folder
        assert not steady_test(x, y, d_root, d50, rule)["steady"], folder
    x, y, d_root, d50 = _run("long6")
    travel = x - x[0]
    plateau = y[travel >= travel[-1] - 2.0 * d_root].mean()
    r = steady_test(x, y, d_root, d50, rule)
    assert r["steady"] and abs(r["mean"] / plateau - 1.0) < 0.02
    stopped = next(n for n in range(10, len(x) + 1, 10)
                   if steady_test(x[:n], y[:n], d_root, d50, stop)["steady"])
    r = steady_test(x[:stopped], y[:stopped], d_root, d50, stop)
    assert 3.5 <= travel[stopped - 1] / d_root <= 5.0
    assert abs(r["mean"] / plateau - 1.0) < 0.03


# ---- why MSER searches only the first half: the rule keeps its power against ramps on
# long runs (README, "Steady state you can trust": letting MSER search every start that
# leaves the 2 D_root window, as packing 2 at 6.8 would need, halves it)

CONVERGED_RUNS = REPO / "docs" / "reproduction" / "converged" / "runs"


def test_five_root_rule_refuses_a_ten_percent_ramp_over_6_root():
    """A ramp of 10 % per 2 D_root (the window) over 6 D_root of travel, with the measured
    plateau's noise (4 % of P, lag-1 correlation 0.97 at 1,000 records): the converged rule
    refuses at least 90 of 100 realizations (96 measured; MSER searching up to the last
    start that leaves a 2 D_root window refuses 75: a ramp is then judged over the shortest
    window only). (The rule of sessions 32-41; the long7 rule's power follows.)"""
    rule, _ = _five_root()
    d_root, d50, plateau = 6.8e-3, 1e-3, 15.7
    rng = np.random.default_rng(16)
    x = np.linspace(0.0, 6.0, 1000)
    refused = 0
    for _ in range(100):
        y = plateau * (1.0 + 0.05 * x) + plateau * ar1(len(x), 0.97, 0.04, rng)
        r = steady_test(x * d_root, y, d_root, d50, rule)
        refused += not r["steady"]
    assert refused >= 90


def test_the_long7_rule_on_the_rise_and_the_ramp_over_7_root():
    """config/converged.yaml's rule (the long7 rule: MSER from 2.5 D_root on) over its 7 D_root
    of travel, on the two synthetic series above (the same noise): it accepts at least 90 of
    100 saturating rises (95 measured), every accepted mean within 4 % of P, and never one
    over 3 D_root (a short window); it refuses at least 70 of 100 ramps of 10 % per 2 D_root
    (77 measured, against 96 over 6 D_root for the whole-series rule): MSER searching past
    2.5 D_root may start the window late on a ramp, leaving 2-2.5 D_root of it, the price of
    a window that no longer holds the transient's tail."""
    rule, _ = _converged()
    assert rule.min_start_root == 2.5
    d_root, d50, plateau = 6.8e-3, 1e-3, 15.7
    x = np.linspace(0.0, 7.0, 1167)
    rng = np.random.default_rng(16)
    accepted = short = 0
    for _ in range(100):
        y = plateau * (1.0 - np.exp(-x / 0.6)) + plateau * ar1(len(x), 0.97, 0.04, rng)
        short += steady_test(x[x <= 3.0] * d_root, y[x <= 3.0], d_root, d50, rule)["steady"]
        r = steady_test(x * d_root, y, d_root, d50, rule)
        if r["steady"]:
            accepted += 1
            assert abs(r["mean"] / plateau - 1.0) < 0.04
    rng = np.random.default_rng(16)
    refused = sum(not steady_test(x * d_root, plateau * (1.0 + 0.05 * x)
                                  + plateau * ar1(len(x), 0.97, 0.04, rng),
                                  d_root, d50, rule)["steady"] for _ in range(100))
    assert accepted >= 90 and short == 0 and refused >= 70


@pytest.mark.parametrize("packing", ["", "_sd1"])
def test_committed_push_total_climbs_with_its_shaft_and_is_refused(packing):
    """The committed 6.8 pushes (5 D_root of travel): the shaft's share of the pressure
    grows with every D_root of embedded length (shaft friction over a longer shaft), so the
    total is a ramp and the converged rule refuses it ('trend'), while the tip alone passes.
    MSER searching every start that leaves 2 D_root would accept both totals (+4.7 and
    +4.9 % over their last 2.0-2.1 D_root, under the 5 % tolerance). (The rule these runs
    were made under, sessions 32-41: the long7 rule calls a 5 D_root series a short window.)"""
    rule, _ = _five_root()
    path = CONVERGED_RUNS / f"push_r6.8_c136{packing}_v1_analytic_sp0.8_m1.h5"
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        d_root, d50 = float(ds.attrs["D_root"]), float(ds.attrs["D50"])
        x = ds["depth"].values / d_root
        total, tip = ds["pressure"].values, ds["tip_pressure"].values
        shaft = ds["shaft_force"].values / (np.pi * d_root ** 2 / 4.0)
    per_root = [shaft[(x >= k) & (x < k + 1)].mean() for k in range(5)]
    assert np.all(np.diff(per_root) > 0.0)
    r = steady_test(x * d_root, total, d_root, d50, rule)
    assert not r["steady"] and "trend" in r["reason"]
    assert steady_test(x * d_root, tip, d_root, d50, rule)["steady"]


P039 = REPO / "docs" / "reproduction" / "widths" / "tip" / "p039"


def test_a_stop_confirmed_a_D_root_on_tells_the_plateau_from_the_climb():
    """The two committed runs at 6.8 that travelled to their limit without a stop rule,
    replayed with the converged stop rule (a 2 D_root window, checked every 10 records).
    Unconfirmed, both stop at their first passing check: the plateau (long6, 6 D_root, flat
    at 15.7-16.1 MPa) at 3.91 D_root, the climb (seed 0 at 40 D_root and porosity 0.39,
    13.9 to 18.1 MPa over 1-5 D_root, +20 % across its window) at 3.34 D_root. Confirmed
    1 D_root on, the climb never stops (its checks from 3.58 D_root on all fail), so its run
    goes to the limit, where the analysis calls it not steady; the plateau over its 6 D_root
    stops at 5.68 D_root, within 1 % of its full series' steady mean. Within the profile's
    own 5 D_root limit the plateau does not stop (its checks fail from 4.44 to 5.62 D_root),
    and judged over those 5 D_root it is not steady: +7.3 +/- 4.4 %, p = 0.005, from MSER's
    start at 1.71 D_root, the transient's tail (which ends near 2.5 D_root) inside the window,
    with a mean within 1 % of the 6 D_root one. So at 6.8 the confirmed rule stops only a run
    that first passes by about 4 D_root and passes again by 5, and a 5 D_root series can fail
    on its transient's tail; the 6 D_root series passes (+4.3 +/- 5.8 %)."""
    from rootsweep.scenes.penetration import stop_confirm
    _, _, every, pen = _converged_stop()
    steady, stop = _five_root()  # the rule of sessions 32-41, which these replays chose
    plateau = _run("long6")
    with xr.open_dataset(P039 / "growth_r6.8_c272_v1_analytic_sp0.8_m1.h5",
                         engine="h5netcdf") as ds:
        climb = (ds["depth"].values, ds["pressure"].values, float(ds.attrs["D_root"]),
                 float(ds.attrs["D50"]))
    for (x, y, d, d50), first_at in ((plateau, 3.91), (climb, 3.34)):
        n, first = replay_stop(x, y, d, d50, stop, every)
        assert n == first and x[n - 1] / d == pytest.approx(first_at, abs=0.01)
    x, y, d, d50 = plateau
    confirm = stop_confirm(pen, d, d50)
    assert confirm == pytest.approx(1.0 * d)  # the profile's choice, 1 D_root at 6.8
    n, first = replay_stop(x, y, d, d50, stop, every, confirm)
    assert x[n - 1] / d == pytest.approx(5.68, abs=0.01) and x[first - 1] / d < 3.92
    full = steady_test(x, y, d, d50, stop)["mean"]
    assert steady_test(x[:n], y[:n], d, d50, stop)["mean"] == pytest.approx(full, rel=0.01)
    limit = 5.0 * d  # the travel at 6.8 of the profile of sessions 32-41 (now 7 D_root)
    k = int(np.searchsorted(x, limit * (1 + 1e-9), side="right"))
    assert replay_stop(x[:k], y[:k], d, d50, stop, every, confirm) == (None, first)
    five = steady_test(x[:k], y[:k], d, d50, steady)
    assert not five["steady"] and five["reason"] == "trend" and five["p_value"] < 0.01
    assert five["start_depth"] / d < 2.0 and five["mean"] == pytest.approx(full, rel=0.01)
    assert steady_test(x, y, d, d50, steady)["steady"]
    x, y, d, d50 = climb
    assert x[-1] == pytest.approx(limit, rel=1e-3)  # the climb ran to this same limit
    assert replay_stop(x, y, d, d50, stop, every, confirm)[0] is None
    assert not steady_test(x, y, d, d50, steady)["steady"]


def test_a_window_start_past_the_transient_passes_the_tall_40_D_root_run():
    """The tall-slab run at 40 D_root and porosity 0.39 (widths/tip/p039/tall/, 7 D_root of
    travel): its rise lasts to about 4.5 D_root, and the whole-series MSER starts the window
    at 2.44 D_root, inside it, so the converged rule refuses the run by its trend (+13 %).
    With the window's earliest start at 2.5 D_root (steady.min_start_root) MSER, searching
    from there, starts past the rise (4.17 D_root) and the window passes, its mean higher
    than the refused one's by the rise it no longer holds (16.4 against 15.9 MPa, about 3 %
    of 16 MPa, some 5 blocking SEMs). At 5 D_root the same start cannot pass: the window
    left after MSER is under the rule's 2 D_root or still holds the rise. (The whole-series
    rule is the profile's of sessions 32-41; the late start is config/converged.yaml's since.)"""
    late, _ = _converged()
    steady, _ = _five_root()
    with xr.open_dataset(P039 / "tall" / "growth_r6.8_c272_v1_analytic_sp0.8_m1.h5",
                         engine="h5netcdf") as ds:
        x, y, d = ds["depth"].values, ds["pressure"].values, float(ds.attrs["D_root"])
    assert late.min_start_root == 2.5  # the long7 rule, the profile's
    whole = steady_test(x, y, d, D50, steady)
    assert not whole["steady"] and whole["reason"] == "trend"
    assert 2.0 < whole["start_depth"] / d < 2.5
    past = steady_test(x, y, d, D50, late)
    assert past["steady"] and past["start_depth"] / d > 4.0
    assert past["window_D_root"] >= 2.0 and abs(past["trend"]) < steady.trend_tol
    assert past["mean"] - whole["mean"] > 3.0 * past["sem"]
    five = x <= 5.0 * d * (1 + 1e-9)
    assert not steady_test(x[five], y[five], d, D50, late)["steady"]


def test_the_late_start_judges_both_tall_widths_alike():
    """The 20 D_root run in the same tall slab (widths/tip/p039/tall/, stopped by the
    confirmed rule at 6.56 D_root) is flat from about 3 D_root: steady under the profile's
    rule and under the late start alike, its late window starting past 2.5 D_root. Judged
    by the one late-start rule, the 40 D_root run's mean lies above the 20 D_root one's by
    far more than their SEMs (5.8 %, about 8 combined SEMs): the width's effect at 0.39 is
    resolved by these windows, not a rise one of them left in."""
    late, _ = _converged()
    steady, _ = _five_root()
    out = {}
    for name in ("growth_r6.8_c136_v1_analytic_sp0.8_m1.h5",
                 "growth_r6.8_c272_v1_analytic_sp0.8_m1.h5"):
        with xr.open_dataset(P039 / "tall" / name, engine="h5netcdf") as ds:
            x, y, d = ds["depth"].values, ds["pressure"].values, float(ds.attrs["D_root"])
        out[name.split("_")[2]] = (steady_test(x, y, d, D50, steady),
                                   steady_test(x, y, d, D50, late), d)
    whole20, late20, d20 = out["c136"]
    assert whole20["steady"] and late20["steady"]
    assert late20["start_depth"] / d20 >= 2.5 and late20["window_D_root"] >= 2.0
    late40 = out["c272"][1]
    assert late40["steady"]
    gap = late40["mean"] - late20["mean"]
    assert gap > 3.0 * np.hypot(late40["sem"], late20["sem"])
    assert 0.03 < gap / late20["mean"] < 0.10


def test_the_window_start_by_regime_and_past_the_end():
    """min_start_root applies for D_root/D50 >= ratio_split, min_start_d50 below; the
    default 0 keeps MSER over the whole series (even where the first depths are negative: a
    tip that starts above the soil); a start past the last record leaves no window: 'short
    window', never an error."""
    rng = np.random.default_rng(3)
    depth, y = _series(400, 6 * D_ROOT, rng)
    depth = depth - 0.1 * D_ROOT
    rule = SteadyRule(min_travel_root=1.0)
    assert steady_test(depth, y, D_ROOT, D50, rule)["start"] == mser_start(y)
    late = dataclasses.replace(rule, min_start_root=3.0, min_start_d50=1.0)
    assert late.min_start(D_ROOT, D50) == pytest.approx(3.0 * D_ROOT)
    assert late.min_start(0.5e-3, D50) == pytest.approx(1.0 * D50)
    r = steady_test(depth, y, D_ROOT, D50, late)
    assert depth[r["start"]] >= 3.0 * D_ROOT * (1 - 1e-9)
    small = steady_test(depth, y, 0.5e-3, D50, late)  # below ratio_split: 1 D50
    assert depth[small["start"]] >= 1.0 * D50 * (1 - 1e-9)
    gone = steady_test(depth, y, D_ROOT, D50, dataclasses.replace(rule, min_start_root=9.0))
    assert not gone["steady"] and "short window" in gone["reason"]


def test_the_window_start_in_the_config():
    from rootsweep import config as cfgmod
    from rootsweep.scenes.penetration import stop_rule
    pen = cfgmod.validate({"penetration": {"stop": {"min_start_root": 2.5}}})["penetration"]
    assert stop_rule(pen)[0].min_start_root == 2.5
    assert SteadyRule.from_config({"min_start_d50": 4.0}).min_start_d50 == 4.0
    with pytest.raises(Exception, match="min_start_root"):
        cfgmod.validate({"penetration": {"stop": {"min_start_root": -1.0}}})


def test_the_long7_stop_rule_stops_past_the_rise_and_confirms():
    """config/converged.yaml's stop rule (MSER from 2.5 D_root, a 2 D_root window, confirmed
    1 D_root on), replayed on the committed series every 10 records: the 6 D_root plateau
    (long6) first passes at 4.56 D_root (the earliest a pass can come is 4.5) and stops at
    5.56, its mean within 1 % of the whole series' under the profile's rule; the tall 40 D_root
    run (rise to about 4.5 D_root) first passes only at 6.39 D_root, so it is not stopped
    within its 7 D_root and the analysis judges it at the limit (steady, 16.38 MPa); the tall
    20 D_root run stops at 6.26 D_root within 0.5 % of its whole-series mean."""
    from rootsweep.scenes.penetration import stop_confirm
    steady, stop, every, pen = _converged_stop()
    assert stop.min_start_root == 2.5 and steady.min_start_root == 2.5
    x, y, d, d50 = _run("long6")
    confirm = stop_confirm(pen, d, d50)
    n, first = replay_stop(x, y, d, d50, stop, every, confirm)
    assert x[first - 1] / d == pytest.approx(4.56, abs=0.01)
    assert x[n - 1] / d == pytest.approx(5.56, abs=0.01)
    full = steady_test(x, y, d, d50, steady)
    assert full["steady"]
    assert steady_test(x[:n], y[:n], d, d50, stop)["mean"] == pytest.approx(full["mean"], rel=0.01)
    for name, first_at, stop_at, mean in (("growth_r6.8_c272_v1_analytic_sp0.8_m1.h5", 6.39, None, 16.38),
                                          ("growth_r6.8_c136_v1_analytic_sp0.8_m1.h5", 5.23, 6.26, 15.49)):
        with xr.open_dataset(P039 / "tall" / name, engine="h5netcdf") as ds:
            x, y, d = ds["depth"].values, ds["pressure"].values, float(ds.attrs["D_root"])
        n, first = replay_stop(x, y, d, D50, stop, every, confirm)
        assert x[first - 1] / d == pytest.approx(first_at, abs=0.01), name
        whole = steady_test(x, y, d, D50, steady)
        assert whole["steady"] and whole["mean"] / 1e6 == pytest.approx(mean, abs=0.01), name
        if stop_at is None:
            assert n is None, name
        else:
            assert x[n - 1] / d == pytest.approx(stop_at, abs=0.01), name
            cut = steady_test(x[:n], y[:n], d, D50, stop)
            assert cut["mean"] == pytest.approx(whole["mean"], rel=0.005), name
