"""The compiled time loop: pair forces, gather + walls + integration, wall servo.

``advance`` runs up to ``nsteps`` steps inside compiled code and returns early only when
the neighbour list must be rebuilt or the run blew up.  Race-free and deterministic:

1. pair loop, parallel over particles i: each row of the half list is computed by one
   thread; the force on i is summed in that thread, the reaction on j is stored per pair;
2. particle loop, parallel over fixed blocks of particles: each particle gathers the
   reactions stored for it (transposed index, ascending pair order), adds the wall
   contacts, and is integrated; per-block partial sums (wall forces, stiffness, the
   largest displacement and overlap) are reduced serially in block order.

Nothing depends on how the iterations are split among threads, so the results are
bit-identical for any thread count.

Two switches make a scene pay only for what it needs (issue 6), without a second copy of
the loop:

* wall reach: ``wall_on[w] = 0`` skips wall w for every grain; the System sets it at each
  neighbour rebuild for a fixed wall that no grain can reach before the next rebuild (every
  grain's gap at the build >= skin / 2, and no grain moves farther than skin / 2 between
  builds);
* active zone (``Params.zone_every > 0``, scenes with an intruder): a grain farther than
  ``Params.zone_r`` from the tip apex whose speed (|v| + |omega| r) is below ``Params.v_freeze`` is
  frozen (if the speed its net force would add before the next check is below
  ``v_freeze`` too): its velocity and spin are set to zero and it is no longer integrated. A pair of
  two frozen grains is skipped (no relative motion: its springs and force stay as they
  are, and nobody integrates that force); a pair with one moving grain is computed as
  usual, so moving grains see frozen ones as rigid grains. A frozen grain wakes (is
  integrated again from the next step) when a listed neighbour moves faster than
  ``Params.v_wake``, when it touches the intruder, or when the tip comes within ``zone_r``
  (zone check every ``zone_every`` steps).
"""

import math
from collections import namedtuple

import numpy as np
from numba import njit, prange

from .contact_law import sphere_pair_geometry, sphere_pair_law, sphere_surface, stiffnesses
from .accumulate import add6, add_pair, block_extremes, column_sums, load6, put6, store6
from .integrator import kick_drift
from .intruder import (A_NSHAFT, A_NTIP, A_SHAFT_FX, A_TIP_FX, I_ACTIVE, I_AX, I_AY, I_REP,
                       I_VTIP, I_ZTIP, I_ZTOP, NACC, REP_ANALYTIC)
from .intruder_contact import intruder_on_grain
from .walls import servo_update, wall_gap

BLOCK = 256  # particles per reduction block (fixed: the sum order must not depend on threads)

# status codes returned by advance
DONE = 0
REBUILD = 1
NONFINITE = 2
DEEP_OVERLAP = 3
CHAIN_SLOTS = 4  # a grain touched more intruder parts than it has spring slots

#: the state the compiled loop reads and writes, named (issue 15: no bare indices, and two
#: arrays swapped by a caller no longer compile into a silent bug)
Particles = namedtuple("Particles", "pos vel omg rad inv_m inv_i pos0 frc trq frozen wake")
PairList = namedtuple("PairList", "row pj hist out trow tlist")  # half list, springs, reactions
WallState = namedtuple("WallState", "pos vel mode on target force stiffness")
IntruderState = namedtuple("IntruderState", "params springs acc")  # intruder.py layout
#: the step's parameters: the law (Table I), damping, the Verlet skin, the overlap bound,
#: the wall servo, the active zone (zone_every = 0: off)
Params = namedtuple("Params", "dt ec alpha_s alpha_r tan_phi eta_r rolling damping skin "
                              "max_overlap servo_gain servo_max_step zone_every zone_r "
                              "v_freeze v_wake")


@njit(cache=True, inline="always")
def _speed2(vx, vy, vz, wx, wy, wz, r):
    """Square of |v| + |omega| r, the fastest speed of a point of the grain (bound)."""
    s = math.sqrt(vx * vx + vy * vy + vz * vz) + r * math.sqrt(wx * wx + wy * wy + wz * wz)
    return s * s


