"""Critical time step from the spectrum of the contact network (issue 14).

Linearised about the current contacts, the packing obeys M q'' = -K q (q: translations u
and rotations phi of every sphere) and leapfrog is stable for dt < 2 / sqrt(lambda_max),
lambda_max the largest eigenvalue of the mass- and inertia-scaled stiffness
A = M^-1/2 K M^-1/2.  `timestep.py` bounds lambda_max by Gershgorin row sums (guaranteed,
loose); here it is computed by Lanczos iterations (ARPACK through
scipy.sparse.linalg.eigsh) on a matrix-free product with A.

The stiffness is the elastic part of eqs. 1-4 for every touching pair: with the contact
point's relative displacement

    D = u_j - u_i + a_i n x phi_i + a_j n x phi_j          (the kinematics of eq. 2)

and the rolling rotation theta = P (phi_j - phi_i), P = 1 - n n, the energy of one contact
is 1/2 D.C D + 1/2 Kr theta.theta with C = Kn n n + Ks P (eqs. 1-3, Kn Ks Kr of eq. 4).
Its gradient gives the generalized forces

    dE/du_j = C D = -dE/du_i,   dE/dphi_k = -a_k n x C D (k = i, j),
    dE/dphi_j = Kr theta = -dE/dphi_i  (rolling part),

which is what `stiffness_product` sums.  A rigid surface (wall, cone, chain sphere) is the
body i held still; the walls are frictionless (normal spring only), as in `simulate.py`.
Left out: the geometric stiffness of the pre-stress (turning of n under load, of relative
size delta / R) and the plastic caps of eqs. 2-3 (which only soften a contact).
"""

import math

import numpy as np
from numba import njit
from scipy.sparse.linalg import LinearOperator, eigsh

from .contact_law import stiffnesses
from .intruder import I_ACTIVE, I_AX, I_AY, I_CS, I_R, I_REP, REP_CHAIN, intruder_gap
from .sphere_chain import chain_index_range, chain_layout
from .walls import ABSENT, wall_gap


@njit(cache=True)
def _contact_product(y, i, j, q, nx, ny, nz, a_i, a_j, kn, ks, kr, held_i):
    """Add one contact's K q to y (i held: its rows are not written, its q is zero)."""
    # D = u_j - u_i + a_i n x phi_i + a_j n x phi_j
    dx = q[j, 0]
    dy = q[j, 1]
    dz = q[j, 2]
    dx += a_j * (ny * q[j, 5] - nz * q[j, 4])
    dy += a_j * (nz * q[j, 3] - nx * q[j, 5])
    dz += a_j * (nx * q[j, 4] - ny * q[j, 3])
    tx = q[j, 3]
    ty = q[j, 4]
    tz = q[j, 5]
    if not held_i:
        dx += -q[i, 0] + a_i * (ny * q[i, 5] - nz * q[i, 4])
        dy += -q[i, 1] + a_i * (nz * q[i, 3] - nx * q[i, 5])
        dz += -q[i, 2] + a_i * (nx * q[i, 4] - ny * q[i, 3])
        tx -= q[i, 3]
        ty -= q[i, 4]
        tz -= q[i, 5]
    dn = dx * nx + dy * ny + dz * nz
    cx = kn * dn * nx + ks * (dx - dn * nx)  # C D, eqs. 1-2
    cy = kn * dn * ny + ks * (dy - dn * ny)
    cz = kn * dn * nz + ks * (dz - dn * nz)
    tn = tx * nx + ty * ny + tz * nz
    rx = kr * (tx - tn * nx)  # Kr P theta, eq. 3
    ry = kr * (ty - tn * ny)
    rz = kr * (tz - tn * nz)
    # n x C D
    mx = ny * cz - nz * cy
    my = nz * cx - nx * cz
    mz = nx * cy - ny * cx
    y[j, 0] += cx
    y[j, 1] += cy
    y[j, 2] += cz
    y[j, 3] += -a_j * mx + rx
    y[j, 4] += -a_j * my + ry
    y[j, 5] += -a_j * mz + rz
    if not held_i:
        y[i, 0] -= cx
        y[i, 1] -= cy
        y[i, 2] -= cz
        y[i, 3] += -a_i * mx - rx
        y[i, 4] += -a_i * my - ry
        y[i, 5] += -a_i * mz - rz


