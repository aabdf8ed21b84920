"""Both boundary types on the same packing (analysis/bracket.py): twins found by their
scene, compared record by record, the chamber study's 10 % verdict."""

import math
from pathlib import Path

import pytest
import xarray as xr

from rootsweep import store
from rootsweep.analysis import bracket, summary
from rootsweep.report import write_report
from synthetic_results import write_run


def _run(path, force, walls, lateral=1e5, **kw):
    p = write_run(path, "growth", 6.8, force, **kw)
    with xr.open_dataset(p, engine="h5netcdf") as ds:
        ds = ds.load()
    ds.attrs["walls"] = walls
    ws = ds["wall_stress"].values.copy()
    ws[:, :4] = lateral  # x_min, x_max, y_min, y_max (write_run's wall order)
    ds["wall_stress"] = (ds["wall_stress"].dims, ws, ds["wall_stress"].attrs)
    return store.write(ds, p)


def test_twins_agree_within_the_tolerance(tmp_path):
    """Rigid walls 5 % above side walls on one packing: the paired difference is
    (F_rigid - F_side) / their mean to the pattern's SEM, and converged (|d| + 1.96 sigma
    < 10 %); at +15 % the same pair is apart."""
    side = _run(tmp_path / "runs" / "g.h5", 100.0, "lateral_servo")
    close = _run(tmp_path / "b5" / "g.h5", 105.0, "fixed")
    far = _run(tmp_path / "b15" / "g.h5", 115.0, "fixed")
    (a, b), = bracket.twins([close], [side])
    assert a["walls"] == "lateral_servo" and b["walls"] == "fixed"
    row, = bracket.bracket_rows([(a, b)])
    assert row["steady"] and row["converged"]
    assert row["paired_rel_diff"] == pytest.approx(5.0 / 102.5, rel=1e-3)
    assert 0.0 < row["paired_rel_diff_sigma"] < 0.005
    row, = bracket.bracket_rows(bracket.twins([far], [side]))
    assert row["steady"] and not row["converged"]
    assert row["paired_rel_diff"] == pytest.approx(15.0 / 107.5, rel=1e-3)
    # the same 15 % passes a 20 % tolerance: the verdict is the tolerance's, not fixed
    row, = bracket.bracket_rows(bracket.twins([far], [side]), tol=0.20)
    assert row["converged"]


def test_a_twin_that_climbs_is_not_converged(tmp_path):
    """A rigid-wall twin whose pressure ramps +60 % is not steady: no paired difference,
    no verdict, whatever its mean."""
    side = _run(tmp_path / "runs" / "g.h5", 100.0, "lateral_servo")
    ramp = _run(tmp_path / "b" / "g.h5", 101.0, "fixed", ramp=0.6)
    row, = bracket.bracket_rows(bracket.twins([ramp], [side]))
    assert row["run_steady"] and not row["twin_steady"]
    assert not row["steady"] and not row["converged"]
    assert row["paired_rel_diff"] != row["paired_rel_diff"]  # NaN


def test_a_bracket_file_needs_a_twin(tmp_path):
    """Another packing (seed, or the same name with another grain count) or the same walls
    is no twin: the error names the file."""
    side = _run(tmp_path / "runs" / "g.h5", 100.0, "lateral_servo")
    other = _run(tmp_path / "b" / "seed.h5", 100.0, "fixed", run_seed=3)
    same = _run(tmp_path / "c" / "walls.h5", 100.0, "lateral_servo")
    count = _run(tmp_path / "d" / "count.h5", 100.0, "fixed", particles=6000)
    for p in (other, same, count):
        with pytest.raises(ValueError, match=p.name):
            bracket.twins([p], [side])


