"""The main workflow's planner (rootsweep.plan.SweepPlan): exact names, the table of runs of a
profile and the rules that refuse a lever setting, each against an independent computation."""

import copy
import glob
import math
import os

import pytest
import yaml

from rootsweep.plan import SweepPlan
from rootsweep.workflow import name_values

CONFIG = yaml.safe_load(open("config/config.yaml"))
SMOKE = yaml.safe_load(open("config/smoke.yaml"))


def _profile(**changes):
    cfg = copy.deepcopy(CONFIG)
    for path, value in changes.items():
        node = cfg
        keys = path.split("__")
        for k in keys[:-1]:
            node = node.setdefault(k, {})
        node[keys[-1]] = value
    return cfg


def test_run_names_carry_the_planned_values_exactly():
    p = SweepPlan(_profile(chamber__per_root=2.34, chamber__per_d50=15.912))
    # D_chamber = max(2.34 x 6.8, 15.912) = 15.912 D50: written as planned, not rounded
    assert p.chamber_d50(6.8) == 15.912
    path = p.run_path("growth", 6.8)
    assert "_c15.912_" in path and path.startswith("results/runs/growth_r6.8_")
    assert p.packing_path(6.8, p.chamber_d50(6.8)).endswith("intruder_r6.8_c15.912.h5")
    # 2.34 x 10 = 23.4 (> 15.912): the product, to 12 significant digits
    assert "_c23.4_" in p.run_path("growth", 10.0)
    assert p.run_path("push", 0.1, velocity=0.3, rep="sphere_chain", safety=0.25,
                      mscale=4.0, step="s", lev="pr") == \
        "results/runs/push_r0.1_c15.912_pr_v0.3_sphere_chain_s0.25_m4.h5"


def test_sweep_table_has_an_ensemble_below_seeds_below_only():
    p = SweepPlan(_profile(sweep__ratios=[0.1, 0.5, 1.0, 6.8], sweep__push_ratios=[0.1, 6.8],
                           sweep__seeds=[0, 1, 2], sweep__seeds_below=1.0))
    t = p.sweep_table()
    count = {}
    for e in t:
        count[(e["mode"], e["ratio"])] = count.get((e["mode"], e["ratio"]), 0) + 1
    assert count == {("growth", 0.1): 3, ("growth", 0.5): 3, ("growth", 1.0): 1,
                     ("growth", 6.8): 1, ("push", 0.1): 3, ("push", 6.8): 1}
    assert len({e["path"] for e in t}) == len(t)
    seeded = [e["path"] for e in t if e["seed"] == 2]
    assert all("_sd2_" in s for s in seeded) and len(seeded) == 3
    assert not any("_sd0_" in e["path"] for e in t)


def test_seed_ratios_make_an_ensemble_above_seeds_below_and_the_estimate_counts_it():
    from rootsweep.estimate import estimate
    base = dict(sweep__ratios=[0.1, 2.6, 6.8], sweep__push_ratios=[6.8],
                sweep__seeds=[0, 1, 2], sweep__seeds_below=1.0)
    t = SweepPlan(_profile(**base, sweep__seed_ratios=[6.8])).sweep_table()
    seeds = {(e["mode"], e["ratio"]): sorted(x["seed"] for x in t if
                                            (x["mode"], x["ratio"]) == (e["mode"], e["ratio"]))
             for e in t}
    assert seeds == {("growth", 0.1): [0, 1, 2], ("growth", 2.6): [0],
                     ("growth", 6.8): [0, 1, 2], ("push", 6.8): [0, 1, 2]}
    rows = {r[1]: r for r in estimate(_profile(**base, sweep__seed_ratios=[6.8]))
            if r[0] in ("growth sweep", "push")}
    plain = {r[1]: r for r in estimate(_profile(**base)) if r[0] in ("growth sweep", "push")}
    assert "D_root/D50 = 6.8 (3 seeds)" in rows and "D_root/D50 = 6.8" in plain
    assert rows["D_root/D50 = 6.8 (3 seeds)"][3] == pytest.approx(
        3 * plain["D_root/D50 = 6.8"][3])
    with pytest.raises(ValueError, match="sweep.seed_ratios: 4.5 is not one of sweep.ratios"):
        SweepPlan(_profile(**base, sweep__seed_ratios=[4.5]))


