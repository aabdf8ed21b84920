"""Boundary types at one ratio: a long growth (or push) run in a tall chamber, rigid walls
against constant-stress side walls, the pressure printed every 0.1 D_root of travel.

    python benchmarks/boundary/run.py RATIO WIDTH_PER_ROOT TRAVEL_ROOT MARGIN_ROOT WALLS [MODE]

e.g. `python benchmarks/boundary/run.py 6.8 1.8 3.0 1.5 fixed,lateral_servo` (README,
"Steady state you can trust"): compacts the packing once (kept as
benchmarks/boundary/pack_*.h5), then runs each wall type from it and writes the series
to benchmarks/boundary/run_*.npz. Not part of the workflow: an experiment to size it.
"""
import json
import math
import os
import sys
import time

import numpy as np

from rootsweep import config as cfgmod
from rootsweep import packing, store
from rootsweep.scenes.penetration import penetrate
from rootsweep.scenes.sample import compact

HERE = os.path.dirname(os.path.abspath(__file__))


def main(argv):
    ratio, wroot, travel, margin = (float(a) for a in argv[:4])
    walls_list = argv[4].split(",")
    mode = argv[5] if len(argv) > 5 else "growth"
    d50 = 1e-3
    droot = ratio * d50
    width = max(wroot * droot, 10 * d50)
    below = (travel + margin) * droot
    height = 0.5 * width + max(0.5 * width, below)
    tag = f"r{ratio:g}_w{wroot:g}_t{travel:g}_m{margin:g}"
    pk = os.path.join(HERE, f"pack_{tag}.h5")
    if not os.path.exists(pk):
        cfg = cfgmod.validate({"sample": {
            "D50": d50, "D_chamber": width, "H_chamber": height, "porosity": 0.41,
            "porosity_tol": 0.03,
            "intruder": {"ratio": ratio, "tip_height": max(0.5 * width, below)}}})
        t0 = time.time()
        s, _ = compact(cfg["sample"])
        print(f"compacted {s.n} grains in {time.time() - t0:.0f} s", flush=True)
        store.write(packing.to_dataset(s, {"D50": d50, "D_chamber": width,
                                           "config": json.dumps(cfg),
                                           "pressure_target": 1e5}), pk)
    area = math.pi * droot ** 2 / 4
    for walls in walls_list:
        s = packing.from_dataset(store.read(pk), max_overlap=0.9)
        gap = float(s.intr[3] - s.walls.pos[4])
        depth = min(travel * droot, gap - 0.3 * droot)
        marks = [0]
        t0 = time.time()

        def progress(sy, rec, total, done):
            if rec["depth"][-1] >= marks[0] * 0.1 * droot:
                marks[0] += 1
                tip = np.mean(rec["tip_force"][-20:]) / area
                side = np.mean(rec["wall_stress"][-1][:4])
                print(f"{walls} {mode}: depth {rec['depth'][-1] / droot:.2f} D_root, tip "
                      f"{tip / 1e6:.2f} MPa, side walls {side / 1e3:.0f} kPa, overlap "
                      f"{rec['max_overlap'][-1]:.2f}, {time.time() - t0:.0f} s", flush=True)

        r = penetrate(s, d50, mode, 1.0, depth, 100, walls, 1e5, progress, safety=0.5)
        rec = r["records"]
        np.savez(os.path.join(HERE, f"run_{tag}_{walls}_{mode}.npz"), depth=rec["depth"],
                 tip=rec["tip_force"], shaft=rec["shaft_force"], ovl=rec["max_overlap"],
                 ws=rec["wall_stress"])
        print(f"{walls}: {s.n} grains, {r['steps']} steps, {r['wall_seconds']:.0f} s")


if __name__ == "__main__":
    main(sys.argv[1:])
