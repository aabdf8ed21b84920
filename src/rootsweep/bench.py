"""Throughput benchmark: S steps of a dense polydisperse packing at 100 kPa in a 6-wall box.

The packing is built untimed and cached on disk.  Small packings (N <= BASE_MAX) are
compacted directly; larger ones are built by tiling k^3 mirrored copies of a compacted
sample of about N / k^3 grains, dropping the few surplus grains at random, and letting the
tiled box settle under the servo walls (see benchmarks/README.md).
"""

import json
import math
import os
import resource
import time
from pathlib import Path

import numpy as np

BASE_MAX = 8000          # largest sample compacted directly
PRESSURE = 1e5           # Pa
D50 = 1e-3               # m
SETTLE_CHUNK = 500       # servo steps between checks while a tiled packing settles
SETTLE_MAX = 5000        # at most this many settling steps


def cache_dir():
    d = Path(os.environ.get("ROOTSWEEP_CACHE", Path.home() / ".cache" / "rootsweep")) / "bench"
    d.mkdir(parents=True, exist_ok=True)
    return d


def _compile_probe():
    """Compile (or load from the Numba cache) the kernels on a two-grain system."""
    from .dem import simulate
    from .dem.system import System, Walls
    t0 = time.perf_counter()
    r = 0.5e-3
    s = System(np.array([[1e-3, 1e-3, 1e-3], [2e-3, 1e-3, 1e-3]]), [r, r],
               walls=Walls.box(0.0, 3e-3))
    s.walls.servo(PRESSURE)
    s.run(2)
    s.rebuild()
    from .dem import diagnostics as dg
    dg.unbalanced_force_ratio(s)
    dg.coordination_number(s)
    elapsed = time.perf_counter() - t0
    hits = sum(simulate.advance.stats.cache_hits.values())
    return elapsed, "cached" if hits > 0 else "cold"


def _save(path, system):
    i, j, h = system.history_pairs()
    tmp = path.with_suffix(".tmp.npz")
    np.savez(tmp, pos=system.by_id("pos"), rad=system.by_id("rad"), vel=system.by_id("vel"),
             omg=system.by_id("omg"), walls=system.walls.pos, hi=i, hj=j, hh=h)
    os.replace(tmp, path)


def _load(path):
    from .dem.system import System, Walls
    z = np.load(path)
    w = Walls(pos=z["walls"].copy())
    s = System(z["pos"], z["rad"], walls=w, vel=z["vel"], omg=z["omg"],
               hist_pairs=(z["hi"], z["hj"], z["hh"]))
    return s


def compact_sample(n, seed, progress=None):
    """A compacted sample of n grains: frictionless servo compaction to 100 kPa, then the
    Table I friction restored and re-equilibrated."""
    from .dem.system import ContactLaw, System, Walls
    from .scenes.cloud import lattice_cloud, uniform_radii
    from .scenes.compaction import equilibrate
    rng = np.random.default_rng(seed)
    rad = uniform_radii(n, D50, 0.3, rng)
    pos, side = lattice_cloud(rad, rng)
    s = System(pos, rad, law=ContactLaw(phi_c_deg=0.0), walls=Walls.box(0.0, side))
    equilibrate(s, PRESSURE, unbalanced_tol=0.02, progress=progress)
    s2 = System(s.by_id("pos"), s.by_id("rad"), law=ContactLaw(), walls=s.walls.copy(),
                vel=s.by_id("vel"), omg=s.by_id("omg"))
    equilibrate(s2, PRESSURE, unbalanced_tol=0.02, progress=progress)
    return s2


