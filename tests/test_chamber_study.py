"""The chamber study's bookkeeping: exact key~value names, the convergence verdict and the
refinement test (synthetic rows with known answers)."""
import math
import numpy as np

import pytest
from hypothesis import given, strategies as st

from rootsweep.analysis.chamber import convergence, refinement_test
from rootsweep.workflow import exact, fmt, name_values


@pytest.mark.parametrize("x, text", [(5, "5"), (6.8, "6.8"), (0.1, "0.1"), (1.5, "1.5"),
                                     (136, "136"), (1e-05, "1e-05"), (15.912, "15.912")])
def test_exact_spells_the_value_itself(x, text):
    assert exact(x) == text


@given(st.floats(min_value=1e-6, max_value=1e6, allow_nan=False))
def test_exact_reads_back_as_the_same_float(x):
    assert float(exact(x)) == x


@pytest.mark.parametrize("x, text", [(1.8 * 6.8, "12.24"), (15.912, "15.912"), (0.1 + 0.2, "0.3"),
                                     (136.0, "136"), (2.5e-05, "2.5e-05"), (10, "10")])
def test_main_sweep_names_spell_the_planned_value(x, text):
    """fmt (the main sweep's wildcards): the planned value, float noise off, written exactly
    (a 15.912 D50 chamber is named, and so run, as 15.912; 4 digits made it 15.91)."""
    assert fmt(x) == text
    assert float(fmt(x)) == pytest.approx(x, rel=1e-12)


def test_name_values_reads_every_pair_back():
    name = ("results/chamber/runs/mode~push_walls~lateral_servo_ratio~6.8_top~1.5"
            "_wroot~20_rref~1.5_seed~0.h5")
    assert name_values(name) == {"mode": "push", "walls": "lateral_servo", "ratio": "6.8",
                                 "top": "1.5", "wroot": "20", "rref": "1.5", "seed": "0"}
    with pytest.raises(ValueError, match="key~value"):
        name_values("growth_r6.8_c12.24.h5")
    with pytest.raises(ValueError, match="twice"):
        name_values("a~1_a~2.h5")


STUDY = dict(ratio=6.8, unit="root", tip_depth=1.5, widths=[2, 3, 5, 10, 20], refine_from=10,
             rref=1.5, walls=["fixed", "lateral_servo"], modes=["growth"],
             refinement_test=dict(width=5, rref=[1, 1.5], seeds=[0, 1]))


def _row(walls, width, p, sem=0.05e6, steady=True, rref=None, seed=0, window=None, mode="growth"):
    if rref is None:
        rref = 1.5 if width >= 10 else math.nan
    return dict(mode=mode, walls=walls, width=float(width), rref=float(rref), seed=seed,
                comp="walls", bottom=math.nan,
                steady=steady, steady_mean_pressure=p if steady else math.nan,
                steady_sem_pressure=sem if steady else math.nan,
                window_mean_pressure=p if window is None else window, grains=1000,
                wall_seconds=10.0, compaction_seconds=20.0)


# rigid walls fall towards the free-field answer, side walls at the pressure rise to it
FIXED = {2: 40e6, 3: 20e6, 5: 12e6, 10: 10.5e6, 20: 10.3e6}
SERVO = {2: 3e6, 3: 5e6, 5: 8e6, 10: 9.9e6, 20: 10.2e6}


def test_converged_width_is_where_the_bounds_meet():
    rows = [_row("fixed", w, p) for w, p in FIXED.items()]
    rows += [_row("lateral_servo", w, p) for w, p in SERVO.items()]
    c = convergence(rows, STUDY)["growth"]
    assert c["converged_width"] == 10
    hits = {(k["kind"], k["width"], k["walls"]) for k in c["checks"] if k["converged"]}
    # at 10 D_root: 10.5 vs 9.9 MPa, 5.9 % apart (< 10 %); 10 -> 20: 1.9 % and 3.0 % (< 5 %)
    assert hits == {("bracket", 10, "both"), ("bracket", 20, "both"),
                    ("successive", 10, "fixed"), ("successive", 10, "lateral_servo")}