@njit(cache=True, parallel=True)
def update_zone(pos, vel, omg, rad, inv_m, inv_i, frc, trq, frozen, intr, r_zone, v_freeze,
                horizon):
    """Active-zone check: grains within r_zone of the tip apex are active; others freeze
    (velocity and spin set to zero) when their speed is below v_freeze and so is the speed
    their last net force and torque would add over `horizon` seconds (the zone check
    interval): a grain that carries a changing load, or was just woken, is not frozen."""
    n = pos.shape[0]
    ax = intr[I_AX]
    ay = intr[I_AY]
    az = intr[I_ZTIP]
    rz2 = r_zone * r_zone
    vf2 = v_freeze * v_freeze
    for i in prange(n):
        dx = pos[i, 0] - ax
        dy = pos[i, 1] - ay
        dz = pos[i, 2] - az
        if dx * dx + dy * dy + dz * dz < rz2:
            frozen[i] = 0
        elif frozen[i] == 0 and _speed2(vel[i, 0], vel[i, 1], vel[i, 2], omg[i, 0],
                                         omg[i, 1], omg[i, 2], rad[i]) < vf2 and \
                _speed2(frc[i, 0], frc[i, 1], frc[i, 2], trq[i, 0], trq[i, 1], trq[i, 2],
                        rad[i] * inv_i[i] / inv_m[i]) * (inv_m[i] * horizon) ** 2 < vf2:
            frozen[i] = 1
            for a in range(3):
                vel[i, a] = 0.0
                omg[i, a] = 0.0


@njit(cache=True, inline="always")
def pair_contact(k, hist, out, xi, yi, zi, xj, yj, zj, ri, rj, vxi, vyi, vzi, vxj, vyj, vzj,
                 wxi, wyi, wzi, wxj, wyj, wzj, dt, ec, alpha_s, alpha_r, tan_phi, eta_r,
                 rolling):
    """Pair k of the list, i at x_i and j at x_j: the contact law (eqs. 1-3) if the spheres
    overlap, with its springs (hist[k]) and the reaction on j (out[k]: force, torque) stored;
    apart, the contact has ended and slot k is cleared. Returns (touching, overlap, force on
    j (3), torque on i (3))."""
    touch, delta, nx, ny, nz, a_i, a_j = sphere_pair_geometry(xi, yi, zi, xj, yj, zj, ri, rj)
    if not touch:
        for c in range(6):
            hist[k, c] = 0.0
            out[k, c] = 0.0
        return False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    (cfx, cfy, cfz, tix, tiy, tiz, tjx, tjy, tjz,
     fsx, fsy, fsz, mrx, mry, mrz) = sphere_pair_law(
        delta, nx, ny, nz, a_i, a_j, ri, rj, vxi, vyi, vzi, vxj, vyj, vzj,
        wxi, wyi, wzi, wxj, wyj, wzj,
        hist[k, 0], hist[k, 1], hist[k, 2], hist[k, 3], hist[k, 4], hist[k, 5],
        dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling)
    put6(hist, k, fsx, fsy, fsz, mrx, mry, mrz)
    put6(out, k, cfx, cfy, cfz, tjx, tjy, tjz)
    return True, delta, cfx, cfy, cfz, tix, tiy, tiz


@njit(cache=True, inline="always")
def add_reactions(i, out, trow, tlist, fx, fy, fz, tx, ty, tz):
    """Force and torque on i plus the reactions stored for it (ascending pair order)."""
    for q in range(trow[i], trow[i + 1]):
        k = tlist[q]
        fx += out[k, 0]
        fy += out[k, 1]
        fz += out[k, 2]
        tx += out[k, 3]
        ty += out[k, 4]
        tz += out[k, 5]
    return fx, fy, fz, tx, ty, tz


