"""Loose, non-overlapping clouds of polydisperse spheres in a cubic box."""

import math

import numpy as np

from ..dem.system import ConfigError, check_range


def uniform_radii(n, d50, spread, rng):
    """Radii uniform in [(1 - spread), (1 + spread)] x D50/2: symmetric, so the median
    diameter is D50."""
    check_range("psd.spread", spread, 0, 1, hi_open=True)
    return 0.5 * d50 * rng.uniform(1.0 - spread, 1.0 + spread, size=n)


def psd_radii(n, psd, d50, rng):
    """Radii from a PSD spec: {'kind': 'uniform', 'spread': s} or
    {'kind': 'table', 'diameters': [...], 'passing': [...]} (cumulative fraction by number)."""
    kind = psd.get("kind", "uniform")
    if kind == "uniform":
        return uniform_radii(n, d50, psd.get("spread", 0.3), rng)
    if kind == "table":
        d = np.asarray(psd["diameters"], float)
        p = np.asarray(psd["passing"], float)
        if len(d) != len(p) or len(d) < 2 or np.any(np.diff(d) <= 0) or np.any(np.diff(p) < 0):
            raise ConfigError("psd.diameters must increase and psd.passing must not decrease")
        if p[0] != 0.0 or p[-1] != 1.0:
            raise ConfigError("psd.passing must run from 0 to 1")
        med = float(np.interp(0.5, p, d))
        if abs(med - d50) > 1e-6 * d50:
            raise ConfigError(f"psd: the median diameter of the table is {med:.6g} m, "
                              f"not D50 = {d50:.6g} m")
        return 0.5 * np.interp(rng.uniform(size=n), p, d)
    raise ConfigError(f"psd.kind = {kind!r}: allowed 'uniform' or 'table'")


def lattice_cloud(radii, rng, gap=0.05):
    """Place spheres at random sites of a simple cubic lattice with spacing
    2 R_max (1 + gap), jittered inside their cells (never overlapping).

    Returns (positions, box side); the box is [0, side]^3."""
    pos, side, _ = lattice_box_cloud(radii, rng, 1.0, gap)
    return pos, side


def lattice_box_cloud(radii, rng, aspect=1.0, gap=0.05, porosity=0.4):
    """As lattice_cloud, in a box whose compacted shape is height / width = aspect.

    The servo walls close in on the cloud at about one speed each (their speed is capped),
    so the cloud must exceed the compacted box by the same distance along every axis, not
    by the same factor: m x m x (m + dz) sites, dz = round((aspect - 1) W / s), with W the
    compacted width the solid volume gives at `porosity` and s the lattice spacing.
    Returns (positions, width, height); the box is [0, width]^2 x [0, height]."""
    n = len(radii)
    rmax = float(np.max(radii))
    s = 2.0 * rmax * (1.0 + gap)
    solid = float(np.sum(4.0 / 3.0 * math.pi * np.asarray(radii, float) ** 3))
    width = (solid / (1.0 - porosity) / aspect) ** (1.0 / 3.0)
    dz = max(0, int(round((aspect - 1.0) * width / s))) if aspect > 1.0 else 0
    m = 1
    while m * m * (m + dz) < n:
        m += 1
    mz = m + dz
    sites = rng.permutation(m * m * mz)[:n]
    k = np.stack(np.unravel_index(sites, (m, m, mz)), axis=1).astype(float)
    free = 0.5 * s - radii[:, None]  # room for jitter inside the cell
    jitter = rng.uniform(-1.0, 1.0, size=(n, 3)) * free
    pos = (k + 0.5) * s + jitter
    return pos, m * s, mz * s
