"""Synthetic stored files for the analysis and plot tests (no simulation).

``write_run`` writes a run file with exactly the variables, coordinates and attributes of
``rootsweep.cli._penetrate``; ``write_packing`` and ``write_triaxial`` the contract variables
of the packing and triaxial files (DESIGN.md section 4).
"""

import math

import numpy as np
import xarray as xr

from rootsweep import store

WALLS = ["x_min", "x_max", "y_min", "y_max", "z_min", "z_max"]
D50 = 1e-3


def ar1_noise(rng, m, s, phi=0.9):
    """m values of an AR(1) series of stationary SD s and lag-1 correlation phi (a run's
    correlated fluctuations: write_run's ``noise``), drawn from rng."""
    e, x = np.zeros(m), 0.0
    for i in range(m):
        x = phi * x + rng.normal() * s * math.sqrt(1 - phi ** 2)
        e[i] = x
    return e


def write_run(path, mode, ratio, force, sem_force=None, mean_tip_contact_force=None,
              D_chamber=None, velocity=1.0, particles=5000, wall_seconds=10.0, steps=20000,
              n_time=120, seed=0, ramp=0.0, run_seed=0, below_end=None, sector="full",
              noise=None, travel_windows=3.0):
    """A run file as ``rootsweep penetrate`` writes it (raw series only).

    The force (growth: tip; push: tip + shaft) rises over the first quarter of the records,
    then stays at ``force`` with an alternating +/- a pattern, a = sem_force sqrt(m - 1) for
    the m = 3/4 n_time plateau records: the steady test (MSER start at the plateau) gives
    exactly mean ``force`` and blocking SEM ``sem_force``. The travel is 3 x the steady
    test's minimum window (1 D_root, or 10 D50 below D_root/D50 = 1), so the run is steady;
    ``ramp`` > 0 adds a linear rise of that fraction over the plateau (an unsteady run);
    ``below_end`` [m]: the soil left below the tip at the end of the travel (tip_start_gap =
    travel + below_end; default one D_root); ``sector`` 'quarter': a quarter chamber's file
    (the forces a quarter of the body's ``force``, the pressure the same); ``noise``: a
    relative series added to the plateau instead of the alternating pattern (length n_time
    - n_time // 4); ``travel_windows``: the travel in steady-test minimum windows (3 by
    default; the plateau, the last 3/4 of it, passes its own test from 4/3 on)."""
    rng = np.random.default_rng(seed)
    d_root = ratio * D50
    area = math.pi * d_root ** 2 / 4
    sem_force = 0.02 * force if sem_force is None else sem_force
    if mean_tip_contact_force is None:
        mean_tip_contact_force = force / 3.0
    if D_chamber is None:
        D_chamber = max(20 * d_root, 136 * D50)
    travel = travel_windows * (d_root if ratio >= 1.0 else 10.0 * D50)
    t = np.linspace(0.0, travel / velocity, n_time)
    depth = velocity * t
    k = n_time // 4
    m = n_time - k
    total = np.empty(n_time)
    total[:k] = force * np.linspace(0.0, 0.5, k)
    a = sem_force * math.sqrt(m - 1)
    total[k:] = force + (a * np.where(np.arange(m) % 2 == 0, 1.0, -1.0) if noise is None
                         else force * np.asarray(noise, dtype=float))
    total[k:] += force * ramp * np.linspace(-0.5, 0.5, m)
    share = 0.7 if mode == "push" else 1.0
    pressure = total / area
    total = total * (0.25 if sector == "quarter" else 1.0)  # the simulated body's
    tip = share * total
    shaft = total - tip
    ds = xr.Dataset({
        "depth": ("time", depth, {"units": "m"}),
        "tip_force": ("time", tip, {"units": "N", "long_name":
                      "axial force of the grains on the tip, mean over the record interval"}),
        "shaft_force": ("time", shaft, {"units": "N"}),
        "pressure": ("time", pressure, {"units": "Pa", "long_name":
                     "growth: tip force / area; push: (tip + shaft) / area"}),
        "tip_pressure": ("time", share * pressure, {"units": "Pa"}),
        "total_pressure": ("time", pressure, {"units": "Pa"}),
        "tip_contacts": ("time", rng.integers(1, 20, n_time), {"units": "1"}),
        "shaft_contacts": ("time", rng.integers(0, 50, n_time), {"units": "1"}),
        "kinetic_energy": ("time", np.abs(rng.standard_normal(n_time)) * 1e-9, {"units": "J"}),
        "max_overlap": ("time", np.full(n_time, 0.01), {"units": "1", "long_name":
                        "largest overlap / smaller radius in the last step"}),
        "wall_stress": (("time", "wall"), np.full((n_time, 6), 1e5), {"units": "Pa"}),
        "tip_contact_force": ("contact", np.full(50, float(mean_tip_contact_force)),
                              {"units": "N"}),
        "tip_contact_record": ("contact", rng.integers(0, n_time, 50), {"units": "1",
                               "long_name": "index along time of the record"}),
    }, coords={"time": ("time", t, {"units": "s"}), "wall": ("wall", WALLS, {"units": "1"})})
    cfg = {"penetration": {"mode": mode, "velocity": velocity}}
    ds.attrs.update(store.provenance(cfg, 2, wall_seconds, steps, particles))
    ds.attrs.update(
        mode=mode, ratio=float(ratio), D_root=d_root, D50=D50, D_chamber=float(D_chamber),
        velocity=float(velocity), representation="analytic", particles=particles,
        seed=int(run_seed), stop_reason="steady", max_travel=float(depth[-1]),
        particle_steps_per_s=particles * steps / wall_seconds, inertial_number=1e-3,
        dt=1e-8, walls="fixed", sector=sector, chain_spacing=0.25, packing="synthetic.h5",
        records=n_time,
        tip_start_gap=float(depth[-1]) + (d_root if below_end is None else float(below_end)))
    return store.write(ds, path)


