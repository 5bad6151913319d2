"""The paper's eight methods, and methods 9-12 beyond it, as one loop with switches (configs/methodN.yaml).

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
sharing), F_MAX the highest fitness a robot can score in max_steps (148 at the paper's
2000): dividing this non-negative "how hard" by N penalises crowding, as sharing means to.
A job whose physics blew up (Outcomes.unstable) has fitness NaN: it is counted in the
log's `unstable` column and left out of every sum and mean.

Methods 9 and 10 (docs/MODEL.md, khepmj/evolution/hall_of_fame.py) select patterns by competitive
shared fitness instead (ties broken by the score above) and keep a hall of fame: every robot
is also evaluated once on a sample of past patterns that defeated the best robot.

Step 4 is the robots' optimiser's (khepmj.evolution.robot_optimizer): the paper's GA, or CMA-ES for
methods 11 and 12 (robots.optimizer); this loop gives it the selection scores and takes the next
generation, whichever it is.
"""

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from khepmj.config import Config
from khepmj.evolution import ga, hall_of_fame, robot_optimizer
from khepmj.evolution.patterns import PatternSpace, pairwise_mm
from khepmj.fitness import f_max
from khepmj.sim.simulator import Jobs
from khepmj.world.noise import derive_seed
from khepmj.world.world import World

LOG_COLUMNS = ("generation", "evaluations", "best_fitness", "mean_fitness", "best_selection",
               "pattern_best", "pattern_mean", "pattern_spread_mm", "reached_fraction", "unstable",
               "archive_size", "wall_seconds")


def nan_mean(values: np.ndarray, axis: int) -> np.ndarray:
    """Mean over the entries that are not NaN; NaN where there are none."""
    valid = ~np.isnan(values)
    total = np.where(valid, values, 0.0).sum(axis=axis)
    count = valid.sum(axis=axis)
    return np.where(count > 0, total / np.maximum(count, 1), np.nan)


def _selectable(score: np.ndarray) -> np.ndarray:
    """Scores for selection: NaN (never evaluated stably) ranks last."""
    return np.where(np.isnan(score), -np.inf, score)


@dataclass
class State:
    """Everything a checkpoint holds: enough to continue exactly."""

    generation: int            # generations completed
    robots: np.ndarray         # (n, 323) genomes
    robot_score: np.ndarray    # (n,) last selection score carried by survivors; -inf for new ones
    history: np.ndarray        # (n, W) per-generation fitness, newest last, NaN where none
    patterns: np.ndarray       # (m, 3) x mm, y mm, heading rad; more genes with any_goal or arenas (evolution.patterns)
    pattern_score: np.ndarray  # (m,)
    best: np.ndarray           # (323,) the best robot of the last generation
    best_fitness: float
    champions: np.ndarray      # (k, 323) the top k robots of the last generation, best first; (0, 323) at first
    # the hall of fame (methods 9-10), oldest first; empty for methods 1-8 and in older checkpoints
    archive: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))   # (a, 3) x mm, y mm, heading rad
    archive_born: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))  # (a,) generation it entered
    archive_defeated: np.ndarray = field(default_factory=lambda: np.zeros(0))  # (a,) share it defeated when last faced
    # the robots' optimiser's own arrays (khepmj.evolution.robot_optimizer), saved under their names; {} for the GA
    optimizer: dict = field(default_factory=dict)

    def arrays(self) -> dict:
        own = {k: np.asarray(v) for k, v in self.__dict__.items() if k != "optimizer"}
        return own | {k: np.asarray(v) for k, v in self.optimizer.items()}

    @classmethod
    def from_arrays(cls, a) -> "State":
        archive = {k: a[k] for k in ("archive", "archive_born", "archive_defeated") if k in a}
        fields = {f.name for f in dataclasses.fields(cls)}
        optimizer = {k: v for k, v in a.items() if k not in fields}  # every other array is the optimiser's
        return cls(int(a["generation"]), a["robots"], a["robot_score"], a["history"], a["patterns"],
                   a["pattern_score"], a["best"], float(a["best_fitness"]), a["champions"], **archive,
                   optimizer=optimizer)


@dataclass
class Generation:
    """What one generation produced: its log row and the patterns it evaluated."""

    row: dict
    patterns: np.ndarray        # (m, 3 or more) the evaluated patterns
    difficulty_sum: np.ndarray  # (m,)


