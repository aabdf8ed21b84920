"""A grain against the intruder's rigid surface (cone or cylinder), the contact both intruder
shapes share: the rigid-surface law (contact_law.sphere_surface, Kn = Ec R_p, eqs. 1-4) with
the grain's springs kept in one slot of its spring row."""

from numba import njit

from .accumulate import add6
from .contact_law import sphere_surface
from .intruder import I_VSHAFT, I_VTIP, SLOT


@njit(cache=True)
def keep_springs(hrow, b, s0, s1, s2, m0, m1, m2):
    """Store a contact's shear force (3) and rolling moment (3) in slot columns b..b+5."""
    hrow[b] = s0
    hrow[b + 1] = s1
    hrow[b + 2] = s2
    hrow[b + 3] = m0
    hrow[b + 4] = m1
    hrow[b + 5] = m2


@njit(cache=True)
def surface_on_grain(gap, nx, ny, nz, on_tip, r_p, vx, vy, vz, wx, wy, wz, intr, hrow, q,
                     dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling):
    """The surface contact at gap < 0 (normal n towards the grain) with its springs in slot
    q; the surface moves along the axis at the tip's or the shaft's speed. Returns (force
    on the grain (3), torque on it (3), reaction on the tip (3), on the shaft (3), touching
    the tip (0/1), touching the shaft (0/1), overlap / R_p)."""
    fx = fy = fz = tx = ty = tz = 0.0
    tfx = tfy = tfz = sfx = sfy = sfz = 0.0
    ntip = nshaft = 0.0
    vs = intr[I_VTIP] if on_tip else intr[I_VSHAFT]
    b = SLOT * q
    (_, delta, gfx, gfy, gfz, gtx, gty, gtz, s0, s1, s2, m0, m1, m2) = sphere_surface(
        gap, nx, ny, nz, r_p, vx, vy, vz, wx, wy, wz, 0.0, 0.0, vs,
        hrow[b], hrow[b + 1], hrow[b + 2], hrow[b + 3], hrow[b + 4], hrow[b + 5],
        dt, ec, alpha_s, alpha_r, tan_phi, eta_r, True, rolling)
    keep_springs(hrow, b, s0, s1, s2, m0, m1, m2)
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
    return (fx, fy, fz, tx, ty, tz, tfx, tfy, tfz, sfx, sfy, sfz, ntip, nshaft, delta / r_p)
