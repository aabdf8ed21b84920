"""Elastic-perfectly-plastic contact law with Coulomb friction and rolling resistance.

The paper's eqs. 1-4 (Table I parameters), written as pure scalar kernels so that the
pair loop keeps everything in registers.  Conventions used throughout the core:

* ``n`` is the unit normal pointing from body i to body j;
* the stored shear force ``fs`` and rolling moment ``mr`` are those acting **on j**;
  body i receives ``-fs`` and ``-mr`` (action = reaction);
* the contact point sits in the middle of the overlap, at lever arm ``a_i = R_i - delta/2``
  from the centre of i along ``+n`` and ``a_j = R_j - delta/2`` from the centre of j along ``-n``.

The incremental springs are objective: before each increment the stored vector is turned
with the contact plane (projection on the new tangent plane, then rotation about the normal
by the mean spin of the pair), and its magnitude is kept (a rotation, not a shrink).
"""

import math

from numba import njit


@njit(cache=True)
def stiffnesses(r_i, r_j, ec, alpha_s, alpha_r):
    """Contact stiffnesses, eq. 4: Kn, Ks, Kr of two spheres of radii r_i, r_j; a rigid
    surface (wall, intruder) takes the sphere's own radius as the other one (r_j = r_i,
    as Yade's box walls do): Kn = Ec R_p, Kr = alpha_r R_p^2 Ks. The only place eq. 4 is
    written: the laws, the time steps and the diagnostics all call it (scalars or arrays)."""
    kn = 2.0 * ec * r_i * r_j / (r_i + r_j)  # eq. 4
    ks = alpha_s * kn  # eq. 4
    kr = alpha_r * r_i * r_j * ks  # eq. 4
    return kn, ks, kr


@njit(cache=True)
def turn_with_plane(vx, vy, vz, nx, ny, nz, twist):
    """Rotate a tangential spring vector with the contact plane.

    Projects (vx, vy, vz) onto the plane normal to n (the tilt of the normal since the
    last step), rotates it by the angle ``twist`` about n (the common spin of the pair),
    and restores its magnitude so that the operation is a pure rotation.
    """
    mag2 = vx * vx + vy * vy + vz * vz
    if mag2 == 0.0:
        return 0.0, 0.0, 0.0
    vn = vx * nx + vy * ny + vz * nz
    px = vx - vn * nx
    py = vy - vn * ny
    pz = vz - vn * nz
    # first-order rotation about n: p + twist * (n x p)
    qx = px + twist * (ny * pz - nz * py)
    qy = py + twist * (nz * px - nx * pz)
    qz = pz + twist * (nx * py - ny * px)
    q2 = qx * qx + qy * qy + qz * qz
    if q2 == 0.0:
        return 0.0, 0.0, 0.0
    s = math.sqrt(mag2 / q2)
    return qx * s, qy * s, qz * s


@njit(cache=True)
def cap_vector(vx, vy, vz, vmax):
    """Scale a vector back onto the sphere of radius vmax if it lies outside (slip)."""
    m2 = vx * vx + vy * vy + vz * vz
    if m2 > vmax * vmax:
        if vmax <= 0.0:
            return 0.0, 0.0, 0.0, True
        s = vmax / math.sqrt(m2)
        return vx * s, vy * s, vz * s, True
    return vx, vy, vz, False


@njit(cache=True)
def spring_forces(nx, ny, nz, delta, kn, ks, kr, rmin_roll,
                  dvx, dvy, dvz, dwx, dwy, dwz, twist,
                  fsx, fsy, fsz, mrx, mry, mrz,
                  dt, tan_phi, eta_r, rolling):
    """Normal force magnitude and updated shear force / rolling moment on body j.

    dv: relative velocity of j with respect to i at the contact point;
    dw: relative angular velocity (omega_j - omega_i);  twist: spin angle about n this step.
    Returns fn, fs (3), mr (3).
    """
    fn = kn * delta  # eq. 1 (compressive only: delta > 0 here)
    # shear: rotate the stored spring with the plane, then the increment, eq. 2
    fsx, fsy, fsz = turn_with_plane(fsx, fsy, fsz, nx, ny, nz, twist)
    dvn = dvx * nx + dvy * ny + dvz * nz
    fsx -= ks * (dvx - dvn * nx) * dt
    fsy -= ks * (dvy - dvn * ny) * dt
    fsz -= ks * (dvz - dvn * nz) * dt
    fsx, fsy, fsz, _ = cap_vector(fsx, fsy, fsz, fn * tan_phi)  # eq. 2 (Coulomb cone)
    if rolling:
        # rolling: tangential part of the relative rotation increment, eq. 3
        mrx, mry, mrz = turn_with_plane(mrx, mry, mrz, nx, ny, nz, twist)
        dwn = dwx * nx + dwy * ny + dwz * nz
        mrx -= kr * (dwx - dwn * nx) * dt
        mry -= kr * (dwy - dwn * ny) * dt
        mrz -= kr * (dwz - dwn * nz) * dt
        mrx, mry, mrz, _ = cap_vector(mrx, mry, mrz, fn * eta_r * rmin_roll)  # eq. 3
    else:
        mrx = 0.0
        mry = 0.0
        mrz = 0.0
    return fn, fsx, fsy, fsz, mrx, mry, mrz


