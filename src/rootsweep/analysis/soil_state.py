"""The soil a packing gives the intruder: porosity and contact network in rings about its axis.

A packing's box porosity says little about the soil the tip meets: walls loosen the grains
near them, and a refined packing's coarse shells carry a share of the pores of their own
(measured: the full 6.8 packings' soil within 2 D_root of the axis at 0.389 for a box at
0.407; the 15 quarter's at 0.42 for a box at 0.408, README "Ratio 15"). This module reads a
stored packing and reports, ring by ring about the intruder's axis over the soil below the
tip: the porosity (dem.diagnostics.local_porosity, Monte Carlo, cut by the box so a quarter
chamber's ring is its quarter), the grains' size, the mean coordination (grain-grain
contacts with a positive overlap, each grain's count) and the rattlers (grains without a
contact, which carry no load).
"""

from dataclasses import dataclass

import numpy as np

from ..dem.diagnostics import local_porosity, tip_slab


@dataclass
class Ring:
    inner: float        # m
    outer: float        # m
    porosity: float
    porosity_err: float  # binomial standard error of the Monte Carlo estimate
    grains: int         # grains whose centre lies in the ring and the slab
    mean_diameter: float  # m
    coordination: float  # contacts per grain (rattlers included)
    rattlers: float     # fraction of the grains without a contact


def contact_counts(pos, rad):
    """Grain-grain contacts of every grain: pairs closer than r_i + r_j (a positive overlap,
    the DEM's contact condition), found with a k-d tree over the largest reach."""
    from scipy.spatial import cKDTree
    pos = np.asarray(pos, dtype=float)
    rad = np.asarray(rad, dtype=float)
    if len(rad) < 2:
        return np.zeros(len(rad), dtype=np.int64)
    pairs = cKDTree(pos).query_pairs(2.0 * float(rad.max()), output_type="ndarray")
    if len(pairs) == 0:
        return np.zeros(len(rad), dtype=np.int64)
    d = np.linalg.norm(pos[pairs[:, 0]] - pos[pairs[:, 1]], axis=1)
    touching = pairs[d < rad[pairs[:, 0]] + rad[pairs[:, 1]]]
    return np.bincount(touching.ravel(), minlength=len(rad)).astype(np.int64)


def ring_profile(pos, rad, box, axis_xy, edges, z_lo, z_hi, samples=200_000, seed=0,
                 counts=None):
    """Rings between successive radii `edges` [m] about the vertical axis through axis_xy,
    over heights z_lo..z_hi, cut by the box (x-, x+, y-, y+, z-, z+). Contacts are counted over
    all grains (a grain at the ring's edge keeps its neighbours outside it); `counts`: those
    of contact_counts(pos, rad) when the caller has them already."""
    pos = np.asarray(pos, dtype=float)
    rad = np.asarray(rad, dtype=float)
    edges = [float(e) for e in edges]
    if len(edges) < 2 or any(b <= a for a, b in zip(edges[:-1], edges[1:])) or edges[0] < 0:
        raise ValueError(f"ring_profile: edges must rise from >= 0, got {edges}")
    z = contact_counts(pos, rad) if counts is None else np.asarray(counts)
    rho = np.hypot(pos[:, 0] - axis_xy[0], pos[:, 1] - axis_xy[1])
    slab = (pos[:, 2] >= z_lo) & (pos[:, 2] < z_hi)
    rings = []
    for a, b in zip(edges[:-1], edges[1:]):
        n, err = local_porosity(pos, rad, box, axis_xy, b, z_lo, z_hi, samples=samples,
                                seed=seed, inner=a)
        k = slab & (rho >= a) & (rho < b)
        m = int(k.sum())
        rings.append(Ring(a, b, n, err, m, float(2.0 * rad[k].mean()) if m else float("nan"),
                          float(z[k].mean()) if m else float("nan"),
                          float(np.mean(z[k] == 0)) if m else float("nan")))
    return rings


def packing_profile(ds, bands_root=(0.0, 0.5, 1.0, 2.0, 4.0, 8.0), depth_root=5.0,
                    samples=200_000):
    """ring_profile of a stored intruder packing (an xarray Dataset from store.read): rings
    in D_root about the intruder's axis, over the depth_root D_root of soil below its tip
    (less where the base is nearer, keeping 1 D_root above it; all the soil below the tip
    where that leaves none). Returns (rings, info)."""
    from ..dem.intruder import I_AX, I_AY, I_R, I_ZTIP
    intr = np.asarray(ds["intruder"].values, dtype=float)
    box = np.asarray(ds["wall_position"].values, dtype=float)
    d_root = 2.0 * float(intr[I_R])
    if not d_root > 0:
        raise ValueError("packing_profile: the packing has no intruder (a plain packing)")
    pos = np.asarray(ds["position"].values, dtype=float)
    rad = np.asarray(ds["radius"].values, dtype=float)
    tip = float(intr[I_ZTIP])
    try:
        z_lo = tip_slab(box, tip, d_root, depth_root)[0]
    except ValueError:
        raise ValueError("packing_profile: the intruder's tip is at or below the base") \
            from None
    reach = np.hypot(max(box[1] - intr[I_AX], intr[I_AX] - box[0]),
                     max(box[3] - intr[I_AY], intr[I_AY] - box[2]))
    edges = [e * d_root for e in bands_root if e * d_root <= reach]
    z = contact_counts(pos, rad)
    rings = ring_profile(pos, rad, box, (intr[I_AX], intr[I_AY]), edges, z_lo, tip,
                         samples=samples, counts=z)
    info = dict(grains=len(rad), d_root=d_root, z_lo=z_lo, z_hi=tip,
                coordination=float(z.mean()), rattlers=float(np.mean(z == 0)),
                box_porosity=float(ds.attrs.get("porosity", float("nan"))))
    return rings, info


def format_profile(rings, info):
    d = info["d_root"]
    lines = [f"{info['grains']} grains, box porosity {info['box_porosity']:.4f}, coordination "
             f"{info['coordination']:.3f}, rattlers {100 * info['rattlers']:.1f} %; soil "
             f"{(info['z_hi'] - info['z_lo']) / d:.2f} D_root below the tip",
             "| ring [D_root] | porosity | grains | mean diameter [mm] | coordination | "
             "rattlers |", "|---|---|---|---|---|---|"]
    for r in rings:
        lines.append(f"| {r.inner / d:g}-{r.outer / d:g} | {r.porosity:.3f} +/- "
                     f"{r.porosity_err:.3f} | {r.grains} | {1e3 * r.mean_diameter:.2f} | "
                     f"{r.coordination:.2f} | {100 * r.rattlers:.1f} % |")
    return "\n".join(lines)
