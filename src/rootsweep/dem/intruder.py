"""The intruder: a cylinder of radius R with a conic tip of half-angle alpha (analytic).

The body is axisymmetric about a vertical axis through (ax, ay); the apex is at height
z_tip and the tip points down (-z). In the meridian half-plane (rho, zeta = z - z_tip) the
body is the convex region  0 <= zeta <= zeta_top,  rho <= min(zeta tan(alpha), R):  the
flank is the segment from the apex (0, 0) to the rim (R, h), h = R / tan(alpha), and the
shaft the segment from the rim up to (R, zeta_top).  Because the body is convex and
axisymmetric, the closest surface point of any sphere centre lies in the centre's own
meridian half-plane, so the exact sphere-body contact (flank, apex, rim, shaft) reduces to
the distance from a point to two segments in 2-D.

Parameter vector ``intr`` (float64):
    [0] active (0/1)  [1] ax  [2] ay  [3] z_tip  [4] R  [5] tan(alpha)  [6] zeta_top
    [7] velocity of the tip surface along z   [8] velocity of the shaft surface along z
    [9] representation (REP_ANALYTIC or REP_CHAIN)   [10..15] the sphere chain's layout
    (see sphere_chain.py; zero for the analytic body)

The body is closed at zeta_top by a flat disc.  For the sphere-chain representation the
analytic part is the cone alone (zeta_top = h, its top disc belongs to the tip) and the shaft
is a chain of spheres of radius R on the axis (sphere_chain.py).

Grain-intruder springs live in ``ihist`` (n, 7 K): K slots per grain of 6 springs (shear
force, rolling moment on the grain) and a key naming the intruder part that owns it (the
analytic body uses one slot for the whole surface).
"""

import math

import numpy as np
from numba import njit

from .contact_law import stiffnesses

(I_ACTIVE, I_AX, I_AY, I_ZTIP, I_R, I_TAN, I_ZTOP, I_VTIP, I_VSHAFT, I_REP,
 I_CS, I_CZ, I_CREF, I_CTOP, I_CPUSH, I_K) = range(16)
NINTR = 16
REP_ANALYTIC = 0.0
REP_CHAIN = 1.0
SLOT = 7  # columns per spring slot: 6 springs + key
KEY_EMPTY = 4.0e15  # key of a free slot (exact in float64)
KEY_CONE = -4.0e15  # key of the cone's slot in the sphere-chain representation

# accumulated reactions on the intruder (per-block partials and run sums)
A_TIP_FX, A_TIP_FY, A_TIP_FZ, A_SHAFT_FX, A_SHAFT_FY, A_SHAFT_FZ, A_NTIP, A_NSHAFT = range(8)
NACC = 8


def make_intruder(axis_xy, z_tip, d_root, half_angle_deg, z_top, v_tip=0.0, v_shaft=0.0):
    """The parameter vector of an intruder (see module docstring)."""
    if not (0.0 < half_angle_deg < 90.0):
        raise ValueError(f"half_angle_deg = {half_angle_deg} must be in (0, 90)")
    p = np.zeros(NINTR)
    p[I_ACTIVE] = 1.0
    p[I_AX], p[I_AY] = axis_xy
    p[I_ZTIP] = z_tip
    p[I_R] = 0.5 * d_root
    p[I_TAN] = math.tan(math.radians(half_angle_deg))
    p[I_ZTOP] = z_top - z_tip
    p[I_VTIP] = v_tip
    p[I_VSHAFT] = v_shaft
    p[I_K] = 1.0
    return p


def padded(intr):
    """An intruder vector stored by an older version (9 entries): analytic, one slot."""
    intr = np.asarray(intr, dtype=float)
    if intr.shape[0] == NINTR:
        return intr.copy()
    p = np.zeros(NINTR)
    p[:intr.shape[0]] = intr
    p[I_K] = 1.0
    return p


def empty_springs(n, k):
    """Spring storage of n grains with k slots each, all free."""
    h = np.zeros((n, SLOT * k))
    h[:, SLOT - 1::SLOT] = KEY_EMPTY
    return h


