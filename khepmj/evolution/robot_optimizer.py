"""What breeds the robots (robots.optimizer): the paper's GA, or CMA-ES (khepmj.evolution.cmaes).

The methods' loop (khepmj.evolution.coevolution) asks an optimiser for generation 0, then after
each generation's evaluation tells it the robots' selection scores (higher is better) and gets the
next generation: ask/tell, the optimiser never calls the simulator. What an optimiser must keep
between generations comes back as plain arrays (`saved`), which the checkpoint stores beside the
loop's own, so a run resumes without pickle.
"""

import numpy as np

from khepmj.config import Config
from khepmj.evolution import ga
from khepmj.evolution.breeding import Bred, RobotOptimizer
from khepmj.sim.controller import GENOME_LENGTH


class GeneticRobots:
    """The paper's GA (section 3): truncation, two-point crossover, per-weight mutation (khepmj.evolution.ga)."""

    def __init__(self, cfg: Config):
        r = cfg.robots
        self.population, self.init_sigma = r.population, r.init_sigma
        self.ops = ga.Operators(r.selection_rate, r.crossover_rate, r.mutation_rate, r.mutation_sigma, r.elitism)

    def first(self, rng: np.random.Generator) -> Bred:
        robots = rng.normal(0.0, self.init_sigma, (self.population, GENOME_LENGTH))
        return Bred(robots, np.full(self.population, -1, dtype=np.int64), {})

    def next(self, robots: np.ndarray, score: np.ndarray, saved: dict, rng: np.random.Generator) -> Bred:
        children, origin = ga.next_generation(robots, score, self.ops, rng)
        return Bred(children, origin, {})


def for_config(cfg: Config) -> RobotOptimizer:
    if cfg.robots.optimizer == "cma":
        from khepmj.evolution.cmaes import CmaRobots  # pycma is imported only by runs that use it

        return CmaRobots(cfg)
    return GeneticRobots(cfg)