def test_unsteady_or_uncertain_points_do_not_converge():
    rows = [_row("fixed", w, p, steady=w < 10) for w, p in FIXED.items()]
    rows += [_row("lateral_servo", w, p) for w, p in SERVO.items()]
    c = convergence(rows, STUDY)["growth"]
    # fixed unsteady from 10 on: only the side walls' 10 -> 20 (3.0 %) is left
    assert c["converged_width"] == 10
    assert [k["walls"] for k in c["checks"] if k["converged"]] == ["lateral_servo"]
    # the same pressures with 0.5 MPa SEMs (7 % on the differences): at 20 D_root the two
    # bounds are 1 % apart, but 1 % + 1.96 x 6.9 % > 10 %
    rows = [_row("fixed", w, p, sem=0.5e6) for w, p in FIXED.items()]
    rows += [_row("lateral_servo", w, p, sem=0.5e6) for w, p in SERVO.items()]
    assert math.isnan(convergence(rows, STUDY)["growth"]["converged_width"])


def test_the_series_uses_the_studys_refinement_only():
    rows = [_row("fixed", w, p) for w, p in FIXED.items()]
    rows += [_row("lateral_servo", w, p) for w, p in SERVO.items()]
    # an unrefined 10 D_root pair that would bracket at once is not part of the series
    rows += [_row("fixed", 10, 9.0e6, rref=math.nan), _row("lateral_servo", 10, 9.0e6,
                                                           rref=math.nan)]
    assert convergence(rows, STUDY)["growth"]["converged_width"] == 10
    rows = [r for r in rows if not (r["width"] == 10 and r["rref"] == 1.5)]
    c = convergence(rows, STUDY)["growth"]
    assert c["converged_width"] == 20  # without the refined 10 pair: only 20 brackets


def test_refinement_error_against_the_seed_spread():
    rows = [_row("fixed", 5, 10e6, seed=0), _row("fixed", 5, 11e6, seed=1),
            _row("fixed", 5, 9e6, rref=1), _row("fixed", 5, 10.2e6, rref=1.5)]
    out = {(r["walls"], r["rref"] if not math.isnan(r["rref"]) else None): r
           for r in refinement_test(rows, dict(STUDY, walls=["fixed"]))}
    base = out[("fixed", None)]
    assert base["pressure"] == pytest.approx(10.5e6)
    assert base["spread"] == pytest.approx(math.sqrt(0.5) * 1e6 / 10.5e6)  # 6.7 %
    assert out[("fixed", 1.0)]["error"] == pytest.approx(-1.5 / 10.5)
    assert not out[("fixed", 1.0)]["inside"]
    assert out[("fixed", 1.5)]["inside"]


def test_plan_names_every_run_once_and_reads_back():
    from rootsweep import plan
    study = dict(ratio=6.8, unit="root", tip_depth=1.5, widths=[2, 5, 20], seeds=[0],
                 refine_from=10, rref=1.5,
                 refinement_test=dict(width=5, rref=[1, 1.5], seeds=[0, 1]))
    rows = plan.study_runs(study, ["growth", "push"], ["fixed", "lateral_servo"])
    paths = [r["path"] for r in rows]
    assert len(paths) == len(set(paths))
    # 3 widths x 2 modes x 2 walls, plus the test: seed 1 and two R_ref per wall (the
    # unrefined seed-0 growth runs at 5 D_root are already in the series)
    assert len(rows) == 12 + 2 * 3
    assert sum(r["role"] == "refinement" for r in rows) == 6
    for r in rows:
        kv = name_values(r["path"])
        assert float(kv["wroot"]) == r["width"] and kv["walls"] == r["walls"]
        assert (kv["rref"] == "none") == (r["rref"] is None)
    assert {r["rref"] for r in rows if r["width"] == 20} == {1.5}


