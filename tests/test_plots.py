"""Figures, report and the thin Snakemake scripts, on synthetic stored files (no simulation).

Every figure function must write a non-empty PNG and PDF, also when optional data (push
runs, sensitivity runs, a packing) are missing."""

import math
import runpy
from pathlib import Path

import pytest

from rootsweep import plots
from rootsweep.plots._common import LAST, layout_problems
from rootsweep.analysis import summary
from rootsweep.report import headline_rows, run_rate, write_report
from synthetic_results import write_run, write_study

ROOT = Path(__file__).resolve().parents[1]


def _is_png_and_pdf(png, pdf):
    png, pdf = Path(png), Path(pdf)
    assert png.suffix == ".png" and pdf.suffix == ".pdf" and pdf.stem == png.stem
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 5000
    assert pdf.read_bytes()[:5] == b"%PDF-" and pdf.stat().st_size > 1000
    # readable at a glance: no legend over data points, no text written over another
    assert layout_problems(LAST["figure"]) == [], png.name
    return True


@pytest.fixture(scope="module")
def full(tmp_path_factory):
    root = tmp_path_factory.mktemp("full")
    paths = write_study(root)
    sweep = summary.analyse(paths["runs"], paths["packing"], paths["triaxial"],
                            root / "analysis" / "sweep.h5",
                            sensitivity_chamber=paths["sensitivity_chamber"],
                            sensitivity_velocity=paths["sensitivity_velocity"])
    assert sweep is not None
    return root, paths, root / "analysis" / "sweep.h5"


@pytest.fixture(scope="module")
def sparse(tmp_path_factory):
    """Growth runs only, two ratios, no push, no sensitivity, no packing or triaxial."""
    root = tmp_path_factory.mktemp("sparse")
    runs = [write_run(root / "g1.h5", "growth", 0.1, 0.13),
            write_run(root / "g2.h5", "growth", 6.8, 9.0)]
    summary.analyse(runs, None, None, root / "sweep.h5")
    return root, runs, root / "sweep.h5"


@pytest.mark.parametrize("case", ["full", "sparse"])
def test_every_figure_writes_png_and_pdf(case, full, sparse, tmp_path):
    root, x, sweep = {"full": full, "sparse": sparse}[case]
    runs = x["runs"] if case == "full" else x
    out = tmp_path / "figures"
    assert _is_png_and_pdf(*plots.fig5_sensitivity(sweep, out / "fig5_sensitivity.png"))
    assert _is_png_and_pdf(*plots.fig6_force_pressure(sweep, out / "fig6_force_pressure.png"))
    assert _is_png_and_pdf(*plots.fig8_growth_vs_push(runs, out / "fig8_growth_vs_push.png"))
    assert _is_png_and_pdf(*plots.fig_speed(sweep, out / "fig_speed.png"))
    if case == "full":
        assert _is_png_and_pdf(*plots.fig7_contact_forces(x["packing"],
                                                          out / "fig7_contact_pdf.png", sweep))
        assert _is_png_and_pdf(*plots.fig7_contact_forces(x["packing"], out / "f7b.png"))


def test_fig8_without_any_run_at_the_ratios(sparse, tmp_path):
    _, runs, _ = sparse
    assert _is_png_and_pdf(*plots.fig8_growth_vs_push(runs, tmp_path / "f8.png",
                                                      ratios=(0.5, 3.0)))
    assert _is_png_and_pdf(*plots.fig8_growth_vs_push([], tmp_path / "f8e.png"))


def test_make_all_uses_the_standard_names(full, tmp_path):
    _, paths, sweep = full
    made = plots.make_all(sweep, paths["runs"], paths["packing"], tmp_path)
    assert set(made) == set(plots.FIGURE_NAMES)
    for key, (png, pdf) in made.items():
        assert png.name == plots.FIGURE_NAMES[key] and _is_png_and_pdf(png, pdf)


def _bench_tsv(path, seconds):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\t"
                    "mean_load\tcpu_time\n"
                    f"{seconds}\t0:00:{int(seconds):02d}\t512.3\t900.1\t500.0\t505.0\t1.0\t"
                    f"2.0\t195.0\t{2 * seconds}\n")
    return path