def test_the_report_shows_the_pair(tmp_path):
    """analyse(bracket=) puts the pair in the sweep file; the report prints its section."""
    side = _run(tmp_path / "runs" / "g.h5", 100.0, "lateral_servo")
    rigid = _run(tmp_path / "b" / "g.h5", 105.0, "fixed")
    out = tmp_path / "sweep.h5"
    ds = summary.analyse([side], out_path=out, reduction_ratios=(), force_ratios=(),
                         bracket=[rigid])
    assert ds.sizes["bracket"] == 1 and bool(ds["bracket_converged"].values[0])
    md = write_report(out, tmp_path / "figures", tmp_path / "report.md").read_text()
    assert "## Both boundary types on the same packings" in md
    p_rigid = float(ds["bracket_twin_pressure"].values[0]) / 1e6
    assert p_rigid == pytest.approx(105.0 / (math.pi * 6.8e-3 ** 2 / 4) / 1e6, rel=1e-9)
    assert f"rigid walls: {p_rigid:.4g} +/-" in md
    assert "side walls at the pressure: " in md
    assert "**converged**" in md


def test_fig5_draws_the_pair_at_the_profiles_chamber(tmp_path):
    """draw_bracket: one marker per boundary type at D_chamber / D_root (20), the width
    marked converged when the pair is; a pair apart by 15 % is drawn but not marked."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from rootsweep.plots.chamber import draw_bracket
    side = _run(tmp_path / "runs" / "g.h5", 100.0, "lateral_servo")
    for force, marked in ((105.0, True), (115.0, False)):
        rigid = _run(tmp_path / f"b{force:g}" / "g.h5", force, "fixed")
        ds = summary.analyse([side], reduction_ratios=(), force_ratios=(), bracket=[rigid])
        fig, ax = plt.subplots()
        assert draw_bracket(ax, ds, 6.8) == 1 and draw_bracket(ax, ds, 2.6) == 0
        xs = sorted(float(c.get_children()[0].get_xdata()[0]) for c in ax.containers)
        assert xs == pytest.approx([20 * 0.96, 20 * 1.04])
        assert any("converged: 20" in t.get_text() for t in ax.texts) == marked
        plt.close(fig)
    # a climbing twin: drawn hollow at its mean over the steady run's window, no mark
    ramp = _run(tmp_path / "ramp" / "g.h5", 100.0, "fixed", ramp=0.6)
    ds = summary.analyse([side], reduction_ratios=(), force_ratios=(), bracket=[ramp])
    fig, ax = plt.subplots()
    assert draw_bracket(ax, ds, 6.8) == 1
    hollow = [ln for ln in ax.lines if ln.get_markerfacecolor() == "white"]
    assert len(hollow) == 1 and hollow[0].get_xdata()[0] == pytest.approx(20 * 1.04)
    assert hollow[0].get_ydata()[0] == pytest.approx(
        float(ds["bracket_window_twin_pressure"].values[0]) / 1e6)
    assert not any("converged" in t.get_text() for t in ax.texts)
    plt.close(fig)


def test_confinement_gives_the_stress_exponent(tmp_path):
    """A rigid twin whose lateral walls carry twice the side walls' 100 kPa and whose
    pressure is sqrt(2) times higher: n = ln(sqrt 2) / ln 2 = 0.5 over the window; the end
    stresses are the walls' own; the report prints both."""
    side = _run(tmp_path / "runs" / "g.h5", 100.0, "lateral_servo")
    rigid = _run(tmp_path / "b" / "g.h5", 100.0 * math.sqrt(2.0), "fixed", lateral=2e5)
    row, = bracket.bracket_rows(bracket.twins([rigid], [side]))
    assert row["stress_exponent"] == pytest.approx(0.5, rel=1e-3)
    assert row["run_lateral_stress_end"] == pytest.approx(1e5)
    assert row["twin_lateral_stress_end"] == pytest.approx(2e5)
    assert row["window_twin_pressure"] / row["window_run_pressure"] == \
        pytest.approx(math.sqrt(2.0), rel=1e-3)
    # equal lateral stresses: no exponent (NaN), not a division by ~0
    same = _run(tmp_path / "c" / "g.h5", 120.0, "fixed")
    row, = bracket.bracket_rows(bracket.twins([same], [side]))
    assert math.isnan(row["stress_exponent"])
    ds = bracket.bracket_dataset([rigid], [side])
    md = bracket.bracket_markdown(ds)
    assert "| 100 / 200 | 0.50 | 100 / 200 |" in md


