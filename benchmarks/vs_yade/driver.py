"""rootsweep against Yade 2023.02a on the same packings, in one run (see README.md).

Called by run.sh with the project's Python. Builds (once) and caches the packings in
work/, exports them to npz, runs every scene in both codes (each in its own process, at
the thread count asked), prints the tables and writes results/vs_yade.json and
results/throughput.tsv.
"""

import argparse
import datetime as dt
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
WORK = HERE / "work"
RESULTS = HERE / "results"
PY = sys.executable


def loadavg():
    with open("/proc/loadavg") as f:
        return " ".join(f.read().split()[:3])


def sh(cmd, log, env=None, cwd=HERE):
    """Run a command, output to a log file; raise with the log's tail on failure."""
    e = dict(os.environ)
    e.update(env or {})
    t0 = time.perf_counter()
    with open(log, "w") as f:
        p = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, env=e, cwd=cwd)
    if p.returncode != 0:
        tail = Path(log).read_text()[-3000:]
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed ({p.returncode}):\n{tail}")
    return time.perf_counter() - t0


RS_ENV = {}  # PYTHONPATH of --rootsweep-src, if given


def rs(args, threads, log):
    return sh([PY, str(HERE / "rs_side.py"), *map(str, args)], log,
              env={"NUMBA_NUM_THREADS": str(threads), **RS_ENV})


def yade(args, threads, log):
    return sh(["yade", f"-j{threads}", "-n", "-x", str(HERE / "yade_side.py"),
               *map(str, args)], log)


def packings(n_bench, given):
    """work/plain.h5, work/intruder.h5 (rootsweep compact, or the packing files given) and
    work/bench<N>.h5 (the `rootsweep bench` packing), each built only if absent; exported
    to npz."""
    WORK.mkdir(exist_ok=True)
    built = {}
    for name in ("plain", "intruder"):
        h5 = WORK / f"{name}.h5"
        if given.get(name):
            src = Path(given[name]).resolve()
            if not h5.exists() or h5.resolve() != src:
                if h5.exists() or h5.is_symlink():
                    h5.unlink()
                h5.symlink_to(src)
        elif h5.is_symlink():
            h5.unlink()
        if not h5.exists():
            print(f"building {h5.name}: rootsweep compact --config {name}.yaml (minutes)",
                  flush=True)
            built[name] = sh([PY, "-m", "rootsweep.cli", "compact", "--config",
                              str(HERE / f"{name}.yaml"), "--out", str(h5)],
                             WORK / f"compact_{name}.log",
                             env={"NUMBA_NUM_THREADS": "2", **RS_ENV})
    h5 = WORK / f"bench{n_bench}.h5"
    if not h5.exists():
        print(f"building {h5.name} from `rootsweep bench --particles {n_bench}`'s cache "
              f"(built first if absent: minutes)", flush=True)
        built["bench"] = rs(["bench-h5", n_bench, h5], 2, WORK / "bench_h5.log")
    for name in ("plain", "intruder", f"bench{n_bench}"):
        h5, npz = WORK / f"{name}.h5", WORK / f"{name}.npz"
        stale = not npz.exists() or npz.stat().st_mtime < h5.stat().st_mtime
        if not stale:
            with np.load(npz) as z:
                stale = str(z["source"]) != str(h5.resolve())
        if stale:
            rs(["export", h5, npz], 1, WORK / f"export_{name}.log")
    return built


def git(args):
    p = subprocess.run(["git", "-C", str(HERE), *args], capture_output=True, text=True)
    return p.stdout.strip()


def rel(a, b):
    """(Yade - rootsweep) / rootsweep."""
    return (a - b) / b if b else float("nan")


def tail_mean(records, key, frac):
    v = np.asarray(records[key], float)
    k = max(1, int(round(frac * len(v))))
    return v[-k:].mean(axis=0)


def throughput(n_bench, steps, repeat, threads_list):
    npz = WORK / f"bench{n_bench}.npz"
    rows = []
    for t in threads_list:
        for code in ("rootsweep", "yade"):
            out = WORK / f"thr_{code}_j{t}.json"
            load = loadavg()
            print(f"  throughput {code:9s} {t} thread(s), load before: {load}", flush=True)
            if code == "rootsweep":
                rs(["throughput", npz, out, steps, repeat], t, WORK / f"thr_{code}_j{t}.log")
            else:
                yade(["throughput", npz, out, steps, repeat], t, WORK / f"thr_{code}_j{t}.log")
            r = json.load(open(out))
            r["loadavg_before"] = load
            rows.append(r)
    return rows


