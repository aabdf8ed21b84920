"""Analysis layer (Section III): sweep collection, regression (eq. 5), pile theory (eq. 6),
growth-vs-push reduction (Fig. 8), <F_tip>/<F_particles> (Fig. 7), the sweep file.
Synthetic stored files only; no simulation."""

import json
import math

import numpy as np
import pytest
import xarray as xr
from scipy import stats

from rootsweep import store
from rootsweep.analysis import contact_forces as cf
from rootsweep.analysis import pile_theory, regression, summary
from rootsweep.analysis.steady_state import SteadyRule
from rootsweep.analysis.sweep import collect, collect_sensitivity
from synthetic_results import D50, ar1_noise, force_law, write_packing, write_run, write_study


# ---- regression (eq. 5) -------------------------------------------------------------------

def _noisy(slope, x, sigma, rng, intercept=-0.7):
    return 10 ** (intercept + slope * np.log10(x) + sigma * rng.standard_normal(len(x)))


def test_regression_recovers_slope_and_intercept():
    rng = np.random.default_rng(0)
    x = np.geomspace(0.03, 0.8, 40)
    fit = regression.fit_loglog(x, _noisy(0.15, x, 0.02, rng))
    assert fit.n == 40
    assert fit.slope == pytest.approx(0.15, abs=0.03)
    assert fit.intercept == pytest.approx(-0.7, abs=0.03)
    assert abs(fit.slope - 0.15) <= fit.slope_ci


def test_regression_ci_matches_scipy_and_numpy():
    rng = np.random.default_rng(1)
    x = np.geomspace(1.5, 15, 7)
    y = _noisy(2.0, x, 0.1, rng)
    fit = regression.fit_loglog(x, y)
    lx, ly = np.log10(x), np.log10(y)
    r = stats.linregress(lx, ly)
    assert fit.slope == pytest.approx(r.slope, rel=1e-12)
    t = stats.t.ppf(0.975, len(x) - 2)
    assert fit.slope_ci == pytest.approx(t * r.stderr, rel=1e-12)
    # independent check of the standard error: numpy's scaled covariance of polyfit
    _, cov = np.polyfit(lx, ly, 1, cov=True)
    assert fit.slope_stderr == pytest.approx(math.sqrt(cov[0, 0]), rel=1e-9)
    # the band's half-width at log10 x = 0 is t * intercept stderr (scipy's)
    lo, hi = regression.confidence_band(fit, [1.0])
    half = 0.5 * (np.log10(hi[0]) - np.log10(lo[0]))
    assert half == pytest.approx(t * r.intercept_stderr, rel=1e-9)
    # the band is narrowest at the mean of log x and contains the fitted line
    xs = np.geomspace(1.5, 15, 101)
    lo, hi = fit.band(xs)
    w = np.log10(hi) - np.log10(lo)
    assert np.argmin(w) == np.argmin(np.abs(np.log10(xs) - fit.x_mean))
    assert np.all((lo < fit.predict(xs)) & (fit.predict(xs) < hi))


def test_regression_ci_covers_true_slope_95_percent_of_the_time():
    rng = np.random.default_rng(2024)
    x = np.geomspace(0.03, 0.7, 8)
    reps, hits = 2000, 0
    for _ in range(reps):
        fit = regression.fit_loglog(x, _noisy(0.15, x, 0.15, rng))
        hits += abs(fit.slope - 0.15) <= fit.slope_ci
    # binomial standard deviation at p = 0.95, n = 2000: 0.0049
    assert 0.935 <= hits / reps <= 0.965


def test_regression_with_normal_quantile_would_undercover():
    """The t quantile matters with 5 points: a z interval covers clearly less than 95 %."""
    rng = np.random.default_rng(7)
    x = np.geomspace(0.03, 0.7, 5)
    reps, hits_t, hits_z = 2000, 0, 0
    for _ in range(reps):
        fit = regression.fit_loglog(x, _noisy(0.15, x, 0.2, rng))
        hits_t += abs(fit.slope - 0.15) <= fit.slope_ci
        hits_z += abs(fit.slope - 0.15) <= 1.96 * fit.slope_stderr
    assert hits_t / reps > 0.93 and hits_z / reps < 0.92


def test_fit_regimes_splits_at_the_boundary():
    r = np.array([0.03, 0.05, 0.1, 0.3, 0.5, 2, 4, 6.8, 10, 15])
    fits = regression.fit_regimes(r, force_law(r), boundary=1.0)
    assert fits["small"].n == 5 and fits["large"].n == 5
    assert fits["small"].slope == pytest.approx(0.15, abs=1e-9)
    assert fits["large"].slope == pytest.approx(2.0, abs=1e-9)
    fits = regression.fit_regimes(r, force_law(r), boundary=0.2)
    assert fits["small"].n == 3 and fits["large"].n == 7


def test_regression_degenerate_inputs():
    assert math.isnan(regression.fit_loglog([1.0], [2.0]).slope)
    two = regression.fit_loglog([1.0, 10.0], [1.0, 100.0])
    assert two.slope == pytest.approx(2.0) and math.isnan(two.slope_ci)
    fit = regression.fit_loglog([1, 2, 4, np.nan, 8, -1], [1, 4, 16, 3, 64, 5])
    assert fit.n == 4 and fit.slope == pytest.approx(2.0)


