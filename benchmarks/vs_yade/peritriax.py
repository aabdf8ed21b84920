"""The periodic triaxial test against Yade 2023.02a on the same grains (issue 13).

    .venv/bin/python benchmarks/vs_yade/peritriax.py [--grains 1000] [--porosity 0.39]
        [--seed 0] [--max-strain 0.2] [--threads 2] [--safety 0.5]

rootsweep compacts a periodic cell (rs_side.py peri-export: the default profile's sample at
this porosity) and exports it; both codes then start from that state (positions, radii,
cell; zero velocities, no springs), bring the three sides to sigma3 (untimed) and shear it:
x and y held at sigma3, z shortened at I = 1e-3 (Yade: PeriTriaxController, dt = safety x
its P-wave step; rootsweep: the cell servo, dt = safety x the Gershgorin step). Angles from
the package's estimators (analysis/triaxial.py). Prints a markdown table; writes
results/peritriax.json with every record.
"""

import argparse
import json
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from driver import rs, yade  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--grains", type=int, default=1000)
    ap.add_argument("--porosity", type=float, default=0.39)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--max-strain", type=float, default=0.2)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--safety", type=float, default=0.5)
    ap.add_argument("--every", type=int, default=500)
    ap.add_argument("--out", default=str(HERE / "results" / "peritriax.json"))
    a = ap.parse_args()
    from rootsweep.analysis.triaxial import angles
    work = Path(tempfile.mkdtemp(prefix="vs_yade_peri_"))
    npz = work / "cell.npz"
    rs(["peri-export", a.grains, a.porosity, a.seed, npz], a.threads, work / "export.log")
    runs = []
    out = work / "yade.json"
    yade(["peritriax", npz, out, a.safety, a.max_strain, a.every, 1e-3], a.threads,
         work / "yade.log")
    y = json.load(open(out))
    runs.append(dict(code=f"Yade {y['version']}", step=f"{a.safety:g} x P-wave", dt=y["dt"],
                     steps=y["steps"], wall_s=y["wall_s"], pre_steps=y["pre_steps"],
                     records=y["records"]))
    out = work / "rs.json"
    rs(["peritriax", npz, out, a.safety, a.max_strain, a.every], a.threads, work / "rs.log")
    r = json.load(open(out))
    runs.append(dict(code=f"rootsweep {r['version']}", step=f"{a.safety:g} x Gershgorin",
                     dt=r["dt_start"], steps=r["steps"], wall_s=r["wall_s"],
                     pre_steps=r["pre_steps"], records=r["records"]))
    z = np.load(npz)
    print(f"\n{len(z['rad'])} grains, porosity {float(z['porosity']):.4f}, periodic cell; "
          f"{a.threads} threads, {os.cpu_count()} cores; to {a.max_strain:.0%} axial strain\n")
    print("| code | time step | dt [s] | steps | wall [s] | peak phi [deg] (at strain) | "
          "critical state, 15-20 % [deg] | max dilatancy [deg] | sigma3 std / mean |")
    print("|---|---|---|---|---|---|---|---|---|")
    for run in runs:
        rec = {k: np.asarray(v) for k, v in run["records"].items()}
        ang = angles(rec)
        s3 = rec["sigma3"][len(rec["sigma3"]) // 10:]
        run.update(ang, sigma3_cv=float(np.std(s3) / np.mean(s3)))
        print(f"| {run['code']} | {run['step']} | {run['dt']:.3g} | {run['steps']:,} | "
              f"{run['wall_s']:.1f} | {ang['friction_angle_deg']:.2f} "
              f"({ang['peak_axial_strain']:.3f}) | {ang['critical_state_angle_deg']:.2f} +/- "
              f"{ang['critical_state_sem_deg']:.2f} | {ang['dilatancy_angle_deg']:.2f} | "
              f"{run['sigma3_cv']:.3f} |")
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    json.dump(dict(grains=a.grains, porosity=float(z["porosity"]), seed=a.seed,
                   threads=a.threads, cores=os.cpu_count(), runs=runs), open(a.out, "w"),
              indent=1, default=float)
    print(f"\n{a.out}; logs in {work}")


if __name__ == "__main__":
    main()