def test_report_tables_and_figures(full, tmp_path):
    root, paths, sweep = full
    figs = tmp_path / "results" / "figures"
    plots.make_all(sweep, paths["runs"], paths["packing"], figs)
    bench = [_bench_tsv(tmp_path / "results" / "benchmarks" / "growth" / "r6.8.tsv", 12.5),
             _bench_tsv(tmp_path / "results" / "benchmarks" / "compact.tsv", 40.0)]
    md = write_report(sweep, figs, tmp_path / "results" / "report.md", bench_records=bench)
    text = md.read_text()
    assert "| quantity | paper | ours | agreement |" in text
    for k in ("fig5_sensitivity.png", "fig6_force_pressure.png", "fig7_contact_pdf.png",
              "fig8_growth_vs_push.png", "fig_speed.png"):
        assert f"](figures/{k})" in text
    assert "0.15 ± 0.25" in text and "17.75 MPa" in text and "70.4 %" in text
    assert "38.1°" in text and "speed_vs_error.png" in text  # listed as not produced
    assert "| r6.8 | 12.5 | 0:00:12 | 512.3 |" in text
    assert "| compact | 40 |" in text
    # the benchmark of runs/growth/r6.8.h5 is joined with its particle-steps/s
    line = next(s for s in text.splitlines() if s.startswith("| r6.8 |"))
    assert "n/a" not in line.split("|")[7]


def test_headline_agreement_is_stated_honestly():
    a = {"slope_small": 0.2, "slope_small_ci95": 0.1, "slope_large": 1.5,
         "slope_large_ci95": 0.2, "pile_pressure_40deg": 17.3e6, "friction_angle_deg": 30.0,
         "reduction_percent_0.1": 50.0, "reduction_percent_0.1_sem": 5.0,
         "tip_to_particle_force_0.03": 0.8, "tip_to_particle_force_0.03_within_range": 1,
         "tip_to_particle_force_6.8": 0.9, "tip_to_particle_force_6.8_within_range": 1}
    assert [r[3] for r in headline_rows(a)][0] == "paper value within our 95 % CI"
    large = next(r for r in headline_rows(a) if r[0].startswith("slope k, ratio >"))
    assert large[3].startswith("differs by -0.5") and "outside" in large[3]
    pile = next(r for r in headline_rows(a) if r[0].startswith("pile theory q"))
    assert pile[3] == "differs by -2.5 %"
    red = next(r for r in headline_rows(a) if "= 0.1 " in r[0])
    assert red[3] == "differs by -20.4 points (4.1 standard errors)"
    f68 = next(r for r in headline_rows(a) if r[0].startswith("<F_tip>") and "6.8" in r[0])
    assert f68[3] == "differs"
    phi = next(r for r in headline_rows(a) if r[0].startswith("friction"))
    assert phi[3] == "differs by -21.3 %"
    empty = headline_rows({})
    assert all(len(r) == 4 for r in empty) and "not computed" in empty[0][3]
    # no rigid-wall triaxial test beside the pile-theory input: no row for it; no angle at
    # all: "n/a", not "n/a°"
    assert sum(r[0].startswith("friction angle") for r in headline_rows(a)) == 1
    phi0 = next(r for r in empty if r[0].startswith("friction angle"))
    assert phi0[2] == "n/a" and "beside it" not in " ".join(r[0] for r in empty)
    both = headline_rows(dict(a, walls_friction_angle_deg=33.0, walls_friction_angle_boundary="walls"))
    assert [r[2] for r in both if r[0].startswith("friction angle")] == ["30°", "33°"]


def test_benchmark_joined_with_its_run():
    rates = {"results/runs/growth_r6.8_c136_v1_analytic.h5": [2e6, 10.0, 9000],
             "results/runs/push_r6.8_c136_v1_analytic.h5": [1e6, 20.0, 9000],
             "x/growth/r2.h5": [5.0, 1.0, 1], "x/push/r2.h5": [6.0, 1.0, 1]}
    assert run_rate("results/benchmarks/push_r6.8_c136_v1_analytic.tsv", rates) == 1e6
    assert run_rate("b/push/r2.tsv", rates) == 6.0
    # a compaction has no run file, and a benchmark of no known run no rate: NaN, not a
    # neighbour's rate
    assert math.isnan(run_rate("results/benchmarks/compact_intruder_r6.8_c136.tsv", rates))
    assert math.isnan(run_rate("b/other/r2.tsv", rates))


