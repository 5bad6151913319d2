"""The paper's eight methods as one loop with switches (configs/methodN.yaml).

One generation of co-evolution (section 4.2), as the paper orders it:
  1. the patterns are evaluated by the robots (all of them, or the top k);
  2. the patterns evolve;
  3. the robots are evaluated by the patterns (all of them, or the top k), each
     pattern `robot_repeats` times;
  4. the robots evolve.
Methods 1 and 2 are the plain GA: one start point (the centre, or a new random one
each generation) evaluates every robot once.

Directions: robots maximise `fitness` (eq. 1-2; a robot's fitness in a generation is
its mean over its evaluations, which ranks as the paper's sum does). A pattern's
`difficulty_sum` is the sum of the evaluating robots' fitness (the paper's pattern
fitness, minimised). Selection of patterns maximises
    shared_difficulty_p = sum_r (F_MAX - f_rp) / N_p,
N_p = number of patterns closer than R to p, itself included (N_p = 1 without
sharing), F_MAX = 148 the highest fitness a robot can score: dividing this
non-negative "how hard" by N penalises crowding, as sharing means to.
"""

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from khepmj import ga
from khepmj.config import Config
from khepmj.controller import GENOME_LENGTH
from khepmj.fitness import B_MM, A, C, D
from khepmj.noise import derive_seed
from khepmj.simulator import Jobs
from khepmj.world import World

F_MAX = A * B_MM + 2000**2 * C + D  # reached at step 0: 148
LOG_COLUMNS = ("generation", "evaluations", "best_fitness", "mean_fitness", "best_selection",
               "pattern_best", "pattern_mean", "pattern_spread_mm", "reached_fraction", "wall_seconds")


@dataclass
class State:
    """Everything a checkpoint holds: enough to continue exactly."""

    generation: int            # generations completed
    robots: np.ndarray         # (n, 323) genomes
    robot_score: np.ndarray    # (n,) last selection score carried by survivors; -inf for new ones
    history: np.ndarray        # (n, W) per-generation fitness, newest last, NaN where none
    patterns: np.ndarray       # (m, 3) x mm, y mm, heading rad
    pattern_score: np.ndarray  # (m,)
    best: np.ndarray           # (323,) the best robot of the last generation
    best_fitness: float

    def arrays(self) -> dict:
        return {k: np.asarray(v) for k, v in self.__dict__.items()}

    @classmethod
    def from_arrays(cls, a) -> "State":
        return cls(int(a["generation"]), a["robots"], a["robot_score"], a["history"], a["patterns"],
                   a["pattern_score"], a["best"], float(a["best_fitness"]))


@dataclass
class Generation:
    """What one generation produced: its log row and the patterns it evaluated."""

    row: dict
    patterns: np.ndarray        # (m, 3) the evaluated patterns
    difficulty_sum: np.ndarray  # (m,)


def initial_state(cfg: Config, world: World) -> State:
    rng = np.random.default_rng(np.random.SeedSequence([cfg.seed, 0xC0E]))
    n, m = cfg.robots.population, cfg.patterns.population
    robots = rng.normal(0.0, cfg.robots.init_sigma, (n, GENOME_LENGTH))
    patterns = random_patterns(world, rng, m)
    return State(0, robots, np.full(n, -np.inf), np.full((n, cfg.coevolution.inter_generation_window), np.nan),
                 patterns, np.full(m, -np.inf), robots[0].copy(), -np.inf)


def random_patterns(world: World, rng: np.random.Generator, m: int) -> np.ndarray:
    xy = world.sample_free(rng, m)
    return np.column_stack([xy, rng.uniform(-np.pi, np.pi, m)])


def repair(world: World, patterns: np.ndarray) -> np.ndarray:
    """Patterns moved to the nearest free position where they landed in an obstacle or outside."""
    out = patterns.copy()
    out[:, 2] = (out[:, 2] + np.pi) % (2 * np.pi) - np.pi
    bad = ~world.is_free(out[:, 0], out[:, 1])
    for i in np.nonzero(bad)[0]:
        out[i, :2] = world.nearest_free(*out[i, :2])
    return out


