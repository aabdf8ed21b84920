"""Bad input through the CLI: one line naming the file or key and what is allowed, exit
code 2, before any compute (issue 15, item 4). Each case once gave a traceback."""

import numpy as np
import pytest
import xarray as xr

from rootsweep import cli, store


def _run(argv, capsys):
    code = cli.main(argv)
    err = capsys.readouterr().err.strip()
    return code, err


def _expect(argv, capsys, *words):
    code, err = _run(argv, capsys)
    assert code == 2, err
    assert len(err.splitlines()) == 1, err
    assert "Traceback" not in err
    for w in words:
        assert w in err, err
    return err


def test_yaml_syntax_error(tmp_path, capsys):
    f = tmp_path / "bad.yaml"
    f.write_text("sample: [\n")
    _expect(["compact", "--config", str(f), "--out", str(tmp_path / "p.h5")], capsys,
            str(f), "not valid YAML", "line")


@pytest.mark.parametrize("text,key", [
    ("sample: {D50: .nan}\n", "sample.D50"),
    ("sample: {pressure: .inf}\n", "sample.pressure"),
    ("sample: {psd: {kind: table, diameters: [0.001, .nan], passing: [0, 1]}}\n",
     "sample.psd.diameters[1]"),
])
def test_non_finite_numbers(tmp_path, capsys, text, key):
    f = tmp_path / "nan.yaml"
    f.write_text(text)
    _expect(["compact", "--config", str(f), "--out", str(tmp_path / "p.h5")], capsys,
            key, "finite")


def test_missing_config_file(tmp_path, capsys):
    _expect(["compact", "--config", str(tmp_path / "none.yaml"), "--out",
             str(tmp_path / "p.h5")], capsys, "no such config file")


def test_missing_packing(tmp_path, capsys):
    _expect(["triaxial", "--packing", str(tmp_path / "none.h5"), "--out",
             str(tmp_path / "t.h5")], capsys, "--packing", "no such file")


def _small_dataset(path, **vars_):
    ds = xr.Dataset({k: ("n", np.asarray(v, float), {"units": "1"}) for k, v in vars_.items()})
    store.write(ds, path)


def test_truncated_packing(tmp_path, capsys):
    f = tmp_path / "p.h5"
    _small_dataset(f, position=np.zeros(1000))
    data = f.read_bytes()
    f.write_bytes(data[: len(data) // 3])
    _expect(["penetrate", "--packing", str(f), "--ratio", "1", "--out",
             str(tmp_path / "r.h5")], capsys, str(f), "not a readable HDF5")


def test_a_triaxial_result_is_not_a_packing(tmp_path, capsys):
    f = tmp_path / "triaxial.h5"
    _small_dataset(f, sigma1=np.ones(3), sigma3=np.ones(3))
    err = _expect(["penetrate", "--packing", str(f), "--ratio", "1", "--out",
                   str(tmp_path / "r.h5")], capsys, "not a packing file", "triaxial")
    assert "intruder" not in err.split("(")[0]  # not "compacted without an intruder"


def test_out_is_a_directory(tmp_path, capsys):
    f = tmp_path / "ok.yaml"
    f.write_text("sample: {}\n")
    _expect(["compact", "--config", str(f), "--out", str(tmp_path)], capsys,
            "--out", "is a directory")
