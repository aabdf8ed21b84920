"""Force of the intruder on one grain, for either representation (one kernel, one call site).

analytic: one contact with the closest feature of the cone + cylinder (rigid surface law,
          Kn = Ec R_p), one spring slot per grain;
sphere_chain: the cone as a rigid surface (slot keyed KEY_CONE) plus one sphere-sphere
          contact (eqs. 1-4, R2 = D_root / 2) per chain sphere the grain overlaps, each
          with its own slot keyed by the sphere's lattice index.
"""

import math

from numba import njit

from .contact_law import sphere_pair_geometry, sphere_pair_law, sphere_surface
from .accumulate import add6
from .intruder import (I_AX, I_AY, I_CS, I_K, I_R, I_REP, I_VSHAFT, I_VTIP, KEY_CONE,
                       REP_CHAIN, SLOT, intruder_gap)
from .sphere_chain import chain_index_range, chain_layout, find_slot, release_slots


@njit(cache=True)
def _keep_springs(hrow, b, s0, s1, s2, m0, m1, m2):
    """Store a contact's shear force (3) and rolling moment (3) in slot columns b..b+5."""
    hrow[b] = s0
    hrow[b + 1] = s1
    hrow[b + 2] = s2
    hrow[b + 3] = m0
    hrow[b + 4] = m1
    hrow[b + 5] = m2


@njit(cache=True)
def intruder_on_grain(px, py, pz, r_p, vx, vy, vz, wx, wy, wz, intr, hrow,
                      dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling):
    """Returns (force on the grain (3), torque on it (3), reaction on the tip (3), on the
    shaft (3), touching the tip (0/1), shaft contacts, deepest overlap / smaller radius,
    slots overflowed (0/1)).  hrow: the grain's spring row, updated in place."""
    fx = fy = fz = tx = ty = tz = 0.0
    tfx = tfy = tfz = sfx = sfy = sfz = 0.0
    ntip = nshaft = worst = 0.0
    overflow = 0
    R = intr[I_R]
    chain = intr[I_REP] == REP_CHAIN
    k = int(intr[I_K])
    gap, nx, ny, nz, on_tip = intruder_gap(px, py, pz, r_p, intr)
    q = 0
    # chain layout now, and the lattice spheres [a, b_] (and the moving one) in reach
    ax = intr[I_AX]
    ay = intr[I_AY]
    reach = R + r_p
    s = intr[I_CS]
    a = 1
    b_ = 0
    touch_m = False
    zo = vl = z_m = key_m = 0.0
    if chain:
        rho = math.sqrt((px - ax) ** 2 + (py - ay) ** 2)
        zo, jlo, jhi, vl, z_m, key_m = chain_layout(intr)
        a, b_ = chain_index_range(pz, rho, reach, zo, s, jlo, jhi)
        if not math.isnan(z_m):
            touch_m = rho * rho + (pz - z_m) ** 2 < reach * reach
        release_slots(hrow, k, gap < 0.0, a, b_, key_m, touch_m)
        q = find_slot(hrow, k, KEY_CONE) if gap < 0.0 else -1
        if gap < 0.0 and q < 0:
            overflow = 1
    if gap < 0.0 and q >= 0:
        vs = intr[I_VTIP] if on_tip else intr[I_VSHAFT]
        b = SLOT * q
        (_, delta, gfx, gfy, gfz, gtx, gty, gtz, s0, s1, s2, m0, m1, m2) = sphere_surface(
            gap, nx, ny, nz, r_p, vx, vy, vz, wx, wy, wz, 0.0, 0.0, vs,
            hrow[b], hrow[b + 1], hrow[b + 2], hrow[b + 3], hrow[b + 4], hrow[b + 5],
            dt, ec, alpha_s, alpha_r, tan_phi, eta_r, True, rolling)
        _keep_springs(hrow, b, s0, s1, s2, m0, m1, m2)
        fx, fy, fz, tx, ty, tz = add6(fx, fy, fz, tx, ty, tz, gfx, gfy, gfz, gtx, gty, gtz)
        if on_tip:
            tfx -= gfx  # reaction on the intruder
            tfy -= gfy
            tfz -= gfz
            ntip = 1.0
        else:
            sfx -= gfx
            sfy -= gfy
            sfz -= gfz
            nshaft = 1.0
        # the rigid-surface law has the grain's own stiffness Kn = Ec R_p, and its geometry
        # holds while the grain's centre is outside the body: measure against R_p (a tip far
        # thinner than the grain takes grain-scale forces, F / Kn independent of its radius)
        worst = delta / r_p
    elif not chain:
        for c in range(SLOT - 1):
            hrow[c] = 0.0
    if not chain:
        return (fx, fy, fz, tx, ty, tz, tfx, tfy, tfz, sfx, sfy, sfz, ntip, nshaft, worst,
                overflow)
    # the chain spheres (sphere_chain.py): i = the chain sphere, j = the grain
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
            _keep_springs(hrow, bs, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
            continue
        (cfx, cfy, cfz, _, _, _, tjx, tjy, tjz, s0, s1, s2, m0, m1, m2) = sphere_pair_law(
            delta, nx, ny, nz, a_c, a_g, R, r_p, 0.0, 0.0, vc, vx, vy, vz, 0.0, 0.0, 0.0,
            wx, wy, wz, hrow[bs], hrow[bs + 1], hrow[bs + 2], hrow[bs + 3], hrow[bs + 4],
            hrow[bs + 5], dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling)
        _keep_springs(hrow, bs, s0, s1, s2, m0, m1, m2)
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
