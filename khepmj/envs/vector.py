"""N Kheperas as one gymnasium.vector.VectorEnv, stepped in lockstep by the evaluator's LockstepBatch.

Robot i is bit for bit khepmj.envs.gym.KheperaGymEnv reset with seed + i (Gymnasium's convention
for vector seeds), episode after episode: the same starts and noise seeds drawn from the same
generator, the same readings, rewards and ends. Robots never leave the batch: a robot whose
episode ended is restarted in its own row (LockstepBatch.restart), in the next step (autoreset
NEXT_STEP, Gymnasium's default: that step's action is ignored and its reward is 0) or in the
same step (SAME_STEP: the last observation goes to info["final_obs"], as Stable-Baselines3
wants). run_policy drives the evaluator's jobs with any policy of these observations, for the
paper's test (khepmj.sim.protocol).
"""

import os

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from khepmj.envs.dm import REWARDS, KheperaEnv, _draw_noise_seed, draw_start
from khepmj.envs.gym import observation_space, observe
from khepmj.errors import KhepmjError
from khepmj.fitness import B_MM, MAX_STEPS, A, fitness
from khepmj.sim import controller
from khepmj.sim.simulator import GOAL_RADIUS_MM, BatchSimulator, Jobs, LockstepBatch, Outcomes
from khepmj.world import sensors
from khepmj.world.world import World

AUTORESET_MODES = (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP)


def _simulator(arena, model: str, max_steps: int, goal_radius_mm: float, noise: bool,
               occlusion: bool) -> BatchSimulator:
    world = arena if isinstance(arena, World) else World(arena, model=model)
    return BatchSimulator(world, threads=1, max_steps=int(max_steps), goal_radius_mm=goal_radius_mm,
                          noise=noise, occlusion=occlusion, native=False)  # we step LockstepBatch ourselves


def _idle_batch(sim: BatchSimulator, jobs: Jobs) -> LockstepBatch:
    """A batch whose MLP weights are unused: the caller chooses the actions."""
    n = len(jobs)
    return LockstepBatch(sim, np.zeros((n, controller.N_INPUTS, controller.N_HIDDEN)),
                         np.zeros((n, controller.N_HIDDEN, controller.N_OUTPUTS)), jobs)


def _readings(batch: LockstepBatch, steps: np.ndarray, rows=slice(None)):
    """LockstepBatch.readings with a step count per robot (robots here are at different steps)."""
    sim = batch.sim
    return sensors.read(batch.ranges[rows], batch.x[rows], batch.y[rows], batch.heading[rows], batch.world,
                        batch.keys[rows], steps[rows], sim.occlusion, sim.noise)