def test_fit_attrs_roundtrip():
    rng = np.random.default_rng(3)
    x = np.geomspace(2, 15, 6)
    fit = regression.fit_loglog(x, _noisy(2, x, 0.05, rng))
    back = regression.LogLogFit.from_attrs(fit.to_attrs("fit_large_"), "fit_large_")
    assert back == fit


# ---- pile theory (eq. 6) ------------------------------------------------------------------

def test_pile_pressure_at_40_degrees():
    q = pile_theory.pile_pressure(40.0)
    assert q == pytest.approx(0.05e6 * 346.0)
    # the paper's 17.75 MPa (Nq = 355) is read off Meyerhof's chart; the table gives 346
    assert q == pytest.approx(17.75e6, rel=0.03)


def test_nq_max_log_interpolation_and_range():
    assert pile_theory.nq_max(38.0) == pytest.approx(231.0)
    assert pile_theory.nq_max(38.5) == pytest.approx(math.sqrt(231.0 * 276.0))
    assert pile_theory.nq_max(38.1) == pytest.approx(231.0 * (276.0 / 231.0) ** 0.1)
    phi = np.linspace(20, 45, 101)
    assert np.all(np.diff(pile_theory.nq_max(phi)) > 0)
    assert math.isnan(pile_theory.nq_max(19.9)) and math.isnan(pile_theory.nq_max(46))
    assert math.isnan(pile_theory.pile_pressure(math.nan))


# ---- growth vs push (Fig. 8) and contact forces (Fig. 7) ----------------------------------

def test_pressure_reduction_arithmetic():
    red, se = summary.pressure_reduction(2.96, 0.0, 10.0, 0.0)
    assert red == pytest.approx(0.704) and se == 0.0
    red, se = summary.pressure_reduction(3.0, 0.3, 10.0, 0.5)
    assert red == pytest.approx(0.7)
    assert se == pytest.approx(0.3 * math.sqrt(0.1 ** 2 + 0.05 ** 2))
    # Monte-Carlo check of the propagated error (small relative errors: first order holds)
    rng = np.random.default_rng(5)
    g = rng.normal(3.0, 0.03, 200000)
    p = rng.normal(10.0, 0.05, 200000)
    _, se = summary.pressure_reduction(3.0, 0.03, 10.0, 0.05)
    assert np.std(1 - g / p) == pytest.approx(se, rel=0.02)
    red, _ = summary.pressure_reduction(3.0, 0.1, np.nan, np.nan)
    assert math.isnan(red)


def test_tip_to_particle_force():
    f = np.array([0.1, 0.2, 0.3, 0.4])
    r = cf.tip_to_particle(0.5, f)
    assert r["ratio"] == pytest.approx(2.0) and not r["within_range"]
    r = cf.tip_to_particle(0.2, f)
    assert r["ratio"] == pytest.approx(0.8) and r["within_range"]
    assert r["percentile"] == pytest.approx(50.0)


def test_normalised_histogram_is_a_pdf():
    rng = np.random.default_rng(0)
    f = rng.exponential(0.2, 5000)
    h = cf.normalised_histogram(f, 30)
    assert h["mean"] == pytest.approx(f.mean())
    assert h["counts"].sum() == len(f)
    assert np.sum(h["density"] * np.diff(h["edges"])) == pytest.approx(1.0)
    x = np.geomspace(h["edges"][0], h["edges"][-1], 2000)
    assert np.trapezoid(cf.log_kde_pdf(f, x), x) == pytest.approx(1.0, abs=0.05)


# ---- collect() on run files in the exact format of `rootsweep penetrate` ------------------

def test_collect_puts_runs_at_their_ratio_and_mode(tmp_path):
    runs = [write_run(tmp_path / "g1.h5", "growth", 6.8, 3.0, sem_force=0.1,
                      mean_tip_contact_force=0.7, particles=9000, wall_seconds=50.0),
            write_run(tmp_path / "p1.h5", "push", 6.8, 3.3, sem_force=0.2),
            write_run(tmp_path / "g2.h5", "growth", 0.03, 0.1),
            write_run(tmp_path / "g3.h5", "growth", 0.1, 0.13)]
    ds = collect(runs)
    assert list(ds["ratio"].values) == [0.03, 0.1, 6.8]
    assert list(ds["mode"].values) == ["growth", "push"]
    assert ds["mean_force"].sel(ratio=6.8, mode="growth") == pytest.approx(3.0)
    assert ds["mean_force"].sel(ratio=6.8, mode="push") == pytest.approx(3.3)
    assert ds["sem_force"].sel(ratio=6.8, mode="push") == pytest.approx(0.2)
    assert ds["mean_force"].sel(ratio=0.03, mode="growth") == pytest.approx(0.1)
    assert np.isnan(ds["mean_force"].sel(ratio=0.03, mode="push"))
    area = math.pi * (6.8 * D50) ** 2 / 4
    assert ds["mean_pressure"].sel(ratio=6.8, mode="growth") == pytest.approx(3.0 / area)
    g = ds.sel(ratio=6.8, mode="growth")
    assert float(g["mean_tip_contact_force"]) == pytest.approx(0.7)
    assert float(g["particles"]) == 9000 and float(g["wall_seconds"]) == 50.0
    assert float(g["particle_steps_per_s"]) == pytest.approx(9000 * 20000 / 50.0)
    assert float(g["D_root"]) == pytest.approx(6.8e-3)
    for name in list(ds.data_vars) + list(ds.coords):
        assert "units" in ds[name].attrs, name
    assert json.loads(ds.attrs["run_files"])["push/6.8"] == [str(runs[1])]
    assert ds.sizes["run"] == 4 and bool(ds["steady"].all())
    assert int(ds["n_steady"].sel(ratio=6.8, mode="growth")) == 1