def test_report_lists_ratios_the_paper_does_not_quote():
    a = {"reduction_percent_2": 30.0, "reduction_percent_2_sem": 3.0,
         "reduction_pairs_2": 1, "reduction_start_D_root_2": 0.2, "reduction_end_D_root_2": 1.5,
         "tip_to_particle_force_1": 4.0, "tip_to_particle_force_1_within_range": 1}
    extra = [r for r in headline_rows(a) if r[3] == "no paper value at this ratio"]
    assert [r[0] for r in extra] == ["pressure reduction growth vs push, D_root/D50 = 2",
                                     "<F_tip>/<F_particles>, D_root/D50 = 1"]
    assert extra[0][2] == "30 ± 3 % (1 packing, equal depths 0.2-1.5 D_root)"
    assert "within" in extra[1][2]


class _Named(list):
    def __init__(self, *items, **named):
        super().__init__(list(items) + list(named.values()))
        for k, v in named.items():
            setattr(self, k, v)


class _Snakemake:
    def __init__(self, input, output, log, params=None):
        self.input, self.output, self.log = input, output, log
        self.params = params or _Named()


def test_workflow_scripts_end_to_end(tmp_path):
    paths = write_study(tmp_path, sensitivity=False)
    sweep = tmp_path / "analysis" / "sweep.h5"
    sm = _Snakemake(_Named(runs=paths["runs"], packing=str(paths["packing"]),
                           triaxial=str(paths["triaxial"])),
                    _Named(sweep=str(sweep)), _Named(str(tmp_path / "logs" / "analyse.log")),
                    _Named(boundary=1.0))
    (tmp_path / "logs").mkdir()
    runpy.run_path(str(ROOT / "workflow" / "scripts" / "analyse.py"),
                   init_globals={"snakemake": sm})
    assert sweep.exists() and "slope small" in (tmp_path / "logs" / "analyse.log").read_text()

    figs = tmp_path / "figures"
    named = {k: str(figs / n) for k, n in plots.FIGURE_NAMES.items()}
    sm = _Snakemake(_Named(sweep=str(sweep), runs=paths["runs"], packing=str(paths["packing"])),
                    _Named(**named), _Named(str(tmp_path / "logs" / "figures.log")))
    runpy.run_path(str(ROOT / "workflow" / "scripts" / "figures.py"),
                   init_globals={"snakemake": sm})
    for n in plots.FIGURE_NAMES.values():
        assert _is_png_and_pdf(figs / n, (figs / n).with_suffix(".pdf"))

    sm = _Snakemake(_Named(sweep=str(sweep), figures=list(named.values())),
                    _Named(report=str(tmp_path / "report.md")),
                    _Named(str(tmp_path / "logs" / "report.log")))
    runpy.run_path(str(ROOT / "workflow" / "scripts" / "report.py"),
                   init_globals={"snakemake": sm})
    assert "](figures/fig6_force_pressure.png)" in (tmp_path / "report.md").read_text()
    assert "No Snakemake benchmark files given." in (tmp_path / "report.md").read_text()


def test_workflow_script_failure_is_logged(tmp_path):
    sm = _Snakemake(_Named(runs=[str(tmp_path / "missing.h5")]),
                    _Named(sweep=str(tmp_path / "s.h5")), _Named(str(tmp_path / "a.log")))
    with pytest.raises(Exception):
        runpy.run_path(str(ROOT / "workflow" / "scripts" / "analyse.py"),
                       init_globals={"snakemake": sm})
    assert "failed" in (tmp_path / "a.log").read_text()
    assert not (tmp_path / "s.h5").exists()


def test_pile_line_beyond_the_table_is_said_not_extrapolated():
    """A peak angle above Meyerhof's table (45 deg): no q, the row says beyond the table
    and gives the table's top as the bound; the rows name the triaxial test's boundary."""
    a = {"friction_angle_deg": 46.1, "pile_pressure_measured_phi": math.nan,
         "pile_table_max_deg": 45.0, "pile_pressure_table_max": 46.5e6,
         "friction_angle_boundary": "periodic", "friction_angle_grains": 8000,
         "friction_angle_porosity": 0.404, "critical_state_angle_deg": 38.5,
         "pile_pressure_critical_state_phi": 12.6e6, "largest_ratio_mean_pressure": 1.6e6}
    row = next(r for r in headline_rows(a) if r[0].startswith("growth pressure at the largest"))
    assert "beyond Meyerhof's table (20-45°): above 46.5 MPa" in row[2]
    assert "critical-state 38.5°: 12.6 MPa" in row[2]
    assert "periodic, 8,000 grains, porosity 0.404" in row[0]
    assert row[3].startswith("not comparable")