def test_point_seeds_give_one_point_its_own_packings():
    """sweep.point_seeds: six packings at 0.1 (growth and push, or growth only with modes),
    three at the other points below seeds_below, one above; a point_seeds ratio the sweep
    does not run is refused."""
    base = dict(sweep__ratios=[0.1, 0.3, 6.8], sweep__push_ratios=[0.1],
                sweep__seeds=[0, 1, 2], sweep__seeds_below=1.0)
    t = SweepPlan(_profile(**base, sweep__point_seeds=[
        dict(ratio=0.1, seeds=[0, 1, 2, 3, 4, 5])])).sweep_table()
    seeds = {}
    for e in t:
        seeds.setdefault((e["mode"], e["ratio"]), []).append(e["seed"])
    assert {k: sorted(v) for k, v in seeds.items()} == {
        ("growth", 0.1): [0, 1, 2, 3, 4, 5], ("push", 0.1): [0, 1, 2, 3, 4, 5],
        ("growth", 0.3): [0, 1, 2], ("growth", 6.8): [0]}
    assert len({e["path"] for e in t}) == len(t)
    # growth only: push keeps the ensemble of sweep.seeds; the estimate counts six packings
    from rootsweep.estimate import estimate
    cfg = _profile(**base, sweep__point_seeds=[
        dict(ratio=0.1, seeds=[0, 1, 2, 3, 4, 5], modes=["growth"])])
    t = SweepPlan(cfg).sweep_table()
    assert sorted(e["seed"] for e in t if (e["mode"], e["ratio"]) == ("push", 0.1)) == [0, 1, 2]
    assert sorted(e["seed"] for e in t if (e["mode"], e["ratio"]) == ("growth", 0.1)) == \
        list(range(6))
    rows = {(r[0], r[1]): r for r in estimate(cfg)}
    assert ("growth sweep", "D_root/D50 = 0.1 (6 seeds)") in rows
    assert ("push", "D_root/D50 = 0.1 (3 seeds)") in rows
    # the packings a point needs: the union over its modes (push only where it runs)
    split = _profile(**base, sweep__point_seeds=[dict(ratio=0.1, seeds=[3, 4, 5, 6, 7, 8],
                                                       modes=["growth"])])
    assert SweepPlan(split).seeds_at(0.1) == list(range(9))
    assert SweepPlan(split).seeds_at(0.3) == [0, 1, 2]
    assert SweepPlan(_profile(**dict(base, sweep__push_ratios=[]), sweep__point_seeds=[
        dict(ratio=0.1, seeds=[3, 4], modes=["growth"])])).seeds_at(0.1) == [3, 4]
    with pytest.raises(ValueError, match=r"ratio 0.1 \(growth\) is listed twice"):
        SweepPlan(_profile(**base, sweep__point_seeds=[dict(ratio=0.1, seeds=[0, 1]),
                                                       dict(ratio=0.1, seeds=[2],
                                                            modes=["growth"])]))
    with pytest.raises(ValueError, match="sweep.point_seeds: 0.2 is not one of sweep.ratios"):
        SweepPlan(_profile(**base, sweep__point_seeds=[dict(ratio=0.2, seeds=[0, 1])]))


def test_density_scale_keeps_the_inertial_number_below_the_target():
    """With sweep.inertial_target: the largest power of 2 <= max_density_scale whose inertial
    number I = (v / D_root) D50 sqrt(s rho / p) stays at or below the target (computed here
    from the definition, not by the package)."""
    p = SweepPlan(_profile(sweep__inertial_target=0.05, sweep__max_density_scale=16.0))
    rho = p.checked["sample"]["density"]
    pres = p.checked["sample"]["pressure"]
    for ratio in (0.1, 1.0, 6.8, 15.0):
        s = p.density_scale_at(ratio)
        i = lambda sc: (1.0 / (ratio * 1e-3)) * 1e-3 * math.sqrt(sc * rho / pres)  # noqa: E731
        assert s in (1.0, 2.0, 4.0, 8.0, 16.0)
        assert i(s) <= 0.05 * (1 + 1e-12) or s == 1.0
        if s < 16.0:
            assert i(2 * s) > 0.05
        assert p.inertial(ratio, 1.0, s) == pytest.approx(i(s), rel=1e-12)
    # without a target: the penetration section's scale
    assert SweepPlan(_profile(penetration__density_scale=4.0)).density_scale_at(6.8) == 4.0