def test_collect_ensemble_over_seeds_and_foreign_files(tmp_path):
    """Two packings at one ratio: the entry is their mean, its standard error the spread
    over the seeds combined with the runs' own SEMs."""
    a = write_run(tmp_path / "a.h5", "growth", 0.1, 1.0, sem_force=0.01, run_seed=0)
    b = write_run(tmp_path / "b.h5", "growth", 0.1, 1.2, sem_force=0.02, run_seed=1)
    ds = collect([a, b])
    g = ds.sel(ratio=0.1, mode="growth")
    assert float(g["mean_force"]) == pytest.approx(1.1)
    spread = np.std([1.0, 1.2], ddof=1)
    assert float(g["sem_force"]) == pytest.approx(
        math.sqrt(spread ** 2 / 2 + (0.01 ** 2 + 0.02 ** 2) / 4))
    assert int(g["n_runs"]) == 2 and int(g["n_steady"]) == 2
    assert sorted(ds["run_seed"].values) == [0, 1]
    assert collect([a, a, str(a)]).sizes["run"] == 1  # one file listed twice: counted once
    pk = write_packing(tmp_path / "p.h5")
    with pytest.raises(ValueError, match="not a run file"):
        collect([a, pk])


def test_collect_tests_an_ensemble_on_its_mean_curve(tmp_path):
    """Three steady packings at one ratio: the entry carries the ensemble test of their mean
    curve (flat here: steady, trend ~0); an entry of one packing has none (NaN)."""
    runs = [write_run(tmp_path / f"s{k}.h5", "growth", 0.1, 1.0 + 0.1 * k, run_seed=k, seed=k)
            for k in range(3)]
    one = write_run(tmp_path / "one.h5", "growth", 6.8, 3.0)
    ds = collect(runs + [one])
    g = ds.sel(ratio=0.1, mode="growth")
    assert float(g["ensemble_steady"]) == 1.0 and str(g["ensemble_reason"].values) == "steady"
    assert str(ds["ensemble_reason"].sel(ratio=6.8, mode="growth").values) == "n/a"
    assert abs(float(g["ensemble_trend"])) < float(g["ensemble_trend_ci"]) < 0.1
    assert float(g["ensemble_window"]) > 0.0
    assert np.isnan(float(ds["ensemble_trend"].sel(ratio=6.8, mode="growth")))
    assert np.isnan(float(ds["ensemble_steady"].sel(ratio=6.8, mode="growth")))
    from rootsweep.report import ensemble_rows
    (row,) = ensemble_rows(ds)  # one row: the entry with an ensemble
    assert row[:3] == ("0.1", "growth", "3") and row[5].startswith("steady, p = ")
    assert row[6].count("%") == 1 and len(row[6].split(",")) == 3  # the three runs' own


def test_ensemble_gate_refuses_an_entry_whose_mean_curve_rises(tmp_path):
    """Eight packings share a 12 % rise over their plateaus under AR(1) noise of 8 % (phi
    0.9): six runs pass their own test (the rise inside their resolution), their mean curve
    fails it (+9.9 +/- 4.1 %). With the gate (default) the entry is NaN, its runs outside the
    table, and the report says why; with ensemble_gate off it is the six runs' mean."""
    rng = np.random.default_rng(4)

    def ar(m, s):
        return ar1_noise(rng, m, s)

    runs = [write_run(tmp_path / f"r{k}.h5", "growth", 6.8, 3.0, ramp=0.12, run_seed=k,
                      seed=k, noise=ar(90, 0.08)) for k in range(8)]
    ds = collect(runs)
    g = ds.sel(ratio=6.8, mode="growth")
    assert int(g["n_steady"]) == 6 and float(g["ensemble_steady"]) == 0.0
    assert float(g["ensemble_trend"]) - float(g["ensemble_trend_ci"]) > 0.05
    assert np.isnan(float(g["mean_pressure"])) and not ds["in_table"].values.any()
    assert str(g["ensemble_reason"].values) == "trend"
    # the cost columns stay: the runs were run
    assert float(g["wall_seconds"]) == pytest.approx(60.0) and float(g["particles"]) == 5000
    assert float(g["inertial_number"]) == pytest.approx(1e-3)  # the set-up's, not refused
    from rootsweep.report import ensemble_rows, sweep_rows
    (row,) = sweep_rows(ds)
    assert row[:4] == ("6.8", "growth", "6 / 8", "refused as an ensemble")
    assert row[4].startswith("n/a") and row[5] == "5000" and row[6] == "60"
    from rootsweep.plots.fig8 import _ensemble_label
    assert _ensemble_label(ds, 6.8, "growth") == "; 6 of 8 steady, refused as an ensemble"
    (erow,) = ensemble_rows(ds)
    assert erow[5].startswith("**not steady** (trend)") and len(erow[6].split(",")) == 6
    assert "nan" not in erow[3]  # the common window in D_root and D50, from the runs
    off = collect(runs, SteadyRule(ensemble_gate=False))
    steady = off["steady"].values
    assert float(off["mean_force"].sel(ratio=6.8, mode="growth")) == pytest.approx(
        np.mean(off["run_mean_force"].values[steady]))
    assert list(off["in_table"].values) == list(steady)