def test_growth_compacted_packings_are_named_and_planned():
    """A refined series compacted by radius growth carries _comp~growth after its rref (read
    back by parse_rref and name_values); the unrefined widths and the refinement test's
    walls-compacted R_ref keep the old names; growth_rref adds one run per wall; the sample
    section asks for the growth method."""
    from rootsweep import plan
    assert plan.rref_token(None) == "none" and plan.rref_token(1.0) == "1"
    assert plan.rref_token(1.0, "growth") == "1_comp~growth"
    assert plan.parse_rref("1_comp~growth") == (1.0, "growth")
    assert plan.parse_rref("none") == (None, "walls")
    with pytest.raises(ValueError, match="allowed"):
        plan.parse_rref("1_comp~shake")
    study = dict(ratio=6.8, unit="root", tip_depth=1.5, widths=[3, 10], seeds=[0],
                 refine_from=10, rref=1, compaction="growth", protocol_widths=[3],
                 refinement_test=dict(width=5, rref=[1], growth_rref=[1], seeds=[0]))
    rows = plan.study_runs(study, ["growth"], ["fixed", "lateral_servo"])
    by = {(r["width"], r["rref"], r["comp"], r["walls"]): r for r in rows}
    # per wall: the series at 3 (unrefined) and 10 (R_ref 1), both by growth; the protocol
    # test at 3 (wall servo); the refinement test at 5: unrefined and R_ref 1 by the wall
    # servo, R_ref 1 by growth
    assert len(rows) == 2 * 6
    assert {r["role"] for r in rows if r["width"] == 3.0 and r["comp"] == "walls"} == \
        {"protocol"}
    p = by[(10.0, 1.0, "growth", "fixed")]["path"]
    assert "_rref~1_comp~growth_seed~0.h5" in p
    kv = name_values(p)
    assert kv["rref"] == "1" and kv["comp"] == "growth" and kv["wroot"] == "10"
    assert by[(3.0, None, "growth", "fixed")]["path"].endswith("_rref~none_comp~growth_seed~0.h5")
    assert "_comp~" not in by[(5.0, 1.0, "walls", "fixed")]["path"]
    assert "_comp~" not in by[(5.0, None, "walls", "fixed")]["path"]
    assert "_comp~growth" in by[(5.0, 1.0, "growth", "fixed")]["path"]
    smp = plan.study_sample({"D50": 0.001, "compaction": {"chunk": 500}}, {"per_root": 2.0},
                            {"factor": 1.5, "max_scale": 3.0, "layers": 4},
                            6.8, "root", 1.5, 10, 1.0, 0, "growth")
    assert smp["compaction"] == {"chunk": 500, "method": "growth"}


def test_protocol_test_pairs_each_series_run_with_the_other_protocol():
    from rootsweep.analysis.chamber import protocol_test
    study = dict(STUDY, compaction="growth", protocol_widths=[3])
    rows = [dict(_row("lateral_servo", 3, 4e6), comp="growth"),
            dict(_row("lateral_servo", 3, 3.8e6), comp="walls"),
            dict(_row("fixed", 3, 40e6, steady=False, window=40e6), comp="growth"),
            dict(_row("fixed", 3, 30e6), comp="walls")]
    out = {r["walls"]: r for r in protocol_test(rows, study)}
    assert out["lateral_servo"]["rel_diff"] == pytest.approx(-0.05)
    assert out["lateral_servo"]["measure"] == "steady mean"
    # one of the pair not steady: both by their equal-depth window means
    assert out["fixed"]["rel_diff"] == pytest.approx(-0.25)
    assert out["fixed"]["measure"] == "equal-depth window"


def test_vertical_test_runs_a_deeper_slab_of_the_same_width():
    """vertical_test: the series' runs at one width in a slab with more soil below the tip,
    named top~<top>_bot~<margin>, taller by BELOW_SLACK x the extra margin, the tip as far
    below the top; the analysis pairs each with the series' run (equal-depth windows where
    either is not steady) and keeps it out of the width series."""
    from rootsweep import plan
    from rootsweep.analysis.chamber import convergence, vertical_test
    from rootsweep.scenes.sample import BELOW_SLACK
    study = dict(ratio=6.8, unit="root", tip_depth=1.5, widths=[10], seeds=[0], refine_from=5,
                 rref=1, compaction="growth",
                 vertical_test=dict(widths=[10], bottom=3, walls=["fixed"], modes=["growth"]))
    rows = plan.study_runs(study, ["growth", "push"], ["fixed", "lateral_servo"])
    deep = [r for r in rows if r["role"] == "vertical"]
    assert len(rows) == 5 and len(deep) == 1
    assert "_top~1.5_bot~3_wroot~10_rref~1_comp~growth_seed~0.h5" in deep[0]["path"]
    assert plan.parse_top("1.5_bot~3") == (1.5, 3.0) and plan.parse_top("1.5") == (1.5, None)
    mt = {"per_root": 2.0, "per_d50": 30.0, "bottom_margin_root": 0.75,
          "bottom_margin_d50": 3.0}
    ref = {"factor": 1.5, "max_scale": 3.0, "layers": 4}
    a = plan.study_sample({"D50": 0.001}, mt, ref, 6.8, "root", 1.5, 10, 1, 0, "growth")
    b = plan.study_sample({"D50": 0.001}, mt, ref, 6.8, "root", 1.5, 10, 1, 0, "growth", 3.0)
    d_root = 6.8e-3
    assert b["H_chamber"] - a["H_chamber"] == pytest.approx(BELOW_SLACK * 2.25 * d_root)
    assert b["H_chamber"] - b["intruder"]["tip_height"] == pytest.approx(1.5 * d_root)
    series = _row("fixed", 10, 30e6, steady=False, window=30e6, rref=1)
    deeper = dict(_row("fixed", 10, 24e6, steady=False, window=24e6, rref=1), bottom=3.0)
    for r in (series, deeper):
        r["comp"] = "growth"
    out = vertical_test([series, deeper], study)
    assert len(out) == 1 and out[0]["rel_diff"] == pytest.approx(-0.2)
    assert out[0]["measure"] == "equal-depth window"
    # the deeper slab is not a point of the width series
    servo = dict(_row("lateral_servo", 10, 8e6, rref=1), comp="growth")
    conv = convergence([series, deeper, servo], dict(study, walls=["fixed", "lateral_servo"],
                                                      modes=["growth"]))
    assert [c["kind"] for c in conv["growth"]["checks"]] == ["bracket"]