@njit(cache=True)
def sphere_pair_geometry(xi, yi, zi, xj, yj, zj, r_i, r_j):
    """Geometry of two spheres: (touching, overlap delta, unit normal from i to j (3), lever
    arms a_i, a_j from the centres to the contact point at mid-overlap)."""
    dx = xj - xi
    dy = yj - yi
    dz = zj - zi
    d2 = dx * dx + dy * dy + dz * dz
    rs = r_i + r_j
    if d2 >= rs * rs:
        return False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    d = math.sqrt(d2)
    inv = 1.0 / d
    delta = rs - d
    return True, delta, dx * inv, dy * inv, dz * inv, r_i - 0.5 * delta, r_j - 0.5 * delta


@njit(cache=True)
def sphere_pair_law(delta, nx, ny, nz, a_i, a_j, r_i, r_j,
                    vxi, vyi, vzi, vxj, vyj, vzj,
                    wxi, wyi, wzi, wxj, wyj, wzj,
                    fsx, fsy, fsz, mrx, mry, mrz,
                    dt, ec, alpha_s, alpha_r, tan_phi, eta_r, rolling):
    """The contact law (eqs. 1-4) of a touching pair with this geometry (sphere_pair_geometry).

    Returns (F on j (3), torque on i (3), torque on j (3), fs (3), mr (3))."""
    # contact-point velocities: v_i + w_i x (a_i n),  v_j + w_j x (-a_j n)
    cix = vxi + a_i * (wyi * nz - wzi * ny)
    ciy = vyi + a_i * (wzi * nx - wxi * nz)
    ciz = vzi + a_i * (wxi * ny - wyi * nx)
    cjx = vxj - a_j * (wyj * nz - wzj * ny)
    cjy = vyj - a_j * (wzj * nx - wxj * nz)
    cjz = vzj - a_j * (wxj * ny - wyj * nx)
    twist = 0.5 * dt * ((wxi + wxj) * nx + (wyi + wyj) * ny + (wzi + wzj) * nz)
    kn, ks, kr = stiffnesses(r_i, r_j, ec, alpha_s, alpha_r)
    fn, fsx, fsy, fsz, mrx, mry, mrz = spring_forces(
        nx, ny, nz, delta, kn, ks, kr, min(r_i, r_j),
        cjx - cix, cjy - ciy, cjz - ciz, wxj - wxi, wyj - wyi, wzj - wzi, twist,
        fsx, fsy, fsz, mrx, mry, mrz, dt, tan_phi, eta_r, rolling)
    fx = fn * nx + fsx
    fy = fn * ny + fsy
    fz = fn * nz + fsz
    # n x fs (the normal part carries no torque)
    cx = ny * fsz - nz * fsy
    cy = nz * fsx - nx * fsz
    cz = nx * fsy - ny * fsx
    # torque on i: (a_i n) x (-F) - mr ; on j: (-a_j n) x F + mr
    return (fx, fy, fz,
            -a_i * cx - mrx, -a_i * cy - mry, -a_i * cz - mrz,
            -a_j * cx + mrx, -a_j * cy + mry, -a_j * cz + mrz,
            fsx, fsy, fsz, mrx, mry, mrz)


@njit(cache=True)
def sphere_surface(gap, nx, ny, nz, r_p,
                   vsx, vsy, vsz, wx, wy, wz, surf_vx, surf_vy, surf_vz,
                   fsx, fsy, fsz, mrx, mry, mrz,
                   dt, ec, alpha_s, alpha_r, tan_phi, eta_r, frictional, rolling):
    """Contact of a sphere with a rigid surface (wall, intruder).

    gap: signed distance from the sphere surface to the rigid surface (negative = overlap);
    n: unit normal of the rigid surface pointing **towards the sphere centre**;
    vs: sphere centre velocity, w: sphere spin, surf_v: velocity of the surface point.
    The rigid body takes the particle's own radius as the other radius (as Yade's box
    walls do): Kn = Ec R_p, Ks = alpha_s Kn, Kr = alpha_r R_p^2 Ks.
    Returns (touching, delta, force on the sphere (3), torque on the sphere (3), fs (3), mr (3)).
    Stored springs are those acting on the sphere.
    """
    if gap >= 0.0:
        return (False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    delta = -gap
    kn, ks, kr = stiffnesses(r_p, r_p, ec, alpha_s, alpha_r)  # eq. 4, R_surface = R_p
    fn = kn * delta  # eq. 1
    if not frictional:
        return (True, delta, fn * nx, fn * ny, fn * nz, 0.0, 0.0, 0.0,
                0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    a = r_p - 0.5 * delta  # lever arm to the contact point, mid-overlap as for two spheres
    # velocity of the sphere's contact point relative to the surface
    cx = vsx - a * (wy * nz - wz * ny) - surf_vx
    cy = vsy - a * (wz * nx - wx * nz) - surf_vy
    cz = vsz - a * (wx * ny - wy * nx) - surf_vz
    twist = 0.5 * dt * (wx * nx + wy * ny + wz * nz)  # mean spin of the pair (surface: none)
    fn, fsx, fsy, fsz, mrx, mry, mrz = spring_forces(
        nx, ny, nz, delta, kn, ks, kr, r_p,
        cx, cy, cz, wx, wy, wz, twist,
        fsx, fsy, fsz, mrx, mry, mrz, dt, tan_phi, eta_r, rolling)
    # torque on the sphere: (-a n) x fs + mr
    tx = -a * (ny * fsz - nz * fsy) + mrx
    ty = -a * (nz * fsx - nx * fsz) + mry
    tz = -a * (nx * fsy - ny * fsx) + mrz
    return (True, delta, fn * nx + fsx, fn * ny + fsy, fn * nz + fsz, tx, ty, tz,
            fsx, fsy, fsz, mrx, mry, mrz)