def test_an_ensemble_without_a_common_window_stands_on_its_runs(tmp_path):
    """Two steady packings whose windows share no depth (one stops at 1.5 D_root, the other's
    plateau starts at 2 D_root) cannot be tested as an ensemble: 'no common window', and the
    entry is their mean, gate or not (only a trend refuses)."""
    runs = [write_run(tmp_path / "short.h5", "growth", 6.8, 2.0, run_seed=0,
                      travel_windows=1.5),
            write_run(tmp_path / "long.h5", "growth", 6.8, 3.0, run_seed=1,
                      travel_windows=8.0)]
    ds = collect(runs)
    g = ds.sel(ratio=6.8, mode="growth")
    assert int(g["n_steady"]) == 2
    assert str(g["ensemble_reason"].values) == "no common window"
    assert float(g["ensemble_window"]) == 0.0 and float(g["ensemble_steady"]) == 0.0
    assert float(g["mean_force"]) == pytest.approx(2.5) and ds["in_table"].values.all()


def test_unsteady_runs_stay_out_of_the_table(tmp_path):
    """A run whose plateau still rises by 60 % fails the test ('trend'): listed per run, but
    the (ratio, mode) entry rests on the steady run only, or is NaN when none passed."""
    ok = write_run(tmp_path / "ok.h5", "growth", 6.8, 2.0, run_seed=0)
    ramp = write_run(tmp_path / "ramp.h5", "growth", 6.8, 3.0, ramp=0.6, run_seed=1)
    only = write_run(tmp_path / "only.h5", "growth", 2.6, 1.0, ramp=0.6)
    ds = collect([ok, ramp, only])
    verdict = dict(zip(ds["run_file"].values, ds["steady_reason"].values))
    assert verdict[str(ramp)] == "trend" and verdict[str(ok)] == "steady"
    assert float(ds["mean_force"].sel(ratio=6.8, mode="growth")) == pytest.approx(2.0)
    assert int(ds["n_runs"].sel(ratio=6.8, mode="growth")) == 2
    assert int(ds["n_steady"].sel(ratio=6.8, mode="growth")) == 1
    assert np.isnan(float(ds["mean_force"].sel(ratio=2.6, mode="growth")))


def test_collect_sensitivity(tmp_path):
    runs = [write_run(tmp_path / f"c{c}.h5", "growth", 6.8, 1.0 + c / 100,
                      D_chamber=c * 6.8e-3) for c in (25, 10, 20)]
    ds = collect_sensitivity(runs, by="D_chamber")
    assert list(ds["chamber_ratio"].values) == pytest.approx([10, 20, 25])
    assert list(ds["mean_force"].values) == pytest.approx([1.1, 1.2, 1.25])
    assert ds.attrs["ratio"] == 6.8 and ds.attrs["mode"] == "growth"
    vel = [write_run(tmp_path / f"v{v}.h5", "growth", 6.8, v, velocity=v) for v in (2.0, 0.5)]
    ds = collect_sensitivity(vel, by="velocity")
    assert list(ds["velocity"].values) == [0.5, 2.0]
    assert list(ds["mean_force"].values) == pytest.approx([0.5, 2.0], rel=1e-12)
    assert bool(ds["steady"].all())
    other = write_run(tmp_path / "o.h5", "growth", 2.0, 1.0)
    with pytest.raises(ValueError, match="mix"):
        collect_sensitivity(vel + [other], by="velocity")
    with pytest.raises(ValueError):
        collect_sensitivity(vel, by="depth")


# ---- analyse(): the sweep file ------------------------------------------------------------

@pytest.fixture(scope="module")
def study(tmp_path_factory):
    root = tmp_path_factory.mktemp("study")
    paths = write_study(root)
    out = root / "analysis" / "sweep.h5"
    summary.analyse(paths["runs"], paths["packing"], paths["triaxial"], out,
                    sensitivity_chamber=paths["sensitivity_chamber"],
                    sensitivity_velocity=paths["sensitivity_velocity"])
    return paths, out


def test_sweep_file_contract(study):
    _, out = study
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert {"ratio", "mode"} <= set(ds.dims)
        for v in ("mean_force", "sem_force", "mean_pressure", "sem_pressure",
                  "pressure_reduction", "tip_to_particle_force", "contact_force_pdf",
                  "sens_chamber_mean_force", "sens_velocity_mean_force"):
            assert v in ds and "units" in ds[v].attrs, v
        for a in ("slope_small", "slope_small_ci95", "slope_large", "slope_large_ci95",
                  "pile_pressure_40deg", "pile_pressure_measured_phi", "friction_angle_deg",
                  "reduction_percent_0.1", "reduction_percent_6.8",
                  "tip_to_particle_force_0.03", "tip_to_particle_force_6.8", "config",
                  "rootsweep_version", "git_commit", "numba_version", "threads", "created"):
            assert a in ds.attrs, a


