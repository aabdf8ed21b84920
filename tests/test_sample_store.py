"""The soil sample: compaction to 100 kPa at porosity 0.40, stresses, store, bad input."""

import json
import math

import numpy as np
import pytest
import xarray as xr

from rootsweep import config as cfgmod
from rootsweep import packing, store
from rootsweep.dem import diagnostics as dg
from rootsweep.dem.system import ConfigError
from rootsweep.scenes.sample import compact, grain_count

D_SMALL = 0.0123  # m: about 2,000 grains of D50 = 1 mm at porosity 0.39-0.40
# the paper's 0.39 is at the edge of what a box this small reaches (frictionless compaction
# gives 0.399-0.401 depending on the build's last bits); the fixture asks for 0.40 +/- 0.01
POROSITY = 0.40


@pytest.fixture(scope="session")
def small_sample():
    cfg = cfgmod.validate({"sample": {"D_chamber": D_SMALL, "porosity": POROSITY}})
    s, info = compact(cfg["sample"])
    return cfg, s, info


def test_small_sample_reaches_the_targets(small_sample):
    cfg, s, info = small_sample
    smp = cfg["sample"]
    assert 1800 <= s.n <= 2200
    sig = dg.wall_stresses(s)
    assert np.all(np.abs(sig - 1e5) <= 0.01 * 1e5)
    assert dg.porosity(s) == pytest.approx(POROSITY, abs=0.01)
    assert dg.unbalanced_force_ratio(s) < 0.01
    assert s.law.phi_c_deg == smp["contact"]["phi_c_deg"]  # friction restored


def test_wall_stress_equals_love_weber(small_sample):
    _, s, _ = small_sample
    lw = dg.love_weber_stress(s)
    walls = dg.wall_stresses(s)
    for a in range(3):
        assert lw[a, a] == pytest.approx(0.5 * (walls[2 * a] + walls[2 * a + 1]), rel=0.03)
    off = np.abs(lw - np.diag(np.diag(lw))).max()
    assert off < 0.03 * np.trace(lw) / 3


def test_store_roundtrip_units_provenance(small_sample, tmp_path):
    cfg, s, info = small_sample
    attrs = store.provenance(cfg, 2, info["wall_seconds"], s.steps, s.n)
    ds = packing.to_dataset(s, attrs)
    path = store.write(ds, tmp_path / "packings" / "p.h5")
    with xr.open_dataset(path, engine="h5netcdf") as d:
        for name in ("position", "radius", "velocity", "angular_velocity", "contact_i",
                     "contact_j", "normal_force", "shear_force", "rolling_moment",
                     "wall_position", "wall_stress"):
            assert name in d and "units" in d[name].attrs
        assert set(d.dims) >= {"particle", "contact", "xyz", "wall"}
        for a in ("porosity", "mean_stress", "coordination_number", "unbalanced_force_ratio",
                  "steps", "dt", "wall_seconds", "particles", "config", "rootsweep_version",
                  "git_commit", "numba_version", "threads", "created"):
            assert a in d.attrs, a
        assert json.loads(d.attrs["config"])["sample"]["D_chamber"] == D_SMALL
        assert d.attrs["porosity"] == pytest.approx(dg.porosity(s))
        assert d["position"].attrs["units"] == "m"
        np.testing.assert_array_equal(d["radius"].values, s.by_id("rad"))
    assert not list((tmp_path / "packings").glob("*.tmp"))


def test_save_load_continue_is_bit_identical(small_sample, tmp_path):
    cfg, s0, _ = small_sample
    a = packing.from_dataset(packing.to_dataset(s0))  # an independent copy
    rng = np.random.default_rng(0)
    a.vel += rng.normal(scale=0.02, size=a.vel.shape)
    a.run(300)
    path = store.write(packing.to_dataset(a), tmp_path / "mid.h5")
    a.run(700)
    b = packing.from_dataset(store.read(path))
    assert b.steps == a.steps - 700
    b.run(700)
    assert b.state_sha256() == a.state_sha256()


