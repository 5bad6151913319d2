"""A Gymnasium environment: khepmj.envs.dm's KheperaEnv (the evaluator's own stepping) behind Gymnasium's API.

Observation: a Box of the 16 readings the MLP sees, scaled as `controller.inputs` scales them
(8 IR counts / 1023, then 8 lights as (500 - light) / 450), float64 so that a genome fed these
numbers acts exactly as in the evaluator; pose=True appends x mm, y mm, heading rad. Action:
Discrete(4) in the paper's order (0 forward, 1 back, 2 turn right, 3 turn left). Rewards and
episode ends are KheperaEnv's: terminated at the goal, truncated after max_steps. A step where
the physics blows up (MuJoCo reset the simulation) truncates the episode with reward 0 and
info["unstable"] = True, so that a long training run goes on. Seeding: reset(seed=...) seeds
self.np_random, from which each episode's start and noise seed are drawn. Rendering:
render_mode="rgb_array" gives top-down frames off-screen (the OpenGL back end chosen as the scripts
choose it, no display needed); "human" shows every step in MuJoCo's viewer (khepmj.viz.viewer: the
path so far, the goal circle, the readings and the action), paced to render_fps (real time).

Importing this module registers "khepmj/Khepera-v0" (and its vector form, khepmj.envs.vector)
with Gymnasium and does nothing else; `gymnasium.make("khepmj.envs.gym:khepmj/Khepera-v0")`
imports it on the way.
"""

import os
import time

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from khepmj.envs.dm import KheperaEnv, observation_specs
from khepmj.envs.registration import ENV_ID, register  # noqa: F401 (ENV_ID: also read from here)
from khepmj.errors import KhepmjError
from khepmj.fitness import MAX_STEPS
from khepmj.sim import controller
from khepmj.sim.simulator import GOAL_RADIUS_MM
from khepmj.world import motion, sensors
from khepmj.world.world import N_SENSORS, World

N_READINGS = 2 * N_SENSORS


def observation_space(world: World, noise: bool, pose: bool) -> spaces.Box:
    """The readings' Box (16,), or (19,) with the pose, in the units `observe` gives."""
    light_lo, light_hi = sensors.LIGHT_MIN, sensors.LIGHT_DARK
    if noise:  # the light noise multiplies by 0.95..1.05
        light_lo, light_hi = light_lo * 0.95, light_hi * 1.05
    lo = [0.0] * N_SENSORS + [(500.0 - light_hi) / 450.0] * N_SENSORS
    hi = [sensors.IR_MAX / 1023.0] * N_SENSORS + [(500.0 - light_lo) / 450.0] * N_SENSORS
    if pose:
        spec = observation_specs(world, noise)["pose"]
        lo, hi = lo + list(spec.minimum), hi + list(spec.maximum)
    return spaces.Box(np.array(lo), np.array(hi), dtype=np.float64)


def observe(ir: np.ndarray, light: np.ndarray, pose: np.ndarray | None) -> np.ndarray:
    """(B, 16) network inputs without the bias (exactly controller.inputs'), then the pose (B, 3) if given."""
    readings = controller.inputs(ir, light)[:, :N_READINGS]
    return readings if pose is None else np.concatenate([readings, pose], axis=1)


