"""The statistics of a study, in numpy: percentile bootstrap intervals and the Mann-Whitney U test.

Every bootstrap draws from `numpy.random.default_rng(SeedSequence([BOOTSTRAP_SEED, *key]))`,
the key naming what is resampled (a method, a claim), so an interval never changes when
other methods join the study.
"""

import math

import numpy as np

BOOTSTRAP_SEED = 20261213
RESAMPLES = 10_000


def _rng(key) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence([BOOTSTRAP_SEED, *[int(k) for k in key]]))


def _resampled_means(values: np.ndarray, rng: np.random.Generator, resamples: int) -> np.ndarray:
    idx = rng.integers(0, len(values), size=(resamples, len(values)))
    return values[idx].mean(axis=1)


def bootstrap_mean(values, key=(), resamples: int = RESAMPLES) -> tuple[float, float, float]:
    """Mean and its 95 % percentile-bootstrap interval (over the given runs)."""
    v = np.asarray(values, dtype=float)
    means = _resampled_means(v, _rng(key), resamples)
    lo, hi = np.percentile(means, [2.5, 97.5])
    return float(v.mean()), float(lo), float(hi)


def bootstrap_difference(x, y, key=(), resamples: int = RESAMPLES) -> tuple[float, float, float]:
    """mean(x) - mean(y) and its 95 % interval, x and y resampled independently (x first)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    rng = _rng(key)
    diff = _resampled_means(x, rng, resamples) - _resampled_means(y, rng, resamples)
    lo, hi = np.percentile(diff, [2.5, 97.5])
    return float(x.mean() - y.mean()), float(lo), float(hi)


def mann_whitney_greater(x, y) -> tuple[float, float, str]:
    """One-sided Mann-Whitney U test of "x tends to be larger than y": (U of x, p-value, method).

    Exact (the permutation distribution of U) when no value is tied, else the normal
    approximation with tie correction and continuity correction. U counts the pairs with
    x > y, ties as one half.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    n1, n2 = len(x), len(y)
    u = float((x[:, None] > y[None, :]).sum() + 0.5 * (x[:, None] == y[None, :]).sum())
    both = np.concatenate([x, y])
    _, counts = np.unique(both, return_counts=True)
    if (counts == 1).all():
        return u, _exact_upper(int(round(u)), n1, n2), "exact"
    n = n1 + n2
    ties = float((counts**3 - counts).sum())
    var = n1 * n2 / 12.0 * ((n + 1) - ties / (n * (n - 1)))
    if var <= 0:  # every value equal: no evidence either way
        return u, 1.0, "normal"
    z = (u - n1 * n2 / 2.0 - 0.5) / math.sqrt(var)
    return u, 0.5 * math.erfc(z / math.sqrt(2.0)), "normal"


def _exact_upper(u: int, n1: int, n2: int) -> float:
    """P(U >= u) under the null for samples of n1 and n2 without ties."""
    # f[i][j] = counts of U over arrangements of i x's and j y's; f(i, j) = f(i-1, j) shifted by j + f(i, j-1)
    size = n1 * n2 + 1
    f = [[None] * (n2 + 1) for _ in range(n1 + 1)]
    for i in range(n1 + 1):
        for j in range(n2 + 1):
            if i == 0 or j == 0:
                c = np.zeros(size)
                c[0] = 1.0
            else:
                c = f[i][j - 1].copy()
                c[j:] += f[i - 1][j][: size - j]
            f[i][j] = c
    dist = f[n1][n2]
    return float(dist[u:].sum() / dist.sum())
