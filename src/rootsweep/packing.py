"""A System as an xarray Dataset (the `packings/<name>.h5` contract) and back, exactly.

Per-particle variables are stored in particle-id order.  The internal order of the core
(particles sorted by cell at the last neighbour build), the reference positions of that
build and every active spring are stored too, so that loading and continuing reproduces
the uninterrupted trajectory bit for bit.
"""

import dataclasses

import numpy as np
import xarray as xr

from .dem import diagnostics as dg
from .dem.system import ContactLaw, System, Walls
from .dem.walls import WALL_NAMES

XYZ = ["x", "y", "z"]


def _var(dims, data, units, long_name=None):
    attrs = {"units": units}
    if long_name:
        attrs["long_name"] = long_name
    return (dims, np.asarray(data), attrs)


def to_dataset(system, attrs=None):
    s = system
    c = dg.contact_table(s)
    si, sj, sh = s.history_pairs()
    sig_walls = dg.wall_stresses(s)
    lw = dg.love_weber_stress(s)
    data = {
        "position": _var(("particle", "xyz"), s.by_id("pos"), "m"),
        "radius": _var(("particle",), s.by_id("rad"), "m"),
        "velocity": _var(("particle", "xyz"), s.by_id("vel"), "m s-1",
                         "translational velocity at the last half step"),
        "angular_velocity": _var(("particle", "xyz"), s.by_id("omg"), "rad s-1"),
        "reference_position": _var(("particle", "xyz"), s.by_id("pos0"), "m",
                                   "positions at the last neighbour-list build"),
        "internal_order": _var(("particle",), s.ids, "1",
                               "particle ids in the core's internal (cell-sorted) order"),
        "contact_i": _var(("contact",), c["i"], "1", "id of the first grain"),
        "contact_j": _var(("contact",), c["j"], "1", "id of the second grain"),
        "overlap": _var(("contact",), c["overlap"], "m"),
        "normal_force": _var(("contact",), c["normal_force"], "N", "normal force magnitude"),
        "shear_force": _var(("contact", "xyz"), c["shear_force"], "N",
                            "shear force on grain j"),
        "rolling_moment": _var(("contact", "xyz"), c["rolling_moment"], "N m",
                               "rolling moment on grain j"),
        "spring_i": _var(("spring",), si, "1"),
        "spring_j": _var(("spring",), sj, "1"),
        "spring_shear": _var(("spring", "xyz"), sh[:, :3], "N"),
        "spring_rolling": _var(("spring", "xyz"), sh[:, 3:], "N m"),
        "wall_position": _var(("wall",), s.walls.pos, "m"),
        "wall_velocity": _var(("wall",), s.walls.vel, "m s-1"),
        "wall_mode": _var(("wall",), s.walls.mode, "1", "0 fixed, 1 servo, 2 absent"),
        "wall_target": _var(("wall",), s.walls.target, "Pa"),
        "wall_stress": _var(("wall",), sig_walls, "Pa", "normal stress, compression > 0"),
        "stress_love_weber": _var(("xyz", "xyz2"), lw, "Pa",
                                  "Love-Weber average stress, compression > 0"),
        "intruder_spring": _var(("particle", "intruder_slot_column"), s.by_id("ihist"), "N",
                                "grain-intruder springs, 7 columns per slot: shear force (N), "
                                "rolling moment (N m), key of the intruder part"),
        "intruder": _var(("intruder_param",), s.intr, "1",
                         "active, axis x, axis y, z_tip, R, tan(alpha), zeta_top, v_tip, "
                         "v_shaft (SI)"),
    }
    ds = xr.Dataset(data, coords={
        "xyz": ("xyz", XYZ, {"units": "1"}), "xyz2": ("xyz2", XYZ, {"units": "1"}),
        "wall": ("wall", list(WALL_NAMES), {"units": "1"})})
    law = dataclasses.asdict(s.law)
    a = {
        "porosity": dg.porosity(s),
        "mean_stress": float(np.mean(sig_walls)),
        "mean_stress_love_weber": float(np.trace(lw) / 3.0),
        "coordination_number": dg.coordination_number(s),
        "unbalanced_force_ratio": dg.unbalanced_force_ratio(s),
        "steps": int(s.steps),
        "time": float(s.time),
        "dt": float(s.dt),
        "particles": int(s.n),
        "density": s.density,
        "damping": s.damping,
        "skin": s.skin,
        "max_overlap": s.max_overlap,
        "servo_gain": s.servo_gain,
        "servo_max_step": s.servo_max_step,
        "safety": s.safety,
        "time_step": s.time_step,
        "spectral_state": np.asarray(s.spectral_state, dtype=float),
        **{f"law_{k}": float(v) for k, v in law.items()},
    }
    a.update(attrs or {})
    ds.attrs.update(a)
    return ds