def test_sweep_file_values(study):
    paths, out = study
    ds = store.read(out)
    a = ds.attrs
    # the synthetic forces follow ratio^0.15 / ratio^2 with 5 % log-normal scatter
    assert abs(a["slope_small"] - 0.15) <= a["slope_small_ci95"]
    assert abs(a["slope_large"] - 2.0) <= a["slope_large_ci95"]
    assert 0 < a["slope_small_ci95"] < 0.3
    # push runs were written with the paper's reductions
    assert a["reduction_percent_0.1"] == pytest.approx(70.4, abs=1e-6)
    assert a["reduction_percent_6.8"] == pytest.approx(7.7, abs=1e-6)
    assert a["reduction_percent_0.1_sem"] > 0
    assert a["friction_angle_deg"] == 36.0
    assert a["pile_pressure_measured_phi"] == pytest.approx(0.05e6 * 168.0)
    forces = cf.packing_normal_forces(paths["packing"])
    g = ds.sel(mode="growth")
    t003 = float(g["mean_tip_contact_force"].sel(ratio=0.03))
    assert a["tip_to_particle_force_0.03"] == pytest.approx(t003 / forces.mean())
    assert a["mean_particle_force"] == pytest.approx(forces.mean())
    assert ds["sens_chamber_mean_force"].dims == ("sensitivity_chamber_ratio",)
    assert list(ds["sensitivity_chamber_ratio"].values) == pytest.approx([10, 15, 20, 25])
    assert a["sens_velocity_ratio"] == pytest.approx(6.8)


def test_analyse_without_push_packing_or_triaxial(tmp_path):
    runs = [write_run(tmp_path / f"g{r}.h5", "growth", r, float(force_law(r)))
            for r in (0.05, 0.1, 0.5, 2, 6.8, 12)]
    ds = summary.analyse(runs, None, None, tmp_path / "s.h5")
    assert math.isnan(ds.attrs["reduction_percent_0.1"])
    assert math.isnan(ds.attrs["friction_angle_deg"])
    assert math.isnan(ds.attrs["pile_pressure_measured_phi"])
    assert math.isnan(ds.attrs["tip_to_particle_force_0.03"])
    assert ds.attrs["slope_large"] == pytest.approx(2.0)
    assert "contact_force_pdf" not in ds
    assert store.read(tmp_path / "s.h5").attrs["slope_small"] == pytest.approx(0.15)


def test_equal_depth_reduction_over_packings(tmp_path):
    """The saving is taken at equal depths on each packing and averaged over packings: push
    runs whose pressure still climbs (the shaft term grows with embedded length) count at
    the growth window's depths (the ramp is centred on the window: its window mean is the
    push force); an unsteady growth run and a packing without a push run are skipped."""
    g = [write_run(tmp_path / f"g{s}.h5", "growth", 0.1, 1.0, run_seed=s) for s in (0, 1)]
    p = [write_run(tmp_path / f"p{s}.h5", "push", 0.1, f, ramp=0.6, run_seed=s)
         for s, f in ((0, 4.0), (1, 5.0))]
    bad = write_run(tmp_path / "g2.h5", "growth", 0.1, 1.0, ramp=0.6, run_seed=2)
    p2 = write_run(tmp_path / "p2.h5", "push", 0.1, 4.0, run_seed=2)
    lone = write_run(tmp_path / "g3.h5", "growth", 0.1, 1.0, run_seed=3)
    ds = collect(g + p + [bad, p2, lone])
    assert not ds["steady"].values[list(ds["run_file"].values).index(str(p[0]))]
    e = summary.equal_depth_reduction(ds, 0.1, SteadyRule())
    assert e["pairs"] == 2
    assert e["per_seed"] == {0: pytest.approx(0.75), 1: pytest.approx(0.8)}
    assert e["reduction"] == pytest.approx(0.775)
    assert e["spread"] == pytest.approx(np.std([0.75, 0.8], ddof=1))
    assert e["sem"] >= e["spread"] / math.sqrt(2)
    assert e["skipped"] == {2: "growth run not steady", 3: "no push run"}
    assert e["start_D50"] > 0 and e["end_D50"] == pytest.approx(30.0)
    # a push run that ends before the growth window spans the minimum is skipped
    short = write_run(tmp_path / "p_short.h5", "push", 0.1, 4.0, run_seed=0, n_time=40)
    ds = collect([g[0], short])
    with xr.open_dataset(short, engine="h5netcdf") as s:  # same travel, fewer records:
        assert float(s["depth"][-1]) == pytest.approx(30 * D50)  # so cut it by hand
    ds["run_travel"].values[list(ds["run_file"].values).index(str(short))] = 5 * D50
    e = summary.equal_depth_reduction(ds, 0.1, SteadyRule())
    assert e["pairs"] == 0 and "shorter" in e["skipped"][0]
    assert math.isnan(e["reduction"])