def tile(system, k, n_target, seed, progress=None):
    """k^3 mirrored copies of a compacted sample, trimmed to n_target grains.

    Neighbouring copies are mirror images across their common face, so the grains that
    touched a wall there meet their own images: each wall contact becomes a grain contact
    and the interfaces are closed (plain translated copies would leave gaps between two
    flat wall layers). Positions, velocities, spins and springs are reflected (polar
    vectors flip the reflected component, axial vectors the two others)."""
    from .dem.system import System, Walls
    w = system.walls.pos
    lo = np.array([w[0], w[2], w[4]])
    size = np.array([w[1] - w[0], w[3] - w[2], w[5] - w[4]])
    pos0 = system.by_id("pos") - lo
    vel0 = system.by_id("vel")
    omg0 = system.by_id("omg")
    rad0 = system.by_id("rad")
    hi0, hj0, hh0 = system.history_pairs()
    nb = len(rad0)
    pos, vel, omg, rad, hi, hj, hh = [], [], [], [], [], [], []
    t = 0
    for a in range(k):
        for b in range(k):
            for c in range(k):
                flip = np.array([a % 2, b % 2, c % 2], dtype=bool)
                polar = np.where(flip, -1.0, 1.0)
                axial = np.array([polar[1] * polar[2], polar[0] * polar[2],
                                  polar[0] * polar[1]])
                p = np.where(flip, size - pos0, pos0) + size * np.array([a, b, c])
                pos.append(p)
                vel.append(vel0 * polar)
                omg.append(omg0 * axial)
                rad.append(rad0)
                hi.append(hi0 + t * nb)
                hj.append(hj0 + t * nb)
                hh.append(np.concatenate([hh0[:, :3] * polar, hh0[:, 3:] * axial], axis=1))
                t += 1
    pos, vel, omg, rad = (np.concatenate(x) for x in (pos, vel, omg, rad))
    hi, hj, hh = np.concatenate(hi), np.concatenate(hj), np.concatenate(hh)
    keep = np.ones(len(rad), bool)
    surplus = len(rad) - n_target
    if surplus > 0:
        keep[np.random.default_rng(seed + 1).choice(len(rad), surplus, replace=False)] = False
    new_id = np.cumsum(keep) - 1
    ok = keep[hi] & keep[hj]
    s = System(pos[keep], rad[keep], walls=Walls.box(0.0, size * k), vel=vel[keep],
               omg=omg[keep], hist_pairs=(new_id[hi[ok]], new_id[hj[ok]], hh[ok]))
    from .scenes.compaction import is_equilibrated
    s.walls.servo(PRESSURE)
    while s.steps < SETTLE_MAX:
        s.run(SETTLE_CHUNK)
        ok_eq, sig, ub = is_equilibrated(s, PRESSURE, stress_tol=0.02, unbalanced_tol=0.05)
        if progress is not None:
            progress(s, sig, ub)
        if ok_eq:
            break
    return s


def bench_packing(n, seed=0, progress=None):
    """The cached dense packing of n grains (built on first use)."""
    path = cache_dir() / f"packing_n{n}_seed{seed}.npz"
    if path.exists():
        return _load(path), True
    k = max(1, math.ceil((n / BASE_MAX) ** (1.0 / 3.0)))
    base = compact_sample(math.ceil(n / k ** 3), seed, progress)
    s = base if k == 1 else tile(base, k, n, seed, progress)
    if k == 1 and s.n != n:
        raise RuntimeError("internal: wrong particle count")
    _save(path, s)
    return _load(path), False


