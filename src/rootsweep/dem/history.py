"""Contact history (shear spring, rolling spring) carried across neighbour rebuilds.

The history of a pair lives in the slot of the pair in the half list.  When the list is
rebuilt (and the particles re-sorted by cell) every active contact finds its slot again:
old indices are mapped through the permutation, the pair is re-oriented so that i < j
(the stored vectors act on j, so a swap flips their sign) and looked up by bisection.
"""

import numpy as np
from numba import njit, prange

from .cell_list import counting_sort

NHIST = 6  # shear force on j (3), rolling moment on j (3)


@njit(cache=True)
def _mapped_history(old_row, old_pj, old_hist, new_index, n):
    """Active old contacts in the new numbering, as a CSR sorted by (i, j)."""
    nold = old_row.shape[0] - 1
    npairs = old_pj.shape[0]
    active = np.zeros(npairs, dtype=np.bool_)
    na = 0
    for k in range(npairs):
        for c in range(NHIST):
            if old_hist[k, c] != 0.0:
                active[k] = True
                na += 1
                break
    a_i = np.empty(na, dtype=np.int64)
    a_j = np.empty(na, dtype=np.int64)
    a_h = np.empty((na, NHIST))
    q = 0
    for i in range(nold):
        for k in range(old_row[i], old_row[i + 1]):
            if not active[k]:
                continue
            a = new_index[i]
            b = new_index[old_pj[k]]
            s = 1.0
            if a > b:
                a, b = b, a
                s = -1.0
            a_i[q] = a
            a_j[q] = b
            for c in range(NHIST):
                a_h[q, c] = s * old_hist[k, c]
            q += 1
    mrow, by_row = counting_sort(a_i[:na], n)
    m_j = np.empty(na, dtype=np.int64)
    m_h = np.empty((na, NHIST))
    for p in range(na):
        q = by_row[p]
        m_j[p] = a_j[q]
        for c in range(NHIST):
            m_h[p, c] = a_h[q, c]
    # sort each row by j (rows are short)
    for i in range(n):
        for a in range(mrow[i] + 1, mrow[i + 1]):
            b = a
            while b > mrow[i] and m_j[b - 1] > m_j[b]:
                m_j[b - 1], m_j[b] = m_j[b], m_j[b - 1]
                for c in range(NHIST):
                    t = m_h[b - 1, c]
                    m_h[b - 1, c] = m_h[b, c]
                    m_h[b, c] = t
                b -= 1
    return mrow, m_j, m_h


@njit(cache=True, parallel=True)
def carry_history(old_row, old_pj, old_hist, new_index, new_row, new_pj):
    """History array for the new list; ``new_index[old] = new`` maps particle indices.

    Returns (hist, carried, active): active counts the old pairs with a non-zero spring,
    carried those of them found again in the new list (a pair missing from it has separated
    beyond the skin; a touching pair with zero springs, frictionless and non-rolling, is
    not counted either way).
    """
    n = new_row.shape[0] - 1
    mrow, m_j, m_h = _mapped_history(old_row, old_pj, old_hist, new_index, n)
    hist = np.zeros((new_pj.shape[0], NHIST))
    found = np.zeros(n, dtype=np.int64)
    for i in prange(n):
        lo0 = mrow[i]
        hi0 = mrow[i + 1]
        if lo0 == hi0:
            continue
        f = 0
        for k in range(new_row[i], new_row[i + 1]):
            j = new_pj[k]
            lo = lo0
            hi = hi0
            while lo < hi:
                mid = (lo + hi) // 2
                if m_j[mid] < j:
                    lo = mid + 1
                else:
                    hi = mid
            if lo < hi0 and m_j[lo] == j:
                for c in range(NHIST):
                    hist[k, c] = m_h[lo, c]
                f += 1
        found[i] = f
    return hist, found.sum(), m_j.shape[0]


def set_springs_by_id(ids, row, pj, hist, id_i, id_j, springs):
    """Write the springs of contacts named by original particle ids into hist (restarts):
    each pair re-oriented to i < j in the current numbering (a swap flips the vectors,
    which act on j) and found in the half list."""
    where = np.empty(len(ids), dtype=np.int64)
    where[ids] = np.arange(len(ids))
    a, b = where[np.asarray(id_i)], where[np.asarray(id_j)]
    h = np.array(springs, dtype=float)
    swap = a > b
    a, b = np.where(swap, b, a), np.where(swap, a, b)
    h[swap] *= -1.0
    for p, q, hh in zip(a, b, h):
        seg = pj[row[p]:row[p + 1]]
        k = np.searchsorted(seg, q)
        if k >= len(seg) or seg[k] != q:
            raise ValueError(f"contact ({p}, {q}) is not in the neighbour list")
        hist[row[p] + k] = hh


def springs_by_id(ids, row, pj, hist):
    """Active springs as (id_i, id_j, hist) for saving a restartable state."""
    nz = np.any(hist != 0.0, axis=1)
    pi = np.repeat(np.arange(len(ids)), np.diff(row))
    return ids[pi[nz]], ids[pj[nz]], hist[nz].copy()