def test_plan_sample_is_a_slab_of_one_height():
    from rootsweep import plan
    smp = {"D50": 0.001, "porosity": 0.41}
    mt = {"per_root": 2.0, "per_d50": 30.0, "bottom_margin_root": 0.75,
          "bottom_margin_d50": 3.0}
    ref = {"factor": 1.5, "max_scale": 3.0, "layers": 4}
    a = plan.study_sample(smp, mt, ref, 6.8, "root", 1.5, 2, None, 0)
    b = plan.study_sample(smp, mt, ref, 6.8, "root", 1.5, 20, 1.5, 3)
    assert a["H_chamber"] == b["H_chamber"]
    assert a["intruder"]["tip_height"] == b["intruder"]["tip_height"]
    assert b["D_chamber"] == pytest.approx(20 * 6.8e-3) and b["seed"] == 3
    assert b["refinement"]["per_root"] == 1.5 and b["refinement"]["per_d50"] == 0.0
    assert "refinement" not in a and "porosity" in a
    c = plan.study_sample(smp, mt, ref, 0.1, "d50", 10, 40, 5, 0)
    assert c["D_chamber"] == pytest.approx(0.040) and c["refinement"]["per_d50"] == 5.0
    with pytest.raises(ValueError, match="unit"):
        plan.study_sample(smp, mt, ref, 6.8, "mm", 1.5, 2, None, 0)


def test_refused_cases_are_left_out_of_the_plan():
    from rootsweep import plan
    study = dict(ratio=6.8, unit="root", tip_depth=1.5, widths=[2, 5], seeds=[0],
                 refused=[dict(walls="fixed", width=2, why="overlap")])
    rows = plan.study_runs(study, ["growth", "push"], ["fixed", "lateral_servo"])
    assert len(rows) == 6
    assert not [r for r in rows if r["walls"] == "fixed" and r["width"] == 2]
    assert plan.refusal(study, "push", "fixed", 2.0) == "overlap"
    assert plan.refusal(study, "push", "lateral_servo", 2.0) is None