@njit(cache=True, inline="always")
def integrate_grain(i, pos, vel, omg, fx, fy, fz, tx, ty, tz, dt, damping, im, ii):
    """One kick-drift step of grain i (translation and spin)."""
    pos[i, 0], vel[i, 0] = kick_drift(pos[i, 0], vel[i, 0], fx, im, dt, damping)
    pos[i, 1], vel[i, 1] = kick_drift(pos[i, 1], vel[i, 1], fy, im, dt, damping)
    pos[i, 2], vel[i, 2] = kick_drift(pos[i, 2], vel[i, 2], fz, im, dt, damping)
    _, omg[i, 0] = kick_drift(0.0, omg[i, 0], tx, ii, dt, damping)
    _, omg[i, 1] = kick_drift(0.0, omg[i, 1], ty, ii, dt, damping)
    _, omg[i, 2] = kick_drift(0.0, omg[i, 2], tz, ii, dt, damping)


@njit(cache=True, parallel=True)
def pair_forces(pos, vel, omg, rad, row, pj, hist, out, frc, trq, ovr,
                dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling, zone, frozen, wake, v_wake):
    """Contact forces of every listed pair; row-owned sums into frc/trq, reactions into out.

    With the active zone on (zone), pairs of two frozen grains are skipped and a frozen
    grain next to a grain faster than v_wake is flagged in wake (only ever set to 1, read
    after the loop: the outcome does not depend on the thread schedule)."""
    n = pos.shape[0]
    v_wake2 = v_wake * v_wake
    for i in prange(n):
        fx = fy = fz = tx = ty = tz = worst = 0.0
        xi = pos[i, 0]
        yi = pos[i, 1]
        zi = pos[i, 2]
        ri = rad[i]
        vxi, vyi, vzi, wxi, wyi, wzi = load6(vel, omg, i)
        fast_i = False
        fi = False
        if zone:
            fi = frozen[i] != 0
            fast_i = _speed2(vxi, vyi, vzi, wxi, wyi, wzi, ri) > v_wake2
        for k in range(row[i], row[i + 1]):
            j = pj[k]
            if zone:
                fj = frozen[j] != 0
                if fi and fj:
                    continue  # two rigid grains: force and springs unchanged, unused
                if fj and fast_i:
                    wake[j] = 1
                elif fi and _speed2(vel[j, 0], vel[j, 1], vel[j, 2], omg[j, 0], omg[j, 1],
                                    omg[j, 2], rad[j]) > v_wake2:
                    wake[i] = 1
            (touch, delta, cfx, cfy, cfz, tix, tiy, tiz) = pair_contact(
                k, hist, out, xi, yi, zi, pos[j, 0], pos[j, 1], pos[j, 2], ri, rad[j],
                vxi, vyi, vzi, vel[j, 0], vel[j, 1], vel[j, 2],
                wxi, wyi, wzi, omg[j, 0], omg[j, 1], omg[j, 2],
                dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling)
            if touch:
                fx, fy, fz, tx, ty, tz = add_pair(fx, fy, fz, tx, ty, tz, cfx, cfy, cfz, tix,
                                                  tiy, tiz)
                rmin = ri if ri < rad[j] else rad[j]
                ratio = delta / rmin
                if ratio > worst:
                    worst = ratio
        store6(frc, trq, i, fx, fy, fz, tx, ty, tz)
        ovr[i] = worst