class KheperaGymEnv(gym.Env):
    """One Khepera in `arena` (a name in arena/, a path, or a World) as a gymnasium.Env.

    start: (x mm, y mm, heading rad) for every episode, or None to draw it from free space.
    reward: 'fitness' (the paper's, at the last step) or 'shaped' (khepmj.envs.dm). pose: append
    the pose to the readings. render_mode 'rgb_array' renders (height, width) top-down frames; 'human'
    opens MuJoCo's viewer and draws each step there (render() then returns None).
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": round(1.0 / motion.CONTROL_PERIOD_S)}

    def __init__(self, arena: str | os.PathLike | World = "paper", *, model: str = "wheeled",
                 start: tuple[float, float, float] | None = None, reward: str = "fitness", pose: bool = False,
                 max_steps: int = MAX_STEPS, goal_radius_mm: float = GOAL_RADIUS_MM, noise: bool = True,
                 occlusion: bool = False, render_mode: str | None = None, width: int = 320, height: int = 240):
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise KhepmjError(f"render_mode={render_mode!r} is not one of None, 'rgb_array', 'human'")
        self._env = KheperaEnv(arena, model=model, start=start, reward=reward, max_steps=max_steps,
                               goal_radius_mm=goal_radius_mm, noise=noise, occlusion=occlusion)
        self._pose = bool(pose)
        self.render_mode, self.width, self.height = render_mode, int(width), int(height)
        self.observation_space = observation_space(self._env.world, noise, self._pose)
        self.action_space = spaces.Discrete(4)
        self._over = True  # no episode yet
        self._window, self._shown_at = None, 0.0  # render_mode="human": the viewer, when it last drew
        self._path, self._seen, self._action = [], None, None  # the episode's poses, last readings and action

    @property
    def dm_env(self) -> KheperaEnv:
        """The dm_env environment underneath (its start, noise_seed, job, steps, distance_mm)."""
        return self._env

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if options:
            raise KhepmjError(f"reset options {sorted(options)} are not understood (this environment takes none)")
        self._env.random = self.np_random  # each episode's start and noise seed come from Gymnasium's seeding
        ts = self._env.reset()
        self._over = False
        self._path, self._seen, self._action = [ts.observation["pose"]], ts.observation, None
        if self.render_mode == "human":
            self._show()
        return self._observation(ts.observation), self._info()

    def step(self, action):
        if self._over:
            raise KhepmjError("the episode is over (or never began): call reset() first")
        try:
            ts = self._env.step(action)
        except KhepmjError:
            if not self._env.unstable:
                raise
            self._over = True
            obs = self._observation({"ir": np.zeros(N_SENSORS), "light": np.full(N_SENSORS, sensors.LIGHT_DARK),
                                     "pose": np.zeros(3)})
            return obs, 0.0, False, True, {**self._info(), "unstable": True}
        terminated = ts.last() and ts.discount == 0.0  # the goal; running out of steps is a truncation
        truncated = ts.last() and not terminated
        self._over = ts.last()
        self._path.append(ts.observation["pose"])
        self._seen, self._action = ts.observation, action
        if self.render_mode == "human":
            self._show()
        return self._observation(ts.observation), float(ts.reward), terminated, truncated, self._info()

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() was called without render_mode='rgb_array' or 'human'; it returns None")
            return None
        if self.render_mode == "human":
            self._show()
            return None
        return self._env.render(self.height, self.width)

    def close(self):
        if self._window is not None:
            self._window.close()
            self._window = None
        self._env.close()

    def _show(self) -> None:
        """This step in MuJoCo's viewer (opened on the first call), no sooner than 1 / render_fps after the last."""
        from khepmj.viz import viewer  # the window's modules only when asked for one

        if self._env.start is None:
            return  # nothing to draw before the first reset
        if self._window is None:
            self._window = viewer.Window(self._env.world, self._env.goal_radius_mm)
        if not self._window.running:
            return  # the user closed it: the episodes go on without it
        env, seen = self._env, self._seen
        status = ""
        if self._over:
            status = "at the goal" if env.distance_mm < env.goal_radius_mm else "out of steps"
        head = [("episode", f"noise seed {env.noise_seed}")]
        texts = viewer.overlay(head, env.steps, env.max_steps, env.distance_mm, env.goal_radius_mm, seen["ir"],
                               seen["light"], self._action, status)
        time.sleep(max(0.0, self._shown_at + 1.0 / self.metadata["render_fps"] - time.perf_counter()))
        self._window.show(env.physics_state, env.goal_mm, np.array(self._path), texts)
        self._shown_at = time.perf_counter()

    def _observation(self, obs: dict) -> np.ndarray:
        pose = obs["pose"][None] if self._pose else None
        return observe(obs["ir"][None], obs["light"][None], pose)[0]

    def _info(self) -> dict:
        return {"distance_mm": self._env.distance_mm, "steps": self._env.steps}


register()
