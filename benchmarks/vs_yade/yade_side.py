# Yade side of the comparison; run by run.sh as
#     yade -jT -n -x yade_side.py MODE IN.npz OUT.json [ARGS...]
#   throughput IN OUT STEPS REPEAT
#   iso        IN OUT STEPS EVERY STRAIN MOVE_STEPS
#   push       IN OUT RS_PUSH.json NFACETS DEDUP(0/1)
#   triaxial   IN OUT SAFETY MAX_STRAIN EVERY INERTIAL_NUMBER
#   peritriax  IN OUT SAFETY MAX_STRAIN EVERY INERTIAL_NUMBER   (periodic cell, no walls)
# The scene is built from the same npz as rs_side.py: positions, radii, six fixed walls,
# zero velocities and spins, no springs. Parameter mapping: see README.md.
import json
import math
import sys
import time

import numpy as np
from yade import O
from yade.utils import box, facet, sphere

mode, inp, out = sys.argv[1], sys.argv[2], sys.argv[3]
z = np.load(inp)
N = len(z["rad"])
EC = float(z["Ec"])
ALPHA_S = float(z["alpha_s"])
ALPHA_R = float(z["alpha_r"])
PHI = math.radians(float(z["phi_c_deg"]))
ETA_R = float(z["eta_r"])
RHO = float(z["density"])

WALL_T = 2.0 * float(np.max(z["rad"]))  # wall (box) thickness
GRAIN_MASK, WALL_MASK, INTRUDER_MASK, SELF_MASK = 3, 1, 6, 4


def loadavg():
    with open("/proc/loadavg") as f:
        return " ".join(f.read().split()[:3])


def materials():
    common = dict(poisson=ALPHA_S, density=RHO, alphaKtw=0.0, etaTwist=-1.0,
                  isCohesive=False, normalCohesion=-1.0, shearCohesion=-1.0)
    # grains (and the chain spheres): Kn = 2 Ec R1 R2/(R1+R2), Ks = alpha_s Kn,
    # Kr = alpha_r R1 R2 Ks, |M| <= eta_r min(R1, R2) Fn
    mg = O.materials.append(CohFrictMat(young=EC, frictionAngle=PHI, alphaKr=ALPHA_R,
                                        etaRoll=ETA_R, momentRotationLaw=True,
                                        label="grain", **common))
    # walls: frictionless, no moment; box-sphere geometry takes R1 = R2 = R_p -> Kn = Ec R_p
    mw = O.materials.append(CohFrictMat(young=EC, frictionAngle=0.0, alphaKr=ALPHA_R,
                                        etaRoll=0.0, momentRotationLaw=False,
                                        label="wall", **common))
    # cone facets: facet-sphere geometry takes R1 = 2 R_p, R2 = R_p; young Ec/2 gives
    # Kn = Ec R_p, alphaKr alpha_r/3 (harmonic mean alpha_r/2 with the grain's) gives
    # Kr = alpha_r R_p^2 Ks, and min(eta 2R_p, eta R_p) = eta R_p: rootsweep's rigid-surface law
    mf = O.materials.append(CohFrictMat(young=0.5 * EC, frictionAngle=PHI,
                                        alphaKr=ALPHA_R / 3.0, etaRoll=ETA_R,
                                        momentRotationLaw=True, label="facet", **common))
    return mg, mw, mf


def grains(mg):
    ids = O.bodies.append([sphere(tuple(p), float(r), material=mg, mask=GRAIN_MASK)
                           for p, r in zip(z["pos"], z["rad"])])
    assert ids[0] == 0 and ids[-1] == N - 1
    return ids


def walls(mw):
    w = np.array(z["walls"], float)
    lo, hi = w[0::2], w[1::2]
    centre = 0.5 * (lo + hi)
    span = float(np.max(hi - lo))
    t = WALL_T
    ids = []
    for k in range(6):
        a, side = k // 2, k % 2
        c = centre.copy()
        c[a] = (w[k] - 0.5 * t) if side == 0 else (w[k] + 0.5 * t)
        ext = np.full(3, span)
        ext[a] = 0.5 * t
        ids.append(O.bodies.append(box(tuple(c), tuple(ext), material=mw, fixed=True,
                                       mask=WALL_MASK)))
    return ids, w