@njit(cache=True, parallel=True)
def gather_integrate(pos, vel, omg, rad, inv_m, inv_i, pos0, frc, trq, ovr, out, trow, tlist,
                     wall_pos, wall_mode, wall_on, ec, dt, damping, intr, ihist,
                     alpha_s, alpha_r, tan_phi, eta_r, rolling, zone, frozen, wake,
                     b_wf, b_wk, b_disp, b_ov, b_bad, b_acc, b_ovf):
    """Gather reactions, add wall and intruder contacts, integrate; per-block partials.

    A frozen grain (active zone) gathers no reactions and is not integrated; its wall and
    intruder contacts are still computed (wall stresses, tip force), and touching the
    intruder or a wake flag makes it active from the next step."""
    n = pos.shape[0]
    nb = b_disp.shape[0]
    has_intruder = intr[I_ACTIVE] != 0.0
    for b in prange(nb):
        for w in range(6):
            b_wf[b, w] = 0.0
            b_wk[b, w] = 0.0
        for q in range(NACC):
            b_acc[b, q] = 0.0
        b_ovf[b] = 0
        dmax = 0.0
        omax = 0.0
        bad = -1
        for i in range(b * BLOCK, min((b + 1) * BLOCK, n)):
            fx, fy, fz, tx, ty, tz = load6(frc, trq, i)
            still = zone and frozen[i] != 0
            if not still:
                fx, fy, fz, tx, ty, tz = add_reactions(i, out, trow, tlist, fx, fy, fz, tx,
                                                       ty, tz)
            ri = rad[i]
            if ovr[i] > omax:
                omax = ovr[i]
            # frictionless walls: the sphere-surface law (eqs. 1 and 4) without friction
            for w in range(6):
                if wall_on[w] == 0:
                    continue
                a = w // 2
                side = w % 2
                gap = wall_gap(pos[i, a], ri, wall_pos[w], side)
                if gap < 0.0:
                    sgn = 1.0 if side == 0 else -1.0  # the wall's normal, towards the grain
                    nx = sgn if a == 0 else 0.0
                    ny = sgn if a == 1 else 0.0
                    nz = sgn if a == 2 else 0.0
                    wfx, wfy, wfz = sphere_surface(
                        gap, nx, ny, nz, ri, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, dt, ec, alpha_s, alpha_r, tan_phi,
                        eta_r, False, False)[2:5]
                    fx += wfx
                    fy += wfy
                    fz += wfz
                    b_wf[b, w] += wfx * nx + wfy * ny + wfz * nz  # the force's magnitude
                    b_wk[b, w] += stiffnesses(ri, ri, ec, alpha_s, alpha_r)[0]  # the servo's
                    if -gap / ri > omax:
                        omax = -gap / ri
            if has_intruder:
                (gfx, gfy, gfz, gtx, gty, gtz, tfx, tfy, tfz, sfx, sfy, sfz, ntip, nshaft,
                 ratio, ovf) = intruder_on_grain(
                    pos[i, 0], pos[i, 1], pos[i, 2], ri, vel[i, 0], vel[i, 1], vel[i, 2],
                    omg[i, 0], omg[i, 1], omg[i, 2], intr, ihist[i],
                    dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling)
                fx, fy, fz, tx, ty, tz = add6(fx, fy, fz, tx, ty, tz, gfx, gfy, gfz, gtx, gty,
                                              gtz)
                b_acc[b, A_TIP_FX] += tfx
                b_acc[b, A_TIP_FX + 1] += tfy
                b_acc[b, A_TIP_FX + 2] += tfz
                b_acc[b, A_SHAFT_FX] += sfx
                b_acc[b, A_SHAFT_FX + 1] += sfy
                b_acc[b, A_SHAFT_FX + 2] += sfz
                b_acc[b, A_NTIP] += ntip
                b_acc[b, A_NSHAFT] += nshaft
                if ratio > omax:
                    omax = ratio
                if ovf != 0:
                    b_ovf[b] = 1
                if still and ntip + nshaft > 0.0:
                    wake[i] = 1
            store6(frc, trq, i, fx, fy, fz, tx, ty, tz)
            if still:
                if wake[i] != 0:
                    frozen[i] = 0
                    wake[i] = 0
                continue
            integrate_grain(i, pos, vel, omg, fx, fy, fz, tx, ty, tz, dt, damping, inv_m[i],
                            inv_i[i])
            dx = pos[i, 0] - pos0[i, 0]
            dy = pos[i, 1] - pos0[i, 1]
            dz = pos[i, 2] - pos0[i, 2]
            d2 = dx * dx + dy * dy + dz * dz
            if not (d2 < np.inf):  # NaN or inf in position
                if bad < 0:
                    bad = i
            elif d2 > dmax:
                dmax = d2
            if not (abs(omg[i, 0]) + abs(omg[i, 1]) + abs(omg[i, 2]) < np.inf):
                if bad < 0:
                    bad = i
        b_disp[b] = dmax
        b_ov[b] = omax
        b_bad[b] = bad


