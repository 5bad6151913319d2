"""The paper's test: success rate from 100 start points (its Fig. 2), several trials each.

The start points are a 10 x 10 grid at 50, 150, ..., 950 mm in x and y. A test start
must let the robot stand there (its centre 35 mm clear of every obstacle and wall, inside
the walls) and lie outside the goal radius by GOAL_MARGIN_MM (10 forward steps), so that
no point is a free success. A grid point that fails moves to the nearest valid position
of the world's 5 mm grid within its own 100 mm square that keeps MIN_SEPARATION_MM from
the points already placed; where its square holds none, it takes the valid position
farthest from all placed points. The 100 points are thus distinct and spread over the
free space; a layout where they cannot keep MIN_SEPARATION_MM is refused. Headings
follow the golden angle (point k faces k * 137.5 degrees), so every direction is tested
and the set is the same for every controller. Trial t of point k uses the noise seed
derived from (seed, t, k).

Any goal (issue 16): `lamp_positions` spreads N lamps over an arena's free space, the arena's
own lamp first (farthest-point order over the free cells: fixed by the arena alone), and
`lamp_success_rate` runs the test for each of them, the test starts placed for that lamp.
"""

import numpy as np

from khepmj.errors import KhepmjError
from khepmj.progress import stage
from khepmj.sim.simulator import GOAL_RADIUS_MM, BatchSimulator, Jobs, Outcomes
from khepmj.sim.tree import TreeController
from khepmj.world.noise import derive_seed
from khepmj.world.world import World

GRID = np.arange(50.0, 1000.0, 100.0)
GOLDEN_ANGLE = np.pi * (3.0 - np.sqrt(5.0))
GOAL_MARGIN_MM = 50.0     # beyond the goal radius: at least 10 forward steps to the goal
MIN_SEPARATION_MM = 10.0  # two forward steps: no two test starts closer
TRIAL_JOBS = len(GRID) ** 2  # one trial: a run from each of the 100 start points


def test_points(world: World, goal_radius_mm: float = GOAL_RADIUS_MM, goal_mm=None) -> np.ndarray:
    """The 100 test start points (100, 3): x mm, y mm, heading rad (for the lamp at goal_mm:
    default the world's)."""
    goal = world.goal_mm if goal_mm is None else np.asarray(goal_mm, dtype=float)
    xs, ys = np.meshgrid(GRID, GRID)
    grid = np.stack([xs.ravel(), ys.ravel()], -1)
    reach = goal_radius_mm + GOAL_MARGIN_MM
    cells = world.free_cells()
    cells = cells[np.hypot(*(cells - goal).T) >= reach]
    if len(cells) == 0:
        raise KhepmjError(f"arena file {world.arena_path}: no free start lies {reach:g} mm or more from the lamp, "
                          "so there are no test start points")
    valid = world.is_free(grid[:, 0], grid[:, 1]) & (np.hypot(*(grid - goal).T) >= reach)
    pts = np.where(valid[:, None], grid, np.nan)
    for k in np.nonzero(~valid)[0]:
        near = cells[(np.abs(cells - grid[k]) <= 50.0).all(axis=1)]
        near = near[_gap(near, pts) >= MIN_SEPARATION_MM]
        if len(near):
            pts[k] = near[int(np.argmin(np.hypot(*(near - grid[k]).T)))]
    for k in np.nonzero(np.isnan(pts[:, 0]))[0]:
        pts[k] = cells[int(np.argmax(_gap(cells, pts)))]
    placed = pts[:, None, :] - pts[None, :, :]
    apart = np.hypot(placed[..., 0], placed[..., 1]) + np.diag(np.full(len(pts), np.inf))
    if apart.min() < MIN_SEPARATION_MM:
        raise KhepmjError(f"arena file {world.arena_path}: its free space is too small for 100 distinct test "
                          f"starts {MIN_SEPARATION_MM:g} mm apart (the closest two are {apart.min():.1f} mm)")
    heading = (np.arange(len(pts)) * GOLDEN_ANGLE + np.pi) % (2 * np.pi) - np.pi
    return np.column_stack([pts, heading])