@pytest.mark.parametrize("key", ["stored_bracket", "stored_widths"])
def test_stored_folder_must_exist(tmp_path, key):
    """analysis.stored_bracket / stored_widths name a folder: its .h5 files sorted, none
    without the key, a missing folder an error naming the key (before any compute)."""
    import yaml
    from snakemake.utils import update_config
    from rootsweep.plan import SweepPlan
    root = Path(__file__).resolve().parents[1]
    cfg = yaml.safe_load(open(root / "config" / "config.yaml"))
    update_config(cfg, yaml.safe_load(open(root / "config" / "smoke.yaml")))
    assert getattr(SweepPlan(cfg), key)() == []
    folder = tmp_path / "stored"
    folder.mkdir()
    for name in ("b.h5", "a.h5", "notes.md"):
        (folder / name).write_text("")
    cfg["analysis"][key] = str(folder)
    assert [p.rsplit("/", 1)[-1] for p in getattr(SweepPlan(cfg), key)()] == ["a.h5", "b.h5"]
    cfg["analysis"][key] = str(tmp_path / "nowhere")
    with pytest.raises(ValueError, match=f"analysis.{key}"):
        getattr(SweepPlan(cfg), key)()
    if key == "stored_widths":
        # a list of folders, one series each, in the order given
        other = tmp_path / "other"
        other.mkdir()
        (other / "c.h5").write_text("")
        cfg["analysis"][key] = [str(other), str(folder)]
        assert [p.rsplit("/", 1)[-1] for p in SweepPlan(cfg).stored_widths()] == \
            ["c.h5", "a.h5", "b.h5"]


def test_a_kept_twin_pairs_where_the_profile_moved_on(tmp_path):
    """The profile's run is regenerated (another grain count: not the bracket's scene); the
    side-wall run of the earlier rule, kept under bracket/twins/, is the pair instead; the
    profile's own run wins where both are the scene; without the kept twin it is an error."""
    new = _run(tmp_path / "runs" / "g.h5", 90.0, "lateral_servo", particles=6000)
    old = _run(tmp_path / "b" / "twins" / "g.h5", 100.0, "lateral_servo")
    rigid = _run(tmp_path / "b" / "g.h5", 105.0, "fixed")
    ds = summary.analyse([new], reduction_ratios=(), force_ratios=(), bracket=[rigid],
                         bracket_twins=[old])
    assert ds.sizes["bracket"] == 1
    assert float(ds["bracket_paired_rel_diff"].values[0]) == pytest.approx(5.0 / 102.5,
                                                                           rel=1e-3)
    with pytest.raises(ValueError, match=rigid.name):
        summary.analyse([new], reduction_ratios=(), force_ratios=(), bracket=[rigid])
    same = _run(tmp_path / "runs2" / "g.h5", 95.0, "lateral_servo")
    (a, _), = bracket.twins([rigid], [same, old])
    assert a["path"] == str(same)


def test_stored_bracket_twins_lists_the_subfolder(tmp_path):
    """<analysis.stored_bracket>/twins/*.h5 sorted; [] without the subfolder or the key."""
    import yaml
    from snakemake.utils import update_config
    from rootsweep.plan import SweepPlan
    root = Path(__file__).resolve().parents[1]
    cfg = yaml.safe_load(open(root / "config" / "config.yaml"))
    update_config(cfg, yaml.safe_load(open(root / "config" / "smoke.yaml")))
    assert SweepPlan(cfg).stored_bracket_twins() == []
    folder = tmp_path / "stored"
    folder.mkdir()
    cfg["analysis"]["stored_bracket"] = str(folder)
    assert SweepPlan(cfg).stored_bracket_twins() == []
    (folder / "twins").mkdir()
    for name in ("b.h5", "a.h5", "notes.md"):
        (folder / "twins" / name).write_text("")
    assert [p.rsplit("/", 1)[-1] for p in SweepPlan(cfg).stored_bracket_twins()] == \
        ["a.h5", "b.h5"]
