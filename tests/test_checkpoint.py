"""Checkpoints (scenes/checkpoint.py, issue 12): a penetration killed with SIGKILL and run
again resumes from its last checkpoint and writes the same series, bit for bit, as the run
that was never interrupted; a checkpoint of other settings is not resumed."""

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml

from rootsweep import config as cfgmod
from rootsweep import packing, store
from rootsweep.scenes.sample import compact

SERIES = ("depth", "tip_force", "shaft_force", "pressure", "tip_contacts", "shaft_contacts",
          "kinetic_energy", "max_overlap", "wall_stress", "wall_position", "frozen_fraction",
          "tip_contact_force", "tip_contact_record", "time")


def _sample(method="walls", every=0):
    """The small intruder packing of every test here (ratio 2, 2,000-odd grains, loose
    tolerances): its compaction as a sample config, the same one `rootsweep compact` reads."""
    return {"sample": {
        "D_chamber": 0.006, "H_chamber": 0.010, "porosity": 0.45, "porosity_tol": 0.05,
        "stress_tol": 0.05, "unbalanced_tol": 0.1, "time_step": "spectral", "safety": 0.8,
        "intruder": {"ratio": 2.0, "tip_height": 0.006},
        "compaction": {"friction_start_deg": 10.0, "chunk": 500, "method": method,
                       "checkpoint_every": every}}}


@pytest.fixture(scope="module")
def walls_compaction():
    """The wall protocol run once, never interrupted: the packing the penetration tests
    start from and the reference the resumed compaction must equal."""
    cfg = cfgmod.validate(_sample())
    s, _ = compact(cfg["sample"])
    return cfg, s.state_sha256(), s.steps, packing.to_dataset(s, dict(
        config=json.dumps(cfg), D50=1e-3, D_chamber=0.006, H_chamber=0.010,
        pressure_target=1e5, porosity_target=0.45))


@pytest.fixture(scope="module")
def intruder_packing(tmp_path_factory, walls_compaction):
    path = tmp_path_factory.mktemp("ckpt") / "packing.h5"
    store.write(walls_compaction[3], path)
    return path


def _config(path, every, velocity=2.0):
    path.write_text(yaml.safe_dump({"penetration": {
        "velocity": velocity, "record_every": 20, "walls": "lateral_servo",
        "time_step": "spectral", "safety": 0.8, "max_overlap": 0.75,
        "density_scale": 4.0, "inertial_bound": 1.0, "checkpoint_every": every,
        "max_travel": {"per_root": 0.6, "per_d50": 10.0, "bottom_margin_root": 0.5,
                       "bottom_margin_d50": 2.0}}}))
    return path


def _argv(pk, cfg, out):
    return [sys.executable, "-m", "rootsweep.cli", "penetrate", "--packing", str(pk),
            "--config", str(cfg), "--ratio", "2", "--out", str(out)]


