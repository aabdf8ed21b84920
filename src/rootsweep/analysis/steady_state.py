"""Where the transient ends, the steady mean with its uncertainty, and a test the window
must pass before its mean counts as steady.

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

MSER alone accepts any series: on a ramp it truncates at half and reports the mean of the
second half. ``steady_test`` therefore tests the window it leaves (``SteadyRule``):

1. length: the window must span ``min_travel_root`` D_root of tip travel for
   D_root/D50 >= ``ratio_split``, and ``min_travel_d50`` D50 below (a thin tip meets one
   grain per D50 of travel: a mean over a few grains is not a steady value), and hold at
   least ``min_records`` records;
2. trend: the window is cut into ``batches`` batches (10 by default) and a least-squares
   line y = a + b x (x the depth) is fitted to their means; batch means of a series whose
   correlation time is shorter than a batch are nearly independent, so the ordinary t test
   of the slope (batches - 2 degrees of freedom, scipy.stats.linregress) keeps its level.
   The line's change across the window relative to the mean, trend = b L / mean, is the
   size of the drift. The window fails when the slope is significant (two-sided, level
   ``alpha``) *and* |trend| exceeds ``trend_tol``. The significance test alone would, on a long enough record, reject a drift of
   0.1 % that no one cares about; the tolerance alone would reject pure noise. A ramp of
   30 % over the window with correlated noise fails both (tests/test_steady_state.py).

The trend's 95 % confidence half-width, ``trend_ci`` = t(0.975, batches - 2) x slope_se x
L / mean, is the test's resolution: a ramp much smaller than it passes whatever its size
relative to ``trend_tol``. It is reported beside every verdict (report, sweep file), since
a window on a grain-scale signal (D_root/D50 < 1: 100-300 % measured) cannot tell a flat
series from a steep ramp, and its "steady" says only that no ramp was seen.

Where a point is an ensemble of packings, ``ensemble_steady_test`` applies the same trend
test to the ensemble's mean curve over the depths every packing's steady window covers:
the packings are independent, so the resolution shrinks as 1/sqrt(n) with the packings,
where a longer window of one packing buys little once slow, grain-scale fluctuations
dominate (at D_root/D50 = 0.1 the trend_ci of 2.5 to 15 D50 windows of one packing falls
only as L^-0.16, measured on the converged profile's runs: README, "Steady state").
"""

import dataclasses
import math

import numpy as np
from scipy import stats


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


def inefficiency(y):
    """Statistical inefficiency g >= 1 of a series: n SEM_blocking^2 / variance."""
    y = np.asarray(y, dtype=float)
    var = float(np.var(y, ddof=1)) if len(y) > 1 else 0.0
    if not var > 0.0:
        return 1.0
    return max(1.0, len(y) * blocking_sem(y) ** 2 / var)


def steady_mean(y):
    """(start index, mean, SEM) of the steady part of a series (MSER start)."""
    y = np.asarray(y, dtype=float)
    if len(y) == 0 or not np.all(np.isfinite(y)):
        raise ValueError("steady_mean needs a non-empty, finite series")
    k = mser_start(y)
    tail = y[k:]
    return k, float(tail.mean()), blocking_sem(tail)


@dataclasses.dataclass(frozen=True)
class SteadyRule:
    """Thresholds of the steady-state test (config section ``steady``; README)."""
    min_travel_root: float = 1.0   # window length in D_root, for D_root/D50 >= ratio_split
    min_travel_d50: float = 10.0   # window length in D50, for D_root/D50 < ratio_split
    ratio_split: float = 1.0
    alpha: float = 0.05            # significance level of the trend test
    trend_tol: float = 0.05        # a trend below this fraction of the mean is not a trend
    min_records: int = 20
    batches: int = 10              # batch means of the trend test
    # the window's earliest start, in D_root (D_root/D50 >= ratio_split) or D50 (below): MSER
    # searches the series from there on; 0: from the first record. A slow start-up rise that
    # the whole-series MSER keeps in the window fails the trend test, where a window started
    # past it passes (6.8 at 40 D_root: README, "A window start past the transient")
    min_start_root: float = 0.0
    min_start_d50: float = 0.0
    # an entry over two or more steady packings enters the tables only where their mean
    # curve passes the test too (ensemble_steady_test); False: reported beside, not a gate
    ensemble_gate: bool = True

    @classmethod
    def from_config(cls, cfg):
        """From a mapping (the ``steady`` section); unknown keys are an error."""
        cfg = dict(cfg or {})
        names = {f.name for f in dataclasses.fields(cls)}
        bad = sorted(set(cfg) - names)
        if bad:
            raise ValueError(f"steady: unknown key(s) {bad}; allowed {sorted(names)}")
        return cls(**cfg)

    def min_start(self, d_root, d50):
        """Earliest depth [m] a window may start at."""
        if d_root >= self.ratio_split * d50:
            return self.min_start_root * d_root
        return self.min_start_d50 * d50

    def min_travel(self, d_root, d50):
        """Shortest window [m] for an intruder of diameter d_root in grains of d50."""
        if d_root >= self.ratio_split * d50:
            return self.min_travel_root * d_root
        return self.min_travel_d50 * d50


