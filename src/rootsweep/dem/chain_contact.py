"""The sphere-chain intruder as a shape (sphere_chain.py: its layout): the force of the
intruder on one grain, the cone as a rigid surface (slot keyed KEY_CONE) plus one
sphere-sphere contact (eqs. 1-4, R2 = D_root / 2) per chain sphere the grain overlaps, each
with its own slot keyed by the sphere's lattice index."""

import math

from numba import njit

from .contact_law import sphere_pair_geometry, sphere_pair_law
from .intruder import I_AX, I_AY, I_CS, I_K, I_R, I_VTIP, KEY_CONE, SLOT, intruder_gap
from .sphere_chain import chain_index_range, chain_layout, find_slot, release_slots
from .surface_contact import keep_springs, surface_on_grain


@njit(cache=True)
def chain_on_grain(px, py, pz, r_p, vx, vy, vz, wx, wy, wz, intr, hrow,
                   dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling):
    """Returns (force on the grain (3), torque on it (3), reaction on the tip (3), on the
    shaft (3), touching the tip (0/1), shaft contacts, deepest overlap / smaller radius,
    slots overflowed (0/1)).  hrow: the grain's spring row (slots keyed), updated in place."""
    fx = fy = fz = tx = ty = tz = 0.0
    tfx = tfy = tfz = sfx = sfy = sfz = 0.0
    ntip = nshaft = worst = 0.0
    overflow = 0
    R = intr[I_R]
    k = int(intr[I_K])
    gap, nx, ny, nz, on_tip = intruder_gap(px, py, pz, r_p, intr)
    # the chain's layout now, and the lattice spheres [a, b_] (and the moving one) in reach
    ax = intr[I_AX]
    ay = intr[I_AY]
    reach = R + r_p
    s = intr[I_CS]
    rho = math.sqrt((px - ax) ** 2 + (py - ay) ** 2)
    zo, jlo, jhi, vl, z_m, key_m = chain_layout(intr)
    a, b_ = chain_index_range(pz, rho, reach, zo, s, jlo, jhi)
    touch_m = False
    if not math.isnan(z_m):
        touch_m = rho * rho + (pz - z_m) ** 2 < reach * reach
    release_slots(hrow, k, gap < 0.0, a, b_, key_m, touch_m)
    q = find_slot(hrow, k, KEY_CONE) if gap < 0.0 else -1
    if gap < 0.0 and q < 0:
        overflow = 1
    if gap < 0.0 and q >= 0:  # the cone
        (fx, fy, fz, tx, ty, tz, tfx, tfy, tfz, sfx, sfy, sfz, ntip, nshaft,
         worst) = surface_on_grain(gap, nx, ny, nz, on_tip, r_p, vx, vy, vz, wx, wy, wz,
                                   intr, hrow, q, dt, ec, alpha_s, alpha_r, tan_phi, eta_r,
                                   rolling)
    # the chain spheres: i = the chain sphere, j = the grain
    nsph = b_ - a + 1 if b_ >= a else 0
    for m in range(nsph + (1 if touch_m else 0)):
        if m < nsph:
            key = float(a + m)
            zc = zo + (a + m) * s
            vc = vl
        else:
            key = key_m
            zc = z_m
            vc = intr[I_VTIP]
        qs = find_slot(hrow, k, key)
        if qs < 0:
            overflow = 1
            continue
        bs = SLOT * qs
        touch, delta, nx, ny, nz, a_c, a_g = sphere_pair_geometry(ax, ay, zc, px, py, pz, R, r_p)
        if not touch:  # apart: the contact has ended, its springs are cleared
            keep_springs(hrow, bs, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
            continue
        (cfx, cfy, cfz, _, _, _, tjx, tjy, tjz, s0, s1, s2, m0, m1, m2) = sphere_pair_law(
            delta, nx, ny, nz, a_c, a_g, R, r_p, 0.0, 0.0, vc, vx, vy, vz, 0.0, 0.0, 0.0,
            wx, wy, wz, hrow[bs], hrow[bs + 1], hrow[bs + 2], hrow[bs + 3], hrow[bs + 4],
            hrow[bs + 5], dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling)
        keep_springs(hrow, bs, s0, s1, s2, m0, m1, m2)
        fx += cfx  # the force on j, the grain
        fy += cfy
        fz += cfz
        tx += tjx
        ty += tjy
        tz += tjz
        sfx -= cfx
        sfy -= cfy
        sfz -= cfz
        nshaft += 1.0
        ratio = delta / min(r_p, R)
        if ratio > worst:
            worst = ratio
    return (fx, fy, fz, tx, ty, tz, tfx, tfy, tfz, sfx, sfy, sfz, ntip, nshaft, worst,
            overflow)
