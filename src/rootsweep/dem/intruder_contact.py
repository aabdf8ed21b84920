"""Force of the intruder on one grain: one function per shape, chosen by the intruder's
representation (one call site in simulate.py).

analytic (``analytic_on_grain``): one contact with the closest feature of the cone +
          cylinder (rigid surface law, Kn = Ec R_p), one spring slot per grain;
sphere_chain (``chain_contact.chain_on_grain``): the cone as a rigid surface plus one
          sphere-sphere contact per chain sphere the grain overlaps.
"""

from numba import njit

from .chain_contact import chain_on_grain
from .intruder import I_REP, REP_CHAIN, SLOT, intruder_gap
from .surface_contact import surface_on_grain


@njit(cache=True)
def analytic_on_grain(px, py, pz, r_p, vx, vy, vz, wx, wy, wz, intr, hrow,
                      dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling):
    """The analytic cone + cylinder on one grain; returns what ``intruder_on_grain`` does.
    hrow: the grain's spring row (slot 0), cleared when the grain is off the surface."""
    gap, nx, ny, nz, on_tip = intruder_gap(px, py, pz, r_p, intr)
    if gap < 0.0:
        return surface_on_grain(gap, nx, ny, nz, on_tip, r_p, vx, vy, vz, wx, wy, wz, intr,
                                hrow, 0, dt, ec, alpha_s, alpha_r, tan_phi, eta_r,
                                rolling) + (0,)
    for c in range(SLOT - 1):
        hrow[c] = 0.0
    return (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0)


@njit(cache=True)
def intruder_on_grain(px, py, pz, r_p, vx, vy, vz, wx, wy, wz, intr, hrow,
                      dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling):
    """Returns (force on the grain (3), torque on it (3), reaction on the tip (3), on the
    shaft (3), touching the tip (0/1), shaft contacts, deepest overlap / smaller radius,
    slots overflowed (0/1)).  hrow: the grain's spring row, updated in place."""
    if intr[I_REP] == REP_CHAIN:
        return chain_on_grain(px, py, pz, r_p, vx, vy, vz, wx, wy, wz, intr, hrow,
                              dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling)
    return analytic_on_grain(px, py, pz, r_p, vx, vy, vz, wx, wy, wz, intr, hrow,
                             dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling)