def write_packing(path, n_contacts=4000, mean_force=0.1, seed=1):
    """A packing file whose normal forces follow an exponential tail of mean ~mean_force."""
    rng = np.random.default_rng(seed)
    n = 500
    fn = rng.gamma(1.5, mean_force / 1.5, n_contacts)
    ds = xr.Dataset({
        "position": (("particle", "xyz"), rng.random((n, 3)) * 0.01, {"units": "m"}),
        "radius": ("particle", np.full(n, D50 / 2), {"units": "m"}),
        "velocity": (("particle", "xyz"), np.zeros((n, 3)), {"units": "m s-1"}),
        "angular_velocity": (("particle", "xyz"), np.zeros((n, 3)), {"units": "rad s-1"}),
        "contact_i": ("contact", rng.integers(0, n, n_contacts), {"units": "1"}),
        "contact_j": ("contact", rng.integers(0, n, n_contacts), {"units": "1"}),
        "normal_force": ("contact", fn, {"units": "N"}),
        "shear_force": (("contact", "xyz"), np.zeros((n_contacts, 3)), {"units": "N"}),
        "rolling_moment": (("contact", "xyz"), np.zeros((n_contacts, 3)), {"units": "N m"}),
        "wall_position": ("wall", np.array([0, .01, 0, .01, 0, .01]), {"units": "m"}),
        "wall_stress": ("wall", np.full(6, 1e5), {"units": "Pa"}),
    }, coords={"xyz": ("xyz", ["x", "y", "z"], {"units": "1"}),
               "wall": ("wall", WALLS, {"units": "1"})})
    ds.attrs.update(store.provenance({"sample": {}}, 2, 1.0, 100, n))
    ds.attrs.update(porosity=0.39, mean_stress=1e5, coordination_number=4.5,
                    unbalanced_force_ratio=0.005, dt=1e-8, D50=D50, pressure_target=1e5)
    return store.write(ds, path)


def write_triaxial(path, phi_deg=36.0):
    s3 = 1e5
    eps = np.linspace(0, 0.1, 50)
    s1 = s3 * (1 + 2 * (1 - np.exp(-eps / 0.02)))
    ds = xr.Dataset({
        "axial_strain": ("step", eps, {"units": "1"}),
        "volumetric_strain": ("step", 0.1 * eps, {"units": "1"}),
        "sigma1": ("step", s1, {"units": "Pa"}),
        "sigma3": ("step", np.full(50, s3), {"units": "Pa"}),
    }, coords={"step": ("step", np.arange(50) * 100, {"units": "1"})})
    ds.attrs.update(store.provenance({"sample": {}}, 2, 1.0, 5000, 500))
    ds.attrs.update(friction_angle_deg=float(phi_deg), paper_friction_angle_deg=38.1)
    return store.write(ds, path)


def force_law(ratio):
    """Forces following the paper's picture: ~ratio^0.15 below 1, ~ratio^2 above [N]."""
    ratio = np.asarray(ratio, dtype=float)
    return np.where(ratio < 1, 0.2 * ratio ** 0.15, 0.2 * ratio ** 2)


SWEEP_RATIOS = (0.03, 0.05, 0.1, 0.3, 0.5, 2.0, 4.0, 6.8, 10.0, 15.0)


def write_study(root, push=True, sensitivity=True, seed=0):
    """A whole synthetic study under root: runs, packing, triaxial, sensitivity runs.
    Returns a dict of the paths."""
    rng = np.random.default_rng(seed)
    runs, growth = [], {}
    for k, r in enumerate(SWEEP_RATIOS):
        f = growth[r] = float(force_law(r) * np.exp(0.05 * rng.standard_normal()))
        runs.append(write_run(root / "runs" / "growth" / f"r{r:g}.h5", "growth", r, f,
                              particles=int(3000 + 1000 * r), seed=k))
    if push:
        for r, red in ((0.1, 0.704), (6.8, 0.077)):
            f = growth[r] / (1 - red)
            runs.append(write_run(root / "runs" / "push" / f"r{r:g}.h5", "push", r, f,
                                  seed=100 + int(10 * r)))
    out = dict(runs=runs, packing=write_packing(root / "packings" / "p.h5"),
               triaxial=write_triaxial(root / "triaxial" / "p.h5"),
               sensitivity_chamber=[], sensitivity_velocity=[])
    if sensitivity:
        f68 = float(force_law(6.8))
        for c in (10, 15, 20, 25):
            out["sensitivity_chamber"].append(write_run(
                root / "runs" / "sens_chamber" / f"c{c}.h5", "growth", 6.8,
                f68 * (1 + 0.5 / c), D_chamber=c * 6.8 * D50, seed=200 + c))
        for v in (0.1, 0.5, 1.0, 2.0, 5.0):
            out["sensitivity_velocity"].append(write_run(
                root / "runs" / "sens_velocity" / f"v{v:g}.h5", "growth", 6.8,
                f68 * (1 + 0.05 * v ** 2), velocity=v, seed=300 + int(10 * v)))
    return out