def test_failed_write_leaves_no_file(tmp_path):
    ds = xr.Dataset({"x": ("n", [1.0, 2.0])})  # no units: refused before writing
    with pytest.raises(ValueError, match="units"):
        store.write(ds, tmp_path / "bad.h5")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("sample,key", [
    ({"porosity": 0.2}, "sample.porosity"),
    ({"porosity": 0.65}, "sample.porosity"),
    ({"pressure": -1e5}, "sample.pressure"),
    ({"D_chamber": 0.002}, "sample.D_chamber"),
    ({"psd": {"kind": "table", "diameters": [0.0005, 0.001, 0.002],
              "passing": [0.0, 0.2, 1.0]}}, "sample.psd"),
    ({"psd": {"kind": "sieve"}}, "sample.psd.kind"),
    ({"contact": {"phi_c_deg": 95}}, "sample.contact.phi_c_deg"),
    ({"colour": "red"}, "sample"),
])
def test_bad_input_fails_before_compute_naming_the_key(sample, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        cfgmod.validate({"sample": sample})


def test_unreachable_porosity_reports_what_was_reached():
    cfg = cfgmod.validate({"sample": {"D_chamber": 0.006, "porosity": 0.3}})
    with pytest.raises(ConfigError, match=r"cannot be reached.*gives porosity 0\.\d+"):
        compact(cfg["sample"])


def test_grain_count_fills_the_chamber():
    cfg = cfgmod.validate({"sample": {"D_chamber": 0.02}})
    n = grain_count(cfg["sample"])
    v_grain = 4 / 3 * math.pi * (0.5e-3) ** 3 * (1 + 0.3 ** 2)  # <R^3> for uniform radii
    assert n == pytest.approx(0.61 * 0.02 ** 3 / v_grain, rel=0.01)


def test_packing_state_names_the_friction_its_compaction_stopped_at():
    """A run file records its packing's state (packing.packing_state): the friction of the
    last 'compaction' / 'lower friction' stage, read from the stored JSON of the stages (here
    the 6 D50 far-field packing's: tan(phi) lowered 15 times by 0.7, 19 -> 0.0937 deg), its porosity,
    coordination and core stress; keys the packing lacks are left out, not guessed."""
    stages = [["radius growth", 19.0, 14650, 0.430], ["compaction", 19.0, 32650, 0.4589]]
    tan_phi = math.tan(math.radians(19.0))
    for k in range(15):  # compaction.friction_factor 0.7 on tan(phi)
        tan_phi *= 0.7
        stages.append(["lower friction", math.degrees(math.atan(tan_phi)), 35650 + 3000 * k,
                       0.45 - 0.003 * k])
    last = math.degrees(math.atan(math.tan(math.radians(19.0)) * 0.7 ** 15))
    stages.append(["equilibrium", 19.0, 82650, 0.4069])
    attrs = dict(compaction_stages=json.dumps(stages), porosity=np.array([0.4069]),
                 coordination_number=np.array([4.0104]), refined_core_stress=75722.7,
                 steps=np.array([82650]), git_commit="a387208")
    st = packing.packing_state(attrs)
    assert st["packing_compaction_friction_deg"] == pytest.approx(last, rel=1e-12)
    assert 0.0936 < last < 0.0938
    assert st == pytest.approx(dict(packing_porosity=0.4069, packing_coordination=4.0104,
                                    packing_core_stress=75722.7, packing_steps=82650,
                                    packing_git_commit="a387208",
                                    packing_compaction_friction_deg=last))
    # reached at the starting friction: no lowering stage
    assert packing.compaction_friction(stages[:2]) == 19.0
    assert packing.compaction_friction(None) is None
    assert packing.packing_state({"porosity": 0.41}) == {"packing_porosity": 0.41}
    # a packing whose rounds judged the soil ahead of the tip says so, with its value
    assert packing.packing_state({"porosity_judged": "tip", "judged_porosity": 0.4093}) == \
        {"packing_porosity_judged": "tip", "packing_judged_porosity": 0.4093}