def run_bench(particles, steps, threads=None, seed=0, progress=None, repeat=3,
              eta_r=None, free_top=False, switches=True):
    """Time `steps` steps of the dense packing `repeat` times in a row (the trajectory
    goes on) and keep the fastest: the machine is shared, and the minimum of repeats is the
    least disturbed measurement (as timeit does). Returns the result dict.

    Physics switches (issue 6): eta_r sets the rolling coefficient of the run (0: the scene
    needs no rolling spring); free_top lifts the top wall away from the grains (fixed, out
    of reach: a free surface); switches=False runs the rolling kernel and every present
    wall for every grain anyway (the reference the switches are measured against: the
    state must come out bit-identical)."""
    import dataclasses

    import numba
    if threads is not None:
        numba.set_num_threads(int(threads))
    compile_s, cache_state = _compile_probe()
    system, cached = bench_packing(particles, seed, progress)
    system.walls.servo(PRESSURE)
    if eta_r is not None:
        system.law = dataclasses.replace(system.law, eta_r=float(eta_r))
    if free_top:
        system.walls.fix([5])
        system.walls.pos[5] = float((system.pos[:, 2] + system.rad).max()) + 20 * system.skin
    if not switches:
        system.force_rolling = system.law.alpha_r > 0.0 and system.law.alpha_s > 0.0
        system.skip_unreached_walls = False
    system.run(1)  # touch every array once (page faults) before timing
    walls = []
    for _ in range(max(1, int(repeat))):
        t0 = time.perf_counter()
        system.run(steps)
        walls.append(time.perf_counter() - t0)
    wall = min(walls)
    from .dem import diagnostics as dg
    from .dem.spectrum import spectral_time_step
    from .dem.timestep import critical_time_step
    sha = system.state_sha256()
    t0 = time.perf_counter()
    dt_spectral, _ = spectral_time_step(system)  # both read the state, change nothing
    spectral_s = time.perf_counter() - t0
    dt_gershgorin = critical_time_step(system)[0]
    return {
        "particles": int(system.n),
        "steps": int(steps),
        "dt": float(system.dt),
        "contacts_per_particle": float(dg.contacts_per_particle(system)),
        "_coordination_grain_grain": float(dg.coordination_number(system)),
        "wall_s": float(wall),
        "particle_steps_per_s": float(system.n * steps / wall),
        "compile_s": float(compile_s),
        "threads": int(numba.get_num_threads()),
        "peak_rss_mb": float(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0),
        "state_sha256": sha,
        "dt_gershgorin": float(dt_gershgorin),
        "dt_spectral": float(dt_spectral),
        "spectral_s": float(spectral_s),
        # beyond the fixed keys, printed only in the human-readable form
        "_compile": cache_state,
        "_packing_cached": bool(cached),
        "_rebuilds": int(system.rebuilds),
        "_all_wall_s": walls,
        "_cores": os.cpu_count(),
        "_switches": (f"{'on' if switches else 'off'} (rolling kernel "
                      f"{'on' if system.rolling else 'off'}, walls computed: "
                      f"{int(system.wall_on.sum())} of 6)"),
    }


JSON_KEYS = ("particles", "steps", "dt", "contacts_per_particle", "wall_s",
             "particle_steps_per_s", "compile_s", "threads", "peak_rss_mb", "state_sha256",
             "dt_gershgorin", "dt_spectral", "spectral_s")


def format_json(result):
    return json.dumps({k: result[k] for k in JSON_KEYS})


def format_text(r):
    return "\n".join([
        f"particles              {r['particles']}",
        f"steps                  {r['steps']}",
        f"dt                     {r['dt']:.4e} s (critical steps of the packing: Gershgorin "
        f"{r['dt_gershgorin']:.4e} s, spectral {r['dt_spectral']:.4e} s, ratio "
        f"{r['dt_spectral'] / r['dt_gershgorin']:.3f}; Lanczos {r['spectral_s']:.2f} s)",
        f"contacts per particle  {r['contacts_per_particle']:.3f} (grain-grain only: "
        f"{r['_coordination_grain_grain']:.3f})",
        f"wall time              {r['wall_s']:.3f} s (fastest of "
        f"{', '.join(f'{w:.3f}' for w in r['_all_wall_s'])} s)",
        f"particle-steps / s     {r['particle_steps_per_s']:.4e}",
        f"JIT compile            {r['compile_s']:.2f} s ({r['_compile']})",
        f"threads                {r['threads']} (cores: {r['_cores']})",
        f"peak RSS               {r['peak_rss_mb']:.0f} MB",
        f"physics switches       {r['_switches']}",
        f"packing                {'from cache' if r['_packing_cached'] else 'built now'}",
        f"neighbour rebuilds     {r['_rebuilds']}",
        f"state sha256           {r['state_sha256']}",
    ])
