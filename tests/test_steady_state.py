"""The steady-state rule and block-averaged uncertainty on synthetic signals."""

import numpy as np
import pytest

from rootsweep.analysis.steady_state import blocking_sem, mser_start, steady_mean


def ar1(n, phi, sigma, rng):
    """AR(1) noise with lag-1 correlation phi and marginal std sigma."""
    e = rng.normal(scale=sigma * np.sqrt(1 - phi ** 2), size=n)
    x = np.empty(n)
    x[0] = rng.normal(scale=sigma)
    for k in range(1, n):
        x[k] = phi * x[k - 1] + e[k]
    return x


@pytest.mark.parametrize("tau", [20.0, 60.0])
def test_transient_end_found_for_a_known_plateau(tau):
    """Exponential rise to a plateau of 10 plus correlated noise: the detected start lies
    after the transient has decayed to the noise level (within 2..7 time constants) and the
    steady mean is the plateau within its stated uncertainty."""
    rng = np.random.default_rng(int(tau))
    n = 2000
    t = np.arange(n)
    y = 10.0 * (1 - np.exp(-t / tau)) + ar1(n, 0.8, 0.3, rng)
    k, mean, sem = steady_mean(y)
    assert 2 * tau <= k <= 7 * tau
    assert abs(mean - 10.0) < 3 * sem
    assert sem < 0.05


def test_no_transient_keeps_nearly_everything():
    rng = np.random.default_rng(1)
    y = 5.0 + ar1(1500, 0.5, 1.0, rng)
    assert mser_start(y) < 0.2 * len(y)


def test_blocking_corrects_for_correlation():
    """For AR(1) the true SEM is sigma / sqrt(n) * sqrt((1 + phi) / (1 - phi)); the naive
    estimate is too small by that factor (3 for phi = 0.8); blocking recovers it within 25 %."""
    rng = np.random.default_rng(2)
    n, phi, sigma = 2 ** 15, 0.8, 1.0
    y = ar1(n, phi, sigma, rng)
    true = sigma / np.sqrt(n) * np.sqrt((1 + phi) / (1 - phi))
    naive = y.std(ddof=1) / np.sqrt(n)
    assert naive < 0.5 * true
    assert blocking_sem(y) == pytest.approx(true, rel=0.25)


def test_rejects_non_finite():
    with pytest.raises(ValueError):
        steady_mean([1.0, np.nan, 2.0])