def test_chamber_files_to_fig5_end_to_end(tmp_path):
    """Synthetic run files under the study's names -> chamber_dataset (steady means, the
    bracket verdict) -> the sweep's chamber_* variables -> Fig. 5 panel (a) and the study's
    own figures, written from stored results only."""
    from synthetic_results import write_run
    from rootsweep import plan, plots, store
    from rootsweep.analysis import summary
    from rootsweep.analysis.chamber import chamber_dataset
    from rootsweep.plots._common import LAST, layout_problems
    from rootsweep.plots.chamber import (fig_chamber, fig_chamber_curves, fig_chamber_depth,
                                         from_sweep)
    study = dict(ratio=6.8, unit="root", tip_depth=1.5, widths=[2, 5], seeds=[0],
                 walls=["fixed", "lateral_servo"], modes=["growth"],
                 refused=[dict(walls="fixed", width=2, why="overlap")],
                 vertical_test=dict(widths=[5], bottom=[3]))
    area = math.pi * 6.8e-3 ** 2 / 4
    force = {("lateral_servo", 2): 2.2e6 * area, ("lateral_servo", 5): 9.8e6 * area,
             ("fixed", 5): 10.4e6 * area}
    paths, deep = [], []
    for r in plan.study_runs(study, study["modes"], study["walls"]):
        p = tmp_path / r["path"]
        p.parent.mkdir(parents=True, exist_ok=True)
        f = force[(r["walls"], r["width"])] * (1.0 if r["bottom"] is None else 1.02)
        below = 6.8e-3 * (1.0 if r["bottom"] is None else 1.25 * 3 + 0.25 * 2)
        write_run(p, "growth", 6.8, f, sem_force=0.005 * f, D_chamber=r["width"] * 6.8e-3,
                  below_end=below)
        (paths if r["bottom"] is None else deep).append(p)
    assert len(paths) == 3 and len(deep) == 2
    # the deeper slabs: their own figure, the soil below the tip at the end read back
    dv = chamber_dataset(paths + deep, study)
    assert sorted(float(x) for x in dv["below_end"].values) == \
        pytest.approx([1.0, 1.0, 1.0, 4.25, 4.25])
    assert dv.sizes["vert"] == 2 and np.allclose(dv["vert_rel_diff"].values, 0.02, atol=1e-3)
    png, _ = fig_chamber_depth(dv, tmp_path / "fd.png")
    assert png.stat().st_size > 5000 and layout_problems(LAST["figure"]) == []
    assert len(LAST["figure"].axes[0].lines) >= 2 * 3  # two walls: a line and two markers
    ds = chamber_dataset(paths, study)
    assert ds["steady"].values.all()
    # at 5 D_root: 10.4 against 9.8 MPa, 5.9 % apart (+ 1.96 x 0.7 %): the bracket closes
    assert ds.attrs["converged_width_growth"] == 5.0
    store.write(ds, tmp_path / "chamber.h5")
    sweep = summary.analyse([paths[0]], None, None, tmp_path / "sweep.h5",
                            chamber_study=[tmp_path / "chamber.h5"])
    back = from_sweep(sweep)
    assert back.sizes["run"] == 3 and back.attrs["converged_width_growth"] == 5.0
    for png, pdf in (plots.fig5_sensitivity(tmp_path / "sweep.h5", tmp_path / "f5.png"),
                     fig_chamber(ds, tmp_path / "fc.png"),
                     fig_chamber_curves(ds, tmp_path / "fcc.png")):
        assert png.stat().st_size > 5000 and pdf.stat().st_size > 1000
    # a stored sweep file with its study replaced by another analysis file (one run fewer):
    # the new table and verdict, nothing of the old one
    store.write(chamber_dataset(paths[1:], study), tmp_path / "chamber2.h5")
    summary.replace_chamber_study(tmp_path / "sweep.h5", tmp_path / "chamber2.h5",
                                  tmp_path / "sweep2.h5")
    again = from_sweep(store.read(tmp_path / "sweep2.h5"))
    assert again.sizes["run"] == 2 and again.attrs["converged_width_growth"] == 5.0
    assert store.read(tmp_path / "sweep2.h5").attrs["chamber_source"].endswith("chamber2.h5")
    png, _ = plots.fig5_sensitivity(tmp_path / "sweep2.h5", tmp_path / "f5b.png")
    assert png.stat().st_size > 5000
    # two studies (the second in D50, as at D_root/D50 = 0.1): one more panel, each study
    # read back whole under its own prefix, and replacing them again leaves no third
    from rootsweep.plots.chamber import studies_from_sweep
    d50 = chamber_dataset(paths, dict(study, unit="d50"))
    d50.attrs["unit"] = "d50"
    store.write(d50, tmp_path / "chamber_d50.h5")
    for _ in range(2):
        summary.replace_chamber_study(tmp_path / "sweep2.h5",
                                      [tmp_path / "chamber.h5", tmp_path / "chamber_d50.h5"],
                                      tmp_path / "sweep3.h5")
        both = studies_from_sweep(store.read(tmp_path / "sweep3.h5"))
        assert [c.sizes["run"] for c in both] == [3, 3]
        assert [c.attrs["unit"] for c in both] == ["root", "d50"]
    png, _ = plots.fig5_sensitivity(tmp_path / "sweep3.h5", tmp_path / "f5c.png")
    fig = LAST["figure"]
    # no velocity runs beside the studies: that panel is left out, not drawn empty
    assert len(fig.axes) == 2 and layout_problems(fig) == []
    assert "D_{50}" in fig.axes[1].get_xlabel()
    assert fig.axes[1].get_title(loc="left").startswith("(b)")
    assert not any(t.get_text() == "no sensitivity runs" for ax in fig.axes for t in ax.texts)


