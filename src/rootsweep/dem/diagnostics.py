"""State diagnostics: contact list, energies, unbalanced force, stresses, porosity.

These run between chunks of steps (output intervals), never inside the step loop.
Reductions are serial loops in a fixed order, so they are thread-count independent.
"""

import math

import numpy as np
from numba import njit

from .contact_law import stiffnesses
from .walls import ABSENT, wall_areas, wall_gap


@njit(cache=True, inline="always")
def _branch2(pos, i, j, sk, length):
    """Squared length of the branch from i to the image x_j + sk L of j."""
    d2 = 0.0
    for a in range(3):
        d2 += (pos[j, a] + sk[a] * length[a] - pos[i, a]) ** 2
    return d2


@njit(cache=True)
def image_contacts(pos, rad, row, pj, shift, length, hist):
    """Touching pairs of a list whose pair k joins i to the image x_j + shift[k] L of j
    (periodic.py; all shifts zero without images): (i, j, overlap, branch i -> j (3),
    shear spring (3), rolling spring (3))."""
    n = pos.shape[0]
    touching = np.zeros(pj.shape[0], dtype=np.bool_)
    for i in range(n):
        for k in range(row[i], row[i + 1]):
            touching[k] = _branch2(pos, i, pj[k], shift[k], length) < (rad[i] + rad[pj[k]]) ** 2
    cnt = int(touching.sum())
    ci, cj, delta = np.empty(cnt, dtype=np.int64), np.empty(cnt, dtype=np.int64), np.empty(cnt)
    branch, shear, roll = np.empty((cnt, 3)), np.empty((cnt, 3)), np.empty((cnt, 3))
    owner = np.repeat(np.arange(n), np.diff(row))  # the row (grain i) of every pair k
    for q, k in enumerate(np.flatnonzero(touching)):
        i, j = owner[k], pj[k]
        ci[q] = i
        cj[q] = j
        delta[q] = rad[i] + rad[j] - math.sqrt(_branch2(pos, i, j, shift[k], length))
        for a in range(3):
            branch[q, a] = pos[j, a] + shift[k, a] * length[a] - pos[i, a]
            shear[q, a] = hist[k, a]
            roll[q, a] = hist[k, 3 + a]
    return ci, cj, delta, branch, shear, roll


def active_contacts(pos, rad, row, pj, hist):
    """Touching pairs of a list without images: see image_contacts."""
    return image_contacts(pos, rad, row, pj, np.zeros((len(pj), 3), dtype=np.int64),
                          np.zeros(3), hist)


def contact_table(system):
    """Active contacts of a System as a dict of arrays (original particle ids in i/j)."""
    s = system
    ci, cj, delta, branch, shear, roll = active_contacts(s.pos, s.rad, s.row, s.pj, s.hist)
    kn = stiffnesses(s.rad[ci], s.rad[cj], s.law.Ec, 0.0, 0.0)[0]  # Kn only
    fn = kn * delta
    normal = branch / np.linalg.norm(branch, axis=1)[:, None] if len(ci) else branch
    force = fn[:, None] * normal + shear
    return dict(i=s.ids[ci], j=s.ids[cj], index_i=ci, index_j=cj, overlap=delta,
                normal_force=fn, normal=normal, force=force, shear_force=shear,
                rolling_moment=roll, branch=branch)


