"""One scene at several chamber widths (analysis/width.py): grouped by scene, each width's
sigma the packing spread, the chamber study's successive-size verdict (5 %)."""

import json
import math

import pytest
import xarray as xr

from rootsweep import store
from rootsweep.analysis import summary, width
from rootsweep.report import write_report
from synthetic_results import ar1_noise, write_run

D_ROOT = 6.8e-3
AREA = math.pi * D_ROOT ** 2 / 4


def _run(path, force, chamber, seed=0, far=None, **kw):
    """A steady growth run at 6.8 in a chamber `chamber` D_root wide (packing `seed`), side
    walls; `far` a refinement dict written into its stored config (another far field)."""
    p = write_run(path, "growth", 6.8, force, D_chamber=chamber * D_ROOT, run_seed=seed,
                  sem_force=0.001 * force, **kw)
    with xr.open_dataset(p, engine="h5netcdf") as ds:
        ds = ds.load()
    ds.attrs["walls"] = "lateral_servo"
    if far is not None:
        cfg = json.loads(ds.attrs["config"])
        cfg["sample"] = {"refinement": far}
        ds.attrs["config"] = json.dumps(cfg)
    return store.write(ds, p)


def _series(tmp_path, f20, f40, tag=""):
    """One folder (one series): 20 D_root on one packing, 40 D_root on len(f40)."""
    a = _run(tmp_path / f"s{tag}" / "w20.h5", f20, 20)
    b = [_run(tmp_path / f"s{tag}" / f"w40_{k}.h5", f, 40, seed=k) for k, f in enumerate(f40)]
    return [a] + b


def test_successive_widths_within_five_percent(tmp_path):
    """20 D_root on one packing (100 N), 40 D_root on two (101, 99 N): the pooled packing SD
    is sd(101, 99) = sqrt(2) N, the 20 D_root sigma sqrt(2) / 1, the 40 D_root one
    sqrt(2) / sqrt(2) = 1 N: d = 0, sigma_d = sqrt(3) %, |d| + 1.96 sigma_d = 3.4 % <= 5 %:
    converged at 20. The same runs with the 20 D_root packing at 108 N: +8 %, apart."""
    ds = width.width_dataset(_series(tmp_path, 100.0, [101.0, 99.0]))
    assert list(ds["width_size_width_D_root"].values) == pytest.approx([20.0, 40.0])
    assert list(ds["width_size_packings"].values) == [1, 2]
    sig = ds["width_size_sigma"].values * AREA
    assert sig == pytest.approx([math.sqrt(2.0), 1.0], rel=1e-6)
    assert set(ds["width_size_sigma_from"].values) == {"packing spread"}
    assert ds.sizes["width_check"] == 1
    assert ds["width_check_rel_diff"].values[0] == pytest.approx(0.0, abs=1e-9)
    assert ds["width_check_rel_diff_sigma"].values[0] == pytest.approx(math.sqrt(3) / 100,
                                                                      rel=1e-6)
    assert bool(ds["width_check_converged"].values[0])
    ds = width.width_dataset(_series(tmp_path, 108.0, [101.0, 99.0], "b"))
    assert ds["width_check_rel_diff"].values[0] == pytest.approx(0.08, rel=1e-6)
    assert not bool(ds["width_check_converged"].values[0])


def test_a_wide_packing_spread_refuses_the_verdict(tmp_path):
    """Equal means (100 N at both widths) but packings 110 and 90 N at 40 D_root: the spread
    (SD 14 N), not the runs' 0.1 % SEM, is the sigma, and it refuses the verdict; with one
    packing per width the runs' SEM is all there is, and the verdict says so."""
    ds = width.width_dataset(_series(tmp_path, 100.0, [110.0, 90.0]))
    assert ds["width_check_rel_diff"].values[0] == pytest.approx(0.0, abs=1e-9)
    assert ds["width_check_rel_diff_sigma"].values[0] > 0.15
    assert not bool(ds["width_check_converged"].values[0])
    ds = width.width_dataset(_series(tmp_path, 100.0, [100.0], "one"))
    assert set(ds["width_size_sigma_from"].values) == {"run SEM"}
    assert bool(ds["width_check_converged"].values[0])
    assert "run SEM / run SEM" in width.width_markdown(ds)


