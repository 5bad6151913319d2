"""The GA of the paper's section 3, over plain arrays: it never calls the simulator.

Truncation selection (the best `selection_rate` become parents), two-point
crossover of two distinct parents with probability `crossover_rate`, gene-by-gene mutation with
probability `mutation_rate` per gene. Where the paper is silent (configs/base.yaml):
parents survive unchanged when `elitism` is on, and a mutation adds Gaussian noise.
"""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Operators:
    selection_rate: float
    crossover_rate: float
    mutation_rate: float
    mutation_sigma: np.ndarray | float  # per gene, or one for all
    elitism: bool = True


def truncation(scores: np.ndarray, rate: float) -> np.ndarray:
    """Indices of the best ceil(rate * n) by score (higher is better), best first; ties by index."""
    n = len(scores)
    keep = max(1, int(np.ceil(rate * n - 1e-9)))
    order = np.lexsort((np.arange(n), -np.asarray(scores, dtype=float)))
    return order[:keep]


def two_point_crossover(a: np.ndarray, b: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A child: a with the genes between two random cut points taken from b.

    The cuts always split: the child takes at least one gene from each parent (cuts 0 and
    n together, which would copy b whole, are drawn again), so with 3-gene patterns every
    crossover recombines.
    """
    n = len(a)
    if n < 2:
        return a.copy()
    while True:
        i, j = np.sort(rng.choice(n + 1, size=2, replace=False))
        if (i, j) != (0, n):
            break
    child = a.copy()
    child[i:j] = b[i:j]
    return child


def mutate(genes: np.ndarray, ops: Operators, rng: np.random.Generator) -> np.ndarray:
    """Each gene, with probability mutation_rate, gets N(0, sigma) added."""
    hit = rng.random(genes.shape) < ops.mutation_rate
    sigma = np.broadcast_to(ops.mutation_sigma, genes.shape)
    return np.where(hit, genes + rng.normal(0.0, 1.0, genes.shape) * sigma, genes)


def next_generation(population: np.ndarray, scores: np.ndarray, ops: Operators,
                    rng: np.random.Generator, accept=None, tries: int = 100) -> tuple[np.ndarray, np.ndarray]:
    """The next population and, for each member, the index of the member it survives as (-1: new).

    The origin array lets records (inter-generation fitness) follow a survivor. The two
    parents of a crossover are distinct members of the selected. `accept(child) -> bool`
    (optional) makes a child that fails it be bred again, up to `tries` times (the last
    try stands), so that the caller's constraint does not pile children on its boundary.
    """
    n = len(population)
    parents = truncation(scores, ops.selection_rate)
    children, origin = [], []
    if ops.elitism:
        children.extend(population[parents])
        origin.extend(parents.tolist())
    while len(children) < n:
        for _ in range(tries):
            child = _breed(population, parents, ops, rng)
            if accept is None or accept(child):
                break
        children.append(child)
        origin.append(-1)
    return np.array(children[:n]), np.array(origin[:n], dtype=np.int64)


def _breed(population, parents, ops: Operators, rng) -> np.ndarray:
    a, b = population[rng.choice(parents, size=2, replace=len(parents) < 2)]
    child = two_point_crossover(a, b, rng) if rng.random() < ops.crossover_rate else a.copy()
    return mutate(child, ops, rng)
