"""The compiled time loop of a deforming periodic cell (issue 13): no walls, no intruder.

The cell is [0, L_a) along each axis a, repeated in space, and deforms along its axes only
(no shear, so no Lees-Edwards images): each step every axis is stretched by a factor
1 + de_a, either prescribed (``MODE_RATE``: dL_a / dt = ``lvel[a]``, e.g. the triaxial
test's axial compression) or from a stress servo (``MODE_STRESS``: the cell side moves
outward by de = gain (sigma_aa - target_a) / K_a, K_a = d sigma_aa / d eps_aa of an affine
strain of the current contacts, the periodic counterpart of Yade's wall servo and of its
PeriTriaxController's stiffness rule; |de| <= ``max_strain_step``).

Kinematics (a homogeneous deformation, as Yade's cell with its homothetic displacement):
the velocities integrated are the fluctuations u about the affine field edot_a x_a; the
positions drift with u and are then mapped affinely, x_a <- (1 + de_a) x_a. A pair (i, j)
interacts through its image x_j + s L (s from the neighbour list, periodic.py); the image's
velocity relative to i is u_j - u_i + edot d (d the branch vector), so the contact law
sees the affine relative motion of the pair as well as the fluctuation. Cundall's local
damping acts on the fluctuation.

Stress (Love-Weber, compression positive): sigma_ab = (1 / V) sum_c f_a d_b over the
contacts, f the force on j and d = x_j + s L - x_i; only the diagonal is needed by the servo
and recorded (the kinetic part is left out: quasi-static tests, I <= 1e-3).

Verlet list: valid while every grain's fluctuation since the build is below skin / 2 less
the affine change of the longest listed pair, |L / L_build - 1| (2 r_max + skin) / 2.

Deterministic as simulate.py: rows summed by one thread each, per-row stress partials and
per-block partials reduced serially in a fixed order.
"""

import math
from collections import namedtuple

import numpy as np
from numba import njit, prange

from .contact_law import stiffnesses
from .accumulate import add_pair, block_extremes, column_sums, put6, store6
from .simulate import (BLOCK, DEEP_OVERLAP, DONE, NONFINITE, REBUILD,  # noqa: F401 (codes)
                       Particles, add_reactions, integrate_grain, pair_contact)

# how an axis of the cell deforms
MODE_RATE = 0    # prescribed dL/dt (lvel), zero: a fixed side
MODE_STRESS = 1  # stress servo to target[a]


@njit(cache=True, parallel=True)
def pair_forces(pos, vel, omg, rad, row, pj, shift, length, edot, hist, out, frc, trq, ovr,
                srow, dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling):
    """Contact forces of every listed pair through its image; row-owned sums into frc/trq,
    reactions into out; srow[i] = (sum f_a d_a (3), sum Kn d_a^4 / |d|^2 (3)) of row i."""
    n = pos.shape[0]
    for i in prange(n):
        fx = fy = fz = tx = ty = tz = sx = sy = sz = kx = ky = kz = worst = 0.0
        xi = pos[i, 0]
        yi = pos[i, 1]
        zi = pos[i, 2]
        ri = rad[i]
        for k in range(row[i], row[i + 1]):
            j = pj[k]
            dx = pos[j, 0] + shift[k, 0] * length[0] - xi
            dy = pos[j, 1] + shift[k, 1] * length[1] - yi
            dz = pos[j, 2] + shift[k, 2] * length[2] - zi
            # the image of j moves with the affine field relative to i: + edot d
            (touch, delta, cfx, cfy, cfz, tix, tiy, tiz) = pair_contact(
                k, hist, out, xi, yi, zi, xi + dx, yi + dy, zi + dz, ri, rad[j],
                vel[i, 0], vel[i, 1], vel[i, 2],
                vel[j, 0] + edot[0] * dx, vel[j, 1] + edot[1] * dy, vel[j, 2] + edot[2] * dz,
                omg[i, 0], omg[i, 1], omg[i, 2], omg[j, 0], omg[j, 1], omg[j, 2],
                dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling)
            if not touch:
                continue
            fx, fy, fz, tx, ty, tz = add_pair(fx, fy, fz, tx, ty, tz, cfx, cfy, cfz, tix, tiy,
                                              tiz)
            sx += cfx * dx
            sy += cfy * dy
            sz += cfz * dz
            kn = stiffnesses(ri, rad[j], ec, alpha_s, alpha_r)[0]
            d2 = dx * dx + dy * dy + dz * dz
            kx += kn * dx ** 4 / d2
            ky += kn * dy ** 4 / d2
            kz += kn * dz ** 4 / d2
            rmin = ri if ri < rad[j] else rad[j]
            if delta / rmin > worst:
                worst = delta / rmin
        store6(frc, trq, i, fx, fy, fz, tx, ty, tz)
        ovr[i] = worst
        put6(srow, i, sx, sy, sz, kx, ky, kz)


