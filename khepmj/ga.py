"""The GA of the paper's section 3, over plain arrays: it never calls the simulator.

Truncation selection (the best `selection_rate` become parents), two-point
crossover with probability `crossover_rate`, gene-by-gene mutation with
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
    """A child: a with the genes between two random cut points taken from b."""
    n = len(a)
    i, j = np.sort(rng.choice(n + 1, size=2, replace=False))
    child = a.copy()
    child[i:j] = b[i:j]
    return child


def mutate(genes: np.ndarray, ops: Operators, rng: np.random.Generator) -> np.ndarray:
    """Each gene, with probability mutation_rate, gets N(0, sigma) added."""
    hit = rng.random(genes.shape) < ops.mutation_rate
    sigma = np.broadcast_to(ops.mutation_sigma, genes.shape)
    return np.where(hit, genes + rng.normal(0.0, 1.0, genes.shape) * sigma, genes)


def next_generation(population: np.ndarray, scores: np.ndarray, ops: Operators,
                    rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """The next population and, for each member, the index of the member it survives as (-1: new).

    The origin array lets records (inter-generation fitness) follow a survivor.
    """
    n = len(population)
    parents = truncation(scores, ops.selection_rate)
    children, origin = [], []
    if ops.elitism:
        children.extend(population[parents])
        origin.extend(parents.tolist())
    while len(children) < n:
        a, b = population[rng.choice(parents, size=2)]
        child = two_point_crossover(a, b, rng) if rng.random() < ops.crossover_rate else a.copy()
        children.append(mutate(child, ops, rng))
        origin.append(-1)
    return np.array(children[:n]), np.array(origin[:n], dtype=np.int64)
