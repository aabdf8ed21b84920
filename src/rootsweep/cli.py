"""The ``rootsweep`` command line."""

import argparse
import math
import os
import sys


def _arg(name, kind=float, lo=None, hi=None, lo_open=False):
    """argparse type: a number of `kind` in the range, checked by the one range checker
    (dem.system.check_range); the error names the option and the allowed range."""
    from .dem.system import ConfigError, check_range

    def parse(text):
        try:
            v = kind(text)
        except ValueError:
            what = "an integer" if kind is int else "a number"
            raise argparse.ArgumentTypeError(f"--{name} must be {what}, got {text!r}")
        try:
            check_range(f"--{name}", v, lo, hi, lo_open=lo_open)
        except ConfigError as e:
            raise argparse.ArgumentTypeError(str(e)) from None
        return v
    return parse


def _bench(args):
    from .bench import format_json, format_text, run_bench
    progress = None
    if not args.json:
        def progress(system, sig, ub):
            if system.steps % 10000:
                return
            print(f"  building packing: step {system.steps}, wall stress "
                  f"{sig.mean() / 1e3:.1f} kPa, unbalanced {ub:.3f}", file=sys.stderr)
    r = run_bench(args.particles, args.steps, threads=args.threads, seed=args.seed,
                  progress=progress, repeat=args.repeat, eta_r=args.eta_r,
                  free_top=args.free_top, switches=not args.no_switches)
    print(format_json(r) if args.json else format_text(r))
    return 0


class _LogLines:
    """tqdm's output off a terminal (a Snakemake log): each refresh a line of its own, not
    carriage returns."""

    def __init__(self, stream):
        self.stream = stream

    def write(self, text):
        text = text.replace("\r", "").strip()
        if text:
            self.stream.write(text + "\n")

    def flush(self):
        self.stream.flush()


def _progress_bar(desc, total=None):
    """A tqdm bar on stderr: redrawn every second on a terminal; off one, a line every
    ROOTSWEEP_LOG_SECONDS (default 60; 0: none), the first after that long (so that a
    long job in a log file is not blind, and a quick one or an error writes nothing)."""
    from tqdm import tqdm
    kw = dict(desc=desc, total=total, unit="step", unit_scale=True)
    if sys.stderr.isatty():
        return tqdm(file=sys.stderr, mininterval=1.0, **kw)
    every = float(os.environ.get("ROOTSWEEP_LOG_SECONDS", "60"))
    return tqdm(file=_LogLines(sys.stderr), mininterval=every, maxinterval=every,
                delay=every, disable=not every > 0, ascii=True, **kw)