def test_a_climbing_run_leaves_no_verdict(tmp_path):
    """One 40 D_root packing ramps +60 %: not steady, its width keeps the steady one's mean
    but the pair has no verdict (every packing must be steady)."""
    runs = _series(tmp_path, 100.0, [100.0])
    runs.append(_run(tmp_path / "s" / "ramp.h5", 100.0, 40, seed=5, ramp=0.6))
    ds = width.width_dataset(runs)
    assert list(ds["width_size_steady_packings"].values) == [1, 1]
    assert list(ds["width_size_packings"].values) == [1, 2]
    assert not bool(ds["width_check_every_steady"].values[0])
    assert not bool(ds["width_check_converged"].values[0])
    assert "not every packing steady" in width.width_markdown(ds)


def test_another_far_field_is_another_scene(tmp_path):
    """A 40 D_root run with a refinement capped at 6 D50 is not averaged with the unrefined
    ones: two groups, and the group with one width has no check."""
    runs = _series(tmp_path, 100.0, [100.0])
    far = {"per_root": 1.0, "per_d50": 5.0, "factor": 1.5, "max_scale": 6.0, "layers": 4}
    runs.append(_run(tmp_path / "s" / "far.h5", 130.0, 40, far=far))
    ds = width.width_dataset(runs)
    assert ds.sizes["width_size"] == 3 and ds.sizes["width_check"] == 1
    groups = ds["width_size_group"].values
    assert len(set(groups)) == 2
    farther = [i for i in range(3) if ds["width_size_far_field_D50"].values[i] == 6.0]
    assert len(farther) == 1 and ds["width_size_packings"].values[farther[0]] == 1


def test_a_packing_compacted_to_the_tips_porosity_is_another_scene(tmp_path):
    """compaction.porosity_at = tip (the run file's packing_porosity_judged) is another
    compaction: not averaged with the box-judged runs of the same folder."""
    runs = _series(tmp_path, 100.0, [100.0])
    with xr.open_dataset(runs[1], engine="h5netcdf") as ds:
        ds = ds.load()
    ds.attrs["packing_porosity_judged"] = "tip"
    store.write(ds, runs[1])
    ds = width.width_dataset(runs)
    assert ds.sizes["width_size"] == 2 and "width_check" not in ds.sizes
    assert sorted(ds["width_run_porosity_judged"].values) == ["box", "tip"]
    assert "(tip) |" in width.width_markdown(ds)