def test_lever_refusals_name_their_cause():
    p = SweepPlan(_profile(penetration__walls="lateral_servo"))
    # mass scaling past penetration.inertial_bound (0.1): I = 0.024 x sqrt(s) at 6.8, 1 m/s
    why = p.lever_refusal(6.8, "density_scale", 64.0, 12.0, 1.0)
    assert why is not None and "inertial number" in why and "> 0.1" in why
    assert p.lever_refusal(6.8, "density_scale", 4.0, 12.0, 1.0) is None
    assert "chain_min_ratio" in p.lever_refusal(0.1, "representation", "sphere_chain", 10, 1)
    assert p.lever_refusal(6.8, "representation", "sphere_chain", 12.0, 1.0) is None
    assert "frozen grains" in p.lever_refusal(6.8, "active_zone", 1.0, 12.0, 1.0)
    # R_ref = max(1 D_root, 3 D50, D_root / 2 + 2 D50) = 6.8 D50 at 6.8: reaches the walls
    # of a 12 D50 chamber (radius 6), not of a 24 D50 one
    assert "reaches the walls" in p.lever_refusal(6.8, "refinement", 1.0, 12.0, 1.0)
    assert p.lever_refusal(6.8, "refinement", 2.0, 24.0, 1.0) is None
    fixed = SweepPlan(_profile(penetration__walls="fixed"))
    assert fixed.lever_refusal(6.8, "active_zone", 1.0, 12.0, 1.0) is None


def test_speed_vs_error_settings_of_the_smoke_profile():
    """Every setting once, each refused one out of the runs with its reason, a lever at a
    chamber scale != 1 paired with the plain run of that chamber."""
    p = SweepPlan(copy.deepcopy(SMOKE))
    entries, refused = p.sve_settings()
    paths = [e["path"] for e in entries]
    assert len(paths) == len(set((e["ratio"], e["lever"], str(e["value"]), e["path"])
                                 for e in entries))
    for r in refused:
        assert r["why"]
        assert not any(e["lever"] == r["lever"] and e["value"] == r["value"]
                       and e["ratio"] == r["ratio"] for e in entries)
    paired = [e for e in entries if "baseline" in e]
    assert paired, "the smoke profile runs no lever at a chamber scale != 1"
    for e in paired:
        assert e["baseline"] in paths
        kv_l, kv_b = e["path"].split("_v")[0], e["baseline"].split("_v")[0]
        assert kv_l.rsplit("_", 1)[0] == kv_b  # same chamber, lever token added
    with pytest.raises(ValueError, match="unknown lever"):
        SweepPlan(_profile(speed_vs_error__levers={"shake": [1]})).sve_settings()


def test_bench_and_packing_names_follow_the_runs():
    p = SweepPlan(copy.deepcopy(SMOKE))
    names = p.all_benchmarks()
    assert len(names) == len(set(names))
    for r in p.sweep_runs():
        stem = r.rsplit("/", 1)[1][:-3]
        assert f"results/benchmarks/{stem}.tsv" in names
    assert p.periodic_triaxial_path(8000, 0.41, 2) == \
        "results/triaxial/periodic_n8000_p0.41_s2.h5"
    # the chamber study's names read back with the same reader
    assert name_values("results/chamber/runs/mode~growth_walls~fixed_ratio~6.8_top~1.5"
                       "_wroot~5_rref~none_seed~0.h5")["wroot"] == "5"


def test_tip_depth_makes_the_chamber_studys_slab():
    """chamber.tip_depth: the tip max(per_root D_root, per_d50 D50) under the top,
    1.25 x (travel + margin) above the bottom, as the chamber study's slabs."""
    from rootsweep.plan import study_sample, tip_depth_for
    mt = CONFIG["penetration"]["max_travel"]
    p = SweepPlan(_profile(chamber__tip_depth={"per_root": 1.5, "per_d50": 5.0}))
    for ratio, depth in ((6.8, 1.5 * 6.8e-3), (0.1, 5e-3), (1.0, 5e-3), (15.0, 22.5e-3)):
        assert tip_depth_for(p.config, ratio) == pytest.approx(depth, rel=1e-12)
        h, tip = p.chamber_geometry(ratio, p.chamber_d50(ratio))
        assert h - tip == pytest.approx(depth, rel=1e-12)
    # the same packing as the chamber study's slab of that width (unit root, tip 1.5)
    cd = p.chamber_d50(6.8)
    smp = study_sample(CONFIG["sample"], mt, None, 6.8, "root", 1.5, cd / 6.8, None, 0)
    assert p.intruder_sample(6.8, cd)["H_chamber"] == pytest.approx(smp["H_chamber"], rel=1e-12)
    assert tip_depth_for(CONFIG, 6.8) is None  # the default profile: the cube rule
    h, tip = SweepPlan(_profile()).chamber_geometry(6.8, 12.24)
    assert h - tip == pytest.approx(0.5 * 12.24e-3, rel=1e-12)