def _compact(args):
    import numba
    from . import config as cfgmod
    from . import packing, store
    from .scenes.sample import compact
    cfg = cfgmod.load(args.config)
    smp = cfg["sample"]
    bar = _progress_bar("compaction")

    def progress(s, stage, sig, ub):
        from .dem import diagnostics as dg
        bar.update(s.steps - bar.n)
        bar.set_postfix_str(f"{stage}; walls {sig.min() / 1e3:.1f}-{sig.max() / 1e3:.1f} kPa; "
                            f"porosity {dg.porosity(s):.4f}; unbalanced {ub:.3g}",
                            refresh=False)

    from .scenes.checkpoint import checkpoint_path, run_key
    ckpt = checkpoint_path(args.out)
    s, info = compact(smp, progress, checkpoint=ckpt,
                      checkpoint_every=smp["compaction"]["checkpoint_every"],
                      checkpoint_key=run_key(sample=smp))
    bar.close()
    if info["resumed"]:
        print(f"resumed from the checkpoint {ckpt}")
    attrs = store.provenance(cfg, numba.get_num_threads(), info["wall_seconds"], s.steps, s.n)
    attrs["compaction_stages"] = info["stages"]
    attrs["porosity_target"] = smp["porosity"]
    attrs["pressure_target"] = smp["pressure"]
    attrs["D50"] = smp["D50"]
    attrs["D_chamber"] = smp["D_chamber"]
    attrs["H_chamber"] = float(smp.get("H_chamber") or smp["D_chamber"])
    attrs["compaction_method"] = smp["compaction"].get("method", "walls")
    attrs["sector"] = smp.get("sector", "full")
    from .scenes.sample import judged_porosity, judges_box
    # the porosity the friction rounds judged (compaction.porosity_at) and its value
    attrs["porosity_judged"] = "box" if judges_box(smp) else "tip"
    attrs["judged_porosity"] = float(judged_porosity(s, smp))
    core = ""
    if smp.get("refinement"):
        from .scenes.sample import refined_core
        mask, sigma = refined_core(s, smp)
        attrs["refined_core_stress"] = float(sigma)
        attrs["refined_core_grains"] = int(mask.sum())
        attrs["core_servo_scale"] = info["core_scale"]  # 1: no core servo
        core = f", refined core {sigma / 1e3:.1f} kPa ({int(mask.sum())} grains)"
    ds = packing.to_dataset(s, attrs)
    store.write(ds, args.out)
    ckpt.unlink(missing_ok=True)  # the packing is complete: its checkpoint is spent
    friction = packing.compaction_friction(info["stages"])
    phi = "" if friction is None else f", target porosity reached at {friction:.3g} deg"
    print(f"{args.out}: {s.n} grains, porosity {ds.attrs['porosity']:.4f}, wall stresses "
          f"{', '.join(f'{v / 1e3:.2f}' for v in ds['wall_stress'].values)} kPa, "
          f"unbalanced {ds.attrs['unbalanced_force_ratio']:.4f}, coordination "
          f"{ds.attrs['coordination_number']:.3f}, {s.steps} steps, "
          f"{info['wall_seconds']:.1f} s ({attrs['compaction_method']}){core}{phi}")
    if smp.get("intruder"):  # the soil it gives the tip, ring by ring (`rootsweep soil`)
        from .analysis.soil_state import format_profile, packing_profile
        try:  # a diagnostic: the packing is written and complete whatever it says
            print(format_profile(*packing_profile(ds)))
        except ValueError as e:
            print(f"(no soil table: {e})")
    return 0