def test_refinement_test_compaction_sets_the_baseline_and_the_refined_packings():
    """refinement_test.compaction = growth: the unrefined seeds and every R_ref of the test
    are growth packings (named _comp~growth), and the analysis compares them with each other,
    not with a wall-servo run of the same width."""
    from rootsweep import plan
    from rootsweep.analysis.chamber import refinement_test
    study = dict(ratio=0.1, unit="d50", tip_depth=5, widths=[10], seeds=[0],
                 compaction="growth", walls=["fixed"],
                 refinement_test=dict(width=20, rref=[5], seeds=[0, 1], compaction="growth"))
    rows = [r for r in plan.study_runs(study, ["growth"], ["fixed"]) if r["role"] == "refinement"]
    assert len(rows) == 3 and all(r["comp"] == "growth" for r in rows)
    assert all("_comp~growth_seed~" in r["path"] for r in rows)
    runs = [dict(_row("fixed", 20, p, rref=rr, seed=k), comp="growth")
            for p, rr, k in [(1.0e6, math.nan, 0), (1.2e6, math.nan, 1), (1.05e6, 5.0, 0)]]
    # a wall-servo run of the same width must not enter the baseline
    runs.append(dict(_row("fixed", 20, 9.0e6, seed=0), comp="walls"))
    out = refinement_test(runs, study)
    base = [o for o in out if math.isnan(o["rref"])][0]
    assert base["seeds"] == 2 and base["comp"] == "growth"
    assert base["pressure"] == pytest.approx(1.1e6)
    ref = [o for o in out if o["rref"] == 5.0][0]
    assert ref["error"] == pytest.approx(-0.05 / 1.1)


def test_vertical_test_entries_and_bottom_lists_plan_one_slab_each():
    """vertical_test as a list of entries with a list of bottom margins: each (width, margin)
    once (a repeated one is planned once), named bot~<margin>, and the analysis pairs every
    deeper slab with the series' run of its width."""
    from rootsweep import plan
    from rootsweep.analysis.chamber import vertical_test
    study = dict(ratio=6.8, unit="root", tip_depth=1.5, widths=[10, 20], seeds=[0],
                 refine_from=5, rref=1, compaction="growth", modes=["growth"],
                 walls=["fixed"],
                 vertical_test=[dict(widths=[10, 20], bottom=3),
                                dict(widths=[20], bottom=[3, 6, 10])])
    assert plan.vertical_cases(study, ["growth"], ["fixed"]) == [
        (10.0, 3.0, ["growth"], ["fixed"]), (20.0, 3.0, ["growth"], ["fixed"]),
        (20.0, 6.0, ["growth"], ["fixed"]), (20.0, 10.0, ["growth"], ["fixed"])]
    rows = plan.study_runs(study, ["growth"], ["fixed"])
    deep = sorted(r["path"] for r in rows if r["role"] == "vertical")
    assert len(deep) == 4 and len(set(deep)) == 4
    assert sum("_bot~10_wroot~20_" in p for p in deep) == 1
    runs = [dict(_row("fixed", w, p, steady=False, window=p, rref=1), comp="growth",
                 bottom=b, max_overlap=0.4)
            for w, b, p in [(20, math.nan, 20e6), (20, 6.0, 16e6), (20, 10.0, 15e6),
                            (10, math.nan, 30e6)]]
    out = {(o["width"], o["bottom"]): o for o in vertical_test(runs, study)}
    assert set(out) == {(20.0, 6.0), (20.0, 10.0)}  # no deeper run at 10 or at 20 / 3
    assert out[(20.0, 10.0)]["rel_diff"] == pytest.approx(-0.25)
    assert out[(20.0, 6.0)]["deep_max_overlap"] == 0.4


