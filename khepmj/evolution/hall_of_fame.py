"""Methods 9 and 10 (beyond the paper, docs/MODEL.md): competitive fitness sharing among patterns
and a hall of fame of past patterns, after Rosin & Belew, "New methods for competitive
coevolution", Evolutionary Computation 5(1), 1997.

A robot is *defeated* by a pattern when it does not reach the goal from it (Outcomes.reached
False); a job whose physics blew up defeats nobody. Over plain arrays: it never calls the
simulator, and its only randomness (the archive sample) is keyed by (seed, generation).
"""

import numpy as np

ARCHIVE_SAMPLE_KEY = 0xA7C  # the archive sample's stream: SeedSequence([seed, generation, ARCHIVE_SAMPLE_KEY])


def defeats(reached: np.ndarray, unstable: np.ndarray) -> np.ndarray:
    """True where the robot did not reach the goal (an unstable job counts as no defeat)."""
    return ~np.asarray(reached, dtype=bool) & ~np.asarray(unstable, dtype=bool)


def competitive_share(defeated: np.ndarray) -> np.ndarray:
    """Rosin & Belew's competitive shared fitness of each pattern (defeated: robots x patterns):
    sum over the robots r it defeats of 1 / (number of patterns that defeat r)."""
    defeated = np.asarray(defeated, dtype=float)
    count = defeated.sum(axis=1, keepdims=True)
    return (defeated / np.maximum(count, 1.0)).sum(axis=0)


def lexicographic(primary: np.ndarray, secondary: np.ndarray) -> np.ndarray:
    """Scores (dense ranks, higher better) ordering by primary, then secondary: equal pairs tie."""
    pairs = np.column_stack([primary, secondary]).astype(float)
    order = np.lexsort((pairs[:, 1], pairs[:, 0]))
    sorted_pairs = pairs[order]
    new = np.r_[True, (np.diff(sorted_pairs, axis=0) != 0).any(axis=1)]
    score = np.empty(len(pairs))
    score[order] = np.cumsum(new) - 1
    return score


def sample(size: int, k: int, seed: int, generation: int) -> np.ndarray:
    """Indices of the k archive entries (all of them when fewer) every robot faces this generation."""
    if size <= k:
        return np.arange(size)
    rng = np.random.default_rng(np.random.SeedSequence([seed, generation, ARCHIVE_SAMPLE_KEY]))
    return np.sort(rng.choice(size, size=k, replace=False))


def admit(archive: np.ndarray, born: np.ndarray, defeated: np.ndarray, candidates: np.ndarray,
          candidate_defeated: np.ndarray, generation: int, entries: int, max_size: int,
          min_distance_mm: float, leaves: str, distance=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The archive after up to `entries` candidates (best first) enter, each at least min_distance_mm
    from every entry; a full archive first loses its oldest entry, or (leaves: solved) the one
    that defeated the fewest robots when last faced (ties: the oldest).

    distance(archive, pattern) -> (n,) mm is the run's pattern distance (PatternSpace.distances_to:
    a lamp and an arena count, as in sharing); default: between the starts."""
    distance = distance or (lambda a, p: np.hypot(*(a[:, :2] - p[:2]).T))
    archive, born, defeated = archive.copy(), born.copy(), defeated.copy()
    admitted = 0
    for pattern, frac in zip(candidates, candidate_defeated):
        if admitted == entries:
            break
        if len(archive) and distance(archive, pattern).min() < min_distance_mm:
            continue
        if len(archive) >= max_size:
            keys = (np.arange(len(archive)), born) if leaves == "oldest" else (np.arange(len(archive)), born, defeated)
            out = int(np.lexsort(keys)[0])
            archive, born, defeated = (np.delete(a, out, axis=0) for a in (archive, born, defeated))
        archive = np.vstack([archive, pattern[None, :]])
        born = np.append(born, generation)
        defeated = np.append(defeated, frac)
        admitted += 1
    return archive, born, defeated


def defeated_fraction(defeated: np.ndarray, unstable: np.ndarray) -> np.ndarray:
    """Per pattern (columns), the fraction of the stable robots' jobs it defeated (0 where none is stable)."""
    stable = (~np.asarray(unstable, dtype=bool)).sum(axis=0)
    return np.asarray(defeated, dtype=float).sum(axis=0) / np.maximum(stable, 1)