def _triaxial(args):
    import json

    import numba
    import xarray as xr
    from . import config as cfgmod
    from . import packing, store
    from .analysis.triaxial import angles
    from .dem.system import ConfigError, check_range
    if args.periodic:
        if args.config is None or args.packing is not None:
            raise ConfigError("triaxial --periodic compacts its own periodic sample: give "
                              "--config (a YAML file with a 'sample' section) and --grains, "
                              "not --packing")
        cfg = cfgmod.load(args.config)
    else:
        if args.packing is None:
            raise ConfigError("triaxial: give --packing (a compacted packing file), or "
                              "--periodic with --config and --grains")
        src = read_packing(args.packing)
        cfg = cfgmod.validate(json.loads(src.attrs["config"]))
    tri = cfg["sample"]["triaxial"]
    if args.inertial_number is not None:
        tri["inertial_number"] = check_range("--inertial-number", args.inertial_number,
                                             0, 0.01, lo_open=True)
    if args.max_strain is not None:
        tri["max_axial_strain"] = check_range("--max-strain", args.max_strain, 0, 0.5,
                                                  lo_open=True)
    if args.time_step is not None:
        tri["time_step"] = args.time_step
    if args.safety is not None:
        tri["safety"] = check_range("--safety", args.safety, 0, 1, lo_open=True)
    if args.periodic:
        s, sigma3, d50, extra = _periodic_sample(cfg, args, tri)
    else:
        s = packing.from_dataset(src)
        if tri["time_step"] is not None:
            s.set_time_step(tri["time_step"], tri["safety"])
        sigma3 = float(src.attrs["pressure_target"])
        d50 = float(src.attrs["D50"])
        extra = dict(boundary="rigid walls", packing=str(args.packing),
                     time_step=s.time_step, spectral_solves=int(s.spectral_state[3]),
                     porosity=float(src.attrs["porosity"]))
    bar = _progress_bar("triaxial")

    def progress(sy, rec):
        bar.update(sy.steps - bar.n)
        bar.set_postfix_str(f"axial strain {rec['axial_strain'][-1]:.4f}; s1 "
                            f"{rec['sigma1'][-1] / 1e3:.1f} kPa; s3 {rec['sigma3'][-1] / 1e3:.1f} kPa",
                            refresh=False)

    if args.periodic:
        from .scenes.periodic_triaxial import run_triaxial_periodic
        r = run_triaxial_periodic(s, sigma3, d50, tri["inertial_number"],
                                  tri["max_axial_strain"], tri["record_every"], progress)
    else:
        from .scenes.triaxial import run_triaxial
        r = run_triaxial(s, sigma3, d50, tri["inertial_number"], tri["max_axial_strain"],
                         tri["record_every"], progress)
    bar.close()
    rec = r["records"]
    ang = angles(rec)
    ds = xr.Dataset({
        "axial_strain": ("step", rec["axial_strain"], {"units": "1"}),
        "volumetric_strain": ("step", rec["volumetric_strain"],
                              {"units": "1", "long_name": "compression > 0"}),
        "sigma1": ("step", rec["sigma1"], {"units": "Pa"}),
        "sigma3": ("step", rec["sigma3"], {"units": "Pa"}),
    }, coords={"step": ("step", rec["steps"], {"units": "1"})})
    ds.attrs.update(store.provenance(cfg, numba.get_num_threads(), r["wall_seconds"],
                                     int(rec["steps"][-1]), s.n))
    ds.attrs.update(ang)
    ds.attrs.update(extra)
    ds.attrs.update(strain_rate=r["strain_rate"], inertial_number=r["inertial_number"],
                    dt=float(s.dt), safety=float(s.safety), grains=int(s.n),
                    paper_friction_angle_deg=38.1)
    store.write(ds, args.out)
    print(f"{args.out}: {extra['boundary']}, {s.n} grains, porosity {extra['porosity']:.4f}: "
          f"peak friction angle {ang['friction_angle_deg']:.2f} deg at axial strain "
          f"{ang['peak_axial_strain']:.4f}, critical state "
          f"{ang['critical_state_angle_deg']:.2f} +/- {ang['critical_state_sem_deg']:.2f} deg, "
          f"dilatancy {ang['dilatancy_angle_deg']:.2f} deg (paper: 38.1 deg); "
          f"{r['wall_seconds']:.1f} s")
    return 0


def _periodic_sample(cfg, args, tri):
    """Compact args.grains grains of the config's sample into a periodic cell."""
    from .dem.system import ConfigError
    from .scenes.periodic_triaxial import compact_periodic
    smp = cfg["sample"]
    if args.grains is None:
        raise ConfigError("triaxial --periodic: give --grains (number of grains, >= 8)")
    if args.seed is not None:
        smp["seed"] = args.seed
    bar = _progress_bar("periodic compaction")

    def progress(s, stage, sig, ub):
        bar.update(s.steps - bar.n)
        bar.set_postfix_str(f"{stage}; cell {sig.min() / 1e3:.1f}-{sig.max() / 1e3:.1f} kPa; "
                            f"porosity {s.porosity():.4f}; unbalanced {ub:.3g}",
                            refresh=False)

    s, info = compact_periodic(smp, args.grains, progress)
    bar.close()
    porosity = s.porosity()
    s.set_time_step(tri["safety"])  # the periodic cell has the Gershgorin step only
    return s, float(smp["pressure"]), float(smp["D50"]), dict(
        boundary="periodic", porosity=porosity, porosity_target=smp["porosity"],
        compaction_seconds=info["wall_seconds"], compaction_steps=int(s.steps),
        compaction_stages=json_stages(info["stages"]), time_step="gershgorin",
        seed=int(smp["seed"]), coordination_number=s.coordination_number())


