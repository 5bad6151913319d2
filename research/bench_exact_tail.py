"""The exact one-sided Mann-Whitney tail with ties, counted (khepmj/study/stats.py, a subset-sum table) against
the listing it replaced (every split of the pooled values enumerated): the same p, and each one's cost.

  python research/bench_exact_tail.py [--samples 300] [--seed 1]

Draws `--samples` pairs of tied samples (sizes 2 to 10 each, values on a coarse grid, as success rates of 100
points are), and for each pair five thresholds u (its own U, 0, n1 n2, n1 n2 / 2, U + 1/2); asserts that the
two give the same float for every one, then times both on two samples of 10 (C(20, 10) = 184,756 splits,
the largest a study report counts exactly): the median of 9 calls each, alternated, and their ratio.
"""

import itertools
import os
import time

import numpy as np

from khepmj.cli import common as cli
from khepmj.errors import KhepmjError
from khepmj.study.stats import _exact_tail_with_ties as counted
from khepmj.study.stats import mann_whitney_greater  # its U


def listed(both: np.ndarray, n1: int, u: float) -> float:
    """The enumeration khepmj used until 2026-12-22: every split of the pooled values, U of each."""
    less = (both[:, None] > both[None, :]).sum(axis=1)
    equal = (both[:, None] == both[None, :]).sum(axis=1)
    twice_rank = 2 * less + equal + 1
    splits = np.array(list(itertools.combinations(range(len(both)), n1)), dtype=np.intp)
    twice_u = twice_rank[splits].sum(axis=1) - n1 * (n1 + 1)
    return float((twice_u >= round(2 * u)).mean())


def main() -> int:
    p = cli.Parser(description=__doc__)
    p.add_argument("--samples", type=cli.whole_number(1), default=300)
    p.add_argument("--seed", type=int, default=1)
    args = p.parse_args()
    load = os.getloadavg()
    rng = np.random.default_rng(args.seed)
    compared = 0
    for _ in range(args.samples):
        n1, n2 = rng.integers(2, 11, 2)
        x, y = rng.integers(0, rng.integers(2, 8), n1) / 4, rng.integers(0, 6, n2) / 4
        both, u = np.concatenate([x, y]), mann_whitney_greater(x, y)[0]
        for threshold in (u, 0.0, n1 * n2, n1 * n2 / 2, u + 0.5):
            a, b = listed(both, n1, threshold), counted(both, n1, threshold)
            if a != b:
                raise KhepmjError(f"x={x.tolist()} y={y.tolist()} u={threshold}: listed {a!r}, counted {b!r}")
            compared += 1
    print(f"{compared} tails of {args.samples} tied pairs: the same float from both")
    x = np.r_[np.ones(4), np.linspace(0.5, 0.9, 6)]  # two samples of 10 with ties, as two methods' runs
    y = np.r_[np.ones(2), np.linspace(0.2, 0.8, 8)]
    both, u = np.concatenate([x, y]), mann_whitney_greater(x, y)[0]
    times = {"listed": [], "counted": []}
    for _ in range(9):
        for name, tail in (("listed", listed), ("counted", counted)):
            start = time.perf_counter()
            tail(both, 10, u)
            times[name].append(time.perf_counter() - start)
    med = {name: float(np.median(t)) for name, t in times.items()}
    print(f"10 vs 10, median of 9: listed {1000 * med['listed']:.1f} ms, counted {1000 * med['counted']:.3f} ms, "
          f"ratio {med['listed'] / med['counted']:.0f}")
    print(f"load average before {load[0]:.2f}, after {os.getloadavg()[0]:.2f} ({os.cpu_count()} CPUs)")
    return 0


if __name__ == "__main__":
    cli.run(main)