def test_pair_window_cuts_at_the_shorter_run_and_holds_the_minimum():
    """The pair's window is the growth run's steady window cut at the shorter run; a window
    of exactly the rule's minimum is kept, one a thousandth shorter is skipped."""
    rule = SteadyRule()
    d_root, d50 = 6.8 * D50, D50
    need = rule.min_travel(d_root, d50)
    a, b, why = summary.pair_window(True, 1.0 * d_root, 9.0 * d_root, 1.0 * d_root + need,
                                    d_root, d50, rule)
    assert (a, why) == (1.0 * d_root, "") and b == pytest.approx(d_root + need)
    *_, why = summary.pair_window(True, d_root, d_root + 0.999 * need, 9 * d_root, d_root, d50,
                                  rule)
    assert "shorter" in why
    *_, why = summary.pair_window(False, d_root, 9 * d_root, 9 * d_root, d_root, d50, rule)
    assert why == "growth run not steady"


def test_saving_by_depth_follows_a_growing_shaft_term(tmp_path):
    """Bin by bin over the pair's common travel: push = 4 x growth on every record gives a
    saving of exactly 0.75 in every bin (the start-up rise too); a push run whose plateau
    ramps by 60 % gives a saving that rises bin by bin, the last bin's the closed form from
    the ramp's mean over its records; the bins stop where the shorter run ends."""
    flat = np.zeros(90)
    g = write_run(tmp_path / "g.h5", "growth", 0.1, 1.0, noise=flat)
    p = write_run(tmp_path / "p.h5", "push", 0.1, 4.0, noise=flat)
    c = summary.saving_by_depth(g, p)
    assert len(c["saving"]) == 10 and np.allclose(c["saving"], 0.75)
    assert c["start"][0] == 0.0 and c["end"][-1] == pytest.approx(30 * D50)
    r = write_run(tmp_path / "r.h5", "push", 0.1, 4.0, noise=flat, ramp=0.6)
    c = summary.saving_by_depth(g, r)
    assert np.all(np.diff(c["saving"][3:]) > 0)
    # last bin: records 108..119 of 120, plateau indices 78..89 of 90 on linspace(-0.5, 0.5)
    ramp_mean = -0.5 + np.arange(78, 90).mean() / 89
    assert c["saving"][-1] == pytest.approx(1 - 1 / (4 * (1 + 0.6 * ramp_mean)), rel=1e-9)
    short = write_run(tmp_path / "s.h5", "push", 0.1, 4.0, travel_windows=2.0)
    c = summary.saving_by_depth(g, short, bins=4)
    assert c["end"][-1] == pytest.approx(20 * D50) and np.all(np.isfinite(c["sem"]))
    assert np.all(c["sem"] > 0)


def test_small_ratio_entry_needs_an_ensemble(tmp_path):
    """Below D_root/D50 = 1, one steady packing out of three is not an ensemble: the entry
    is NaN (and its run is marked outside the table); two of three make an entry with a
    spread. A single planned packing stays an entry (a one-seed profile)."""
    runs = [write_run(tmp_path / "a.h5", "push", 0.1, 2.0, run_seed=0)] + [
        write_run(tmp_path / f"b{s}.h5", "push", 0.1, 3.0, ramp=0.6, run_seed=s)
        for s in (1, 2)]
    ds = collect(runs)
    assert np.isnan(float(ds["mean_pressure"].sel(ratio=0.1, mode="push")))
    assert int(ds["n_steady"].sel(ratio=0.1, mode="push")) == 1
    assert not ds["in_table"].values.any()
    two = runs[:1] + [write_run(tmp_path / "c.h5", "push", 0.1, 2.4, run_seed=3)] + runs[1:2]
    ds = collect(two)
    assert float(ds["mean_force"].sel(ratio=0.1, mode="push")) == pytest.approx(2.2)
    assert float(ds["seed_spread_pressure"].sel(ratio=0.1, mode="push")) > 0
    assert list(ds["in_table"].values) == [True, True, False]
    one = collect([write_run(tmp_path / "d.h5", "growth", 0.1, 1.0)])
    assert float(one["mean_force"].sel(ratio=0.1, mode="growth")) == pytest.approx(1.0)
    big = collect([runs[0], write_run(tmp_path / "e.h5", "push", 2.0, 3.0, ramp=0.6,
                                      run_seed=1),
                   write_run(tmp_path / "f.h5", "push", 2.0, 3.0, run_seed=0)])
    assert float(big["mean_force"].sel(ratio=2.0, mode="push")) == pytest.approx(3.0)