def sharing_counts(positions: np.ndarray, radius_mm: float) -> np.ndarray:
    """N_p: how many patterns lie closer than radius to each (itself included)."""
    d = np.hypot(*(positions[:, None, :2] - positions[None, :, :2]).transpose(2, 0, 1))
    return (d < radius_mm).sum(axis=1)


def inter_generation_fitness(history: np.ndarray, mode: str) -> np.ndarray:
    """Mean or sum of each robot's recorded per-generation fitness within the window."""
    valid = ~np.isnan(history)
    total = np.where(valid, history, 0.0).sum(axis=1)
    if mode == "sum":
        return total
    return total / np.maximum(valid.sum(axis=1), 1)


def record(history: np.ndarray, fitness: np.ndarray) -> np.ndarray:
    """The window shifted by one generation with this generation's fitness newest."""
    return np.concatenate([history[:, 1:], fitness[:, None]], axis=1)


def spread_mm(positions: np.ndarray) -> float:
    """Mean distance between two patterns (0 when all stand at one point, as in the paper's Fig. 8)."""
    m = len(positions)
    if m < 2:
        return 0.0
    d = np.hypot(*(positions[:, None, :2] - positions[None, :, :2]).transpose(2, 0, 1))
    return float(d.sum() / (m * (m - 1)))


def _jobs(cfg: Config, generation: int, phase: int, robots: np.ndarray, patterns: np.ndarray,
          repeats: int) -> Jobs:
    """Robot x pattern x repeat jobs, robot-major; noise keyed by (seed, generation, phase, position)."""
    r, p, k = np.meshgrid(robots, np.arange(len(patterns)), np.arange(repeats), indexing="ij")
    r, p, k = r.ravel(), p.ravel(), k.ravel()
    base = np.uint64(derive_seed(cfg.seed, generation, phase))
    linear = (r * len(patterns) + p) * repeats + k
    seeds = base + linear.astype(np.uint64) * np.uint64(0x9E3779B97F4A7C15)
    return Jobs.make(r, patterns[p, 0], patterns[p, 1], patterns[p, 2], seeds)


def _top(scores: np.ndarray, k: int) -> np.ndarray:
    return ga.truncation(scores, k / len(scores))[:k]