def test_layout_check_sees_a_covered_point_and_overlapping_labels():
    """layout_problems (asserted for every figure above) finds a legend drawn over data
    points and two labels written over each other, and passes the same figure mended."""
    from rootsweep.plots._common import new_figure
    fig, (ax,) = new_figure()
    ax.plot([0, 1, 2], [0, 1, 2], "o-", label="data")
    ax.plot([0.05], [1.95], "s", label="a point in the corner")
    ax.legend(loc="upper left")
    ax.text(1.0, 0.5, "x2 chamber")
    ax.text(1.02, 0.5, "2.0")
    ax.text(2.0, 2.0, "on a point", ha="center", va="center")
    found = layout_problems(fig)
    assert any("legend covers" in f for f in found)
    assert any("text 'on a point' covers 1 point(s) of 'data'" in f for f in found)
    assert any("'x2 chamber' is written over '2.0'" in f for f in found)
    fig2, (ax2,) = new_figure()
    ax2.plot([0, 1, 2], [0, 1, 2], "o-", label="data")
    ax2.text(1.0, 0.3, "x2 chamber")
    ax2.text(1.0, 1.7, "2.0")
    fig2.legend(loc="outside lower center")
    assert layout_problems(fig2) == []


def test_fig6_and_the_report_name_an_entry_run_in_a_quarter_chamber(tmp_path):
    """The sweep records each entry's simulated part of the chamber (sample.sector); Fig. 6
    rings the entries that rest on quarter-chamber runs (a lever, not the full chamber) and
    the report names them: the quarter run at 15 is ringed on both panels and labelled in
    the headline and sweep tables, the full-chamber entries are not."""
    runs = [write_run(tmp_path / "g1.h5", "growth", 0.1, 0.13),
            write_run(tmp_path / "g2.h5", "growth", 6.8, 9.0),
            write_run(tmp_path / "g3.h5", "growth", 15.0, 40.0, sector="quarter")]
    summary.analyse(runs, None, None, tmp_path / "sweep.h5")
    import xarray as xr
    with xr.open_dataset(tmp_path / "sweep.h5", engine="h5netcdf") as ds:
        assert ds["sector_fraction"].sel(mode="growth").values.tolist() == [1.0, 1.0, 0.25]
        assert ds["run_sector_fraction"].values.tolist() == [1.0, 1.0, 0.25]
    assert _is_png_and_pdf(*plots.fig6_force_pressure(tmp_path / "sweep.h5",
                                                      tmp_path / "fig6_force_pressure.png"))
    for ax in LAST["figure"].axes[:2]:
        ringed = [ln for ln in ax.get_lines() if "quarter chamber" in str(ln.get_label())]
        assert len(ringed) == 1 and ringed[0].get_xdata().tolist() == [15.0]
    # the report names it too: the headline row and the sweep table's entry
    md = Path(write_report(tmp_path / "sweep.h5", tmp_path, tmp_path / "report.md")).read_text()
    assert "growth pressure at the largest ratio (15, quarter chamber)" in md
    assert "| 15 | growth (quarter) |" in md and "| 6.8 | growth |" in md


def test_fig8_refuses_two_runs_of_one_mode_on_one_packing(tmp_path):
    """The saving against depth pairs growth and push by packing seed: a second push run on
    the same packing (another chamber's, say) would make the pair depend on file order."""
    runs = [write_run(tmp_path / "g.h5", "growth", 6.8, 9.0),
            write_run(tmp_path / "p1.h5", "push", 6.8, 10.0),
            write_run(tmp_path / "p2.h5", "push", 6.8, 11.0, D_chamber=0.2)]
    with pytest.raises(ValueError, match="two push runs at D_root/D50 = 6.8 on packing seed 0"):
        plots.fig8_growth_vs_push(runs, tmp_path / "f8.png")
    # one per packing seed: drawn
    runs[2] = write_run(tmp_path / "p2.h5", "push", 6.8, 11.0, run_seed=1)
    assert _is_png_and_pdf(*plots.fig8_growth_vs_push(runs, tmp_path / "f8b.png"))