def test_paired_difference_cancels_the_packings_fluctuation(tmp_path):
    """Two runs on one packing (the same grain encounters: the same fluctuating series, one
    3 % higher): the record-by-record difference is -3 % / 1.015 with a sigma far below the
    independent one of the two steady means, and it decides the bracket; without run files
    the independent estimate does."""
    from synthetic_results import write_run
    from rootsweep.analysis.chamber import convergence, paired_rel_diff, run_row
    from rootsweep.analysis.steady_state import SteadyRule
    area = math.pi * 6.8e-3 ** 2 / 4
    f = 20e6 * area
    pa = write_run(tmp_path / "mode~growth_walls~lateral_servo_ratio~6.8_top~1.5_wroot~20"
                   "_rref~none_seed~0.h5", "growth", 6.8, f, sem_force=0.2 * f, seed=3)
    pb = write_run(tmp_path / "mode~growth_walls~fixed_ratio~6.8_top~1.5_wroot~20"
                   "_rref~none_seed~0.h5", "growth", 6.8, 1.03 * f, sem_force=0.2 * 1.03 * f,
                   seed=3)
    a, b = (run_row(p, SteadyRule()) for p in (pa, pb))
    d, sd = paired_rel_diff(a, b)
    assert d == pytest.approx(-0.03 / 1.015, rel=1e-6)
    assert sd < 0.2 * math.hypot(a["steady_sem_pressure"], b["steady_sem_pressure"]) / \
        (0.5 * (a["steady_mean_pressure"] + b["steady_mean_pressure"]))
    study = dict(ratio=6.8, unit="root", tip_depth=1.5, widths=[20], seeds=[0],
                 walls=["lateral_servo", "fixed"], modes=["growth"])
    check = convergence([a, b], study)["growth"]["checks"][0]
    assert check["converged"] and check["paired_rel_diff"] == pytest.approx(d)
    # the same two runs without their files: the independent sigma (~28 %) fails the 10 %
    bare = [dict(r, path="") for r in (a, b)]
    assert not convergence(bare, study)["growth"]["checks"][0]["converged"]


def test_seed_ensemble_plans_more_packings_of_the_series_kind():
    """ensemble {seeds, modes, walls}: one run per series width, seed, mode and wall, with
    the series' R_ref and compaction; a packing already planned (the refinement test's
    unrefined seed 1 at its width) is not planned twice; a width outside the series is an
    error naming the key."""
    from rootsweep import plan
    study = dict(ratio=0.1, unit="d50", tip_depth=5, widths=[10, 20, 40], seeds=[0],
                 refine_from=40, rref=5, compaction="growth",
                 refinement_test=dict(width=20, rref=[5], seeds=[0, 1], compaction="growth"),
                 ensemble=dict(seeds=[1, 2], modes=["growth"], walls=["lateral_servo"]))
    rows = plan.study_runs(study, ["growth", "push"], ["fixed", "lateral_servo"])
    ens = [r for r in rows if r["role"] == "ensemble"]
    assert len({r["path"] for r in rows}) == len(rows)
    # 3 widths x 2 seeds, less seed 1 at 20 D50 (the refinement test's, same kind)
    assert sorted((r["width"], r["seed"]) for r in ens) == \
        [(10, 1), (10, 2), (20, 2), (40, 1), (40, 2)]
    assert {(r["mode"], r["walls"], r["comp"]) for r in ens} == {("growth", "lateral_servo",
                                                                  "growth")}
    assert {r["rref"] for r in ens if r["width"] == 40} == {5.0}
    assert {r["rref"] for r in ens if r["width"] < 40} == {None}
    with pytest.raises(ValueError, match="ensemble.widths"):
        plan.study_runs(dict(study, ensemble=dict(seeds=[1], widths=[30])), ["growth"],
                        ["lateral_servo"])


def test_seed_ensemble_pools_the_packing_spread_and_judges_successive_widths():
    """Two packings a width: 10 D50 at 9 and 11 MPa, 20 D50 at 10.1 and 9.9 (the series'
    seed 0 and the ensemble's seed 1; push and an unrefined 40 D50 run are not of the
    series' kind). Pooled SD sqrt((2 + 0.02) / 2) = 1.005 MPa, sigma of each width's mean
    1.005 / sqrt(2); 10 -> 20: d = 0, sigma_d = 1.005 / 10 = 10 %: apart (the spread, not the
    runs' SEM, decides). With 10.05 and 9.95 at 10 D50 the pooled SD is 0.11 MPa, sigma_d 1.1 %: converged."""
    from rootsweep.analysis.chamber import ensemble_test
    study = dict(ratio=0.1, unit="d50", tip_depth=5, widths=[10, 20, 40], seeds=[0],
                 refine_from=40, rref=5, compaction="walls", modes=["growth", "push"],
                 walls=["lateral_servo"],
                 ensemble=dict(seeds=[1], modes=["growth"], walls=["lateral_servo"],
                               widths=[10, 20]))

    def rows(a, b):
        out = [_row("lateral_servo", 10, a, rref=math.nan),
               _row("lateral_servo", 10, b, rref=math.nan, seed=1),
               _row("lateral_servo", 20, 10.1e6, rref=math.nan),
               _row("lateral_servo", 20, 9.9e6, rref=math.nan, seed=1),
               _row("lateral_servo", 20, 30e6, rref=math.nan, mode="push"),
               _row("lateral_servo", 40, 99e6, rref=math.nan)]
        for r in out:
            r["D_chamber_per_d50"] = r["width"]
        return out
    sizes, checks = ensemble_test(rows(9e6, 11e6), study)
    assert [(s["width"], s["packings"], s["seeds"]) for s in sizes] == \
        [(10.0, 2, "0 1"), (20.0, 2, "0 1")]
    sd = math.sqrt((2e12 + 0.02e12) / 2)
    assert sizes[0]["packing_sd"] == pytest.approx(sd, rel=1e-9)
    assert sizes[0]["sigma"] == pytest.approx(sd / math.sqrt(2), rel=1e-9)
    assert sizes[0]["sigma_from"] == "packing spread"
    assert len(checks) == 1 and checks[0]["rel_diff"] == pytest.approx(0.0, abs=1e-12)
    assert checks[0]["rel_diff_sigma"] == pytest.approx(sd / 10e6, rel=1e-9)
    assert not checks[0]["converged"] and checks[0]["series"] == "growth, lateral_servo"
    sizes, checks = ensemble_test(rows(10.05e6, 9.95e6), study)
    assert checks[0]["converged"]
    assert ensemble_test(rows(9e6, 11e6), dict(study, ensemble=None)) == ([], [])


