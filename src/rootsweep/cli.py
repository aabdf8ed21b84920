"""The ``rootsweep`` command line."""

import argparse
import os
import sys


def _positive_int(name, lo=1, hi=None):
    def parse(text):
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"--{name} must be an integer, got {text!r}")
        if v < lo or (hi is not None and v > hi):
            rng = f"[{lo}, {hi}]" if hi is not None else f">= {lo}"
            raise argparse.ArgumentTypeError(f"--{name} = {v} is outside the allowed range {rng}")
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
                  progress=progress)
    print(format_json(r) if args.json else format_text(r))
    return 0


def _progress_bar(desc, total=None):
    from tqdm import tqdm
    return tqdm(desc=desc, total=total, unit="step", unit_scale=True, file=sys.stderr,
                mininterval=1.0, disable=None)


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
                            f"porosity {dg.porosity(s):.4f}; unbalanced {ub:.3g}")

    s, info = compact(smp, progress)
    bar.close()
    attrs = store.provenance(cfg, numba.get_num_threads(), info["wall_seconds"], s.steps, s.n)
    attrs["compaction_stages"] = info["stages"]
    attrs["porosity_target"] = smp["porosity"]
    attrs["pressure_target"] = smp["pressure"]
    attrs["D50"] = smp["D50"]
    ds = packing.to_dataset(s, attrs)
    store.write(ds, args.out)
    print(f"{args.out}: {s.n} grains, porosity {ds.attrs['porosity']:.4f}, wall stresses "
          f"{', '.join(f'{v / 1e3:.2f}' for v in ds['wall_stress'].values)} kPa, "
          f"unbalanced {ds.attrs['unbalanced_force_ratio']:.4f}, coordination "
          f"{ds.attrs['coordination_number']:.3f}, {s.steps} steps, "
          f"{info['wall_seconds']:.1f} s")
    return 0


def _triaxial(args):
    import json

    import numba
    import xarray as xr
    from . import config as cfgmod
    from . import packing, store
    from .scenes.triaxial import run_triaxial
    src = store.read(args.packing)
    cfg = cfgmod.validate(json.loads(src.attrs["config"]))
    tri = cfg["sample"]["triaxial"]
    if args.inertial_number is not None:
        tri["inertial_number"] = cfgmod.check_number("--inertial-number", args.inertial_number,
                                                     0, 0.01)
    if args.max_strain is not None:
        tri["max_axial_strain"] = cfgmod.check_number("--max-strain", args.max_strain, 0, 0.5)
    s = packing.from_dataset(src)
    sigma3 = float(src.attrs["pressure_target"])
    bar = _progress_bar("triaxial")

    def progress(sy, rec):
        bar.update(sy.steps - bar.n)
        bar.set_postfix_str(f"axial strain {rec['axial_strain'][-1]:.4f}; s1 "
                            f"{rec['sigma1'][-1] / 1e3:.1f} kPa; s3 {rec['sigma3'][-1] / 1e3:.1f} kPa")

    r = run_triaxial(s, sigma3, float(src.attrs["D50"]), tri["inertial_number"],
                     tri["max_axial_strain"], tri["record_every"], progress)
    bar.close()
    rec = r["records"]
    ds = xr.Dataset({
        "axial_strain": ("step", rec["axial_strain"], {"units": "1"}),
        "volumetric_strain": ("step", rec["volumetric_strain"],
                              {"units": "1", "long_name": "compression > 0"}),
        "sigma1": ("step", rec["sigma1"], {"units": "Pa"}),
        "sigma3": ("step", rec["sigma3"], {"units": "Pa"}),
    }, coords={"step": ("step", rec["steps"], {"units": "1"})})
    ds.attrs.update(store.provenance(cfg, numba.get_num_threads(), r["wall_seconds"],
                                     int(rec["steps"][-1]), s.n))
    ds.attrs.update(friction_angle_deg=r["friction_angle_deg"],
                    peak_axial_strain=r["peak_axial_strain"], strain_rate=r["strain_rate"],
                    inertial_number=r["inertial_number"], packing=str(args.packing),
                    paper_friction_angle_deg=38.1)
    store.write(ds, args.out)
    print(f"{args.out}: peak friction angle {r['friction_angle_deg']:.2f} deg at axial strain "
          f"{r['peak_axial_strain']:.4f} (paper: 38.1 deg); {s.n} grains, "
          f"{r['wall_seconds']:.1f} s")
    return 0


def build_parser():
    p = argparse.ArgumentParser(prog="rootsweep", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)
    b = sub.add_parser("bench", help="throughput of the DEM core on a dense packing at 100 kPa")
    b.add_argument("--particles", type=_positive_int("particles", 2, 50_000_000), default=20000)
    b.add_argument("--steps", type=_positive_int("steps", 1), default=500)
    b.add_argument("--threads", type=_positive_int("threads", 1, os.cpu_count() or 1),
                   default=None, help="Numba threads (default: NUMBA_NUM_THREADS or all cores)")
    b.add_argument("--seed", type=_positive_int("seed", 0), default=0)
    b.add_argument("--json", action="store_true", help="one line of JSON")
    b.set_defaults(func=_bench)
    c = sub.add_parser("compact", help="loose cloud -> isotropic compaction -> packing HDF5")
    c.add_argument("--config", required=True, help="YAML config with a 'sample' section")
    c.add_argument("--out", required=True, help="packing file to write (.h5)")
    c.set_defaults(func=_compact)
    t = sub.add_parser("triaxial", help="drained triaxial compression of a packing")
    t.add_argument("--packing", required=True)
    t.add_argument("--out", required=True)
    t.add_argument("--inertial-number", type=float, default=None)
    t.add_argument("--max-strain", type=float, default=None)
    t.set_defaults(func=_triaxial)
    return p


def main(argv=None):
    from .dem.system import ConfigError, InstabilityError
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ConfigError as e:
        print(f"rootsweep {args.command}: invalid input: {e}", file=sys.stderr)
        return 2
    except InstabilityError as e:
        print(f"rootsweep {args.command}: numerical instability: {e}", file=sys.stderr)
        return 3


if __name__ == "__main__":
    sys.exit(main())
