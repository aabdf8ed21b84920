"""Critical time step of the explicit integrator, translational and rotational.

Linearised about a contact network, the packing is M q'' = -K q with q the translations u
and rotations phi of every sphere.  Leapfrog is stable for dt < 2 / omega_max, and
omega_max^2 = lambda_max(M^-1/2 K M^-1/2) is bounded by the block Gershgorin row sums of the
mass-scaled stiffness matrix.  For one contact (normal n, lever arms a_i, a_j) the
relative contact displacement is  u_j - u_i + a_i n x phi_i + a_j n x phi_j  and the
rolling rotation  P (phi_j - phi_i),  P = 1 - n n.  The 3x3 blocks have norms

    u-u: Kn       u-phi: a Ks       phi_i-phi_i: a_i^2 Ks + Kr    phi_i-phi_j: |a_i a_j Ks - Kr|

so the row sums of particle i over its contacts c are

    u_i:   sum_c Kn/m_i + Kn/sqrt(m_i m_j) + a_i Ks/sqrt(m_i I_i) + a_j Ks/sqrt(m_i I_j)
    phi_i: sum_c (a_i^2 Ks + Kr)/I_i + a_i Ks/sqrt(I_i m_i) + a_i Ks/sqrt(I_i m_j)
                 + |a_i a_j Ks - Kr|/sqrt(I_i I_j)

(plus Kn_wall/m_i per wall contact).  dt_crit = 2 / sqrt(max row sum) is a guaranteed
bound for the undamped linear system.  With alpha_r = 5 the rolling rows dominate: for equal
spheres the rotational row is 8.45 Kn/m per contact against 2.95 Kn/m for translation.
"""

import math

import numpy as np
from numba import njit

from .contact_law import stiffnesses
from .intruder import I_ACTIVE, I_AX, I_AY, I_CS, I_R, I_REP, REP_CHAIN, intruder_gap
from .sphere_chain import chain_index_range, chain_layout
from .walls import ABSENT, wall_gap


@njit(cache=True)
def _contact_rows(a_i, a_j, wi, wj, ui, uj, kn, ks, kr):
    """Row sums of particle i for one contact, in inverse masses w = 1/m and inverse
    inertias u = 1/I (zero for a held, kinematic grain: its rows and couplings vanish)."""
    row_u = kn * wi + kn * math.sqrt(wi * wj) + a_i * ks * math.sqrt(wi * ui) \
        + a_j * ks * math.sqrt(wi * uj)
    row_w = (a_i * a_i * ks + kr) * ui + a_i * ks * math.sqrt(ui * wi) \
        + a_i * ks * math.sqrt(ui * wj) + abs(a_i * a_j * ks - kr) * math.sqrt(ui * uj)
    return row_u, row_w


@njit(cache=True, inline="always")
def pair_rows(ru, rw, i, j, d, margin, rad, inv_m, inv_i, ec, alpha_s, alpha_r, shear,
              rolling):
    """Add the rows of the pair (i, j) at centre distance d (gap < margin) to ru, rw."""
    gap = d - rad[i] - rad[j]
    if gap >= margin:
        return
    delta = max(-gap, 0.0)
    kn, ks, kr = stiffnesses(rad[i], rad[j], ec, alpha_s, alpha_r)
    if not shear:
        ks = 0.0
    if not rolling:
        kr = 0.0
    a_i = rad[i] - 0.5 * delta
    a_j = rad[j] - 0.5 * delta
    u, w = _contact_rows(a_i, a_j, inv_m[i], inv_m[j], inv_i[i], inv_i[j], kn, ks, kr)
    ru[i] += u
    rw[i] += w
    u, w = _contact_rows(a_j, a_i, inv_m[j], inv_m[i], inv_i[j], inv_i[i], kn, ks, kr)
    ru[j] += u
    rw[j] += w


