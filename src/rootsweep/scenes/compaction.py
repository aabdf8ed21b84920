"""Isotropic compaction with six servo-controlled frictionless walls."""

import math

import numpy as np

from ..dem import diagnostics as dg
from ..dem.system import ContactLaw, InstabilityError, System, Walls


def is_equilibrated(system, pressure, stress_tol=0.01, unbalanced_tol=0.01, walls=None):
    """Every wall (or the walls listed: a quarter's symmetry planes are fixed and carry the
    pressure less the intruder's share) within stress_tol of the target and unbalanced force
    below unbalanced_tol."""
    sig = dg.wall_stresses(system)
    held = sig if walls is None else sig[list(walls)]
    ok_walls = bool(np.all(np.abs(held - pressure) <= stress_tol * pressure))
    ub = dg.unbalanced_force_ratio(system)
    return ok_walls and ub < unbalanced_tol, sig, ub


def equilibrate(system, pressure, chunk=500, max_steps=2_000_000, stress_tol=0.01,
                unbalanced_tol=0.01, progress=None):
    """Run the servo until equilibrium; returns the steps taken. Raises if it never gets
    there within max_steps."""
    system.walls.servo(pressure)
    start = system.steps
    while system.steps - start < max_steps:
        system.run(chunk)
        ok, sig, ub = is_equilibrated(system, pressure, stress_tol, unbalanced_tol)
        if progress is not None:
            progress(system, sig, ub)
        if ok:
            return system.steps - start
    raise InstabilityError(
        f"compaction did not reach equilibrium in {max_steps} steps: wall stresses "
        f"{np.round(sig / 1e3, 2)} kPa (target {pressure / 1e3} kPa), unbalanced force "
        f"{ub:.3g}. Raise max_steps or the servo gain.")