def initial_state(cfg: Config, world) -> State:
    """Generation 0; world: the run's World, or its list of worlds (one per arena)."""
    rng = np.random.default_rng(np.random.SeedSequence([cfg.seed, 0xC0E]))
    bred = robot_optimizer.for_config(cfg).first(rng)
    robots, (n, genes), m = bred.robots, bred.robots.shape, cfg.patterns.population
    space = PatternSpace.of(cfg, world)
    patterns = space.random(rng, m)
    return State(0, robots, np.full(n, -np.inf), np.full((n, cfg.coevolution.inter_generation_window), np.nan),
                 patterns, np.full(m, -np.inf), robots[0].copy(), -np.inf, np.zeros((0, genes)),
                 archive=np.zeros((0, space.width)), optimizer=bred.saved)


def random_patterns(world: World, rng: np.random.Generator, m: int) -> np.ndarray:
    return PatternSpace(world).random(rng, m)


def repair(world: World, patterns: np.ndarray) -> np.ndarray:
    """Headings wrapped to [-pi, pi); a pattern still in an obstacle or outside (the GA breeds
    such children again, up to 100 times) moves to the nearest free position."""
    return PatternSpace(world, any_goal=patterns.shape[1] >= 5).repair(patterns)


def sharing_counts(positions: np.ndarray, radius_mm: float, distances=None) -> np.ndarray:
    """N_p: how many patterns lie closer than radius to each (itself included); distances(patterns)
    -> (m, m) mm (default: between the starts; khepmj.evolution.patterns.PatternSpace.distances)."""
    if distances is None:
        d = np.hypot(*(positions[:, None, :2] - positions[None, :, :2]).transpose(2, 0, 1))
    else:
        d = distances(positions)
    return (d < radius_mm).sum(axis=1)


def shared_difficulty(fitness_rp: np.ndarray, counts: np.ndarray, f_max_: float) -> np.ndarray:
    """sum_r (F_MAX - f_rp) / N_p per pattern (fitness_rp: evaluators x patterns; NaN left out)."""
    return np.nansum(f_max_ - fitness_rp, axis=0) / counts


def inter_generation_fitness(history: np.ndarray, mode: str) -> np.ndarray:
    """Mean or sum of each robot's recorded per-generation fitness within the window
    (NaN where none is recorded)."""
    valid = ~np.isnan(history)
    total = np.where(valid, history, 0.0).sum(axis=1)
    if mode == "sum":
        return np.where(valid.any(axis=1), total, np.nan)
    return nan_mean(history, axis=1)


def record(history: np.ndarray, fitness: np.ndarray) -> np.ndarray:
    """The window shifted by one generation with this generation's fitness newest."""
    return np.concatenate([history[:, 1:], fitness[:, None]], axis=1)


def spread_mm(positions: np.ndarray) -> float:
    """Mean distance between two patterns (0 when all stand at one point, as in the paper's Fig. 8)."""
    m = len(positions)
    if m < 2:
        return 0.0
    return float(pairwise_mm(positions[:, :2]).sum() / (m * (m - 1)))


def _jobs(cfg: Config, generation: int, phase: int, robots: np.ndarray, patterns: np.ndarray,
          repeats: int) -> Jobs:
    """Robot x pattern x repeat jobs, robot-major; noise keyed by (seed, generation, phase, position).
    A pattern's lamp and arena (khepmj.evolution.patterns) become the job's goal and arena."""
    r, p, k = np.meshgrid(robots, np.arange(len(patterns)), np.arange(repeats), indexing="ij")
    r, p, k = r.ravel(), p.ravel(), k.ravel()
    base = np.uint64(derive_seed(cfg.seed, generation, phase))
    linear = (r * len(patterns) + p) * repeats + k
    seeds = base + linear.astype(np.uint64) * np.uint64(0x9E3779B97F4A7C15)
    extra = {}
    if cfg.patterns.any_goal:
        extra = {"goal_x_mm": patterns[p, 3], "goal_y_mm": patterns[p, 4]}
    if len(cfg.arenas) > 1:
        extra["arena"] = np.rint(patterns[p, -1]).astype(np.int64)
    return Jobs.make(r, patterns[p, 0], patterns[p, 1], patterns[p, 2], seeds, **extra)


def _top(scores: np.ndarray, k: int) -> np.ndarray:
    return ga.truncation(_selectable(scores), k / len(scores))[:k]


