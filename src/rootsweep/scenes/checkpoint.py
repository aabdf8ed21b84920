"""Checkpoints of a long run (issue 12): a killed penetration or compaction resumes from its
last one and ends bit for bit where the uninterrupted run ends.

A checkpoint is a packing file (packing.to_dataset: positions, velocities, spins, springs,
the neighbour list's reference positions and order, walls, intruder, time-step state) plus
what a packing does not hold: the masses as the run uses them (a density-scaled run divides
the inverse masses, which a packing would recompute differently in the last bit), the last
step's net forces and torques (the active zone reads them), the active-zone flags and
counter, and the run's loop state and records so far. It is written atomically (store.write)
every `every` records, keyed by the run's settings: a checkpoint of other settings is
ignored (and replaced), so a changed rule never resumes a stale run.
"""

import json
import math
from pathlib import Path

import numpy as np

from .. import packing, store


def checkpoint_path(out):
    """The checkpoint of a run writing `out`: <out>.ckpt beside it."""
    out = Path(out)
    return out.with_name(out.name + ".ckpt")


def _system_dataset(s):
    """The system as a packing dataset plus what a packing does not hold (masses as run,
    net forces and torques, active-zone flags, the core's info vector)."""
    ds = packing.to_dataset(s)
    ds["inv_mass"] = ("particle", s.by_id("inv_m"), {"units": "kg-1"})
    ds["inv_inertia"] = ("particle", s.by_id("inv_i"), {"units": "kg-1 m-2"})
    ds["net_force"] = (("particle", "xyz"), s.by_id("frc"), {"units": "N"})
    ds["net_torque"] = (("particle", "xyz"), s.by_id("trq"), {"units": "N m"})
    ds["frozen"] = ("particle", s.by_id("frozen").astype(np.int8), {"units": "1"})
    ds["wake"] = ("particle", s.by_id("wake").astype(np.int8), {"units": "1"})
    ds["core_info"] = ("info", np.asarray(s.info, float), {"units": "1"})
    ds.attrs["checkpoint_zone"] = json.dumps(s.zone)
    return ds


def _restore_system(ds, **overrides):
    """The system of a checkpoint dataset (_system_dataset's inverse)."""
    s = packing.from_dataset(ds, **overrides)
    order = s.ids
    s.inv_m = np.ascontiguousarray(np.asarray(ds["inv_mass"].values)[order])
    s.inv_i = np.ascontiguousarray(np.asarray(ds["inv_inertia"].values)[order])
    s.frc = np.ascontiguousarray(np.asarray(ds["net_force"].values)[order])
    s.trq = np.ascontiguousarray(np.asarray(ds["net_torque"].values)[order])
    zone = json.loads(ds.attrs["checkpoint_zone"])
    s.zone = None if zone is None else tuple(zone)
    s.frozen = np.ascontiguousarray(np.asarray(ds["frozen"].values)[order]).astype(np.int8)
    s.wake = np.ascontiguousarray(np.asarray(ds["wake"].values)[order]).astype(np.int8)
    s.info[:] = ds["core_info"].values
    return s


def _read(path, key):
    """The checkpoint dataset at path when it holds `key`, else None."""
    if path is None or not Path(path).exists():
        return None
    try:
        ds = store.read(path)
    except (OSError, ValueError):
        return None  # a torn file cannot happen (atomic writes); anything else: start over
    return ds if ds.attrs.get("checkpoint_key") == key else None


def save_compaction(path, key, system, state, stages, full_radius, elapsed):
    """Write a compaction's checkpoint: the system, the protocol's state (a JSON-able
    mapping), the stages so far, the drawn radii (growth; by particle id) and the wall time
    spent so far."""
    ds = _system_dataset(system)
    if full_radius is not None:
        ds["growth_full_radius"] = ("particle", np.asarray(full_radius, float), {"units": "m"})
    ds.attrs.update(checkpoint_key=key, checkpoint_state=json.dumps(state),
                    checkpoint_stages=json.dumps([list(x) for x in stages]),
                    checkpoint_elapsed=float(elapsed))
    store.write(ds, path)


def load_compaction(path, key, smp=None):
    """(system, state, stages, drawn radii or None, wall time so far) from a compaction's
    checkpoint holding `key`, or None."""
    ds = _read(path, key)
    if ds is None:
        return None
    s = _restore_system(ds)
    full = np.ascontiguousarray(ds["growth_full_radius"].values) \
        if "growth_full_radius" in ds else None
    stages = [tuple(x) for x in json.loads(ds.attrs["checkpoint_stages"])]
    return (s, json.loads(ds.attrs["checkpoint_state"]), stages, full,
            float(ds.attrs["checkpoint_elapsed"]))


def save(path, system, key, loop, rec, tip_forces, tip_time):
    """Write the checkpoint: the system, the loop scalars (a JSON-able mapping) and the
    records so far (rec: name -> list; tip_forces / tip_time: lists of arrays)."""
    s = system
    ds = _system_dataset(s)
    for name, values in rec.items():
        v = np.asarray(values, dtype=float)
        dims = ("record",) if v.ndim == 1 else ("record", "wall")
        ds[f"rec_{name}"] = (dims, v.reshape((len(values),) + v.shape[1:]), {"units": "1"})
    ds["rec_tip_contact_force"] = ("tip_contact", _cat(tip_forces, float), {"units": "N"})
    ds["rec_tip_contact_record"] = ("tip_contact", _cat(tip_time, np.int64), {"units": "1"})
    ds.attrs.update(checkpoint_key=key, checkpoint_loop=json.dumps(loop))
    store.write(ds, path)


def _cat(parts, dtype):
    return np.concatenate(parts).astype(dtype) if parts else np.zeros(0, dtype)


def load(path, key, max_overlap):
    """(system, loop, rec, tip_forces, tip_time) from the checkpoint at `path`, or None when
    there is none or it belongs to other settings (its key differs)."""
    ds = _read(path, key)
    if ds is None:
        return None
    s = _restore_system(ds, max_overlap=max_overlap)
    loop = json.loads(ds.attrs["checkpoint_loop"])
    rec = {}
    for name in ds.data_vars:
        if name.startswith("rec_") and name not in ("rec_tip_contact_force",
                                                   "rec_tip_contact_record"):
            rec[name[4:]] = [np.array(v) if np.ndim(v) else float(v)
                             for v in ds[name].values]
    tf = np.asarray(ds["rec_tip_contact_force"].values, float)
    tt = np.asarray(ds["rec_tip_contact_record"].values, np.int64)
    return s, loop, rec, [tf], [tt]


def run_key(**settings):
    """A key naming a run's settings (JSON of the sorted mapping; floats exactly)."""
    def clean(v):
        if isinstance(v, float) and not math.isfinite(v):
            return str(v)
        if isinstance(v, dict):
            return {k: clean(x) for k, x in sorted(v.items())}
        if isinstance(v, (list, tuple)):
            return [clean(x) for x in v]
        if isinstance(v, np.generic):
            return v.item()
        return v
    return json.dumps(clean(settings), sort_keys=True, default=repr)