def iso(steps, every, strain, move_steps, threads):
    npz = WORK / "plain.npz"
    out = {}
    for code in ("rootsweep", "yade"):
        f = WORK / f"iso_{code}.json"
        load = loadavg()
        print(f"  isotropic re-equilibration, {code}, load before: {load}", flush=True)
        if code == "rootsweep":
            rs(["iso", npz, f, steps, every, strain, move_steps], threads,
               WORK / f"iso_{code}.log")
        else:
            yade(["iso", npz, f, steps, every, strain, move_steps], threads,
                 WORK / f"iso_{code}.log")
        out[code] = json.load(open(f))
        out[code]["loadavg_before"] = load
    return out


def push(depth_fraction, every, velocity, spacing, safety, nfacets, dedup, threads):
    npz = WORK / "intruder.npz"
    z = np.load(npz)
    depth = depth_fraction * (float(z["intruder"][3]) - float(z["walls"][4]))
    out = {}
    f = WORK / "push_rootsweep.json"
    load = loadavg()
    print(f"  push penetration, rootsweep, load before: {load}", flush=True)
    rs(["push", npz, f, depth, every, velocity, spacing, safety], threads,
       WORK / "push_rootsweep.log")
    out["rootsweep"] = json.load(open(f))
    variants = [("yade", 0)] + ([("yade_closest", 1)] if dedup else [])
    for name, d in variants:
        f = WORK / f"push_{name}.json"
        load = loadavg()
        print(f"  push penetration, {name}, load before: {load}", flush=True)
        yade(["push", npz, f, WORK / "push_rootsweep.json", nfacets, d], threads,
             WORK / f"push_{name}.log")
        out[name] = json.load(open(f))
        out[name]["loadavg_before"] = load
    return out, depth


def summarize_iso(r, frac):
    s = {}
    for code, x in r.items():
        rec = x["records"]
        ws_end = np.asarray(rec["wall_stress"][-1])
        ws_tail = tail_mean(rec, "wall_stress", frac)
        s[code] = dict(
            wall_stress_end_kPa=(ws_end / 1e3).tolist(),
            mean_wall_stress_end_kPa=float(ws_end.mean() / 1e3),
            mean_wall_stress_tail_kPa=float(ws_tail.mean() / 1e3),
            axis_stress_tail_kPa=[float(ws_tail[2 * a:2 * a + 2].mean() / 1e3) for a in range(3)],
            coordination_end=float(rec["coordination"][-1]),
            coordination_tail=float(tail_mean(rec, "coordination", frac)),
            kinetic_energy_end=float(rec["kinetic_energy"][-1]),
            first_record_mean_wall_stress_kPa=float(np.mean(rec["wall_stress"][0]) / 1e3),
            steps=x["steps"], particles=x["particles"], dt=x["dt"], threads=x["threads"],
            wall_s=x["wall_s"])
    a, b = s["yade"], s["rootsweep"]
    s["relative_difference"] = {k: rel(a[k], b[k]) for k in (
        "mean_wall_stress_end_kPa", "mean_wall_stress_tail_kPa", "coordination_end",
        "coordination_tail")}
    return s


def summarize_push(r, depth):
    s = {}
    area = None
    for code, x in r.items():
        rec = x["records"]
        d = np.asarray(rec["depth"])
        sel = d >= 0.5 * depth
        tip = np.asarray(rec["tip_force"])[sel]
        shaft = np.asarray(rec["shaft_force"])[sel]
        e = dict(mean_tip_force_N=float(tip.mean()),
                 sem_tip_force_N=float(tip.std(ddof=1) / np.sqrt(len(tip))) if len(tip) > 1 else 0.0,
                 mean_shaft_force_N=float(shaft.mean()),
                 mean_tip_contacts=float(np.mean(np.asarray(rec["tip_contacts"])[sel])),
                 records_averaged=int(sel.sum()), steps=x["steps"], dt=x["dt"],
                 particles=x["particles"], threads=x["threads"], wall_s=x["wall_s"])
        if "multi_contact_grains" in rec:
            mc = np.asarray(rec["multi_contact_grains"])[sel]
            fc = np.asarray(rec["facet_contacts"])[sel]
            e["mean_grains_on_several_facets"] = float(mc.mean())
            e["mean_facet_contacts"] = float(fc.mean())
            e["facets"] = x["facets"]
            e["chain_spheres"] = x["chain_spheres"]
        if code == "rootsweep":
            g = x["geometry"]
            area = np.pi * g["R"] ** 2
            e["geometry"] = g
        s[code] = e
    for code in s:
        s[code]["mean_tip_pressure_MPa"] = s[code]["mean_tip_force_N"] / area / 1e6
    base = s["rootsweep"]
    s["relative_difference"] = {code: {k: rel(s[code][k], base[k]) for k in (
        "mean_tip_force_N", "mean_shaft_force_N", "mean_tip_contacts")}
        for code in s if code != "rootsweep"}
    s["depth_m"] = depth
    return s