class Evolution:
    """Runs generations of one method; `evaluate(genomes, jobs) -> Outcomes` is the backend."""

    def __init__(self, cfg: Config, world, evaluate: Callable):
        self.cfg = cfg
        # one World, or a list (one per arena of cfg.arenas)
        self.space = PatternSpace.of(cfg, world) if world is not None else None
        self.worlds = self.space.worlds if world is not None else []
        self.world = self.worlds[0] if world is not None else None
        self.evaluate = evaluate
        p = cfg.patterns
        self.robot_optimizer = robot_optimizer.for_config(cfg)
        sigma = (self.space.sigma(p.mutation_sigma_mm, p.mutation_sigma_heading) if self.space is not None
                 else np.array([p.mutation_sigma_mm, p.mutation_sigma_mm, p.mutation_sigma_heading]))
        self.pattern_ops = ga.Operators(p.selection_rate, p.crossover_rate, p.mutation_rate, sigma, p.elitism)
        self.f_max = f_max(cfg.evaluation.max_steps)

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
            for world in self.worlds:
                world.check_start(co.fixed_start[0], co.fixed_start[1], "coevolution.fixed_start")
            start = np.array([co.fixed_start], dtype=float)
            if self.space.width > 3:  # the start stays; the arena and the lamp are drawn each generation
                start = self.space.random(rng, 1)
                start[0, :3] = co.fixed_start
                if self.space.any_goal:
                    world = self.worlds[int(self.space.arena_of(start)[0])]
                    start[0, 3:5] = self.space.random_lamp(world, rng, start[0, :2])
        else:
            start = self.space.random(rng, 1)
        n = len(state.robots)
        jobs = _jobs(self.cfg, state.generation, 2, np.arange(n), start, 1)
        out = self.evaluate(state.robots, jobs)
        fit = out.fitness
        difficulty = np.array([np.nansum(fit)])
        return self._evolve_robots(state, rng, fit, out.reached.mean(), len(jobs), start, start, difficulty,
                                   int(out.unstable.sum()))

    # -- methods 3 to 8 -------------------------------------------------------------
    def _coevolution_generation(self, state: State, rng) -> tuple[State, Generation]:
        cfg, co = self.cfg, self.cfg.coevolution
        n, m = len(state.robots), len(state.patterns)
        modified = co.scheme == "modified"
        # 1. patterns evaluated by all robots, or by the top k of the last generation's robots
        # (the first k in generation 0), taken from what was evaluated: with elitism they are
        # the population's first k, without it they live on outside it
        k = min(co.top_k, n)
        if modified:
            evaluating = state.champions if len(state.champions) else state.robots[:k]
            evaluators = np.arange(len(evaluating))
        else:
            evaluating, evaluators = state.robots, np.arange(n)
        jobs1 = _jobs(cfg, state.generation, 0, evaluators, state.patterns, 1)
        out1 = self.evaluate(evaluating, jobs1)
        f1 = out1.fitness.reshape(len(evaluators), m)
        difficulty_sum = np.nansum(f1, axis=0)
        counts = (sharing_counts(state.patterns, co.sharing_radius_mm, self.space.distances) if co.sharing
                  else np.ones(m))
        shared = shared_difficulty(f1, counts, self.f_max)
        defeated1 = hall_of_fame.defeats(out1.reached, out1.unstable).reshape(len(evaluators), m)
        if co.sharing and co.pattern_sharing == "competitive":
            shared = hall_of_fame.lexicographic(hall_of_fame.competitive_share(defeated1), shared)
        evaluated = state.patterns
        # 2. patterns evolve; a child bred into an obstacle is bred again (repair would pile them on walls)
        new_patterns, origin = ga.next_generation(state.patterns, shared, self.pattern_ops, rng,
                                                  accept=self.space.is_free)
        new_patterns = self.space.mutate_arena(new_patterns, origin, cfg.patterns.mutation_rate, rng)
        new_patterns = self.space.repair(new_patterns)
        pattern_score = np.where(origin >= 0, shared[np.maximum(origin, 0)], -np.inf)
        # 3. robots evaluated by all (new) patterns, or by the top k of the patterns just
        # evaluated (with elitism, the survivors that head the new population), each
        # robot_repeats times; and once by each pattern of the archive's sample (phase 3)
        judges = state.patterns[_top(shared, min(co.top_k, m))] if modified else new_patterns
        jobs2 = _jobs(cfg, state.generation, 1, np.arange(n), judges, co.robot_repeats)
        out2 = self.evaluate(state.robots, jobs2)
        outs = [out1, out2]
        picked = hall_of_fame.sample(len(state.archive), co.archive_sample, cfg.seed, state.generation)
        if len(picked):
            jobs3 = _jobs(cfg, state.generation, 3, np.arange(n), state.archive[picked], 1)
            out3 = self.evaluate(state.robots, jobs3)
            outs.append(out3)
            # each pattern counts once: a judge's repeats are averaged first
            per_judge = nan_mean(out2.fitness.reshape(n, len(judges), co.robot_repeats), axis=2)
            fit = nan_mean(np.concatenate([per_judge, out3.fitness.reshape(n, -1)], axis=1), axis=1)
        else:
            fit = nan_mean(out2.fitness.reshape(n, -1), axis=1)
        reached = np.concatenate([o.reached for o in outs]).mean()
        unstable = int(sum(o.unstable.sum() for o in outs))
        archive = self._update_archive(state, picked, outs[2] if len(picked) else None, f1, defeated1,
                                       out1.unstable.reshape(len(evaluators), m), shared)
        state = dataclasses.replace(state, patterns=new_patterns, pattern_score=pattern_score, **archive)
        return self._evolve_robots(state, rng, fit, reached, sum(len(o.reached) for o in outs), evaluated,
                                   new_patterns, difficulty_sum, unstable)

    def _update_archive(self, state: State, picked, out3, f1, defeated1, unstable1, score) -> dict:
        """The hall of fame after this generation: the sampled entries' defeat shares refreshed, then
        the best-scored patterns that defeated the best evaluator (highest mean fitness) enter."""
        co = self.cfg.coevolution
        if co.archive_size == 0:
            return {}
        n = len(state.robots)
        defeated = state.archive_defeated.copy()
        if out3 is not None:
            defeated[picked] = hall_of_fame.defeated_fraction(
                hall_of_fame.defeats(out3.reached, out3.unstable).reshape(n, -1), out3.unstable.reshape(n, -1))
        best = int(_top(nan_mean(f1, axis=1), 1)[0])
        order = ga.truncation(_selectable(score), 1.0)
        order = order[defeated1[best, order]]
        archive, born, defeated = hall_of_fame.admit(
            state.archive, state.archive_born, defeated, state.patterns[order],
            hall_of_fame.defeated_fraction(defeated1, unstable1)[order], state.generation, co.archive_entries,
            co.archive_size, co.archive_min_distance_mm, co.archive_leaves, self.space.distances_to)
        return {"archive": archive, "archive_born": born, "archive_defeated": defeated}

    # -- 4. robots evolve -------------------------------------------------------------
    def _evolve_robots(self, state: State, rng, fit, reached, evaluations, evaluated, next_patterns,
                       difficulty_sum, unstable) -> tuple[State, Generation]:
        co = self.cfg.coevolution
        history = record(state.history, fit)
        score = inter_generation_fitness(history, co.inter_generation_mode) if co.inter_generation else fit
        score = _selectable(score)
        best = int(ga.truncation(score, 1 / len(score))[0])
        champions = state.robots[_top(score, min(co.top_k, len(score)))]
        bred = self.robot_optimizer.next(state.robots, score, state.optimizer, rng)
        robots, origin = bred.robots, bred.origin
        survivor = origin >= 0
        new_history = np.where(survivor[:, None], history[np.maximum(origin, 0)], np.nan)
        new_score = np.where(survivor, score[np.maximum(origin, 0)], -np.inf)
        row = {
            "generation": state.generation,
            "evaluations": int(evaluations),
            "best_fitness": float(np.nanmax(fit)) if np.isfinite(fit).any() else float("nan"),
            "mean_fitness": float(nan_mean(fit, axis=0)),
            "best_selection": float(score[best]),
            "pattern_best": float(difficulty_sum.min()),
            "pattern_mean": float(difficulty_sum.mean()),
            "pattern_spread_mm": self.space.spread_mm(evaluated),
            "reached_fraction": float(reached),
            "unstable": unstable,
            "archive_size": len(state.archive),
        }
        new = dataclasses.replace(state, generation=state.generation + 1, robots=robots, robot_score=new_score,
                                  history=new_history, patterns=next_patterns, best=state.robots[best].copy(),
                                  best_fitness=float(score[best]), champions=champions, optimizer=bred.saved)
        return new, Generation(row, evaluated, difficulty_sum)