def trend_test(x, y, batches=10):
    """Least-squares line through the batch means of (x, y) and its trend test.

    The window is cut into `batches` consecutive batches of equal length; their means
    (x_b, y_b) are far less correlated than the records (a batch spans many correlation
    times), so the ordinary t test of the slope of y_b on x_b, with batches - 2 degrees of
    freedom (scipy.stats.linregress), holds its level for correlated noise, where a test on
    the raw records with an estimated correlation time does not (blocking underestimates
    long correlation times in short windows). Returns dict: slope, slope_se, t, p_value,
    trend (change of the line across the window / mean of y), trend_ci (its 95 %
    half-width), batches."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    n = len(y)
    nb = min(int(batches), n)
    nan = dict(slope=math.nan, slope_se=math.nan, t=math.nan, p_value=math.nan,
               trend=math.nan, trend_ci=math.nan, batches=nb)
    if nb < 3 or not np.ptp(x) > 0.0:
        return nan
    edges = np.linspace(0, n, nb + 1).astype(int)
    xb = np.array([x[a:b].mean() for a, b in zip(edges[:-1], edges[1:])])
    yb = np.array([y[a:b].mean() for a, b in zip(edges[:-1], edges[1:])])
    if not np.ptp(xb) > 0.0:
        return nan
    return _line_test(xb, yb, float(np.ptp(x)), float(y.mean()))


def _line_test(xb, yb, length, mean):
    """The least-squares line through batch means (xb, yb) and its t test (len(xb) - 2
    degrees of freedom): slope, slope_se, t, p_value, trend (the line's change across
    `length`, over `mean`), trend_ci (its 95 % half-width), batches."""
    nb = len(xb)
    fit = stats.linregress(xb, yb)
    se = float(fit.stderr)
    t = fit.slope / se if se > 0.0 else (math.inf if fit.slope != 0.0 else 0.0)
    p = float(fit.pvalue) if se > 0.0 else (0.0 if fit.slope != 0.0 else 1.0)
    trend = fit.slope * length / mean if mean != 0.0 else math.inf
    # 95 % half-width of the relative trend (t with batches - 2 degrees of freedom)
    ci = float(stats.t.ppf(0.975, nb - 2)) * se * length / abs(mean) \
        if mean != 0.0 else math.inf
    return dict(slope=float(fit.slope), slope_se=se, t=float(t), p_value=p,
                trend=float(trend), trend_ci=float(ci), batches=nb)


def steady_test(depth, y, d_root, d50, rule=None):
    """The steady-state verdict of one penetration series.

    depth: tip travel of each record [m]; y: the pressure (or force) of each record.
    Returns a dict: start (index of the first steady record, MSER-5 over the records from
    rule.min_start on), start_depth, mean,
    sem (blocking), n (records in the window), window (travel across it, m),
    window_D_root, window_D50, trend (relative change of the fitted line across the window),
    trend_ci (its 95 % half-width: the test's resolution), slope, slope_se, t, p_value,
    batches, steady (bool), reason ('' when steady; else 'short
    window' and/or 'trend')."""
    rule = SteadyRule() if rule is None else rule
    x = np.asarray(depth, dtype=float)
    y = np.asarray(y, dtype=float)
    if len(y) == 0 or len(x) != len(y) or not (np.all(np.isfinite(y)) and np.all(np.isfinite(x))):
        raise ValueError("steady_test needs finite depth and value series of one length")
    k0, start = 0, rule.min_start(d_root, d50)
    if start > 0.0:  # the first record at or past the earliest start (none: the last record)
        past = np.flatnonzero(x >= start * (1.0 - 1e-12))
        k0 = int(past[0]) if len(past) else len(y) - 1
    k = k0 + mser_start(y[k0:])
    xw, yw = x[k:], y[k:]
    window = float(xw[-1] - xw[0]) if len(xw) else 0.0
    out = dict(start=int(k), start_depth=float(x[k]), mean=float(yw.mean()),
               sem=blocking_sem(yw), n=int(len(yw)), window=window,
               window_D_root=window / d_root, window_D50=window / d50)
    out.update(trend_test(xw, yw, rule.batches))
    reasons = []
    if window < rule.min_travel(d_root, d50) * (1.0 - 1e-9) or len(yw) < rule.min_records:
        reasons.append("short window")
    tr = out["trend"]
    if not math.isfinite(tr) or (out["p_value"] < rule.alpha and abs(tr) > rule.trend_tol):
        reasons.append("trend")
    out["steady"] = not reasons
    out["reason"] = ", ".join(reasons)
    return out


def ensemble_trend_test(series, start, end, batches=10):
    """The trend test (``trend_test``) of an ensemble's mean curve over [start, end].

    series: one (depth, y) pair per packing. Every packing's records in [start, end] are cut
    into the same ``batches`` depth batches; a batch's ensemble mean is the mean over the
    packings of their batch means (each packing weighs alike, as in the point's mean), and
    the line through the ensemble batch means against the batch centres is tested with
    t(batches - 2), as ``trend_test`` does. Returns trend_test's dict plus ``packings``;
    NaN trend where a batch holds no record of some packing or the window is empty."""
    nb = int(batches)
    start, end = float(start), float(end)
    if len(series) < 2:
        raise ValueError(f"ensemble_trend_test needs two or more packings, got {len(series)}")
    nan = dict(slope=math.nan, slope_se=math.nan, t=math.nan, p_value=math.nan,
               trend=math.nan, trend_ci=math.nan, batches=nb, packings=len(series))
    if nb < 3 or not end > start:
        return nan
    edges = np.linspace(start, end, nb + 1)
    yb = np.zeros(nb)
    for depth, y in series:
        depth = np.asarray(depth, dtype=float)
        y = np.asarray(y, dtype=float)
        inside = (depth >= start) & (depth <= end)
        k = np.minimum(np.searchsorted(edges, depth[inside], side="right") - 1, nb - 1)
        counts = np.bincount(k, minlength=nb)
        if np.any(counts == 0):
            return nan
        yb += np.bincount(k, weights=y[inside], minlength=nb) / counts
    yb /= len(series)
    mean = float(yb.mean())
    if mean == 0.0:
        return nan
    out = _line_test(0.5 * (edges[:-1] + edges[1:]), yb, end - start, mean)
    out["packings"] = len(series)
    return out


def ensemble_steady_test(series, starts, ends, d_root, d50, rule=None):
    """The steady verdict of an ensemble of packings (one point's runs).

    series: (depth, y) per packing, each a run whose own window passed ``steady_test``;
    starts, ends: each packing's steady start and final depth [m]. The common window runs
    from the latest start to the earliest end, and the ensemble's mean curve over it fails,
    as one run's window does, where its slope is significant (``rule.alpha``) and |trend| >
    ``rule.trend_tol`` ('trend'), or where no trend can be fitted: the packings share no
    depth ('no common window'), or a batch holds no record of some packing or the mean curve
    is zero ('no fit'). The common window is not held to the
    rule's minimum travel: each run stops when its own window first passes, so the common
    one is usually a little shorter, and the minimum is there so that one run's mean rests
    on enough grains, which n packings give n-fold. d_root and d50 are recorded only
    (window_D_root, window_D50). Returns ensemble_trend_test's dict plus start, end,
    window, window_D_root, window_D50, steady, reason."""
    rule = SteadyRule() if rule is None else rule
    lo, hi = float(max(starts)), float(min(ends))
    out = ensemble_trend_test(series, lo, hi, rule.batches)
    w = max(hi - lo, 0.0)
    out.update(start=lo, end=hi, window=w, window_D_root=w / d_root, window_D50=w / d50)
    if not hi > lo:
        reason = "no common window"
    elif not math.isfinite(out["trend"]):
        reason = "no fit"
    elif out["p_value"] < rule.alpha and abs(out["trend"]) > rule.trend_tol:
        reason = "trend"
    else:
        reason = ""
    out["steady"] = not reason
    out["reason"] = reason
    return out


def stop_check(depth, y, d_root, d50, rule, confirm=0.0, passed_at=None):
    """One check of a run's stop rule on its series so far.

    The run may stop where ``steady_test`` passes at this check and passed first at
    ``passed_at``, at least ``confirm`` [m] of travel ago: a window that passes once may be a
    pause in a slow climb (seed 0 at D_root/D50 = 6.8, 40 D_root: passed at 3.34 D_root,
    then rose by 20 % to 5 D_root; docs/reproduction/widths/tip/README.md), and a climb that
    goes on fails every check a further D_root on. The checks between need not all pass: they
    test overlapping windows of one series at the rule's level each, and a steady series
    fails some of them by chance (the 6 D_root plateau run, plateau/long6, fails from 4.44 to
    5.62 D_root with trends of 6-8 % against a tolerance of 5 %), so requiring every one
    would stop a steady run only by luck. confirm = 0 stops at the first pass.
    Returns (stop, passed_at): passed_at the depth of the first passing check (None before
    one)."""
    if not steady_test(depth, y, d_root, d50, rule)["steady"]:
        return False, passed_at
    here = float(depth[-1])
    if passed_at is None:
        passed_at = here
    return here - passed_at >= confirm * (1.0 - 1e-9), passed_at


def replay_stop(depth, y, d_root, d50, rule, check_every, confirm=0.0):
    """Where a run with this stop rule would have stopped on a stored series.

    Checks every ``check_every`` records as the penetration does (scenes/penetration.py).
    Returns (stop, first_pass): the number of records the run would hold when it stops
    (None where it would travel to the series' end) and the record count at the first
    passing check (None where none passes)."""
    depth = np.asarray(depth, dtype=float)
    y = np.asarray(y, dtype=float)
    passed_at, first = None, None
    for n in range(check_every, len(y) + 1, check_every):
        stop, passed_at = stop_check(depth[:n], y[:n], d_root, d50, rule, confirm, passed_at)
        if passed_at is not None and first is None:
            first = n
        if stop:
            return n, first
    return None, first