def test_stored_runs_are_inputs_not_jobs(tmp_path):
    """sweep.stored_runs: a run whose file name lies in the folder is read from there (the
    converged profile's committed pieces); the others stay results/runs/ jobs; a point is
    every seed and mode at its ratio, and a ratio outside the sweep is refused."""
    stored = tmp_path / "converged" / "runs"
    stored.mkdir(parents=True)
    bench = tmp_path / "converged" / "benchmarks"
    bench.mkdir()
    p = SweepPlan(_profile(sweep__stored_runs=str(stored)))
    before = p.sweep_runs()
    assert all(r.startswith("results/runs/") for r in before)
    name = os.path.basename(p.seed_run_path("growth", 6.8, 0))
    (stored / name).write_bytes(b"")
    (bench / name.replace(".h5", ".tsv")).write_text("s\n1\n")
    p = SweepPlan(_profile(sweep__stored_runs=str(stored)))
    after = p.sweep_runs()
    assert after == [str(stored / name) if os.path.basename(r) == name else r for r in before]
    assert sum(r.startswith(str(stored)) for r in after) == 1
    assert str(stored / name) in p.sensitivity_velocity_runs()
    names = p.all_benchmarks()
    assert str(bench / name.replace(".h5", ".tsv")) in names
    assert f"results/benchmarks/{name.replace('.h5', '.tsv')}" not in names
    # its packing's benchmark was not stored: left out, not asked of a rule (the other runs
    # at 6.8 still name the packing's results/benchmarks/ file)
    assert not any(n.startswith(str(bench / "compact_intruder")) for n in names)
    groups = p.point_pieces(0.1)
    assert groups[0] == [("results/points/r0.1.md", str(stored.parent / "points" / "r0.1.md"))]
    assert [g[0][1] for g in groups[1:]] == [str(stored / os.path.basename(r))
                                             for r in p.point_runs(0.1)]
    assert all(len(g) == 5 and g[0][0].startswith("results/runs/") for g in groups[1:])
    point = p.point_runs(0.1)
    assert len(point) == 2 * len(p.config["sweep"]["seeds"]) and all("_r0.1_" in r for r in point)
    with pytest.raises(ValueError, match="not a ratio of sweep.ratios"):
        p.point_runs(0.7)


def test_stored_runs_folders_are_searched_in_order(tmp_path):
    """sweep.stored_runs as a list (config/converged.yaml: the long7 pieces before the 5
    D_root ones): a run stored in both is read from the first folder, with that folder's
    benchmarks (<folder>/../benchmarks); one stored only in the second is read from there;
    new pieces go to the first folder, or to the listed one asked for."""
    first, second = tmp_path / "long7" / "runs", tmp_path / "converged" / "runs"
    for f in (first, second):
        f.mkdir(parents=True)
        (f.parent / "benchmarks").mkdir()
    p = SweepPlan(_profile())
    both = os.path.basename(p.seed_run_path("growth", 6.8, 0))
    only2 = os.path.basename(p.seed_run_path("growth", 0.1, 0))
    for f, name in ((first, both), (second, both), (second, only2)):
        (f / name).write_bytes(b"")
        (f.parent / "benchmarks" / name.replace(".h5", ".tsv")).write_text("s\n1\n")
    p = SweepPlan(_profile(sweep__stored_runs=[str(first), str(second)]))
    runs = p.sweep_runs()
    assert str(first / both) in runs and str(second / both) not in runs
    assert str(second / only2) in runs
    assert p.is_stored(str(first / both)) and p.is_stored(str(second / only2))
    assert not p.is_stored(f"results/runs/{both}")
    names = p.all_benchmarks()
    assert str(first.parent / "benchmarks" / both.replace(".h5", ".tsv")) in names
    assert str(second.parent / "benchmarks" / both.replace(".h5", ".tsv")) not in names
    assert str(second.parent / "benchmarks" / only2.replace(".h5", ".tsv")) in names
    groups = p.point_pieces(6.8)
    assert groups[0][0][1] == str(first.parent / "points" / "r6.8.md")
    assert all(g[0][1].startswith(str(first)) for g in groups[1:])
    # or into another of the folders (store_point --into), its parent's points/ and logs/
    groups = p.point_pieces(0.1, into=str(second) + "/")
    assert groups[0][0][1] == str(second.parent / "points" / "r0.1.md")
    assert all(g[0][1].startswith(str(second)) for g in groups[1:])
    assert all(dst.startswith(str(second.parent)) for g in groups for _, dst in g)
    with pytest.raises(ValueError, match="not one of sweep.stored_runs"):
        p.point_pieces(0.1, into=str(tmp_path / "elsewhere"))
    # a run stored in front of a same-named one in a later folder is said to hide it
    assert p.shadowed(str(first / both)) == [str(second / both)]
    assert p.shadowed(str(first / only2)) == [str(second / only2)]
    assert p.shadowed(str(first / "growth_r2_c136_v1_analytic_sp0.8_m1.h5")) == []