def _kill_after_second_checkpoint(argv, env, ckpt):
    """Start argv, SIGKILL it once its checkpoint file has been written twice (the run well
    under way, between two writes)."""
    p = subprocess.Popen(argv, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    first = None
    t_end = time.monotonic() + 300
    while time.monotonic() < t_end and p.poll() is None:
        if ckpt.exists():
            if first is None:
                first = ckpt.stat().st_mtime_ns
            elif ckpt.stat().st_mtime_ns != first:
                break  # a second checkpoint: the run is well under way
        time.sleep(0.02)
    assert p.poll() is None, "the run ended before it could be killed: lengthen it"
    os.kill(p.pid, signal.SIGKILL)
    p.wait()


def test_killed_run_resumes_bit_for_bit(intruder_packing, tmp_path):
    env = dict(os.environ, NUMBA_NUM_THREADS="2")
    ref = tmp_path / "ref.h5"
    subprocess.run(_argv(intruder_packing, _config(tmp_path / "c0.yaml", 0), ref), env=env,
                   check=True, capture_output=True)
    out = tmp_path / "run.h5"
    ckpt = tmp_path / "run.h5.ckpt"
    cfg = _config(tmp_path / "c1.yaml", 5)
    _kill_after_second_checkpoint(_argv(intruder_packing, cfg, out), env, ckpt)
    assert ckpt.exists() and not out.exists()
    done = store.read(ckpt).sizes["record"]
    r = subprocess.run(_argv(intruder_packing, cfg, out), env=env, check=True,
                       capture_output=True, text=True)
    assert "resumed from the checkpoint" in r.stdout
    assert not ckpt.exists()  # spent once the result is written
    a, b = store.read(ref), store.read(out)
    assert a.sizes["time"] == b.sizes["time"] > done > 0
    for name in SERIES:
        assert np.array_equal(a[name].values, b[name].values), name
    assert a.attrs["steps"] == b.attrs["steps"] and a.attrs["dt"] == b.attrs["dt"]
    # the run records its packing's state and the soil ahead of its tip
    src = store.read(intruder_packing)
    assert a.attrs["packing_porosity"] == pytest.approx(float(src.attrs["porosity"]))
    assert a.attrs["packing_steps"] == int(src.attrs["steps"])
    for name in ("soil_porosity_ahead", "soil_porosity_near"):
        assert 0.2 < a.attrs[name] < 0.8 and 0 < a.attrs[name + "_err"] < 0.01
        assert a.attrs[name] == b.attrs[name]
    # and its contact network there (a jammed packing: a few contacts a grain, some rattlers)
    assert 2.0 < a.attrs["soil_coordination_near"] < 8.0
    assert 0.0 <= a.attrs["soil_rattlers_near"] < 0.5
    for name in ("soil_coordination_near", "soil_rattlers_near"):
        assert a.attrs[name] == b.attrs[name]


def test_checkpoint_of_other_settings_is_not_resumed(intruder_packing, tmp_path):
    """A checkpoint left by a run at another velocity: the new run starts afresh."""
    from rootsweep.scenes import checkpoint as ck
    from rootsweep.scenes.penetration import penetrate
    s = packing.from_dataset(store.read(intruder_packing), max_overlap=0.75)
    path = tmp_path / "x.h5.ckpt"
    r = penetrate(s, 1e-3, "growth", 2.0, 0.4e-3, 20, "lateral_servo", 1e5,
                  checkpoint=path, checkpoint_every=2, checkpoint_key="velocity 2")
    assert path.exists() and not r["resumed"]
    assert ck.load(path, "velocity 3", 0.75) is None
    s2 = packing.from_dataset(store.read(intruder_packing), max_overlap=0.75)
    r2 = penetrate(s2, 1e-3, "growth", 3.0, 0.4e-3, 20, "lateral_servo", 1e5,
                   checkpoint=path, checkpoint_every=2, checkpoint_key="velocity 3")
    assert not r2["resumed"] and r2["system"] is s2


# ---- compaction (rootsweep compact writes <out>.ckpt every compaction.checkpoint_every steps)

def _compaction_config(path, method, every):
    path.write_text(yaml.safe_dump(_sample(method, every)))
    return path


def _same_packing(a, b):
    """Every stored array equal, the steps and the stage log too (provenance aside)."""
    for name in a.data_vars:
        assert np.array_equal(a[name].values, b[name].values), name
    for key in ("steps", "time", "dt", "porosity", "compaction_stages"):
        assert a.attrs[key] == b.attrs[key], key


def test_killed_compaction_resumes_bit_for_bit(tmp_path):
    """Radius growth, then the wall protocol: killed with SIGKILL after its second
    checkpoint, run again, it resumes and writes the packing of the run never interrupted."""
    env = dict(os.environ, NUMBA_NUM_THREADS="2")
    cfg = _compaction_config(tmp_path / "c.yaml", "growth", 2000)
    argv = [sys.executable, "-m", "rootsweep.cli", "compact", "--config", str(cfg), "--out"]
    ref = tmp_path / "ref.h5"
    subprocess.run(argv + [str(ref)], env=env, check=True, capture_output=True)
    assert not (tmp_path / "ref.h5.ckpt").exists()  # spent once the packing is written
    out, ckpt = tmp_path / "pk.h5", tmp_path / "pk.h5.ckpt"
    _kill_after_second_checkpoint(argv + [str(out)], env, ckpt)
    assert ckpt.exists() and not out.exists()
    done = int(store.read(ckpt).attrs["steps"])
    r = subprocess.run(argv + [str(out)], env=env, check=True, capture_output=True, text=True)
    assert "resumed from the checkpoint" in r.stdout and not ckpt.exists()
    a, b = store.read(ref), store.read(out)
    assert 0 < done < int(a.attrs["steps"])
    _same_packing(a, b)


class _Stop(Exception):
    pass


def test_compaction_resumed_in_process_in_each_stage(walls_compaction, tmp_path):
    """The wall protocol stopped after each of several checkpoints (the progress callback
    raises once a new one is on disk) and resumed each time: the same packing as the run
    never interrupted (the module's packing), whatever stage the checkpoint was taken in; a
    checkpoint of other settings is ignored."""
    from rootsweep.scenes.checkpoint import load_compaction
    cfg, ref_sha, ref_steps, _ = walls_compaction
    smp = cfg["sample"]
    ckpt = tmp_path / "x.ckpt"
    seen, stages = set(), set()

    def stop_at_new_checkpoint(s, stage, sig, ub):
        if ckpt.exists() and ckpt.stat().st_mtime_ns not in seen:
            seen.add(ckpt.stat().st_mtime_ns)
            st = json.loads(store.read(ckpt).attrs["checkpoint_state"])
            stages.add((st["stage"], st["k"]))
            raise _Stop

    resumed = 0
    while True:
        try:
            s, info = compact(smp, stop_at_new_checkpoint, checkpoint=ckpt,
                              checkpoint_every=2500, checkpoint_key="k")
            break
        except _Stop:
            resumed += 1
    assert info["resumed"] and resumed >= 3
    # resumed in every stage of the protocol (measured: 17 times over its 43,000 steps, the
    # last in the equilibrium check; every 1,000 steps resumed 42 times, none of them there),
    # and within a round of the friction's lowering
    assert {"compact", "lower", "check"} <= {st for st, _ in stages}, stages
    assert any(st == "lower" and k > 0 for st, k in stages), stages
    assert s.state_sha256() == ref_sha and s.steps == ref_steps
    assert load_compaction(ckpt, "other settings") is None


@pytest.mark.parametrize("walls", ["fixed", "lateral_servo"])
def test_wall_positions_recorded(intruder_packing, walls):
    """The run records every wall's position (the servo walls' travel is the far field's
    give): rigid walls and the fixed base and top of 'lateral_servo' stay exactly where the
    packing left them, the servo side walls move, and the last record is the system's
    final state."""
    from rootsweep.scenes.penetration import penetrate
    s = packing.from_dataset(store.read(intruder_packing), max_overlap=0.75)
    start = s.walls.pos.copy()
    r = penetrate(s, 1e-3, "growth", 2.0, 0.4e-3, 20, walls, 1e5)
    wp = r["records"]["wall_position"]
    assert wp.shape == (len(r["records"]["time"]), 6)
    assert np.array_equal(wp[-1], r["system"].walls.pos)
    still = range(6) if walls == "fixed" else (4, 5)
    for w in still:
        assert np.all(wp[:, w] == start[w]), w
    if walls == "lateral_servo":
        assert all(np.ptp(wp[:, w]) > 0.0 for w in range(4))