@njit(cache=True)
def gershgorin_rows(pos, rad, inv_m, inv_i, row, pj, shift, length, margin, ec, alpha_s,
                    alpha_r, shear, rolling, wall_pos, wall_mode, intr):
    """Row sums (translation, rotation) of every particle over pairs with gap < margin;
    pair k joins i to the image x_j + shift[k] L of j (periodic.py; zeros without images)."""
    n = pos.shape[0]
    ru = np.zeros(n)
    rw = np.zeros(n)
    for i in range(n):
        for k in range(row[i], row[i + 1]):
            j = pj[k]
            d = 0.0
            for a in range(3):
                d += (pos[j, a] + shift[k, a] * length[a] - pos[i, a]) ** 2
            pair_rows(ru, rw, i, j, math.sqrt(d), margin, rad, inv_m, inv_i, ec, alpha_s,
                      alpha_r, shear, rolling)
        for w in range(6):
            if wall_mode[w] == ABSENT:
                continue
            if wall_gap(pos[i, w // 2], rad[i], wall_pos[w], w % 2) < margin:
                ru[i] += stiffnesses(rad[i], rad[i], ec, alpha_s, alpha_r)[0] * inv_m[i]
        if intr[I_ACTIVE] != 0.0:
            gap = intruder_gap(pos[i, 0], pos[i, 1], pos[i, 2], rad[i], intr)[0]
            if gap < margin:
                # a rigid frictional surface: the grain's own rows only (the body is held)
                kn, ks, kr = stiffnesses(rad[i], rad[i], ec, alpha_s, alpha_r)
                if not shear:
                    ks = 0.0
                if not rolling:
                    kr = 0.0
                a = rad[i] - 0.5 * max(-gap, 0.0)
                u, w = _contact_rows(a, 0.0, inv_m[i], 0.0, inv_i[i], 0.0, kn, ks, kr)
                ru[i] += u
                rw[i] += w
            if intr[I_REP] == REP_CHAIN:
                # every chain sphere within reach: eq. 4 with R2 = D_root/2, body held
                r_c = intr[I_R]
                s = intr[I_CS]
                rho = math.sqrt((pos[i, 0] - intr[I_AX]) ** 2 + (pos[i, 1] - intr[I_AY]) ** 2)
                reach = r_c + rad[i] + margin
                zo, jlo, jhi, _, z_m, _ = chain_layout(intr)
                a_, b_ = chain_index_range(pos[i, 2], rho, reach, zo, s, jlo, jhi)
                nc = b_ - a_ + 1 if b_ >= a_ else 0
                if not math.isnan(z_m) and rho * rho + (pos[i, 2] - z_m) ** 2 < reach * reach:
                    nc += 1
                if nc > 0:
                    kn, ks, kr = stiffnesses(rad[i], r_c, ec, alpha_s, alpha_r)
                    if not shear:
                        ks = 0.0
                    if not rolling:
                        kr = 0.0
                    u, w = _contact_rows(rad[i], 0.0, inv_m[i], 0.0, inv_i[i], 0.0, kn, ks, kr)
                    ru[i] += nc * u
                    rw[i] += nc * w
    return ru, rw


def critical_time_step(system, margin=0.0):
    """(dt_crit, binding) for the current contact network of a System; binding names the
    degree of freedom that limits it ('rotation' or 'translation')."""
    law = system.law
    ru, rw = gershgorin_rows(system.pos, system.rad, system.inv_m, system.inv_i, system.row,
                             system.pj, np.zeros((len(system.pj), 3), dtype=np.int64),
                             np.zeros(3), margin, law.Ec, law.alpha_s, law.alpha_r,
                             law.tan_phi > 0.0, system.rolling, system.walls.pos,
                             system.walls.mode, system.intr)
    mu = ru.max() if ru.size else 0.0
    mw = rw.max() if rw.size else 0.0
    if max(mu, mw) <= 0.0:
        return math.inf, "none"
    binding = "rotation" if mw > mu else "translation"
    return 2.0 / math.sqrt(max(mu, mw)), binding


def a_priori_time_step(rad, density, law, coordination, rolling=True):
    """dt_crit assuming every sphere has ``coordination`` contacts with the worst-case
    partner (the smallest or the largest sphere), for scenes whose network is not yet built
    (a loose cloud).  Same Gershgorin bound as critical_time_step."""
    rad = np.asarray(rad, dtype=float)
    rmin, rmax = float(rad.min()), float(rad.max())
    worst = 0.0
    for r_i in (rmin, rmax):
        for r_j in (rmin, rmax):
            m_i = 4.0 / 3.0 * math.pi * density * r_i ** 3
            m_j = 4.0 / 3.0 * math.pi * density * r_j ** 3
            kn, ks, kr = stiffnesses(r_i, r_j, law.Ec, law.alpha_s, law.alpha_r)
            if not law.tan_phi > 0:
                ks = 0.0
            if not (rolling and law.eta_r > 0):
                kr = 0.0
            i_i = 0.4 * m_i * r_i ** 2
            i_j = 0.4 * m_j * r_j ** 2
            u, w = _contact_rows(r_i, r_j, 1 / m_i, 1 / m_j, 1 / i_i, 1 / i_j, kn, ks, kr)
            worst = max(worst, u, w)
    return 2.0 / math.sqrt(coordination * worst)