def _gap(cells: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Distance from each cell to the nearest placed point (rows of pts that are not NaN)."""
    placed = pts[~np.isnan(pts[:, 0])]
    if len(placed) == 0:
        return np.full(len(cells), np.inf)
    d = cells[:, None, :] - placed[None, :, :]
    return np.hypot(d[..., 0], d[..., 1]).min(axis=1)


def test_jobs(world: World, trials: int, seed: int = 0, genome: int = 0,
              goal_radius_mm: float = GOAL_RADIUS_MM, goal_mm=None, lamp: int = 0) -> Jobs:
    """Jobs for `trials` runs of one genome from every test point, trial-major. goal_mm: the jobs'
    own lamp (lamp: its index among lamp_positions, which keys the noise; lamp 0's is the plain test's)."""
    pts = test_points(world, goal_radius_mm, goal_mm)
    t, k = np.divmod(np.arange(trials * len(pts)), len(pts))
    keys = (lambda ti, ki: (seed, 7_001, ti, ki)) if lamp == 0 else (lambda ti, ki: (seed, 7_001, ti, ki, lamp))
    seeds = np.array([derive_seed(*keys(ti, ki)) for ti, ki in zip(t, k)], dtype=np.uint64)
    if goal_mm is None:
        return Jobs.make(genome, pts[k, 0], pts[k, 1], pts[k, 2], seeds)
    return Jobs.make(genome, pts[k, 0], pts[k, 1], pts[k, 2], seeds, float(goal_mm[0]), float(goal_mm[1]))


def lamp_positions(world: World, n: int, goal_radius_mm: float = GOAL_RADIUS_MM) -> np.ndarray:
    """n lamp positions (n, 2) mm spread over free space: the arena's lamp, then each free cell
    farthest from those already chosen and from the walls and obstacles (ties by cell order), a
    wall counting as the mirror image of a lamp (twice the cell's clearance), so that the lamps
    spread evenly over the room instead of into its corners. Each one is a lamp the robot can
    reach (World.check_goal), with its own 100 test starts (test_points)."""
    if not isinstance(n, int | np.integer) or n < 1:
        raise KhepmjError(f"--lamps {n}: give 1 or more lamp positions")
    cells = world.free_cells()
    chosen = [np.asarray(world.goal_mm, dtype=float)]
    gap = np.minimum(np.hypot(*(cells - chosen[0]).T), 2.0 * world.clearance_mm(cells[:, 0], cells[:, 1]))
    while len(chosen) < n:
        pick = cells[int(np.argmax(gap))]
        chosen.append(pick)
        gap = np.minimum(gap, np.hypot(*(cells - pick).T))
    for lamp in chosen:
        world.check_goal(lamp, "a test lamp", goal_radius_mm)
    return np.array(chosen)


def lamp_success_rate(genome, world: World, lamps: int, trials: int = 10, seed: int = 0, evaluate=None,
                      goal_radius_mm: float = GOAL_RADIUS_MM, progress: bool = False) -> dict:
    """The test for each of `lamps` lamp positions (lamp_positions), in one batch: the overall rate
    and, per lamp, its position, rate and per-start-point success counts. progress: show it on
    stderr (khepmj.progress.stage), the batch then run in parts of one trial."""
    positions = lamp_positions(world, lamps, goal_radius_mm)
    parts = [test_jobs(world, trials, seed, goal_radius_mm=goal_radius_mm, goal_mm=p, lamp=j)
             for j, p in enumerate(positions)]
    n = len(positions)
    name = f"success test on {world.arena_path.name}, {n} lamp{'s' * (n > 1)} x {trials} trials x 100 starts"
    out = _evaluate(evaluate, np.atleast_2d(genome), Jobs.concatenate(parts), name, progress)
    reached = out.reached.reshape(len(positions), trials, -1)
    per_lamp = [{"lamp_mm": p.tolist(), "success_rate": float(r.mean()),
                 "per_point": r.sum(axis=0).astype(int).tolist(),
                 "points": test_points(world, goal_radius_mm, p).tolist()} for p, r in zip(positions, reached)]
    return {"success_rate": float(reached.mean()), "trials": int(trials), "lamps": per_lamp}


def success_rate(genome, world: World | None = None, trials: int = 10, seed: int = 0,
                 simulator: BatchSimulator | None = None, evaluate=None,
                 goal_radius_mm: float | None = None, progress: bool = False) -> dict:
    """reached / (100 x trials), the per-trial rates and the per-start-point success counts.

    genome: an MLP genome or a khepmj.sim.tree.TreeController.

    `evaluate(genomes, jobs) -> Outcomes` may replace the local simulator (e.g. a backend);
    the goal radius is the simulator's, else `goal_radius_mm` (default GOAL_RADIUS_MM).
    progress: show it on stderr (khepmj.progress.stage), the batch then run in parts of one trial.
    """
    if simulator is None and evaluate is None:
        simulator = BatchSimulator(world or World())
    world = world or simulator.world
    if goal_radius_mm is None:
        goal_radius_mm = simulator.goal_radius_mm if simulator is not None else GOAL_RADIUS_MM
    jobs = test_jobs(world, trials, seed, goal_radius_mm=goal_radius_mm)
    controllers = genome if isinstance(genome, TreeController) else np.atleast_2d(genome)
    name = f"success test on {world.arena_path.name}, {trials} trials x 100 starts"
    out = _evaluate(evaluate or simulator.evaluate, controllers, jobs, name, progress)
    reached = out.reached.reshape(trials, -1)
    return {
        "success_rate": float(reached.mean()),
        "per_trial": reached.mean(axis=1).tolist(),
        "per_point": reached.sum(axis=0).astype(int).tolist(),
        "points": test_points(world, goal_radius_mm).tolist(),
        "trials": int(trials),
    }


def _evaluate(evaluate, controllers, jobs: Jobs, name: str, progress: bool):
    """evaluate(controllers, jobs): in one batch, or with progress in parts of one trial (a job's
    outcome depends on the job alone, so the parts give the same answer)."""
    if not progress:
        return evaluate(controllers, jobs)
    parts = []
    with stage(name, len(jobs), "runs") as bar:
        for k in range(0, len(jobs), TRIAL_JOBS):
            parts.append(evaluate(controllers, jobs.take(slice(k, k + TRIAL_JOBS))))
            bar.update(len(parts[-1].reached))
    return Outcomes.concatenate(parts)


# "test" here is the paper's word, not pytest's: keep pytest from collecting these
test_points.__test__ = False
test_jobs.__test__ = False