@njit(cache=True)
def wall_contacts(pos, rad, wall_pos, wall_mode, ec):
    """Grain-wall contacts: (particle index, wall, overlap, normal force magnitude)."""
    n = pos.shape[0]
    cnt = 0
    for i in range(n):
        for w in range(6):
            if wall_mode[w] != ABSENT and wall_gap(pos[i, w // 2], rad[i], wall_pos[w], w % 2) < 0:
                cnt += 1
    pi = np.empty(cnt, dtype=np.int64)
    pw = np.empty(cnt, dtype=np.int64)
    ov = np.empty(cnt)
    fm = np.empty(cnt)
    q = 0
    for i in range(n):
        for w in range(6):
            if wall_mode[w] == ABSENT:
                continue
            g = wall_gap(pos[i, w // 2], rad[i], wall_pos[w], w % 2)
            if g < 0:
                pi[q] = i
                pw[q] = w
                ov[q] = -g
                fm[q] = -g * stiffnesses(rad[i], rad[i], ec, 0.0, 0.0)[0]  # Kn only
                q += 1
    return pi, pw, ov, fm


def kinetic_energy(system):
    """Translational + rotational kinetic energy from the stored (half-step) velocities."""
    s = system
    v2 = np.einsum("ij,ij->i", s.vel, s.vel)
    w2 = np.einsum("ij,ij->i", s.omg, s.omg)
    return float(0.5 * np.sum(v2 / s.inv_m) + 0.5 * np.sum(w2 / s.inv_i))


def elastic_energy(system):
    """Energy stored in the normal, shear and rolling springs and in the walls."""
    s = system
    c = contact_table(s)
    ri, rj = s.rad[c["index_i"]], s.rad[c["index_j"]]
    kn, ks, kr = stiffnesses(ri, rj, s.law.Ec, s.law.alpha_s, s.law.alpha_r)
    e = 0.5 * np.sum(kn * c["overlap"] ** 2)
    if ks.size and s.law.alpha_s > 0:
        e += 0.5 * np.sum(np.einsum("ij,ij->i", c["shear_force"], c["shear_force"]) / ks)
    if kr.size and s.law.alpha_r > 0 and s.law.alpha_s > 0:
        e += 0.5 * np.sum(np.einsum("ij,ij->i", c["rolling_moment"], c["rolling_moment"]) / kr)
    pi, pw, ov, fm = wall_contacts(s.pos, s.rad, s.walls.pos, s.walls.mode, s.law.Ec)
    e += 0.5 * np.sum(fm * ov)
    return float(e)


def region_mean_stress(system, mask, porosity, planes=()):
    """Mean stress [Pa] carried by the grains of a region (mask over the system's grains):
    Love-Weber with the grain-centred split of every grain-grain contact (half of f . l to
    each grain), over the region's volume (its solid volume / (1 - porosity)).

    planes: walls that are symmetry planes (a quarter chamber's x_min, y_min): a grain's
    contact with one stands for the contact with its mirror image, whose half of f . l is
    the normal force times the grain centre's distance to the plane."""
    s = system
    c = contact_table(s)
    fl = 0.5 * np.einsum("ij,ij->i", c["force"], c["branch"])
    inside = np.asarray(mask, dtype=bool)
    load = fl[inside[c["index_i"]]].sum() + fl[inside[c["index_j"]]].sum()
    if len(planes):
        pi, pw, ov, fm = wall_contacts(s.pos, s.rad, s.walls.pos, s.walls.mode, s.law.Ec)
        on = inside[pi] & np.isin(pw, np.asarray(planes))
        load += float(np.sum(fm[on] * (s.rad[pi[on]] - ov[on])))
    volume = np.sum(4.0 / 3.0 * np.pi * s.rad[inside] ** 3) / (1.0 - porosity)
    return float(load / (3.0 * volume)) if volume > 0 else float("nan")


def unbalanced_force_ratio(system):
    """Mean resultant force on the particles over the mean contact force (Yade's measure)."""
    s = system
    c = contact_table(s)
    pi, pw, ov, fm = wall_contacts(s.pos, s.rad, s.walls.pos, s.walls.mode, s.law.Ec)
    forces = np.concatenate([np.linalg.norm(c["force"], axis=1), fm])
    if forces.size == 0 or forces.mean() == 0.0:
        return math.inf
    return float(np.linalg.norm(s.frc, axis=1).mean() / forces.mean())


def wall_stresses(system):
    """Normal stress on each wall (Pa, compression positive) from the last step's forces."""
    s = system
    areas = wall_areas(s.walls.pos)
    return s.walls.force / areas


def love_weber_stress(system):
    """Average stress tensor of the box, sum over contacts of (x_c - x_p) (x) f_c / V.

    Includes the wall contacts, so that in equilibrium it equals the stress given by the
    wall forces.  Compression positive (soil mechanics sign)."""
    s = system
    c = contact_table(s)
    # internal contacts: sum over both grains of -(x_c - x_p) (x) f = f_on_j (x) branch_ij
    sig = np.einsum("ca,cb->ab", c["force"], c["branch"])
    pi, pw, ov, fm = wall_contacts(s.pos, s.rad, s.walls.pos, s.walls.mode, s.law.Ec)
    for p, w, o, f in zip(pi, pw, ov, fm):
        a = w // 2
        out = -1.0 if w % 2 == 0 else 1.0  # outward normal of the wall
        lever = np.zeros(3)
        lever[a] = out * (s.rad[p] - 0.5 * o)
        force = np.zeros(3)
        force[a] = -out * f  # the wall pushes the grain inward
        sig -= np.outer(force, lever)
    return 0.5 * (sig + sig.T) / box_volume(s.walls.pos)


def box_volume(wall_pos):
    return float((wall_pos[1] - wall_pos[0]) * (wall_pos[3] - wall_pos[2])
                 * (wall_pos[5] - wall_pos[4]))


def porosity(system):
    """1 - solid volume / box volume (spheres inside the walls; overlaps neglected)."""
    s = system
    vs = np.sum(4.0 / 3.0 * math.pi * s.rad ** 3)
    return float(1.0 - vs / box_volume(s.walls.pos))


def coordination_number(system):
    """Mean number of contacts per particle (grain-grain contacts only)."""
    c = contact_table(system)
    return 2.0 * len(c["i"]) / len(system.rad)


def contacts_per_particle(system):
    """All contacts a grain has (grain-grain counted once per grain, plus grain-wall) per
    grain: (2 C_gg + C_gw) / N."""
    s = system
    c = contact_table(s)
    pi, pw, ov, fm = wall_contacts(s.pos, s.rad, s.walls.pos, s.walls.mode, s.law.Ec)
    return (2.0 * len(c["i"]) + len(pi)) / s.n


def local_porosity(pos, rad, box, centre_xy, radius, z_lo, z_hi, samples=200_000, seed=0,
                   inner=0.0):
    """Porosity of the soil in the cylinder of ``radius`` about the vertical axis through
    ``centre_xy`` between heights z_lo and z_hi, cut by the box (wall positions x-, x+, y-, y+,
    z-, z+: a quarter chamber's cylinder is its quarter), by Monte Carlo: the fraction of
    ``samples`` uniform points of the region that lie in no grain, with its binomial standard
    error sqrt(n (1 - n) / samples). Returns (porosity, standard error). The whole box's
    porosity hides where the pores are: a packing's wall zones are loose, so the soil the tip
    meets can be denser or looser than the target (docs/reproduction/far_field/).
    inner > 0: the ring between inner and radius (the same points as the cylinder's when 0)."""
    from scipy.spatial import cKDTree
    rng = np.random.default_rng(seed)
    lo = np.array([max(box[0], centre_xy[0] - radius), max(box[2], centre_xy[1] - radius),
                   max(box[4], z_lo)])
    hi = np.array([min(box[1], centre_xy[0] + radius), min(box[3], centre_xy[1] + radius),
                   min(box[5], z_hi)])
    if np.any(hi <= lo):
        raise ValueError("local_porosity: the cylinder does not meet the box")
    pts = np.empty((0, 3))
    while len(pts) < samples:  # rejection from the bounding box of cylinder and box
        p = lo + (hi - lo) * rng.random((2 * samples, 3))
        rho = np.hypot(p[:, 0] - centre_xy[0], p[:, 1] - centre_xy[1])
        inside = (rho <= radius) & (rho >= inner)
        pts = np.concatenate([pts, p[inside]])
    pts = pts[:samples]
    near = (pos[:, 2] > lo[2] - rad) & (pos[:, 2] < hi[2] + rad) & \
        (np.hypot(pos[:, 0] - centre_xy[0], pos[:, 1] - centre_xy[1]) < radius + rad)
    c, r = pos[near], rad[near]
    solid = np.zeros(samples, dtype=bool)
    if len(c):  # every sample point within some grain's radius of its centre
        hits = cKDTree(pts).query_ball_point(c, r)
        solid[np.concatenate([np.asarray(h, dtype=np.int64) for h in hits])] = True
    n = float(np.mean(~solid))
    return n, math.sqrt(n * (1.0 - n) / samples)


def tip_slab(box, z_tip, d_root, depth_root=5.0):
    """(z_lo, z_hi) [m] of the soil ahead of a tip at height z_tip: from depth_root D_root
    below it (less where the base is nearer, keeping 1 D_root above it; all the soil below
    the tip where that leaves none) up to the tip. ValueError when the tip is at or below
    the base."""
    z_lo = max(box[4] + d_root, z_tip - depth_root * d_root)
    if z_lo >= z_tip:  # a slab thinner than 1 D_root below the tip: all of it
        z_lo = float(box[4])
    if z_lo >= z_tip:
        raise ValueError("tip_slab: the intruder's tip is at or below the base")
    return float(z_lo), float(z_tip)


def tip_porosity(pos, rad, box, intr, radius_root=1.0, depth_root=5.0, samples=200_000):
    """(porosity, standard error) of the soil ahead of the intruder's tip: local_porosity
    within radius_root D_root of its axis over tip_slab (the slab `rootsweep soil` rings),
    seed 0 (the same state gives the same number: a resumed compaction judges as the
    uninterrupted one)."""
    from .intruder import I_AX, I_AY, I_R, I_ZTIP
    d_root = 2.0 * float(intr[I_R])
    z_lo, z_hi = tip_slab(box, float(intr[I_ZTIP]), d_root, depth_root)
    return local_porosity(pos, rad, box, (float(intr[I_AX]), float(intr[I_AY])),
                          radius_root * d_root, z_lo, z_hi, samples=samples, seed=0)
