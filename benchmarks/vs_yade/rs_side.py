"""rootsweep side of the Yade comparison (run with the project's Python; see run.sh).

    python rs_side.py export     PACKING.h5 OUT.npz          # HDF5 store -> npz for Yade
    python rs_side.py bench-h5   N OUT.h5                    # cached bench packing -> HDF5
    python rs_side.py throughput IN.npz OUT.json STEPS REPEAT
    python rs_side.py iso        IN.npz OUT.json STEPS EVERY STRAIN MOVE_STEPS
    python rs_side.py push       IN.npz OUT.json DEPTH EVERY VELOCITY SPACING SAFETY
    python rs_side.py triaxial   IN.npz OUT.json TIME_STEP SAFETY MAX_STRAIN EVERY
    python rs_side.py peri-export GRAINS POROSITY SEED OUT.npz   # periodic compaction -> npz
    python rs_side.py peritriax  IN.npz OUT.json SAFETY MAX_STRAIN EVERY

Every scene starts from the exported state only: positions, radii, walls (fixed), zero
velocities and spins, no springs; the same file is read by yade_side.py. Threads: set
NUMBA_NUM_THREADS in the environment.
"""

import json
import math
import sys
import time
from pathlib import Path

import numpy as np


def loadavg():
    with open("/proc/loadavg") as f:
        return " ".join(f.read().split()[:3])


def export(h5, out):
    """The fields of a stored packing that both codes need, as a plain npz (Yade's Python
    has numpy but no h5py/xarray)."""
    from rootsweep import store
    ds = store.read(h5)
    a = ds.attrs
    data = dict(
        pos=np.asarray(ds["position"].values, float),      # particle-id order
        rad=np.asarray(ds["radius"].values, float),
        walls=np.asarray(ds["wall_position"].values, float),
        density=float(a["density"]), damping=float(a["damping"]), dt=float(a["dt"]),
        Ec=float(a["law_Ec"]), alpha_s=float(a["law_alpha_s"]),
        alpha_r=float(a["law_alpha_r"]), phi_c_deg=float(a["law_phi_c_deg"]),
        eta_r=float(a["law_eta_r"]), safety=float(a["safety"]),
        D50=float(a.get("D50", 1e-3)), pressure=float(a.get("pressure_target", 1e5)),
        intruder=np.asarray(ds["intruder"].values, float),
        source=str(Path(h5).resolve()))
    np.savez(out, **data)
    print(f"{out}: {len(data['rad'])} grains from {h5}")


def bench_h5(n, out):
    """The dense packing `rootsweep bench --particles N` uses (cached; built if absent),
    written to the project's HDF5 store layout."""
    from rootsweep import packing, store
    from rootsweep.bench import bench_packing
    s, cached = bench_packing(int(n))
    store.write(packing.to_dataset(s, {"D50": 1e-3, "pressure_target": 1e5,
                                       "source": f"rootsweep bench packing n={n}"}), out)
    print(f"{out}: {s.n} grains (bench cache {'hit' if cached else 'built now'})")


def system_from(npz, with_intruder=False):
    from rootsweep.dem.system import ContactLaw, System, Walls
    z = np.load(npz)
    law = ContactLaw(Ec=float(z["Ec"]), alpha_s=float(z["alpha_s"]),
                     alpha_r=float(z["alpha_r"]), phi_c_deg=float(z["phi_c_deg"]),
                     eta_r=float(z["eta_r"]))
    kw = {}
    if with_intruder:
        kw["intruder"] = np.array(z["intruder"], float)
    s = System(z["pos"], z["rad"], density=float(z["density"]), law=law,
               walls=Walls(pos=np.array(z["walls"], float)), damping=float(z["damping"]),
               dt=float(z["dt"]), safety=float(z["safety"]), max_overlap=0.75, **kw)
    return s, z


def info():
    import numba
    import rootsweep
    from rootsweep.store import git_commit
    return {"code": "rootsweep", "version": rootsweep.__version__,
            "threads": int(numba.get_num_threads()), "source": rootsweep.__file__,
            "commit": git_commit()}


def throughput(npz, out, steps, repeat):
    from rootsweep.bench import _compile_probe
    from rootsweep.dem import diagnostics as dg
    compile_s, _ = _compile_probe()
    s, z = system_from(npz)
    s.run(1)  # first step untimed (page faults, first contacts)
    walls, loads = [], []
    for _ in range(repeat):
        loads.append(loadavg())
        t0 = time.perf_counter()
        s.run(steps)
        walls.append(time.perf_counter() - t0)
    w = min(walls)
    r = dict(info(), particles=int(s.n), steps=int(steps), dt=float(s.dt), wall_s=w,
             all_wall_s=walls, particle_steps_per_s=s.n * steps / w, loadavg=loads,
             compile_s=compile_s, rebuilds=int(s.rebuilds),
             contacts_per_particle=float(dg.contacts_per_particle(s)),
             coordination=float(dg.coordination_number(s)))
    json.dump(r, open(out, "w"), indent=1)