class KheperaVectorEnv(VectorEnv):
    """num_envs Kheperas in `arena`, the same options as KheperaGymEnv (no rendering), and
    autoreset_mode: AutoresetMode.NEXT_STEP (default) or SAME_STEP (or their values, 'NextStep',
    'SameStep')."""

    def __init__(self, num_envs: int, arena: str | os.PathLike | World = "paper", *, model: str = "wheeled",
                 start: tuple[float, float, float] | None = None, reward: str = "fitness", pose: bool = False,
                 max_steps: int = MAX_STEPS, goal_radius_mm: float = GOAL_RADIUS_MM, noise: bool = True,
                 occlusion: bool = False, autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
                 render_mode: str | None = None):
        if not isinstance(num_envs, int | np.integer) or num_envs < 1:
            raise KhepmjError(f"num_envs={num_envs!r} must be a positive whole number of robots")
        if reward not in REWARDS:
            raise KhepmjError(f"reward={reward!r} is not one of {', '.join(REWARDS)}")
        if int(max_steps) < 1:
            raise KhepmjError(f"max_steps={max_steps} must be at least 1")
        try:
            mode = AutoresetMode(autoreset_mode)
        except ValueError:
            mode = None
        if mode not in AUTORESET_MODES:
            raise KhepmjError(f"autoreset_mode={autoreset_mode!r} is not one of NextStep, SameStep")
        if render_mode is not None:
            raise KhepmjError("the vector environment does not render: use KheperaGymEnv(render_mode='rgb_array')")
        self.sim = _simulator(arena, model, max_steps, goal_radius_mm, noise, occlusion)
        self.world = self.sim.world
        self._fixed_start = None
        if start is not None:  # checked (free, outside the goal) as the single env checks it
            KheperaEnv(self.world, start=start, goal_radius_mm=goal_radius_mm).close()
            self._fixed_start = tuple(float(v) for v in start)
        self.num_envs, self._reward_kind, self._pose = int(num_envs), reward, bool(pose)
        self.metadata = {"autoreset_mode": mode, "render_modes": []}
        self.render_mode = None
        self.single_observation_space = observation_space(self.world, noise, self._pose)
        self.single_action_space = spaces.Discrete(4)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._batch: LockstepBatch | None = None

    # --- gymnasium.vector.VectorEnv ---------------------------------------------
    def reset(self, *, seed: int | list[int | None] | None = None, options: dict | None = None):
        if options:
            raise KhepmjError(f"reset options {sorted(options)} are not understood (this environment takes none)")
        if seed is None or isinstance(seed, int | np.integer):
            seeds = [None if seed is None else int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise KhepmjError(f"{len(seeds)} seeds given for {self.num_envs} robots")
        self._rngs = [seeding.np_random(s)[0] for s in seeds]
        n = self.num_envs
        self._batch = _idle_batch(self.sim, self._draw_jobs(range(n)))
        self._steps = np.zeros(n, dtype=np.int64)
        self._distance = self._batch.distance()
        self._ended = np.zeros(n, dtype=bool)
        return self._observe(), {}

    def step(self, actions):
        if self._batch is None:
            raise KhepmjError("the vector environment has no episodes yet: call reset() first")
        actions = np.asarray(actions)
        if (actions.shape != (self.num_envs,) or not np.issubdtype(actions.dtype, np.integer)
                or actions.min() < 0 or actions.max() > 3):
            raise KhepmjError(f"actions must be {self.num_envs} integers, each 0 forward, 1 back, 2 turn right "
                              f"or 3 turn left; got {actions!r}")
        batch, sim, restarting = self._batch, self.sim, self._ended
        speeds = controller.wheel_speeds(actions, self._motor_u)
        speeds[restarting] = 0.0  # these rows are restarted below: their step is thrown away
        batch.apply(speeds)
        self._steps += ~restarting
        previous, self._distance = self._distance, batch.distance()
        unstable = batch.unstable & ~restarting
        reached = (self._distance < sim.goal_radius_mm) & ~unstable & ~restarting
        last = (reached | (self._steps >= sim.max_steps) | unstable) & ~restarting
        reward = self._reward(previous, reached, last)
        reward[restarting | unstable] = 0.0
        terminated, truncated = reached, last & ~reached
        info = {"unstable": unstable, "_unstable": unstable} if unstable.any() else {}
        if restarting.any():
            self._restart(np.nonzero(restarting)[0])
        obs = self._observe()
        if self.metadata["autoreset_mode"] is AutoresetMode.SAME_STEP:
            self._ended = np.zeros(self.num_envs, dtype=bool)
            if last.any():
                rows = np.nonzero(last)[0]
                final = np.full(self.num_envs, None, dtype=object)
                final[rows] = list(obs[rows])
                info.update(final_obs=final, _final_obs=last.copy(), final_info={}, _final_info=last.copy())
                self._restart(rows)
                obs[rows] = self._observe(rows)
        else:
            self._ended = last
        return obs, reward, terminated, truncated, info

    def close_extras(self, **kwargs):
        self.sim.close()

    # --- internals --------------------------------------------------------------
    def _draw_jobs(self, rows) -> Jobs:
        """Each row's next start and noise seed, drawn from its own generator as KheperaEnv.reset draws."""
        starts, noise_seeds = [], []
        for i in rows:
            rng = self._rngs[i]
            starts.append(self._fixed_start or draw_start(self.world, rng, self.sim.goal_radius_mm))
            noise_seeds.append(_draw_noise_seed(rng))
        x, y, h = np.array(starts).T
        return Jobs.make(0, x, y, h, np.array(noise_seeds, dtype=np.uint64))

    def _restart(self, rows: np.ndarray) -> None:
        self._batch.restart(rows, self._draw_jobs(rows))
        self._steps[rows] = 0
        self._distance[rows] = self._batch.distance()[rows]

    def _observe(self, rows=slice(None)) -> np.ndarray:
        """Observations of these rows, keeping their motor-noise uniforms for the next step."""
        ir, light, motor_u = _readings(self._batch, self._steps, rows)
        if isinstance(rows, slice):
            self._motor_u = motor_u
        elif motor_u is not None:
            self._motor_u[rows] = motor_u
        b = self._batch
        return observe(ir, light, b.pose_array()[rows] if self._pose else None)

    def _reward(self, previous: np.ndarray, reached: np.ndarray, last: np.ndarray) -> np.ndarray:
        """KheperaEnv's rewards, row by row (khepmj.envs.dm)."""
        score = np.where(last, fitness(self._distance, self._steps, reached, self.sim.max_steps), 0.0)
        if self._reward_kind == "fitness":
            return score
        shaped = A * (previous - self._distance)
        return np.where(last, shaped + (score - A * (B_MM - self._distance)), shaped)


def run_policy(sim: BatchSimulator, jobs: Jobs, policy, pose: bool = False) -> Outcomes:
    """The evaluator's lockstep loop with `policy(observations (A, 16 or 19)) -> actions (A,)` choosing
    each robot's actions from KheperaGymEnv's observations: the outcome of every job, as
    BatchSimulator.evaluate gives it for a genome (robots leave the batch when they finish)."""
    sim.check_jobs(np.zeros((1, controller.GENOME_LENGTH)), jobs)
    n = len(jobs)
    out = Outcomes.empty(n, sim.max_steps, False)
    if n == 0:
        return out
    batch = _idle_batch(sim, jobs)
    for step in batch.episodes(out):
        ir, light, motor_u = batch.readings(step)
        action = np.asarray(policy(observe(ir, light, batch.pose_array() if pose else None)), dtype=np.int64)
        batch.apply(controller.wheel_speeds(action.reshape(-1), motor_u))
    return out