def test_the_report_and_fig5_show_the_series(tmp_path):
    """analyse(widths=) puts the series in the sweep file; the report prints its section and
    draw_widths draws one marker per width, the converged width marked."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from rootsweep.plots.chamber import draw_widths
    runs = _series(tmp_path, 100.0, [101.0, 99.0])
    out = tmp_path / "sweep.h5"
    ds = summary.analyse([runs[0]], out_path=out, reduction_ratios=(), force_ratios=(),
                         widths=runs)
    assert ds.sizes["width_size"] == 2
    md = write_report(out, tmp_path / "figures", tmp_path / "report.md").read_text()
    assert "## Wider chambers: successive sizes" in md
    assert "**converged** at 20 D_root" in md
    # no soil diagnostics in these files: shown as absent; no judged porosity: the box's
    assert "| - / - | - (box) |" in md
    fig, ax = plt.subplots()
    assert draw_widths(ax, ds, 6.8) == 2 and draw_widths(ax, ds, 2.6) == 0
    assert any("converged: 20" in t.get_text() for t in ax.texts)
    plt.close(fig)


def test_two_folders_are_two_series(tmp_path):
    """The same scene in two folders (e.g. two compaction protocols, which the run files do
    not tell apart) is two series, each with its own verdict, named by its folder."""
    a = [_run(tmp_path / "rounds" / f"g{k}.h5", f, w, seed=k)
         for k, (f, w) in enumerate(((100.0, 20), (101.0, 40)))]
    b = [_run(tmp_path / "low_friction" / f"g{k}.h5", f, w, seed=k)
         for k, (f, w) in enumerate(((100.0, 20), (130.0, 40)))]
    ds = width.width_dataset(a + b)
    assert ds.sizes["width_size"] == 4 and ds.sizes["width_check"] == 2
    by = {str(ds["width_size_series"].values[i]): int(ds["width_size_group"].values[i])
          for i in range(4)}
    assert set(by) == {"rounds", "low_friction"}
    ok = {int(ds["width_check_group"].values[j]): bool(ds["width_check_converged"].values[j])
          for j in range(2)}
    assert ok[by["rounds"]] and not ok[by["low_friction"]]
    md = width.width_markdown(ds)
    assert "| rounds | 20 -> 40 |" in md and "| low_friction | 20 -> 40 |" in md


def test_a_width_whose_packings_mean_curve_rises_takes_no_part_in_a_verdict(tmp_path):
    """The sweep's ensemble gate on a width: six packings at 40 D_root share a 12 % rise under
    AR(1) noise of 8 % (the noise of test_analysis' gate test), each flat within its own
    resolution, their mean curve not; beside one flat packing at 20 D_root. With the gate
    (default) the 40 D_root width is refused and the pair has no verdict; without it the
    pair is judged (every packing steady; -2.2 +/- 6.2 %, apart with the 95 % interval: the
    one 20 D_root packing carries the six's spread)."""
    import numpy as np
    from rootsweep.analysis.runs import run_result
    from rootsweep.analysis.steady_state import SteadyRule
    rng = np.random.default_rng(4)

    def ar(m, s):
        return ar1_noise(rng, m, s)

    ramped = [_run(tmp_path / "s" / f"w40_{k}.h5", 3.0, 40, seed=k, ramp=0.12, noise=ar(90, 0.08))
              for k in range(8)]
    ramped = [p for p in ramped if run_result(p)["steady"]]
    assert len(ramped) >= 2
    runs = [_run(tmp_path / "s" / "w20.h5", 3.0, 20)] + ramped
    ds = width.width_dataset(runs)
    w = list(ds["width_size_width_D_root"].values)
    i40 = w.index(40.0)
    assert str(ds["width_size_ensemble_reason"].values[i40]) == "trend"
    assert bool(ds["width_size_refused"].values[i40])
    assert str(ds["width_size_ensemble_reason"].values[w.index(20.0)]) == "n/a"
    assert bool(ds["width_check_refused"].values[0])
    assert bool(ds["width_check_every_steady"].values[0])  # steadiness one by one
    assert not bool(ds["width_check_converged"].values[0])
    # the difference is shown, the verdict withheld
    assert ds["width_check_rel_diff"].values[0] == pytest.approx(-0.022, abs=0.001)
    md = width.width_markdown(ds)
    assert "**refused**, trend: +" in md and "a width refused as an ensemble" in md
    off = width.width_dataset(runs, SteadyRule(ensemble_gate=False))
    assert not bool(off["width_size_refused"].values[i40])
    assert not bool(off["width_check_refused"].values[0])
    assert not bool(off["width_check_converged"].values[0])  # judged: apart
    assert off["width_check_rel_diff"].values[0] == pytest.approx(-0.022, abs=0.001)
    md_off = width.width_markdown(off)
    assert "not steady (trend; the ensemble gate off)" in md_off and "**refused**" not in md_off
    assert "apart by more than 5%" in md_off
    # a sweep file from before the gate (no ensemble variables) still renders
    old = ds.drop_vars([v for v in ds if "refused" in v or "ensemble" in v])
    md_old = width.width_markdown(old)
    assert "| - |" in md_old and "refused" not in md_old


def test_a_folder_is_judged_by_the_rule_it_was_made_under(tmp_path):
    """analysis.stored_steady: the same series (3 D_root of travel) judged by a rule whose
    window starts at 2.5 D_root is a set of short windows, no verdict; with its folder's
    own rule (min_start_root 0, the rule such runs were stopped under) it is steady and
    converged, the run table records each run's earliest window start and the report names
    the series judged by their own rule."""
    runs = _series(tmp_path, 100.0, [101.0, 99.0], "old")
    late = {"min_start_root": 2.5}
    ds = width.width_dataset(runs, summary.SteadyRule.from_config(late))
    assert not any(ds["width_run_steady"].values)
    assert not bool(ds["width_check_converged"].values[0])
    out = tmp_path / "sweep.h5"
    ds = summary.analyse([runs[0]], out_path=out, reduction_ratios=(), force_ratios=(),
                         widths=runs, steady=late,
                         stored_steady={str(tmp_path / "sold"): {"min_start_root": 0.0}})
    assert all(ds["width_run_steady"].values)
    assert list(ds["width_run_rule_min_start_root"].values) == [0.0, 0.0, 0.0]
    assert bool(ds["width_check_converged"].values[0])
    md = write_report(out, tmp_path / "figures", tmp_path / "report.md").read_text()
    assert "The series sold is judged by the rule it was made under, the window's " \
           "earliest start at 0 D_root" in md
    assert "where the sweep's runs are judged from 2.5 D_root" in md