@njit(cache=True)
def advance(nsteps, particles, pairs, walls, prm, intruder, info):
    """Run up to nsteps steps. Returns (status, steps done).

    particles, pairs, walls, intruder: the named state (Particles, PairList, WallState,
    IntruderState); prm: Params. info receives: [0] largest overlap / radius seen in the
    last step, [1] index of the first non-finite particle (or -1), [2] largest squared
    displacement since the build, [3] the steps since the last active-zone check (carried
    across calls). intruder.acc[:NACC] accumulates the intruder's reactions summed over
    steps, acc[NACC] the number of steps summed (the caller resets it).
    """
    pos, vel, omg, rad, inv_m, inv_i, pos0, frc, trq, frozen, wake = particles
    row, pj, hist, out, trow, tlist = pairs
    wall_pos, wall_vel, wall_mode, wall_on, wall_target, wall_force, wall_stiff = walls
    intr, ihist, acc = intruder
    n = pos.shape[0]
    dt = prm.dt
    ec = prm.ec
    alpha_s = prm.alpha_s
    alpha_r = prm.alpha_r
    tan_phi = prm.tan_phi
    eta_r = prm.eta_r
    rolling = prm.rolling
    damping = prm.damping
    half_skin2 = (0.5 * prm.skin) ** 2
    max_ov = prm.max_overlap
    gain = prm.servo_gain
    max_step = prm.servo_max_step
    zone_every = prm.zone_every
    zone = zone_every > 0 and intr[I_ACTIVE] != 0.0
    r_zone = prm.zone_r
    v_freeze = prm.v_freeze
    v_wake = prm.v_wake
    nb = (n + BLOCK - 1) // BLOCK
    b_wf = np.zeros((nb, 6))
    b_wk = np.zeros((nb, 6))
    b_disp = np.zeros(nb)
    b_ov = np.zeros(nb)
    b_bad = np.zeros(nb, dtype=np.int64)
    b_acc = np.zeros((nb, NACC))
    b_ovf = np.zeros(nb, dtype=np.int64)
    ovr = np.zeros(n)
    for step in range(nsteps):
        if zone:
            if info[3] >= zone_every:
                update_zone(pos, vel, omg, rad, inv_m, inv_i, frc, trq, frozen, intr, r_zone,
                            v_freeze, zone_every * dt)
                info[3] = 0.0
            info[3] += 1.0
        pair_forces(pos, vel, omg, rad, row, pj, hist, out, frc, trq, ovr,
                    dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling, zone, frozen, wake,
                    v_wake)
        gather_integrate(pos, vel, omg, rad, inv_m, inv_i, pos0, frc, trq, ovr, out, trow, tlist,
                         wall_pos, wall_mode, wall_on, ec, dt, damping, intr, ihist,
                         alpha_s, alpha_r, tan_phi, eta_r, rolling, zone, frozen, wake,
                         b_wf, b_wk, b_disp, b_ov, b_bad, b_acc, b_ovf)
        dmax, omax, bad = block_extremes(b_disp, b_ov, b_bad)
        column_sums(b_wf, 0, wall_force)
        column_sums(b_wk, 0, wall_stiff)
        ovf = 0
        for b in range(nb):
            for q in range(NACC):
                acc[q] += b_acc[b, q]
            ovf += b_ovf[b]
        acc[NACC] += 1.0
        info[0] = omax
        info[1] = bad
        info[2] = dmax
        if bad >= 0:
            return NONFINITE, step + 1
        if omax > max_ov:
            return DEEP_OVERLAP, step + 1
        if ovf > 0:
            return CHAIN_SLOTS, step + 1
        servo_update(wall_pos, wall_vel, wall_force, wall_stiff, wall_mode, wall_target,
                     gain, max_step, dt)
        if intr[I_ACTIVE] != 0.0:
            # the tip advances; the top of the shaft stays where it is (above the chamber)
            intr[I_ZTIP] += intr[I_VTIP] * dt
            if intr[I_REP] == REP_ANALYTIC:
                intr[I_ZTOP] -= intr[I_VTIP] * dt  # (the chain's cone keeps its height)
        if dmax > half_skin2:
            return REBUILD, step + 1
    return DONE, nsteps