@njit(cache=True)
def stiffness_product(x, pos, rad, sqrt_inv_m, sqrt_inv_i, row, pj, ec, alpha_s, alpha_r,
                      shear, rolling, wall_pos, wall_mode, intr):
    """y = M^-1/2 K M^-1/2 x for x of shape (n, 6) (translation, rotation per sphere).

    Serial (one fixed summation order): the result does not depend on the thread count."""
    n = pos.shape[0]
    q = np.empty((n, 6))
    for i in range(n):
        for a in range(3):
            q[i, a] = x[i, a] * sqrt_inv_m[i]
            q[i, 3 + a] = x[i, 3 + a] * sqrt_inv_i[i]
    y = np.zeros((n, 6))
    for i in range(n):
        for k in range(row[i], row[i + 1]):
            j = pj[k]
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            dz = pos[j, 2] - pos[i, 2]
            d = math.sqrt(dx * dx + dy * dy + dz * dz)
            delta = rad[i] + rad[j] - d
            if delta <= 0.0:
                continue
            kn, ks, kr = stiffnesses(rad[i], rad[j], ec, alpha_s, alpha_r)
            if not shear:
                ks = 0.0
            if not rolling:
                kr = 0.0
            _contact_product(y, i, j, q, dx / d, dy / d, dz / d,
                             rad[i] - 0.5 * delta, rad[j] - 0.5 * delta, kn, ks, kr, False)
        for w in range(6):
            if wall_mode[w] == ABSENT:
                continue
            if wall_gap(pos[i, w // 2], rad[i], wall_pos[w], w % 2) < 0.0:
                y[i, w // 2] += stiffnesses(rad[i], rad[i], ec, alpha_s, alpha_r)[0] * q[i, w // 2]
        if intr[I_ACTIVE] != 0.0:
            gap, nx, ny, nz, _ = intruder_gap(pos[i, 0], pos[i, 1], pos[i, 2], rad[i], intr)
            if gap < 0.0:
                # the grain on a held rigid surface; n points from the surface to the grain
                kn, ks, kr = stiffnesses(rad[i], rad[i], ec, alpha_s, alpha_r)
                if not shear:
                    ks = 0.0
                if not rolling:
                    kr = 0.0
                _contact_product(y, i, i, q, nx, ny, nz, 0.0, rad[i] + 0.5 * gap,
                                 kn, ks, kr, True)
            if intr[I_REP] == REP_CHAIN:
                r_c = intr[I_R]
                s = intr[I_CS]
                ax = intr[I_AX]
                ay = intr[I_AY]
                rho = math.sqrt((pos[i, 0] - ax) ** 2 + (pos[i, 1] - ay) ** 2)
                reach = r_c + rad[i]
                zo, jlo, jhi, _, z_m, _ = chain_layout(intr)
                lo, hi = chain_index_range(pos[i, 2], rho, reach, zo, s, jlo, jhi)
                kn, ks, kr = stiffnesses(rad[i], r_c, ec, alpha_s, alpha_r)
                if not shear:
                    ks = 0.0
                if not rolling:
                    kr = 0.0
                for c in range(lo, hi + 2):
                    if c <= hi:
                        zc = zo + c * s
                    elif not math.isnan(z_m):
                        zc = z_m
                    else:
                        continue
                    dx = pos[i, 0] - ax
                    dy = pos[i, 1] - ay
                    dz = pos[i, 2] - zc
                    d = math.sqrt(dx * dx + dy * dy + dz * dz)
                    delta = reach - d
                    if delta <= 0.0 or d == 0.0:
                        continue
                    _contact_product(y, i, i, q, dx / d, dy / d, dz / d, 0.0,
                                     rad[i] - 0.5 * delta, kn, ks, kr, True)
    for i in range(n):
        for a in range(3):
            y[i, a] *= sqrt_inv_m[i]
            y[i, 3 + a] *= sqrt_inv_i[i]
    return y


def scaled_stiffness_operator(system):
    """The mass-scaled stiffness A of a System's current contact network, as a
    scipy LinearOperator on vectors of length 6 n (sphere k: entries 6k..6k+5)."""
    law = system.law
    n = len(system.rad)
    sm = np.sqrt(system.inv_m)
    si = np.sqrt(system.inv_i)
    args = (system.pos, system.rad, sm, si, system.row, system.pj, law.Ec, law.alpha_s,
            law.alpha_r, law.tan_phi > 0.0, bool(system.rolling), system.walls.pos,
            system.walls.mode, system.intr)

    def matvec(v):
        x = np.ascontiguousarray(v, dtype=float).reshape(n, 6)
        return stiffness_product(x, *args).ravel()

    return LinearOperator((6 * n, 6 * n), matvec=matvec, dtype=float)


def largest_eigenvalue(system, v0=None, tol=1e-4, ncv=24, maxiter=2000):
    """(lambda_max, eigenvector) of the mass-scaled stiffness by Lanczos (ARPACK).

    The start vector is deterministic (``v0``, e.g. the last eigenvector, or a fixed
    pattern), so the estimate is reproducible.  Returns (0.0, None) for a network without
    a single contact.  The Ritz value approaches lambda_max from below: ``tol`` is
    ARPACK's relative accuracy, far inside the safety factor applied to the step."""
    n = len(system.rad)
    if n == 0:
        return 0.0, None
    op = scaled_stiffness_operator(system)
    if v0 is None or len(v0) != 6 * n:
        v0 = np.cos(np.arange(6 * n) * 0.7548776662466927) + 1.5  # fixed, not random
    # an unconverged Ritz value lies below lambda_max by an unknown amount: ARPACK's
    # ArpackNoConvergence is left to the caller (System falls back to the Gershgorin bound)
    w, v = eigsh(op, k=1, which="LA", v0=v0, tol=tol, ncv=min(ncv, 6 * n - 1),
                 maxiter=maxiter)
    lam = float(w[0])
    return (max(lam, 0.0), v[:, 0]) if lam > 0.0 else (0.0, None)


def spectral_time_step(system, v0=None, tol=1e-4):
    """(dt_crit = 2 / sqrt(lambda_max), eigenvector) of the current network; inf when no
    sphere touches anything."""
    lam, vec = largest_eigenvalue(system, v0=v0, tol=tol)
    if lam <= 0.0:
        return math.inf, vec
    return 2.0 / math.sqrt(lam), vec
