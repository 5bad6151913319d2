"""Equations (1) and (2) of the paper: robots maximise `fitness`."""

import numpy as np

A = 0.1
B_MM = 700.0
C = 0.000016
D = 14.0
MAX_STEPS = 2000
GOAL_RADIUS_MM = 50.0  # not in the paper: the 55 mm robot's centre within 50 mm touches the lamp's 34 mm base


def fitness(distance_mm, steps, reached, max_steps: int = MAX_STEPS) -> np.ndarray:
    """A * (B - distance), plus the bonus (max_steps - n)^2 * C + D when the goal was reached.

    The paper's check: reaching the goal in 1000 steps scores 100, in 2000 steps 84
    (a robot that reaches the goal has distance 0 by definition).
    """
    distance = np.where(reached, 0.0, np.asarray(distance_mm, dtype=float))
    base = A * (B_MM - distance)
    n = np.asarray(steps, dtype=float)
    bonus = (max_steps - n) ** 2 * C + D
    return base + np.where(reached, bonus, 0.0)


def f_max(max_steps: int = MAX_STEPS) -> float:
    """F_MAX, the highest fitness a robot can score: the goal reached at step 0 (148 at 2000 steps)."""
    return float(fitness(0.0, 0, True, max_steps))
