"""Periodic images for an axis-aligned periodic cell (issue 13, first part).

The cell is the box [lo, lo + L) along each axis, repeated in space. A pair (i, j) interacts
through its minimum image: the branch vector d = x_j + s L - x_i with the integer image
shift s (per axis -1, 0 or +1 for wrapped positions) that makes |d| smallest. With the cut-off
r_i + r_j + skin below L / 2 along every axis the minimum image is the only image within
reach, so a pair is listed once, with its shift.

``build_pairs_periodic`` is the periodic counterpart of ``cell_list.build_pairs``: the same
half list in CSR form (rows sorted, j > i), plus ``shift`` (npairs, 3) int64. The cells tile
the box exactly (at least 3 per axis, so the 27 cells around a cell are distinct) and the
scan wraps cell indices. ``brute_force_pairs_periodic`` is its O(N^2) reference.
Deterministic: rows are built by one thread each in a fixed order.
"""

import math

import numpy as np
from numba import njit, prange

from .cell_list import _cell_coord as _cell
from .cell_list import cell_order


@njit(cache=True)
def wrap(pos, lo, length):
    """Positions brought into [lo, lo + L) along each axis (a copy)."""
    out = pos.copy()
    for i in range(pos.shape[0]):
        for a in range(3):
            v = (pos[i, a] - lo[a]) % length[a]
            out[i, a] = lo[a] + v
    return out


@njit(cache=True)
def minimum_image(d, length):
    """(d + s L, s) for one component: the image of the branch component d nearest to 0."""
    s = -math.floor(d / length + 0.5)
    return d + s * length, int(s)


@njit(cache=True)
def periodic_grid(length, rad, skin):
    """Cells tiling the periodic box: ncell[a] = floor(L_a / h), h = 2 r_max + skin (so a
    particle's partners lie in its own and the adjacent cells). Raises when an axis holds
    fewer than 3 cells: the box is then too small for the minimum image."""
    rmax = 0.0
    for i in range(rad.shape[0]):
        if rad[i] > rmax:
            rmax = rad[i]
    h = 2.0 * rmax + skin
    ncell = np.empty(3, dtype=np.int64)
    size = np.empty(3)
    for a in range(3):
        ncell[a] = int(math.floor(length[a] / h))
        if ncell[a] < 3:
            raise ValueError("periodic cell shorter than 3 cut-offs (2 r_max + skin) along "
                             "an axis: enlarge the cell or use fewer, smaller grains")
        size[a] = length[a] / ncell[a]
    return size, ncell


@njit(cache=True)
def _scan(i, pos, rad, skin, length, lo, size, ncell, start, order, out_j, out_s, write):
    nx, ny, nz = ncell[0], ncell[1], ncell[2]
    cx = _cell(pos[i, 0], lo[0], size[0], nx)
    cy = _cell(pos[i, 1], lo[1], size[1], ny)
    cz = _cell(pos[i, 2], lo[2], size[2], nz)
    cnt = 0
    for oz in range(-1, 2):
        gz = (cz + oz) % nz
        for oy in range(-1, 2):
            gy = (cy + oy) % ny
            for ox in range(-1, 2):
                gx = (cx + ox) % nx
                c = (gz * ny + gy) * nx + gx
                for p in range(start[c], start[c + 1]):
                    j = order[p]
                    if j <= i:
                        continue
                    dx, sx = minimum_image(pos[j, 0] - pos[i, 0], length[0])
                    dy, sy = minimum_image(pos[j, 1] - pos[i, 1], length[1])
                    dz, sz = minimum_image(pos[j, 2] - pos[i, 2], length[2])
                    cut = rad[i] + rad[j] + skin
                    if dx * dx + dy * dy + dz * dz < cut * cut:
                        if write:
                            out_j[cnt] = j
                            out_s[cnt, 0] = sx
                            out_s[cnt, 1] = sy
                            out_s[cnt, 2] = sz
                        cnt += 1
    return cnt


@njit(cache=True, parallel=True)
def build_pairs_periodic(pos, rad, skin, lo, length):
    """Half neighbour list (CSR, rows sorted by j) of the minimum-image pairs with gap <
    skin, and each pair's image shift: d_ij = x_j + shift L - x_i. pos must be wrapped."""
    n = pos.shape[0]
    size, ncell = periodic_grid(length, rad, skin)
    order, start = cell_order(pos, lo, size, ncell)
    counts = np.empty(n, dtype=np.int64)
    dj = np.empty(0, dtype=np.int64)
    ds = np.empty((0, 3), dtype=np.int64)
    for i in prange(n):
        counts[i] = _scan(i, pos, rad, skin, length, lo, size, ncell, start, order, dj, ds,
                          False)
    row = np.zeros(n + 1, dtype=np.int64)
    for i in range(n):
        row[i + 1] = row[i] + counts[i]
    pj = np.empty(row[n], dtype=np.int64)
    shift = np.empty((row[n], 3), dtype=np.int64)
    for i in prange(n):
        a, b = row[i], row[i + 1]
        seg = pj[a:b]
        sh = shift[a:b]
        _scan(i, pos, rad, skin, length, lo, size, ncell, start, order, seg, sh, True)
        for u in range(1, b - a):  # insertion sort of the short row, shifts alongside
            v = seg[u]
            s0, s1, s2 = sh[u, 0], sh[u, 1], sh[u, 2]
            w = u - 1
            while w >= 0 and seg[w] > v:
                seg[w + 1] = seg[w]
                sh[w + 1, 0] = sh[w, 0]
                sh[w + 1, 1] = sh[w, 1]
                sh[w + 1, 2] = sh[w, 2]
                w -= 1
            seg[w + 1] = v
            sh[w + 1, 0] = s0
            sh[w + 1, 1] = s1
            sh[w + 1, 2] = s2
    return row, pj, shift


@njit(cache=True)
def brute_force_pairs_periodic(pos, rad, skin, length):
    """O(N^2) reference: (i, j, shift) of every pair i < j whose nearest image (searched
    over all 27 images, not by the rounding rule) has a gap below skin."""
    n = pos.shape[0]
    cap = n * 64
    pi = np.empty(cap, dtype=np.int64)
    pjs = np.empty(cap, dtype=np.int64)
    sh = np.empty((cap, 3), dtype=np.int64)
    cnt = 0
    for i in range(n):
        for j in range(i + 1, n):
            best = np.inf
            bs = np.zeros(3, dtype=np.int64)
            for sx in range(-1, 2):
                for sy in range(-1, 2):
                    for sz in range(-1, 2):
                        d = ((pos[j, 0] + sx * length[0] - pos[i, 0]) ** 2
                             + (pos[j, 1] + sy * length[1] - pos[i, 1]) ** 2
                             + (pos[j, 2] + sz * length[2] - pos[i, 2]) ** 2)
                        if d < best:
                            best = d
                            bs[0], bs[1], bs[2] = sx, sy, sz
            cut = rad[i] + rad[j] + skin
            if best < cut * cut:
                pi[cnt] = i
                pjs[cnt] = j
                sh[cnt] = bs
                cnt += 1
    return pi[:cnt], pjs[:cnt], sh[:cnt]