def test_speed_vs_error_compares_runs_at_equal_depths(tmp_path):
    """A lever run that is the reference's own series cut at 70 % of its travel (same
    creeping pressure, stopped earlier): over its own window its mean is lower, at equal
    depths the error is exactly 0; runs whose windows do not overlap enough keep their own
    windows and say so."""
    from rootsweep.analysis import speed_vs_error as sve
    ref = write_run(tmp_path / "ref.h5", "growth", 6.8, 3.0, ramp=0.3)
    with xr.open_dataset(ref, engine="h5netcdf") as ds:
        cut = ds.isel(time=slice(0, int(0.7 * ds.sizes["time"]))).load()
    lever = store.write(cut, tmp_path / "lever.h5")
    rule = {"trend_tol": 1.0, "min_travel_root": 0.3}  # the test is about the windows
    entries = [dict(ratio=6.8, lever="reference", value="", role="reference", path=ref),
               dict(ratio=6.8, lever="safety", value=0.8, role="lever", path=lever)]
    ds = sve.collect(entries, steady=rule)
    assert bool(ds["equal_depths"].values[1])
    assert float(ds["relative_error"].values[1]) == pytest.approx(0.0, abs=1e-12)
    own = summary.read_run_attrs(lever, SteadyRule.from_config(rule))["steady_mean_pressure"]
    full = summary.read_run_attrs(ref, SteadyRule.from_config(rule))["steady_mean_pressure"]
    assert own < 0.97 * full  # what the comparison of own windows would have reported
    short = store.write(ds_cut(ref, 0.3), tmp_path / "short.h5")
    entries[1]["path"] = short
    ds = sve.collect(entries, steady=rule)
    assert not bool(ds["equal_depths"].values[1])


def ds_cut(path, fraction):
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.isel(time=slice(0, int(fraction * ds.sizes["time"]))).load()


def test_shaft_force_gradient_of_a_push_run(tmp_path):
    """The shaft force of a push run growing as k x depth gives shaft_force_gradient = k
    (a least-squares line through batch means of an exact line); growth runs get NaN."""
    p = write_run(tmp_path / "p.h5", "push", 0.1, 2.0)
    with xr.open_dataset(p, engine="h5netcdf") as ds:
        ds = ds.load()
    k = 550.0  # N/m
    ds["shaft_force"] = ("time", k * ds["depth"].values + 0.3, ds["shaft_force"].attrs)
    q = store.write(ds, tmp_path / "q.h5")
    r = summary.read_run_attrs(q)
    assert r["shaft_force_gradient"] == pytest.approx(k, rel=1e-9)
    assert r["shaft_force_gradient_se"] < 1e-6 * k
    # the shear stress along the shaft: k over the perimeter pi D_root
    assert r["unit_skin_friction"] == pytest.approx(k / (math.pi * 0.1 * D50), rel=1e-9)
    g = summary.read_run_attrs(write_run(tmp_path / "g.h5", "growth", 0.1, 2.0))
    assert math.isnan(g["shaft_force_gradient"]) and math.isnan(g["unit_skin_friction"])