def iso(npz, out, steps, every, strain, move_steps):
    """Isotropic compression then re-equilibration in the fixed box: the six walls move
    inward at constant speed for move_steps steps (each side by strain x its length in
    all), then stand still until `steps`."""
    from rootsweep.dem import diagnostics as dg
    s, z = system_from(npz)
    w = s.walls
    size = np.array([w.pos[1] - w.pos[0], w.pos[3] - w.pos[2], w.pos[5] - w.pos[4]])
    v = 0.5 * strain * size / (move_steps * s.dt)

    def set_walls(on):
        for k in range(6):
            w.vel[k] = (v[k // 2] if k % 2 == 0 else -v[k // 2]) if on else 0.0
        if hasattr(s, "update_wall_reach"):
            s.update_wall_reach()

    rec = {"step": [], "wall_stress": [], "coordination": [], "kinetic_energy": []}
    t0 = time.perf_counter()
    load = loadavg()
    set_walls(move_steps > 0)
    while s.steps < steps:
        stop = move_steps if s.steps < move_steps else steps
        s.run(min(every, stop - s.steps))
        if s.steps == move_steps:
            set_walls(False)
        rec["step"].append(int(s.steps))
        rec["wall_stress"].append(dg.wall_stresses(s).tolist())
        rec["coordination"].append(float(dg.coordination_number(s)))
        rec["kinetic_energy"].append(float(dg.kinetic_energy(s)))
    r = dict(info(), particles=int(s.n), steps=int(steps), dt=float(s.dt), strain=strain,
             move_steps=move_steps, wall_s=time.perf_counter() - t0, loadavg=load,
             final_walls=w.pos.tolist(), records=rec)
    json.dump(r, open(out, "w"), indent=1)


def push(npz, out, depth, every, velocity, spacing, safety):
    """Push penetration, sphere-chain shaft (rootsweep's penetrate(), mode 'push'); the
    chain layout and the time step it ends up with are written out for Yade."""
    from rootsweep.dem.intruder import I_AX, I_AY, I_R, I_TAN, I_ZTIP
    from rootsweep.dem.sphere_chain import chain_offset
    from rootsweep.scenes.penetration import penetrate
    s, z = system_from(npz, with_intruder=True)
    intr0 = s.intr.copy()
    r_tip = float(intr0[I_R])
    load = loadavg()
    res = penetrate(s, float(z["D50"]), mode="push", velocity=velocity, depth=depth,
                    record_every=every, walls="fixed", pressure=float(z["pressure"]),
                    representation="sphere_chain", chain_spacing=spacing, safety=safety)
    rec = res["records"]
    geom = dict(ax=float(intr0[I_AX]), ay=float(intr0[I_AY]), z_tip=float(intr0[I_ZTIP]),
                R=r_tip, tan_alpha=float(intr0[I_TAN]), h=r_tip / float(intr0[I_TAN]),
                chain_first=r_tip / float(intr0[I_TAN]) + chain_offset(r_tip, float(intr0[I_TAN])),
                chain_spacing=spacing * 2.0 * r_tip)
    r = dict(info(), particles=int(s.n), steps=int(res["steps"]), dt=float(res["dt"]),
             velocity=velocity, depth=depth, record_every=every, geometry=geom,
             wall_s=float(res["wall_seconds"]), loadavg=load,
             records={"depth": rec["depth"].tolist(), "tip_force": rec["tip_force"].tolist(),
                      "shaft_force": rec["shaft_force"].tolist(),
                      "tip_contacts": rec["tip_contacts"].tolist()})
    json.dump(r, open(out, "w"), indent=1)


def triaxial(npz, out, time_step, safety, max_strain, every):
    """The package's drained triaxial test (scenes/triaxial.py: lateral walls servo-held at
    the packing's pressure, axial walls at I = 1e-3) from the exported state; dt from
    `time_step` ('packing': the npz's dt; 'gershgorin' / 'spectral': safety x that step)."""
    from rootsweep.scenes.triaxial import run_triaxial
    s, z = system_from(npz)
    if time_step != "packing":
        s.set_time_step(time_step, safety)
    dt0 = s.dt
    load = loadavg()
    res = run_triaxial(s, float(z["pressure"]), float(z["D50"]), 1e-3, max_strain, every)
    rec = res["records"]
    r = dict(info(), particles=s.n, steps=int(s.steps), dt_start=dt0, dt_end=s.dt,
             time_step=time_step, safety=safety, wall_s=float(res["wall_seconds"]),
             loadavg=load, strain_rate=res["strain_rate"],
             spectral_solves=int(s.spectral_state[3]),
             records={k: np.asarray(v).tolist() for k, v in rec.items()})
    json.dump(r, open(out, "w"), indent=1)


def peri_export(grains, porosity, seed, out):
    """Compact a periodic cell (scenes/periodic_triaxial.py, the default profile's sample
    section at this porosity and seed) and export it as an npz: positions (id order),
    radii, cell sides, the law, dt, damping, pressure."""
    from rootsweep import config as cfgmod
    from rootsweep.scenes.periodic_triaxial import compact_periodic
    smp = cfgmod.validate({"sample": {"D50": 1e-3, "D_chamber": 0.012, "porosity": porosity,
                                      "seed": seed}})["sample"]
    s, info_ = compact_periodic(smp, grains)
    law = s.law
    np.savez(out, pos=s.by_id("pos"), rad=s.by_id("rad"), cell=s.length.copy(),
             density=s.density, damping=s.damping, dt=s.dt, Ec=law.Ec, alpha_s=law.alpha_s,
             alpha_r=law.alpha_r, phi_c_deg=law.phi_c_deg, eta_r=law.eta_r, safety=s.safety,
             D50=smp["D50"], pressure=smp["pressure"], porosity=s.porosity(),
             compaction_seconds=info_["wall_seconds"])
    print(f"{out}: {s.n} grains, porosity {s.porosity():.4f}, cell {s.length}")


def peritriax(npz, out, safety, max_strain, every):
    """The periodic triaxial test (scenes/periodic_triaxial.py) from the exported state (zero
    velocities, no springs): first, untimed, the three sides servo-held at sigma3 until
    each stress is within 1 % of it (the springs are rebuilt), then the lateral sides held
    at sigma3 and z shortened at I = 1e-3; dt = safety x the Gershgorin step."""
    from rootsweep.dem.periodic_system import PeriodicSystem
    from rootsweep.dem.system import ContactLaw
    from rootsweep.scenes.periodic_triaxial import run_triaxial_periodic
    z = np.load(npz)
    law = ContactLaw(Ec=float(z["Ec"]), alpha_s=float(z["alpha_s"]),
                     alpha_r=float(z["alpha_r"]), phi_c_deg=float(z["phi_c_deg"]),
                     eta_r=float(z["eta_r"]))
    s = PeriodicSystem(z["pos"], z["rad"], z["cell"], density=float(z["density"]), law=law,
                       damping=float(z["damping"]), safety=safety)
    sigma3 = float(z["pressure"])
    s.servo(sigma3)
    pre = 0
    while pre < 50000:
        s.run(100)
        pre += 100
        if np.max(np.abs(s.stress - sigma3)) < 0.01 * sigma3:
            break
    steps0 = s.steps
    load = loadavg()
    res = run_triaxial_periodic(s, sigma3, float(z["D50"]), 1e-3, max_strain, every)
    rec = res["records"]
    rec["steps"] = np.asarray(rec["steps"]) - steps0
    r = dict(info(), particles=s.n, steps=int(s.steps - steps0), pre_steps=pre, dt_start=s.dt,
             dt_end=s.dt, time_step="gershgorin", safety=safety,
             wall_s=float(res["wall_seconds"]), loadavg=load, strain_rate=res["strain_rate"],
             spectral_solves=0, records={k: np.asarray(v).tolist() for k, v in rec.items()})
    json.dump(r, open(out, "w"), indent=1)


if __name__ == "__main__":
    cmd, args = sys.argv[1], sys.argv[2:]
    if cmd == "export":
        export(*args)
    elif cmd == "bench-h5":
        bench_h5(*args)
    elif cmd == "throughput":
        throughput(args[0], args[1], int(args[2]), int(args[3]))
    elif cmd == "iso":
        iso(args[0], args[1], int(args[2]), int(args[3]), float(args[4]), int(args[5]))
    elif cmd == "push":
        push(args[0], args[1], float(args[2]), int(args[3]), float(args[4]), float(args[5]),
             float(args[6]))
    elif cmd == "triaxial":
        triaxial(args[0], args[1], args[2], float(args[3]), float(args[4]), int(args[5]))
    elif cmd == "peri-export":
        peri_export(int(args[0]), float(args[1]), int(args[2]), args[3])
    elif cmd == "peritriax":
        peritriax(args[0], args[1], float(args[2]), float(args[3]), int(args[4]))
    else:
        raise SystemExit(__doc__)