def test_stored_steady_names_only_stored_folders():
    """analysis.stored_steady: the converged profile's folders pass; a folder that is neither
    the stored bracket nor a stored width series is refused, named, before any analysis."""
    import yaml
    from snakemake.utils import update_config
    cfg = copy.deepcopy(CONFIG)
    update_config(cfg, yaml.safe_load(open("config/converged.yaml")))
    got = SweepPlan(cfg).stored_steady()
    assert got["docs/reproduction/widths/rounds"] == {"min_start_root": 0.0}
    bad = copy.deepcopy(cfg)
    bad["analysis"]["stored_steady"]["docs/reproduction/widths/typo"] = {"min_start_root": 0.0}
    with pytest.raises(ValueError, match="widths/typo"):
        SweepPlan(bad).stored_steady()
    # an override that makes no rule is named with its folder, at DAG time
    bad = copy.deepcopy(cfg)
    bad["analysis"]["stored_steady"]["docs/reproduction/widths/rounds"] = {"min_start_rot": 0.0}
    with pytest.raises(ValueError, match=r"stored_steady\['docs/reproduction/widths/rounds'\].*"
                                         r"min_start_rot"):
        SweepPlan(bad).stored_steady()


@pytest.mark.parametrize("profile", sorted(glob.glob("config/*.yaml")))
def test_every_profile_validates_against_the_workflow_schema(profile):
    """Each profile, merged onto config/config.yaml as `--configfile` does, passes the
    Snakefile's schema (the default's two stored chamber studies once did not)."""
    from snakemake.utils import update_config, validate
    cfg = copy.deepcopy(CONFIG)
    update_config(cfg, yaml.safe_load(open(profile)))
    validate(cfg, "workflow/schemas/config.schema.yaml")
    SweepPlan(cfg).sweep_runs()


