"""The evaluator's contract (docs/ARCHITECTURE.md): a job is (genome index, start x mm, y mm,
heading rad, noise seed[, goal lamp x, y][, arena]), and its answer an Outcomes row that depends
on the job and the world alone, whichever loop, thread count or backend ran it."""

from dataclasses import dataclass, field

import numpy as np

from khepmj.errors import KhepmjError
from khepmj.fitness import MAX_STEPS, fitness
from khepmj.world.world import World


@dataclass
class Jobs:
    """Evaluation jobs: (genome index, start x mm, start y mm, heading rad, noise seed) each, and
    optionally the job's own goal lamp (goal x mm, goal y mm; None: the world's `lamp` site for
    every job) and the arena it runs in (an index into a run's list of worlds, khepmj.sim.layouts;
    None: the first). The goal lamp replaces the world's `lamp` in the light readings, the goal
    test and the fitness; the arena's other lamps keep shining where they stand."""

    genome: np.ndarray
    x_mm: np.ndarray
    y_mm: np.ndarray
    heading: np.ndarray
    noise_seed: np.ndarray
    goal_x_mm: np.ndarray | None = None
    goal_y_mm: np.ndarray | None = None
    arena: np.ndarray | None = None

    @classmethod
    def make(cls, genome, x_mm, y_mm, heading, noise_seed, goal_x_mm=None, goal_y_mm=None,
             arena=None) -> "Jobs":
        if (goal_x_mm is None) != (goal_y_mm is None):
            raise KhepmjError("a job's goal needs both goal_x_mm and goal_y_mm (or neither)")
        extra = [v for v in (goal_x_mm, goal_y_mm, arena) if v is not None]
        arrays = np.broadcast_arrays(genome, x_mm, y_mm, heading, noise_seed, *extra)
        jobs = cls(arrays[0].astype(np.int64).ravel(), *(a.astype(float).ravel() for a in arrays[1:4]),
                   arrays[4].astype(np.uint64).ravel())
        rest = iter(arrays[5:])
        if goal_x_mm is not None:
            jobs.goal_x_mm, jobs.goal_y_mm = (next(rest).astype(float).ravel() for _ in range(2))
        if arena is not None:
            jobs.arena = next(rest).astype(np.int64).ravel()
        return jobs

    def __len__(self) -> int:
        return len(self.genome)

    def take(self, index) -> "Jobs":
        return Jobs(*(None if a is None else a[index] for a in self.astuple()))

    def astuple(self):
        return (self.genome, self.x_mm, self.y_mm, self.heading, self.noise_seed, self.goal_x_mm,
                self.goal_y_mm, self.arena)

    def goals(self, world: World) -> np.ndarray:
        """(n, 2) goal lamp positions in mm: each job's own, else the world's lamp."""
        if self.goal_x_mm is None:
            return np.broadcast_to(world.goal_mm, (len(self), 2))
        return np.stack([self.goal_x_mm, self.goal_y_mm], -1)

    @staticmethod
    def concatenate(parts) -> "Jobs":
        parts = list(parts)
        columns = list(zip(*(p.astuple() for p in parts)))
        for k in range(5, 8):  # the optional columns: all parts carry them, or none does
            if any(c is None for c in columns[k]) and not all(c is None for c in columns[k]):
                raise KhepmjError("jobs with and without their own goal or arena cannot be joined")
        return Jobs(*(None if c[0] is None else np.concatenate(c) for c in columns))


@dataclass
class Outcomes:
    """Per job: distance to the goal when the robot stopped (mm), control steps taken,
    whether it reached the goal, whether its physics blew up (MuJoCo reset it: the job is
    reported, not scored), and (when asked) its path as (steps + 1, 3) arrays of
    x mm, y mm, heading rad."""

    final_distance_mm: np.ndarray
    steps: np.ndarray
    reached: np.ndarray
    max_steps: int = MAX_STEPS
    trajectories: list | None = field(default=None, repr=False)
    unstable: np.ndarray | None = None

    def __post_init__(self):
        if self.unstable is None:
            self.unstable = np.zeros(len(self.steps), dtype=bool)

    @property
    def fitness(self) -> np.ndarray:
        """Eq. (1)-(2) per job; NaN where the physics blew up."""
        f = fitness(self.final_distance_mm, self.steps, self.reached, self.max_steps)
        return np.where(self.unstable, np.nan, f)

    @classmethod
    def empty(cls, n: int, max_steps: int, trajectory: bool) -> "Outcomes":
        """Zeroed outcomes for n jobs, to be filled in."""
        return cls(np.zeros(n), np.zeros(n, dtype=np.int64), np.zeros(n, dtype=bool), max_steps,
                   [None] * n if trajectory else None, np.zeros(n, dtype=bool))

    def __len__(self) -> int:
        return len(self.steps)

    def take(self, index) -> "Outcomes":
        trajs = None if self.trajectories is None else [self.trajectories[i] for i in index]
        return Outcomes(self.final_distance_mm[index], self.steps[index], self.reached[index],
                        self.max_steps, trajs, self.unstable[index])

    @staticmethod
    def concatenate(parts) -> "Outcomes":
        parts = list(parts)
        trajs = None
        if all(p.trajectories is not None for p in parts):
            trajs = [t for p in parts for t in p.trajectories]
        return Outcomes(np.concatenate([p.final_distance_mm for p in parts]),
                        np.concatenate([p.steps for p in parts]),
                        np.concatenate([p.reached for p in parts]), parts[0].max_steps, trajs,
                        np.concatenate([p.unstable for p in parts]))
