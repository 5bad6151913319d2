"""The paper's test: success rate from 100 start points (its Fig. 2), several trials each.

The start points are a 10 x 10 grid at 50, 150, ..., 950 mm in x and y. A grid
point where the robot does not fit (inside or within 35 mm of an obstacle or wall)
moves to the nearest free position on the world's 5 mm grid. Headings follow the
golden angle (point k faces k * 137.5 degrees), so every direction is tested and
the set is the same for every controller. Trial t of point k uses the noise seed
derived from (seed, t, k).
"""

import numpy as np

from khepmj.noise import derive_seed
from khepmj.simulator import BatchSimulator, Jobs
from khepmj.world import World

GRID = np.arange(50.0, 1000.0, 100.0)
GOLDEN_ANGLE = np.pi * (3.0 - np.sqrt(5.0))


def test_points(world: World) -> np.ndarray:
    """The 100 test start points (100, 3): x mm, y mm, heading rad."""
    xs, ys = np.meshgrid(GRID, GRID)
    pts = np.stack([xs.ravel(), ys.ravel()], -1)
    free = world.is_free(pts[:, 0], pts[:, 1])
    for k in np.nonzero(~free)[0]:
        pts[k] = world.nearest_free(*pts[k])
    heading = (np.arange(len(pts)) * GOLDEN_ANGLE + np.pi) % (2 * np.pi) - np.pi
    return np.column_stack([pts, heading])


def test_jobs(world: World, trials: int, seed: int = 0, genome: int = 0) -> Jobs:
    """Jobs for `trials` runs of one genome from every test point, trial-major."""
    pts = test_points(world)
    t, k = np.divmod(np.arange(trials * len(pts)), len(pts))
    seeds = [derive_seed(seed, 7_001, ti, ki) for ti, ki in zip(t, k)]
    return Jobs.make(genome, pts[k, 0], pts[k, 1], pts[k, 2], np.array(seeds, dtype=np.uint64))


def success_rate(genome, world: World | None = None, trials: int = 10, seed: int = 0,
                 simulator: BatchSimulator | None = None, evaluate=None) -> dict:
    """reached / (100 x trials), the per-trial rates and the per-start-point success counts.

    `evaluate(genomes, jobs) -> Outcomes` may replace the local simulator (e.g. a backend).
    """
    if simulator is None and evaluate is None:
        simulator = BatchSimulator(world or World())
    world = world or simulator.world
    jobs = test_jobs(world, trials, seed)
    run = evaluate or simulator.evaluate
    out = run(np.atleast_2d(genome), jobs)
    reached = out.reached.reshape(trials, -1)
    return {
        "success_rate": float(reached.mean()),
        "per_trial": reached.mean(axis=1).tolist(),
        "per_point": reached.sum(axis=0).astype(int).tolist(),
        "points": test_points(world).tolist(),
        "trials": int(trials),
    }


# "test" here is the paper's word, not pytest's: keep pytest from collecting these
test_points.__test__ = False
test_jobs.__test__ = False
