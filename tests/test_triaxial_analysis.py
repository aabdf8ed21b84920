"""Friction and dilatancy angles from triaxial records (analysis/triaxial.py), the size
series' grouping, the triaxial figures, and the periodic CLI's bad input (issue 13)."""

import math

import numpy as np
import pytest
import xarray as xr

from rootsweep import cli, store
from rootsweep.analysis.triaxial import (angle_of_ratio, angles, critical_state_angle,
                                         dilatancy_angle, size_series)


def _records(phi_peak=45.0, phi_cs=38.0, slope=-0.5, n=200, end=0.2, seed=0):
    """A test that rises to phi_peak at 3 % strain, softens to phi_cs by 10 %, then holds
    it (noise 0.5 % of the ratio); volumetric strain: contraction, then dilation of the
    given slope d eps_v / d eps_1 from 2 % on."""
    rng = np.random.default_rng(seed)
    e = np.linspace(end / n, end, n)
    r = lambda phi: (1 + math.sin(math.radians(phi))) / (1 - math.sin(math.radians(phi)))  # noqa
    rp, rc = r(phi_peak), r(phi_cs)
    ratio = np.where(e < 0.03, 1 + (rp - 1) * e / 0.03,
                     np.where(e < 0.10, rp + (rc - rp) * (e - 0.03) / 0.07, rc))
    ratio = ratio * (1 + 0.005 * rng.standard_normal(n))
    ev = np.where(e < 0.02, 0.2 * e, 0.004 + slope * (e - 0.02))
    return dict(axial_strain=e, volumetric_strain=ev, sigma1=1e5 * ratio,
                sigma3=np.full(n, 1e5), steps=np.arange(n) * 500)


def test_angle_of_ratio_is_mohr_coulomb():
    assert angle_of_ratio(3.0) == pytest.approx(30.0)
    assert angle_of_ratio(1.0) == pytest.approx(0.0)


def test_angles_of_a_known_test():
    """Peak within the noise of 45 deg (five-record smoothing), critical state 38 deg with
    an error bar that covers it, dilatancy asin(0.5 / 2.5) = 11.54 deg where it dilates."""
    a = angles(_records())
    assert a["friction_angle_deg"] == pytest.approx(45.0, abs=0.3)
    assert a["peak_axial_strain"] == pytest.approx(0.03, abs=0.005)
    assert a["critical_state_angle_deg"] == pytest.approx(38.0, abs=3 * a["critical_state_sem_deg"] + 0.05)
    assert 0.0 < a["critical_state_sem_deg"] < 0.2
    assert a["dilatancy_angle_deg"] == pytest.approx(math.degrees(math.asin(0.5 / 2.5)), abs=1e-6)
    assert a["dilatancy_axial_strain"] > 0.02


def test_critical_state_needs_the_whole_window():
    """A test stopped at 12 % has not reached 15-20 %: NaN, not the mean of what is there."""
    rec = _records(end=0.12)
    phi, sem, n = critical_state_angle(rec["axial_strain"], rec["sigma1"], rec["sigma3"])
    assert math.isnan(phi) and math.isnan(sem)


def test_contraction_only_gives_a_negative_dilatancy_angle():
    rec = _records(slope=0.3)
    psi, _ = dilatancy_angle(rec["axial_strain"], rec["volumetric_strain"])
    assert psi < 0.0


def _write(path, boundary, grains, porosity, seed, rec):
    ds = xr.Dataset({k: ("step", np.asarray(rec[k]), {"units": "1"})
                     for k in ("axial_strain", "volumetric_strain", "sigma1", "sigma3")})
    ds.attrs.update(angles(rec), boundary=boundary, particles=grains, porosity=porosity,
                    porosity_target=round(porosity, 2), seed=seed, wall_seconds=1.0)
    store.write(ds, path)
    return path


def test_size_series_groups_sizes_and_takes_seed_errors(tmp_path):
    """Tests of one boundary, target porosity and nominal size (grain counts within 25 %)
    form one case: its mean and the standard error over its packings; a single packing
    has no error (NaN)."""
    paths = []
    for k, phi in enumerate((44.0, 45.0, 46.0)):
        paths.append(_write(tmp_path / f"p2k_{k}.h5", "periodic", 2000 + 7 * k, 0.39, k,
                            _records(phi_peak=phi, seed=k)))
    paths.append(_write(tmp_path / "p8k.h5", "periodic", 8000, 0.39, 0, _records(44.0)))
    paths.append(_write(tmp_path / "w2k.h5", "rigid walls", 2020, 0.41, 0, _records(43.0)))
    ds = size_series(paths, tmp_path / "sizes.h5")
    assert ds.sizes["case"] == 3 and ds.sizes["test"] == 5
    i = int(np.flatnonzero((ds["boundary"].values == "periodic") &
                           (ds["grains"].values < 3000))[0])
    peaks = [angles(_records(phi_peak=p, seed=k))["friction_angle_deg"]
             for k, p in enumerate((44.0, 45.0, 46.0))]
    assert ds["packings"].values[i] == 3
    assert ds["peak_mean"].values[i] == pytest.approx(np.mean(peaks))
    assert ds["peak_sem"].values[i] == pytest.approx(np.std(peaks, ddof=1) / math.sqrt(3))
    j = int(np.flatnonzero(ds["boundary"].values == "rigid walls")[0])
    assert math.isnan(ds["peak_sem"].values[j])
    back = store.read(tmp_path / "sizes.h5")
    assert back.sizes["case"] == 3
    from rootsweep.analysis.triaxial import size_table
    rows = size_table(ds).strip().splitlines()
    assert len(rows) == 2 + 3
    assert f"{np.mean(peaks):.2f} +/- {np.std(peaks, ddof=1) / math.sqrt(3):.2f}" in rows[2]


def test_triaxial_figures_write_png(tmp_path):
    from rootsweep.plots import fig_triaxial, fig_triaxial_sizes
    a = _write(tmp_path / "a.h5", "periodic", 2000, 0.39, 0, _records())
    b = _write(tmp_path / "b.h5", "rigid walls", 2000, 0.41, 0, _records(43.0))
    png, pdf = fig_triaxial([a, b], tmp_path / "curves.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and pdf.stat().st_size > 1000
    size_series([a, b], tmp_path / "sizes.h5")
    png, _ = fig_triaxial_sizes(tmp_path / "sizes.h5", tmp_path / "sizes.png")
    assert png.stat().st_size > 10000


@pytest.mark.parametrize("argv,words", [
    (["triaxial", "--periodic", "--grains", "100"], ["--config"]),
    (["triaxial", "--periodic", "--config", "X", "--packing", "p.h5", "--grains", "100"],
     ["not --packing"]),
    (["triaxial"], ["--packing"]),
])
def test_periodic_cli_bad_input(tmp_path, capsys, argv, words):
    argv = [str(tmp_path / w) if w in ("X", "p.h5") else w for w in argv]
    code = cli.main(argv + ["--out", str(tmp_path / "t.h5")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1, err
    for w in words:
        assert w in err, err


def test_periodic_cli_without_grains(tmp_path, capsys):
    cfg = tmp_path / "c.yaml"
    cfg.write_text("sample: {D50: 0.001, D_chamber: 0.01, porosity: 0.45}\n")
    code = cli.main(["triaxial", "--periodic", "--config", str(cfg), "--out",
                     str(tmp_path / "t.h5")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "--grains" in err, err