def test_quarter_chamber_runs_and_their_packings(tmp_path):
    """chamber.quarter: from from_ratio on every sweep run is a quarter chamber's (lev q, its
    packing intruder_r<ratio>_c<cd50>_q.h5 with sample.sector = quarter), the ratios below
    stay full; test_ratios add a quarter growth run per packing seed to their point beside
    the full runs; a quarter's packing of seed k is lev qsd<k> (intruder_..._q_seed<k>.h5)."""
    from rootsweep.plan import sector_for
    from rootsweep.plan.sweep import packing_stem
    q = {"from_ratio": 10.0, "test_ratios": [6.8]}
    p = SweepPlan(_profile(chamber__quarter=q, chamber__per_root=20, chamber__per_d50=136,
                           sweep__ratios=[0.1, 6.8, 15.0], sweep__push_ratios=[0.1, 6.8],
                           sweep__stored_runs=str(tmp_path / "runs")))
    assert [sector_for(p.config, r) for r in (0.1, 6.8, 10.0, 15.0)] == \
        ["full", "full", "quarter", "quarter"]
    run15 = p.seed_run_path("growth", 15.0, 0)
    assert "_r15_c300_q_v" in run15
    stem = os.path.basename(run15)[:-3]
    assert packing_stem(stem) == "r15_c300_q"
    assert "_q_" not in p.seed_run_path("growth", 6.8, 0)
    run15_1 = p.seed_run_path("growth", 15.0, 1)  # a quarter's other packings: lev qsd<k>
    assert "_r15_c300_qsd1_v" in run15_1
    assert packing_stem(os.path.basename(run15_1)[:-3]) == "r15_c300_q_seed1"
    point = p.point_runs(6.8)
    assert len(point) == 3 and sum("_q_" in r for r in point) == 1
    assert [r for r in point if "_q_" in r] == p.sector_test_runs(6.8)
    assert all("_q_" not in r for r in p.sweep_runs() if "_r6.8_" in r)  # not in the sweep
    pieces = p.point_pieces(6.8)
    assert any(g[0][0] == p.sector_test_runs(6.8)[0] for g in pieces[1:])
    assert any(n.endswith("compact_intruder_r6.8_c136_q.tsv") for g in pieces for _, n in g)
    # a point with a seed ensemble runs one quarter per packing seed
    p3 = SweepPlan(_profile(chamber__quarter=q, chamber__per_root=20, chamber__per_d50=136,
                            sweep__ratios=[0.1, 6.8], sweep__push_ratios=[0.1, 6.8],
                            sweep__seeds=[0, 1, 2], sweep__seed_ratios=[6.8]))
    names = [os.path.basename(r) for r in p3.sector_test_runs(6.8)]
    assert [n.split("_v")[0] for n in names] == \
        ["growth_r6.8_c136_q", "growth_r6.8_c136_qsd1", "growth_r6.8_c136_qsd2"]
    smp = p.intruder_sample(15.0, 300, sector="quarter")
    assert smp["sector"] == "quarter" and "sector" not in p.intruder_sample(15.0, 300)


def test_store_point_refuses_to_replace_a_differing_stored_piece(tmp_path):
    """A run on a recompaction of its packing brings another compaction log: storing it must
    not rewrite the stored log of the runs already on that packing (it once did, silently).
    Nothing is copied when one piece conflicts; identical pieces are no conflict; the point's
    table is derived and rewritten; --replace overwrites on purpose."""
    from rootsweep.plan.stored import StoreConflict, copy_pieces, plan_copies

    prod, stored = tmp_path / "results", tmp_path / "docs"
    for d in (prod, stored):
        d.mkdir()

    def piece(folder, name, text):
        (folder / name).write_text(text)
        return str(folder / name)

    table = [(piece(prod, "r6.8.md", "new table"), piece(stored, "r6.8.md", "old table"))]
    run = [(piece(prod, "push.h5", "push run"), str(stored / "push.h5")),
           (piece(prod, "push.log", "push log"), str(stored / "push.log")),
           (piece(prod, "compact.log", "recompaction, porosity 0.4077"),
            piece(stored, "compact.log", "compaction, porosity 0.4075"))]
    same = [(piece(prod, "growth.h5", "growth run"), piece(stored, "growth.h5", "growth run"))]
    with pytest.raises(StoreConflict, match="compact.log differs"):
        plan_copies([table, same, run])
    assert not (stored / "push.h5").exists()
    assert (stored / "compact.log").read_text() == "compaction, porosity 0.4075"
    assert (stored / "r6.8.md").read_text() == "old table"

    # the new compaction's log stored under its own name: no conflict, the rest copied
    (prod / "compact.log").write_text("compaction, porosity 0.4075")
    copies, notes = plan_copies([table, same, run])
    assert sorted(os.path.basename(b) for _, b in copies) == ["push.h5", "push.log", "r6.8.md"]
    copy_pieces(copies)
    assert (stored / "push.h5").read_text() == "push run"
    assert (stored / "r6.8.md").read_text() == "new table"

    # replace on purpose
    (prod / "compact.log").write_text("recompaction, porosity 0.4077")
    copies, _ = plan_copies([table, run], replace=True)
    copy_pieces(copies)
    assert (stored / "compact.log").read_text() == "recompaction, porosity 0.4077"

    # a run not produced is skipped with a note; part of a run missing is an error
    (prod / "push.h5").unlink()
    _, notes = plan_copies([table, run])
    assert any("already stored" in n for n in notes)
    (prod / "push.h5").write_text("push run")
    (prod / "push.log").unlink()
    with pytest.raises(FileNotFoundError, match="push.log"):
        plan_copies([table, run])