def engines(extra=(), before_newton=()):
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb(), Bo1_Facet_Aabb()],
                              avoidSelfInteractionMask=SELF_MASK),
        InteractionLoop(
            # contact-point relative velocity with lever arms R - delta/2, as rootsweep
            [Ig2_Sphere_Sphere_ScGeom6D(avoidGranularRatcheting=False),
             Ig2_Box_Sphere_ScGeom6D(), Ig2_Facet_Sphere_ScGeom6D()],
            [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=False,
                                                      setCohesionOnNewContacts=False)],
            [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True,
                                                       always_use_moment_law=True)]),
        *before_newton,
        NewtonIntegrator(damping=float(z["damping"]), gravity=(0, 0, 0)),
        *extra,
    ]


def wall_faces(wall_ids, t):
    """Positions of the six inner wall faces now."""
    out = []
    for k, b in enumerate(wall_ids):
        c = O.bodies[b].state.pos[k // 2]
        out.append(c + 0.5 * t if k % 2 == 0 else c - 0.5 * t)
    return np.array(out)


def wall_stresses(wall_ids, t):
    w = wall_faces(wall_ids, t)
    lx, ly, lz = w[1] - w[0], w[3] - w[2], w[5] - w[4]
    area = [ly * lz, ly * lz, lx * lz, lx * lz, lx * ly, lx * ly]
    out = []
    for k, b in enumerate(wall_ids):
        f = O.forces.f(b, True)[k // 2]
        out.append((-f if k % 2 == 0 else f) / area[k])
    return out


def grain_contacts():
    """(grain-grain contacts with overlap, grain-wall contacts) now."""
    gg = gw = 0
    for i in O.interactions:
        if not i.isReal or i.geom.penetrationDepth <= 0:
            continue
        if i.id1 < N and i.id2 < N:
            gg += 1
        elif (i.id1 < N) != (i.id2 < N):
            gw += 1
    return gg, gw


def info():
    from yade import config
    return {"code": "yade", "version": config.version, "threads": int(O.numThreads)}


def base_scene():
    mg, mw, mf = materials()
    grains(mg)
    wids, w = walls(mw)
    return mg, mf, wids, w


def run_throughput(steps, repeat):
    mg, mf, wids, w = base_scene()
    engines()
    O.dt = float(z["dt"])
    O.run(1, True)  # first step untimed: initial sort, first interactions
    walls_s, loads = [], []
    for _ in range(repeat):
        loads.append(loadavg())
        t0 = time.perf_counter()
        O.run(steps, True)
        walls_s.append(time.perf_counter() - t0)
    gg, gw = grain_contacts()
    wmin = min(walls_s)
    return dict(info(), particles=N, steps=steps, dt=O.dt, wall_s=wmin, all_wall_s=walls_s,
                particle_steps_per_s=N * steps / wmin, loadavg=loads,
                contacts_per_particle=(2.0 * gg + gw) / N, coordination=2.0 * gg / N)


def run_iso(steps, every, strain, move_steps):
    """As rs_side.iso: the walls move inward at constant speed for move_steps steps
    (strain x the box side in all, per axis), then stand still until `steps`."""
    mg, mf, wids, w = base_scene()
    engines()
    O.dt = float(z["dt"])
    size = np.array([w[1] - w[0], w[3] - w[2], w[5] - w[4]])
    v = 0.5 * strain * size / (move_steps * O.dt) if move_steps > 0 else np.zeros(3)

    def set_walls(on):
        for k, b in enumerate(wids):
            vel = [0.0, 0.0, 0.0]
            if on:
                vel[k // 2] = v[k // 2] if k % 2 == 0 else -v[k // 2]
            O.bodies[b].state.vel = tuple(vel)

    rec = {"step": [], "wall_stress": [], "coordination": [], "kinetic_energy": []}
    load = loadavg()
    t0 = time.perf_counter()
    set_walls(move_steps > 0)
    while O.iter < steps:
        stop = move_steps if O.iter < move_steps else steps
        O.run(min(every, stop - O.iter), True)
        if O.iter == move_steps:
            set_walls(False)
        rec["step"].append(int(O.iter))
        rec["wall_stress"].append(wall_stresses(wids, WALL_T))
        rec["coordination"].append(2.0 * grain_contacts()[0] / N)
        ke = 0.0
        for b in O.bodies:
            if b.id >= N:
                break
            s = b.state
            ke += 0.5 * s.mass * s.vel.squaredNorm() + 0.5 * s.inertia[0] * s.angVel.squaredNorm()
        rec["kinetic_energy"].append(ke)
    return dict(info(), particles=N, steps=steps, dt=O.dt, strain=strain,
                move_steps=move_steps, wall_s=time.perf_counter() - t0, loadavg=load,
                final_walls=wall_faces(wids, WALL_T).tolist(), records=rec)


def cone_facets(mf, g, nf):
    """The rootsweep tip (cone of half-angle alpha, apex down, closed by a flat disc at its
    rim) as 2 nf facets. The rim polygon has the circle's area (radius R sqrt(2 pi / (nf
    sin(2 pi / nf)))), so the cone keeps its volume and its projected area."""
    ax, ay, zt, R, h = g["ax"], g["ay"], g["z_tip"], g["R"], g["h"]
    rp = R * math.sqrt(2.0 * math.pi / (nf * math.sin(2.0 * math.pi / nf)))
    rim = [(ax + rp * math.cos(2 * math.pi * k / nf), ay + rp * math.sin(2 * math.pi * k / nf),
            zt + h) for k in range(nf)]
    apex, top = (ax, ay, zt), (ax, ay, zt + h)
    ids = []
    for k in range(nf):
        a, b = rim[k], rim[(k + 1) % nf]
        ids.append(O.bodies.append(facet([apex, a, b], material=mf, fixed=True,
                                         mask=INTRUDER_MASK)))
        ids.append(O.bodies.append(facet([top, b, a], material=mf, fixed=True,
                                         mask=INTRUDER_MASK)))
    return ids


def run_push(rs_json, nf, dedup):
    rs = json.load(open(rs_json))
    g, v, every = rs["geometry"], float(rs["velocity"]), int(rs["record_every"])
    nsteps = int(rs["steps"])
    mg, mf, wids, w = base_scene()
    tip = cone_facets(mf, g, nf)
    # the sphere chain of the shaft (radius R, spacing s, lowest centre h + c above the
    # apex), moving with the tip; long enough to reach above the top wall at the end
    zc = g["z_tip"] + g["chain_first"]
    z_end = w[5] + g["R"] + float(rs["depth"]) + g["chain_spacing"]
    chain = []
    while zc <= z_end:
        chain.append(O.bodies.append(sphere((g["ax"], g["ay"], zc), g["R"], material=mg,
                                            fixed=True, mask=INTRUDER_MASK)))
        zc += g["chain_spacing"]
    for b in tip + chain:
        O.bodies[b].state.vel = (0, 0, -v)
    tipset = set(tip)
    acc = {"tip": 0.0, "shaft": 0.0, "n": 0, "dropped": 0}

    def facet_contacts():
        """Cone-facet contacts now, grouped by grain: {grain: [interaction, ...]}."""
        by = {}
        for fid in tip:
            for i in O.interactions.withBody(fid):
                if i.isReal and i.geom.penetrationDepth > 0:
                    by.setdefault(i.id2 if i.id1 == fid else i.id1, []).append(i)
        return by

    def keep_closest():
        """Optional: one contact per grain and cone, as rootsweep's analytic cone (the
        closest feature): the forces and torques of a grain's other facet contacts are
        taken back from the grain and from the facet."""
        for gr, lst in facet_contacts().items():
            if len(lst) < 2:
                continue
            lst.sort(key=lambda i: -i.geom.penetrationDepth)
            for i in lst[1:]:
                f_on_1 = -(i.phys.normalForce + i.phys.shearForce)
                m = i.phys.moment_bending + i.phys.moment_twist
                c = i.geom.contactPoint
                for bid, f, msign in ((i.id1, f_on_1, -1.0), (i.id2, -f_on_1, 1.0)):
                    O.forces.addF(bid, -f)
                    arm = c - O.bodies[bid].state.pos
                    O.forces.addT(bid, -(arm.cross(f) + msign * m))
                acc["dropped"] += 1

    def accumulate():
        ft = 0.0
        for b in tip:
            ft += O.forces.f(b)[2]
        fs = 0.0
        for b in chain:
            fs += O.forces.f(b)[2]
        acc["tip"] += ft
        acc["shaft"] += fs
        acc["n"] += 1

    global _keep_closest, _accumulate
    _keep_closest, _accumulate = keep_closest, accumulate
    before = [PyRunner(iterPeriod=1, command="_keep_closest()")] if dedup else []
    engines(extra=[PyRunner(iterPeriod=1, command="_accumulate()")], before_newton=before)
    O.dt = float(rs["dt"])
    z0 = O.bodies[chain[0]].state.pos[2]
    rec = {"depth": [], "tip_force": [], "shaft_force": [], "tip_contacts": [],
           "multi_contact_grains": [], "facet_contacts": []}
    load = loadavg()
    t0 = time.perf_counter()
    while O.iter < nsteps:
        for k in acc:
            acc[k] = 0 if k in ("n", "dropped") else 0.0
        O.run(min(every, nsteps - O.iter), True)
        rec["depth"].append(z0 - O.bodies[chain[0]].state.pos[2])
        rec["tip_force"].append(acc["tip"] / acc["n"])
        rec["shaft_force"].append(acc["shaft"] / acc["n"])
        by = facet_contacts()
        rec["tip_contacts"].append(len(by))
        rec["multi_contact_grains"].append(sum(1 for l in by.values() if len(l) > 1))
        rec["facet_contacts"].append(sum(len(l) for l in by.values()))
    return dict(info(), particles=N, steps=int(O.iter), dt=O.dt, velocity=v,
                wall_s=time.perf_counter() - t0, loadavg=load, facets=len(tip),
                chain_spheres=len(chain), dedup=bool(dedup), records=rec)


def run_triaxial(safety, max_strain, every, inertial):
    """Drained triaxial test as rootsweep's scenes/triaxial.py: the x and y walls held at
    the packing's pressure by Yade's TriaxialStressController (stressMask 3), the z walls
    closing at the strain rate of I = inertial (rate = I / (D50 sqrt(rho / sigma3))),
    dt = safety x Yade's P-wave step. First, untimed, all six walls servo-held until every
    wall stress is within 1 % of sigma3 (pre_steps). Records every EVERY steps: axial strain,
    volumetric strain, sigma1 (z walls), sigma3 (mean of the x and y walls)."""
    mg, mf, wids, w = base_scene()
    sigma3 = float(z["pressure"])
    rate = inertial / (float(z["D50"]) * math.sqrt(RHO / sigma3))
    triax = TriaxialStressController(
        wall_left_id=wids[0], wall_right_id=wids[1], wall_bottom_id=wids[2],
        wall_top_id=wids[3], wall_back_id=wids[4], wall_front_id=wids[5],
        thickness=WALL_T, stressMask=3, internalCompaction=False,
        goal1=-sigma3, goal2=-sigma3, goal3=-rate)
    engines(extra=(triax,))
    O.dt = safety * PWaveTimeStep()
    # rootsweep's servo rule (README, "walls"): each step a wall moves by 0.3 of the force
    # error over its contact stiffness, at most 1e-3 R_min per step. Yade's controller
    # filters its step: u_n = (1 - stressDamping) e_n / K + 0.8 u_(n-1) (the per-step term
    # capped at max_vel dt), so a steady error moves the wall by (1 - stressDamping) / 0.2
    # of e / K per step: stressDamping = 0.94 gives rootsweep's 0.3, and max_vel / 0.3 its
    # cap. (Yade's default 0.25 is a gain of 3.75, and 0.7 still 1.5: sigma3 swung between
    # 56 and 215 kPa, and by 22 %, on this packing.)
    triax.stressDamping = 0.94
    triax.max_vel = 1e-3 * float(np.min(z["rad"])) / O.dt / 0.3
    # the exported state has no springs and Yade's box contacts are not rootsweep's walls:
    # bring all six walls to sigma3 first (rootsweep's packing starts there), untimed
    triax.stressMask = 7
    triax.goal3 = -sigma3
    pre = 0
    while pre < 50000:
        O.run(100, True)
        pre += 100
        if max(abs(x - sigma3) for x in wall_stresses(wids, WALL_T)) < 0.01 * sigma3:
            break
    triax.stressMask = 3
    triax.goal3 = -rate
    f = wall_faces(wids, WALL_T)
    lz0 = f[5] - f[4]
    vol0 = float(np.prod(f[1::2] - f[0::2]))
    it0 = O.iter
    rec = {k: [] for k in ("axial_strain", "volumetric_strain", "sigma1", "sigma3", "steps")}
    load = loadavg()
    t0 = time.perf_counter()
    while True:
        O.run(every, True)
        f = wall_faces(wids, WALL_T)
        sig = wall_stresses(wids, WALL_T)
        rec["axial_strain"].append((lz0 - (f[5] - f[4])) / lz0)
        rec["volumetric_strain"].append((vol0 - float(np.prod(f[1::2] - f[0::2]))) / vol0)
        rec["sigma1"].append(0.5 * (sig[4] + sig[5]))
        rec["sigma3"].append(float(np.mean(sig[:4])))
        rec["steps"].append(int(O.iter - it0))
        if rec["axial_strain"][-1] >= max_strain:
            break
    return dict(info(), particles=N, steps=int(O.iter - it0), pre_steps=pre, dt=O.dt,
                safety=safety,
                strain_rate=rate, wall_s=time.perf_counter() - t0, loadavg=load, records=rec)


def run_peritriax(safety, max_strain, every, inertial):
    """Drained triaxial test in a periodic cell as rootsweep's scenes/periodic_triaxial.py:
    Yade's PeriTriaxController holds the x and y stresses at sigma3 (stressMask 3) and
    shortens z at the strain rate of I = inertial; dt = safety x the P-wave step. First,
    untimed, all three sides stress-controlled until each is within 1 % of sigma3
    (pre_steps). Stresses from utils.getStress (Love-Weber over the cell, tension
    positive in Yade: signs flipped); strains from the cell's sides."""
    from yade import utils
    O.periodic = True
    O.cell.setBox(*[float(x) for x in z["cell"]])
    mg, mw, mf = materials()
    grains(mg)
    sigma3 = float(z["pressure"])
    rate = inertial / (float(z["D50"]) * math.sqrt(RHO / sigma3))
    ctrl = PeriTriaxController(goal=(-sigma3, -sigma3, -sigma3), stressMask=7,
                               maxStrainRate=(10 * rate, 10 * rate, 10 * rate),
                               dynCell=False, globUpdate=1, relStressTol=1e-3,
                               maxUnbalanced=1e-2, label="ctrl")
    engines(before_newton=(ctrl,))
    O.dt = safety * PWaveTimeStep()

    def stresses():
        t = utils.getStress()
        return -t[0, 0], -t[1, 1], -t[2, 2]

    pre = 0
    while pre < 50000:
        O.run(100, True)
        pre += 100
        if max(abs(x - sigma3) for x in stresses()) < 0.01 * sigma3:
            break
    size = lambda: np.array([O.cell.hSize[a, a] for a in range(3)])  # noqa: E731
    l0 = size()
    ctrl.stressMask = 3
    # z: a strain goal beyond the test (log strain from refSize), reached at `rate`
    ctrl.goal = (-sigma3, -sigma3, math.log(1.0 - max_strain) - 0.1)
    ctrl.maxStrainRate = (10 * rate, 10 * rate, rate)
    it0 = O.iter
    rec = {k: [] for k in ("axial_strain", "volumetric_strain", "sigma1", "sigma3", "steps")}
    load = loadavg()
    t0 = time.perf_counter()
    while True:
        O.run(every, True)
        l = size()
        sx, sy, sz = stresses()
        rec["axial_strain"].append(float((l0[2] - l[2]) / l0[2]))
        rec["volumetric_strain"].append(float(1.0 - np.prod(l) / np.prod(l0)))
        rec["sigma1"].append(float(sz))
        rec["sigma3"].append(float(0.5 * (sx + sy)))
        rec["steps"].append(int(O.iter - it0))
        if rec["axial_strain"][-1] >= max_strain:
            break
    return dict(info(), particles=N, steps=int(O.iter - it0), pre_steps=pre, dt=O.dt,
                safety=safety, strain_rate=rate, wall_s=time.perf_counter() - t0,
                loadavg=load, records=rec)


if mode == "throughput":
    res = run_throughput(int(sys.argv[4]), int(sys.argv[5]))
elif mode == "iso":
    res = run_iso(int(sys.argv[4]), int(sys.argv[5]), float(sys.argv[6]), int(sys.argv[7]))
elif mode == "push":
    res = run_push(sys.argv[4], int(sys.argv[5]), int(sys.argv[6]))
elif mode == "peritriax":
    res = run_peritriax(float(sys.argv[4]), float(sys.argv[5]), int(sys.argv[6]),
                        float(sys.argv[7]))
elif mode == "triaxial":
    res = run_triaxial(float(sys.argv[4]), float(sys.argv[5]), int(sys.argv[6]),
                       float(sys.argv[7]))
else:
    raise SystemExit("unknown mode " + mode)
with open(out, "w") as f:
    json.dump(res, f, indent=1)
print("yade_side", mode, "done:", out)
