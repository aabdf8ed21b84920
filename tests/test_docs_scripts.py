"""The docs' analysis scripts (docs/reproduction/converged/verdict.py, saving.py, quarter.py) on committed
run files: the numbers the long7 README quotes, and a bad --set named before any work."""
import runpy
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
CONVERGED = REPO / "docs" / "reproduction" / "converged"
LONG7 = CONVERGED / "long7" / "runs"
GROWTH = LONG7 / "growth_r6.8_c136_v1_analytic_sp0.8_m1.h5"
PUSH = LONG7 / "push_r6.8_c136_v1_analytic_sp0.8_m1.h5"


def _run(monkeypatch, script, *args):
    """Run a script of the folder in this process (no second import of the package)."""
    monkeypatch.setattr(sys, "argv", [script, *map(str, args)])
    runpy.run_path(str(CONVERGED / script), run_name="__main__")


@pytest.mark.skipif(not (GROWTH.exists() and PUSH.exists()), reason="long7 pair not committed")
def test_saving_of_the_long7_pair_is_the_shaft_friction(monkeypatch, capsys):
    # long7/README.md: over the growth run's late window (4.58-6.68 D_root) the saving is
    # 25.7 +/- 0.5 % and the two tip pressures are within 3 % (15.21 / 15.67 MPa): the push
    # excess is its shaft. A saving script that mixed up the modes, the window or the
    # variable would print another number.
    _run(monkeypatch, "saving.py", "--set", "min_start_root=2.5", GROWTH, PUSH)
    line = capsys.readouterr().out.splitlines()[1]
    assert "window 4.58-6.68 D_root" in line
    saving = float(line.split("saving ")[1].split(" +/-")[0])
    assert saving == pytest.approx(25.7, abs=0.05)
    tip = line.split("tip pressure growth ")[1]
    tg = float(tip.split(" +/-")[0])
    tp = float(tip.split("push ")[1].split(" +/-")[0])
    assert abs(tp / tg - 1.0) < 0.05


@pytest.mark.parametrize("script", ["verdict.py", "saving.py", "quarter.py"])
@pytest.mark.parametrize("item, says", [("bogus=1", "key must be one of"),
                                        ("alpha=abc", "must be a number")])
def test_a_bad_set_is_named_before_any_work(monkeypatch, script, item, says):
    with pytest.raises(SystemExit) as stop:
        _run(monkeypatch, script, "--set", item, "no_such_run.h5")
    assert says in str(stop.value.code) and item in str(stop.value.code)
    assert script in str(stop.value.code)


def test_saving_wants_pairs(monkeypatch):
    with pytest.raises(SystemExit) as stop:
        _run(monkeypatch, "saving.py", "one.h5")
    assert "in pairs" in str(stop.value.code)


def test_saving_skips_what_the_analysis_skips(monkeypatch, capsys):
    # the committed seed 0 pair (to 3.6 D_root) under the late start: its growth window is
    # shorter than the rule's minimum, so the growth run is not steady and no saving is printed
    g = CONVERGED / "runs" / "growth_r6.8_c136_v1_analytic_sp0.8_m1.h5"
    p = CONVERGED / "runs" / "push_r6.8_c136_v1_analytic_sp0.8_m1.h5"
    _run(monkeypatch, "saving.py", "--set", "min_start_root=2.5", g, p)
    out = capsys.readouterr().out
    assert "skipped, growth run not steady" in out and "saving" not in out.replace("skipped", "")


QUARTER_68 = [LONG7 / f"growth_r6.8_c136_{s}_v1_analytic_sp0.8_m1.h5"
              for s in ("q", "qsd1", "qsd2")]
FULL_68 = [GROWTH] + [LONG7 / f"growth_r6.8_c136_{s}_v1_analytic_sp0.8_m1.h5" for s in ("sd1", "sd2")]


@pytest.mark.skipif(not all(p.exists() for p in QUARTER_68 + FULL_68),
                    reason="long7 quarter tests not committed")
def test_quarter_error_at_6_8_under_the_long7_rule(monkeypatch, capsys):
    # long7/README.md, "The quarter tests": three seeds, quarter 15.56 against full 15.40 MPa,
    # +1.1 +/- 2.6 %; a script that paired the wrong runs, or averaged the sems instead of the
    # seeds, would print another error or another uncertainty
    pairs = [p for qf in zip(QUARTER_68, FULL_68) for p in qf]
    _run(monkeypatch, "quarter.py", "--set", "min_start_root=2.5", *pairs)
    last = capsys.readouterr().out.splitlines()[-1]
    assert last.startswith("3 seeds:")
    err = float(last.split("quarter error ")[1].split(" +/-")[0])
    se = float(last.split("quarter error ")[1].split("+/- ")[1].split(" %")[0])
    assert err == pytest.approx(1.1, abs=0.05) and se == pytest.approx(2.6, abs=0.05)


def test_quarter_wants_quarter_full_pairs_at_one_ratio(monkeypatch):
    g45 = CONVERGED / "runs" / "growth_r4.5_c136_v1_analytic_sp0.8_m1.h5"
    q45 = CONVERGED / "runs" / "growth_r4.5_c136_q_v1_analytic_sp0.8_m1.h5"
    q68 = CONVERGED / "runs" / "growth_r6.8_c136_q_v1_analytic_sp0.8_m1.h5"
    g68 = CONVERGED / "runs" / "growth_r6.8_c136_v1_analytic_sp0.8_m1.h5"
    with pytest.raises(SystemExit) as stop:
        _run(monkeypatch, "quarter.py", g45, g45)
    assert "must be a quarter-chamber run" in str(stop.value.code)
    with pytest.raises(SystemExit) as stop:
        _run(monkeypatch, "quarter.py", q45, g45, q68, g68)
    assert "one D_root/D50" in str(stop.value.code)
    with pytest.raises(SystemExit) as stop:
        _run(monkeypatch, "quarter.py", q45)
    assert "in pairs" in str(stop.value.code)


QUARTER_10 = LONG7 / "growth_r10_c200_q_v1_analytic_sp0.8_m1.h5"
FULL_10 = CONVERGED / "runs" / "growth_r10_c200_v1_analytic_sp0.8_m1.h5"


@pytest.mark.skipif(not QUARTER_10.exists(), reason="long7 quarter at 10 not committed")
def test_quarter_at_10_at_equal_depths(monkeypatch, capsys):
    # long7/README.md, "At 10": the full run is a short window under the long7 rule, so the
    # pair is read over 1.83-3.83 D_root: +19.0 %; the steady-window reading skips the pair
    _run(monkeypatch, "quarter.py", "--set", "min_start_root=2.5", "--depths", "1.83", "3.83",
         QUARTER_10, FULL_10)
    line = capsys.readouterr().out.splitlines()[-1]
    assert "over 1.83-3.83 D_root" in line and "full: short window" in line
    assert float(line.split("quarter error ")[1].split(" +/-")[0]) == pytest.approx(19.0, abs=0.05)
    _run(monkeypatch, "quarter.py", "--set", "min_start_root=2.5", QUARTER_10, FULL_10)
    assert "skipped, not steady" in capsys.readouterr().out


@pytest.mark.parametrize("args", [["--depths", "3", "1"], ["--depths", "x", "1"], ["--depths"]])
def test_quarter_bad_depths_named(monkeypatch, args):
    with pytest.raises(SystemExit) as stop:
        _run(monkeypatch, "quarter.py", *args, "a.h5", "b.h5")
    assert "--depths" in str(stop.value.code)