def test_seed_ensemble_from_run_files_to_the_table_and_the_sweep_file(tmp_path):
    """Synthetic run files of a study with an ensemble (seed 1, side walls) -> chamber_dataset
    carries the per-width ensemble (dims ens, enscheck), its markdown table, and the sweep
    file's copy of the study reads it back."""
    from synthetic_results import write_run
    from rootsweep import plan, store
    from rootsweep.analysis import summary
    from rootsweep.analysis.chamber import chamber_dataset, ensemble_markdown, study_tables
    from rootsweep.plots.chamber import from_sweep
    study = dict(ratio=6.8, unit="root", tip_depth=1.5, widths=[2, 5], seeds=[0],
                 walls=["fixed", "lateral_servo"], modes=["growth"],
                 ensemble=dict(seeds=[1], walls=["lateral_servo"]))
    area = math.pi * 6.8e-3 ** 2 / 4
    force = {("fixed", 2, 0): 9e6, ("fixed", 5, 0): 10.4e6, ("lateral_servo", 2, 0): 9.0e6,
             ("lateral_servo", 2, 1): 9.4e6, ("lateral_servo", 5, 0): 9.8e6,
             ("lateral_servo", 5, 1): 9.6e6}
    paths = []
    for r in plan.study_runs(study, study["modes"], study["walls"]):
        p = tmp_path / r["path"]
        p.parent.mkdir(parents=True, exist_ok=True)
        f = force[(r["walls"], r["width"], r["seed"])] * area
        write_run(p, "growth", 6.8, f, sem_force=0.002 * f, D_chamber=r["width"] * 6.8e-3,
                  run_seed=r["seed"])
        paths.append(p)
    assert len(paths) == 6
    ds = chamber_dataset(paths, study)
    assert ds.sizes["ens"] == 2 and ds.sizes["enscheck"] == 1
    assert list(ds["ens_seeds"].values) == ["0 1", "0 1"]
    p2, p5 = (float(x) for x in ds["ens_pressure"].values)
    assert p2 == pytest.approx(9.2e6, rel=2e-3) and p5 == pytest.approx(9.7e6, rel=2e-3)
    md = ensemble_markdown(ds)
    assert "packing spread" in md and "2 -> 5" in md
    # the analysis log's tables (chamber_analysis.py): the ensemble's among them, empty ones out
    names = [n for n, _ in study_tables(ds)]
    assert names[0] == "width series" and names[-1] == "seed ensemble"
    assert "protocol test" not in names and dict(study_tables(ds))["seed ensemble"] == md
    store.write(ds, tmp_path / "chamber.h5")
    summary.analyse([paths[0]], None, None, tmp_path / "sweep.h5",
                    chamber_study=[tmp_path / "chamber.h5"])
    back = from_sweep(store.read(tmp_path / "sweep.h5"))
    assert back.sizes["ens"] == 2
    assert float(back["ens_pressure"].values[1]) == pytest.approx(p5, rel=1e-12)
    from rootsweep.report import write_report
    md = write_report(tmp_path / "sweep.h5", tmp_path / "figures",
                      tmp_path / "report.md").read_text()
    assert "## The chamber study's seed ensembles" in md and "| growth, lateral_servo | 5 |" in md