def test_push_run_with_a_flat_tip_and_a_linear_shaft(tmp_path):
    """A push run whose tip holds a plateau while its shaft force grows as k x depth (the
    embedded shaft): the total fails the steady test (trend), the tip alone passes it with
    its plateau's mean; the report row says both. A growth run has no tip verdict (NaN)."""
    p = write_run(tmp_path / "p.h5", "push", 6.8, 500.0)
    with xr.open_dataset(p, engine="h5netcdf") as ds:
        ds = ds.load()
    d_root = 6.8e-3
    area = math.pi * d_root ** 2 / 4
    depth = ds["depth"].values
    k = 0.6 * 500.0 / depth[-1]  # the shaft adds 60 % of the tip's force over the travel
    shaft = k * depth
    ds["shaft_force"] = ("time", shaft, ds["shaft_force"].attrs)
    total = ds["tip_force"].values + shaft
    ds["pressure"] = ("time", total / area, ds["pressure"].attrs)
    ds["total_pressure"] = ("time", total / area, ds["total_pressure"].attrs)
    ds["tip_pressure"] = ("time", ds["tip_force"].values / area, ds["tip_pressure"].attrs)
    r = summary.read_run_attrs(store.write(ds, tmp_path / "q.h5"))
    assert not r["steady"] and "trend" in r["steady_reason"]
    assert r["tip_steady"] == 1.0
    tip_plateau = ds["tip_force"].values[len(depth) // 4:].mean() / area
    assert r["tip_mean_pressure"] == pytest.approx(tip_plateau, rel=1e-6)
    assert abs(r["tip_trend"]) < r["tip_trend_ci"] + 1e-12
    assert r["shaft_force_gradient"] == pytest.approx(k, rel=1e-9)
    g = summary.read_run_attrs(write_run(tmp_path / "g.h5", "growth", 6.8, 500.0))
    assert math.isnan(g["tip_steady"]) and math.isnan(g["tip_mean_pressure"])


def test_point_table_gives_each_runs_verdict(tmp_path):
    """results/points/r<ratio>.md: one row per run, a steady run with its mean, a ramp
    marked not steady with its trend and window mean."""
    import math
    from rootsweep.analysis.runs import point_markdown
    ok = write_run(tmp_path / "ok.h5", "growth", 6.8, 2.0, run_seed=0)
    ramp = write_run(tmp_path / "ramp.h5", "push", 6.8, 3.0, ramp=0.6, run_seed=1)
    rows = point_markdown([ok, ramp]).strip().splitlines()
    assert len(rows) == 4
    area = math.pi * 6.8e-3 ** 2 / 4  # write_run's D50 = 1 mm
    assert "| ok.h5 | growth |" in rows[2] and "| yes |" in rows[2]
    assert " D_root | yes |" in rows[2]  # the travel in the window's unit
    # below the rule's ratio_split the lengths are in D50
    low = point_markdown([ok], SteadyRule(ratio_split=10.0)).strip().splitlines()[2]
    assert " D50 | " in low and " D_root | " not in low
    assert f"{2.0 / area / 1e6:.4g} +/-" in rows[2]
    assert "| ramp.h5 | push |" in rows[3] and "**no** (trend +" in rows[3]
    assert "over the window)" in rows[3]


def test_a_quarter_run_reads_as_the_whole_body(tmp_path):
    """A quarter chamber's run (sample.sector = quarter) stores the quarter body's forces and
    the pressure over a quarter of the area: its steady force and shaft gradient are the
    whole body's, and the point table compares it with the full chamber's run."""
    from rootsweep.analysis.runs import point_markdown, run_result
    full = write_run(tmp_path / "full.h5", "push", 6.8, 2.0, ramp=0.4)
    quarter = write_run(tmp_path / "quarter.h5", "push", 6.8, 2.0, ramp=0.4, sector="quarter")
    rf, rq = run_result(full), run_result(quarter)
    for key in ("steady_mean_pressure", "steady_mean_force", "shaft_force_gradient"):
        assert rq[key] == pytest.approx(rf[key], rel=1e-12)
    g_full = write_run(tmp_path / "g_full.h5", "growth", 6.8, 2.0)
    g_quarter = write_run(tmp_path / "g_q.h5", "growth", 6.8, 2.1, sector="quarter")
    text = point_markdown([g_full, g_quarter])
    assert "| growth (quarter) |" in text
    # SEMs 2 % of each mean: hypot(0.02 x 2.1, 2.1 x 0.02 x 2.0) / 2.0 = 3.0 %
    assert "quarter / full - 1 = +5.0% +/- 3.0%" in text


def test_quarter_packings_against_full_packings_as_ensembles(tmp_path):
    """A point with several packings in each chamber (quarters of seeds 0-2 beside three full
    packings): one note comparing the ensembles' means, the standard error from their
    spreads, a ramp run left out and counted; not one note per pair."""
    from rootsweep.analysis.runs import point_markdown
    full = [write_run(tmp_path / f"f{k}.h5", "growth", 6.8, f, seed=k)
            for k, f in enumerate((2.0, 2.2, 2.4))]
    quarter = [write_run(tmp_path / f"q{k}.h5", "growth", 6.8, f, seed=k, sector="quarter")
               for k, f in enumerate((1.9, 2.1))]
    quarter.append(write_run(tmp_path / "q2.h5", "growth", 6.8, 2.0, ramp=0.6,
                             sector="quarter"))
    text = point_markdown(full + quarter)
    notes = [line for line in text.splitlines() if line.startswith("Quarter against")]
    assert len(notes) == 1
    # quarters 2.0, spread 0.1414, standard error 0.1414 / sqrt(2) = 0.1; full 2.2, spread
    # 0.2, standard error 0.2 / sqrt(3) = 0.1155: 2.0 / 2.2 - 1 = -9.1 %,
    # hypot(0.1 / 2.2, 2.0 x 0.1155 / 2.2^2) = 6.6 %
    assert "2 of 3 quarter and 3 of 3 full runs steady" in notes[0]
    assert "quarter / full - 1 = -9.1% +/- 6.6%" in notes[0]
    assert "(spread 7.1%)" in notes[0] and "(spread 9.1%)" in notes[0]


def test_the_run_table_marks_a_stop_at_an_unconfirmed_first_pass(tmp_path):
    """stop_confirmed per run: 0 for a run its stop rule stopped at the first pass (a file
    without stop_confirm, as before the rule could confirm, reads as confirm 0), 1 where the
    pass was confirmed further on, NaN for a run that went to its limit; the report's travel
    column says "stopped at its first pass" for the first, and "first passed at x D_root,
    unconfirmed" for a run that passed once and went on to its limit."""
    from rootsweep.report import run_rows
    d_root = 6.8e-3  # write_run's D_root at 6.8
    paths = []
    for k, (reason, confirm, first) in enumerate((
            ("steady", None, None), ("steady", 6.8e-3, 0.7 * d_root),
            ("max_travel", 0.0, None), ("max_travel", 6.8e-3, 1.5 * d_root))):
        p = write_run(tmp_path / f"r{k}.h5", "growth", 6.8, 3.0, run_seed=k, seed=k)
        with xr.open_dataset(p, engine="h5netcdf") as ds:
            ds = ds.load()
        ds.attrs["stop_reason"] = reason
        if confirm is not None:
            ds.attrs.update(stop_confirm=confirm,
                            stop_first_pass=math.nan if first is None else first)
        paths.append(store.write(ds, p))
    got = [summary.read_run_attrs(p) for p in paths]
    assert [g["stop_confirmed"] for g in got[:2]] == [0.0, 1.0]
    assert math.isnan(got[2]["stop_confirmed"]) and math.isnan(got[3]["stop_confirmed"])
    assert got[3]["stop_first_pass_D_root"] == pytest.approx(1.5)
    assert math.isnan(got[0]["stop_first_pass_D_root"])
    ds = collect(paths)
    rows = {r[3]: r[7] for r in run_rows(ds)}
    assert rows["0"].endswith("D_root (stopped at its first pass)")
    assert rows["1"].endswith(" D_root") and rows["2"].endswith(" D_root")
    assert rows["3"].endswith("D_root (first passed at 1.50 D_root, unconfirmed)")
