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
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