@njit(cache=True, parallel=True)
def gather_integrate(pos, vel, omg, inv_m, inv_i, pos0, frc, trq, ovr, out, trow, tlist,
                     dt, damping, scale, since_build, b_disp, b_ov, b_bad):
    """Gather the reactions, integrate the fluctuations, map the positions affinely
    (x_a <- scale_a x_a); per-block largest fluctuation since the build (squared), largest
    overlap ratio and first non-finite grain."""
    n = pos.shape[0]
    nb = b_disp.shape[0]
    for b in prange(nb):
        dmax = 0.0
        omax = 0.0
        bad = -1
        for i in range(b * BLOCK, min((b + 1) * BLOCK, n)):
            fx, fy, fz, tx, ty, tz = add_reactions(i, out, trow, tlist, frc[i, 0], frc[i, 1],
                                                   frc[i, 2], trq[i, 0], trq[i, 1], trq[i, 2])
            store6(frc, trq, i, fx, fy, fz, tx, ty, tz)
            if ovr[i] > omax:
                omax = ovr[i]
            integrate_grain(i, pos, vel, omg, fx, fy, fz, tx, ty, tz, dt, damping, inv_m[i],
                            inv_i[i])
            for a in range(3):
                pos[i, a] *= scale[a]  # the affine map of the cell's strain this step
            d2 = 0.0
            for a in range(3):
                d2 += (pos[i, a] - since_build[a] * pos0[i, a]) ** 2
            if not (d2 < np.inf) or not (abs(omg[i, 0]) + abs(omg[i, 1]) + abs(omg[i, 2])
                                         < np.inf):
                if bad < 0:
                    bad = i
            elif d2 > dmax:
                dmax = d2
        b_disp[b] = dmax
        b_ov[b] = omax
        b_bad[b] = bad


@njit(cache=True)
def cell_strain_step(sig, stiff, length, mode, lvel, target, gain, max_step, dt):
    """Strain increment de_a of each axis for this step (see the module docstring)."""
    de = np.zeros(3)
    for a in range(3):
        if mode[a] == MODE_STRESS:
            if stiff[a] > 0.0:
                e = gain * (sig[a] - target[a]) / stiff[a]
            else:
                e = -max_step if target[a] > 0.0 else 0.0  # no contact yet: close in
            if e > max_step:
                e = max_step
            elif e < -max_step:
                e = -max_step
            de[a] = e
        else:
            de[a] = lvel[a] * dt / length[a]
    return de


#: the periodic loop's pair list (simulate.PairList with the image shifts) and parameters
PeriodicPairs = namedtuple("PeriodicPairs", "row pj shift hist out trow tlist")
PeriodicParams = namedtuple("PeriodicParams", "dt ec alpha_s alpha_r tan_phi eta_r rolling "
                                              "damping skin max_overlap gain max_strain_step "
                                              "r_max")


@njit(cache=True)
def advance(nsteps, particles, pairs, cell, prm, info):
    """Run up to nsteps steps. Returns (status, steps done).

    particles: simulate.Particles (frozen and wake unused); pairs: PeriodicPairs; cell: (7, 3)
    rows length, length at the build, mode, lvel, target, stress, stiffness (the last two:
    Love-Weber diagonal and servo stiffness of the last step); prm: PeriodicParams. info:
    [0] largest overlap ratio, [1] first non-finite grain (or -1), [2] the fluctuation since
    the build (squared), [3:6] the cell's strain rate of the last step."""
    pos, vel, omg, rad, inv_m, inv_i, pos0, frc, trq, _, _ = particles
    row, pj, shift, hist, out, trow, tlist = pairs
    n = pos.shape[0]
    dt, ec, alpha_s, alpha_r, tan_phi, eta_r = (prm.dt, prm.ec, prm.alpha_s, prm.alpha_r,
                                                prm.tan_phi, prm.eta_r)
    rolling, damping, skin, max_ov = prm.rolling, prm.damping, prm.skin, prm.max_overlap
    gain, max_step, r_max = prm.gain, prm.max_strain_step, prm.r_max
    length = cell[0]
    build = cell[1]
    mode = cell[2]
    lvel = cell[3]
    target = cell[4]
    sig = cell[5]
    stiff = cell[6]
    nb = (n + BLOCK - 1) // BLOCK
    b_disp = np.zeros(nb)
    b_ov = np.zeros(nb)
    b_bad = np.zeros(nb, dtype=np.int64)
    ovr = np.zeros(n)
    srow = np.zeros((n, 6))
    edot = np.zeros(3)
    since = np.empty(3)
    for a in range(3):
        edot[a] = info[3 + a]  # the strain rate of the last step (carried across calls)
    for step in range(nsteps):
        pair_forces(pos, vel, omg, rad, row, pj, shift, length, edot, hist, out, frc, trq,
                    ovr, srow, dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling)
        vol = length[0] * length[1] * length[2]
        column_sums(srow, 0, sig)
        column_sums(srow, 3, stiff)
        for a in range(3):
            sig[a] /= vol
            stiff[a] /= vol
        de = cell_strain_step(sig, stiff, length, mode, lvel, target, gain, max_step, dt)
        for a in range(3):
            edot[a] = de[a] / dt
            de[a] += 1.0  # the scale factor
            length[a] *= de[a]
            since[a] = length[a] / build[a]
        gather_integrate(pos, vel, omg, inv_m, inv_i, pos0, frc, trq, ovr, out, trow, tlist,
                         dt, damping, de, since, b_disp, b_ov, b_bad)
        dmax, omax, bad = block_extremes(b_disp, b_ov, b_bad)
        info[0] = omax
        info[1] = bad
        info[2] = dmax
        for a in range(3):
            info[3 + a] = edot[a]
        if bad >= 0:
            return NONFINITE, step + 1
        if omax > max_ov:
            return DEEP_OVERLAP, step + 1
        strain = 0.0
        for a in range(3):
            strain = max(strain, abs(since[a] - 1.0))
        if math.sqrt(dmax) + 0.5 * strain * (2.0 * r_max + skin) > 0.5 * skin:
            return REBUILD, step + 1
    return DONE, nsteps
