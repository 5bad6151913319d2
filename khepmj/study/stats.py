"""The statistics of a study, in numpy: percentile bootstrap intervals, the Mann-Whitney U test, the
smallest difference a comparison of that many runs could detect, and Holm's correction for a family of tests.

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

    Exact (the permutation distribution of U) when no value is tied; with ties, exact too where the
    arrangements of the pooled values number at most EXACT_ARRANGEMENTS (every split of them counted, ties
    as they fell: a normal approximation can give small samples a p below any the test could reach), else
    the normal approximation with tie correction and continuity correction. U counts the pairs with x > y,
    ties as one half.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    n1, n2 = len(x), len(y)
    u = float((x[:, None] > y[None, :]).sum() + 0.5 * (x[:, None] == y[None, :]).sum())
    both = np.concatenate([x, y])
    _, counts = np.unique(both, return_counts=True)
    if (counts == 1).all():
        return u, float(_exact_tail(n1, n2)[int(round(u))]), "exact"
    if math.comb(n1 + n2, n1) <= EXACT_ARRANGEMENTS:
        return u, _exact_tail_with_ties(both, n1, u), "exact, ties"
    n = n1 + n2
    ties = float((counts**3 - counts).sum())
    var = n1 * n2 / 12.0 * ((n + 1) - ties / (n * (n - 1)))
    if var <= 0:  # every value equal: no evidence either way
        return u, 1.0, "normal"
    z = (u - n1 * n2 / 2.0 - 0.5) / math.sqrt(var)
    return u, 0.5 * math.erfc(z / math.sqrt(2.0)), "normal"


# C(20, 10) = 184,756: two samples of 10 stay exact. The count below costs microseconds at any size; the bound
# stays where it was set, so that larger samples keep the normal approximation every committed report used
EXACT_ARRANGEMENTS = 200_000


def _exact_tail_with_ties(both: np.ndarray, n1: int, u: float) -> float:
    """P(U >= u) over every way of taking n1 of the pooled values as x (U of a split is the sum of its
    midranks less n1 (n1 + 1) / 2; twice the midranks are whole numbers, so the comparison is exact).
    The splits are counted, not listed: ways[k, s] is how many k of the values seen so far have twice-ranks
    summing to s (a subset-sum table; whole numbers, exact)."""
    less = (both[:, None] > both[None, :]).sum(axis=1)
    equal = (both[:, None] == both[None, :]).sum(axis=1)
    twice_rank = (2 * less + equal + 1).astype(np.int64)
    top = int(twice_rank.sum())
    ways = np.zeros((n1 + 1, top + 1), dtype=np.int64)
    ways[0, 0] = 1
    for r in twice_rank:  # each value either joins a subset (size + 1, sum + r) or not
        ways[1:, r:] += ways[:-1, :top + 1 - r].copy()
    at_least = round(2 * u) + n1 * (n1 + 1)  # twice U >= twice u
    return int(ways[n1, max(at_least, 0):].sum()) / math.comb(len(both), n1)


def detectable_difference(x, y, alpha: float = 0.05, power: float = 0.8, draws: int = 4000) -> float:
    """The smallest true difference of means that the one-sided rank test above, on samples the sizes of x
    and y, finds at p < alpha with probability `power`, if runs spread normally with these runs' pooled
    standard deviation: found by simulating that test on `draws` seeded pairs of normal samples (the same
    draws for every difference tried, so the power rises with it and bisection finds it). The test is taken
    exact, as without ties (with ties the exact test's steps fall a little differently).
    NaN below 2 runs each or with no spread at all (no estimate); infinite where no outcome of so few runs
    reaches p < alpha.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    n1, n2 = len(x), len(y)
    if n1 < 2 or n2 < 2:
        return math.nan
    tail = _exact_tail(n1, n2)  # P(U >= u) for u = 0 .. n1 n2
    rejects = np.nonzero(tail < alpha)[0]
    if not len(rejects):
        return math.inf
    u_crit = rejects[0]
    pooled = math.sqrt(((n1 - 1) * x.var(ddof=1) + (n2 - 1) * y.var(ddof=1)) / (n1 + n2 - 2))
    if pooled == 0:
        return math.nan
    rng = _rng((0, n1, n2))
    zx, zy = rng.standard_normal((draws, n1)), rng.standard_normal((draws, n2))

    def power_at(delta: float) -> float:  # delta in pooled standard deviations
        u = ((zx[:, :, None] + delta) > zy[:, None, :]).sum(axis=(1, 2))
        return float((u >= u_crit).mean())

    lo, hi = 0.0, 1.0
    while power_at(hi) < power:
        hi *= 2.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if power_at(mid) < power else (lo, mid)
    return hi * pooled


def _exact_tail(n1: int, n2: int) -> np.ndarray:
    """P(U >= u) under the null, u = 0 .. n1 n2, for samples of n1 and n2 without ties (the counts are
    whole numbers far below 2^53, so every tail sum is exact)."""
    dist = _null_counts(n1, n2)
    return dist[::-1].cumsum()[::-1] / dist.sum()


def _null_counts(n1: int, n2: int) -> np.ndarray:
    """How many arrangements of n1 x's and n2 y's give each U = 0 .. n1 n2."""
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
    return f[n1][n2]


def holm(p_values, alpha: float = 0.05) -> tuple[list[float], list[bool]]:
    """Holm-Bonferroni over one family of m tests: (adjusted p, survives) for each p, in the order given.

    Step-down: with the p's sorted, p_(1) <= ... <= p_(m) (ties in the order given), the test of rank i
    survives while p_(i) < alpha / (m - i + 1), and the first to fail stops it: it and every later one do
    not survive. Adjusted p of rank i: max over j <= i of min(1, (m - j + 1) p_(j)), so that a test survives
    exactly where its adjusted p is below alpha.
    """
    p = [float(v) for v in p_values]
    m = len(p)
    order = sorted(range(m), key=lambda i: p[i])  # sorted() is stable: ties keep the order given
    adjusted, survives = [math.nan] * m, [False] * m
    running, going = 0.0, True
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p[i]))
        adjusted[i] = running
        going = going and p[i] < alpha / (m - rank)
        survives[i] = going
    return adjusted, survives