def from_dataset(ds, law=None, **overrides):
    """A System continuing exactly from a stored packing (law from the file by default)."""
    order = np.asarray(ds["internal_order"].values, dtype=np.int64)

    def internal(name):
        return np.asarray(ds[name].values)[order]

    if law is None:
        law = ContactLaw(**{f.name: float(ds.attrs[f"law_{f.name}"])
                            for f in dataclasses.fields(ContactLaw)})
    walls = Walls(pos=np.array(ds["wall_position"].values, dtype=float),
                  vel=np.array(ds["wall_velocity"].values, dtype=float),
                  mode=np.array(ds["wall_mode"].values, dtype=np.int64),
                  target=np.array(ds["wall_target"].values, dtype=float))
    kw = dict(density=float(ds.attrs["density"]), law=law, walls=walls,
              intruder=np.array(ds["intruder"].values, dtype=float),
              intruder_hist=internal("intruder_spring"),
              damping=float(ds.attrs["damping"]), dt=float(ds.attrs["dt"]),
              skin=float(ds.attrs["skin"]), max_overlap=float(ds.attrs["max_overlap"]),
              servo_gain=float(ds.attrs["servo_gain"]),
              servo_max_step=float(ds.attrs["servo_max_step"]),
              safety=float(ds.attrs["safety"]),
              time_step=str(ds.attrs.get("time_step", "gershgorin")),
              spectral_state=(np.asarray(ds.attrs["spectral_state"], dtype=float)
                              if "spectral_state" in ds.attrs else None),
              vel=internal("velocity"), omg=internal("angular_velocity"), ids=order,
              pos0=internal("reference_position"),
              hist_pairs=(np.asarray(ds["spring_i"].values), np.asarray(ds["spring_j"].values),
                          np.concatenate([ds["spring_shear"].values,
                                          ds["spring_rolling"].values], axis=1)))
    kw.update(overrides)
    s = System(internal("position"), internal("radius"), **kw)
    s.steps = int(ds.attrs["steps"])
    s.time = float(ds.attrs["time"])
    return s


def compaction_friction(stages):
    """The friction (deg) at which a compaction reached its target porosity: the last
    'compaction' or 'lower friction' stage of ``compaction_stages`` (a list of [name,
    friction_deg, steps, porosity], or its JSON), or None without one. The porosity alone
    does not fix a packing: two packings of one seed and grains at the same porosity were
    reached at 1 deg and at 0.09 deg of friction (docs/reproduction/far_field/), and the
    lower it had to go, the longer the friction-lowering protocol ran."""
    import json
    if isinstance(stages, (str, bytes)):
        stages = json.loads(stages)
    phi = None
    for name, deg, *_ in stages or []:
        if name in ("compaction", "lower friction"):
            phi = float(deg)
    return phi


def packing_state(attrs):
    """The packing's state a run file records beside its own (``packing_*`` attributes):
    porosity, coordination, steps, the friction its compaction stopped at, the refined
    core's stress, the porosity its friction rounds judged (box or tip, and its value) and
    the commit that made it, each where the packing file has it."""
    out = {}
    for key, name in (("porosity", "packing_porosity"),
                      ("coordination_number", "packing_coordination"),
                      ("refined_core_stress", "packing_core_stress"),
                      ("mean_stress", "packing_mean_stress"),
                      ("judged_porosity", "packing_judged_porosity")):
        if key in attrs:
            out[name] = float(np.asarray(attrs[key]).ravel()[0])
    if "steps" in attrs:
        out["packing_steps"] = int(np.asarray(attrs["steps"]).ravel()[0])
    if "git_commit" in attrs:
        out["packing_git_commit"] = str(attrs["git_commit"])
    if "porosity_judged" in attrs:  # compaction.porosity_at: box or tip
        out["packing_porosity_judged"] = str(attrs["porosity_judged"])
    phi = compaction_friction(attrs.get("compaction_stages"))
    if phi is not None:
        out["packing_compaction_friction_deg"] = phi
    return out
