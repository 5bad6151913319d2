"""What an environment pattern is in a run: its genes, how they are drawn, repaired and compared.

The paper's pattern is a start (x mm, y mm, heading rad). With `patterns.any_goal` (issue 16) it
also carries the goal lamp (lamp x mm, lamp y mm), and with several arenas (`arenas`) the index
of the arena it is set in, last:

    (x, y, heading[, lamp x, lamp y][, arena])

A lamp is repaired into free space as the start is (a free cell is where the robot fits, so a
robot can always come within the goal radius of it). Two patterns are as far apart as the larger
of their starts' and their lamps' distances, and patterns of different arenas infinitely far:
sharing then counts as crowded only patterns that set the same problem, a start near a start
*and* a lamp near a lamp, with the paper's R in the plane of each (docs/MODEL.md).
"""

import numpy as np

from khepmj.world.world import World

LAMP = slice(3, 5)
GOAL_MARGIN_MM = 50.0  # as khepmj.sim.protocol: a drawn lamp lies at least 10 forward steps beyond the goal radius


class PatternSpace:
    """The pattern genes of one run: its worlds (one per arena) and whether patterns carry a lamp."""

    def __init__(self, worlds, any_goal: bool = False, goal_radius_mm: float = 50.0):
        self.worlds = [worlds] if isinstance(worlds, World) else list(worlds)
        self.any_goal = bool(any_goal)
        self.several = len(self.worlds) > 1
        self.width = 3 + 2 * self.any_goal + self.several
        self.reach_mm = float(goal_radius_mm) + GOAL_MARGIN_MM

    @classmethod
    def of(cls, cfg, worlds) -> "PatternSpace":
        return cls(worlds, cfg.patterns.any_goal, cfg.evaluation.goal_radius_mm)

    def columns(self) -> tuple[str, ...]:
        """The genes' names, as patterns.csv writes them."""
        return ("x_mm", "y_mm", "heading") + (("lamp_x_mm", "lamp_y_mm") if self.any_goal else ()) + \
            (("arena",) if self.several else ())

    def sigma(self, sigma_mm: float, sigma_heading: float) -> np.ndarray:
        """Mutation scale per gene: a lamp moves as a start does; the arena gene is redrawn instead
        (mutate_arena), never nudged."""
        return np.array([sigma_mm, sigma_mm, sigma_heading] + [sigma_mm] * (2 * self.any_goal) + [0.0] * self.several)

    def arena_of(self, patterns: np.ndarray) -> np.ndarray:
        if not self.several:
            return np.zeros(len(patterns), dtype=np.int64)
        return np.clip(np.rint(patterns[:, -1]), 0, len(self.worlds) - 1).astype(np.int64)

    def random(self, rng: np.random.Generator, m: int) -> np.ndarray:
        """m patterns drawn uniformly: the arena, the start over its free space, the heading, and a lamp
        over free space at least the goal radius + 50 mm from the start."""
        if not self.any_goal and not self.several:  # the paper's draws, in the paper's order
            xy = self.worlds[0].sample_free(rng, m)
            return np.column_stack([xy, rng.uniform(-np.pi, np.pi, m)])
        arena = rng.integers(0, len(self.worlds), m) if self.several else np.zeros(m, dtype=np.int64)
        out = np.zeros((m, self.width))
        for i, a in enumerate(arena):
            world = self.worlds[a]
            out[i, :2] = world.sample_free(rng, 1)[0]
            out[i, 2] = rng.uniform(-np.pi, np.pi)
            if self.any_goal:
                out[i, LAMP] = self.random_lamp(world, rng, out[i, :2])
        if self.several:
            out[:, -1] = arena
        return out

    def random_lamp(self, world: World, rng: np.random.Generator, start) -> np.ndarray:
        """A lamp over free space, reach_mm or more from the start (the nearest such free cell after 100 tries)."""
        for _ in range(100):
            lamp = world.sample_free(rng, 1)[0]
            if np.hypot(*(lamp - start)) >= self.reach_mm:
                return lamp
        cells = world.free_cells()
        return cells[int(np.argmax(np.hypot(*(cells - start).T)))]

    def is_free(self, pattern: np.ndarray) -> bool:
        """Whether a pattern's start (and lamp) lie in its arena's free space."""
        world = self.worlds[int(self.arena_of(pattern[None])[0])]
        ok = bool(world.is_free(pattern[0], pattern[1]))
        return ok and (not self.any_goal or bool(world.is_free(pattern[3], pattern[4])))

    def mutate_arena(self, patterns: np.ndarray, origin: np.ndarray, rate: float,
                     rng: np.random.Generator) -> np.ndarray:
        """Each new child's arena redrawn with probability `rate` (its start and lamp are then repaired
        into that arena's free space); survivors keep theirs. Nothing drawn with one arena."""
        if not self.several:
            return patterns
        out = patterns.copy()
        new = np.nonzero(origin < 0)[0]
        hit = rng.random(len(new)) < rate
        out[new[hit], -1] = rng.integers(0, len(self.worlds), int(hit.sum()))
        return out

    def repair(self, patterns: np.ndarray) -> np.ndarray:
        """Headings wrapped to [-pi, pi), the arena gene made a valid index, and a start or lamp still
        in an obstacle or outside moved to the nearest free position of its arena."""
        out = patterns.copy()
        out[:, 2] = (out[:, 2] + np.pi) % (2 * np.pi) - np.pi
        arena = self.arena_of(out)
        if self.several:
            out[:, -1] = arena
        for a, world in enumerate(self.worlds):
            rows = np.nonzero(arena == a)[0]
            for cols in ([0, 1], [3, 4]) if self.any_goal else ([0, 1],):
                bad = rows[~world.is_free(out[rows, cols[0]], out[rows, cols[1]])]
                for i in bad:
                    out[i, cols] = world.nearest_free(*out[i, cols])
        return out

    def distances(self, patterns: np.ndarray) -> np.ndarray:
        """(m, m) pattern distances in mm: the starts', or the larger of the starts' and the lamps';
        infinite between arenas."""
        d = pairwise_mm(patterns[:, :2])
        if self.any_goal:
            d = np.maximum(d, pairwise_mm(patterns[:, LAMP]))
        if self.several:
            arena = self.arena_of(patterns)
            d = np.where(arena[:, None] == arena[None, :], d, np.inf)
        return d

    def distances_to(self, patterns: np.ndarray, pattern: np.ndarray) -> np.ndarray:
        """(n,) distances in mm from each of `patterns` to one `pattern`, as `distances` measures them."""
        d = np.hypot(*(patterns[:, :2] - pattern[:2]).T)
        if self.any_goal:
            d = np.maximum(d, np.hypot(*(patterns[:, LAMP] - pattern[LAMP]).T))
        if self.several:
            d = np.where(self.arena_of(patterns) == self.arena_of(pattern[None])[0], d, np.inf)
        return d

    def spread_mm(self, patterns: np.ndarray) -> float:
        """Mean distance between two patterns set in the same arena (0 when all set one problem, as
        in the paper's Fig. 8); for the paper's patterns the mean distance between two starts."""
        m = len(patterns)
        if m < 2:
            return 0.0
        d = self.distances(patterns)
        if not self.several:
            return float(d.sum() / (m * (m - 1)))
        pairs = np.isfinite(d) & ~np.eye(m, dtype=bool)
        return float(d[pairs].mean()) if pairs.any() else 0.0

    def job_columns(self, patterns: np.ndarray) -> dict:
        """Jobs.make's keyword arguments for these patterns' lamps and arenas (none for the paper's)."""
        out = {}
        if self.any_goal:
            out["goal_x_mm"], out["goal_y_mm"] = patterns[:, 3], patterns[:, 4]
        if self.several:
            out["arena"] = self.arena_of(patterns)
        return out


def pairwise_mm(xy: np.ndarray) -> np.ndarray:
    """(m, m) distances between points (m, 2)."""
    return distances_mm(xy, xy)


def distances_mm(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(m, n) distances from points a (m, 2) to points b (n, 2)."""
    return np.hypot(*(a[:, None, :] - b[None, :, :]).transpose(2, 0, 1))
