"""Sums the kernels accumulate, written once (inlined: the same arithmetic in the same
order): a grain's six force-and-torque components, a pair's six-column rows, and the column
sums of per-grain or per-block partials."""

from numba import njit


@njit(cache=True, inline="always")
def load6(a, b, i):
    """(a[i, 0], a[i, 1], a[i, 2], b[i, 0], b[i, 1], b[i, 2]): e.g. force and torque, or
    velocity and spin, of grain i."""
    return a[i, 0], a[i, 1], a[i, 2], b[i, 0], b[i, 1], b[i, 2]


@njit(cache=True, inline="always")
def put3(a, i, c, x0, x1, x2):
    """a[i, c:c + 3] = (x0, x1, x2)."""
    a[i, c] = x0
    a[i, c + 1] = x1
    a[i, c + 2] = x2


@njit(cache=True, inline="always")
def store6(a, b, i, x0, x1, x2, y0, y1, y2):
    """a[i] = (x0, x1, x2), b[i] = (y0, y1, y2)."""
    put3(a, i, 0, x0, x1, x2)
    put3(b, i, 0, y0, y1, y2)


@njit(cache=True, inline="always")
def add6(fx, fy, fz, tx, ty, tz, gfx, gfy, gfz, gtx, gty, gtz):
    """(f + g, t + h) component by component: a contact's force and torque added to a
    grain's sums."""
    return fx + gfx, fy + gfy, fz + gfz, tx + gtx, ty + gty, tz + gtz


@njit(cache=True, inline="always")
def add_pair(fx, fy, fz, tx, ty, tz, cfx, cfy, cfz, tix, tiy, tiz):
    """Grain i's sums after one pair contact: the pair's force (the force on j) acts on i
    with the opposite sign, its torque on i (tix, tiy, tiz) as given."""
    return fx - cfx, fy - cfy, fz - cfz, tx + tix, ty + tiy, tz + tiz


@njit(cache=True, inline="always")
def put6(a, k, v0, v1, v2, v3, v4, v5):
    """a[k, 0:6] = (v0, ..., v5) (a pair's springs, its reaction)."""
    put3(a, k, 0, v0, v1, v2)
    put3(a, k, 3, v3, v4, v5)


@njit(cache=True, inline="always")
def column_sums(src, col0, dst):
    """dst[c] = sum over rows r, in row order, of src[r, col0 + c] (c < len(dst))."""
    for c in range(dst.shape[0]):
        dst[c] = 0.0
    for r in range(src.shape[0]):
        for c in range(dst.shape[0]):
            dst[c] += src[r, col0 + c]


@njit(cache=True, inline="always")
def block_extremes(b_disp, b_ov, b_bad):
    """Over the blocks of one step: (largest squared displacement since the build, largest
    overlap ratio, first non-finite grain or -1)."""
    dmax = 0.0
    omax = 0.0
    bad = -1
    for b in range(b_disp.shape[0]):
        if b_disp[b] > dmax:
            dmax = b_disp[b]
        if b_ov[b] > omax:
            omax = b_ov[b]
        if bad < 0 and b_bad[b] >= 0:
            bad = b_bad[b]
    return dmax, omax, bad
