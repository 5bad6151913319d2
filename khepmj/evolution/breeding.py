"""What an optimiser of the robots answers (Bred) and what the methods' loop asks of one (RobotOptimizer):
the contract between khepmj.evolution.coevolution and the optimisers of khepmj.evolution.robot_optimizer
and khepmj.evolution.cmaes."""

from dataclasses import dataclass
from typing import Protocol

import numpy as np


@dataclass
class Bred:
    """A generation of robots, for each the index of the robot it survives as (-1: new), and the
    optimiser's arrays after making it (saved in the checkpoint; {} for the GA)."""

    robots: np.ndarray
    origin: np.ndarray
    saved: dict


class RobotOptimizer(Protocol):
    def first(self, rng: np.random.Generator) -> Bred:
        """Generation 0 (rng: the run's generation-0 stream, which the patterns are drawn from next)."""

    def next(self, robots: np.ndarray, score: np.ndarray, saved: dict, rng: np.random.Generator) -> Bred:
        """The next generation from this one's robots and selection scores (-inf: never scored);
        saved: what this optimiser returned with `robots`."""
