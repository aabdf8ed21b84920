"""Where the transient ends, and the steady mean with its uncertainty.

Start of the steady part: MSER-5 (the Marginal Standard Error Rule of White, 1997, on
batch means of 5 samples): the truncation d that minimises
    MSER(d) = sum_{k>d} (y_k - mean_{>d})^2 / (n - d)^2
over the first half of the series (limiting the search to half keeps at least half of the
samples for the mean, as usual for MSER).

Standard error of the steady mean: samples of a DEM force signal are correlated, so the
naive sigma/sqrt(n) is too small. Flyvbjerg & Petersen (1989) blocking: average pairs of
neighbours repeatedly; the SEM estimate rises with the block length and plateaus once
blocks are longer than the correlation time. We take the largest estimate over block
levels that keep at least 32 blocks (the estimate at n blocks has a relative error of
1/sqrt(2(n-1)), 13 % at 32; fewer blocks would make the maximum a noisy upward bias), or at
least 8 blocks for series shorter than 64 samples.
"""

import math

import numpy as np


def mser_start(y, batch=5):
    """Index of the first steady sample (MSER-5)."""
    y = np.asarray(y, dtype=float)
    n = len(y) // batch
    if n < 4:
        return 0
    b = y[: n * batch].reshape(n, batch).mean(axis=1)
    best, best_d = math.inf, 0
    for d in range(0, n // 2 + 1):
        tail = b[d:]
        m = len(tail)
        stat = float(np.sum((tail - tail.mean()) ** 2)) / (m * m)
        if stat < best:
            best, best_d = stat, d
    return best_d * batch


def blocking_sem(y, min_blocks=None):
    """Standard error of the mean of a correlated series (Flyvbjerg-Petersen blocking)."""
    x = np.asarray(y, dtype=float)
    if len(x) < 2:
        return math.nan
    if min_blocks is None:
        min_blocks = 32 if len(x) >= 64 else 8
    best = 0.0
    while len(x) >= min_blocks:
        n = len(x)
        sem = math.sqrt(np.var(x, ddof=1) / n) if n > 1 else 0.0
        best = max(best, sem)
        x = 0.5 * (x[: n // 2 * 2 : 2] + x[1: n // 2 * 2 : 2])
    return best


def steady_mean(y):
    """(start index, mean, SEM) of the steady part of a series."""
    y = np.asarray(y, dtype=float)
    if len(y) == 0 or not np.all(np.isfinite(y)):
        raise ValueError("steady_mean needs a non-empty, finite series")
    k = mser_start(y)
    tail = y[k:]
    return k, float(tail.mean()), blocking_sem(tail)