def fmt_table(rows):
    lines = ["| code | threads | particles | steps | wall [s] | particle-steps/s | load before |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['code']} {r['version']} | {r['threads']} | {r['particles']:,} | "
                     f"{r['steps']} | {r['wall_s']:.2f} | {r['particle_steps_per_s'] / 1e6:.3f} M "
                     f"| {r['loadavg_before']} |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--particles", type=int, default=20000, help="throughput packing size")
    ap.add_argument("--steps", type=int, default=200, help="timed steps per repeat")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--iso-steps", type=int, default=5000)
    ap.add_argument("--iso-every", type=int, default=100)
    ap.add_argument("--tail", type=float, default=0.25,
                    help="fraction of the iso records averaged at the end")
    ap.add_argument("--push-depth-fraction", type=float, default=0.4)
    ap.add_argument("--push-every", type=int, default=100)
    ap.add_argument("--velocity", type=float, default=1.0)
    ap.add_argument("--facets", type=int, default=24, help="flank facets of Yade's cone")
    ap.add_argument("--no-closest", action="store_true",
                    help="skip the Yade push variant with one contact per grain and cone")
    ap.add_argument("--skip", default="", help="comma list of: throughput,iso,push")
    ap.add_argument("--iso-strain", type=float, default=0.001,
                    help="isotropic strain the walls impose (each axis) before the hold")
    ap.add_argument("--iso-move-steps", type=int, default=2000)
    ap.add_argument("--plain", default=None,
                    help="use this packing (HDF5 store) for (a) instead of compacting plain.yaml")
    ap.add_argument("--intruder", default=None,
                    help="use this packing (compacted with sample.intruder) for (b) instead "
                         "of compacting intruder.yaml")
    ap.add_argument("--rootsweep-src", default=None,
                    help="run rootsweep from this src/ folder (e.g. an unpacked `git archive "
                         "HEAD src`) instead of the installed package")
    a = ap.parse_args()
    if a.rootsweep_src:
        RS_ENV["PYTHONPATH"] = str(Path(a.rootsweep_src).resolve())
    skip = set(filter(None, a.skip.split(",")))
    t_start = time.perf_counter()
    RESULTS.mkdir(exist_ok=True)
    print(f"vs_yade: {dt.datetime.now().isoformat(timespec='seconds')}, {os.cpu_count()} cores, "
          f"load {loadavg()}", flush=True)
    built = packings(a.particles, {"plain": a.plain, "intruder": a.intruder})
    res = {"date": dt.date.today().isoformat(), "cores": os.cpu_count(),
           "cpu": platform.processor() or platform.machine(), "packings_built_s": built,
           "args": vars(a), "repo_commit": git(["rev-parse", "HEAD"]),
           "src_modified_in_working_tree": bool(git(["status", "--porcelain", "--", "src"])),
           "rootsweep_src": a.rootsweep_src or "installed package (working tree)"}
    for name in ("plain", "intruder", f"bench{a.particles}"):
        z = np.load(WORK / f"{name}.npz")
        src = (WORK / f"{name}.h5").resolve()
        res.setdefault("packings", {})[name] = {"grains": int(len(z["rad"])),
                                                "dt": float(z["dt"]), "source": str(src)}
    if "throughput" not in skip:
        print("throughput (fastest of --repeat, same packing, same dt, fixed walls):", flush=True)
        rows = throughput(a.particles, a.steps, a.repeat, [int(t) for t in a.threads.split(",")])
        res["throughput"] = rows
        ratios = {}
        for t in {r["threads"] for r in rows}:
            pr = {r["code"]: r["particle_steps_per_s"] for r in rows if r["threads"] == t}
            if len(pr) == 2:
                ratios[str(t)] = pr["rootsweep"] / pr["yade"]
        res["throughput_ratio_rootsweep_over_yade"] = ratios
        with open(RESULTS / "throughput.tsv", "w") as f:
            f.write("code\tversion\tthreads\tparticles\tsteps\tdt_s\twall_s\tparticle_steps_per_s"
                    "\tloadavg_before\tcontacts_per_particle\n")
            for r in rows:
                f.write(f"{r['code']}\t{r['version']}\t{r['threads']}\t{r['particles']}\t"
                        f"{r['steps']}\t{r['dt']:.4e}\t{r['wall_s']:.3f}\t"
                        f"{r['particle_steps_per_s']:.4e}\t{r['loadavg_before']}\t"
                        f"{r['contacts_per_particle']:.3f}\n")
    if "iso" not in skip:
        print("agreement (a): isotropic re-equilibration in the fixed six-wall box:", flush=True)
        res["iso"] = summarize_iso(iso(a.iso_steps, a.iso_every, a.iso_strain,
                                       a.iso_move_steps, 2), a.tail)
    if "push" not in skip:
        print("agreement (b): push penetration:", flush=True)
        r, depth = push(a.push_depth_fraction, a.push_every, a.velocity, 0.25, 0.5, a.facets,
                        not a.no_closest, 2)
        res["push"] = summarize_push(r, depth)
    res["driver_wall_s"] = time.perf_counter() - t_start
    with open(RESULTS / "vs_yade.json", "w") as f:
        json.dump(res, f, indent=1)
    # ---------------------------------------------------------------- report
    print()
    if "throughput" in res:
        print(fmt_table(res["throughput"]))
        for t, q in sorted(res["throughput_ratio_rootsweep_over_yade"].items()):
            print(f"ratio rootsweep / Yade at {t} thread(s): {q:.2f}")
        print()
    if "iso" in res:
        s = res["iso"]
        print(f"(a) isotropic re-equilibration, {s['rootsweep']['particles']} grains, "
              f"{s['rootsweep']['steps']} steps, dt {s['rootsweep']['dt']:.3e} s:")
        print("| quantity | rootsweep | Yade | (Yade - rs) / rs |\n|---|---|---|---|")
        for k, label in (("mean_wall_stress_end_kPa", "mean wall stress at the end [kPa]"),
                         ("mean_wall_stress_tail_kPa", f"mean wall stress, last {a.tail:.0%} [kPa]"),
                         ("coordination_end", "coordination at the end"),
                         ("coordination_tail", f"coordination, last {a.tail:.0%}")):
            print(f"| {label} | {s['rootsweep'][k]:.4g} | {s['yade'][k]:.4g} | "
                  f"{s['relative_difference'][k]:+.2%} |")
        print(f"| wall stresses x, y, z, last {a.tail:.0%} [kPa] | "
              f"{', '.join(f'{v:.2f}' for v in s['rootsweep']['axis_stress_tail_kPa'])} | "
              f"{', '.join(f'{v:.2f}' for v in s['yade']['axis_stress_tail_kPa'])} | |")
        print()
    if "push" in res:
        s = res["push"]
        print(f"(b) push penetration, {s['rootsweep']['particles']} grains, depth "
              f"{s['depth_m'] * 1e3:.2f} mm, {s['rootsweep']['steps']} steps, dt "
              f"{s['rootsweep']['dt']:.3e} s; means over the second half of the depth:")
        print("| code | tip force [N] | tip pressure [MPa] | shaft force [N] | tip contacts |"
              " grains on >1 facet |\n|---|---|---|---|---|---|")
        for code in [c for c in s if c not in ("relative_difference", "depth_m")]:
            e = s[code]
            rd = s["relative_difference"].get(code)
            def pct(k):
                return f" ({rd[k]:+.1%})" if rd else ""
            print(f"| {code} | {e['mean_tip_force_N']:.4g} +- {e['sem_tip_force_N']:.2g}"
                  f"{pct('mean_tip_force_N')} | {e['mean_tip_pressure_MPa']:.3g} | "
                  f"{e['mean_shaft_force_N']:.4g}{pct('mean_shaft_force_N')} | "
                  f"{e['mean_tip_contacts']:.1f}{pct('mean_tip_contacts')} | "
                  f"{e.get('mean_grains_on_several_facets', float('nan')):.1f} |")
    print(f"\ndriver wall time {res['driver_wall_s']:.0f} s; results in "
          f"{(RESULTS / 'vs_yade.json').relative_to(HERE.parent.parent)}")


if __name__ == "__main__":
    main()
