"""The soil's friction angle without walls (issue 13): compaction into a periodic cell and a
drained triaxial test of it.

Compaction follows the chamber's protocol (scenes/sample.py) with the cell's three sides
as the servo walls: a non-overlapping lattice cloud of N grains fills a periodic cube; the
cell is servo-controlled to the confining pressure at the starting contact friction, the
friction is lowered while the porosity is above the target, then Table I's friction is
restored and the cell re-equilibrated (every axis within stress_tol of the pressure,
unbalanced force below unbalanced_tol). No wall loosens the grains next to it, so the
paper's porosity 0.39 is reachable.

Triaxial test: the cell's axial side (z) shortens at a constant engineering strain rate set
by the inertial number (as scenes/triaxial.py), the two lateral sides are held at sigma3 by
the cell's stress servo; stresses are the Love-Weber sum over the contacts (no walls).
"""

import dataclasses
import math
import time

import numpy as np

from ..dem.periodic_system import C_LVEL, C_MODE, PeriodicSystem
from ..dem.periodic_cell import MODE_RATE
from ..dem.system import ConfigError, InstabilityError, check_range
from .cloud import lattice_box_cloud, psd_radii
from .sample import law_from


def periodic_cloud(smp, grains):
    """(positions, radii, cell side) of a non-overlapping lattice cloud of `grains` grains
    of the sample's PSD; the lattice tiles the cell, so no pair overlaps across a face."""
    n = int(check_range("grains", grains, 8, 10_000_000))
    rng = np.random.default_rng(smp["seed"])
    rad = psd_radii(n, smp["psd"], smp["D50"], rng)
    pos, side, height = lattice_box_cloud(rad, rng, 1.0)
    return pos, rad, np.array([side, side, height])


def _equilibrated(s, p, stress_tol, unbalanced_tol, stress_factor=1.0, ub_factor=1.0):
    sig = s.stress
    ub = s.unbalanced_force_ratio()
    ok = bool(np.all(np.abs(sig - p) <= stress_factor * stress_tol * p)) and \
        ub < ub_factor * unbalanced_tol
    return ok, sig, ub


def compact_periodic(smp, grains, progress=None):
    """Compact `grains` grains of the sample section into a periodic cell at
    sample.pressure and sample.porosity. Returns (PeriodicSystem, info)."""
    t0 = time.perf_counter()
    pos, rad, sides = periodic_cloud(smp, grains)
    p = smp["pressure"]
    c = smp["compaction"]
    tol, ub_tol = smp["stress_tol"], smp["unbalanced_tol"]
    phi = c["friction_start_deg"]
    s = PeriodicSystem(pos, rad, sides, density=smp["density"],
                       law=law_from(smp["contact"], phi), damping=smp["damping"],
                       safety=min(smp["safety"], 0.5))
    # the sides close in no faster than the chamber's walls (compaction.max_wall_speed)
    s.max_strain_step = min(s.max_strain_step, c["max_wall_speed"] * s.dt / sides.min())
    s.servo(p)
    stages = []

    def chunk(stage):
        s.run(c["chunk"])
        res = _equilibrated(s, p, tol, ub_tol)
        if progress is not None:
            progress(s, stage, res[1], res[2])
        if s.steps > c["max_steps"]:
            raise InstabilityError(
                f"periodic compaction stage '{stage}' did not finish within "
                f"compaction.max_steps = {c['max_steps']} steps: cell stresses "
                f"{np.round(res[1] / 1e3, 2)} kPa, unbalanced force {res[2]:.3g}, porosity "
                f"{s.porosity():.4f}. Raise sample.compaction.max_steps.")
        return res

    while not _equilibrated(s, p, tol, ub_tol, 1.0, 10.0)[0] or s.steps == 0:
        chunk(f"compaction at {phi:.2f} deg")
    stages.append(("compaction", phi, s.steps, s.porosity()))
    target = smp["porosity"]
    if s.porosity() < target - smp["porosity_tol"]:
        raise ConfigError(
            f"sample.porosity = {target}: periodic compaction at the starting friction "
            f"({phi} deg) already gives porosity {s.porosity():.4f}, below the target. Raise "
            f"sample.compaction.friction_start_deg (allowed [0, 90)).")
    tan_phi = math.tan(math.radians(phi))
    while s.porosity() > target and tan_phi > 0.0:
        tan_phi = 0.0 if tan_phi < 1e-3 else tan_phi * c["friction_factor"]
        phi = math.degrees(math.atan(tan_phi))
        s.law = dataclasses.replace(s.law, phi_c_deg=phi)
        for _ in range(3):
            chunk(f"friction lowered to {phi:.2f} deg")
        stages.append(("lower friction", phi, s.steps, s.porosity()))
    while tan_phi == 0.0 and s.porosity() > target:
        if chunk("frictionless")[0] or _equilibrated(s, p, tol, ub_tol, 3.0, 10.0)[0]:
            break
    if s.porosity() > target + smp["porosity_tol"]:
        raise ConfigError(
            f"sample.porosity = {target} cannot be reached with this PSD: frictionless "
            f"compaction of a periodic cell to {p / 1e3:g} kPa gives porosity "
            f"{s.porosity():.4f}. Raise sample.porosity (allowed (0.26, 0.6)) or widen the PSD.")
    s.law = law_from(smp["contact"])
    while not chunk("friction restored")[0]:
        pass
    stages.append(("equilibrium", smp["contact"]["phi_c_deg"], s.steps, s.porosity()))
    return s, {"wall_seconds": time.perf_counter() - t0, "stages": stages}


def run_triaxial_periodic(s, sigma3, d50, inertial_number=1e-3, max_axial_strain=0.2,
                          record_every=500, progress=None):
    """Drained triaxial compression of a compacted PeriodicSystem (modified in place).
    Returns a dict of records (axial and volumetric strain, sigma1, sigma3, steps)."""
    t0 = time.perf_counter()
    rate = inertial_number / (d50 * math.sqrt(s.density / sigma3))
    lz0 = float(s.length[2])
    vol0 = s.volume
    s.servo(sigma3, axes=(0, 1))
    s.cell[C_MODE, 2] = MODE_RATE
    s.cell[C_LVEL, 2] = -rate * lz0  # constant engineering strain rate
    rec = {k: [] for k in ("axial_strain", "volumetric_strain", "sigma1", "sigma3", "steps")}
    while True:
        s.run(record_every)
        sig = s.stress
        rec["axial_strain"].append((lz0 - float(s.length[2])) / lz0)
        rec["volumetric_strain"].append((vol0 - s.volume) / vol0)
        rec["sigma1"].append(float(sig[2]))
        rec["sigma3"].append(float(0.5 * (sig[0] + sig[1])))
        rec["steps"].append(s.steps)
        if progress is not None:
            progress(s, rec)
        if rec["axial_strain"][-1] >= max_axial_strain:
            break
    return dict(records={k: np.asarray(v) for k, v in rec.items()}, strain_rate=rate,
                inertial_number=inertial_number, wall_seconds=time.perf_counter() - t0)