def no_intruder():
    p = np.zeros(NINTR)
    p[I_K] = 1.0
    return p


@njit(cache=True)
def intruder_gap(px, py, pz, r_p, intr):
    """Signed gap between a sphere and the intruder, outward unit normal at the closest
    point (pointing from the body to the sphere centre), and whether the closest point is
    on the tip (flank, apex or rim) rather than the shaft.

    Returns (gap, nx, ny, nz, on_tip); gap = +inf when clearly out of reach."""
    big = np.inf
    R = intr[I_R]
    dx = px - intr[I_AX]
    dy = py - intr[I_AY]
    zeta = pz - intr[I_ZTIP]
    ztop = intr[I_ZTOP]
    reach = R + r_p
    rho2 = dx * dx + dy * dy
    if rho2 >= reach * reach or zeta <= -r_p or zeta >= ztop + r_p:
        return big, 0.0, 0.0, 0.0, False
    rho = math.sqrt(rho2)
    tan_a = intr[I_TAN]
    h = R / tan_a
    # flank: apex (0, 0) -> rim (R, h)
    l2 = R * R + h * h
    t = (rho * R + zeta * h) / l2
    if t < 0.0:
        t = 0.0
    elif t > 1.0:
        t = 1.0
    qa_r = t * R
    qa_z = t * h
    da = math.sqrt((rho - qa_r) ** 2 + (zeta - qa_z) ** 2)
    # shaft: rim (R, h) -> (R, ztop)
    tb = zeta
    if tb < h:
        tb = h
    elif tb > ztop:
        tb = ztop
    db = math.sqrt((rho - R) ** 2 + (zeta - tb) ** 2)
    # top disc: (0, ztop) -> (R, ztop)
    tc = rho if rho < R else R
    dc = math.sqrt((rho - tc) ** 2 + (zeta - ztop) ** 2)
    if da <= db and da <= dc:
        q_r, q_z, d = qa_r, qa_z, da
        fn_r = h / math.sqrt(l2)  # outward normal of the flank
        fn_z = -R / math.sqrt(l2)
        on_tip = True
    elif db <= dc:
        q_r, q_z, d = R, tb, db
        fn_r = 1.0
        fn_z = 0.0
        on_tip = intr[I_REP] == REP_CHAIN  # the chain's cone has no shaft of its own
    else:
        q_r, q_z, d = tc, ztop, dc
        fn_r = 0.0
        fn_z = 1.0
        on_tip = intr[I_REP] == REP_CHAIN
    inside = zeta >= 0.0 and zeta <= ztop and rho <= min(zeta * tan_a, R)
    if d > 1e-12 * R:
        n_r = rho - q_r
        n_z = zeta - q_z
        norm = math.sqrt(n_r * n_r + n_z * n_z)
        n_r /= norm
        n_z /= norm
        if inside:
            n_r = -n_r
            n_z = -n_z
    else:
        # the centre is on the surface (to round-off): the feature's outward normal
        n_r = fn_r
        n_z = fn_z
    gap = (-d if inside else d) - r_p
    if rho > 1e-12 * R:
        er_x = dx / rho
        er_y = dy / rho
    else:  # on the axis (to round-off; rho^2 may have underflowed): any radial direction
        er_x = 1.0
        er_y = 0.0
    return gap, n_r * er_x, n_r * er_y, n_z, on_tip


@njit(cache=True)
def intruder_contacts(pos, rad, intr, ec):
    """Grains touching the intruder now: (index, on tip, normal force magnitude)."""
    n = pos.shape[0]
    idx = np.empty(n, dtype=np.int64)
    tip = np.empty(n, dtype=np.bool_)
    fn = np.empty(n)
    c = 0
    for i in range(n):
        gap, _, _, _, on_tip = intruder_gap(pos[i, 0], pos[i, 1], pos[i, 2], rad[i], intr)
        if gap < 0.0:
            idx[c] = i
            tip[c] = on_tip
            fn[c] = -gap * stiffnesses(rad[i], rad[i], ec, 0.0, 0.0)[0]  # eq. 4, Kn only
            c += 1
    return idx[:c], tip[:c], fn[:c]