class Evolution:
    """Runs generations of one method; `evaluate(genomes, jobs) -> Outcomes` is the backend."""

    def __init__(self, cfg: Config, world: World, evaluate: Callable):
        self.cfg = cfg
        self.world = world
        self.evaluate = evaluate
        r, p = cfg.robots, cfg.patterns
        self.robot_ops = ga.Operators(r.selection_rate, r.crossover_rate, r.mutation_rate,
                                      r.mutation_sigma, r.elitism)
        self.pattern_ops = ga.Operators(p.selection_rate, p.crossover_rate, p.mutation_rate,
                                        np.array([p.mutation_sigma_mm, p.mutation_sigma_mm,
                                                  p.mutation_sigma_heading]), p.elitism)

    def step(self, state: State) -> tuple[State, Generation]:
        t0 = time.perf_counter()
        g = state.generation
        rng = np.random.default_rng(np.random.SeedSequence([self.cfg.seed, g, 0x6E]))
        co = self.cfg.coevolution
        if co.scheme in ("ga_fixed", "ga_random"):
            state, gen = self._ga_generation(state, rng)
        else:
            state, gen = self._coevolution_generation(state, rng)
        gen.row["wall_seconds"] = time.perf_counter() - t0
        return state, gen

    # -- methods 1 and 2 ------------------------------------------------------------
    def _ga_generation(self, state: State, rng) -> tuple[State, Generation]:
        co = self.cfg.coevolution
        if co.scheme == "ga_fixed":
            self.world.check_start(co.fixed_start[0], co.fixed_start[1], "coevolution.fixed_start")
            start = np.array([co.fixed_start], dtype=float)
        else:
            start = random_patterns(self.world, rng, 1)
        n = len(state.robots)
        jobs = _jobs(self.cfg, state.generation, 2, np.arange(n), start, 1)
        out = self.evaluate(state.robots, jobs)
        fit = out.fitness
        difficulty = np.array([fit.sum()])
        return self._evolve_robots(state, rng, fit, out.reached.mean(), len(jobs), start, start, difficulty)

    # -- methods 3 to 8 -------------------------------------------------------------
    def _coevolution_generation(self, state: State, rng) -> tuple[State, Generation]:
        cfg, co = self.cfg, self.cfg.coevolution
        n, m = len(state.robots), len(state.patterns)
        modified = co.scheme == "modified"
        # 1. patterns evaluated by all robots, or by the top k
        evaluators = _top(state.robot_score, min(co.top_k, n)) if modified else np.arange(n)
        jobs1 = _jobs(cfg, state.generation, 0, evaluators, state.patterns, 1)
        out1 = self.evaluate(state.robots, jobs1)
        f1 = out1.fitness.reshape(len(evaluators), m)
        difficulty_sum = f1.sum(axis=0)
        counts = sharing_counts(state.patterns, co.sharing_radius_mm) if co.sharing else np.ones(m)
        shared = (len(evaluators) * F_MAX - difficulty_sum) / counts
        evaluated = state.patterns
        # 2. patterns evolve
        new_patterns, origin = ga.next_generation(state.patterns, shared, self.pattern_ops, rng)
        new_patterns = repair(self.world, new_patterns)
        pattern_score = np.where(origin >= 0, shared[np.maximum(origin, 0)], -np.inf)
        # 3. robots evaluated by all (new) patterns, or by the top k, each robot_repeats times
        judges = new_patterns[_top(pattern_score, min(co.top_k, m))] if modified else new_patterns
        jobs2 = _jobs(cfg, state.generation, 1, np.arange(n), judges, co.robot_repeats)
        out2 = self.evaluate(state.robots, jobs2)
        fit = out2.fitness.reshape(n, -1).mean(axis=1)
        reached = np.concatenate([out1.reached, out2.reached]).mean()
        state = State(state.generation, state.robots, state.robot_score, state.history, new_patterns,
                      pattern_score, state.best, state.best_fitness)
        return self._evolve_robots(state, rng, fit, reached, len(jobs1) + len(jobs2), evaluated,
                                   new_patterns, difficulty_sum)

    # -- 4. robots evolve -------------------------------------------------------------
    def _evolve_robots(self, state: State, rng, fit, reached, evaluations, evaluated, next_patterns,
                       difficulty_sum) -> tuple[State, Generation]:
        co = self.cfg.coevolution
        history = record(state.history, fit)
        score = inter_generation_fitness(history, co.inter_generation_mode) if co.inter_generation else fit
        best = int(ga.truncation(score, 1 / len(score))[0])
        robots, origin = ga.next_generation(state.robots, score, self.robot_ops, rng)
        survivor = origin >= 0
        new_history = np.where(survivor[:, None], history[np.maximum(origin, 0)], np.nan)
        new_score = np.where(survivor, score[np.maximum(origin, 0)], -np.inf)
        row = {
            "generation": state.generation,
            "evaluations": int(evaluations),
            "best_fitness": float(fit.max()),
            "mean_fitness": float(fit.mean()),
            "best_selection": float(score[best]),
            "pattern_best": float(difficulty_sum.min()),
            "pattern_mean": float(difficulty_sum.mean()),
            "pattern_spread_mm": spread_mm(evaluated),
            "reached_fraction": float(reached),
        }
        new = State(state.generation + 1, robots, new_score, new_history, next_patterns,
                    state.pattern_score, state.robots[best].copy(), float(score[best]))
        return new, Generation(row, evaluated, difficulty_sum)
