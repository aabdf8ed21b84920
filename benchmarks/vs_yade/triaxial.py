"""Time to solution against Yade 2023.02a: one drained triaxial test to 12 % axial strain on
the same packing, in one run (issue 14).

    .venv/bin/python benchmarks/vs_yade/triaxial.py PACKING.h5 [--threads 2]
        [--rootsweep packing gershgorin:0.5 spectral:0.8] [--yade-safety 0.5]

Both codes start from the exported state (rs_side.py export: positions, radii, six walls,
zero velocities, no springs) and run the same protocol: x and y walls servo-held at the
packing's pressure, z walls closing at the strain rate of inertial number 1e-3, records
every 500 steps.  rootsweep runs once per time-step choice given ('packing': the packing's
dt; 'gershgorin:S' / 'spectral:S': S x that critical step, spectral followed through the
run), Yade at S x its P-wave step.  Friction angles from the same functions for
both: the peak of sigma1/sigma3 with each stress a five-record running mean, the package's
estimator (scenes/triaxial.friction_angle: peak of the running mean of the ratio), and at
large strain the ratio of the mean stresses over the last sixth of the strain (10-12 %).  Prints a
markdown table; writes results/triaxial.json with every record.
"""

import argparse
import json
import math
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from driver import loadavg, rs, yade  # noqa: E402


def _phi(r):
    return math.degrees(math.asin((r - 1) / (r + 1)))


def angles(rec, tail=1 / 6, window=5):
    """(peak phi of the package's estimator, its strain, peak phi from running means of
    sigma1 and sigma3 taken apart, phi at large strain from the mean stresses of the last
    `tail` of the strain). Yade's wall stresses are instantaneous and its servo lets sigma3
    swing by +/- 20 %, so the ratio of the two noisy series peaks on noise; averaging each
    stress before the ratio is the estimator that both codes' records support."""
    from rootsweep.scenes.triaxial import friction_angle
    s1, s3 = np.asarray(rec["sigma1"]), np.asarray(rec["sigma3"])
    peak, k = friction_angle(s1, s3)
    box = np.ones(window) / window
    m1, m3 = np.convolve(s1, box, "valid"), np.convolve(s3, box, "valid")
    eps = np.asarray(rec["axial_strain"])
    late = eps >= eps[-1] * (1 - tail)
    return (peak, float(eps[k]), _phi(float(np.max(m1 / m3))),
            _phi(float(np.mean(s1[late]) / np.mean(s3[late]))), float(np.std(s3) / np.mean(s3)))


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("packing")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rootsweep", nargs="+", default=["packing", "gershgorin:0.5",
                                                        "spectral:0.8"])
    ap.add_argument("--yade-safety", type=float, default=0.5)
    ap.add_argument("--max-strain", type=float, default=0.12)
    ap.add_argument("--every", type=int, default=500)
    ap.add_argument("--out", default=str(HERE / "results" / "triaxial.json"))
    a = ap.parse_args()
    work = Path(tempfile.mkdtemp(prefix="vs_yade_triax_"))
    npz = work / "packing.npz"
    rs(["export", a.packing, npz], 1, work / "export.log")
    runs = []
    print(f"load before: {loadavg()}", flush=True)
    out = work / "yade.json"
    yade(["triaxial", npz, out, a.yade_safety, a.max_strain, a.every, 1e-3], a.threads,
         work / "yade.log")
    y = json.load(open(out))
    runs.append(dict(code=f"Yade {y['version']}", step=f"{a.yade_safety:g} x P-wave",
                     dt=y["dt"], steps=y["steps"], wall_s=y["wall_s"], loadavg=y["loadavg"],
                     pre_steps=y["pre_steps"], records=y["records"]))
    print(f"Yade: {y['pre_steps']} untimed steps to bring its walls to sigma3", flush=True)
    for spec in a.rootsweep:
        kind, _, safety = spec.partition(":")
        out = work / f"rs_{kind}_{safety}.json"
        rs(["triaxial", npz, out, kind, safety or 0.5, a.max_strain, a.every], a.threads,
           work / f"rs_{kind}.log")
        r = json.load(open(out))
        label = "packing's dt" if kind == "packing" else f"{safety} x {kind}"
        runs.append(dict(code=f"rootsweep {r['version']}", step=label, dt=r["dt_start"],
                         dt_end=r["dt_end"], steps=r["steps"], wall_s=r["wall_s"],
                         loadavg=r["loadavg"], spectral_solves=r["spectral_solves"],
                         records=r["records"]))
    z = np.load(npz)
    print(f"\n{len(z['rad'])} grains, {a.threads} threads, {os.cpu_count()} cores; "
          f"triaxial to {a.max_strain:.1%} axial strain\n")
    print("| code | time step | dt [s] | steps | wall [s] | Yade / this | peak phi, ratio "
          "of running means [deg] | peak phi, running mean of the ratio [deg] (at strain) | "
          "phi at 10-12 % [deg] | sigma3 std / mean |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    t_yade = runs[0]["wall_s"]
    for r in runs:
        peak, at, peak_means, late, s3cv = angles(r["records"])
        r.update(phi_peak_deg=peak, peak_strain=at, phi_peak_means_deg=peak_means,
                 phi_late_deg=late, sigma3_cv=s3cv)
        dt = f"{r['dt']:.3g}" + (f" - {r['dt_end']:.3g}" if r.get("dt_end", r["dt"]) != r["dt"]
                                 else "")
        print(f"| {r['code']} | {r['step']} | {dt} | {r['steps']:,} | {r['wall_s']:.1f} | "
              f"{t_yade / r['wall_s']:.2f} | {peak_means:.2f} | {peak:.2f} ({at:.3f}) | "
              f"{late:.2f} | {s3cv:.3f} |")
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    json.dump(dict(packing=str(Path(a.packing).resolve()), threads=a.threads,
                   cores=os.cpu_count(), runs=runs), open(a.out, "w"), indent=1)
    print(f"\n{a.out}; logs in {work}")


if __name__ == "__main__":
    main()