def json_stages(stages):
    import json
    return json.dumps([[str(a), float(b), int(c), float(d)] for a, b, c, d in stages])


def _penetrate(args):
    import json

    import numba
    import numpy as np
    import xarray as xr
    from . import config as cfgmod
    from . import packing, store
    from .dem.system import ConfigError, check_range
    from .scenes.penetration import penetrate, stop_confirm, stop_rule, travel_limit
    check_range("--ratio", args.ratio, 0, None, lo_open=True)
    src = read_packing(args.packing)
    cfg = cfgmod.validate(json.loads(src.attrs["config"]))
    if args.config is not None:  # the run's own penetration section replaces the packing's
        cfg["penetration"] = cfgmod.load(args.config).get("penetration", {})
        cfg = cfgmod.validate(cfg)
    pen = cfg["penetration"]
    if args.mode is not None:
        pen["mode"] = args.mode
    if args.representation is not None:
        pen["representation"] = args.representation
    if args.velocity is not None:
        pen["velocity"] = check_range("--velocity", args.velocity, 0, 100, lo_open=True)
    if args.depth_fraction is not None:
        pen["depth_fraction"] = check_range("--depth-fraction", args.depth_fraction, 0, 1,
                                            lo_open=True, hi_open=True)
    check_range("--ratio", args.ratio, 0, None, lo_open=True)
    cfgmod.validate(cfg)
    it = cfg["sample"].get("intruder")
    if not it:
        raise ConfigError(f"{args.packing} was compacted without an intruder: set "
                          "sample.intruder.ratio and compact again")
    if abs(it["ratio"] - args.ratio) > 1e-9 * args.ratio:
        raise ConfigError(f"--ratio {args.ratio} differs from the packing's intruder "
                          f"(sample.intruder.ratio = {it['ratio']})")
    s = packing.from_dataset(src, max_overlap=pen["max_overlap"])
    d50 = float(src.attrs["D50"])
    from .dem.intruder import I_R, I_ZTIP
    z_tip = float(s.intr[I_ZTIP])
    depth = travel_limit(pen, 2.0 * float(s.intr[I_R]), d50, z_tip - s.walls.pos[4])
    rule, check_every = stop_rule(pen)
    # the soil the tip will travel through, before it moves: its porosity within 0.5 and
    # 1 D_root of the axis (the packing's porosity is the whole box's, wall zones included)
    from .dem.diagnostics import local_porosity
    from .dem.intruder import I_AX, I_AY
    soil = {}
    for name, frac in (("soil_porosity_ahead", 0.5), ("soil_porosity_near", 1.0)):
        n, err = local_porosity(s.pos, s.rad, s.walls.pos, (s.intr[I_AX], s.intr[I_AY]),
                                frac * 2.0 * float(s.intr[I_R]), z_tip - depth, z_tip)
        soil[name], soil[name + "_err"] = n, err
    # and its contact network there: contacts per grain and the rattlers (no contact), of the
    # grains within 1 D_root of the axis over the travel (analysis.soil_state)
    from .analysis.soil_state import contact_counts
    zc = contact_counts(s.pos, s.rad)
    near = (np.hypot(s.pos[:, 0] - s.intr[I_AX], s.pos[:, 1] - s.intr[I_AY]) <
            2.0 * float(s.intr[I_R])) & (s.pos[:, 2] >= z_tip - depth) & (s.pos[:, 2] < z_tip)
    soil["soil_coordination_near"] = float(zc[near].mean()) if near.any() else float("nan")
    soil["soil_rattlers_near"] = float(np.mean(zc[near] == 0)) if near.any() else float("nan")
    bar = _progress_bar(f"{pen['mode']} ratio {args.ratio:g}")

    def progress(sy, rec, total, done):
        bar.total = total
        bar.update(done - bar.n)
        bar.set_postfix_str(f"depth {rec['depth'][-1] * 1e3:.2f} mm; tip force "
                            f"{rec['tip_force'][-1]:.3g} N; shaft {rec['shaft_force'][-1]:.3g} N",
                            refresh=False)

    from .scenes.checkpoint import checkpoint_path, run_key
    ckpt = checkpoint_path(args.out)
    key = run_key(packing_config=str(src.attrs["config"]), packing_steps=int(src.attrs["steps"]),
                  packing_time=float(src.attrs["time"]), penetration=pen,
                  ratio=float(args.ratio), depth=float(depth))
    r = penetrate(s, d50, pen["mode"], pen["velocity"], depth, pen["record_every"],
                  pen["walls"], float(src.attrs["pressure_target"]), progress,
                  pen["representation"], pen["chain_spacing"], pen["safety"],
                  pen["density_scale"], pen["inertial_bound"], pen["active_zone"],
                  stop_rule=rule, check_every=check_every, time_step=pen["time_step"],
                  stop_confirm=stop_confirm(pen, 2.0 * float(s.intr[I_R]), d50),
                  checkpoint=ckpt, checkpoint_every=pen["checkpoint_every"],
                  checkpoint_key=key, sector=cfg["sample"].get("sector", "full"))
    bar.close()
    s = r["system"]
    if r["resumed"]:
        print(f"resumed from the checkpoint {ckpt}")
    rec = r["records"]
    nt = len(rec["time"])
    ds = xr.Dataset({
        "depth": ("time", rec["depth"], {"units": "m"}),
        "tip_force": ("time", rec["tip_force"], {"units": "N", "long_name":
                      "axial force of the grains on the tip, mean over the record interval"}),
        "shaft_force": ("time", rec["shaft_force"], {"units": "N"}),
        "pressure": ("time", r["pressure"], {"units": "Pa", "long_name":
                     "growth: tip force / area; push: (tip + shaft) / area (a quarter "
                     "chamber: its forces over a quarter of the area)"}),
        "tip_pressure": ("time", r["tip_pressure"], {"units": "Pa"}),
        "total_pressure": ("time", r["total_pressure"], {"units": "Pa"}),
        "tip_contacts": ("time", rec["tip_contacts"], {"units": "1"}),
        "shaft_contacts": ("time", rec["shaft_contacts"], {"units": "1"}),
        "kinetic_energy": ("time", rec["kinetic_energy"], {"units": "J"}),
        "max_overlap": ("time", rec["max_overlap"], {"units": "1",
                        "long_name": "largest overlap in the last step / the smaller radius (grain-grain, chain) or the grain radius (rigid surfaces)"}),
        "wall_stress": (("time", "wall"), rec["wall_stress"], {"units": "Pa"}),
        "wall_position": (("time", "wall"), rec["wall_position"], {"units": "m", "long_name":
                          "wall position at the record (servo walls move; rigid ones do not)"}),
        "frozen_fraction": ("time", rec["frozen_fraction"], {"units": "1", "long_name":
                            "fraction of the grains frozen (active zone) at the record"}),
        "tip_contact_force": ("contact", r["tip_contact_force"], {"units": "N"}),
        "tip_contact_record": ("contact", r["tip_contact_record"], {"units": "1",
                               "long_name": "index along time of the record"}),
    }, coords={"time": ("time", rec["time"], {"units": "s"}),
               "wall": ("wall", list(src["wall"].values), {"units": "1"})})
    ds.attrs.update(store.provenance(cfg, numba.get_num_threads(), r["wall_seconds"],
                                     r["steps"], s.n))
    ds.attrs.update(
        mode=pen["mode"], ratio=float(args.ratio), D_root=r["d_root"], D50=d50,
        D_chamber=float(src.attrs.get("D_chamber", s.walls.pos[1] - s.walls.pos[0])),
        velocity=pen["velocity"], representation=pen["representation"], particles=s.n,
        H_chamber=float(src.attrs.get("H_chamber", s.walls.pos[5] - s.walls.pos[4])),
        seed=int(cfg["sample"]["seed"]),
        stop_reason=r["stop_reason"], max_travel=r["max_travel"],
        stop_first_pass=r["stop_first_pass"],
        stop_confirm=stop_confirm(pen, r["d_root"], d50),
        tip_start_gap=r["tip_start_gap"],
        particle_steps_per_s=r["particle_steps_per_s"], inertial_number=r["inertial_number"],
        dt=s.dt, walls=pen["walls"], sector=r["sector"], chain_spacing=pen["chain_spacing"],
        safety=r["safety"], time_step=s.time_step, density_scale=r["density_scale"],
        active_zone=int(r["active_zone"]), mean_frozen_fraction=r["mean_frozen_fraction"],
        refinement=int(bool(cfg["sample"].get("refinement"))), packing=str(args.packing), records=nt)
    ds.attrs.update(packing.packing_state(src.attrs))
    ds.attrs.update(soil)
    store.write(ds, args.out)
    ckpt.unlink(missing_ok=True)  # the run is complete: its checkpoint is spent
    p = r["pressure"]
    tail = p[-max(1, len(p) // 5):]
    print(f"{args.out}: {pen['mode']} at D_root/D50 = {args.ratio:g}: travelled "
          f"{rec['depth'][-1] / r['d_root']:.3g} D_root ({rec['depth'][-1] / d50:.3g} D50), "
          f"stopped: {r['stop_reason']}; pressure over the last fifth of the travel "
          f"{tail.mean() / 1e6:.4g} MPa (raw; the steady verdict is the analysis'); "
          f"{r['steps']} steps, {r['wall_seconds']:.1f} s, "
          f"{r['particle_steps_per_s']:.3g} particle-steps/s, inertial number "
          f"{r['inertial_number']:.2g}; soil ahead of the tip (within 0.5 / 1 D_root of the "
          f"axis) at porosity {soil['soil_porosity_ahead']:.4f} / "
          f"{soil['soil_porosity_near']:.4f} +/- {soil['soil_porosity_near_err']:.4f}, "
          f"coordination {soil['soil_coordination_near']:.2f}, rattlers "
          f"{100 * soil['soil_rattlers_near']:.1f} % (within 1 D_root)")
    return 0


def _estimate(args):
    import yaml
    from .estimate import estimate
    with open(args.config) as f:
        cfg = yaml.safe_load(f)
    if args.chamber_scale != 1.0:
        # the profile's chambers, every one enlarged by the factor (towards the paper's)
        c = cfg["chamber"]
        c["per_root"] *= args.chamber_scale
        c["per_d50"] *= args.chamber_scale
        cfg["sensitivity"]["chamber_per_root"] = [k * args.chamber_scale for k in
                                                 cfg["sensitivity"]["chamber_per_root"]]
    rows = estimate(cfg, args.rate, levers=args.levers)
    total = 0.0
    by_stage = {}
    print(f"| stage | case | grains | core-hours |\n|---|---|---|---|")
    for stage, what, n, ch in rows:
        print(f"| {stage} | {what} | {n:,.0f} | {ch:,.1f} |")
        by_stage[stage] = by_stage.get(stage, 0.0) + ch
        total += ch
    for stage, ch in by_stage.items():
        print(f"| **{stage}** | all | | **{ch:,.1f}** |")
    print(f"| **total** | | | **{total:,.1f}** |")
    return 0


def _rings_arg(text):
    try:
        edges = tuple(float(x) for x in text.split(","))
    except ValueError:
        edges = ()
    if len(edges) < 2 or edges[0] < 0 or any(b <= a for a, b in zip(edges[:-1], edges[1:])) \
            or not all(map(math.isfinite, edges)):
        raise argparse.ArgumentTypeError(
            f"--rings {text!r}: two or more comma-separated ring edges in D_root, rising "
            f"from >= 0 (e.g. 0,0.5,1,2)")
    return edges


def _soil(args):
    from .analysis.soil_state import format_profile, packing_profile
    from .dem.system import ConfigError
    ds = read_packing(args.packing)
    try:
        rings, info = packing_profile(ds, args.rings, args.depth, args.samples)
    except ValueError as e:
        raise ConfigError(f"--packing {args.packing}: {e}") from None
    print(format_profile(rings, info))
    return 0


def build_parser():
    p = argparse.ArgumentParser(prog="rootsweep", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)
    b = sub.add_parser("bench", help="throughput of the DEM core on a dense packing at 100 kPa")
    b.add_argument("--particles", type=_arg("particles", int, 2, 50_000_000), default=20000)
    b.add_argument("--steps", type=_arg("steps", int, 1), default=500)
    b.add_argument("--threads", type=_arg("threads", int, 1, os.cpu_count() or 1),
                   default=None, help="Numba threads (default: NUMBA_NUM_THREADS or all cores)")
    b.add_argument("--seed", type=_arg("seed", int, 0), default=0)
    b.add_argument("--repeat", type=_arg("repeat", int, 1, 100), default=3,
                   help="time the S steps this many times in a row, report the fastest")
    b.add_argument("--json", action="store_true", help="one line of JSON")
    b.add_argument("--eta-r", type=_arg("eta-r", float, 0), default=None,
                   help="rolling coefficient of the run (0: no rolling spring needed)")
    b.add_argument("--free-top", action="store_true",
                   help="lift the top wall out of reach (a free surface: no grain touches it)")
    b.add_argument("--no-switches", action="store_true",
                   help="compute the rolling kernel and every wall even where the scene "
                        "does not need them (the reference for the physics switches)")
    b.set_defaults(func=_bench)
    c = sub.add_parser("compact", help="loose cloud -> isotropic compaction -> packing HDF5")
    c.add_argument("--config", required=True, help="YAML config with a 'sample' section")
    c.add_argument("--out", required=True, help="packing file to write (.h5)")
    c.set_defaults(func=_compact)
    t = sub.add_parser("triaxial", help="drained triaxial compression of a packing, or "
                                        "(--periodic) of a periodic cell it compacts itself")
    t.add_argument("--packing", default=None, help="packing file (rigid-wall box)")
    t.add_argument("--periodic", action="store_true",
                   help="no walls: compact --grains grains of --config's sample into a "
                        "periodic cell, then shear it (lateral stresses servo-held)")
    t.add_argument("--config", default=None, help="with --periodic: YAML with 'sample'")
    t.add_argument("--grains", type=_arg("grains", int, 8, 10_000_000), default=None)
    t.add_argument("--seed", type=_arg("seed", int, 0), default=None,
                   help="with --periodic: sample.seed of the cloud")
    t.add_argument("--out", required=True)
    t.add_argument("--inertial-number", type=float, default=None)
    t.add_argument("--max-strain", type=float, default=None)
    t.add_argument("--time-step", choices=["gershgorin", "spectral"], default=None,
                   help="dt = --safety x this kind of critical step (default: the packing's dt)")
    t.add_argument("--safety", type=float, default=None,
                   help="with --time-step (default sample.triaxial.safety, 0.8)")
    t.set_defaults(func=_triaxial)
    q = sub.add_parser("penetrate", help="drive the intruder into a packing (growth or push)")
    q.add_argument("--packing", required=True, help="packing compacted around the intruder")
    q.add_argument("--mode", choices=["growth", "push"], default=None)
    q.add_argument("--ratio", type=float, required=True, help="D_root / D50")
    q.add_argument("--velocity", type=float, default=None, help="tip velocity [m/s]")
    q.add_argument("--depth-fraction", type=float, default=None)
    q.add_argument("--representation", choices=["analytic", "sphere_chain"], default=None)
    q.add_argument("--config", default=None,
                   help="YAML whose 'penetration' section replaces the packing's")
    q.add_argument("--out", required=True)
    q.set_defaults(func=_penetrate)
    o = sub.add_parser("soil", help="the soil a packing gives the intruder: porosity, "
                                    "coordination and rattlers in rings about its axis")
    o.add_argument("--packing", required=True, help="packing compacted around the intruder")
    o.add_argument("--rings", type=_rings_arg, default=(0.0, 0.5, 1.0, 2.0, 4.0, 8.0),
                   help="ring edges in D_root, rising from >= 0 (default 0,0.5,1,2,4,8)")
    o.add_argument("--depth", type=_arg("depth", float, 0, lo_open=True), default=5.0,
                   help="D_root of soil below the tip (default 5; 1 D_root kept above the base)")
    o.add_argument("--samples", type=_arg("samples", int, 1000, 10_000_000), default=200_000,
                   help="Monte Carlo points per ring")
    o.set_defaults(func=_soil)
    e = sub.add_parser("estimate", help="core-hours of a workflow profile from measured throughput")
    e.add_argument("--config", required=True, help="workflow config (config/paper.yaml)")
    e.add_argument("--rate", type=float, default=2.0e6,
                   help="particle-steps per core-second (default 2.0e6, measured)")
    e.add_argument("--levers", action="store_true",
                   help="with the profile's particle refinement and active zone "
                        "(speed_vs_error.refinement / active_zone)")
    e.add_argument("--chamber-scale", type=_arg("chamber-scale", float, 0, lo_open=True), default=1.0,
                   help="multiply every chamber of the profile by this factor")
    e.set_defaults(func=_estimate)
    return p


def _check_out(out):
    """--out must name a file that can be written: refused before any compute."""
    from pathlib import Path

    from .dem.system import ConfigError
    p = Path(out)
    if p.is_dir():
        raise ConfigError(f"--out {out} is a directory: give a file name (e.g. {p / 'out.h5'})")
    parent = p.parent if str(p.parent) else Path(".")
    if parent.exists() and not parent.is_dir():
        raise ConfigError(f"--out {out}: {parent} is not a directory")


PACKING_VARS = ("position", "radius", "internal_order", "wall_position", "intruder")


def read_packing(path):
    """A packing file (rootsweep compact) as a Dataset, or a ConfigError naming the file and
    what is wrong with it: missing, not HDF5 / truncated, or another kind of result."""
    from pathlib import Path

    from . import store
    from .dem.system import ConfigError
    if not Path(path).is_file():
        raise ConfigError(f"--packing {path}: no such file (make one with rootsweep compact)")
    try:
        ds = store.read(path)
    except Exception as e:  # h5py / netCDF raise OSError, ValueError, KeyError...
        raise ConfigError(f"--packing {path}: not a readable HDF5 result file (truncated or "
                          f"not HDF5: {type(e).__name__})") from None
    missing = [v for v in PACKING_VARS if v not in ds.variables]
    if missing:
        kind = ds.attrs.get("kind") or ("a triaxial result" if "sigma1" in ds.variables else
                                        "a penetration run" if "tip_force" in ds.variables
                                        else "another result")
        raise ConfigError(f"--packing {path} is not a packing file ({kind}; it lacks "
                          f"{', '.join(missing)}): give a file written by rootsweep compact")
    return ds


def main(argv=None):
    from .dem.system import ConfigError, InstabilityError
    args = build_parser().parse_args(argv)
    try:
        if getattr(args, "out", None):
            _check_out(args.out)
        return args.func(args)
    except ConfigError as e:
        print(f"rootsweep {args.command}: invalid input: {e}", file=sys.stderr)
        return 2
    except InstabilityError as e:
        print(f"rootsweep {args.command}: numerical instability: {e}", file=sys.stderr)
        return 3


if __name__ == "__main__":
    sys.exit(main())
